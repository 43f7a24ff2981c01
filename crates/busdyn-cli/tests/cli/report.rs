//! `busdyn simulate --plot`, `busdyn sweep --plot` and `busdyn report` end to end: every figure
//! file is written and parses as SVG (usvg, the parser resvg renders with) and as PNG; the
//! report is one HTML file with its tables and figures; bad inputs exit 2 naming the value.

use std::path::Path;

use super::common::*;

/// The SVG parses (usvg) and its PNG twin starts with the PNG signature.
fn check_pair(dir: &Path, stem: &str) {
    let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg")))
        .unwrap_or_else(|e| panic!("{stem}.svg: {e}"));
    resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default())
        .unwrap_or_else(|e| panic!("{stem}.svg does not parse: {e}"));
    let png = std::fs::read(dir.join(format!("{stem}.png"))).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{stem}.png");
}

#[test]
fn simulate_plot_writes_every_run_figure() {
    let dir = tmp("simulate-plots");
    let o = busdyn(&[
        "simulate",
        "--duration",
        "2",
        "--plot",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    for stem in [
        "accelerations",
        "tyre_loads",
        "seat_contact_force",
        "psd_driver",
        "psd_axle_loads",
        "road_under_wheels",
    ] {
        assert!(
            s.contains(&format!("{stem}.svg")),
            "{stem} not listed in {s}"
        );
        check_pair(&dir, stem);
    }
}

#[test]
fn sweep_plot_adds_the_overlays_through_nominal() {
    let dir = tmp("sweep-plots");
    let o = busdyn(&[
        "sweep",
        "--steps",
        "3",
        "--duration",
        "2",
        "-j",
        "2",
        "--plot",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for stem in [
        "aw",
        "fig6a_driver_acceleration_stiffness",
        "fig6b_driver_acceleration_damping",
        "fig7a_seat_contact_force_stiffness",
        "fig7b_seat_contact_force_damping",
        "fig8a_psd_driver_stiffness",
        "fig8b_psd_driver_damping",
        "fig10a_tyre_forces_stiffness",
        "fig10b_tyre_forces_damping",
        "fig11a_psd_axle_load_stiffness",
        "fig11b_psd_axle_load_damping",
    ] {
        check_pair(&dir, stem);
    }
}

#[test]
fn report_writes_one_self_contained_page() {
    let out = tmp("study.html");
    let o = busdyn(&[
        "report",
        "--steps",
        "3",
        "--duration",
        "2",
        "-j",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    assert!(s.contains("9 sweep cases") && s.contains("wrote "), "{s}");
    let h = std::fs::read_to_string(&out).unwrap();
    assert!(h.starts_with("<!DOCTYPE html>"));
    // Provenance: the command line as typed.
    assert!(
        h.contains("busdyn report --steps 3 --duration 2 -j 2 --out"),
        "provenance"
    );
    for t in [
        "table3",
        "table4",
        "table6",
        "table7",
        "modes",
        "assessment-cases",
    ] {
        assert!(h.contains(&format!("<table id=\"{t}\">")), "{t}");
    }
    assert!(!h.contains("<script") && !h.contains("href=\"http") && !h.contains("src="));
}

#[test]
fn report_refuses_bad_options_naming_them() {
    let out = tmp("bad.html");
    let o = busdyn(&["report", "--steps", "1", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(e.contains("--steps") && e.contains('1'), "{e}");
    let o = busdyn(&["report", "--threads", "0", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(e.contains("threads") && e.contains("1 to"), "{e}");
    assert!(!out.exists(), "nothing written on error");
    // The report must not replace its own parameter file.
    let params = tmp("params.toml");
    std::fs::write(&params, "preset = \"ik301\"\n").unwrap();
    let p = params.to_str().unwrap();
    let o = busdyn(&["report", "--params", p, "--out", p]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stdout));
    assert_eq!(
        std::fs::read_to_string(&params).unwrap(),
        "preset = \"ik301\"\n"
    );
}

#[test]
fn a_report_on_a_straight_road_explains_why_before_writing_anything() {
    // Issue 27: a flat two-point road failed with an internal plot error.
    let dir = tempfile::tempdir().unwrap();
    let road = dir.path().join("flat.csv");
    std::fs::write(&road, "distance_m,elevation_m\n0,0\n1000,0\n").unwrap();
    let out = dir.path().join("report.html");
    let o = busdyn(&[
        "report",
        "--road",
        road.to_str().unwrap(),
        "--steps",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("no power at any frequency") && e.contains("straight line"),
        "{e}"
    );
    assert!(!e.contains("panel") && !e.contains("NaN"), "{e}");
    assert!(!out.exists(), "nothing is written");
    // The run figures of `simulate --plot` say the same.
    let plots = dir.path().join("plots");
    let o = busdyn(&[
        "simulate",
        "--road",
        road.to_str().unwrap(),
        "--plot",
        plots.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("straight line"));
}
