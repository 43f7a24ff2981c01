//! Sweeps at scale: the streamed case metrics equal a full simulation's, and Monte Carlo
//! replicates over road realisations (seeds, determinism, refusals, interval coverage).

use busdyn_core::road::{RoadClass, RoadSpec};
use busdyn_core::run_metrics::RunMetrics;
use busdyn_core::solver::SolverKind;
use busdyn_core::sweep::{Axis, RoadSource, Sweep, SweepSpec, replicate_seed};
use busdyn_core::{BusParams, RunConfig, simulate};

fn json(m: &RunMetrics) -> String {
    // serde_json prints the shortest text that reads back to the same f64: equal text is
    // equal bits.
    serde_json::to_string(m).unwrap()
}

#[test]
fn streamed_case_metrics_equal_the_full_simulation_bit_for_bit() {
    // Reference: simulate (all 32 columns) + RunMetrics::of_response, the single-run route.
    let mut road = RoadSpec::default_road();
    road.iso.seed = 7;
    let mut rough = RoadSpec::default_road();
    rough.class = Some(RoadClass::C);
    rough.iso = busdyn_core::road::Iso8608::class(RoadClass::C, 250.0, 0.05, 11);
    let mut rk4 = RunConfig::default();
    rk4.solver.kind = SolverKind::Rk4;
    let mut eq = RunConfig {
        duration_s: 3.0,
        ..RunConfig::default()
    };
    eq.initial = busdyn_core::run::InitialState::Equilibrium;
    for (road, run, vary) in [
        (
            RoadSpec::default_road(),
            RunConfig::default(),
            "stiffness=-50,50",
        ),
        (road, RunConfig::default(), "damping=-50,0,50"),
        (rough, RunConfig::default(), "speed_kmh=40,120"),
        (RoadSpec::default_road(), rk4, "b_ft=scale:0.5,2"),
        (RoadSpec::default_road(), eq, "m_d=-20,20"),
    ] {
        let spec = SweepSpec {
            vehicle: BusParams::ik301().into(),
            road: RoadSource::Synthetic(road.clone()),
            run,
            axes: vec![Axis::parse(vary).unwrap()],
        };
        let res = Sweep::new(&spec).threads(2).run().unwrap();
        let profile = spec.road.build(None, None).unwrap();
        for case in &res.cases {
            let mut r = run;
            r.speed_kmh = case.speed_kmh;
            let sim = simulate(&case.params.into(), &profile, &r).unwrap();
            let full = RunMetrics::of_response(&sim.model, &sim.run, &sim.response).unwrap();
            assert_eq!(
                json(&case.metrics),
                json(&full),
                "{vary}, case {}",
                case.index
            );
        }
    }
}

fn small_spec(seed: u64) -> SweepSpec {
    let mut road = RoadSpec::default_road();
    road.iso.seed = seed;
    SweepSpec {
        vehicle: BusParams::ik301().into(),
        road: RoadSource::Synthetic(road),
        run: RunConfig {
            duration_s: 4.0,
            ..RunConfig::default()
        },
        axes: vec![Axis::parse("stiffness=-50,50").unwrap()],
    }
}

#[test]
fn replicates_are_deterministic_for_any_thread_count_and_start_at_the_plain_sweep() {
    // Seed 7, not the default road's 2021: the plain sweep on the default road uses the shipped
    // profile, which matches its recipe rebuilt from seed 2021 only to about 1e-12.
    let spec = small_spec(7);
    let one = Sweep::new(&spec).threads(1).replicates(5).unwrap();
    for threads in [2, 3] {
        let many = Sweep::new(&spec).threads(threads).replicates(5).unwrap();
        assert_eq!(one.columns(), many.columns(), "{threads} threads");
    }
    assert_eq!(one.seeds[0], 7);
    assert_eq!(one.seeds[3], replicate_seed(7, 3));
    // Replicate 0 is the plain sweep on the road's own seed.
    let plain = Sweep::new(&spec).threads(2).run().unwrap();
    assert_eq!(one.first.columns(), plain.columns());
    let names: Vec<String> = one.columns().into_iter().map(|c| c.0).collect();
    for n in [
        "aw_m_s2_mean",
        "aw_m_s2_std",
        "aw_m_s2_ci95_lo",
        "aw_m_s2_ci95_hi",
    ] {
        assert!(names.iter().any(|c| c == n), "{n} in {names:?}");
    }
    // Mean and interval by hand from the five replicates (run each seed as a plain sweep).
    let aw: Vec<f64> = one
        .seeds
        .iter()
        .map(|&s| {
            let r = Sweep::new(&small_spec(s)).threads(1).run().unwrap();
            r.cases[1].metrics.comfort.as_ref().unwrap().aw
        })
        .collect();
    let mean = aw.iter().sum::<f64>() / 5.0;
    let s = one.points[1].metric("aw_m_s2").unwrap();
    assert!((s.mean - mean).abs() < 1e-15 * mean);
    let sd = (aw.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 4.0).sqrt();
    // t(0.975, 4) = 2.776 (Student's table).
    assert!((s.half_width() - 2.776 * sd / 5f64.sqrt()).abs() < 1e-3 * s.half_width());
}

#[test]
fn replicates_are_refused_clearly() {
    let spec = small_spec(1);
    let err = |spec: &SweepSpec, n| {
        Sweep::new(spec)
            .threads(1)
            .replicates(n)
            .unwrap_err()
            .to_string()
    };
    let e = err(&spec, 1);
    assert!(
        e.contains("replicates") && e.contains('1') && e.contains("2 to"),
        "{e}"
    );
    let mut fixed = spec.clone();
    fixed.road = RoadSource::Fixed(spec.road.build(None, None).unwrap());
    let e = err(&fixed, 4);
    assert!(
        e.contains("measured") && e.contains("synthetic road"),
        "{e}"
    );
    let mut seeded = spec.clone();
    seeded.axes.push(Axis::parse("seed=1,2").unwrap());
    let e = err(&seeded, 4);
    assert!(e.contains("seed axis"), "{e}");
}

#[test]
fn the_95_percent_interval_covers_the_long_run_mean_at_the_expected_rate() {
    // Small study: the nominal bus, 4 s of the default road recipe (class A, band-passed, with
    // its bump) at 80 km/h. The long-run value of a metric is its mean over 600 realisations
    // (seeds from base 900 001, independent of the studies'); 40 studies of N = 8 realisations
    // each (base seeds 1..=40) give 40 intervals of the front DLC, each of which should cover
    // it with probability 0.95 (a little less, since the reference has its own error, about
    // 1/8 of a half-width). Binomial(40, 0.94): mean 37.6, P(at most 33 covered) ≈ 0.6 %.
    let nominal = |mut s: SweepSpec| {
        s.axes = vec![Axis::parse("stiffness=0").unwrap()];
        s
    };
    let reference = Sweep::new(&nominal(small_spec(900_001)))
        .threads(2)
        .replicates(600)
        .unwrap();
    let truth = reference.points[0].metric("dlc_front").unwrap().mean;
    let covered = (1..=40u64)
        .filter(|&base| {
            let r = Sweep::new(&nominal(small_spec(base)))
                .threads(2)
                .replicates(8)
                .unwrap();
            let s = r.points[0].metric("dlc_front").unwrap();
            s.ci95_lo <= truth && truth <= s.ci95_hi
        })
        .count();
    assert!(covered >= 34, "{covered} of 40 intervals cover {truth}");
    eprintln!("coverage: {covered} of 40 intervals cover the long-run DLC {truth}");
}

/// A chunked sweep's chunks, concatenated, are the whole sweep: same rows, same columns (also
/// when the first chunk holds only linear cases of a grid with nonlinear ones, so the event
/// columns must be there from the first chunk on), and the digest keeps what the tables and
/// heat maps read.
#[test]
fn chunks_concatenate_to_the_whole_sweep_and_the_digest_keeps_what_tables_need() {
    use busdyn_core::sweep::{ColumnData, PaperGrid, ROWS_SHOWN, Sweep, SweepDigest, heat_maps};
    let concat = |parts: &[Vec<(String, ColumnData)>]| {
        let mut all = parts[0].clone();
        for p in &parts[1..] {
            for ((name, col), (pname, pcol)) in all.iter_mut().zip(p) {
                assert_eq!(name, pname);
                match (col, pcol) {
                    (ColumnData::Number(a), ColumnData::Number(b)) => a.extend(b),
                    (ColumnData::Text(a), ColumnData::Text(b)) => a.extend(b.iter().cloned()),
                    _ => panic!("column {name} changed kind"),
                }
            }
        }
        all
    };
    let run = RunConfig {
        duration_s: 1.5,
        ..RunConfig::default()
    };
    let spec = |axes: &[&str]| SweepSpec {
        vehicle: BusParams::ik301().into(),
        road: RoadSource::Synthetic(RoadSpec::default_road()),
        run,
        axes: axes.iter().map(|a| Axis::parse(a).unwrap()).collect(),
    };
    // rebound_ratio 1 is the linear damper: the first 3 cases are linear, the other 6 not.
    let nonlinear_grid = spec(&["rebound_ratio=1,2,3", "stiffness=-20,0,20"]);
    let paper_grid = spec(&["stiffness=-50:50:7", "damping=-50:50:5"]);
    for (s, chunk) in [(&nonlinear_grid, 4), (&paper_grid, 1), (&paper_grid, 10)] {
        let whole = Sweep::new(s).threads(2).run().unwrap();
        let mut parts = Vec::new();
        let mut digest = SweepDigest::new(&s.axes, true);
        Sweep::new(s)
            .threads(2)
            .chunked(chunk, &mut |part| {
                parts.push(part.columns());
                digest.take(part);
                Ok(())
            })
            .unwrap();
        assert_eq!(concat(&parts), whole.columns(), "chunks of {chunk}");
        assert_eq!(digest.total(), whole.cases.len());
        let kept = digest.kept();
        let shown = ROWS_SHOWN.min(whole.cases.len());
        assert!(kept.cases.iter().take(shown).map(|c| c.index).eq(0..shown));
        // The paper grid must be seen as one in both, or its checks below would be skipped.
        let is_paper = std::ptr::eq(s, &paper_grid);
        assert_eq!(PaperGrid::of(&whole).is_some(), is_paper);
        assert_eq!(PaperGrid::of(&kept).is_some(), is_paper);
        if let (Some(g), Some(k)) = (PaperGrid::of(&whole), PaperGrid::of(&kept)) {
            let (ws, ks) = (g.slices().unwrap(), k.slices().unwrap());
            for (w, k) in ws.iter().zip(&ks) {
                assert_eq!(json_all(&w.cases), json_all(&k.cases));
            }
            for m in heat_maps() {
                for (i, row) in g.surface(m.get).iter().enumerate() {
                    for (j, v) in row.iter().enumerate() {
                        assert_eq!(digest.mapped_value(m, &[i, j]), Some(*v), "{}", m.column);
                    }
                }
            }
        }
    }
    // A range of the grid in chunks (Python's and Dask's path) is that range of the sweep.
    let part = Sweep::new(&paper_grid)
        .threads(2)
        .cases(3..17)
        .run()
        .unwrap()
        .columns();
    let mut pieces = Vec::new();
    Sweep::new(&paper_grid)
        .threads(1)
        .cases(3..17)
        .chunked(4, &mut |p| {
            assert!(p.cases.len() <= 4 && p.cases[0].index >= 3);
            pieces.push(p.columns());
            Ok(())
        })
        .unwrap();
    assert_eq!((pieces.len(), concat(&pieces)), (4, part.clone()));
    let table = Sweep::new(&paper_grid)
        .threads(2)
        .cases(3..17)
        .table()
        .unwrap();
    assert_eq!(table, part);
    for bad in [5..5, 30..40] {
        let e = Sweep::new(&paper_grid)
            .threads(1)
            .cases(bad)
            .table()
            .unwrap_err()
            .to_string();
        assert!(e.contains("sweep cases") && e.contains("0..35"), "{e}");
    }
    // A nonlinear case in the last chunk only: the event columns are in the first chunk.
    let first_chunk_names: Vec<String> = {
        let mut names = Vec::new();
        Sweep::new(&nonlinear_grid)
            .threads(1)
            .chunked(3, &mut |part| {
                if names.is_empty() {
                    assert!(part.cases.iter().all(|c| c.metrics.events.is_none()));
                    names = part.columns().into_iter().map(|(n, _)| n).collect();
                }
                Ok(())
            })
            .unwrap();
        names
    };
    assert!(
        first_chunk_names
            .iter()
            .any(|n| n == "airborne_fraction_front")
    );
    // A sink's error stops the sweep and comes back as it is.
    let mut calls = 0;
    let e = Sweep::new(&paper_grid)
        .threads(1)
        .chunked(5, &mut |_| {
            calls += 1;
            Err(busdyn_core::BusdynError::invalid("sink", "full", "room"))
        })
        .unwrap_err();
    assert_eq!((calls, e.to_string().contains("sink")), (1, true));
    assert!(
        Sweep::new(&paper_grid)
            .threads(1)
            .chunked(0, &mut |_| Ok(()))
            .unwrap_err()
            .to_string()
            .contains("chunk")
    );
}

fn json_all(ms: &[&RunMetrics]) -> Vec<String> {
    ms.iter().map(|m| json(m)).collect()
}
