//! Sweeps: the same numbers on any thread count, each case equal to a single `simulate` of
//! its parameters, grid order, and clear errors for bad axes.

use busdyn_core::run_metrics::RunMetrics;
use busdyn_core::sweep::{Axis, RoadSource, Sweep, SweepSpec, paper_axes};
use busdyn_core::{BusParams, RunConfig, road, simulate};

fn paper_spec() -> SweepSpec {
    SweepSpec {
        vehicle: BusParams::ik301().into(),
        road: RoadSource::default_road(),
        run: RunConfig::default(),
        axes: paper_axes(5).unwrap(),
    }
}

#[test]
fn results_are_identical_for_any_thread_count() {
    let spec = paper_spec();
    let one = Sweep::new(&spec).threads(1).run().unwrap();
    for threads in [2, 3, 8] {
        let many = Sweep::new(&spec).threads(threads).run().unwrap();
        assert_eq!(one.columns(), many.columns(), "{threads} threads");
    }
    assert_eq!(one.cases.len(), 25);
}

#[test]
fn each_case_equals_a_single_simulation_of_its_parameters() {
    let spec = paper_spec();
    let res = Sweep::new(&spec).threads(2).run().unwrap();
    // Stiffness +50 %, damping -25 %: the grid puts stiffness first.
    let case = res.at(&[4, 1]).unwrap();
    let mut p = BusParams::ik301();
    p.c_fa *= 1.5;
    p.c_ra *= 1.5;
    p.b_fa *= 0.75;
    p.b_ra *= 0.75;
    assert_eq!(case.params, p);
    let sim = simulate(&p.into(), road::default_road(), &RunConfig::default()).unwrap();
    let m = RunMetrics::of_response(&sim.model, &sim.run, &sim.response).unwrap();
    assert_eq!(
        case.metrics.comfort.as_ref().unwrap().aw,
        m.comfort.as_ref().unwrap().aw
    );
    assert_eq!(case.metrics.front_axle_load.dlc, m.front_axle_load.dlc);
    assert_eq!(
        case.metrics.rear_axle_load.crest_factor,
        m.rear_axle_load.crest_factor
    );
    // The paper's −25 % damping is 60 000 / 67 500 N s/m (its Table 2 misprints 80 000 / 90 000).
    assert_eq!(res.at(&[2, 1]).unwrap().params.b_fa, 60_000.0);
    assert_eq!(res.at(&[2, 1]).unwrap().params.b_ra, 67_500.0);
}

#[test]
fn paper_trends_hold_on_the_default_road() {
    // The paper (Tables 4, 6, 7): a_w and DLC rise with stiffness; CF falls with damping.
    let res = Sweep::new(&paper_spec()).threads(2).run().unwrap();
    let aw = |i, j| {
        res.at(&[i, j])
            .unwrap()
            .metrics
            .comfort
            .as_ref()
            .unwrap()
            .aw
    };
    for i in 0..4 {
        assert!(aw(i + 1, 2) > aw(i, 2), "a_w must rise with stiffness");
    }
    let dlc_f = |i, j| res.at(&[i, j]).unwrap().metrics.front_axle_load.dlc;
    assert!(dlc_f(4, 2) > dlc_f(0, 2));
}

#[test]
fn seed_and_speed_axes_and_absolute_values() {
    let spec = SweepSpec {
        axes: vec![
            Axis::parse("seed=1,2").unwrap(),
            Axis::parse("speed_kmh=60,80").unwrap(),
            Axis::parse("c_fa=abs:300000,400000").unwrap(),
        ],
        ..paper_spec()
    };
    let res = Sweep::new(&spec).threads(2).run().unwrap();
    assert_eq!(res.cases.len(), 8);
    assert_eq!(res.cases[0].seed, Some(1));
    assert_eq!(res.cases[7].seed, Some(2));
    assert_eq!(res.cases[1].params.c_fa, 400_000.0);
    assert_eq!(res.cases[2].speed_kmh, 80.0);
    // Different seeds give different roads, hence different results.
    assert_ne!(
        res.cases[0].metrics.comfort.as_ref().unwrap().aw,
        res.cases[4].metrics.comfort.as_ref().unwrap().aw
    );
}

#[test]
fn bad_axes_and_threads_are_rejected_clearly() {
    let e = Axis::parse("stifness=-50,50").unwrap_err().to_string();
    assert!(
        e.contains("stifness") && e.contains("stiffness") && e.contains("c_fa"),
        "{e}"
    );
    let e = Axis::parse("damping=").unwrap_err().to_string();
    assert!(e.contains("empty"), "{e}");
    let e = Axis::parse("damping=-50:50:0").unwrap_err().to_string();
    assert!(e.contains("COUNT = 0"), "{e}");
    let e = Axis::parse("stiffness=-100,0").unwrap_err().to_string();
    assert!(e.contains("-100") && e.contains("positive"), "{e}");
    let e = Axis::parse("damping=scale:0,1").unwrap_err().to_string();
    assert!(e.contains("positive scale"), "{e}");
    assert!(
        Axis::parse("c_fa=abs:-5").is_ok(),
        "absolute values are checked when the sweep starts"
    );
    let spec = SweepSpec {
        axes: vec![Axis::parse("c_fa=abs:-5").unwrap()],
        ..paper_spec()
    };
    let e = Sweep::new(&spec).threads(1).run().unwrap_err().to_string();
    assert!(
        e.contains("sweep axis c_fa value = -5") && e.contains("positive"),
        "{e}"
    );
    let e = Sweep::new(&paper_spec())
        .threads(0)
        .run()
        .unwrap_err()
        .to_string();
    assert!(e.contains("threads") && e.contains("1 to 1024"), "{e}");
    let e = Sweep::new(&paper_spec())
        .threads(30_000)
        .run()
        .unwrap_err()
        .to_string();
    assert!(e.contains("30000") && e.contains("1 to 1024"), "{e}");
    // Two axes on the same parameter would silently override each other.
    for (a, b) in [
        ("stiffness=10", "stiffness=-20,20"),
        ("stiffness=-50,50", "c_fa=abs:100000"),
        ("speed_kmh=60", "speed=80"),
    ] {
        let spec = SweepSpec {
            axes: vec![Axis::parse(a).unwrap(), Axis::parse(b).unwrap()],
            ..paper_spec()
        };
        let e = Sweep::new(&spec).threads(1).run().unwrap_err().to_string();
        assert!(e.contains("change different things"), "{a} {b}: {e}");
    }
    let fixed = SweepSpec {
        road: RoadSource::Fixed(road::default_road().clone()),
        axes: vec![Axis::parse("seed=1,2").unwrap()],
        ..paper_spec()
    };
    assert!(
        Sweep::new(&fixed)
            .threads(1)
            .run()
            .unwrap_err()
            .to_string()
            .contains("synthetic road")
    );
}

#[test]
fn absolute_axes_name_their_unit() {
    let spec = SweepSpec {
        axes: vec![
            Axis::parse("stiffness=abs:300000,400000").unwrap(),
            Axis::parse("j_y=abs:1e5").unwrap(),
        ],
        ..paper_spec()
    };
    let names: Vec<String> = Sweep::new(&spec)
        .threads(2)
        .run()
        .unwrap()
        .columns()
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    assert_eq!(
        &names[..6],
        [
            "case",
            "stiffness_n_m",
            "j_y_kg_m2",
            "c_fa_n_m",
            "c_ra_n_m",
            "aw_m_s2"
        ]
    );
}

#[test]
fn grid_ranges_are_inclusive() {
    let a = Axis::parse("stiffness=-50:50:5").unwrap();
    assert_eq!(a.numbers().unwrap(), [-50.0, -25.0, 0.0, 25.0, 50.0]);
    assert_eq!(
        paper_axes(3).unwrap()[1].numbers().unwrap(),
        [-50.0, 0.0, 50.0]
    );
    assert!(paper_axes(1).is_err());
}

#[test]
fn result_columns_hold_the_metrics_they_name() {
    // Every metric column against the field of the case's RunMetrics it claims to be.
    let res = Sweep::new(&paper_spec()).threads(2).run().unwrap();
    let cols = res.columns();
    let col = |name: &str| match &cols
        .iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("{name}"))
        .1
    {
        busdyn_core::sweep::ColumnData::Number(v) => v.clone(),
        busdyn_core::sweep::ColumnData::Text(_) => panic!("{name} is text"),
    };
    type Get = fn(&RunMetrics) -> f64;
    let checks: [(&str, Get); 12] = [
        ("aw_m_s2", |m| m.comfort.as_ref().unwrap().aw),
        ("aw_freq_m_s2", |m| m.comfort.as_ref().unwrap().aw_freq),
        ("vdv_m_s175", |m| m.comfort.as_ref().unwrap().vdv),
        ("mtvv_m_s2", |m| m.comfort.as_ref().unwrap().mtvv),
        ("dlc_front", |m| m.front_axle_load.dlc),
        ("dlc_rear", |m| m.rear_axle_load.dlc),
        ("cf_front", |m| m.front_axle_load.crest_factor),
        ("cf_rear", |m| m.rear_axle_load.crest_factor),
        ("eisenmann_rear", |m| m.rear_axle_load.eisenmann),
        ("damage4_front", |m| m.front_axle_load.power_mean_factor),
        ("seat_contact_min_n", |m| m.seat_contact_min_n),
        ("driver_acc_rms_m_s2", |m| m.driver_acceleration.rms),
    ];
    for (name, get) in checks {
        let v = col(name);
        for (c, x) in res.cases.iter().zip(&v) {
            assert_eq!(get(&c.metrics), *x, "{name}, case {}", c.index);
        }
    }
    let stiff = col("stiffness_pct");
    let c_ra = col("c_ra_n_m");
    for (c, (s, k)) in res.cases.iter().zip(stiff.iter().zip(&c_ra)) {
        assert_eq!(*k, 800_000.0 * (1.0 + s / 100.0));
        assert_eq!(c.params.c_ra, *k);
    }
}

#[test]
fn thread_requests_are_checked_with_the_range() {
    use busdyn_core::sweep::{MAX_THREADS, resolve_threads};
    assert_eq!(resolve_threads(Some(2)).unwrap(), 2);
    assert!(resolve_threads(None).unwrap() >= 1);
    for bad in [0i128, -1, MAX_THREADS as i128 + 1, 1i128 << 70] {
        let e = resolve_threads(Some(bad)).unwrap_err().to_string();
        assert!(e.contains("from 1 to 1024"), "{e}");
    }
}

#[test]
fn numeric_axis_constructors_match_the_parser() {
    use busdyn_core::sweep::ValueMode;
    // Python passes numbers; the CLI passes text. Both must give the same axis.
    assert_eq!(
        Axis::numbers_default("stiffness", vec![-50.0, 0.0, 50.0]).unwrap(),
        Axis::parse("stiffness=-50,0,50").unwrap()
    );
    assert_eq!(
        Axis::numeric("c_fa", ValueMode::Absolute, vec![3e5, 4e5]).unwrap(),
        Axis::parse("c_fa=abs:300000,400000").unwrap()
    );
    assert_eq!(
        Axis::numbers_default("speed_kmh", vec![60.0, 80.0]).unwrap(),
        Axis::parse("speed_kmh=60,80").unwrap()
    );
    assert_eq!(
        Axis::classes(vec![road::RoadClass::A, road::RoadClass::C]).unwrap(),
        Axis::parse("class=A,C").unwrap()
    );
    // Speed in per cent makes no sense and says what the axis takes.
    let e = Axis::numeric("speed_kmh", ValueMode::Percent, vec![10.0])
        .unwrap_err()
        .to_string();
    assert!(e.contains("speeds in km/h"), "{e}");
}

#[test]
fn axis_value_errors_say_what_form_the_axis_takes() {
    for (spec, form) in [
        ("stiffness=soft", "per cent changes"),
        ("speed_kmh=fast", "speeds in km/h"),
        ("seed=1.5", "whole-number seeds"),
        ("class=Z", "ISO 8608 class letters"),
        ("damping=scale:-1", "scale:"),
    ] {
        let e = Axis::parse(spec).unwrap_err().to_string();
        assert!(e.contains(form), "{spec}: {e}");
    }
    // A megabyte-long value is quoted to its first 40 characters.
    let long = format!("stiffness={}", "9".repeat(1_000_000) + "x");
    let e = Axis::parse(&long).unwrap_err().to_string();
    assert!(e.len() < 400, "{} characters", e.len());
}

#[test]
fn metric_table_names_each_column_once_and_in_csv_order() {
    use busdyn_core::sweep::{METRICS, heat_maps};
    let res = Sweep::new(&paper_spec()).threads(2).run().unwrap();
    let names: Vec<String> = res.columns().into_iter().map(|(n, _)| n).collect();
    let metric_cols: Vec<&str> = names
        .iter()
        .map(String::as_str)
        .filter(|n| METRICS.iter().any(|m| m.column == *n))
        .collect();
    let table: Vec<&str> = METRICS.iter().map(|m| m.column).collect();
    assert_eq!(metric_cols, table);
    let maps: Vec<&str> = heat_maps().filter_map(|m| m.heat_map).collect();
    assert_eq!(maps, ["aw", "dlc_front", "dlc_rear", "cf_front", "cf_rear"]);
}

#[test]
fn paper_grid_slices_are_the_lines_through_nominal() {
    use busdyn_core::sweep::PaperGrid;
    let res = Sweep::new(&paper_spec()).threads(2).run().unwrap();
    let g = PaperGrid::of(&res).unwrap();
    assert!(g.is_paper());
    assert_eq!(g.nominal(), Some((2, 2)));
    let [s, d] = g.slices().unwrap();
    for k in 0..5 {
        assert_eq!(
            s.cases[k].comfort.as_ref().unwrap().aw,
            res.at(&[k, 2])
                .unwrap()
                .metrics
                .comfort
                .as_ref()
                .unwrap()
                .aw
        );
        assert_eq!(
            d.cases[k].comfort.as_ref().unwrap().aw,
            res.at(&[2, k])
                .unwrap()
                .metrics
                .comfort
                .as_ref()
                .unwrap()
                .aw
        );
    }
    let z = g.surface(|m| m.front_axle_load.dlc);
    assert_eq!(
        z[4][1],
        res.at(&[4, 1]).unwrap().metrics.front_axle_load.dlc
    );
    // A grid without a 0 % point has no one-at-a-time lines.
    let spec = SweepSpec {
        axes: vec![
            Axis::parse("stiffness=-10,10").unwrap(),
            Axis::parse("damping=-10,10").unwrap(),
        ],
        ..paper_spec()
    };
    let res = Sweep::new(&spec).threads(1).run().unwrap();
    let g = PaperGrid::of(&res).unwrap();
    assert!(!g.is_paper() && g.slices().is_none());
}
