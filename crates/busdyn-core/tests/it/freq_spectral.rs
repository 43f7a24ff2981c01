//! Spectral response against independent references: the ISO 8608 closed-form road r.m.s.
//! (road.md §1.2: class A over 0.011–2.83 cycles/m is 3.81 mm), a brute-force integral by direct
//! complex solves on 40 000 log-spaced frequencies (convergence of the refined grid), and long
//! time-domain runs on generated roads of the same spectrum (exact solver, time-domain Wk
//! filter), within the sampling error of a record of bandwidth B_e and length T.

use busdyn_core::freq::frf::{FrequencyResponse, log_frequencies};
use busdyn_core::freq::outputs::{acceleration, deflections, tyre_loads};
use busdyn_core::freq::spectral::{SpectralModel, evaluate, psd};
use busdyn_core::freq::{GridSettings, SpectralRoad};
use busdyn_core::metrics::{Weighting, weight};
use busdyn_core::model::{Model, dof};
use busdyn_core::road::{Iso8608, MovingAverageBandPass, RoadClass};
use busdyn_core::{BusParams, RunConfig, simulate};

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn road_rms_matches_the_iso8608_closed_form() {
    // σ² = Gd(n0)·n0²·(1/n1 − 1/n2) for w = 2 (road.md §1.2): 3.81 mm for class A, 15.23 mm C.
    for (class, mm) in [(RoadClass::A, 3.81), (RoadClass::C, 15.23)] {
        let road = SpectralRoad::class(class);
        let r = evaluate(&BusParams::ik301(), &road, 80.0).unwrap();
        let exact = (class.gd_n0() * 0.01 * (1.0 / 0.011 - 1.0 / 2.83)).sqrt();
        assert!(
            rel(r.road_rms_m, exact) < 1e-4,
            "{} vs {exact}",
            r.road_rms_m
        );
        assert!(
            (r.road_rms_m * 1e3 - mm).abs() < 0.005,
            "{class}: {}",
            r.road_rms_m
        );
        assert_eq!(r.iso8608_class, class);
    }
}

/// The spectral figures by brute force: a direct complex solve at 40 000 log-spaced frequencies
/// and the trapezoidal rule — no modes, no refined grid.
fn brute_force(p: &BusParams, road: &SpectralRoad, speed_kmh: f64) -> [f64; 5] {
    let model = Model::new(p).unwrap();
    let find = |v: Vec<busdyn_core::freq::outputs::Output>, n: &str| {
        v.into_iter().find(|o| o.name == n).unwrap()
    };
    let outs = vec![
        acceleration(&model, dof::DRIVER),
        find(tyre_loads(&model), "load_front_tyre_n"),
        find(tyre_loads(&model), "load_rear_tyre_n"),
        find(deflections(&model), "deflection_front_suspension_m"),
    ];
    let fr = FrequencyResponse::direct(&model, outs);
    let v = speed_kmh / 3.6;
    let (lo, hi) = road.band_hz(v);
    let f = log_frequencies(lo, hi, 40_000).unwrap();
    let tau = p.wheelbase() / v;
    let mut h = Vec::new();
    let mut rows = Vec::with_capacity(f.len());
    for &fk in &f {
        fr.track(fk, tau, &mut h);
        let g = road.temporal_psd(fk, v);
        let wk2 = Weighting::Wk.magnitude(fk).powi(2);
        rows.push([
            h[0].norm_sqr() * wk2 * g,
            h[0].norm_sqr() * g,
            h[1].norm_sqr() * g,
            h[2].norm_sqr() * g,
            h[3].norm_sqr() * g,
        ]);
    }
    let mut out = [0.0; 5];
    for k in 1..f.len() {
        for j in 0..5 {
            out[j] += 0.5 * (f[k] - f[k - 1]) * (rows[k][j] + rows[k - 1][j]);
        }
    }
    let st = model.static_loads;
    [
        out[0].sqrt(),
        out[1].sqrt(),
        out[2].sqrt() / st[0],
        out[3].sqrt() / st[1],
        out[4].sqrt(),
    ]
}

#[test]
fn default_grid_agrees_with_a_brute_force_integral() {
    let scaled = |s: f64, d: f64, seat: f64| {
        let mut p = BusParams::ik301();
        p.c_fa *= s;
        p.c_ra *= s;
        p.b_fa *= d;
        p.b_ra *= d;
        p.b_s *= seat;
        p.b_c *= seat;
        p
    };
    let default = SpectralRoad::default_road();
    let class_c = SpectralRoad::class(RoadClass::C);
    for (label, p, road, v) in [
        ("nominal, 80 km/h", scaled(1.0, 1.0, 1.0), default, 80.0),
        (
            "stiffness +50 %, damping -50 %",
            scaled(1.5, 0.5, 1.0),
            default,
            80.0,
        ),
        (
            "seat damping x0.05 (driver and seat modes zeta 0.029, 0.025)",
            scaled(1.0, 1.0, 0.05),
            default,
            50.0,
        ),
        ("nominal, 20 km/h", scaled(1.0, 1.0, 1.0), default, 20.0),
        (
            "nominal, 120 km/h, class C, no band-pass",
            scaled(1.0, 1.0, 1.0),
            class_c,
            120.0,
        ),
    ] {
        let r = evaluate(&p, &road, v).unwrap();
        let [aw, acc, dlc_f, dlc_r, susp] = brute_force(&p, &road, v);
        let errs = [
            rel(r.aw_m_s2, aw),
            rel(r.acc_driver_rms_m_s2, acc),
            rel(r.dlc_front, dlc_f),
            rel(r.dlc_rear, dlc_r),
            rel(r.susp_travel_rms_front_m, susp),
        ];
        let worst = errs.iter().cloned().fold(0.0, f64::max);
        eprintln!(
            "{label}: {} points, worst error {worst:.1e} (estimate {:.1e}), a_w {:.4}",
            r.grid_points, r.rel_error_estimate, r.aw_m_s2
        );
        // 5e-5 for the IK-301 designs, 2e-4 with the ζ = 0.03 seat mode.
        let tol = if label.starts_with("seat") {
            2e-4
        } else {
            5e-5
        };
        assert!(worst < tol, "{label}: errors {errs:?}");
        assert!(r.grid_points < 300, "{label}: {} points", r.grid_points);
        // The estimate is of the variance; the r.m.s. error is half of it.
        assert!(
            r.rel_error_estimate >= worst,
            "{label}: estimate {} below actual {worst}",
            r.rel_error_estimate
        );
        assert!(r.modal);
    }
}

#[test]
fn refining_the_grid_tenfold_changes_nothing_that_is_printed() {
    let p = BusParams::ik301();
    let road = SpectralRoad::default_road();
    let coarse = evaluate(&p, &road, 80.0).unwrap();
    let fine = SpectralModel::new(&p, &road, 80.0, &GridSettings::default().refined(10.0))
        .unwrap()
        .response(&road)
        .unwrap();
    assert!(fine.grid_points > 8 * coarse.grid_points);
    for (a, b) in coarse.columns().iter().zip(fine.columns()) {
        if a.0 == "spectral_rel_error" {
            continue;
        }
        assert!(rel(a.1, b.1) < 1e-4, "{}: {} vs {}", a.0, a.1, b.1);
    }
}

#[test]
fn psd_columns_integrate_to_the_reported_rms_values() {
    let p = BusParams::ik301();
    let road = SpectralRoad::default_road();
    let r = evaluate(&p, &road, 80.0).unwrap();
    let d = psd(&p, &road, 80.0).unwrap();
    let f = &d.frequency_hz;
    // The trapezoidal rule in ln f, as the spectral route integrates.
    let integral = |name: &str| {
        let c = d.columns.iter().find(|c| c.name == name).unwrap();
        (1..f.len())
            .map(|k| {
                let du = (f[k] / f[k - 1]).ln();
                0.5 * du * (c.values[k] * f[k] + c.values[k - 1] * f[k - 1])
            })
            .sum::<f64>()
            .sqrt()
    };
    assert!(rel(integral("psd_road_m2_hz"), r.road_rms_m) < 1e-12);
    assert!(rel(integral("psd_acc_driver_wk_m2_s4_hz"), r.aw_m_s2) < 1e-12);
    assert!(rel(integral("psd_acc_driver_m2_s4_hz"), r.acc_driver_rms_m_s2) < 1e-12);
    assert!(
        rel(
            integral("psd_acc_front_axle_m2_s4_hz"),
            r.acc_front_axle_rms_m_s2
        ) < 1e-12
    );
    assert!(rel(integral("psd_tyre_load_rear_n2_hz"), r.tyre_load_rms_rear_n) < 1e-12);
    assert!(
        rel(
            integral("psd_susp_travel_rear_m2_hz"),
            r.susp_travel_rms_rear_m
        ) < 1e-12
    );
    assert_eq!(f.len(), r.grid_points);
    // Derived figures.
    let st = Model::new(&p).unwrap().static_loads;
    assert!(rel(r.dlc_front, r.tyre_load_rms_front_n / st[0]) < 1e-15);
    let s = r.dlc_rear;
    assert!(rel(r.eisenmann_rear, 1.0 + 6.0 * s * s + 3.0 * s.powi(4)) < 1e-15);
    assert_eq!(
        r.comfort,
        busdyn_core::metrics::comfort_label::comfort_label(r.aw_m_s2).unwrap()
    );
}

fn rms(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64).sqrt()
}

/// Effective statistical bandwidth B_e = (∫S df)²/∫S² df of a PSD column, Hz.
fn bandwidth(f: &[f64], s: &[f64]) -> f64 {
    let (mut a, mut b) = (0.0, 0.0);
    for k in 1..f.len() {
        let h = f[k] - f[k - 1];
        a += 0.5 * h * (s[k] + s[k - 1]);
        b += 0.5 * h * (s[k] * s[k] + s[k - 1] * s[k - 1]);
    }
    a * a / b
}

#[test]
fn spectral_aw_and_dlc_agree_with_long_time_domain_runs() {
    // Six class-A roads, 2000 m at 0.05 m, band-passed 0.74–44.44 m as the paper's; the bus at
    // 80 km/h for 88 s (exact solver, 1 kHz), the first 5 s dropped (start transient and the
    // band-pass's shortened windows at the profile's start): T = 83 s of record per seed.
    let p = BusParams::ik301();
    let iso0 = Iso8608::class(RoadClass::A, 2000.0, 0.05, 0);
    let sroad = SpectralRoad::from_iso(&iso0, Some(MovingAverageBandPass::PAPER));
    let model = SpectralModel::new(&p, &sroad, 80.0, &GridSettings::default()).unwrap();
    let s = model.response(&sroad).unwrap();
    let d = model.psd(&sroad).unwrap();
    let col = |n: &str| &d.columns.iter().find(|c| c.name == n).unwrap().values;
    // Sampling error of an r.m.s. from a Gaussian record: σ_rel = 1/(2√(B_e T)) (chi-square with
    // 2 B_e T degrees of freedom). The generator's exact-amplitude roads scatter less.
    let t_rec = 83.0;
    let sigma = |n: &str| 0.5 / (bandwidth(&d.frequency_hz, col(n)) * t_rec).sqrt();
    let quantities = [
        ("a_w", s.aw_m_s2, sigma("psd_acc_driver_wk_m2_s4_hz")),
        (
            "driver r.m.s.",
            s.acc_driver_rms_m_s2,
            sigma("psd_acc_driver_m2_s4_hz"),
        ),
        ("DLC front", s.dlc_front, sigma("psd_tyre_load_front_n2_hz")),
        ("DLC rear", s.dlc_rear, sigma("psd_tyre_load_rear_n2_hz")),
    ];
    let seeds = 1..=6u64;
    let mut diffs = vec![Vec::new(); quantities.len()];
    for seed in seeds {
        let iso = Iso8608 { seed, ..iso0 };
        let road = MovingAverageBandPass::PAPER
            .apply(&iso.generate().unwrap())
            .unwrap();
        let run = RunConfig {
            speed_kmh: 80.0,
            duration_s: 88.0,
            ..RunConfig::default()
        };
        let sim = simulate(&p.into(), &road, &run).unwrap();
        let r = &sim.response;
        let k0 = 5000;
        let wk = weight(r.driver_acceleration(), 1000.0, Weighting::Wk).unwrap();
        let st = sim.model.static_loads;
        let td = [
            rms(&wk[k0..]),
            rms(&r.acceleration[dof::DRIVER][k0..]),
            rms(&r.tyre_load_n[0][k0..]) / st[0],
            rms(&r.tyre_load_n[1][k0..]) / st[1],
        ];
        for (j, ((name, spec, sig), t)) in quantities.iter().zip(td).enumerate() {
            let dlt = t / spec - 1.0;
            eprintln!(
                "seed {seed}: {name} time {t:.5} spectral {spec:.5} ({:+.2} %, 3σ = {:.2} %)",
                100.0 * dlt,
                300.0 * sig
            );
            assert!(
                dlt.abs() <= 3.0 * sig,
                "seed {seed}, {name}: {t} vs {spec} (σ {sig})"
            );
            diffs[j].push(dlt);
        }
    }
    for ((name, _, sig), dl) in quantities.iter().zip(&diffs) {
        let n = dl.len() as f64;
        let mean = dl.iter().sum::<f64>() / n;
        let spread = (dl.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        eprintln!(
            "{name}: mean difference {:+.2} %, seed spread {:.2} %, Gaussian σ per record {:.2} %",
            100.0 * mean,
            100.0 * spread,
            100.0 * sig
        );
        // The mean over six records is within 1 %: the records scatter less than a Gaussian
        // road would, and the remaining bias (time domain ~0.5 % low) is the linear
        // interpolation of the 0.05 m profile and of the 1 ms input, which attenuate the
        // shortest wavelengths, and the discrete moving averages (15 and 889 points).
        assert!(mean.abs() < 0.01, "{name}: mean difference {mean}");
    }
}

#[test]
fn spectral_refuses_undamped_models_bad_roads_and_other_bands() {
    let mut p = BusParams::ik301();
    for n in ["b_c", "b_s", "b_fa", "b_ra", "b_ft", "b_rt"] {
        p.set(n, 0.0).unwrap();
    }
    let road = SpectralRoad::default_road();
    let e = evaluate(&p, &road, 80.0).unwrap_err().to_string();
    assert!(
        e.contains("damping ratio") && e.contains("unbounded"),
        "{e}"
    );
    let p = BusParams::ik301();
    let e = evaluate(&p, &road.with_level(-1.0, 2.0), 80.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("Gd(n0)") && e.contains("-1"), "{e}");
    let e = evaluate(&p, &road.with_level(1e-5, 7.0), 80.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("waviness") && e.contains('7'), "{e}");
    let mut bad = road;
    bad.n_max_cycles_m = 0.001;
    assert!(
        evaluate(&p, &bad, 80.0)
            .unwrap_err()
            .to_string()
            .contains("n_max")
    );
    let mut bad = road;
    bad.bandpass = Some(MovingAverageBandPass {
        short_m: 10.0,
        long_m: 5.0,
    });
    let e = evaluate(&p, &bad, 80.0).unwrap_err().to_string();
    assert!(e.contains("long wavelength") && e.contains("10"), "{e}");
    assert!(
        evaluate(&p, &road, 500.0)
            .unwrap_err()
            .to_string()
            .contains("speed")
    );
    // A model built for one band refuses a road with another.
    let m = SpectralModel::new(&p, &road, 80.0, &GridSettings::default()).unwrap();
    let e = m
        .response(&SpectralRoad::class(RoadClass::A))
        .unwrap_err()
        .to_string();
    assert!(e.contains("the band it was built for"), "{e}");
    // The same band at another level is fine and scales as √Gd(n0).
    let a = m.response(&road).unwrap();
    let b = m
        .response(&road.with_level(4.0 * road.gd_n0_m3, 2.0))
        .unwrap();
    assert!(rel(b.aw_m_s2, 2.0 * a.aw_m_s2) < 1e-12);
    assert!(rel(b.dlc_rear, 2.0 * a.dlc_rear) < 1e-12);
}

#[test]
fn lift_off_probability_is_the_gaussian_tail_beyond_the_static_load() {
    use busdyn_core::freq::spectral::lift_off_probability;
    // P(Z_dyn < −Z_st) = Φ(−1/DLC); standard normal table: Φ(−2) = 0.0227501, Φ(−1) = 0.1586553,
    // Φ(−3) = 0.0013499, Φ(−5) = 2.8665e-7.
    for (dlc, p) in [
        (0.5, 0.022_750_131_948_179),
        (1.0, 0.158_655_253_931_457),
        (1.0 / 3.0, 0.001_349_898_031_630),
        (0.2, 2.866_515_718_791_9e-7),
    ] {
        let got = lift_off_probability(dlc);
        assert!(rel(got, p) < 1e-9, "DLC {dlc}: {got} vs {p}");
    }
    assert_eq!(lift_off_probability(0.0), 0.0);
    // A very rough road: the tail tends to one half.
    assert!((lift_off_probability(1e6) - 0.5).abs() < 1e-6);
}

#[test]
fn spectral_route_warns_where_the_linear_model_no_longer_holds() {
    // The example: class E at 80 km/h gives DLC 0.71 (P ≈ 8 %) with a comfort label.
    let e = evaluate(
        &BusParams::ik301(),
        &SpectralRoad::class(RoadClass::E),
        80.0,
    )
    .unwrap();
    assert!(e.dlc_front > 0.6, "{}", e.dlc_front);
    assert_eq!(e.warnings.len(), 2, "{:?}", e.warnings);
    assert!(
        e.warnings[0].starts_with("front tyre") && e.warnings[1].starts_with("rear tyre"),
        "{:?}",
        e.warnings
    );
    assert!(e.warnings[0].contains("linear model no longer holds"));
    let json = serde_json::to_value(&e).unwrap();
    assert_eq!(json["warnings"].as_array().unwrap().len(), 2);
    assert!(json["lift_off_probability"][0].as_f64().unwrap() > 0.05);
    // Class C: DLC 0.18, P = Φ(−5.6) ≈ 1e-8: no warning.
    let c = evaluate(
        &BusParams::ik301(),
        &SpectralRoad::class(RoadClass::C),
        80.0,
    )
    .unwrap();
    assert!(c.warnings.is_empty(), "{:?}", c.warnings);
    assert!(c.lift_off_probability[0] < 1e-6);
}

#[test]
fn road_fit_to_an_impossible_dlc_is_not_reported_without_the_warning() {
    use busdyn_core::freq::{RoadFitConfig, fit_road, parse_targets};
    let r = fit_road(
        &BusParams::ik301(),
        &parse_targets("dlc_front=5").unwrap(),
        &RoadFitConfig::default(),
    )
    .unwrap();
    assert!(r.rms_log_residual < 1e-6);
    assert!(
        r.warnings.iter().any(|w| w.starts_with("front tyre")),
        "{:?}",
        r.warnings
    );
    assert_eq!(r.warnings, r.response.warnings);
    // The paper's nominal figures fit a good road without a warning.
    let ok = fit_road(
        &BusParams::ik301(),
        &parse_targets("aw=0.418,dlc_front=0.074,dlc_rear=0.070").unwrap(),
        &RoadFitConfig::default(),
    )
    .unwrap();
    assert!(ok.warnings.is_empty(), "{:?}", ok.warnings);
}
