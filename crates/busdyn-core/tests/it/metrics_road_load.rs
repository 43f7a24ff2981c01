//! Road-load figures against Gaussian theory, a three-decimal table of Eisenmann's factor and its
//! n = 2, 6 analogues (docs/metrics.md, "Road load per axle"), and a spatial (aggregate-force)
//! case worked by hand.

use busdyn_core::BusdynError;
use busdyn_core::metrics::road_load::{
    AxleLoadMetrics, eisenmann_factor, gaussian_eisenmann_n, spatial_damage_95,
    spatial_damage_percentile,
};

use crate::common::Rng;

#[test]
fn gaussian_loads_give_dlc_and_eisenmann_within_sampling_error() {
    // Z = Z_st(1 + s·ξ), s = 0.1, 10⁶ samples. Standard errors: DLC 0.07 %; the mean of
    // (Z/Z_st)⁴ has standard deviation ≈ 4s = 0.4 per sample, 4·10⁻⁴ for the mean.
    let (z_st, s) = (64_104.5, 0.1);
    let mut rng = Rng(2024);
    let z: Vec<f64> = (0..1_000_000)
        .map(|_| z_st * (1.0 + s * rng.gauss()))
        .collect();
    let m = AxleLoadMetrics::compute(&z, z_st, 4.0).unwrap();
    assert!((m.dlc / s - 1.0).abs() < 0.005, "DLC {}", m.dlc);
    assert!(
        (m.eisenmann - 1.0603).abs() < 0.001,
        "Eisenmann {}",
        m.eisenmann
    );
    assert!(
        (m.power_mean_factor - 1.0603).abs() < 0.002,
        "power mean {}",
        m.power_mean_factor
    );
    assert!((m.mean_n / z_st - 1.0).abs() < 5e-4);
    assert!((m.std_n - m.dlc * z_st).abs() < 1e-9 * z_st);
    // CF = 1 + s·max ξ, and the largest of 10⁶ normals is ≈ 4.9 (between 4.3 and 5.6).
    assert!(
        m.crest_factor > 1.43 && m.crest_factor < 1.56,
        "CF {}",
        m.crest_factor
    );
    assert_eq!(m.zero_load_fraction, 0.0);
    assert_eq!(m.exponent_n, 4.0);
    // n = 6 against the general even-moment formula 1 + 15s² + 45s⁴ + 15s⁶ = 1.1545.
    let m6 = AxleLoadMetrics::compute(&z, z_st, 6.0).unwrap();
    assert!((m6.power_mean_factor - gaussian_eisenmann_n(s, 6).unwrap()).abs() < 0.005);
}

#[test]
fn constant_load_is_static() {
    let m = AxleLoadMetrics::compute(&[108_547.6; 500], 108_547.6, 4.0).unwrap();
    assert_eq!(
        (m.dlc, m.crest_factor, m.eisenmann, m.power_mean_factor),
        (0.0, 1.0, 1.0, 1.0)
    );
    assert_eq!((m.zero_load_fraction, m.std_n), (0.0, 0.0));
    assert_eq!(
        (m.min_n, m.max_n, m.mean_n),
        (108_547.6, 108_547.6, 108_547.6)
    );
}

#[test]
fn lift_off_is_counted_and_clipped() {
    // Static 10 kN; two of five samples at or below zero: zero-load fraction 0.4, and the
    // negative load contributes 0 (not (−0.5)⁴) to the power mean.
    let z = [10_000.0, 20_000.0, 0.0, -5_000.0, 10_000.0];
    let m = AxleLoadMetrics::compute(&z, 10_000.0, 4.0).unwrap();
    assert_eq!(m.zero_load_fraction, 0.4);
    assert!((m.power_mean_factor - (1.0 + 16.0 + 0.0 + 0.0 + 1.0) / 5.0).abs() < 1e-12);
    assert_eq!(m.min_n, -5_000.0);
    assert_eq!(m.crest_factor, 2.0);
}

#[test]
fn eisenmann_factors_match_a_three_decimal_table() {
    // Φₙ(s) = E[(1 + sξ)ⁿ], ξ ~ N(0, 1), for DLC s: Φ₄ = 1 + 6s² + 3s⁴ (Eisenmann), Φ₂, Φ₆, as
    // tabulated to three decimals from the Gaussian moments, independently of busdyn.
    assert!((gaussian_eisenmann_n(0.15, 6).unwrap() - 1.360_452_109_375).abs() < 1e-12);
    let table = [
        (0.05, 1.015, 1.003, 1.038),
        (0.10, 1.060, 1.010, 1.155),
        (0.15, 1.137, 1.023, 1.361),
        (0.20, 1.245, 1.040, 1.673),
        (0.25, 1.387, 1.063, 2.117),
        (0.30, 1.564, 1.090, 2.725),
    ];
    let close = |a: f64, b: f64| (a - b).abs() <= 5.0001e-4; // half a unit in the third decimal
    for (s, p4, p2, p6) in table {
        assert!(
            close(eisenmann_factor(s), p4),
            "Φ4({s}) = {}",
            eisenmann_factor(s)
        );
        assert!(close(gaussian_eisenmann_n(s, 4).unwrap(), p4));
        assert!(close(gaussian_eisenmann_n(s, 2).unwrap(), p2), "Φ2({s})");
        // One entry of the table is rounded the wrong way: Φ6(0.15) = 1 + 15s² + 45s⁴ + 15s⁶
        // = 1.36045, printed 1.361; it is held to 6e-4 instead of half a unit (5e-4).
        let tol6 = if s == 0.15 { 6e-4 } else { 5.0001e-4 };
        let phi6 = gaussian_eisenmann_n(s, 6).unwrap();
        assert!((phi6 - p6).abs() <= tol6, "Φ6({s}) = {phi6}");
        assert!((eisenmann_factor(s) - gaussian_eisenmann_n(s, 4).unwrap()).abs() < 1e-14);
    }
    // Odd moments vanish: n = 1 gives 1 (E[P] = P_st), n = 3 gives 1 + 3s².
    assert_eq!(gaussian_eisenmann_n(0.2, 1).unwrap(), 1.0);
    assert!((gaussian_eisenmann_n(0.2, 3).unwrap() - 1.12).abs() < 1e-14);
    assert_eq!(gaussian_eisenmann_n(0.2, 0).unwrap(), 1.0);
    assert!(gaussian_eisenmann_n(-0.1, 4).is_err() && gaussian_eisenmann_n(f64::NAN, 4).is_err());
}

#[test]
fn spatial_factor_on_a_hand_built_case() {
    // dt = 0.1 s, delay 0.25 s: the rear reaches front location i at rear index i + 2.5.
    // Six rear samples (last index 5) → locations 0, 1, 2 are covered. Rear loads there, by
    // linear interpolation: (18+20)/2 = 19, (20+24)/2 = 22, (24+20)/2 = 22.
    // With n = 2 and static loads 10 and 20 (normaliser 100 + 400 = 500):
    // A = (100 + 361)/500 = 0.922, (144 + 484)/500 = 1.256, (64 + 484)/500 = 1.096.
    // Sorted 0.922, 1.096, 1.256; numpy's 95th percentile: index 2·0.95 = 1.9 →
    // 1.096 + 0.9·(1.256 − 1.096) = 1.240.
    let front = [10.0, 12.0, 8.0, 10.0, 14.0, 10.0];
    let rear = [20.0, 22.0, 18.0, 20.0, 24.0, 20.0];
    let a95 = spatial_damage_95(&front, 10.0, &rear, 20.0, 0.1, 0.25, 2.0).unwrap();
    assert!((a95 - 1.240).abs() < 1e-12, "{a95}");
    let a50 = spatial_damage_percentile(&front, 10.0, &rear, 20.0, 0.1, 0.25, 2.0, 50.0).unwrap();
    assert!((a50 - 1.096).abs() < 1e-12);
    let a0 = spatial_damage_percentile(&front, 10.0, &rear, 20.0, 0.1, 0.25, 2.0, 0.0).unwrap();
    assert!((a0 - 0.922).abs() < 1e-12);
    // A negative front load counts as zero: A₀ = (0 + 361)/500.
    let mut lifted = front;
    lifted[0] = -5.0;
    let a0 = spatial_damage_percentile(&lifted, 10.0, &rear, 20.0, 0.1, 0.25, 2.0, 0.0).unwrap();
    assert!((a0 - 0.722).abs() < 1e-12);
    // A delay that is a whole number of steps in exact arithmetic but not in floating point
    // (0.3/0.1 = 2.9999999999999996) still covers locations 0, 1, 2 and reads rear 3, 4, 5.
    let a100 = spatial_damage_percentile(&front, 10.0, &rear, 20.0, 0.1, 0.3, 2.0, 100.0).unwrap();
    // Locations: (100 + 400)/500 = 1, (144 + 576)/500 = 1.44, (64 + 400)/500 = 0.928.
    assert!((a100 - 1.44).abs() < 1e-9, "{a100}");
    // Static loads everywhere: every location is 1.
    let one = spatial_damage_95(&[7.0; 50], 7.0, &[9.0; 50], 9.0, 0.01, 0.2, 4.0).unwrap();
    assert!((one - 1.0).abs() < 1e-15);
}

#[test]
fn spatial_factor_rejects_bad_input() {
    let (f, r) = ([1.0; 10], [1.0; 10]);
    // Rear record too short to reach any front location: it says how many samples it needs.
    let e = spatial_damage_95(&f[..2], 1.0, &r[..2], 1.0, 0.1, 0.25, 4.0).unwrap_err();
    assert!(e.to_string().contains("at least 4 samples"), "{e}");
    // Histories of one run share a time grid.
    let e = spatial_damage_95(&f, 1.0, &r[..5], 1.0, 0.1, 0.25, 4.0).unwrap_err();
    assert!(e.to_string().contains("10 front and 5 rear"), "{e}");
    assert!(spatial_damage_95(&f, 0.0, &r, 1.0, 0.1, 0.25, 4.0).is_err());
    assert!(spatial_damage_95(&f, 1.0, &r, -1.0, 0.1, 0.25, 4.0).is_err());
    assert!(spatial_damage_95(&f, 1.0, &r, 1.0, 0.0, 0.25, 4.0).is_err());
    assert!(spatial_damage_95(&f, 1.0, &r, 1.0, 0.1, -0.25, 4.0).is_err());
    assert!(spatial_damage_95(&f, 1.0, &r, 1.0, 0.1, 0.25, 0.0).is_err());
    assert!(spatial_damage_95(&[], 1.0, &r, 1.0, 0.1, 0.25, 4.0).is_err());
    let mut bad = r;
    bad[6] = f64::NAN;
    let e = spatial_damage_95(&f, 1.0, &bad, 1.0, 0.1, 0.25, 4.0).unwrap_err();
    assert!(
        e.to_string().contains("sample 6") && e.to_string().contains("rear"),
        "{e}"
    );
    assert!(spatial_damage_percentile(&f, 1.0, &r, 1.0, 0.1, 0.25, 4.0, 101.0).is_err());
}

#[test]
fn axle_metrics_reject_bad_input() {
    assert!(AxleLoadMetrics::compute(&[], 1.0, 4.0).is_err());
    let e = AxleLoadMetrics::compute(&[1.0, f64::NAN], 1.0, 4.0).unwrap_err();
    assert!(e.to_string().contains("sample 1"));
    for st in [0.0, -3.0, f64::INFINITY] {
        assert!(matches!(
            AxleLoadMetrics::compute(&[1.0], st, 4.0),
            Err(BusdynError::InvalidValue { .. })
        ));
    }
    for n in [0.0, -4.0, f64::NAN] {
        assert!(AxleLoadMetrics::compute(&[1.0], 1.0, n).is_err());
    }
    let json =
        serde_json::to_value(AxleLoadMetrics::compute(&[1.0, 1.2], 1.1, 4.0).unwrap()).unwrap();
    assert!(json["dlc"].is_number() && json["zero_load_fraction"] == 0.0);
}
