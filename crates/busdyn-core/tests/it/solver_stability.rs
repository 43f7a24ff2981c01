//! The RK4 stability limit (docs/solvers.md, "RK4 with substeps") and the refusal of figures
//! that cannot be true.

use busdyn_core::IK301_NONLINEAR_TOML;
use busdyn_core::model::{Model, State};
use busdyn_core::run_metrics::{RunExtras, RunMetrics};
use busdyn_core::solver::DynamicsIntegrator;
use busdyn_core::solver::stability::{
    RK4_REAL_AXIS_LIMIT, check_rk4_step, rk4_amplification, rk4_step_limit,
};
use busdyn_core::solver::{Rk4, SolverConfig, SolverKind};
use busdyn_core::{BusParams, RunConfig, Vehicle, road, simulate};
use nalgebra::{Complex, SMatrix};

/// The real root of x³ − 4x² + 12x − 24 = 0 (R(−x) = 1 without the root x = 0) by Cardano's
/// formula: x = y + 4/3 with y³ + p y + q = 0, p = 20/3, q = −344/27.
fn cardano_real_axis_limit() -> f64 {
    let (p, q): (f64, f64) = (20.0 / 3.0, -344.0 / 27.0);
    let d = (q * q / 4.0 + p * p * p / 27.0).sqrt();
    (-q / 2.0 + d).cbrt() + (-q / 2.0 - d).cbrt() + 4.0 / 3.0
}

/// One RK4 step of ẋ = λx written out stage by stage (independent of the library's polynomial).
fn rk4_step(lambda: Complex<f64>, h: f64, x: Complex<f64>) -> Complex<f64> {
    let k1 = lambda * x;
    let k2 = lambda * (x + k1 * (h / 2.0));
    let k3 = lambda * (x + k2 * (h / 2.0));
    let k4 = lambda * (x + k3 * h);
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

#[test]
fn real_axis_limit_is_the_root_of_the_stability_polynomial() {
    let x = cardano_real_axis_limit();
    assert!((x - 2.7853).abs() < 1e-4, "{x}");
    assert!(
        (RK4_REAL_AXIS_LIMIT - x).abs() < 1e-13,
        "{RK4_REAL_AXIS_LIMIT} vs {x}"
    );
    // |R(−x)| = 1 at the root.
    assert!((rk4_amplification(Complex::new(-x, 0.0)) - 1.0).abs() < 1e-13);
}

#[test]
fn quarter_car_limit_is_set_by_its_fastest_real_eigenvalue() {
    // A quarter car (body 400 kg on 20 kN/m and 1.5 kN s/m, wheel 40 kg on a 200 kN/m tyre)
    // with a stiff damper to the wheel (12 kN s/m) that makes its fastest mode a real one.
    let (ms, mu, ks, cs, kt) = (400.0, 40.0, 20e3, 12e3, 200e3);
    #[rustfmt::skip]
    let a = SMatrix::<f64, 4, 4>::from_row_slice(&[
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        -ks / ms, ks / ms, -cs / ms, cs / ms,
        ks / mu, -(ks + kt) / mu, cs / mu, -cs / mu,
    ]);
    let ev: Vec<Complex<f64>> = a.complex_eigenvalues().iter().copied().collect();
    let fastest = ev
        .iter()
        .copied()
        .max_by(|x, y| x.norm().total_cmp(&y.norm()))
        .unwrap();
    assert!(fastest.im.abs() < 1e-9 * fastest.norm(), "{fastest}");
    let limit = rk4_step_limit(&ev);
    let closed = cardano_real_axis_limit() / fastest.norm();
    assert!(
        (limit.max_step_s - closed).abs() < 1e-12 * closed,
        "{} vs h·|λ| = 2.7853: {closed}",
        limit.max_step_s
    );
    // Just below, 1000 steps of every mode decay; just above, the fastest one grows.
    for (h, grows) in [(0.999 * closed, false), (1.001 * closed, true)] {
        let growth = ev
            .iter()
            .map(|&l| {
                let mut x = Complex::new(1.0, 0.0);
                for _ in 0..1000 {
                    x = rk4_step(l, h, x);
                }
                x.norm()
            })
            .fold(0.0, f64::max);
        assert_eq!(growth > 1.0, grows, "h = {h}: growth {growth}");
    }
}

/// The largest stable RK4 step of the IK-301 from the eigenvalues nalgebra computes (a second
/// eigen-solver; the library uses faer's): its fastest mode is real (front axle hop, heavily
/// damped), so the limit is 2.7853/|λ|.
fn ik301_limit() -> f64 {
    let model = Model::new(&BusParams::ik301()).unwrap();
    let fastest = model
        .eigenvalues()
        .into_iter()
        .max_by(|x, y| x.norm().total_cmp(&y.norm()))
        .unwrap();
    assert!(fastest.im.abs() < 1e-9 * fastest.norm(), "{fastest}");
    cardano_real_axis_limit() / fastest.norm()
}

fn rk4_run(dt: f64, duration: f64) -> RunConfig {
    RunConfig {
        dt_s: dt,
        duration_s: duration,
        solver: SolverConfig::of(SolverKind::Rk4),
        ..RunConfig::default()
    }
}

#[test]
fn rk4_beyond_the_limit_is_refused_with_the_largest_stable_step() {
    let limit = ik301_limit();
    assert!((0.032..0.0322).contains(&limit), "{limit}");
    // The example: `busdyn simulate --solver rk4 --dt 0.04` printed DLC 2.2e69.
    let e = simulate(
        &BusParams::ik301().into(),
        road::default_road(),
        &rk4_run(0.04, 7.0),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("rk4 step") && e.contains(&format!("{limit:.6e}")) && e.contains("-86.72"),
        "{e}"
    );
    assert!(e.contains("at least 2 substeps"), "{e}");
    // Two substeps halve the step: accepted.
    let mut run = rk4_run(0.04, 7.0);
    run.solver.rk4_substeps = 2;
    simulate(&BusParams::ik301().into(), road::default_road(), &run).unwrap();
}

#[test]
fn rk4_just_below_the_limit_runs_bounded_and_just_above_grows() {
    let p = BusParams::ik301();
    let model = Model::new(&p).unwrap();
    // dt = 0.032 s (0.4 % below the limit), 200 steps.
    let below = rk4_run(0.032, 6.4);
    let peak_load = |run: &RunConfig| {
        let sim = simulate(&p.into(), road::default_road(), run).unwrap();
        let st = sim.model.static_loads[0];
        sim.response.tyre_load_n[0]
            .iter()
            .map(|z| (z - st).abs())
            .fold(0.0, f64::max)
    };
    // Bounded: the same order as the exact solution on the same grid (coarse as it is).
    let mut exact = below;
    exact.solver = SolverConfig::of(SolverKind::Exact);
    let (rk4, reference) = (peak_load(&below), peak_load(&exact));
    assert!(rk4 < 2.0 * reference, "rk4 {rk4} N vs exact {reference} N");
    // 1.2 % above: refused, and the step really diverges (integrated without the check: one
    // step multiplies the fastest mode by |R(−0.0325·86.72)| = 1.05, 300 steps by ~10^6).
    let above = rk4_run(0.0325, 0.0325 * 300.0);
    let e = simulate(&p.into(), road::default_road(), &above).unwrap_err();
    assert!(e.to_string().contains("rk4 step"), "{e}");
    let input = above
        .sample_input(road::default_road(), p.wheelbase())
        .unwrap();
    let mut last = State::zeros();
    Rk4 { substeps: 1 }
        .run(&model, &input, &State::zeros(), &mut |_, x| last = *x)
        .unwrap();
    assert!(last.abs().max() > 1.0, "{}", last.abs().max());
    assert!(check_rk4_step(&model, 0.032, "the model").is_ok());
}

#[test]
fn nonlinear_rk4_is_refused_beyond_the_linearised_limit_and_warned_near_it() {
    let v = Vehicle::from_toml_str(IK301_NONLINEAR_TOML, "ik301_nonlinear.toml").unwrap();
    let e = simulate(&v, road::default_road(), &rk4_run(0.04, 7.0))
        .unwrap_err()
        .to_string();
    assert!(e.contains("linearisation") && e.contains("rk4 step"), "{e}");
    // 0.02 s: within the linear limit (0.0321 s) but above half of it.
    let sim = simulate(&v, road::default_road(), &rk4_run(0.02, 7.0)).unwrap();
    let m = RunMetrics::of_response(&sim.model, &sim.run, &sim.response).unwrap();
    assert!(
        m.warnings()
            .iter()
            .any(|w| w.contains("half the stability limit")),
        "{:?}",
        m.warnings()
    );
    // 0.01 s: no note.
    let sim = simulate(&v, road::default_road(), &rk4_run(0.01, 7.0)).unwrap();
    let m = RunMetrics::of_response(&sim.model, &sim.run, &sim.response).unwrap();
    assert!(m.solver_notes.is_empty(), "{:?}", m.solver_notes);
}

fn metrics_of_loads(load: &[f64]) -> busdyn_core::Result<RunMetrics> {
    let model = Model::new(&BusParams::ik301()).unwrap();
    let run = RunConfig {
        duration_s: (load.len() - 1) as f64 * 1e-3,
        ..RunConfig::default()
    };
    let zeros = vec![0.0; load.len()];
    RunMetrics::compute(
        &model,
        &run,
        &zeros,
        [&zeros, &zeros],
        [load, load],
        RunExtras::default(),
    )
}

#[test]
fn absurd_or_non_finite_figures_are_errors_not_rows() {
    let n = 2001;
    let st = Model::new(&BusParams::ik301()).unwrap().static_loads[0];
    // Loads swinging by ±1000 Z_st: DLC 1000, above the plausible 100.
    let swing: Vec<f64> = (0..n)
        .map(|k| st * (1.0 + 1000.0 * if k % 2 == 0 { 1.0 } else { -1.0 }))
        .collect();
    let e = metrics_of_loads(&swing).unwrap_err().to_string();
    assert!(e.contains("DLC") && e.contains("above 100"), "{e}");
    // ±1e200 N: the fourth powers overflow to infinity.
    let huge: Vec<f64> = (0..n)
        .map(|k| if k % 2 == 0 { 1e200 } else { -1e200 })
        .collect();
    let e = metrics_of_loads(&huge).unwrap_err().to_string();
    assert!(e.contains("inf"), "{e}");
    // A DLC of 1 is large but possible.
    let big: Vec<f64> = (0..n)
        .map(|k| st * (1.0 + if k % 2 == 0 { 1.0 } else { -1.0 }))
        .collect();
    let m = metrics_of_loads(&big).unwrap();
    assert!((m.front_axle_load.dlc - 1.0).abs() < 1e-3);
}
