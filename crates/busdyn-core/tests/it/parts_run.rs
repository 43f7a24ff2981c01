//! Runs and metrics of vehicles from parts (`run::simulate_parts`, `parts_metrics`): the
//! IK-301 parts file against the preset's `simulate` and `RunMetrics`, the three-axle coach's
//! axle groups against its static state and load shares computed here from the histories,
//! sensors against the body they sit on, and the quarter car's steady sine response against
//! the closed-form transmissibility of its two masses.

use busdyn_core::metrics::comfort::ComfortMetrics;
use busdyn_core::metrics::road_load::spatial_damage_95;
use busdyn_core::metrics::weighting::Weighting;
use busdyn_core::model::dof;
use busdyn_core::parts;
use busdyn_core::parts_metrics::{PartsMetrics, group_tyres, spatial_damage_95_tyres};
use busdyn_core::road::{Profile, default_road};
use busdyn_core::run::simulate_parts;
use busdyn_core::run_metrics::RunMetrics;
use busdyn_core::{BusParams, InitialState, RunConfig, SolverKind, Vehicle, simulate};

/// Largest difference relative to the peak of `b`, and whether every sample is the same bits.
fn compare(a: &[f64], b: &[f64]) -> (f64, bool) {
    assert_eq!(a.len(), b.len());
    let peak = b
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let worst = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs() / peak));
    (worst, a.iter().zip(b).all(|(x, y)| x == y))
}

fn ik301_parity(initial: InitialState) {
    let run = RunConfig {
        initial,
        ..RunConfig::default()
    };
    let today = simulate(&Vehicle::linear(BusParams::ik301()), default_road(), &run).unwrap();
    let ik = parts::shipped("ik301").unwrap();
    let sim = simulate_parts(&ik, default_road(), &run).unwrap();
    let (r, p) = (&today.response, &sim.response);
    let mut rows: Vec<(String, &[f64], &[f64])> = Vec::new();
    for (j, name) in dof::NAMES.iter().enumerate() {
        rows.push((
            format!("disp {name}"),
            &p.displacement[j],
            &r.displacement[j],
        ));
        rows.push((format!("vel {name}"), &p.velocity[j], &r.velocity[j]));
        rows.push((
            format!("acc {name}"),
            &p.acceleration[j],
            &r.acceleration[j],
        ));
    }
    for i in 0..2 {
        rows.push((format!("road {i}"), &p.road_m[i], &r.road_m[i]));
        rows.push((
            format!("road rate {i}"),
            &p.road_rate_m_s[i],
            &r.road_rate_m_s[i],
        ));
        rows.push((
            format!("tyre load {i}"),
            sim.tyre_load(i),
            &r.tyre_load_n[i],
        ));
    }
    let driver = sim.column("acc_driver_m_s2").unwrap();
    rows.push((
        "driver column".into(),
        driver,
        today.response.driver_acceleration(),
    ));
    for (name, a, b) in &rows {
        let (worst, bits) = compare(a, b);
        println!("{initial} {name:>16}: worst {worst:.2e} of peak, bit for bit {bits}");
        assert!(worst <= 1e-12, "{name}: {worst:e}");
    }
    // Suspension forces: the parts' total compression force less its static value is the
    // preset's dynamic tension force with the other sign.
    for (i, link) in ["front_suspension", "rear_suspension"].iter().enumerate() {
        let st = sim.assembly.static_state.link_forces_n[2 + i];
        let f = sim.column(&format!("force_{link}_n")).unwrap();
        let dynamic: Vec<f64> = f.iter().map(|v| -(v - st)).collect();
        let (worst, _) = compare(&dynamic, &r.suspension_force_n[i]);
        println!("{initial} {link}: dynamic force worst {worst:.2e} of peak");
        assert!(worst <= 1e-12, "{link}: {worst:e}");
    }
    assert_eq!(sim.road_reference.mean_grade, r.road_reference.mean_grade);
    assert_eq!(sim.road_reference.datum_m, r.road_reference.datum_m);
}

#[test]
fn parts_run_of_the_ik301_equals_the_preset_from_equilibrium() {
    ik301_parity(InitialState::Equilibrium);
}

#[test]
fn parts_run_of_the_ik301_equals_the_preset_from_zero() {
    ik301_parity(InitialState::Zero);
}

fn close(a: f64, b: f64, what: &str) {
    let rel = (a - b).abs() / b.abs().max(f64::MIN_POSITIVE);
    assert!(rel <= 1e-12, "{what}: {a} against {b} ({rel:e})");
}

#[test]
fn parts_metrics_of_the_ik301_equal_run_metrics() {
    let run = RunConfig::default();
    let today = simulate(&Vehicle::linear(BusParams::ik301()), default_road(), &run).unwrap();
    let want = RunMetrics::of_response(&today.model, &today.run, &today.response).unwrap();
    let sim = simulate_parts(&parts::shipped("ik301").unwrap(), default_road(), &run).unwrap();
    let got = PartsMetrics::of_simulation(&sim).unwrap();
    let (c, w) = (got.comfort.unwrap(), want.comfort.unwrap());
    println!(
        "IK-301 a_w {} / {}, VDV {} / {}, MTVV {} / {}",
        c.aw, w.aw, c.vdv, w.vdv, c.mtvv, w.mtvv
    );
    for (a, b, what) in [
        (c.aw, w.aw, "a_w"),
        (c.aw_freq, w.aw_freq, "a_w (frequency)"),
        (c.vdv, w.vdv, "VDV"),
        (c.mtvv, w.mtvv, "MTVV"),
        (c.evdv, w.evdv, "eVDV"),
    ] {
        close(a, b, what);
    }
    assert_eq!(c.comfort_label, w.comfort_label);
    let stats = |name: &str| {
        &got.body_acceleration
            .iter()
            .find(|(n, _)| n == name)
            .unwrap()
            .1
    };
    for (name, w) in [
        ("driver", &want.driver_acceleration),
        ("front_axle", &want.front_axle_acceleration),
        ("rear_axle", &want.rear_axle_acceleration),
    ] {
        let g = stats(name);
        for (a, b) in [(g.rms, w.rms), (g.max, w.max), (g.min, w.min)] {
            close(a, b, name);
        }
    }
    // Tyres in link order (front, rear); the groups are the two single axles, front first.
    for (i, w) in [&want.front_axle_load, &want.rear_axle_load]
        .iter()
        .enumerate()
    {
        for g in [&got.tyres[i].load, &got.groups[i].load] {
            println!(
                "{}: DLC {} / {}, CF {}, Eisenmann {}",
                got.tyres[i].tyre, g.dlc, w.dlc, g.crest_factor, g.eisenmann
            );
            for (a, b, what) in [
                (g.dlc, w.dlc, "DLC"),
                (g.crest_factor, w.crest_factor, "crest factor"),
                (g.eisenmann, w.eisenmann, "Eisenmann"),
                (g.power_mean_factor, w.power_mean_factor, "damage"),
            ] {
                close(a, b, what);
            }
        }
    }
    close(
        got.spatial_damage_95.unwrap(),
        want.spatial_damage_95.unwrap(),
        "spatial damage",
    );
}

#[test]
fn coach_axle_groups_share_their_static_loads() {
    let coach = parts::shipped("coach3").unwrap();
    let sim = simulate_parts(&coach, default_road(), &RunConfig::default()).unwrap();
    let m = PartsMetrics::of_simulation(&sim).unwrap();
    let st = &sim.assembly.static_state.tyre_loads_n;
    // The static loads carry the weight (9.81 m/s², params::G).
    let weight = coach.total_mass_kg() * busdyn_core::params::G;
    assert!((st.iter().sum::<f64>() - weight).abs() <= 1e-9 * weight);
    for t in &m.tyres {
        println!(
            "coach tyre {:>10}: static {:.1} N, DLC {:.5}, CF {:.4}, Eisenmann {:.5}",
            t.tyre, t.load.static_load_n, t.load.dlc, t.load.crest_factor, t.load.eisenmann
        );
    }
    assert_eq!(m.groups.len(), 2, "front alone; drive and tag 1.45 m apart");
    let tandem = &m.groups[1];
    assert_eq!(tandem.tyres, ["drive_tyre", "tag_tyre"]);
    assert_eq!(tandem.load.static_load_n, st[1] + st[2]);
    // The run's mean of the summed load sits on the static sum (the road's mean is zero).
    assert!((tandem.load.mean_n - (st[1] + st[2])).abs() < 1e-3 * (st[1] + st[2]));
    let mean = |i: usize| {
        let v = sim.column(&format!(
            "tyre_load_{}_n",
            ["front_tyre", "drive_tyre", "tag_tyre"][i]
        ));
        let v = v.unwrap();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (d, t) = (mean(1), mean(2));
    let lsc = [2.0 * d / (d + t), 2.0 * t / (d + t)];
    for (a, b) in tandem.load_sharing.iter().zip(lsc) {
        assert!((a - b).abs() <= 1e-12, "{a} against {b}");
    }
    // With the mean loads on the static ones the LSC is the static share.
    let stat = [2.0 * st[1] / (st[1] + st[2]), 2.0 * st[2] / (st[1] + st[2])];
    for (a, b) in tandem.load_sharing.iter().zip(stat) {
        assert!((a - b).abs() < 1e-3);
    }
    for g in &m.groups {
        println!(
            "coach group {:?}: static {:.1} N, DLC {:.5}, CF {:.4}, Eisenmann {:.5}, LSC {:?}",
            g.tyres,
            g.load.static_load_n,
            g.load.dlc,
            g.load.crest_factor,
            g.load.eisenmann,
            g.load_sharing
        );
    }
    let c = m.comfort.as_ref().unwrap();
    println!(
        "coach driver a_w {:.4} m/s², VDV {:.4}, MTVV {:.4}",
        c.aw, c.vdv, c.mtvv
    );
    for s in &m.sensors {
        println!(
            "coach sensor {:>16}: a_w z {:.4} m/s², x {:.4} m/s²",
            s.sensor, s.aw_z_m_s2, s.aw_x_m_s2
        );
    }
    println!("coach spatial damage 95 % {:?}", m.spatial_damage_95);
    // The middle passenger sits over the body's centre of gravity: its vertical a_w is the body's.
    let body = ComfortMetrics::compute(sim.column("acc_body_m_s2").unwrap(), 1000.0, Weighting::Wk);
    assert_eq!(m.sensors[1].sensor, "middle_passenger");
    assert_eq!(m.sensors[1].aw_z_m_s2, body.unwrap().aw);
    // Fore-aft from pitch: −h θ̈ with h = 1.2 m.
    let pitch = sim.column("pitch_acc_body_rad_s2").unwrap();
    let x = sim.column("acc_middle_passenger_x_m_s2").unwrap();
    assert!(pitch.iter().zip(x).all(|(p, x)| *x == -1.2 * p));
}

#[test]
fn spatial_damage_of_any_tyre_count_is_todays_for_two() {
    let run = RunConfig::default();
    let today = simulate(&Vehicle::linear(BusParams::ik301()), default_road(), &run).unwrap();
    let [f, r] = &today.response.tyre_load_n;
    let st = today.model.static_loads;
    let delay = BusParams::ik301().wheelbase() / run.speed_m_s();
    let want = spatial_damage_95(f, st[0], r, st[1], run.dt_s, delay, 4.0).unwrap();
    let got = spatial_damage_95_tyres(&[f, r], &st, &[0.0, delay], run.dt_s, 4.0).unwrap();
    assert!((got - want).abs() <= 1e-12 * want, "{got} against {want}");
    assert!(spatial_damage_95_tyres(&[f, r], &st[..1], &[0.0, delay], run.dt_s, 4.0).is_err());
}

#[test]
fn axle_groups_join_tyres_within_two_metres() {
    assert_eq!(
        group_tyres(&[0.0, -7.0, -8.45], 2.0),
        vec![vec![0], vec![1, 2]]
    );
    assert_eq!(
        group_tyres(&[-8.45, 0.0, -7.0], 2.0),
        vec![vec![1], vec![2, 0]]
    );
    assert_eq!(group_tyres(&[0.0, -1.3, -2.6], 1.4), vec![vec![0, 1, 2]]);
    assert_eq!(group_tyres(&[3.55, -2.1], 2.0), vec![vec![0], vec![1]]);
}

/// Steady body acceleration amplitude of the quarter car on a sine road, against
/// `|ω² Z_s/U|` from the two masses' equations `[K − ω²M + iωC] Z = (k_t + iωc_t) U e_w`
/// solved by Cramer's rule here.
#[test]
fn quarter_car_sine_response_is_the_closed_form_transmissibility() {
    let qc = parts::shipped("quarter_car").unwrap();
    let (speed, f_hz, amp) = (20.0, 1.5, 0.01);
    let spacing = 0.02;
    let n = (450.0 / spacing) as usize;
    let x: Vec<f64> = (0..n).map(|i| i as f64 * spacing).collect();
    let wave = speed / f_hz;
    let z: Vec<f64> = x
        .iter()
        .map(|s| amp * (2.0 * std::f64::consts::PI * s / wave).sin())
        .collect();
    let road = Profile::new(x, z, "sine").unwrap();
    let run = RunConfig {
        speed_kmh: speed * 3.6,
        duration_s: 20.0,
        ..RunConfig::default()
    };
    let sim = simulate_parts(&qc, &road, &run).unwrap();
    let acc = sim.column("acc_body_m_s2").unwrap();
    let w = 2.0 * std::f64::consts::PI * f_hz;
    // Project the last 10 s (15 whole periods) on sin and cos.
    let k0 = acc.len() - 10_001;
    let (mut s, mut c) = (0.0, 0.0);
    for (k, a) in acc.iter().enumerate().skip(k0).take(10_000) {
        let t = k as f64 * run.dt_s;
        s += a * (w * t).sin();
        c += a * (w * t).cos();
    }
    let measured = 2.0 * (s * s + c * c).sqrt() / 10_000.0;
    let (ms, mw, ks, cs, kt, ct) = (250.0, 35.0, 16_000.0, 1_000.0, 160_000.0, 0.0);
    type C = (f64, f64);
    let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let sub = |a: C, b: C| (a.0 - b.0, a.1 - b.1);
    let a11 = (ks - w * w * ms, w * cs);
    let a12 = (-ks, -w * cs);
    let a22 = (ks + kt - w * w * mw, w * (cs + ct));
    let det = sub(mul(a11, a22), mul(a12, a12));
    let num = mul((-a12.0, -a12.1), (kt, w * ct));
    let h = (num.0 * num.0 + num.1 * num.1).sqrt() / (det.0 * det.0 + det.1 * det.1).sqrt();
    let closed = w * w * h * amp;
    println!(
        "quarter car at {f_hz} Hz: body acceleration {measured:.6} m/s², closed form {closed:.6} m/s²"
    );
    assert!(
        (measured - closed).abs() <= 1e-4 * closed,
        "{measured} against {closed}"
    );
}

#[test]
fn parts_runs_refuse_what_they_cannot_do() {
    let qc = parts::shipped("quarter_car").unwrap();
    let sim = simulate_parts(&qc, default_road(), &RunConfig::default()).unwrap();
    let e = PartsMetrics::of_simulation(&sim).unwrap_err().to_string();
    assert!(e.contains("driver"), "{e}");
    let start = RunConfig {
        front_start_m: Some(10.0),
        ..RunConfig::default()
    };
    assert!(simulate_parts(&qc, default_road(), &start).is_err());
    let mut rk4 = RunConfig::default();
    rk4.solver.kind = SolverKind::Rk4;
    let e = simulate_parts(&qc, default_road(), &rk4)
        .unwrap_err()
        .to_string();
    assert!(e.contains("rk4"), "{e}");
    let long = RunConfig {
        duration_s: 1e4,
        ..RunConfig::default()
    };
    assert!(simulate_parts(&qc, default_road(), &long).is_err());
}
