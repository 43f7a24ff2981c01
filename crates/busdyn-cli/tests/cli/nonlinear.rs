//! The nonlinear model from the command line (issue #13): the shipped example runs with dopri5
//! and prints its events; the CSV, the metrics JSON and the sweep agree with each other; a bad
//! `[nonlinear]` table names its file and line; `--solver exact` is refused naming the features.

use std::process::Output;

use super::common::*;

fn example() -> String {
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/ik301_nonlinear.toml"
    )
    .to_string()
}

/// Write a parameter file and return its path.
fn params_file(name: &str, text: &str) -> String {
    let p = tmp(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

/// Exit code 2, and every `needles` in the message.
fn refused(o: &Output, needles: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "{}{}", stdout(o), stderr(o));
    let e = stderr(o);
    assert!(e.starts_with("error: "), "{e}");
    for n in needles {
        assert!(e.contains(n), "missing {n:?} in {e}");
    }
}

const POTHOLE: [&str; 8] = [
    "--class",
    "D",
    "--bump-height",
    "-0.06",
    "--bump-length",
    "0.5",
    "--speed",
    "100",
];

#[test]
fn the_example_runs_with_dopri5_and_prints_the_nonlinear_outputs() {
    let o = busdyn(&["simulate", "--params", &example()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    for needle in [
        "solver dopri5",
        "nonlinear model: tyre lift-off, seat separation, front asymmetric damper",
        "fraction of time airborne / separated",
        "bump-stop impacts",
        "max rebound force, N",
        "max compression, mm",
    ] {
        assert!(s.contains(needle), "missing {needle:?} in {s}");
    }
}

#[test]
fn csv_and_metrics_json_agree_on_the_pothole_case() {
    let csv = tmp("pothole.csv");
    let json = tmp("pothole.json");
    let ex = example();
    let mut args = vec![
        "simulate",
        "--params",
        &ex,
        "--out",
        csv.to_str().unwrap(),
        "--metrics-json",
        json.to_str().unwrap(),
    ];
    args.extend(POTHOLE);
    let o = busdyn(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let (h, c) = csv_columns(&csv);
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let nl = &j["nonlinear"];
    // Independent of the event counter: the airborne fraction from the CSV's contact flags.
    for (i, axle) in ["front", "rear"].iter().enumerate() {
        let flags = col(&h, &c, &format!("tyre_contact_{axle}"));
        let airborne = flags.iter().filter(|f| **f == 0.0).count() as f64 / flags.len() as f64;
        let reported = nl["events"]["tyre_airborne_fraction"][i].as_f64().unwrap();
        assert!(
            (airborne - reported).abs() < 1e-12,
            "{axle}: {airborne} vs {reported}"
        );
        assert!(reported > 0.0, "the pothole lifts the {axle} wheel");
        // The clipped load is never negative, and exactly zero while airborne.
        let load = col(&h, &c, &format!("tyre_load_{axle}_n"));
        assert!(load.iter().all(|z| *z >= 0.0));
        assert!(load.iter().zip(flags).all(|(z, f)| *f == 1.0 || *z == 0.0));
        // Damper extremes = the extremes of the CSV's damper force column (1e-6 relative:
        // the CSV's printed digits).
        let f = col(&h, &c, &format!("damper_force_{axle}_n"));
        let max = f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let json_max = nl[axle]["damper_force_max_n"].as_f64().unwrap();
        assert!(
            (max - json_max).abs() <= 1e-6 * json_max.abs(),
            "{max} vs {json_max}"
        );
    }
    assert_eq!(j["metrics"]["events"], nl["events"]);
    assert_eq!(j["metrics"]["front_axle_load"]["min_n"].as_f64(), Some(0.0));
    for name in ["seat_contact", "bump_stop_rear", "rebound_stop_front"] {
        col(&h, &c, name);
    }
}

#[test]
fn the_linear_tyre_pulls_the_road_in_the_pothole_where_the_nonlinear_one_lifts_off() {
    let json = tmp("pothole_linear.json");
    let mut args = vec!["simulate", "--metrics-json", json.to_str().unwrap()];
    args.extend(POTHOLE);
    let o = busdyn(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(j["metrics"]["front_axle_load"]["min_n"].as_f64().unwrap() < 0.0);
    assert!(
        j.get("nonlinear").is_none(),
        "a linear run has no nonlinear block"
    );
    assert!(stdout(&o).contains("solver exact"));
}

#[test]
fn neutral_nonlinear_settings_run_the_linear_model_exactly() {
    let p = params_file(
        "neutral.toml",
        "preset = \"ik301\"\n\n[nonlinear]\ntyre_lift_off = false\n\n[nonlinear.front]\nrebound_ratio = 1.0\n",
    );
    let a = busdyn(&["simulate", "--params", &p]);
    let b = busdyn(&["simulate"]);
    assert!(a.status.success(), "{}", stderr(&a));
    assert_eq!(stdout(&a), stdout(&b));
}

#[test]
fn params_prints_the_nonlinear_table() {
    let o = busdyn(&["params", "--params", &example()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    for needle in [
        "[nonlinear.front]",
        "rebound_ratio = 3.0",
        "[nonlinear.rear.spring_table]",
        "tyre_lift_off = true",
    ] {
        assert!(s.contains(needle), "missing {needle:?} in {s}");
    }
    // What `params` prints loads back to the same vehicle.
    let p = params_file("roundtrip.toml", &s);
    let again = busdyn(&["params", "--params", &p]);
    assert!(again.status.success(), "{}", stderr(&again));
    let body = |t: &str| t.lines().skip(1).collect::<Vec<_>>().join("\n");
    assert_eq!(body(&stdout(&again)), body(&s));
}

#[test]
fn sweep_over_the_rebound_ratio_matches_single_runs() {
    let csv = tmp("sweep_rebound.csv");
    let o = busdyn(&[
        "sweep",
        "--params",
        &example(),
        "--vary",
        "rebound_ratio=1:3:3",
        "--threads",
        "2",
        "--duration",
        "2",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(
        s.contains("solver dopri5") && s.contains("airborne_fraction_front"),
        "{s}"
    );
    let (h, c) = csv_columns(&csv);
    assert_eq!(col(&h, &c, "rebound_ratio"), &[1.0, 2.0, 3.0]);
    col(&h, &c, "bump_stop_impacts_rear");
    // The last case is the example itself: the same DLC as `simulate` (second path).
    let json = tmp("sweep_single.json");
    let single = busdyn(&[
        "simulate",
        "--params",
        &example(),
        "--duration",
        "2",
        "--metrics-json",
        json.to_str().unwrap(),
    ]);
    assert!(single.status.success(), "{}", stderr(&single));
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let dlc = j["metrics"]["front_axle_load"]["dlc"].as_f64().unwrap();
    let swept = col(&h, &c, "dlc_front")[2];
    assert!((dlc - swept).abs() < 1e-9 * dlc, "{dlc} vs {swept}");
}

#[test]
fn exact_solver_is_refused_naming_the_features_and_the_solvers() {
    let o = busdyn(&["simulate", "--params", &example(), "--solver", "exact"]);
    refused(
        &o,
        &[
            "exact",
            "rk4, dopri5 or auto",
            "tyre lift-off",
            "rear bump stop",
        ],
    );
    let o = busdyn(&["sweep", "--vary", "rebound_ratio=1,2", "--solver", "exact"]);
    refused(&o, &["rebound_ratio = 2", "front asymmetric damper"]);
}

#[test]
fn bad_nonlinear_tables_name_file_line_and_what_is_allowed() {
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "unknown.toml",
            "preset = \"ik301\"\n\n[nonlinear.front]\nrebound_ratio = 3.0\nbogus = 1\n",
            &["unknown.toml:5", "bogus", "rebound_ratio"],
        ),
        (
            "ratio.toml",
            "preset = \"ik301\"\n[nonlinear.front]\nrebound_ratio = -2\n",
            &["ratio.toml:3", "-2", "a positive finite ratio"],
        ),
        (
            "points.toml",
            "preset = \"ik301\"\n[nonlinear.front]\ndamper_table = { velocity_m_s = [0.0], force_n = [0.0] }\n",
            &["points.toml:3", "at least two points"],
        ),
        (
            "order.toml",
            "preset = \"ik301\"\n[nonlinear.rear]\n\ndamper_table = { velocity_m_s = [-1.0, 1.0, 0.5], force_n = [-1.0, 1.0, 2.0] }\n",
            &["order.toml:4", "damper_table"],
        ),
        (
            "soft.toml",
            "preset = \"ik301\"\n\n[nonlinear.rear]\nspring_table = { deflection_m = [-0.1, 0.1], force_n = [0.0, 1000.0] }\n",
            &["soft.toml:4", "95255.0 N", "no static equilibrium"],
        ),
    ];
    for (name, text, needles) in cases {
        let p = params_file(name, text);
        refused(&busdyn(&["simulate", "--params", &p]), needles);
        refused(&busdyn(&["params", "--params", &p]), needles);
    }
}

#[test]
fn linear_only_commands_refuse_the_nonlinear_table_saying_which_commands_take_it() {
    for cmd in [
        vec!["modes"],
        vec!["frf"],
        vec!["spectral"],
        vec!["sweep", "--method", "spectral"],
    ] {
        let mut args = cmd.clone();
        let file = example();
        args.extend(["--params", file.as_str()]);
        let o = busdyn(&args);
        refused(
            &o,
            &[
                "ik301_nonlinear.toml:",
                "linear model only",
                "busdyn simulate and sweep",
            ],
        );
        assert!(!stderr(&o).contains("busdyn_core::"), "{}", stderr(&o));
    }
}

#[test]
fn sweep_axes_that_change_nothing_or_leave_the_file_range_are_refused() {
    // Issue 27: without [nonlinear] the blow-off settings are not read (three identical rows).
    let o = busdyn(&["sweep", "--vary", "blowoff_ratio=0.2,0.5,5"]);
    refused(
        &o,
        &[
            "sweep axis blowoff_ratio = 0.2,0.5,5",
            "front_blowoff_ratio changes nothing",
            "blowoff_velocity_m_s",
        ],
    );
    assert!(stdout(&o).is_empty(), "{}", stdout(&o));
    let o = busdyn(&["sweep", "--vary", "blowoff_velocity_m_s=0.1,0.5"]);
    refused(&o, &["changes nothing", "blowoff_ratio other than 1"]);
    // pct: needs the file to set the value (bump_stop_gap_m did already; ratios now too).
    let o = busdyn(&["sweep", "--vary", "rebound_ratio=pct:-50,50"]);
    refused(
        &o,
        &[
            "rebound_ratio = pct:-50,50",
            "leaves front_rebound_ratio unset",
            "abs:",
        ],
    );
    // With a blow-off velocity in the file the ratio is read and checked against [0, 1].
    let file = params_file(
        "blowoff.toml",
        "preset = \"ik301\"\n[nonlinear.front]\nblowoff_velocity_m_s = 0.3\n\
         [nonlinear.rear]\nblowoff_velocity_m_s = 0.3\n",
    );
    let o = busdyn(&[
        "sweep",
        "--params",
        &file,
        "--vary",
        "blowoff_ratio=0.2,0.5,5",
    ]);
    refused(
        &o,
        &[
            "sweep axis blowoff_ratio value = 5",
            "[0, 1]",
            "parameter file",
        ],
    );
    let o = busdyn(&["sweep", "--vary", "c_fa=abs:0"]);
    refused(&o, &["sweep axis c_fa value = 0", "a positive number"]);
}
