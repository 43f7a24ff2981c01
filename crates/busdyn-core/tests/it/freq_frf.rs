//! Frequency responses against independent references: a direct complex solve of
//! `(jωI − A) X = B0 + jω B1` at every frequency, the steady-state response of a time-domain run
//! over a sinusoidal road (exact solver; both wheels, so the wheelbase delay is checked too), and
//! the physical limits (rigid lift as f → 0; the tyre alone, c_t + jω b_t, far above wheel hop).

use std::f64::consts::PI;

use busdyn_core::freq::frf::{FrequencyResponse, frf, log_frequencies};
use busdyn_core::freq::outputs::all_outputs;
use busdyn_core::model::{Model, dof};
use busdyn_core::road::Profile;
use busdyn_core::{BusParams, RunConfig, simulate};
use nalgebra::Complex;

#[test]
fn modal_route_matches_the_direct_solve_for_every_output() {
    for (label, p) in [
        ("nominal", BusParams::ik301()),
        ("soft and lightly damped", {
            let mut p = BusParams::ik301();
            p.c_fa *= 0.5;
            p.c_ra *= 0.5;
            p.b_fa *= 0.05;
            p.b_ra *= 0.05;
            p.b_s *= 0.05;
            p
        }),
    ] {
        let model = Model::new(&p).unwrap();
        let modal = FrequencyResponse::new(&model, all_outputs(&model)).unwrap();
        assert!(modal.is_modal(), "{label}: modal route expected");
        let direct = FrequencyResponse::direct(&model, all_outputs(&model));
        assert_eq!(modal.outputs().len(), 20);
        let (mut hm, mut hd) = (Vec::new(), Vec::new());
        let freqs = log_frequencies(0.01, 500.0, 301).unwrap();
        let mut peak = [0.0f64; 20];
        let mut worst = [0.0f64; 20];
        for &f in &freqs {
            modal.wheels(f, &mut hm);
            direct.wheels(f, &mut hd);
            for y in 0..20 {
                for k in 0..2 {
                    peak[y] = peak[y].max(hd[y][k].norm());
                    worst[y] = worst[y].max((hm[y][k] - hd[y][k]).norm());
                }
            }
        }
        for y in 0..20 {
            assert!(
                worst[y] <= 1e-9 * peak[y],
                "{label}, {}: modal differs from direct by {} (peak |H| {})",
                modal.outputs()[y].name,
                worst[y],
                peak[y]
            );
        }
        // The one-track response is H_f + H_r e^{−jωτ}.
        let (mut ht, tau) = (Vec::new(), 0.31);
        for &f in &freqs[..50] {
            modal.track(f, tau, &mut ht);
            direct.wheels(f, &mut hd);
            let rear = Complex::from_polar(1.0, -2.0 * PI * f * tau);
            for y in 0..20 {
                let want = hd[y][0] + hd[y][1] * rear;
                assert!((ht[y] - want).norm() <= 1e-9 * peak[y]);
            }
        }
    }
}

#[test]
fn ill_conditioned_eigenvectors_fall_back_to_the_direct_solve() {
    // A nearly defective decomposition (two eigenvectors 1e-12 apart, condition ~1e12) must not
    // be trusted: the evaluator switches to the direct solve and still gives the right answer.
    let model = Model::new(&BusParams::ik301()).unwrap();
    let mut eig = busdyn_core::freq::eigen::decompose(&model.a).unwrap();
    let c0 = eig.vectors.column(0).into_owned();
    let c1 = eig.vectors.column(1).into_owned();
    eig.vectors
        .set_column(1, &(c0 + c1 * Complex::new(1e-12, 0.0)));
    let fr = FrequencyResponse::from_decomposition(&model, &eig, all_outputs(&model));
    assert!(!fr.is_modal());
    let direct = FrequencyResponse::direct(&model, all_outputs(&model));
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for f in [0.3, 1.2, 9.0] {
        fr.track(f, 0.25, &mut a);
        direct.track(f, 0.25, &mut b);
        assert_eq!(a, b);
    }
    // The true decomposition is well conditioned and uses the modal route.
    assert!(
        FrequencyResponse::new(&model, all_outputs(&model))
            .unwrap()
            .is_modal()
    );
}

/// Complex amplitude Y of y(t) ≈ Re(Y e^{jωt}) over samples that span whole periods.
fn phasor(y: &[f64], t0: f64, dt: f64, f: f64) -> Complex<f64> {
    let w = 2.0 * PI * f;
    let n = y.len() as f64;
    let (mut a, mut b) = (0.0, 0.0);
    for (k, v) in y.iter().enumerate() {
        let t = t0 + k as f64 * dt;
        a += v * (w * t).cos();
        b += v * (w * t).sin();
    }
    Complex::new(2.0 * a / n, -2.0 * b / n)
}

#[test]
fn frf_matches_the_steady_state_of_a_time_domain_run_on_a_sine_road() {
    let p = BusParams::ik301();
    let speed_kmh = 80.0;
    let v = speed_kmh / 3.6;
    let l = p.wheelbase();
    let amp = 0.005;
    for f in [0.5, 1.5, 4.0, 9.0] {
        let lambda = v / f;
        let dx = 0.005;
        let n = (300.0 / dx) as usize;
        let x: Vec<f64> = (0..n).map(|i| i as f64 * dx).collect();
        let z: Vec<f64> = x
            .iter()
            .map(|x| amp * (2.0 * PI * x / lambda).sin())
            .collect();
        let road = Profile::new(x, z, "sine").unwrap();
        let run = RunConfig {
            speed_kmh,
            duration_s: 12.0,
            ..RunConfig::default()
        };
        let sim = simulate(&p.into(), &road, &run).unwrap();
        let r = &sim.response;
        // The last 6 s (transients have decayed by e^{−3.2·6}); whole periods at these f.
        let (k0, k1) = (6000, 12000);
        let t0 = k0 as f64 * run.dt_s;
        // Front wheel at x = l + V t: ζ1 = A sin(ωt + 2πl/λ) = Re(A e^{j(2πl/λ − π/2)} e^{jωt}).
        let z1 = Complex::from_polar(amp, 2.0 * PI * l / lambda - 0.5 * PI);
        let h = frf(&p, speed_kmh, &[f]).unwrap();
        let curve = |name: &str| {
            let c = h.outputs.iter().find(|c| c.name == name).unwrap();
            Complex::from_polar(c.magnitude[0], c.phase_deg[0].to_radians())
        };
        let static_front = sim.model.static_loads[0];
        let load: Vec<f64> = r.tyre_load_n[0][k0..k1]
            .iter()
            .map(|z| z - static_front)
            .collect();
        for (name, y) in [
            (
                "acc_driver_m_s2",
                r.acceleration[dof::DRIVER][k0..k1].to_vec(),
            ),
            (
                "acc_pitch_rad_s2",
                r.acceleration[dof::PITCH][k0..k1].to_vec(),
            ),
            ("load_front_tyre_n", load),
            (
                "deflection_rear_suspension_m",
                r.suspension_deflection_m[1][k0..k1].to_vec(),
            ),
        ] {
            let got = phasor(&y, t0, run.dt_s, f);
            let want = curve(name) * z1;
            // Linear interpolation of the road (0.005 m) and of the input in time (1 ms)
            // attenuate by ≤ (π f dt)²/3 ≈ 3e-4 at 9 Hz.
            assert!(
                (got - want).norm() <= 1e-3 * want.norm(),
                "{name} at {f} Hz: time domain {got}, FRF {want}"
            );
        }
    }
}

#[test]
fn frf_limits_rigid_lift_at_low_frequency_and_bare_tyre_at_high_frequency() {
    let p = BusParams::ik301();
    let h = frf(&p, 80.0, &[1e-4, 2000.0]).unwrap();
    let get = |name: &str| h.outputs.iter().find(|c| c.name == name).unwrap();
    // f → 0: both wheels see the same elevation; the bus rises with the road.
    for name in [
        "disp_driver_m",
        "disp_seat_m",
        "disp_body_m",
        "disp_front_axle_m",
        "disp_rear_axle_m",
    ] {
        assert!(
            (get(name).magnitude[0] - 1.0).abs() < 1e-6,
            "{name}: {}",
            get(name).magnitude[0]
        );
    }
    // … and, the rear wheel being τ later, tilts with the road slope: θ = (1 − e^{−jωτ})/l ≈
    // jω/V per metre of elevation.
    let slope = 2.0 * PI * 1e-4 / (80.0 / 3.6);
    assert!((get("disp_pitch_rad").magnitude[0] / slope - 1.0).abs() < 1e-4);
    for name in [
        "deflection_cushion_m",
        "deflection_seat_suspension_m",
        "deflection_front_suspension_m",
        "deflection_rear_suspension_m",
        "deflection_front_tyre_m",
        "deflection_rear_tyre_m",
    ] {
        assert!(get(name).magnitude[0] < 1e-6, "{name}");
    }
    // Far above wheel hop the axle barely moves and the front tyre load per metre of road is
    // the tyre alone, c_ft + jω b_ft (the damper's jω term is 47 % of c_ft at 2 kHz: a model
    // without it would be 10 % low here).
    let w = 2.0 * PI * 2000.0;
    let bare = Complex::new(p.c_ft, w * p.b_ft).norm();
    let got = get("load_front_tyre_n").magnitude[1];
    assert!((got / bare - 1.0).abs() < 2e-3, "{got} vs {bare}");
    assert!(got > 1.05 * p.c_ft);
    // Wk overlay is the ISO 2631-1 weighting.
    assert_eq!(
        h.wk_magnitude[1],
        busdyn_core::metrics::Weighting::Wk.magnitude(2000.0)
    );
    assert!((h.wheelbase_delay_s - p.wheelbase() / (80.0 / 3.6)).abs() < 1e-15);
}

#[test]
fn frf_refuses_bad_speeds_and_frequencies() {
    let p = BusParams::ik301();
    let e = frf(&p, 0.0, &[1.0]).unwrap_err().to_string();
    assert!(e.contains("speed") && e.contains("(0, 400]"), "{e}");
    let e = frf(&p, 80.0, &[1.0, f64::NAN]).unwrap_err().to_string();
    assert!(e.contains("FRF frequency") && e.contains("positive"), "{e}");
    assert!(
        frf(&p, 80.0, &[])
            .unwrap_err()
            .to_string()
            .contains("at least one")
    );
    assert!(frf(&p, 80.0, &[-1.0]).is_err());
    assert!(log_frequencies(0.0, 10.0, 10).is_err());
    assert!(log_frequencies(10.0, 1.0, 10).is_err());
    let e = log_frequencies(1.0, 10.0, 1).unwrap_err().to_string();
    assert!(e.contains("number of frequencies"), "{e}");
    let f = log_frequencies(0.1, 100.0, 4).unwrap();
    for (g, w) in f.iter().zip([0.1, 1.0, 10.0, 100.0]) {
        assert!((g / w - 1.0).abs() < 1e-12);
    }
}
