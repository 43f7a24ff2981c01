//! Modal analysis (faer) against independent references: the model specification's reference
//! eigenvalues and undamped frequencies of the IK-301 (computed independently of busdyn),
//! nalgebra's Schur eigenvalues as a second method, the golden quarter car of the IRI (World Bank
//! WTP-46; published eigenvalues and its closed-form characteristic polynomial), and the EU
//! road-friendly criteria (Directive 96/53/EC Annex II).

use busdyn_core::BusParams;
use busdyn_core::freq::eigen::decompose;
use busdyn_core::freq::modal::{ROAD_FRIENDLY_MAX_HZ, ROAD_FRIENDLY_MIN_DAMPING, modes};
use busdyn_core::model::Model;
use nalgebra::{Complex, SMatrix};

/// Reference eigenvalues of the IK-301 state matrix from the model specification, 1/s, four
/// significant figures.
const REFERENCE_EIGENVALUES: [(f64, f64); 7] = [
    (-86.72, 0.0),
    (-18.45, 0.0),
    (-34.44, 43.81),
    (-15.64, 25.42),
    (-7.309, 6.363),
    (-4.056, 5.943),
    (-3.255, 7.565),
];

#[test]
fn faer_eigenvalues_match_design_reference_and_nalgebra() {
    let model = Model::new(&BusParams::ik301()).unwrap();
    let eig = decompose(&model.a).unwrap();
    let got: Vec<Complex<f64>> = eig.values.iter().copied().collect();
    // Four significant figures: half a unit in the last printed digit of each part.
    let half_ulp = |v: f64| {
        if v == 0.0 {
            1e-9
        } else {
            0.5 * 10f64.powi(v.abs().log10().floor() as i32 - 3) * (1.0 + 1e-9)
        }
    };
    for (re, im) in REFERENCE_EIGENVALUES {
        for sign in [1.0, -1.0] {
            let want = Complex::new(re, sign * im);
            let hit = got.iter().any(|g| {
                (g.re - want.re).abs() <= half_ulp(re) && (g.im - want.im).abs() <= half_ulp(im)
            });
            assert!(hit, "{want} (4 s.f.) not in {got:?}");
        }
    }
    // Second method: nalgebra's Schur eigenvalues, to round-off.
    let mut schur: Vec<Complex<f64>> = model.a.complex_eigenvalues().iter().copied().collect();
    for g in &got {
        let (k, d) = schur
            .iter()
            .enumerate()
            .map(|(k, s)| (k, (s - g).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(d < 1e-9 * g.norm().max(1.0), "{g} vs Schur {:?}", schur[k]);
        schur.remove(k);
    }
    // A v = λ v for every eigenvector (12×12, unit vectors).
    let ac = model.a.map(|v| Complex::new(v, 0.0));
    let res = ac * eig.vectors - eig.vectors * SMatrix::from_diagonal(&eig.values);
    assert!(
        res.norm() < 1e-10 * model.a.norm(),
        "residual {}",
        res.norm()
    );
}

#[test]
fn modes_list_each_pair_once_sorted_with_consistent_figures() {
    let m = modes(&BusParams::ik301()).unwrap();
    // 5 conjugate pairs + 2 real eigenvalues (the overdamped front axle).
    assert_eq!(m.modes.len(), 7);
    assert!(
        m.modes
            .windows(2)
            .all(|w| w[0].natural_hz <= w[1].natural_hz)
    );
    for md in &m.modes {
        let lam = Complex::new(md.eigenvalue_re, md.eigenvalue_im);
        let two_pi = 2.0 * std::f64::consts::PI;
        assert!((md.natural_hz - lam.norm() / two_pi).abs() < 1e-12);
        assert!((md.damped_hz - md.eigenvalue_im / two_pi).abs() < 1e-12);
        assert!((md.damping_ratio - (-md.eigenvalue_re / lam.norm())).abs() < 1e-12);
        // Shapes: dominant coordinate normalised to 1∠0, energy shares summing to one.
        let total: f64 = md.shape.iter().map(|s| s.energy_fraction).sum();
        assert!((total - 1.0).abs() < 1e-12);
        let dom = md
            .shape
            .iter()
            .max_by(|a, b| a.energy_fraction.total_cmp(&b.energy_fraction))
            .unwrap();
        assert!((dom.magnitude - 1.0).abs() < 1e-12 && dom.phase_deg.abs() < 1e-9);
    }
    // Each eigenvalue of the reference appears (one of each pair).
    for (re, im) in REFERENCE_EIGENVALUES {
        assert!(
            m.modes
                .iter()
                .any(|md| (md.eigenvalue_re - re).abs() < 0.01
                    && (md.eigenvalue_im - im).abs() < 0.01),
            "{re} + {im}j missing"
        );
    }
    // The specification's undamped natural frequencies from Kφ = ω²Mφ, Hz.
    let want = [1.008, 1.080, 1.287, 5.218, 8.946, 9.490];
    for (g, w) in m.undamped_hz.iter().zip(want) {
        assert!((g - w).abs() < 6e-4, "{:?} vs {want:?}", m.undamped_hz);
    }
}

#[test]
fn axle_hop_and_seat_modes_are_named_after_closed_form_single_mass_estimates() {
    // With the body and driver held still, the rear axle is a single mass m_ra on c_ra + c_rt,
    // damped by b_ra + b_rt: λ = −b/2m ± j√(k/m − (b/2m)²). The coupled mode called "rear axle
    // hop" must lie near it (coupling shifts it by a few per cent), and likewise the seat mass
    // m_s on c_c + c_s with b_c + b_s.
    let p = BusParams::ik301();
    let m = modes(&p).unwrap();
    let single = |mass: f64, k: f64, b: f64| {
        let s = b / (2.0 * mass);
        Complex::new(-s, (k / mass - s * s).sqrt())
    };
    for (name, est) in [
        (
            "rear axle hop",
            single(p.m_ra, p.c_ra + p.c_rt, p.b_ra + p.b_rt),
        ),
        ("seat", single(p.m_s, p.c_c + p.c_s, p.b_c + p.b_s)),
    ] {
        let md = m.modes.iter().find(|x| x.dominant_dof == name).unwrap();
        let got = Complex::new(md.eigenvalue_re, md.eigenvalue_im);
        assert!(
            (got - est).norm() < 0.15 * est.norm(),
            "{name}: {got} vs single-mass {est}"
        );
    }
    // The front axle is overdamped in the coupled model: its mode is the fast real eigenvalue,
    // near −(b_fa + b_ft)/m_fa (damper-dominated limit).
    let fa = m
        .modes
        .iter()
        .find(|x| x.dominant_dof == "front axle hop")
        .unwrap();
    assert_eq!(fa.eigenvalue_im, 0.0);
    let est = -(p.b_fa + p.b_ft) / p.m_fa;
    assert!(
        (fa.eigenvalue_re - est).abs() < 0.25 * est.abs(),
        "{} vs {est}",
        fa.eigenvalue_re
    );
}

#[test]
fn golden_quarter_car_matches_published_eigenvalues_and_its_characteristic_polynomial() {
    // IRI golden car (World Bank WTP-46; ASTM E1926), per unit sprung mass: k1 = 653 s⁻²,
    // k2 = 63.3 s⁻², c = 6.0 s⁻¹, μ = 0.15; state [z_s, ż_s, z_u, ż_u].
    let (k1, k2, c, mu) = (653.0, 63.3, 6.0, 0.15);
    #[rustfmt::skip]
    let a = SMatrix::<f64, 4, 4>::new(
        0.0, 1.0, 0.0, 0.0,
        -k2, -c, k2, c,
        0.0, 0.0, 0.0, 1.0,
        k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu,
    );
    let eig = decompose(&a).unwrap();
    // Published eigenvalues: −2.590 ± 7.323j (body), −20.41 ± 64.42j (wheel hop).
    for want in [
        Complex::new(-2.590, 7.323),
        Complex::new(-2.590, -7.323),
        Complex::new(-20.41, 64.42),
        Complex::new(-20.41, -64.42),
    ] {
        let best = eig
            .values
            .iter()
            .map(|g| (g - want).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(best < 0.01, "{want}: {:?}", eig.values);
    }
    // Closed form: the eigenvalues are the roots of
    // μ s⁴ + (1+μ) c s³ + (k1 + (1+μ) k2) s² + k1 c s + k1 k2.
    for s in eig.values.iter() {
        let p = mu * s.powi(4)
            + (1.0 + mu) * c * s.powi(3)
            + (k1 + (1.0 + mu) * k2) * s.powi(2)
            + k1 * c * s
            + k1 * k2;
        let scale = mu * s.norm().powi(4) + k1 * k2;
        assert!(p.norm() < 1e-12 * scale, "p({s}) = {p}");
    }
    // Body mode: ζ = 2.590/|λ| = 0.333, damped 7.323/2π = 1.166 Hz (road.md: 1.166 Hz).
    let body = eig
        .values
        .iter()
        .find(|v| v.im > 0.0 && v.im < 20.0)
        .unwrap();
    assert!((body.im / (2.0 * std::f64::consts::PI) - 1.1655).abs() < 1e-3);
    assert!((-body.re / body.norm() - 0.3335).abs() < 1e-3);
}

#[test]
fn road_friendly_criteria_follow_the_body_bounce_mode() {
    let m = modes(&BusParams::ik301()).unwrap();
    let rf = &m.road_friendly;
    // The verdict is taken on the oscillating mode with most body-heave energy.
    let bounce = m
        .modes
        .iter()
        .filter(|x| x.damped_hz > 0.0)
        .max_by(|a, b| {
            a.shape[2]
                .energy_fraction
                .total_cmp(&b.shape[2].energy_fraction)
        })
        .unwrap();
    assert_eq!(bounce.dominant_dof, "body bounce");
    assert_eq!(rf.body_bounce_hz, bounce.damped_hz);
    assert_eq!(rf.body_bounce_damping_ratio, bounce.damping_ratio);
    assert!(
        rf.frequency_ok && rf.damping_ok && rf.road_friendly,
        "{rf:?}"
    );
    assert_eq!(rf.max_frequency_hz, 2.0);
    assert_eq!(rf.min_damping_ratio, 0.20);

    // A tenth of the suspension damping: the bounce mode is under-damped (ζ < 20 %).
    let mut soft = BusParams::ik301();
    soft.b_fa *= 0.1;
    soft.b_ra *= 0.1;
    let rf = modes(&soft).unwrap().road_friendly;
    assert!(
        rf.body_bounce_damping_ratio < ROAD_FRIENDLY_MIN_DAMPING,
        "{rf:?}"
    );
    assert!(!rf.damping_ok && !rf.road_friendly);
    // Five times the spring stiffness: the sprung mass on its springs in series with the tyres,
    // √(Σ k_series/m)/2π, is then above 2 Hz, and so is the coupled bounce mode.
    let mut stiff = BusParams::ik301();
    stiff.c_fa *= 5.0;
    stiff.c_ra *= 5.0;
    let series = |a: f64, b: f64| a * b / (a + b);
    let est = ((series(stiff.c_fa, stiff.c_ft) + series(stiff.c_ra, stiff.c_rt)) / stiff.m).sqrt()
        / (2.0 * std::f64::consts::PI);
    assert!(est > ROAD_FRIENDLY_MAX_HZ);
    let rf = modes(&stiff).unwrap().road_friendly;
    assert!(rf.body_bounce_hz > ROAD_FRIENDLY_MAX_HZ, "{rf:?}");
    assert!(!rf.frequency_ok && !rf.road_friendly);
}

#[test]
fn modes_reject_invalid_parameters() {
    let mut p = BusParams::ik301();
    p.m = -1.0;
    let e = modes(&p).unwrap_err().to_string();
    assert!(e.contains("parameter m") && e.contains("positive"), "{e}");
}

#[test]
fn numerically_meaningless_parameters_are_refused_with_the_reason() {
    use busdyn_core::freq::eigen::state_eigen;
    use busdyn_core::freq::frf::frf;
    use busdyn_core::model::MAX_CONDITION;
    use busdyn_core::{RunConfig, road, simulate};
    // The IK-301's masses span 30 kg (seat) to 150 000 kg m² (J_y): condition 5 000.
    let ik = BusParams::ik301();
    assert_eq!(ik.j_y / ik.m_s, 5000.0);
    assert!(Model::new(&ik).is_ok() && 5000.0 < MAX_CONDITION);
    // The examples: m = 1e-300 gave positive real parts and damping -100 %, m = 1e300
    // named every mode body bounce; frf exited 0.
    for m in [1e-300, 1e300] {
        let p = BusParams { m, ..ik };
        for e in [
            modes(&p).unwrap_err().to_string(),
            frf(&p, 80.0, &[1.0, 10.0]).unwrap_err().to_string(),
            simulate(&p.into(), road::default_road(), &RunConfig::default())
                .unwrap_err()
                .to_string(),
        ] {
            assert!(
                e.contains(&format!("m = {m:e}")) && e.contains("numerically meaningless"),
                "{e}"
            );
        }
    }
    // A stiffness 10^-300 of the others: the condition of K.
    let p = BusParams { c_fa: 1e-300, ..ik };
    let e = modes(&p).unwrap_err().to_string();
    assert!(
        e.contains("c_fa = 1e-300") && e.contains("condition of K"),
        "{e}"
    );
    // Unusual but meaningful: a 1 kg driver (condition 1.5e5) still has its modes.
    let light = modes(&BusParams { m_d: 1.0, ..ik }).unwrap();
    assert!(light.modes.iter().all(|m| m.eigenvalue_re < 0.0));
    // A state matrix with a growing mode (the damping block's sign flipped: negative damping,
    // which no passive model has) is refused wherever eigenvalues are taken.
    let mut model = Model::new(&ik).unwrap();
    for i in 6..12 {
        for j in 6..12 {
            model.a[(i, j)] = -model.a[(i, j)];
        }
    }
    let e = state_eigen(&model).unwrap_err().to_string();
    assert!(e.contains("positive real part"), "{e}");
}

#[test]
fn a_damping_that_dwarfs_the_springs_is_refused() {
    // The IK-301's spread: its strongest damping rate over its slowest undamped frequency
    // (1.008 Hz, busdyn modes' undamped list) is small.
    let ik = BusParams::ik301();
    let model = Model::new(&ik).unwrap();
    let w_min = 2.0 * std::f64::consts::PI * model.natural_frequencies_hz()[0];
    assert!(
        (w_min / (2.0 * std::f64::consts::PI) - 1.008).abs() < 1e-3,
        "{w_min}"
    );
    // b_fa/m_fa bounds the front axle's damping rate from below: 107 1/s.
    assert!(ik.b_fa / ik.m_fa / w_min < 100.0);
    // b_fa = 1e300 N s/m printed overdamped driver modes and an empty shape.
    let e = modes(&BusParams { b_fa: 1e300, ..ik })
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("time-scale spread") && e.contains("meaningless"),
        "{e}"
    );
    // Ten times the damping is still a model.
    let b = BusParams {
        b_fa: 10.0 * ik.b_fa,
        ..ik
    };
    assert!(modes(&b).is_ok());
}
