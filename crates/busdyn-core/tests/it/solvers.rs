//! The three integrators against each other and against closed-form solutions.

use busdyn_core::model::{Model, State};
use busdyn_core::road;
use busdyn_core::solver::{Foh, SolverConfig, SolverKind};
use busdyn_core::{BusParams, RunConfig};
use nalgebra::{SMatrix, SVector};

/// States of the nominal run (IK-301, default road, 80 km/h, 7 s, 1 kHz) with `cfg`.
fn nominal_states(cfg: SolverConfig) -> Vec<State> {
    states_at(cfg, 1e-3)
}

/// The nominal run's states with output (and input sampling) step `dt`.
fn states_at(cfg: SolverConfig, dt: f64) -> Vec<State> {
    let p = BusParams::ik301();
    let model = Model::new(&p).unwrap();
    let run = RunConfig {
        solver: cfg,
        dt_s: dt,
        ..RunConfig::default()
    };
    let input = run
        .sample_input(road::default_road(), p.wheelbase())
        .unwrap();
    let mut xs = Vec::with_capacity(input.len());
    cfg.integrate(&model, &input, &State::zeros(), &mut |_, x| xs.push(*x))
        .unwrap();
    xs
}

fn max_diff(a: &[State], b: &[State]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs().max())
        .fold(0.0, f64::max)
}

fn max_abs(a: &[State]) -> f64 {
    a.iter().map(|x| x.abs().max()).fold(0.0, f64::max)
}

#[test]
fn exact_foh_matches_closed_form_ramp_response_of_a_base_excited_oscillator() {
    // m ẍ + c ẋ + k x = k u + c u̇ with u a ramp r·t that stops at t1 (a kink on the grid).
    // For the ramp alone, y = x − u obeys m ÿ + c ẏ + k y = 0 with y(0) = 0, ẏ(0) = −r, so
    // x(t) = r t − r e^{−ζωt} sin(ω_d t)/ω_d; the stop is the same ramp delayed, subtracted.
    let (m, c, k, r, t1, h) = (2.0, 3.0, 800.0, 0.05, 0.3, 1e-3);
    let a = SMatrix::<f64, 2, 2>::new(0.0, 1.0, -k / m, -c / m);
    let b0 = SMatrix::<f64, 2, 1>::new(0.0, k / m);
    let b1 = SMatrix::<f64, 2, 1>::new(0.0, c / m);
    let foh = Foh::<2, 1>::new(&a, &b0, &b1, h).unwrap();
    let n = 1001;
    let u: Vec<SVector<f64, 1>> = (0..n)
        .map(|i| SVector::<f64, 1>::new(r * (i as f64 * h).min(t1)))
        .collect();
    let w = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let ramp = |t: f64| {
        if t <= 0.0 {
            0.0
        } else {
            r * t - r * (-zeta * w * t).exp() * (wd * t).sin() / wd
        }
    };
    let mut worst: f64 = 0.0;
    foh.run_samples(&u, &SVector::<f64, 2>::zeros(), &mut |i, x| {
        let t = i as f64 * h;
        let want = ramp(t) - ramp(t - t1);
        worst = worst.max((x[0] - want).abs());
    });
    assert!(worst < 1e-14, "max error {worst:e} m");
}

#[test]
fn rk4_converges_at_fourth_order_to_exact() {
    let exact = nominal_states(SolverConfig::of(SolverKind::Exact));
    let errs: Vec<f64> = [1, 2, 4]
        .into_iter()
        .map(|m| {
            max_diff(
                &nominal_states(SolverConfig {
                    rk4_substeps: m,
                    ..SolverConfig::of(SolverKind::Rk4)
                }),
                &exact,
            )
        })
        .collect();
    let r1 = errs[0] / errs[1];
    let r2 = errs[1] / errs[2];
    eprintln!(
        "RK4 max state error vs exact: {errs:?}; ratios {r1:.2}, {r2:.2}; max |x| {:e}",
        max_abs(&exact)
    );
    for ratio in [r1, r2] {
        assert!(
            (13.0..19.0).contains(&ratio),
            "halving the step should cut the error ~16x: {errs:?}"
        );
    }
}

#[test]
fn dopri5_meets_its_tolerance_against_exact() {
    // A 10 ms grid makes dopri5 take several steps per interval, so the tolerance matters
    // (at 1 ms one step per interval already meets 1e-9).
    let dt = 1e-2;
    let exact = states_at(SolverConfig::of(SolverKind::Exact), dt);
    let scale = max_abs(&exact);
    let mut last = f64::INFINITY;
    for (rtol, atol) in [(1e-4, 1e-7), (1e-6, 1e-9), (1e-9, 1e-12)] {
        let cfg = SolverConfig {
            rtol,
            atol,
            ..SolverConfig::of(SolverKind::Dopri5)
        };
        let d = states_at(cfg, dt);
        let err = max_diff(&d, &exact);
        eprintln!("dopri5 dt {dt} rtol {rtol:e}: max state error {err:e} (max |x| {scale:e})");
        // The global error of a tolerance-proportional method stays within a small multiple
        // of rtol·max|x|; 10x leaves room for accumulation over 700 intervals.
        assert!(
            err <= 10.0 * (rtol * scale + atol),
            "rtol {rtol}: error {err:e}"
        );
        assert!(err < last, "tighter tolerance must not be less accurate");
        last = err;
    }
    // At the nominal 1 ms grid the default tolerances agree with exact to ~1e-10 m.
    let exact = nominal_states(SolverConfig::of(SolverKind::Exact));
    let err = max_diff(
        &nominal_states(SolverConfig::of(SolverKind::Dopri5)),
        &exact,
    );
    eprintln!("dopri5 nominal (1 ms): max state error {err:e}");
    assert!(err <= 1e-8 * max_abs(&exact) + 1e-10);
}

#[test]
fn dopri5_does_not_reject_steps_on_the_piecewise_linear_road() {
    let p = BusParams::ik301();
    let model = Model::new(&p).unwrap();
    let run = RunConfig::default();
    let input = run
        .sample_input(road::default_road(), p.wheelbase())
        .unwrap();
    let cfg = SolverConfig::of(SolverKind::Dopri5);
    let stats = cfg
        .integrate(&model, &input, &State::zeros(), &mut |_, _| {})
        .unwrap();
    eprintln!("dopri5 stats: {stats:?}");
    assert!(
        stats.rejected_steps * 100 <= stats.accepted_steps,
        "{stats:?}"
    );
}

#[test]
fn foh_closed_form_gammas_agree_with_block_method() {
    // Closed forms for invertible A (Van Loan 1978; docs/solvers.md, "How they are checked"):
    // Γ0 = A⁻¹(Φ − I)B, Γ1 = A⁻¹(Γ0/h − B).
    let model = Model::new(&BusParams::ik301()).unwrap();
    let h = 1e-3;
    let foh = Foh::<12, 2>::from_model(&model, h).unwrap();
    let b = model.b0 + model.a * model.b1;
    let ainv = model.a.try_inverse().unwrap();
    let gamma0 = ainv * (foh.phi - SMatrix::<f64, 12, 12>::identity()) * b;
    let gamma1 = ainv * (gamma0 / h - b);
    let g1 = foh.gamma_next;
    let g0 = foh.gamma_now + g1;
    assert!((g0 - gamma0).abs().max() <= 1e-9 * gamma0.abs().max());
    assert!((g1 - gamma1).abs().max() <= 1e-7 * gamma1.abs().max());
}

#[test]
fn solver_settings_are_checked() {
    let ok = SolverConfig::of(SolverKind::Dopri5);
    for bad in [
        SolverConfig { atol: 1e300, ..ok },
        SolverConfig { atol: 0.0, ..ok },
        SolverConfig { rtol: 1.5, ..ok },
        SolverConfig {
            rtol: f64::NAN,
            ..ok
        },
        SolverConfig {
            rk4_substeps: 0,
            ..ok
        },
    ] {
        assert!(bad.validate().is_err(), "{bad:?}");
    }
    assert!(
        "euler"
            .parse::<SolverKind>()
            .unwrap_err()
            .to_string()
            .contains("rk4, dopri5, exact")
    );
}

#[test]
#[cfg(target_arch = "x86_64")]
fn the_avx2_recurrence_gives_the_baseline_states_bit_for_bit() {
    // Reference: the portable recurrence (run_into, baseline SSE2 build). No FMA in the AVX2
    // build, so every product and sum must round identically.
    if !std::arch::is_x86_feature_detected!("avx2") {
        return;
    }
    let p = BusParams::ik301();
    let model = Model::new(&p).unwrap();
    let input = RunConfig::default()
        .sample_input(road::default_road(), p.wheelbase())
        .unwrap();
    let foh = busdyn_core::solver::FohDiscretisation::from_model(&model, input.step_s).unwrap();
    let x0 = State::from_fn(|i, _| 1e-3 * (i as f64 - 5.0));
    let (mut base, mut avx) = (Vec::new(), Vec::new());
    foh.run_into(&input.samples, &x0, &mut |_, x: &State| base.push(*x));
    // SAFETY: AVX2 was detected above.
    unsafe { foh.run_into_avx2(&input.samples, &x0, &mut |_, x: &State| avx.push(*x)) };
    assert_eq!(base.len(), input.len());
    let bits = |v: &[State]| -> Vec<u64> { v.iter().flatten().map(|x| x.to_bits()).collect() };
    assert!(bits(&base) == bits(&avx), "AVX2 and baseline states differ");
}

#[test]
fn an_empty_input_reports_no_sample_and_does_not_panic() {
    // Bad input: a recurrence over zero samples has nothing to report, on either build.
    let model = Model::new(&BusParams::ik301()).unwrap();
    let foh = busdyn_core::solver::FohDiscretisation::from_model(&model, 1e-3).unwrap();
    let mut calls = 0;
    foh.run_samples(&[], &State::zeros(), &mut |_, _| calls += 1);
    foh.run_best(&[], &State::zeros(), &mut |_, _: &State| calls += 1);
    let empty = busdyn_core::excitation::SampledInput {
        step_s: 1e-3,
        samples: Vec::new(),
        reference: Default::default(),
    };
    let stats = foh
        .run(&empty, &State::zeros(), &mut |_, _| calls += 1)
        .unwrap();
    assert_eq!((calls, stats.accepted_steps), (0, 0));
}

#[test]
fn a_one_sample_input_has_a_zero_rate_and_one_reported_state() {
    // Bad input: one sample has no interval, so no rate (this indexed past the end before).
    let model = Model::new(&BusParams::ik301()).unwrap();
    let one = busdyn_core::excitation::SampledInput {
        step_s: 1e-3,
        samples: vec![busdyn_core::model::Input::new(0.01, -0.02)],
        reference: Default::default(),
    };
    assert_eq!(one.rate(0), busdyn_core::model::Input::zeros());
    assert_eq!(one.rate(5), busdyn_core::model::Input::zeros());
    let foh = busdyn_core::solver::FohDiscretisation::from_model(&model, 1e-3).unwrap();
    let mut seen = Vec::new();
    foh.run_best(&one.samples, &State::zeros(), &mut |k, _: &State| {
        seen.push(k)
    });
    assert_eq!(seen, vec![0]);
}
