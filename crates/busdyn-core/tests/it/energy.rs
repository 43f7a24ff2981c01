//! Energy bookkeeping of a run: the work done by the road equals the change of kinetic and
//! potential energy plus the energy dissipated in the dampers and tyres, for the linear exact
//! solver and for the nonlinear model (asymmetric, blow-off and tabulated dampers, tabulated
//! springs, stops, lift-off); and the dissipated power of a sinusoidal road against the closed
//! form of the steady-state frequency response.

use busdyn_core::energy::EnergyMeter;
use busdyn_core::model::{Model, NQ, State, dof};
use busdyn_core::nonlinear::{DamperTable, Nonlinear, linear_laws};
use busdyn_core::road::Profile;
use busdyn_core::run::Response;
use busdyn_core::solver::{SolverConfig, SolverKind};
use busdyn_core::{BusParams, RunConfig, Vehicle, road, simulate};
use nalgebra::{Complex, SMatrix, SVector};

use crate::common::{example_vehicle, pothole_road, pothole_run};

/// Kinetic + gravitational + elastic energy of a linear run at sample k, from the absolute
/// heights and the springs' total compressions (docs/model.md, "Static tyre loads"), J.
fn total_energy_linear(p: &BusParams, r: &Response, k: usize) -> f64 {
    let g = 9.81;
    let q = |j: usize| r.displacement[j][k];
    let v = |j: usize| r.velocity[j][k];
    let m = [p.m_d, p.m_s, p.m, p.j_y, p.m_fa, p.m_ra];
    let kin: f64 = (0..NQ).map(|j| 0.5 * m[j] * v(j) * v(j)).sum();
    let grav = g
        * (p.m_d * q(dof::DRIVER)
            + p.m_s * q(dof::SEAT)
            + p.m * q(dof::BODY)
            + p.m_fa * q(dof::FRONT_AXLE)
            + p.m_ra * q(dof::REAR_AXLE));
    let l = p.a + p.b;
    let ds = (p.m_d + p.m_s) * g;
    let front = (p.m * g * p.b + ds * (p.b + p.d)) / l;
    let rear = (p.m * g * p.a + ds * (p.a - p.d)) / l;
    let body = |arm: f64| q(dof::BODY) + arm * q(dof::PITCH);
    // (static force, stiffness, compression from static) of every spring.
    let springs = [
        (p.m_d * g, p.c_c, q(dof::SEAT) - q(dof::DRIVER)),
        (ds, p.c_s, body(p.d) - q(dof::SEAT)),
        (front, p.c_fa, q(dof::FRONT_AXLE) - body(p.a)),
        (rear, p.c_ra, q(dof::REAR_AXLE) - body(-p.b)),
        (front + p.m_fa * g, p.c_ft, r.tyre_deflection_m[0][k]),
        (rear + p.m_ra * g, p.c_rt, r.tyre_deflection_m[1][k]),
    ];
    let elastic: f64 = springs
        .iter()
        .map(|(f, c, s)| 0.5 * c * (f / c + s).powi(2))
        .sum();
    kin + grav + elastic
}

#[test]
fn linear_exact_run_balances_energy_on_the_default_road() {
    let p = BusParams::ik301();
    let sim = simulate(&p.into(), road::default_road(), &RunConfig::default()).unwrap();
    let d = sim.response.dissipation;
    let b = d.balance;
    eprintln!("linear exact, default road: {d:#?}");
    // The stored-energy change from absolute heights and total spring compressions, against
    // the meter's relative-to-static bookkeeping.
    let n = sim.response.len() - 1;
    let stored =
        total_energy_linear(&p, &sim.response, n) - total_energy_linear(&p, &sim.response, 0);
    assert!(
        (stored - b.kinetic_change_j - b.potential_change_j).abs() <= 1e-6 * b.dissipated_j,
        "{stored} vs {}",
        b.kinetic_change_j + b.potential_change_j
    );
    // Stated tolerance: 1e-7 of the dissipated energy (Hermite quadrature, O(h^4); observed
    // about 2e-9).
    assert!(b.residual_j.abs() <= 1e-7 * b.dissipated_j, "{b:?}");
    assert!(d.mean_power_w.to_array().iter().all(|w| *w >= 0.0));
    let t = sim.run.duration_s;
    assert!((d.total_mean_power_w - b.dissipated_j / t).abs() <= 1e-12 * d.total_mean_power_w);
    let km = sim.run.speed_m_s() * t / 1000.0;
    assert!((d.energy_per_km_j - b.dissipated_j / km).abs() <= 1e-9 * d.energy_per_km_j);
}

/// A two-track-free profile `z = A sin(2π x/λ)` sampled every `dx` over `length`.
fn sine_road(amp: f64, wavelength: f64, length: f64, dx: f64) -> Profile {
    let n = (length / dx).round() as usize + 1;
    let x: Vec<f64> = (0..n).map(|i| i as f64 * dx).collect();
    let z = x
        .iter()
        .map(|x| amp * (2.0 * std::f64::consts::PI * x / wavelength).sin())
        .collect();
    Profile::new(x, z, "sine").unwrap()
}

#[test]
fn steady_state_damper_power_matches_the_frequency_response() {
    // Closed form: at road frequency ω the link compressions are S_i = e_i·Q (+ road for a
    // tyre) with (K − ω²M + jωC) Q = (F_k + jω F_c) ζ̂, the rear input delayed by l/V; the mean
    // power of a linear damper is ½ b ω² |S_i|².
    let p = BusParams::ik301();
    let model = Model::new(&p).unwrap();
    let (amp, wavelength, speed) = (0.01, 15.0, 80.0 / 3.6);
    let w = 2.0 * std::f64::consts::PI * speed / wavelength;
    let road = sine_road(amp, wavelength, 400.0, 0.005);
    let run = RunConfig {
        duration_s: 12.0,
        solver: SolverConfig::of(SolverKind::Exact),
        ..RunConfig::default()
    };
    let input = run.sample_input(&road, p.wheelbase()).unwrap();
    let mut states = Vec::new();
    run.solver
        .integrate(&model, &input, &State::zeros(), &mut |_, x| states.push(*x))
        .unwrap();
    // Whole periods at the end, after the transient (slowest decay 3.3 1/s) has died out.
    let period = 2.0 * std::f64::consts::PI / w;
    let periods = 10.0;
    let k0 = states.len() - 1 - ((periods * period) / run.dt_s).round() as usize;
    let mut meter = EnergyMeter::new(&p, &linear_laws(&p), run.dt_s);
    // Feed the tail only: the meter's first sample starts its record.
    for (k, x) in states.iter().enumerate().skip(k0) {
        let u = input.samples[k];
        let right = model.accelerations(x, &u, &input.rate(k));
        let left = if k > k0 {
            model.accelerations(x, &u, &input.rate(k - 1))
        } else {
            right
        };
        meter.push(k, x, &input, &left, &right);
    }
    let sim_power = meter.finish(speed).mean_power_w.to_array();
    // Frequency response.
    let j = Complex::new(0.0, 1.0);
    let delay = (-j * w * p.wheelbase() / speed).exp();
    let u_hat = SVector::<Complex<f64>, 2>::new(Complex::new(amp, 0.0), delay * amp);
    let to_c = |m: &SMatrix<f64, 6, 6>| m.map(|v| Complex::new(v, 0.0));
    let dyn_m = to_c(&model.stiffness) - to_c(&model.mass) * Complex::new(w * w, 0.0)
        + to_c(&model.damping) * (j * w);
    let f = (model.input_stiffness.map(|v| Complex::new(v, 0.0))
        + model.input_damping.map(|v| Complex::new(v, 0.0)) * (j * w))
        * u_hat;
    let q = dyn_m.lu().solve(&f).unwrap();
    let body = |arm: f64| q[dof::BODY] + q[dof::PITCH] * arm;
    let s = [
        q[dof::SEAT] - q[dof::DRIVER],
        body(p.d) - q[dof::SEAT],
        q[dof::FRONT_AXLE] - body(p.a),
        q[dof::REAR_AXLE] - body(-p.b),
        u_hat[0] - q[dof::FRONT_AXLE],
        u_hat[1] - q[dof::REAR_AXLE],
    ];
    let b = [p.b_c, p.b_s, p.b_fa, p.b_ra, p.b_ft, p.b_rt];
    for i in 0..6 {
        let want = 0.5 * b[i] * w * w * s[i].norm_sqr();
        eprintln!(
            "link {i}: simulated {:.6} W, frequency response {want:.6} W",
            sim_power[i]
        );
        // The road is a polyline at 5 mm and the input one at 1 ms: 1e-3 covers both.
        assert!(
            (sim_power[i] - want).abs() <= 1e-3 * want,
            "link {i}: {} vs {want}",
            sim_power[i]
        );
    }
}

fn check_balance(v: &Vehicle, road: &Profile, run: &RunConfig, tol: f64, what: &str) {
    let sim = simulate(v, road, run).unwrap();
    let d = sim.response.dissipation;
    let b = d.balance;
    eprintln!(
        "{what}: road work {:.3} J, dKE {:.3} J, dPE {:.3} J, dissipated {:.3} J, residual {:.3e} J ({:.2e} of dissipated); mean power {:.1} W, {:.0} J/km",
        b.road_work_j,
        b.kinetic_change_j,
        b.potential_change_j,
        b.dissipated_j,
        b.residual_j,
        b.residual_j / b.dissipated_j,
        d.total_mean_power_w,
        d.energy_per_km_j
    );
    assert!(
        b.residual_j.abs() <= tol * b.dissipated_j,
        "{what}: residual {:e} of {:e}",
        b.residual_j,
        b.dissipated_j
    );
    assert!(d.mean_power_w.to_array().iter().all(|w| *w >= 0.0), "{d:?}");
}

#[test]
fn nonlinear_example_balances_energy_on_the_pothole_road() {
    let v = example_vehicle();
    let road = pothole_road();
    check_balance(
        &v,
        &road,
        &pothole_run(SolverConfig::default()),
        1e-4,
        "example, dopri5",
    );
    let rk4 = SolverConfig {
        rk4_substeps: 4,
        ..SolverConfig::of(SolverKind::Rk4)
    };
    check_balance(&v, &road, &pothole_run(rk4), 1e-4, "example, rk4 x4");
}

#[test]
fn tabulated_dampers_balance_energy() {
    let mut v = example_vehicle();
    // A dyno-like digressive curve, rebound about three times compression.
    let table = DamperTable {
        velocity_m_s: vec![-1.0, -0.3, -0.1, 0.0, 0.1, 0.3, 1.0],
        force_n: vec![-90e3, -48e3, -18e3, 0.0, 6e3, 16e3, 30e3],
    };
    for s in [&mut v.nonlinear.front, &mut v.nonlinear.rear] {
        s.rebound_ratio = 1.0;
        s.damper_table = Some(table.clone());
    }
    let road = pothole_road();
    check_balance(
        &v,
        &road,
        &pothole_run(SolverConfig::default()),
        1e-4,
        "damper tables, dopri5",
    );
}

#[test]
fn lift_off_alone_balances_energy() {
    let v = Vehicle {
        params: BusParams::ik301(),
        nonlinear: Nonlinear {
            tyre_lift_off: true,
            seat_separation: true,
            ..Nonlinear::default()
        },
    };
    check_balance(
        &v,
        &pothole_road(),
        &pothole_run(SolverConfig::default()),
        1e-4,
        "lift-off only",
    );
}
