//! The `[nonlinear]` table of a parameter file: the shipped example loads, every bad input gets
//! an error with file:line, the value and what is allowed, and settings are reachable by name.

use busdyn_core::IK301_NONLINEAR_TOML;
use busdyn_core::nonlinear::{Nonlinear, nonlinear_param_names};
use busdyn_core::{BusParams, Vehicle};

fn err(text: &str) -> String {
    Vehicle::from_toml_str(text, "bus.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn shipped_example_loads_with_its_documented_values() {
    let v = Vehicle::from_toml_str(IK301_NONLINEAR_TOML, "data/ik301_nonlinear.toml").unwrap();
    assert_eq!(v.params, BusParams::ik301());
    let n = &v.nonlinear;
    assert!(n.tyre_lift_off && n.seat_separation && !n.is_linear());
    assert_eq!(n.front.rebound_ratio, 3.0);
    assert_eq!(n.rear.bump_stop_gap_m, Some(0.07));
    assert_eq!(v.get("front_blowoff_velocity_m_s"), Some(0.3));
    assert_eq!(v.get("c_fa"), Some(350_000.0));
    // The printed form reads back to the same vehicle.
    let back = Vehicle::from_toml_str(&v.to_toml_string(), "printed").unwrap();
    assert_eq!(back, v);
}

#[test]
fn a_file_without_the_table_is_the_linear_vehicle() {
    let v = Vehicle::from_toml_str("preset = \"ik301\"\n", "bus.toml").unwrap();
    assert!(v.is_linear());
    assert_eq!(v.nonlinear, Nonlinear::default());
    let v = Vehicle::from_toml_str("preset = \"ik301\"\n[nonlinear]\n", "bus.toml").unwrap();
    assert!(v.is_linear());
}

#[test]
fn json_files_take_the_same_table() {
    let v = Vehicle::from_json_str(
        "{\"preset\": \"ik301\",\n \"nonlinear\": {\"tyre_lift_off\": true,\n \"rear\": {\"rebound_ratio\": 2.5}}}",
        "bus.json",
    )
    .unwrap();
    assert!(v.nonlinear.tyre_lift_off);
    assert_eq!(v.nonlinear.rear.rebound_ratio, 2.5);
    let e = Vehicle::from_json_str(
        "{\"preset\": \"ik301\",\n \"nonlinear\": {\n \"rear\": {\n \"rebound_ratio\": -1}}}",
        "bus.json",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("bus.json:4:") && e.contains("rebound_ratio"),
        "{e}"
    );
}

#[test]
fn the_linear_loader_refuses_a_nonlinear_file_and_says_why() {
    let e = BusParams::from_toml_str(IK301_NONLINEAR_TOML, "nl.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("nl.toml:7:")
            && e.contains("[nonlinear]")
            && e.contains("linear model only")
            && e.contains("Vehicle::from_path"),
        "{e}"
    );
}

#[test]
fn unknown_keys_are_rejected_with_their_line() {
    let e = err("preset = \"ik301\"\n[nonlinear]\ntyre_liftoff = true\n");
    assert!(
        e.starts_with("bus.toml:3:") && e.contains("tyre_liftoff"),
        "{e}"
    );
    let e = err("preset = \"ik301\"\n[nonlinear.front]\nrebound = 3.0\n");
    assert!(e.starts_with("bus.toml:3:") && e.contains("rebound"), "{e}");
    let e = err("preset = \"ik301\"\n[nonlinear.middle]\nrebound_ratio = 3.0\n");
    assert!(e.contains("middle"), "{e}");
    let e = err(
        "preset = \"ik301\"\n[nonlinear.front]\ndamper_table = { velocity = [0.0, 1.0], force_n = [0.0, 1.0] }\n",
    );
    assert!(
        e.starts_with("bus.toml:3:") && e.contains("velocity"),
        "{e}"
    );
}

#[test]
fn bad_values_name_key_line_and_what_is_allowed() {
    let cases: &[(&str, usize, &[&str])] = &[
        (
            "[nonlinear.front]\nrebound_ratio = 0.0\n",
            3,
            &["rebound_ratio", "positive"],
        ),
        (
            "[nonlinear.rear]\nrebound_ratio = nan\n",
            3,
            &["rebound_ratio", "NaN"],
        ),
        (
            "[nonlinear.front]\nblowoff_ratio = 1.5\n",
            3,
            &["blowoff_ratio", "[0, 1]"],
        ),
        (
            "[nonlinear.front]\nblowoff_velocity_m_s = -0.3\nblowoff_ratio = 0.5\n",
            3,
            &["blowoff_velocity_m_s", "positive"],
        ),
        (
            "[nonlinear.rear]\nbump_stop_gap_m = 0.05\n",
            2,
            &["bump_stop_stiffness_n_m", "whenever"],
        ),
        (
            "[nonlinear.rear]\nblowoff_ratio = 0.5\n",
            2,
            &["blowoff_velocity_m_s", "whenever"],
        ),
        (
            "[nonlinear.rear]\nrebound_stop_stiffness_n_m = 1e6\n",
            2,
            &["rebound_stop_gap_m", "whenever"],
        ),
        (
            "[nonlinear.front]\nbump_stop_gap_m = 0.0\nbump_stop_stiffness_n_m = 1e6\n",
            3,
            &["bump_stop_gap_m", "positive"],
        ),
        (
            "[nonlinear.front]\ndamper_table = { velocity_m_s = [0.0], force_n = [0.0] }\n",
            3,
            &["damper_table", "at least two"],
        ),
        (
            "[nonlinear.front]\ndamper_table = { velocity_m_s = [0.0, 0.5, 0.4], force_n = [0.0, 1.0, 2.0] }\n",
            3,
            &["velocity_m_s", "strictly increasing", "0.5 then 0.4"],
        ),
        (
            "[nonlinear.front]\ndamper_table = { velocity_m_s = [-1.0, 0.0, 1.0], force_n = [-1.0, 0.0] }\n",
            3,
            &["damper_table", "as many forces"],
        ),
        (
            "[nonlinear.front]\ndamper_table = { velocity_m_s = [-1.0, 1.0], force_n = [-1.0, 1.0] }\n",
            3,
            &["(0, 0)"],
        ),
        (
            "[nonlinear.front]\ndamper_table = { velocity_m_s = [-1.0, 0.0, 1.0], force_n = [1.0, 0.0, 2.0] }\n",
            3,
            &["non-decreasing"],
        ),
        (
            "[nonlinear.front]\nrebound_ratio = 2.0\ndamper_table = { velocity_m_s = [-1.0, 0.0, 1.0], force_n = [-3.0, 0.0, 1.0] }\n",
            3,
            &["rebound_ratio", "damper_table"],
        ),
        (
            "[nonlinear.seat]\nspring_table = { deflection_m = [0.0, 0.1, 0.05], force_n = [0.0, 1.0, 2.0] }\n",
            3,
            &["seat.spring_table", "strictly increasing"],
        ),
        (
            "[nonlinear.rear]\nspring_table = { deflection_m = [0.0, 0.1], force_n = [5.0, 5.0] }\n",
            3,
            &["spring_table", "strictly increasing"],
        ),
        (
            "[nonlinear.front]\nspring_table = { deflection_m = [-0.1, 0.0, 0.1], force_n = [10e3, 20e3, 30e3] }\n",
            3,
            &["static load", "56790", "too soft"],
        ),
    ];
    for (body, line, words) in cases {
        let text = format!("preset = \"ik301\"\n{body}");
        let e = err(&text);
        assert!(e.starts_with(&format!("bus.toml:{line}:")), "{body}: {e}");
        for w in *words {
            assert!(e.contains(w), "{body}: `{w}` missing from: {e}");
        }
    }
    // The dotted spelling finds the same line.
    let e =
        err("preset = \"ik301\"\n[nonlinear]\ntyre_lift_off = true\nrear.rebound_ratio = -2.0\n");
    assert!(e.starts_with("bus.toml:4:"), "{e}");
}

#[test]
fn settings_are_reachable_by_name() {
    let mut n = Nonlinear::default();
    assert_eq!(n.get("front_rebound_ratio"), Some(1.0));
    assert_eq!(n.get("rear_bump_stop_gap_m"), None);
    n.set("rear_bump_stop_gap_m", 0.05).unwrap();
    n.set("rear_bump_stop_stiffness_n_m", 2e6).unwrap();
    n.set("seat_rebound_ratio", 2.0).unwrap();
    assert_eq!(n.rear.bump_stop_gap_m, Some(0.05));
    assert_eq!(n.seat.rebound_ratio, 2.0);
    n.validate().unwrap();
    assert_eq!(nonlinear_param_names().len(), 21);
    for name in nonlinear_param_names() {
        let mut m = Nonlinear::default();
        m.set(name, 0.5).unwrap();
        assert_eq!(m.get(name), Some(0.5), "{name}");
    }
    let e = n.set("front_rebound", 2.0).unwrap_err().to_string();
    assert!(
        e.contains("front_rebound") && e.contains("front_rebound_ratio"),
        "{e}"
    );
    let mut v = Vehicle::default();
    v.set("c_fa", 4e5).unwrap();
    v.set("front_rebound_ratio", 3.0).unwrap();
    assert_eq!((v.params.c_fa, v.nonlinear.front.rebound_ratio), (4e5, 3.0));
}
