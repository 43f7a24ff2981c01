//! `busdyn modes/frf/spectral/road fit/recommend` and `busdyn sweep --method spectral` end to
//! end through the binary: their JSON equals the core's result serialised (the CLI only
//! translates), the figures are the references the core tests check (docs/model.md, "Natural
//! frequencies and eigenvalues"; the ISO 8608 closed-form road r.m.s.), and every bad input
//! exits 2 naming the value and what is allowed.

use busdyn_core::BusParams;
use busdyn_core::freq::{SpectralRoad, evaluate, modes};
use busdyn_core::road::RoadClass;

use super::common::*;

/// The test build and the binary are optimised differently, so the last bits of a float may
/// differ: numbers agree to a relative 1e-11.
const TOL: Tol = Tol {
    rel: 1e-11,
    abs: 1e-12,
};

#[test]
fn modes_prints_the_table_and_writes_the_core_result() {
    let dir = tempfile::tempdir().unwrap();
    let j = dir.path().join("modes.json");
    let text = ok(&["modes", "--json", s(&j)]);
    assert!(
        text.contains("body bounce") && text.contains("Directive 96/53/EC"),
        "{text}"
    );
    let want = serde_json::to_value(modes(&BusParams::ik301()).unwrap()).unwrap();
    assert_close(&json(&j), &want, "modes", TOL);
    let m = &json(&j)["modes"];
    // Six oscillating pairs or real (overdamped) eigenvalues: 7 for the IK-301.
    assert!(m.as_array().unwrap().len() >= 6);
    for k in [
        "eigenvalue_re",
        "eigenvalue_im",
        "natural_hz",
        "damped_hz",
        "damping_ratio",
        "dominant_dof",
        "shape",
    ] {
        assert!(m[0].get(k).is_some(), "{k}");
    }
    assert_eq!(json(&j)["undamped_hz"].as_array().unwrap().len(), 6);
}

#[test]
fn spectral_json_equals_the_core_and_the_closed_form_road() {
    let dir = tempfile::tempdir().unwrap();
    let j = dir.path().join("s.json");
    let psd = dir.path().join("psd.csv");
    let text = ok(&[
        "spectral",
        "--class",
        "A",
        "--json",
        s(&j),
        "--psd",
        s(&psd),
    ]);
    assert!(
        text.contains("a_w") && text.contains("not given here"),
        "{text}"
    );
    let want = evaluate(
        &BusParams::ik301(),
        &SpectralRoad::class(RoadClass::A),
        80.0,
    )
    .unwrap();
    assert_close(
        &json(&j),
        &serde_json::to_value(&want).unwrap(),
        "spectral",
        TOL,
    );
    for k in [
        "aw_m_s2",
        "acc_driver_rms_m_s2",
        "dlc_front",
        "dlc_rear",
        "gd_n0_m3",
    ] {
        assert!(json(&j).get(k).is_some(), "{k}");
    }
    // ISO 8608 closed form, class A over 0.011-2.83 cycles/m: sigma^2 = Gd(n0) n0^2 (1/n1 - 1/n2)
    // = 16e-6 * 0.01 * (1/0.011 - 1/2.83) -> 3.81 mm.
    let closed = (16e-6_f64 * 0.01 * (1.0 / 0.011 - 1.0 / 2.83)).sqrt();
    let road_rms = json(&j)["road_rms_m"].as_f64().unwrap();
    assert!(
        (road_rms / closed - 1.0).abs() < 1e-3,
        "{road_rms} vs {closed}"
    );
    let csv = std::fs::read_to_string(&psd).unwrap();
    assert!(csv.contains("psd_acc_driver_wk_m2_s4_hz"));
}

#[test]
fn frf_writes_csv_plot_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("frf.csv");
    let svg = dir.path().join("frf.svg");
    let text = ok(&[
        "frf",
        "--speed",
        "60",
        "--points",
        "50",
        "--out",
        s(&csv),
        "--plot",
        s(&svg),
    ]);
    assert!(text.contains("acc_driver_m_s2"), "{text}");
    assert!(std::fs::read_to_string(&svg).unwrap().contains("Wk"));
    // Exactly the file named: no PNG beside it (issue 27).
    assert!(!dir.path().join("frf.png").exists());
    let c = std::fs::read_to_string(&csv).unwrap();
    let rows = c.lines().filter(|l| !l.starts_with('#')).count();
    assert_eq!(rows, 51, "header + 50 frequencies");
}

#[test]
fn road_fit_recovers_a_known_road() {
    // Targets computed on class B with w = 2.2: the fit must find that road again.
    let road = SpectralRoad::default_road().with_level(RoadClass::B.gd_n0(), 2.2);
    let r = evaluate(&BusParams::ik301(), &road, 80.0).unwrap();
    let t = format!(
        "aw={},dlc_front={},dlc_rear={}",
        r.aw_m_s2, r.dlc_front, r.dlc_rear
    );
    let dir = tempfile::tempdir().unwrap();
    let j = dir.path().join("fit.json");
    let text = ok(&["road", "fit", "--target", &t, "--json", s(&j)]);
    assert!(text.contains("class B"), "{text}");
    let v = json(&j);
    let gd = v["gd_n0_m3"].as_f64().unwrap();
    assert!((gd / RoadClass::B.gd_n0() - 1.0).abs() < 1e-3, "{gd}");
    assert!((v["waviness"].as_f64().unwrap() - 2.2).abs() < 1e-3);
}

#[test]
fn spectral_sweep_prints_the_grid_and_says_what_is_absent() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sw.csv");
    let text = ok(&[
        "sweep",
        "--method",
        "spectral",
        "--steps",
        "3",
        "--out",
        s(&csv),
    ]);
    assert!(
        text.contains("absent: cf_front") && text.contains("DLC front"),
        "{text}"
    );
    let c = std::fs::read_to_string(&csv).unwrap();
    let header = c.lines().find(|l| !l.starts_with('#')).unwrap();
    assert!(
        header.contains("aw_m_s2") && !header.contains("cf_front"),
        "{header}"
    );
    assert_eq!(c.lines().filter(|l| !l.starts_with('#')).count(), 10);
}

#[test]
fn recommend_spectral_writes_front_choice_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let j = dir.path().join("rec.json");
    let svg = dir.path().join("front.svg");
    let text = ok(&[
        "recommend",
        "--method",
        "spectral",
        "--json",
        s(&j),
        "--plot",
        s(&svg),
    ]);
    assert!(
        text.contains("rule: lowest a_w") && text.contains("Pareto"),
        "{text}"
    );
    let v = json(&j);
    assert_eq!(v["method"], "spectral");
    assert_eq!(v["designs"].as_array().unwrap().len(), 25);
    assert!(!v["front"].as_array().unwrap().is_empty());
    assert!(
        v["summary"]
            .as_str()
            .unwrap()
            .contains("CF is not available")
    );
    assert!(
        std::fs::read_to_string(&svg)
            .unwrap()
            .contains("Pareto-optimal")
    );
}

#[test]
fn bad_inputs_exit_2_naming_the_value() {
    assert_fails(&["spectral", "--gd-n0", "-1"], &["Gd(n0)", "-1"]);
    assert_fails(&["spectral", "--class", "Z"], &["Z"]);
    assert_fails(&["spectral", "--speed", "0"], &["speed"]);
    assert_fails(
        &["spectral", "--bandpass", "1"],
        &["--bandpass", "SHORT,LONG"],
    );
    assert_fails(&["frf", "--f-min", "0"], &["frequenc"]);
    assert_fails(&["road", "fit", "--target", "aw=abc"], &["abc"]);
    assert_fails(&["road", "fit", "--target", "bogus=1"], &["bogus", "aw"]);
    assert_fails(
        &["sweep", "--method", "fourier"],
        &["fourier", "time", "spectral"],
    );
    assert_fails(
        &["sweep", "--method", "spectral", "--vary", "seed=1,2"],
        &["seed", "--method time"],
    );
    assert_fails(
        &[
            "recommend",
            "--method",
            "spectral",
            "--class",
            "A",
            "--tracks",
            "2",
        ],
        &["2 tracks", "one track"],
    );
    assert_fails(&["recommend", "--travel"], &["--travel", "spectral"]);
    assert_fails(
        &["recommend", "--method", "spectral", "--dlc-tolerance", "-5"],
        &["tolerance", "-5"],
    );
    let dir = tempfile::tempdir().unwrap();
    let road = dir.path().join("r.csv");
    std::fs::write(
        &road,
        "distance_m,elevation_m\n0,0\n1,0.001\n2,0\n3,0.001\n",
    )
    .unwrap();
    assert_fails(
        &["sweep", "--method", "spectral", "--road", s(&road)],
        &["road profile", "ISO 8608"],
    );
}

// `sweep --method spectral --plot`: the maps of what the spectral route has (a_w, DLC per
// axle; no crest factor), under their own names, beside the CSV of the same cases (the map's
// values are checked against the sweep in busdyn-report's heat_maps tests).
#[test]
fn spectral_sweeps_draw_the_maps_of_what_they_compute() {
    let dir = std::env::temp_dir().join(format!("busdyn-spectral-maps-{}", std::process::id()));
    let csv = dir.with_extension("csv");
    ok(&[
        "sweep",
        "--method",
        "spectral",
        "--vary",
        "stiffness=-50,0,50",
        "--vary",
        "damping=-50,0,50",
        "--plot",
        s(&dir),
        "--out",
        s(&csv),
    ]);
    for stem in ["aw_spectral", "dlc_front_spectral", "dlc_rear_spectral"] {
        for ext in ["svg", "png"] {
            assert!(dir.join(format!("{stem}.{ext}")).exists(), "{stem}.{ext}");
        }
    }
    assert!(!dir.join("cf_front_spectral.svg").exists());
    let svg = std::fs::read_to_string(dir.join("aw_spectral.svg")).unwrap();
    assert!(svg.contains("(spectral)"), "title");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let j = header.iter().position(|h| *h == "aw_m_s2").unwrap();
    let aw: Vec<f64> = lines
        .map(|l| l.split(',').nth(j).unwrap().parse().unwrap())
        .collect();
    assert_eq!(aw.len(), 9);
    let (lo, hi) = aw
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    assert!(lo < hi && lo > 0.0);
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&csv);
}
