//! The nonlinear model: its neutral settings are the linear model, airborne wheels obey
//! Newton's law with the suspension force and gravity alone, a pothole that makes the linear
//! tyre pull the road leaves the unilateral tyre's load non-negative, and the solvers converge
//! (step halving, tolerance study) across contact and stop transitions.

use busdyn_core::model::{Model, NQ, State, dof};
use busdyn_core::nonlinear::{Nonlinear, NonlinearModel};
use busdyn_core::run_metrics::RunMetrics;
use busdyn_core::solver::{SolverConfig, SolverKind};
use busdyn_core::{BusParams, RunConfig, Vehicle, road, simulate};
use nalgebra::SVector;

use crate::common::{Rng, example_vehicle, pothole_road, pothole_run};

fn max_diff(a: &[State], b: &[State]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs().max())
        .fold(0.0, f64::max)
}

fn max_abs(a: &[State]) -> f64 {
    a.iter().map(|x| x.abs().max()).fold(0.0, f64::max)
}

/// States of `model` on `road` with `run`.
fn nl_states(model: &NonlinearModel, road: &road::Profile, run: &RunConfig) -> Vec<State> {
    let input = run.sample_input(road, model.params.wheelbase()).unwrap();
    let mut xs = Vec::with_capacity(input.len());
    run.solver
        .integrate_nonlinear(model, &input, &State::zeros(), &mut |_, x| xs.push(*x))
        .unwrap();
    xs
}

#[test]
fn neutral_right_hand_side_is_the_linear_one() {
    // Independent of any integrator: ẋ of the link-by-link nonlinear assembly against A x + B0 u
    // + B1 u̇ of the matrix model (docs/model.md, "State-space form") at random states.
    let p = BusParams::ik301();
    let lin = Model::new(&p).unwrap();
    let nl = NonlinearModel::new(&p, &Nonlinear::default()).unwrap();
    let mut rng = Rng(42);
    for _ in 0..200 {
        let x = State::from_fn(|_, _| 0.05 * rng.gauss());
        let u = SVector::<f64, 2>::from_fn(|_, _| 0.02 * rng.gauss());
        let r = SVector::<f64, 2>::from_fn(|_, _| 0.5 * rng.gauss());
        let a = lin.rhs(&x, &u, &r);
        let b = nl.rhs(&x, &u, &r);
        let scale = a.abs().max();
        assert!((a - b).abs().max() <= 1e-12 * scale, "{a} vs {b}");
        let z = lin.tyre_loads(&x, &u, &r);
        let zn = nl.tyre_loads(&x, &u, &r);
        for i in 0..2 {
            assert!((z[i] - zn[i]).abs() <= 1e-9 * z[i].abs(), "{z:?} {zn:?}");
        }
    }
}

#[test]
fn neutral_settings_match_the_linear_exact_solver_on_the_default_road() {
    let p = BusParams::ik301();
    let nl = NonlinearModel::new(&p, &Nonlinear::default()).unwrap();
    let road = road::default_road();
    // nl_states starts from rest at zero, so the reference does too.
    let exact_run = RunConfig {
        solver: SolverConfig::of(SolverKind::Exact),
        initial: busdyn_core::InitialState::Zero,
        ..RunConfig::default()
    };
    let exact = simulate(&p.into(), road, &exact_run).unwrap().response;
    let ex: Vec<State> = (0..exact.len())
        .map(|k| {
            State::from_fn(|i, _| {
                if i < NQ {
                    exact.displacement[i][k]
                } else {
                    exact.velocity[i - NQ][k]
                }
            })
        })
        .collect();
    let scale = max_abs(&ex);
    for (kind, bound) in [
        // dopri5 at its default rtol 1e-8: the linear dopri5 test's bound.
        (SolverKind::Dopri5, 1e-8 * scale + 1e-10),
        // RK4 at one step per ms: its linear error is ~1e-7 of max|x| (docs/solvers.md, "RK4 with substeps").
        (SolverKind::Rk4, 1e-6 * scale),
    ] {
        let run = RunConfig {
            solver: SolverConfig::of(kind),
            ..RunConfig::default()
        };
        let xs = nl_states(&nl, road, &run);
        let err = max_diff(&xs, &ex);
        eprintln!(
            "neutral nonlinear {kind} vs linear exact: max state error {err:e} (max |x| {scale:e})"
        );
        assert!(err <= bound, "{kind}: {err:e} > {bound:e}");
    }
}

#[test]
fn exact_solver_refuses_a_nonlinear_model_and_auto_picks_dopri5() {
    let v = example_vehicle();
    let road = road::default_road();
    let run = RunConfig {
        solver: SolverConfig::of(SolverKind::Exact),
        ..RunConfig::default()
    };
    let e = simulate(&v, road, &run).unwrap_err().to_string();
    assert!(
        e.contains("exact")
            && e.contains("tyre lift-off")
            && e.contains("front spring table")
            && e.contains("rk4, dopri5 or auto"),
        "{e}"
    );
    let auto = simulate(&v, road, &RunConfig::default()).unwrap();
    let dopri = simulate(
        &v,
        road,
        &RunConfig {
            solver: SolverConfig::of(SolverKind::Dopri5),
            ..RunConfig::default()
        },
    )
    .unwrap();
    assert_eq!(auto.response, dopri.response);
    // For the linear model auto is the exact solver, bit for bit.
    let p = BusParams::ik301();
    assert_eq!(
        simulate(&p.into(), road, &RunConfig::default())
            .unwrap()
            .response,
        simulate(&p.into(), road, &run).unwrap().response
    );
    assert_eq!(SolverKind::Auto.resolve(false), SolverKind::Exact);
    assert_eq!(SolverKind::Auto.resolve(true), SolverKind::Dopri5);
    assert_eq!("auto".parse::<SolverKind>().unwrap(), SolverKind::Auto);
}

#[test]
fn pothole_linear_tyre_pulls_the_road_and_the_unilateral_one_does_not() {
    let road = pothole_road();
    let p = BusParams::ik301();
    let run = pothole_run(SolverConfig::default());
    let lin = simulate(&p.into(), &road, &run).unwrap();
    let lift = Nonlinear {
        tyre_lift_off: true,
        ..Nonlinear::default()
    };
    let nl = simulate(
        &Vehicle {
            params: p,
            nonlinear: lift,
        },
        &road,
        &run,
    )
    .unwrap();
    let lm = RunMetrics::of_response(&lin.model, &lin.run, &lin.response).unwrap();
    let nm = RunMetrics::of_response(&nl.model, &nl.run, &nl.response).unwrap();
    for (name, m) in [("linear", &lm), ("lift-off", &nm)] {
        eprintln!(
            "pothole {name}: min load {:.0}/{:.0} N, DLC {:.4}/{:.4}, CF {:.3}/{:.3}, zero-load {:.4}/{:.4}, a_w {:.4}",
            m.front_axle_load.min_n,
            m.rear_axle_load.min_n,
            m.front_axle_load.dlc,
            m.rear_axle_load.dlc,
            m.front_axle_load.crest_factor,
            m.rear_axle_load.crest_factor,
            m.front_axle_load.zero_load_fraction,
            m.rear_axle_load.zero_load_fraction,
            m.comfort.as_ref().unwrap().aw
        );
    }
    let min_lin = lm.front_axle_load.min_n.min(lm.rear_axle_load.min_n);
    assert!(
        min_lin < 0.0,
        "the linear tyre should pull the road: {min_lin}"
    );
    for z in nl.response.tyre_load_n.iter().flatten() {
        assert!(*z >= 0.0);
    }
    let ev = nm.events.unwrap();
    eprintln!("pothole lift-off events: {ev:?}");
    assert!(ev.tyre_lift_offs.iter().sum::<usize>() >= 1);
    assert!(nm.warnings().iter().any(|w| w.contains("airborne")));
    assert!(!nm.warnings().iter().any(|w| w.contains("no longer valid")));
    assert!(lm.warnings().iter().any(|w| w.contains("no longer valid")));
}

#[test]
fn airborne_axle_moves_under_suspension_force_and_gravity_alone() {
    let road = pothole_road();
    let v = example_vehicle();
    let sim = simulate(&v, &road, &pothole_run(SolverConfig::default())).unwrap();
    let r = &sim.response;
    let nl = r.nonlinear.as_ref().unwrap();
    let p = &v.params;
    // docs/model.md "Static tyre loads", written out here rather than taken from the model.
    let l = p.a + p.b;
    let g = 9.81;
    let ds = (p.m_d + p.m_s) * g;
    let z_st = [
        (p.m * g * p.b + ds * (p.b + p.d)) / l + p.m_fa * g,
        (p.m * g * p.a + ds * (p.a - p.d)) / l + p.m_ra * g,
    ];
    let (m_axle, c_t, b_t) = ([p.m_fa, p.m_ra], [p.c_ft, p.c_rt], [p.b_ft, p.b_rt]);
    let axle = [dof::FRONT_AXLE, dof::REAR_AXLE];
    let mut airborne = [0usize; 2];
    let mut resumed = [0usize; 2];
    for i in 0..2 {
        for k in 0..r.len() {
            let defl = r.tyre_deflection_m[i][k];
            let rate = r.road_rate_m_s[i][k] - r.velocity[axle[i]][k];
            // The Kelvin–Voigt contact law: what the tyre would push with.
            let push = z_st[i] + c_t[i] * defl + b_t[i] * rate;
            if nl.tyre_contact[i][k] == 0.0 {
                airborne[i] += 1;
                assert_eq!(r.tyre_load_n[i][k], 0.0, "axle {i} sample {k}");
                assert!(push <= 0.0, "airborne with a positive contact push {push}");
                // Newton for the axle alone: m_a z̈ = (suspension force, tension positive,
                // from static) − Z_st, i.e. the suspension force and gravity only.
                let want = (r.suspension_force_n[i][k] - z_st[i]) / m_axle[i];
                let got = r.acceleration[axle[i]][k];
                assert!(
                    (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                    "axle {i} sample {k}: {got} vs {want}"
                );
                if k + 1 < r.len() && nl.tyre_contact[i][k + 1] == 1.0 {
                    resumed[i] += 1;
                }
            } else {
                assert!(push > 0.0);
                assert!(
                    (r.tyre_load_n[i][k] - push).abs() <= 1e-9 * z_st[i],
                    "in contact the load is the contact law"
                );
            }
        }
    }
    eprintln!("airborne samples {airborne:?}, touch-downs {resumed:?}");
    assert!(
        airborne.iter().sum::<usize>() > 0,
        "the pothole should lift a wheel"
    );
    assert!(
        resumed.iter().sum::<usize>() > 0,
        "the wheel should land again"
    );
}

/// Max state error of each run against `reference`.
fn errors(v: &busdyn_core::Vehicle, cfgs: &[SolverConfig], reference: &[State]) -> Vec<f64> {
    let nl = NonlinearModel::new(&v.params, &v.nonlinear).unwrap();
    let road = pothole_road();
    cfgs.iter()
        .map(|c| max_diff(&nl_states(&nl, &road, &pothole_run(*c)), reference))
        .collect()
}

/// The example vehicle with 25 mm stop gaps, so the pothole drives the axles into their stops.
fn stop_vehicle() -> busdyn_core::Vehicle {
    let mut v = example_vehicle();
    for s in [&mut v.nonlinear.front, &mut v.nonlinear.rear] {
        s.bump_stop_gap_m = Some(0.025);
        s.rebound_stop_gap_m = Some(0.025);
    }
    v
}

#[test]
fn solvers_converge_across_contact_and_stop_transitions() {
    // dopri5 locates every regime switch (contact, stop, damper kink) by bisection on its
    // step interpolant and ends the step there; RK4 keeps its fixed step and only its step
    // size controls the error at the events. Reference: dopri5 at rtol 1e-12 (it agrees with
    // rtol 1e-13 to 3e-12).
    let v = stop_vehicle();
    let sim = simulate(&v, &pothole_road(), &pothole_run(SolverConfig::default())).unwrap();
    let ev = sim.response.nonlinear.as_ref().unwrap().events;
    eprintln!(
        "stop vehicle on the pothole road: {ev:?}; {:?}",
        sim.solver_stats
    );
    assert!(sim.solver_stats.located_events > 0);
    assert!(ev.tyre_lift_offs.iter().sum::<usize>() > 0);
    assert!(
        ev.bump_stop_impacts.iter().sum::<usize>() + ev.rebound_stop_impacts.iter().sum::<usize>()
            > 0
    );
    let nl = NonlinearModel::new(&v.params, &v.nonlinear).unwrap();
    let reference = nl_states(
        &nl,
        &pothole_road(),
        &pothole_run(SolverConfig {
            rtol: 1e-12,
            atol: 1e-14,
            ..SolverConfig::of(SolverKind::Dopri5)
        }),
    );
    let scale = max_abs(&reference);
    let rk4: Vec<SolverConfig> = [1, 2, 4, 8]
        .map(|m| SolverConfig {
            rk4_substeps: m,
            ..SolverConfig::of(SolverKind::Rk4)
        })
        .to_vec();
    let e = errors(&v, &rk4, &reference);
    let orders: Vec<f64> = e.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!(
        "RK4 substeps 1,2,4,8: max state error {e:?} (max |x| {scale:e}); observed orders {orders:?}"
    );
    for o in &orders {
        // A force jump (a damped tyre touching down) costs RK4 an O(h²) local error, a force
        // kink (stops, damper asymmetry) O(h³): the global order falls from 4 to between 1
        // and 2 once those events dominate; it must stay convergent.
        assert!(*o > 0.8, "RK4 must converge: {e:?}");
    }
    let tols = [1e-4, 1e-6, 1e-8, 1e-10];
    let dp: Vec<SolverConfig> = tols
        .map(|rtol| SolverConfig {
            rtol,
            atol: rtol * 1e-2,
            ..SolverConfig::of(SolverKind::Dopri5)
        })
        .to_vec();
    let e = errors(&v, &dp, &reference);
    eprintln!("dopri5 rtol 1e-4..1e-10: max state error {e:?}");
    for (err, rtol) in e.iter().zip(tols) {
        // Tolerance-proportional across the events: observed at most 4 rtol·max|x| (without
        // event location it was up to 540 rtol·max|x|).
        assert!(*err <= 6.0 * rtol * scale, "rtol {rtol}: {err:e}");
    }
    for w in e.windows(2) {
        assert!(
            w[1] < w[0],
            "tighter tolerance must be more accurate: {e:?}"
        );
    }
}

#[test]
fn stops_balance_energy_and_count_impacts() {
    let v = stop_vehicle();
    let sim = simulate(&v, &pothole_road(), &pothole_run(SolverConfig::default())).unwrap();
    let b = sim.response.dissipation.balance;
    eprintln!("stop vehicle balance: {b:?}");
    assert!(b.residual_j.abs() <= 1e-4 * b.dissipated_j);
    let nl = sim.response.nonlinear.as_ref().unwrap();
    // The flags say the stop touches exactly when the travel exceeds the gap.
    for i in 0..2 {
        for k in 0..sim.response.len() {
            let travel = sim.response.suspension_deflection_m[i][k];
            assert_eq!(nl.bump_stop_contact[i][k] == 1.0, -travel > 0.025);
            assert_eq!(nl.rebound_stop_contact[i][k] == 1.0, travel > 0.025);
        }
    }
}

#[test]
fn linear_and_nonlinear_compared_on_the_default_road_and_the_pothole() {
    // The table in docs/nonlinear.md (its pothole case: class D, seed 7, pothole at 100 m; see
    // `common::pothole_road`). When no wheel leaves the road, lift-off changes nothing: the
    // unilateral model then equals the linear one to the solver's tolerance.
    let p = BusParams::ik301();
    let lift = Nonlinear {
        tyre_lift_off: true,
        seat_separation: true,
        ..Nonlinear::default()
    };
    let example = example_vehicle();
    let cases = [
        (
            "default road, 80 km/h",
            road::default_road().clone(),
            RunConfig::default(),
        ),
        (
            "pothole, class D, 100 km/h",
            pothole_road(),
            pothole_run(SolverConfig::default()),
        ),
    ];
    eprintln!(
        "| road | model | DLC front | DLC rear | CF front | CF rear | a_w m/s² | airborne front % | airborne rear % | P_diss W |"
    );
    eprintln!("|---|---|---|---|---|---|---|---|---|---|");
    for (name, road, run) in &cases {
        let mut rows = Vec::new();
        for (model, nl) in [
            ("linear", Nonlinear::default()),
            ("lift-off + seat separation", lift.clone()),
            ("data/ik301_nonlinear.toml", example.nonlinear.clone()),
        ] {
            let sim = simulate(
                &Vehicle {
                    params: p,
                    nonlinear: nl,
                },
                road,
                run,
            )
            .unwrap();
            let m = RunMetrics::of_response(&sim.model, &sim.run, &sim.response).unwrap();
            eprintln!(
                "| {name} | {model} | {:.4} | {:.4} | {:.3} | {:.3} | {:.3} | {:.2} | {:.2} | {:.0} |",
                m.front_axle_load.dlc,
                m.rear_axle_load.dlc,
                m.front_axle_load.crest_factor,
                m.rear_axle_load.crest_factor,
                m.comfort.as_ref().unwrap().aw,
                100.0 * m.front_axle_load.zero_load_fraction,
                100.0 * m.rear_axle_load.zero_load_fraction,
                m.dissipation.total_mean_power_w
            );
            rows.push(m);
        }
        if rows[0].front_axle_load.min_n > 0.0 && rows[0].rear_axle_load.min_n > 0.0 {
            for (a, b) in [
                (rows[0].front_axle_load.dlc, rows[1].front_axle_load.dlc),
                (rows[0].rear_axle_load.dlc, rows[1].rear_axle_load.dlc),
                (
                    rows[0].comfort.as_ref().unwrap().aw,
                    rows[1].comfort.as_ref().unwrap().aw,
                ),
            ] {
                assert!((a - b).abs() <= 1e-6 * a, "{name}: {a} vs {b}");
            }
        }
    }
}

#[test]
fn sweeps_vary_nonlinear_settings_through_the_same_solver_dispatch() {
    use busdyn_core::sweep::{Axis, ColumnData, RoadSource, Sweep, SweepSpec};
    let spec = SweepSpec {
        vehicle: BusParams::ik301().into(),
        road: RoadSource::default_road(),
        run: RunConfig::default(),
        axes: vec![Axis::parse("rebound_ratio=1,3").unwrap()],
    };
    // Base: the linear vehicle. rebound_ratio 1 stays linear (exact solver), 3 is nonlinear.
    let res = Sweep::new(&spec).threads(2).run().unwrap();
    assert!(res.cases[0].nonlinear.is_none());
    let nl3 = res.cases[1].nonlinear.clone().unwrap();
    assert_eq!(
        (nl3.front.rebound_ratio, nl3.rear.rebound_ratio),
        (3.0, 3.0)
    );
    let road = road::default_road();
    let lin = simulate(&spec.vehicle.params.into(), road, &spec.run).unwrap();
    let lm = RunMetrics::of_response(&lin.model, &lin.run, &lin.response).unwrap();
    let one = simulate(
        &Vehicle {
            params: spec.vehicle.params,
            nonlinear: nl3.clone(),
        },
        road,
        &spec.run,
    )
    .unwrap();
    let om = RunMetrics::of_response(&one.model, &one.run, &one.response).unwrap();
    for (case, single) in [(&res.cases[0].metrics, &lm), (&res.cases[1].metrics, &om)] {
        assert_eq!(
            case.comfort.as_ref().unwrap().aw,
            single.comfort.as_ref().unwrap().aw
        );
        assert_eq!(case.front_axle_load.dlc, single.front_axle_load.dlc);
        assert_eq!(case.dissipation, single.dissipation);
        assert_eq!(case.events, single.events);
    }
    assert_ne!(lm.front_axle_load.dlc, om.front_axle_load.dlc);
    let cols = res.columns();
    let names: Vec<&str> = cols.iter().map(|(n, _)| n.as_str()).collect();
    assert!(
        names.contains(&"rebound_ratio") && names.contains(&"dissipated_power_w"),
        "{names:?}"
    );
    match &cols.iter().find(|(n, _)| n == "rebound_ratio").unwrap().1 {
        ColumnData::Number(v) => assert_eq!(v, &vec![1.0, 3.0]),
        ColumnData::Text(_) => panic!("numeric axis"),
    }
    // A relative change needs a base value.
    let spec = SweepSpec {
        axes: vec![Axis::parse("front_bump_stop_gap_m=pct:-10,10").unwrap()],
        ..spec
    };
    let e = Sweep::new(&spec).threads(1).run().unwrap_err().to_string();
    assert!(
        e.contains("front_bump_stop_gap_m") && e.contains("abs:"),
        "{e}"
    );
    // And a bad absolute value is refused before any case runs, naming the axis.
    let spec = SweepSpec {
        axes: vec![Axis::parse("rebound_ratio=-1").unwrap()],
        ..spec
    };
    let e = Sweep::new(&spec).threads(1).run().unwrap_err().to_string();
    assert!(
        e.contains("sweep axis rebound_ratio value = -1") && e.contains("positive finite ratio"),
        "{e}"
    );
}
