//! IRI against published test vectors: the Sayers/E1926 step matrices (as tabulated in the
//! R package rroad), the WTP-46 triangular-bump running IRI (World Bank Technical Paper 46,
//! pp. 41–42), the closed-form steady-state IRI of sinusoids from the Golden Car's transfer
//! function, and the properties of the index (linearity, invariance, segments, ISO roads).

use std::f64::consts::PI;

use busdyn_core::road::{
    GOLDEN_CAR_C, GOLDEN_CAR_K1, GOLDEN_CAR_K2, GOLDEN_CAR_MU, IRI_SPEED_M_S, IriInit, IriSteps,
    Iso8608, Profile, ProfileIri, RoadClass, golden_car_matrices, iri_m_km, prefilter_points,
};
use realfft::num_complex::Complex;

#[test]
fn step_matrices_match_the_tabulated_sayers_values() {
    // Sayers (1995) / ASTM E1926 tables for dx = 0.25 m and 0.1 m, as copied in rroad.
    #[rustfmt::skip]
    let st025: [[f64; 4]; 4] = [
        [0.9966071, 0.01091514, -0.002083274, 0.0003190145],
        [-0.5563044, 0.9438768, -0.8324718, 0.05064701],
        [0.02153176, 0.002126763, 0.7508714, 0.008221888],
        [3.335013, 0.3376467, -39.12762, 0.4347564],
    ];
    // PR[0] is tabulated as 0.005476107 (0.25 m) and 3.793992e-4 (0.1 m); double-precision
    // series give 0.0054762056 and 3.7967684e-4. PR[0] = Σ_j (A⁻¹)_{0j}·((ST − I)B)_j cancels
    // heavily, and the tables' values carry single-precision round-off there, so PR[0] is
    // checked by the Taylor-series test below instead.
    let pr025: [f64; 4] = [f64::NAN, 1.388776, 0.2275968, 35.79262];
    #[rustfmt::skip]
    let st010: [[f64; 4]; 4] = [
        [0.9994014, 4.442351e-3, 2.188854e-4, 5.72179e-5],
        [-0.2570548, 0.975036, 7.966216e-3, 2.458427e-2],
        [3.960378e-3, 3.814527e-4, 0.9548048, 4.055587e-3],
        [1.687312, 0.1638951, -19.34264, 0.7948701],
    ];
    let pr010: [f64; 4] = [f64::NAN, 0.2490886, 4.123478e-2, 17.65532];
    for (dx, st_t, pr_t) in [(0.25, st025, pr025), (0.1, st010, pr010)] {
        let (st, pr) = golden_car_matrices(dx);
        for i in 0..4 {
            for j in 0..4 {
                // Seven significant figures in the table (and ≤ 1e-8 absolute for small entries).
                let tol = (6e-7 * st_t[i][j].abs()).max(1e-8);
                assert!(
                    (st[(i, j)] - st_t[i][j]).abs() <= tol,
                    "dx {dx} ST[{i}][{j}] = {} vs {}",
                    st[(i, j)],
                    st_t[i][j]
                );
            }
            assert!(
                pr_t[i].is_nan() || (pr[i] - pr_t[i]).abs() <= (6e-7 * pr_t[i].abs()).max(1e-8),
                "dx {dx} PR[{i}] = {} vs {}",
                pr[i],
                pr_t[i]
            );
        }
    }
}

#[test]
fn step_matrices_match_their_taylor_series() {
    // Second method: ST = Σ (AΔt)^k/k!, PR = Σ A^k B Δt^{k+1}/(k+1)! (no inverse, no expm).
    let (k1, k2, c, mu) = (GOLDEN_CAR_K1, GOLDEN_CAR_K2, GOLDEN_CAR_C, GOLDEN_CAR_MU);
    #[rustfmt::skip]
    let a = [
        [0.0, 1.0, 0.0, 0.0],
        [-k2, -c, k2, c],
        [0.0, 0.0, 0.0, 1.0],
        [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu],
    ];
    for dx in [0.025, 0.1, 0.25, 0.3048] {
        let dt = dx / IRI_SPEED_M_S;
        let mut term = [[0.0f64; 4]; 4];
        (0..4).for_each(|i| term[i][i] = 1.0);
        let mut st = term;
        let mut tb = [0.0, 0.0, 0.0, k1 / mu * dt];
        let mut pr = tb;
        for k in 1..60 {
            let mut nt = [[0.0; 4]; 4];
            let mut nb = [0.0; 4];
            for i in 0..4 {
                for l in 0..4 {
                    for j in 0..4 {
                        nt[i][j] += a[i][l] * term[l][j] * dt / k as f64;
                    }
                    nb[i] += a[i][l] * tb[l] * dt / (k + 1) as f64;
                }
            }
            term = nt;
            tb = nb;
            for i in 0..4 {
                pr[i] += tb[i];
                for j in 0..4 {
                    st[i][j] += term[i][j];
                }
            }
        }
        let (st_e, pr_e) = golden_car_matrices(dx);
        for i in 0..4 {
            assert!(
                (pr_e[i] - pr[i]).abs() < 1e-12 * pr[i].abs().max(1.0),
                "dx {dx} PR[{i}]"
            );
            for j in 0..4 {
                assert!((st_e[(i, j)] - st[i][j]).abs() < 1e-12 * st[i][j].abs().max(1.0));
            }
        }
    }
}

#[test]
fn prefilter_base_follows_the_astm_rule() {
    // (dx, K) from the E1926 rule K = max(2, int(0.25/dx + 0.5) + 1), incl. 0.1 -> 4 (0.30 m).
    for (dx, k) in [
        (0.01, 26),
        (0.025, 11),
        (0.0254, 11),
        (0.05, 6),
        (0.0762, 4),
        (0.1, 4),
        (0.125, 3),
        (0.15, 3),
        (0.1524, 3),
        (0.2, 2),
        (0.25, 2),
        (0.3048, 2),
    ] {
        assert_eq!(prefilter_points(dx), k, "dx {dx}");
    }
}

use crate::common::wtp46_bump;

#[test]
fn wtp46_triangular_bump_running_iri() {
    // WTP-46 pp. 41–42: running IRI (m/km) at x = 0.25, 0.5, …, 30 m.
    #[rustfmt::skip]
    let table = [
        0.0, 0.00000, 0.00000, 0.00000, 0.44424, 1.46822, 2.70319, 3.77380, 4.47956, 4.80554,
        4.85232, 4.75180, 4.50642, 4.93081, 5.76800, 6.65620, 7.33478, 7.71431, 7.84294, 7.82931,
        7.66730, 7.32857, 7.13737, 7.01181, 6.87758, 6.70672, 6.50858, 6.30880, 6.13016, 5.98287,
        5.86438, 5.76496, 5.67420, 5.58524, 5.49579, 5.40684, 5.32053, 5.23842, 5.16077, 5.08670,
        5.01486, 4.94401, 4.87342, 4.80283, 4.73234, 4.66210, 4.59221, 4.52266, 4.45334, 4.38411,
        4.31490, 4.24570, 4.17656, 4.10756, 4.03881, 3.97038, 3.90236, 3.83534, 3.77234, 3.71304,
        3.65716, 3.60441, 3.55451, 3.50722, 3.46229, 3.41949, 3.37863, 3.33949, 3.30192, 3.26572,
        3.23075, 3.19687, 3.16394, 3.13184, 3.10047, 3.06972, 3.03952, 3.00978, 2.98043, 2.95143,
        2.92270, 2.89423, 2.86596, 2.83786, 2.80993, 2.78213, 2.75446, 2.72691, 2.69948, 2.67216,
        2.64496, 2.61790, 2.59097, 2.56419, 2.53757, 2.51114, 2.48561, 2.46093, 2.43705, 2.41392,
        2.39149, 2.36972, 2.34856, 2.32798, 2.30793, 2.28837, 2.26927, 2.25059, 2.23231, 2.21438,
        2.19678, 2.17949, 2.16247, 2.14572, 2.12920, 2.11289, 2.09679, 2.08087, 2.06513, 2.04955,
    ];
    let steps = IriSteps::compute(&wtp46_bump(), 0.25, IriInit::Astm).unwrap();
    let running = steps.running_m_km();
    assert_eq!(running.len(), table.len());
    for (i, (got, want)) in running.iter().zip(table).enumerate() {
        assert!(
            (got - want).abs() < 1e-5,
            "x = {} m: {got:.6} vs {want}",
            0.25 * (i + 1) as f64
        );
    }
    assert!((steps.iri_m_km() - 2.04955).abs() < 1e-5);
    // A 5 m profile (the 11 m point falls back to the last point, y = 0): 7.82931.
    let short = iri_m_km(&wtp46_bump()[..=20], 0.25).unwrap();
    assert!((short - 7.82931).abs() < 1e-5, "{short}");
}

/// Golden Car suspension-stroke response to elevation at wavelength λ (closed form from the
/// equations of motion): H(s) = −k1 s² / (μ s⁴ + (1+μ)c s³ + (k1+(1+μ)k2) s² + k1 c s + k1 k2),
/// s = j2πV/λ; for a slope input the rectified-slope gain is |H|.
fn golden_car_gain(lambda: f64) -> f64 {
    let (k1, k2, c, mu) = (GOLDEN_CAR_K1, GOLDEN_CAR_K2, GOLDEN_CAR_C, GOLDEN_CAR_MU);
    let s = Complex::new(0.0, 2.0 * PI * IRI_SPEED_M_S / lambda);
    let den = s.powi(4) * mu
        + s.powi(3) * ((1.0 + mu) * c)
        + s * s * (k1 + (1.0 + mu) * k2)
        + s * (k1 * c)
        + k1 * k2;
    (-(s * s) * k1 / den).norm()
}

#[test]
fn golden_car_gain_closed_form_matches_published_values() {
    // Independent check of the helper itself: |H| from the IRI literature's gain table.
    for (lambda, h) in [(1.0, 0.2731), (2.0, 1.5335), (5.0, 1.1697), (15.0, 1.5273)] {
        assert!((golden_car_gain(lambda) - h).abs() < 1e-4, "λ {lambda}");
    }
}

#[test]
fn sinusoids_give_the_analytic_steady_state_iri() {
    // IRI = 4a·|H(λ)|·|sinc(B/λ)|/λ (mean |slope| of the sine through the Golden Car and the
    // pre-filter base B), on 2 km profiles with the first 200 m discarded; 0.5 % as the
    // discretisation allows at dx ≤ 0.05 (road-profile literature: 0.9971 at λ = 5 m).
    for (a, lambda, dx) in [
        (1.07e-3, 5.0, 0.05),
        (2.116e-3, 11.111, 0.05),
        (0.92e-3, 1.0, 0.025),
        (1.0e-3, 15.0, 0.1),
        (1.0e-3, 30.0, 0.05),
    ] {
        let n = (2000.0 / dx) as usize + 1;
        let y: Vec<f64> = (0..n)
            .map(|i| a * (2.0 * PI * i as f64 * dx / lambda).sin())
            .collect();
        let steps = IriSteps::compute(&y, dx, IriInit::Astm).unwrap();
        let skip = (200.0 / dx) as usize;
        let tail = &steps.rectified[skip..];
        let got = 1000.0 * tail.iter().sum::<f64>() / tail.len() as f64;
        let b = steps.base_m;
        let sinc = (PI * b / lambda).sin() / (PI * b / lambda);
        let want = 1000.0 * 4.0 * a * golden_car_gain(lambda) * sinc.abs() / lambda;
        assert!(
            (got - want).abs() < 5e-3 * want,
            "a {a}, λ {lambda}, dx {dx}: {got:.5} vs {want:.5}"
        );
    }
}

#[test]
fn iri_properties() {
    let dx = 0.05;
    let road = Iso8608::class(RoadClass::B, 400.0, dx, 5)
        .generate()
        .unwrap();
    let y = &road.elevation_m;
    let base = iri_m_km(y, dx).unwrap();
    assert!(base > 1.0);
    // Flat and constant grade: exactly zero ([s, 0, s, 0] is a fixed point of the step).
    assert_eq!(iri_m_km(&vec![0.3; 1000], dx).unwrap(), 0.0);
    let grade: Vec<f64> = (0..1000).map(|i| 0.02 * i as f64 * dx).collect();
    assert!(iri_m_km(&grade, dx).unwrap() < 1e-9);
    // Offset and linear trend invariance; linearity |k|.
    let shifted: Vec<f64> = y
        .iter()
        .enumerate()
        .map(|(i, v)| v + 5.0 + 0.03 * i as f64 * dx)
        .collect();
    assert!((iri_m_km(&shifted, dx).unwrap() - base).abs() < 1e-9 * base.max(1.0) + 1e-9);
    let scaled: Vec<f64> = y.iter().map(|v| -3.0 * v).collect();
    assert!((iri_m_km(&scaled, dx).unwrap() - 3.0 * base).abs() < 1e-9 * base);
    // Segments: the step-weighted mean of the segment IRIs is the whole-profile IRI; the state
    // carries across boundaries (so it differs from restarting each segment).
    let steps = IriSteps::compute(y, dx, IriInit::Astm).unwrap();
    let segs = steps.segments(0.0, 20.0).unwrap();
    assert_eq!(segs.len(), 20);
    assert_eq!((segs[0].start_m, segs[0].end_m), (0.0, 20.0));
    assert!((segs[19].end_m - 400.0).abs() < 1e-9);
    let per_seg = (20.0 / dx) as usize;
    let n_steps = steps.rectified.len();
    let weighted: f64 = segs
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let count = per_seg.min(n_steps - k * per_seg);
            s.iri_m_km * count as f64
        })
        .sum::<f64>()
        / n_steps as f64;
    assert!((weighted - base).abs() < 1e-9 * base);
    let restarted = iri_m_km(&y[400..801], dx).unwrap();
    assert!((restarted - segs[1].iri_m_km).abs() > 1e-6);
}

#[test]
fn iso_class_roads_give_the_random_vibration_iri() {
    // Class A at the geometric mean: IRI = 0.543·sqrt(Gd(n0)/1e-6 m³) = 2.17 m/km (random-
    // vibration theory with the 250 mm filter; Monte Carlo 2.173 ± 0.006); class B twice that.
    let mut sum = 0.0;
    for seed in 1..=3 {
        let p = Iso8608::class(RoadClass::A, 4000.0, 0.05, seed)
            .generate()
            .unwrap();
        sum += iri_m_km(&p.elevation_m, 0.05).unwrap();
    }
    let a = sum / 3.0;
    assert!((a - 2.17).abs() < 0.05, "class A IRI {a}");
    let p = Iso8608::class(RoadClass::B, 4000.0, 0.05, 1)
        .generate()
        .unwrap();
    let b = iri_m_km(&p.elevation_m, 0.05).unwrap();
    assert!((b - 4.34).abs() < 0.1, "class B IRI {b}");
}

#[test]
fn two_tracks_give_mri_and_hri() {
    let x: Vec<f64> = (0..4001).map(|i| i as f64 * 0.05).collect();
    let l: Vec<f64> = x
        .iter()
        .map(|v| 1e-3 * (2.0 * PI * v / 5.0).sin())
        .collect();
    let r: Vec<f64> = x
        .iter()
        .map(|v| 2e-3 * (2.0 * PI * v / 5.0).sin())
        .collect();
    let p = Profile::two_track(x, l.clone(), r.clone(), "lr").unwrap();
    let iri = ProfileIri::of(&p, Some(50.0)).unwrap();
    let (il, ir) = (iri_m_km(&l, 0.05).unwrap(), iri_m_km(&r, 0.05).unwrap());
    assert_eq!(iri.iri_left_m_km, Some(il));
    assert_eq!(iri.iri_right_m_km, Some(ir));
    assert_eq!(iri.mri_m_km, Some(0.5 * (il + ir)));
    // In phase: the average track is 1.5 mm, and the IRI is linear in amplitude.
    let hri = iri.hri_m_km.unwrap();
    assert!(
        (hri - 0.75 * ir).abs() < 1e-9 * ir,
        "{hri} vs {}",
        0.75 * ir
    );
    assert_eq!(iri.segments.len(), 4);
    let s = iri.segments[2];
    assert_eq!(
        s.mri_m_km,
        Some(0.5 * (s.iri_left_m_km.unwrap() + s.iri_right_m_km.unwrap()))
    );
    let single = Profile::new(p.distance_m.clone(), l, "l").unwrap();
    let iri = ProfileIri::of(&single, None).unwrap();
    assert!(iri.mri_m_km.is_none() && iri.hri_m_km.is_none() && iri.segments.is_empty());
}

#[test]
fn bad_iri_inputs_are_rejected() {
    let e = iri_m_km(&[0.0; 100], 0.5).unwrap_err().to_string();
    assert!(e.contains("0.5") && e.contains("0.3048"), "{e}");
    assert!(iri_m_km(&[0.0; 100], 0.0).is_err());
    assert!(iri_m_km(&[0.0; 100], f64::NAN).is_err());
    let e = iri_m_km(&[0.0; 3], 0.05).unwrap_err().to_string();
    assert!(e.contains("at least 6 points"), "{e}");
    let e = iri_m_km(&[0.0, f64::INFINITY, 0.0, 0.0], 0.25)
        .unwrap_err()
        .to_string();
    assert!(e.contains("elevation 1"), "{e}");
    let steps = IriSteps::compute(&[0.0; 100], 0.1, IriInit::Astm).unwrap();
    assert!(steps.segments(0.0, 0.01).is_err());
    assert!(steps.segments(0.0, f64::INFINITY).is_err());
    let uneven = Profile::new(vec![0.0, 0.1, 0.3, 0.4], vec![0.0; 4], "uneven").unwrap();
    let e = ProfileIri::of(&uneven, None).unwrap_err().to_string();
    assert!(e.contains("uneven") && e.contains("resample"), "{e}");
}
