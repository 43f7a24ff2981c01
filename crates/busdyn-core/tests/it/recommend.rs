//! The design recommendation: Pareto fronts of hand-made points whose dominance is known, the
//! stated rule, road-friendly flags equal to each design's own modal analysis, the DLC/CF
//! verdict against the raw sweep columns on the paper's 5 × 5 study (time domain, default
//! road), and bad inputs.

use busdyn_core::BusParams;
use busdyn_core::RunConfig;
use busdyn_core::freq::modes;
use busdyn_core::metrics::ComfortLabel;
use busdyn_core::recommend::{Coordinate, DesignPoint, RecommendConfig, RecommendRule, recommend};
use busdyn_core::sweep::{RoadSource, Sweep, SweepSpec, paper_axes};

fn point(x: f64, aw: f64, dlc_f: f64, dlc_r: f64) -> DesignPoint {
    DesignPoint {
        coords: vec![Coordinate {
            name: "x".into(),
            value: x,
        }],
        params: BusParams::ik301(),
        aw_m_s2: aw,
        dlc_front: dlc_f,
        dlc_rear: dlc_r,
        cf_front: None,
        cf_rear: None,
        susp_travel_m: None,
        comfort: None,
    }
}

#[test]
fn pareto_front_holds_exactly_the_non_dominated_points() {
    let pts = vec![
        point(0.0, 0.30, 0.080, 0.070), // dominated by 1
        point(1.0, 0.25, 0.070, 0.065), // front
        point(2.0, 0.20, 0.090, 0.080), // front (best a_w)
        point(3.0, 0.35, 0.060, 0.062), // front (best DLC)
        point(4.0, 0.25, 0.070, 0.066), // dominated by 1 (equal a_w, DLC front; worse rear)
    ];
    let r = recommend(&pts, &RecommendConfig::default()).unwrap();
    assert_eq!(r.front, vec![2, 1, 3]); // by ascending a_w
    let flags: Vec<bool> = r.designs.iter().map(|d| d.pareto_optimal).collect();
    assert_eq!(flags, [false, true, true, true, false]);
    assert_eq!(r.objectives, ["aw_m_s2", "dlc_front", "dlc_rear"]);
    // Comfort labels from ISO 2631-1 Annex C where none was given: 0.35 is "a little".
    assert_eq!(
        r.designs[3].point.comfort,
        Some(ComfortLabel::ALittleUncomfortable)
    );
    assert_eq!(
        r.designs[2].point.comfort,
        Some(ComfortLabel::NotUncomfortable)
    );
    assert_eq!(r.extremes[0].argmin, 2);
    assert_eq!(r.extremes[1].argmin, 3);
    assert!(
        r.summary.contains("3 of 5 designs are Pareto-optimal"),
        "{}",
        r.summary
    );
    assert!(r.summary.contains("CF is not available"), "{}", r.summary);
}

#[test]
fn the_rule_trades_comfort_against_load_as_stated() {
    let pts = vec![
        point(0.0, 0.20, 0.090, 0.080),
        point(1.0, 0.25, 0.063, 0.064),
        point(2.0, 0.35, 0.060, 0.062),
    ];
    let rule = |tol: f64| RecommendConfig {
        rule: RecommendRule {
            dlc_tolerance_pct: tol,
            require_road_friendly: true,
        },
        include_travel: false,
    };
    // 0 %: only the lowest-DLC design; 5 %: design 1 (0.063 ≤ 1.05·0.060, 0.064 ≤ 1.05·0.062)
    // is allowed and has the better a_w; 100 %: everything, so the lowest a_w.
    assert_eq!(recommend(&pts, &rule(0.0)).unwrap().choice, Some(2));
    assert_eq!(recommend(&pts, &rule(5.0)).unwrap().choice, Some(1));
    assert_eq!(recommend(&pts, &rule(100.0)).unwrap().choice, Some(0));
    let r = recommend(&pts, &rule(5.0)).unwrap();
    assert!(r.summary.contains("Recommended (lowest a_w among road-friendly designs whose DLC on each axle is within 5 %"), "{}", r.summary);
    assert!(
        r.summary.contains("x = 1: a_w 0.250 m/s^2"),
        "{}",
        r.summary
    );
    // A design failing the road-friendly criteria is passed over when they are required.
    let mut pts = pts;
    pts[1].params.b_fa *= 0.1;
    pts[1].params.b_ra *= 0.1;
    let r = recommend(&pts, &rule(5.0)).unwrap();
    assert!(!r.designs[1].road_friendly.road_friendly);
    assert_eq!(r.choice, Some(2));
    let loose = RecommendConfig {
        rule: RecommendRule {
            dlc_tolerance_pct: 5.0,
            require_road_friendly: false,
        },
        include_travel: false,
    };
    assert_eq!(recommend(&pts, &loose).unwrap().choice, Some(1));
    // No design meets a rule that needs road-friendliness when none is road-friendly.
    for p in &mut pts {
        p.params.b_fa *= 0.1;
        p.params.b_ra *= 0.1;
    }
    let r = recommend(&pts, &rule(5.0)).unwrap();
    assert_eq!(r.choice, None);
    assert!(
        r.summary.contains("No design meets the rule")
            && r.summary.contains("none is road-friendly"),
        "{}",
        r.summary
    );
}

#[test]
fn suspension_travel_and_cf_join_the_objectives_when_given() {
    let mut pts = vec![point(0.0, 0.2, 0.07, 0.07), point(1.0, 0.2, 0.07, 0.07)];
    pts[0].susp_travel_m = Some(0.004);
    pts[1].susp_travel_m = Some(0.002);
    let cfg = RecommendConfig {
        include_travel: true,
        ..RecommendConfig::default()
    };
    let r = recommend(&pts, &cfg).unwrap();
    assert_eq!(r.front, vec![1]);
    assert_eq!(r.objectives.last().unwrap(), "susp_travel_m");
    // Without travel the two designs tie and both are on the front.
    assert_eq!(
        recommend(&pts, &RecommendConfig::default())
            .unwrap()
            .front
            .len(),
        2
    );
    // CF: design 0 has the lower CF, design 1 the lower DLC on both axles.
    let mut pts = vec![point(0.0, 0.2, 0.08, 0.08), point(1.0, 0.2, 0.07, 0.07)];
    pts[0].cf_front = Some(1.2);
    pts[0].cf_rear = Some(1.2);
    pts[1].cf_front = Some(1.3);
    pts[1].cf_rear = Some(1.3);
    let r = recommend(&pts, &RecommendConfig::default()).unwrap();
    assert_eq!(r.dlc_cf_same_minimiser, Some([false, false]));
    assert!(
        r.summary
            .contains("DLC and CF are not minimised by the same settings"),
        "{}",
        r.summary
    );
    assert_eq!(r.front.len(), 2);
}

#[test]
fn papers_study_on_the_default_road_dlc_and_cf_verdict_matches_the_sweep() {
    let spec = SweepSpec {
        vehicle: BusParams::ik301().into(),
        road: RoadSource::default_road(),
        run: RunConfig::default(),
        axes: paper_axes(5).unwrap(),
    };
    let sweep = Sweep::new(&spec).threads(2).run().unwrap();
    let points: Vec<DesignPoint> = sweep.design_points().unwrap();
    let r = recommend(&points, &RecommendConfig::default()).unwrap();
    eprintln!("{}", r.summary);
    // The verdict against the raw columns: where are DLC and CF lowest on each axle?
    let argmin = |f: &dyn Fn(&DesignPoint) -> f64| {
        (0..points.len())
            .min_by(|&a, &b| f(&points[a]).total_cmp(&f(&points[b])))
            .unwrap()
    };
    let same_front = argmin(&|p| p.dlc_front) == argmin(&|p| p.cf_front.unwrap());
    let same_rear = argmin(&|p| p.dlc_rear) == argmin(&|p| p.cf_rear.unwrap());
    assert_eq!(r.dlc_cf_same_minimiser, Some([same_front, same_rear]));
    // Every design's road-friendly flags are its own modal analysis'.
    for d in &r.designs {
        assert_eq!(
            d.road_friendly,
            modes(&d.point.params).unwrap().road_friendly
        );
    }
    // The choice obeys the rule and is the best a_w among the designs that do.
    let c = r.choice.expect("a design within 5 % of the lowest DLC");
    let (mf, mr) = (r.extremes[1].min, r.extremes[2].min);
    let ok = |p: &DesignPoint| p.dlc_front <= 1.05 * mf && p.dlc_rear <= 1.05 * mr;
    assert!(ok(&points[c]) && r.designs[c].road_friendly.road_friendly);
    for p in points.iter().filter(|p| ok(p)) {
        assert!(points[c].aw_m_s2 <= p.aw_m_s2);
    }
    assert_eq!(r.objectives.len(), 5);
}

#[test]
fn bad_design_points_are_refused_with_their_place() {
    let cfg = RecommendConfig::default();
    assert!(
        recommend(&[], &cfg)
            .unwrap_err()
            .to_string()
            .contains("at least one")
    );
    let mut pts = vec![
        point(0.0, 0.2, 0.07, 0.07),
        point(1.0, f64::NAN, 0.07, 0.07),
    ];
    let e = recommend(&pts, &cfg).unwrap_err().to_string();
    assert!(
        e.contains("design 1 (x = 1)") && e.contains("a_w") && e.contains("NaN"),
        "{e}"
    );
    pts[1].aw_m_s2 = 0.2;
    pts[0].cf_front = Some(1.3);
    pts[0].cf_rear = Some(1.3);
    let e = recommend(&pts, &cfg).unwrap_err().to_string();
    assert!(
        e.contains("design 1") && e.contains("CF front") && e.contains("every design or on none"),
        "{e}"
    );
    pts[0].cf_front = None;
    pts[0].cf_rear = None;
    let travel = RecommendConfig {
        include_travel: true,
        ..cfg
    };
    let e = recommend(&pts, &travel).unwrap_err().to_string();
    assert!(
        e.contains("suspension travel") && e.contains("missing"),
        "{e}"
    );
    let neg = RecommendConfig {
        rule: RecommendRule {
            dlc_tolerance_pct: -1.0,
            require_road_friendly: true,
        },
        ..cfg
    };
    assert!(
        recommend(&pts, &neg)
            .unwrap_err()
            .to_string()
            .contains("DLC tolerance")
    );
    pts[1].params.m = 0.0;
    let e = recommend(&pts, &cfg).unwrap_err().to_string();
    assert!(
        e.contains("design 1 (x = 1)") && e.contains("parameter m"),
        "{e}"
    );
}
