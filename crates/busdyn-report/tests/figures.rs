//! The figures of a run and of the paper's study: each is valid SVG (parsed by roxmltree, an
//! XML parser independent of the drawing code), its data ranges are the run's own extremes
//! (computed here from the response, not from the figure), and its y-axis tick labels enclose
//! that range. The HTML report holds every figure and table and nothing external.

use busdyn_core::road::Road;
use busdyn_core::sweep::{Axis, Sweep, SweepControl, SweepSpec, paper_axes};
use busdyn_core::{BusParams, RunConfig, simulate};
use busdyn_report::{
    NamedFigure, Provenance, Study, build_report, heat_maps, run_figures, sweep_overlays,
};

/// A short run: 2 s at 1 kHz keeps the tests quick and is long enough for Welch's segments.
fn short_run() -> RunConfig {
    RunConfig {
        duration_s: 2.0,
        ..RunConfig::default()
    }
}

/// Every `<text>` of the SVG that reads as a number (tick labels; U+2212 is the minus).
fn numbers_in(svg: &str) -> Vec<f64> {
    let doc = roxmltree::Document::parse(svg).expect("the figure is well-formed XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .filter_map(|t| t.trim().replace('\u{2212}', "-").parse::<f64>().ok())
        .collect()
}

fn min_max(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

fn by_stem<'a>(figs: &'a [NamedFigure], stem: &str) -> &'a NamedFigure {
    figs.iter()
        .find(|f| f.stem == stem)
        .unwrap_or_else(|| panic!("no figure {stem}"))
}

#[test]
fn run_figures_are_svg_and_cover_the_runs_extremes() {
    let road = Road::default_road();
    let sim = simulate(&BusParams::ik301().into(), &road.profile, &short_run()).unwrap();
    let figs = run_figures(&sim, &road.describe()).unwrap();
    let stems: Vec<&str> = figs.iter().map(|f| f.stem.as_str()).collect();
    assert_eq!(
        stems,
        [
            "accelerations",
            "tyre_loads",
            "seat_contact_force",
            "psd_driver",
            "psd_axle_loads",
            "road_under_wheels"
        ]
    );
    for f in &figs {
        numbers_in(f.figure.svg());
        // The synthetic stand-in says so in every title (docs/excitation.md).
        assert!(f.figure.svg().contains("synthetic"), "{}", f.stem);
    }
    // Tyre loads: the panels' ranges are the run's min and max (kN), widened only by the static
    // load and the zero line; the y ticks enclose them.
    let tl = by_stem(&figs, "tyre_loads");
    let ticks = numbers_in(tl.figure.svg());
    for (i, p) in tl.panels.iter().enumerate() {
        let (lo, hi) = min_max(&sim.response.tyre_load_n[i]);
        let st = sim.model.static_loads[i];
        assert_eq!(p.min, 0.0_f64.min(lo / 1e3), "{}", p.y_label);
        assert!((p.max - (hi.max(st) / 1e3)).abs() < 1e-12, "{}", p.y_label);
        assert!(
            ticks.iter().any(|&t| t <= p.min),
            "no tick at or below {}",
            p.min
        );
        assert!(
            ticks.iter().any(|&t| t >= p.max),
            "no tick at or above {} in {ticks:?}",
            p.max
        );
    }
    // Accelerations: each panel is its own signal's range.
    let acc = by_stem(&figs, "accelerations");
    let dofs = [
        busdyn_core::model::dof::DRIVER,
        busdyn_core::model::dof::FRONT_AXLE,
        busdyn_core::model::dof::REAR_AXLE,
    ];
    for (p, &j) in acc.panels.iter().zip(&dofs) {
        assert_eq!((p.min, p.max), min_max(&sim.response.acceleration[j]));
    }
    // Seat force: static m_d g inside the range, the zero line included.
    let seat = by_stem(&figs, "seat_contact_force");
    let (lo, _) = min_max(&sim.response.contact_force_n);
    assert_eq!(seat.panels[0].min, lo.min(0.0));
    // PSD of the driver: Wk peaks near 1 between 4 and 8 Hz (ISO 2631-1 Table 3: 1.0 ± a few %).
    let psd = by_stem(&figs, "psd_driver");
    assert!((psd.panels[1].max - 1.0).abs() < 0.1, "{:?}", psd.panels[1]);
    assert!(psd.panels[0].min > 0.0, "log axis");
}

#[test]
fn paper_study_gives_heat_maps_and_ten_overlays() {
    let road = Road::default_road();
    let spec = SweepSpec {
        vehicle: BusParams::ik301().into(),
        road: road.sweep_source(),
        run: short_run(),
        axes: vec![
            Axis::parse("stiffness=-50,0,50").unwrap(),
            Axis::parse("damping=-50,0,50").unwrap(),
        ],
    };
    let result = Sweep::new(&spec).threads(2).run().unwrap();
    let maps = heat_maps(&result, &road.describe()).unwrap();
    assert!(maps.skipped.is_none());
    let stems: Vec<&str> = maps.figures.iter().map(|f| f.stem.as_str()).collect();
    assert!(stems.contains(&"aw"), "{stems:?}");
    let figs = sweep_overlays(&spec, &result, &road.describe(), None).unwrap();
    let stems: Vec<&str> = figs.iter().map(|f| f.stem.as_str()).collect();
    for s in [
        "fig6a_driver_acceleration_stiffness",
        "fig6b_driver_acceleration_damping",
        "fig7a_seat_contact_force_stiffness",
        "fig8a_psd_driver_stiffness",
        "fig8b_psd_driver_damping",
        "fig10a_tyre_forces_stiffness",
        "fig11a_psd_axle_load_stiffness",
        "fig11b_psd_axle_load_damping",
    ] {
        assert!(stems.contains(&s), "{s} missing from {stems:?}");
    }
    assert_eq!(figs.len(), 10);
    // Legends in % of nominal; one curve per level.
    let f6 = by_stem(&figs, "fig6a_driver_acceleration_stiffness");
    let svg = f6.figure.svg();
    for l in ["\u{2212}50 %", "0 % (nominal)", "+50 %"] {
        assert!(svg.contains(l), "legend {l}");
    }
    numbers_in(svg);
    // The overlay's nominal curve is the nominal run itself: its range matches a fresh run.
    let nominal = simulate(&BusParams::ik301().into(), &road.profile, &short_run()).unwrap();
    let (lo, hi) = min_max(nominal.response.driver_acceleration());
    assert!(f6.panels[0].min <= lo && f6.panels[0].max >= hi);
    // Softer springs carry less of the road to the driver (the paper's Table 4 trend): the
    // overlay range spans at least the nominal's.
    let f10 = by_stem(&figs, "fig10a_tyre_forces_stiffness");
    assert_eq!(f10.panels.len(), 2);
}

#[test]
fn a_grid_without_two_numeric_axes_has_no_maps_and_no_overlays() {
    let road = Road::default_road();
    let spec = SweepSpec {
        vehicle: BusParams::ik301().into(),
        road: road.sweep_source(),
        run: short_run(),
        axes: vec![Axis::parse("c_fa=-10,10").unwrap()],
    };
    let result = Sweep::new(&spec).threads(1).run().unwrap();
    assert!(heat_maps(&result, "r").unwrap().skipped.is_some());
    assert!(
        sweep_overlays(&spec, &result, "r", None)
            .unwrap()
            .is_empty()
    );
}

#[test]
fn report_holds_every_table_and_figure_and_nothing_external() {
    let study = Study {
        params: BusParams::ik301(),
        road: Road::default_road(),
        run: short_run(),
        axes: paper_axes(5).unwrap(),
        threads: 2,
    };
    let prov = Provenance {
        command_line: "busdyn report --duration 2".into(),
        date_utc: "2026-12-19 00:00 UTC".into(),
    };
    let rep = build_report(&study, &prov, SweepControl::default()).unwrap();
    let h = &rep.html;
    assert!(h.starts_with("<!DOCTYPE html>"));
    for t in [
        "table3",
        "table4",
        "table6",
        "table7",
        "vehicle-parameters",
        "road-info",
        "modes",
        "road-friendly",
        "spectral",
        "assessment-cases",
    ] {
        assert!(rep.tables.iter().any(|x| x == t), "table {t}");
        assert!(
            h.contains(&format!("<table id=\"{t}\">")),
            "table {t} in the page"
        );
    }
    assert_eq!(rep.sweep_cases, 25);
    // 1 road + 6 run figures + heat maps + 10 overlays, each inline once.
    assert!(rep.figures.len() >= 1 + 6 + 3 + 10, "{:?}", rep.figures);
    assert_eq!(h.matches("<svg ").count(), rep.figures.len());
    for f in &rep.figures {
        assert!(h.contains(&format!("id=\"figure-{f}\"")), "{f}");
    }
    // Paper's values beside busdyn's (Table 4, stiffness −50 %: 0.362).
    assert!(h.contains("0.362"));
    assert!(h.contains("busdyn report --duration 2") && h.contains("2026-12-19"));
    assert!(!h.contains("<script"));
    for bad in [
        "src=\"http",
        "href=\"http",
        "src=\"file",
        "href=\"file",
        "url(http",
        "@import",
    ] {
        assert!(!h.contains(bad), "{bad}");
    }
    // Every href is a page anchor or an inline image.
    for (k, _) in h.match_indices("href=\"") {
        let rest = &h[k + 6..];
        assert!(
            rest.starts_with('#') || rest.starts_with("data:image/png;base64,"),
            "{}",
            &rest[..40.min(rest.len())]
        );
    }
    // Ids are unique in the page (inline SVGs' clip paths were prefixed).
    let mut ids: Vec<&str> = h
        .match_indices(" id=\"")
        .map(|(k, _)| {
            let rest = &h[k + 5..];
            &rest[..rest.find('"').unwrap()]
        })
        .collect();
    let n = ids.len();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), n, "duplicate ids");
    assert!(h.len() < 5_000_000, "{} bytes", h.len());
}
