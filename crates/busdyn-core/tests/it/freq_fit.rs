//! Road fit: recovery of a known road from its own spectral figures, optimality of the fit
//! checked with independent evaluations around it, the paper's nominal figures (Sekulić et al.
//! 2021, Table 4 a_w 0.418 m/s², Table 6 DLC 0.074/0.070, Table 3 simulated driver standard
//! deviation 0.93 m/s²), and bad targets.

use busdyn_core::BusParams;
use busdyn_core::freq::SpectralRoad;
use busdyn_core::freq::fit::{FitTarget, RoadFitConfig, fit_road, parse_targets};
use busdyn_core::freq::spectral::evaluate;
use busdyn_core::road::RoadClass;

#[test]
fn fit_recovers_the_road_that_produced_the_targets() {
    let p = BusParams::ik301();
    let truth = SpectralRoad::default_road().with_level(80e-6, 2.4);
    let r = evaluate(&p, &truth, 80.0).unwrap();
    let targets = vec![
        FitTarget {
            name: "aw_m_s2".into(),
            value: r.aw_m_s2,
        },
        FitTarget {
            name: "dlc_front".into(),
            value: r.dlc_front,
        },
        FitTarget {
            name: "dlc_rear".into(),
            value: r.dlc_rear,
        },
    ];
    let fit = fit_road(&p, &targets, &RoadFitConfig::default()).unwrap();
    assert!(
        (fit.gd_n0_m3 / 80e-6 - 1.0).abs() < 1e-5,
        "{}",
        fit.gd_n0_m3
    );
    assert!((fit.waviness - 2.4).abs() < 1e-5, "{}", fit.waviness);
    assert!(fit.rms_log_residual < 1e-7);
    assert!(!fit.at_bound && !fit.waviness_fixed);
    assert_eq!(fit.iso8608_class, RoadClass::B);
}

#[test]
fn one_target_fixes_the_waviness_at_two_and_matches_exactly() {
    let p = BusParams::ik301();
    let fit = fit_road(
        &p,
        &parse_targets("aw=0.3").unwrap(),
        &RoadFitConfig::default(),
    )
    .unwrap();
    assert!(fit.waviness_fixed);
    assert_eq!(fit.waviness, 2.0);
    assert!(fit.residuals[0].rel_residual.abs() < 1e-12);
    // Independent check: a_w ∝ √Gd(n0), so Gd = Gd_A (0.3/a_w,A)².
    let a = evaluate(&p, &SpectralRoad::default_road(), 80.0).unwrap();
    let want = RoadClass::A.gd_n0() * (0.3 / a.aw_m_s2).powi(2);
    assert!(
        (fit.gd_n0_m3 / want - 1.0).abs() < 1e-10,
        "{} vs {want}",
        fit.gd_n0_m3
    );
}

/// Sum of squared log residuals of the targets on the road (gd, w), by `evaluate`.
fn objective(p: &BusParams, targets: &[FitTarget], gd: f64, w: f64) -> f64 {
    let r = evaluate(p, &SpectralRoad::default_road().with_level(gd, w), 80.0).unwrap();
    targets
        .iter()
        .map(|t| (r.quantity(&t.name).unwrap() / t.value).ln().powi(2))
        .sum()
}

#[test]
fn papers_nominal_figures_cannot_all_be_met_by_one_iso8608_road() {
    let p = BusParams::ik301();
    for text in [
        "aw=0.418,dlc_front=0.074,dlc_rear=0.070",
        "aw=0.418,dlc_front=0.074,dlc_rear=0.070,acc_driver_rms=0.93",
    ] {
        let targets = parse_targets(text).unwrap();
        let fit = fit_road(&p, &targets, &RoadFitConfig::default()).unwrap();
        eprintln!(
            "{text}: Gd(n0) {:.3e} m^3 (class {}), w {:.3}{}, rms log residual {:.3}",
            fit.gd_n0_m3,
            fit.iso8608_class,
            fit.waviness,
            if fit.at_bound { " (at a bound)" } else { "" },
            fit.rms_log_residual
        );
        for r in &fit.residuals {
            eprintln!(
                "  {}: target {} fitted {:.4} ({:+.1} %)",
                r.name,
                r.target,
                r.fitted,
                100.0 * r.rel_residual
            );
        }
        // The paper's a_w is high for its DLC: every ISO 8608 road within the bounds leaves
        // a_w low and DLC high by more than 10 %.
        let aw = &fit.residuals[0];
        assert!(aw.rel_residual < -0.1, "{aw:?}");
        assert!(fit.residuals[1].rel_residual > 0.1);
        // The fit is a minimum: independent evaluations around it are no better (w may sit on
        // its upper bound, 3.5, where only the inward step counts).
        let j0 = objective(&p, &targets, fit.gd_n0_m3, fit.waviness);
        assert!((j0 / (fit.rms_log_residual.powi(2) * targets.len() as f64) - 1.0).abs() < 1e-9);
        for (dg, dw) in [(1.02, 0.0), (0.98, 0.0), (1.0, -0.02), (1.0, 0.02)] {
            let w = fit.waviness + dw;
            if w > RoadFitConfig::default().waviness_bounds.1 {
                continue;
            }
            let j = objective(&p, &targets, fit.gd_n0_m3 * dg, w);
            assert!(j >= j0 * (1.0 - 1e-9), "({dg}, {dw}): {j} < {j0}");
        }
    }
}

#[test]
fn bad_targets_and_bounds_are_refused() {
    let e = parse_targets("aw=0.4,cf_front=1.3")
        .unwrap_err()
        .to_string();
    assert!(e.contains("cf_front") && e.contains("dlc_front"), "{e}");
    let e = parse_targets("aw=abc").unwrap_err().to_string();
    assert!(e.contains("abc") && e.contains("positive number"), "{e}");
    let e = parse_targets("aw").unwrap_err().to_string();
    assert!(e.contains("name=value"), "{e}");
    let e = parse_targets("aw=-0.4").unwrap_err().to_string();
    assert!(e.contains("-0.4") && e.contains("positive"), "{e}");
    let e = parse_targets("aw=0.4,aw_m_s2=0.5").unwrap_err().to_string();
    assert!(e.contains("twice"), "{e}");
    assert!(
        parse_targets(" ")
            .unwrap_err()
            .to_string()
            .contains("at least one")
    );
    let p = BusParams::ik301();
    let t = parse_targets("dlc_rear=0.07").unwrap();
    let cfg = RoadFitConfig {
        gd_n0_bounds_m3: (0.0, 1.0),
        ..RoadFitConfig::default()
    };
    let e = fit_road(&p, &t, &cfg).unwrap_err().to_string();
    assert!(e.contains("Gd(n0) bounds"), "{e}");
    let cfg = RoadFitConfig {
        speed_kmh: -3.0,
        ..RoadFitConfig::default()
    };
    assert!(
        fit_road(&p, &t, &cfg)
            .unwrap_err()
            .to_string()
            .contains("speed")
    );
    // A target the bounds cannot reach ends on the bound and says so.
    let cfg = RoadFitConfig {
        gd_n0_bounds_m3: (1e-6, 2e-6),
        ..RoadFitConfig::default()
    };
    let fit = fit_road(&p, &t, &cfg).unwrap();
    assert!(fit.at_bound && (fit.gd_n0_m3 - 2e-6).abs() < 1e-15);
}
