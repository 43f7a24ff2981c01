//! The spectral sweep against two independent routes: `freq::evaluate` on each case's own
//! parameters (the grid machinery adds nothing), and the time-domain sweep of the same grid on
//! long generated roads of the same spectrum (seed axis, exact solver, time-domain Wk filter),
//! within the sampling error σ_rel = 1/(2√(B_e T)) of an r.m.s. from a record of effective
//! bandwidth B_e and length T (chi-square with 2 B_e T degrees of freedom; Bendat & Piersol,
//! Random Data, §8.2), reduced by √(seeds) for the mean over seeds.

use busdyn_core::freq::spectral::{SpectralModel, TIME_DOMAIN_ONLY_COLUMNS};
use busdyn_core::freq::{GridSettings, SpectralRoad, evaluate};
use busdyn_core::road::{Iso8608, MovingAverageBandPass, RoadClass, RoadSpec};
use busdyn_core::run::InitialState;
use busdyn_core::run_metrics::RunMetrics;
use busdyn_core::sweep::{
    Axis, ColumnData, RoadSource, Sweep, SweepControl, SweepSpec, run_spectral_sweep,
};
use busdyn_core::{BusParams, RunConfig};

fn spec(road: RoadSource, axes: Vec<Axis>) -> SweepSpec {
    SweepSpec {
        vehicle: BusParams::ik301().into(),
        road,
        run: RunConfig::default(),
        axes,
    }
}

#[test]
fn every_case_equals_freq_evaluate_on_its_own_parameters() {
    let s = spec(
        RoadSource::default_road(),
        vec![
            Axis::parse("stiffness=-50,0,50").unwrap(),
            Axis::parse("damping=-25,25").unwrap(),
            Axis::parse("speed_kmh=60,80").unwrap(),
        ],
    );
    let r = run_spectral_sweep(&s, 2, SweepControl::default()).unwrap();
    assert_eq!(r.cases.len(), 12);
    let road = SpectralRoad::default_road();
    for (i, c) in r.cases.iter().enumerate() {
        assert_eq!(c.index, i, "grid order");
        let want = evaluate(&c.params, &road, c.speed_kmh).unwrap();
        assert_eq!(c.result, want, "case {i}");
    }
    // Case 7 = coords [1, 1, 1]: nominal stiffness, damping +25 %, 80 km/h.
    let c = r.at(&[1, 1, 1]).unwrap();
    assert_eq!(c.index, 7);
    assert_eq!(c.params.b_fa, BusParams::ik301().b_fa * 1.25);
    assert_eq!(c.speed_kmh, 80.0);
    // One thread gives the same rows.
    let one = run_spectral_sweep(&s, 1, SweepControl::default()).unwrap();
    assert_eq!(one.columns(), r.columns());
    // The columns say what is absent.
    let names: Vec<String> = r.columns().into_iter().map(|(n, _)| n).collect();
    for absent in TIME_DOMAIN_ONLY_COLUMNS {
        assert!(!names.iter().any(|n| n == absent), "{absent} present");
    }
    assert!(r.absent_columns.contains(&"cf_front"));
    assert!(names.contains(&"dlc_front".to_string()) && names.contains(&"comfort".to_string()));
}

#[test]
fn class_axis_sets_the_class_level() {
    let s = spec(
        RoadSource::default_road(),
        vec![Axis::parse("class=A,C").unwrap()],
    );
    let r = run_spectral_sweep(&s, 1, SweepControl::default()).unwrap();
    let c = &r.cases[1].result;
    assert_eq!(c.road.gd_n0_m3, RoadClass::C.gd_n0());
    // Response is linear in the road amplitude: class C is 4x the PSD of B, 16x of A.
    let ratio = c.aw_m_s2 / r.cases[0].result.aw_m_s2;
    assert!((ratio - 4.0).abs() < 1e-9, "{ratio}");
    match &r.columns()[1].1 {
        ColumnData::Text(t) => assert_eq!(t, &["A", "C"]),
        other => panic!("{other:?}"),
    }
}

#[test]
fn refuses_profiles_seed_axes_and_two_tracks() {
    let fixed = RoadSource::Fixed(busdyn_core::road::default_road().clone());
    let e = run_spectral_sweep(
        &spec(fixed, vec![Axis::parse("stiffness=0").unwrap()]),
        1,
        SweepControl::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("road profile") && e.contains("ISO 8608"), "{e}");
    let e = run_spectral_sweep(
        &spec(
            RoadSource::default_road(),
            vec![Axis::parse("seed=1,2").unwrap()],
        ),
        1,
        SweepControl::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("seed") && e.contains("--method time"), "{e}");
    let mut two = RoadSpec::default_road();
    two.iso.tracks = 2;
    let e = run_spectral_sweep(
        &spec(
            RoadSource::Synthetic(two),
            vec![Axis::parse("stiffness=0").unwrap()],
        ),
        1,
        SweepControl::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("2 tracks") && e.contains("one track"), "{e}");
}

/// A compared quantity: name, spectral value, sampling σ, how to read it from a time-domain run.
type Quantity = (&'static str, f64, f64, fn(&RunMetrics) -> f64);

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
fn spectral_sweep_agrees_with_the_time_domain_sweep_on_long_roads() {
    // Class A, 2000 m at 0.05 m, the paper's band-pass, no bump; 80 km/h for 88 s from
    // equilibrium (exact solver, 1 kHz). The time-domain metrics use the whole record.
    let iso = Iso8608::class(RoadClass::A, 2000.0, 0.05, 1);
    let recipe = RoadSpec {
        iso,
        class: Some(RoadClass::A),
        bump: None,
        bandpass: Some(MovingAverageBandPass::PAPER),
        zero_start: false,
    };
    let axes = vec![
        Axis::parse("stiffness=-50,50").unwrap(),
        Axis::parse("damping=-50,50").unwrap(),
    ];
    let seeds = [1u64, 2, 3, 4];
    let mut td_axes = axes.clone();
    td_axes.push(Axis::parse(&format!("seed={}", seeds.map(|s| s.to_string()).join(","))).unwrap());
    let mut td_spec = spec(RoadSource::Synthetic(recipe.clone()), td_axes);
    td_spec.run = RunConfig {
        duration_s: 88.0,
        initial: InitialState::Equilibrium,
        ..RunConfig::default()
    };
    let td = Sweep::new(&td_spec).threads(2).run().unwrap();
    let sp = run_spectral_sweep(
        &spec(RoadSource::Synthetic(recipe.clone()), axes),
        2,
        SweepControl::default(),
    )
    .unwrap();
    let road = SpectralRoad::from_spec(&recipe);
    let t_rec = 88.0;
    let n = seeds.len() as f64;
    let mut worst: f64 = 0.0;
    for i in 0..2 {
        for j in 0..2 {
            let c = sp.at(&[i, j]).unwrap();
            let m = SpectralModel::new(&c.params, &road, 80.0, &GridSettings::default()).unwrap();
            let d = m.psd(&road).unwrap();
            let col = |name: &str| &d.columns.iter().find(|c| c.name == name).unwrap().values;
            let sigma = |name: &str| 0.5 / (bandwidth(&d.frequency_hz, col(name)) * t_rec).sqrt();
            let q: [Quantity; 3] = [
                (
                    "a_w",
                    c.result.aw_m_s2,
                    sigma("psd_acc_driver_wk_m2_s4_hz"),
                    |m| m.comfort.as_ref().unwrap().aw,
                ),
                (
                    "DLC front",
                    c.result.dlc_front,
                    sigma("psd_tyre_load_front_n2_hz"),
                    |m| m.front_axle_load.dlc,
                ),
                (
                    "DLC rear",
                    c.result.dlc_rear,
                    sigma("psd_tyre_load_rear_n2_hz"),
                    |m| m.rear_axle_load.dlc,
                ),
            ];
            for (name, spectral, sig, get) in q {
                let mean = (0..seeds.len())
                    .map(|k| get(&td.at(&[i, j, k]).unwrap().metrics))
                    .sum::<f64>()
                    / n;
                let dlt = mean / spectral - 1.0;
                // Sampling error of the mean over the seeds, plus 1 % for the time domain's
                // interpolation of the 0.05 m profile and the discrete moving averages (the
                // single-case test in freq_spectral.rs finds that bias at about 0.5 %).
                let tol = 3.0 * sig / n.sqrt() + 0.01;
                eprintln!(
                    "stiffness {i} damping {j} {name}: time {mean:.5} spectral {spectral:.5} \
                     ({:+.2} %, allowed {:.2} %)",
                    100.0 * dlt,
                    100.0 * tol
                );
                worst = worst.max(dlt.abs() / tol);
                assert!(
                    dlt.abs() <= tol,
                    "{name} at ({i}, {j}): {mean} vs {spectral}"
                );
            }
        }
    }
    eprintln!("largest difference / allowed: {worst:.2}");
}
