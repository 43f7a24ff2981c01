//! The 6-DoF model against independent references: the paper's equations (1)–(6) typed in by
//! hand (with the two corrections of docs/model.md, "Corrections to the paper"), the static loads,
//! natural frequencies and state-matrix eigenvalues of docs/model.md (worked out by hand and
//! recomputed outside busdyn from the typed equations), and the physics of a flat road and a
//! constant lift.

use busdyn_core::model::{Input, Mat6, Model, State, dof};
use busdyn_core::road::Profile;
use busdyn_core::{BusParams, InitialState, RunConfig, simulate};

fn nominal() -> Model {
    Model::new(&BusParams::ik301()).unwrap()
}

/// K and C written term by term from the paper's eqs. (1)–(6), misprints corrected: in (2)
/// `−b_c ż` → `−b_c ż_d`; in (3) `−c_s z_ra` → `−c_ra z_ra`.
fn paper_matrices(p: &BusParams) -> (Mat6, Mat6) {
    let (a, b, d) = (p.a, p.b, p.d);
    let k = |cc: f64, cs: f64, cfa: f64, cra: f64, cft: f64, crt: f64| {
        let mut m = Mat6::zeros();
        // (1) driver
        m[(0, 0)] = cc;
        m[(0, 1)] = -cc;
        // (2) seat
        m[(1, 1)] = cc + cs;
        m[(1, 0)] = -cc;
        m[(1, 2)] = -cs;
        m[(1, 3)] = -cs * d;
        // (3) body heave
        m[(2, 2)] = cs + cfa + cra;
        m[(2, 3)] = d * cs + a * cfa - b * cra;
        m[(2, 1)] = -cs;
        m[(2, 4)] = -cfa;
        m[(2, 5)] = -cra;
        // (4) pitch
        m[(3, 3)] = d * d * cs + a * a * cfa + b * b * cra;
        m[(3, 1)] = -d * cs;
        m[(3, 2)] = d * cs + a * cfa - b * cra;
        m[(3, 4)] = -a * cfa;
        m[(3, 5)] = b * cra;
        // (5) front axle
        m[(4, 4)] = cfa + cft;
        m[(4, 2)] = -cfa;
        m[(4, 3)] = -a * cfa;
        // (6) rear axle
        m[(5, 5)] = cra + crt;
        m[(5, 2)] = -cra;
        m[(5, 3)] = b * cra;
        m
    };
    (
        k(p.c_c, p.c_s, p.c_fa, p.c_ra, p.c_ft, p.c_rt),
        k(p.b_c, p.b_s, p.b_fa, p.b_ra, p.b_ft, p.b_rt),
    )
}

#[test]
fn link_assembly_reproduces_the_papers_corrected_equations() {
    let p = BusParams::ik301();
    let m = Model::new(&p).unwrap();
    let (k, c) = paper_matrices(&p);
    assert!(
        (m.stiffness - k).abs().max() <= 1e-9 * k.abs().max(),
        "K differs:\n{}\n{}",
        m.stiffness,
        k
    );
    assert!(
        (m.damping - c).abs().max() <= 1e-9 * c.abs().max(),
        "C differs"
    );
    // Road input: right-hand sides of (5) and (6).
    assert_eq!(m.input_stiffness[(4, 0)], p.c_ft);
    assert_eq!(m.input_stiffness[(5, 1)], p.c_rt);
    assert_eq!(m.input_damping[(4, 0)], p.b_ft);
    assert_eq!(m.input_damping[(5, 1)], p.b_rt);
    assert_eq!(m.input_stiffness.abs().sum(), p.c_ft + p.c_rt);
}

#[test]
fn matrices_are_symmetric_and_k_positive_definite() {
    let m = nominal();
    for mat in [m.mass, m.damping, m.stiffness] {
        assert!((mat - mat.transpose()).abs().max() == 0.0);
    }
    assert!(
        m.stiffness.cholesky().is_some(),
        "K must be positive definite"
    );
    assert!(m.mass.cholesky().is_some());
}

#[test]
fn static_loads_match_the_hand_calculation() {
    // Moment balance about the axles by hand (docs/model.md, "Static tyre loads"): 64 104.5 N and
    // 108 547.6 N; and they carry the whole weight.
    let m = nominal();
    assert!(
        (m.static_loads[0] - 64_104.5).abs() < 0.06,
        "{}",
        m.static_loads[0]
    );
    assert!(
        (m.static_loads[1] - 108_547.6).abs() < 0.06,
        "{}",
        m.static_loads[1]
    );
    let p = BusParams::ik301();
    let total = (p.m + p.m_fa + p.m_ra + p.m_d + p.m_s) * 9.81;
    assert!((m.static_loads[0] + m.static_loads[1] - total).abs() < 1e-6);
}

#[test]
fn natural_frequencies_match_reference_values() {
    // Undamped K φ = ω² M φ, by a Jacobi iteration on K and M typed from eqs. (1)–(6) outside
    // busdyn (docs/model.md, "Natural frequencies and eigenvalues").
    let expected = [1.008, 1.080, 1.287, 5.218, 8.946, 9.490];
    let f = nominal().natural_frequencies_hz();
    for (got, want) in f.iter().zip(expected) {
        assert!(
            (got - want).abs() <= 6e-4 * want,
            "natural frequencies {f:?} vs {expected:?}"
        );
    }
}

#[test]
fn state_matrix_eigenvalues_match_reference_values() {
    // Eigenvalues of the 12×12 state matrix (1/s), 4 significant figures: roots of
    // det(λ²M + λC + K) found outside busdyn (docs/model.md, "Natural frequencies and
    // eigenvalues").
    let want: [(f64, f64); 12] = [
        (-86.72, 0.0),
        (-34.44, -43.81),
        (-34.44, 43.81),
        (-18.45, 0.0),
        (-15.64, -25.42),
        (-15.64, 25.42),
        (-7.309, -6.363),
        (-7.309, 6.363),
        (-4.056, -5.943),
        (-4.056, 5.943),
        (-3.255, -7.565),
        (-3.255, 7.565),
    ];
    let got = nominal().eigenvalues();
    assert_eq!(got.len(), 12);
    for (w_re, w_im) in want {
        let best = got
            .iter()
            .map(|z| ((z.re - w_re).powi(2) + (z.im - w_im).powi(2)).sqrt())
            .fold(f64::INFINITY, f64::min);
        let scale = (w_re * w_re + w_im * w_im).sqrt();
        assert!(
            best <= 1e-3 * scale,
            "eigenvalue {w_re}{w_im:+}j not found in {got:?}"
        );
    }
}

fn flat(height: f64, length: f64) -> Profile {
    Profile::new(vec![0.0, length], vec![height, height], "flat").unwrap()
}

#[test]
fn flat_road_gives_identically_zero_response() {
    for solver in ["exact", "rk4", "dopri5"] {
        let mut run = RunConfig::default();
        run.solver.kind = solver.parse().unwrap();
        let sim = simulate(&BusParams::ik301().into(), &flat(0.0, 200.0), &run).unwrap();
        let r = &sim.response;
        for col in r.columns().iter().filter(|c| c.name != "t_s") {
            let expect_static =
                col.name.starts_with("tyre_load") || col.name.starts_with("contact_force");
            if !expect_static {
                assert!(
                    col.values.iter().all(|&v| v == 0.0),
                    "{} not zero",
                    col.name
                );
            }
        }
        assert!(
            r.tyre_load_n[0]
                .iter()
                .all(|&z| z == sim.model.static_loads[0])
        );
        let f_static = 70.0 * 9.81;
        assert!(
            r.contact_force_n
                .iter()
                .all(|&f| (f - f_static).abs() < 1e-9)
        );
    }
}

#[test]
fn a_lift_ahead_gives_rigid_body_lift_with_static_tyre_loads() {
    // The road rises by h (a 10 m ramp at 50-60 m) and stays there: long after the ramp the
    // bus stands on it lifted rigidly by h (K⁻¹ F_k [1, 1] = rigid heave, docs/model.md), pitch
    // back to zero, tyre loads static again.
    let h = 0.05;
    let road = Profile::new(vec![0.0, 50.0, 60.0, 1000.0], vec![0.0, 0.0, h, h], "lift").unwrap();
    let run = RunConfig {
        duration_s: 30.0,
        dt_s: 5e-3,
        ..RunConfig::default()
    };
    let sim = simulate(&BusParams::ik301().into(), &road, &run).unwrap();
    let r = &sim.response;
    let last = r.len() - 1;
    for j in [
        dof::DRIVER,
        dof::SEAT,
        dof::BODY,
        dof::FRONT_AXLE,
        dof::REAR_AXLE,
    ] {
        assert!(
            (r.displacement[j][last] - h).abs() < 1e-9,
            "dof {j}: {}",
            r.displacement[j][last]
        );
    }
    assert!(r.displacement[dof::PITCH][last].abs() < 1e-10);
    for i in 0..2 {
        assert!(
            (r.tyre_load_n[i][last] - sim.model.static_loads[i]).abs() < 1e-4,
            "axle {i}"
        );
    }
    // The equilibrium state for a lift h is that rigid lift.
    let q = sim.model.static_deflection(&Input::new(h, h)).unwrap();
    for j in 0..6 {
        let want = if j == dof::PITCH { 0.0 } else { h };
        assert!((q[j] - want).abs() < 1e-12);
    }
}

#[test]
fn a_road_at_a_constant_height_is_a_flat_road_from_either_initial_state() {
    // An absolute datum is a constant a model of displacements from equilibrium cannot see:
    // elevations are referred to the road under the rear wheel at t = 0, which is reported.
    for initial in [InitialState::Equilibrium, InitialState::Zero] {
        let run = RunConfig {
            initial,
            duration_s: 1.0,
            ..RunConfig::default()
        };
        let sim = simulate(&BusParams::ik301().into(), &flat(583.25, 1000.0), &run).unwrap();
        let r = &sim.response;
        assert_eq!(r.road_reference.datum_m, 583.25);
        assert_eq!(r.road_reference.mean_grade, 0.0);
        for col in r.columns().iter().filter(|c| c.name != "t_s") {
            if !(col.name.starts_with("tyre_load") || col.name.starts_with("contact_force")) {
                assert!(
                    col.values.iter().all(|&v| v == 0.0),
                    "{initial}: {}",
                    col.name
                );
            }
        }
    }
}

#[test]
fn rhs_is_the_corrected_equations_of_motion() {
    // M q̈ + C q̇ + K q = F ζ + G ζ̇ evaluated at an arbitrary state, from the typed matrices.
    let p = BusParams::ik301();
    let m = Model::new(&p).unwrap();
    let (k, c) = paper_matrices(&p);
    let x = State::from_fn(|i, _| 0.01 * (i as f64 + 1.0).sin());
    let u = Input::new(0.02, -0.01);
    let ud = Input::new(0.3, 0.1);
    let acc = m.accelerations(&x, &u, &ud);
    let q = x.fixed_rows::<6>(0).into_owned();
    let v = x.fixed_rows::<6>(6).into_owned();
    let mut f = -(k * q) - c * v;
    f[4] += p.c_ft * u[0] + p.b_ft * ud[0];
    f[5] += p.c_rt * u[1] + p.b_rt * ud[1];
    let masses = [p.m_d, p.m_s, p.m, p.j_y, p.m_fa, p.m_ra];
    for i in 0..6 {
        assert!((acc[i] - f[i] / masses[i]).abs() < 1e-9 * (1.0 + acc[i].abs()));
    }
    let dx = m.rhs(&x, &u, &ud);
    for i in 0..6 {
        assert_eq!(dx[i], x[6 + i]);
        assert!((dx[6 + i] - acc[i]).abs() < 1e-9 * (1.0 + acc[i].abs()));
    }
    assert!((m.driver_acceleration(&x) - acc[0]).abs() < 1e-12);
}

#[test]
fn static_deflection_rejects_non_finite_lifts() {
    let e = nominal()
        .static_deflection(&Input::new(f64::NAN, 0.0))
        .unwrap_err()
        .to_string();
    assert!(e.contains("finite"), "{e}");
}
