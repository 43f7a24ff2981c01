//! Parameter loading and validation: the shipped file equals the built-in preset, and every bad
//! input gets an error naming the value, the place and what is allowed.

use busdyn_core::params::{IK301_TOML, PARAMS, param_names};
use busdyn_core::{BusParams, BusdynError};

fn toml_err(text: &str) -> String {
    BusParams::from_toml_str(text, "bus.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn shipped_ik301_file_is_the_builtin_preset() {
    let p = BusParams::from_toml_str(IK301_TOML, "data/ik301.toml").unwrap();
    assert_eq!(p, BusParams::ik301());
    // The paper's Table 1, typed in from the paper (Sekulic et al. 2021), every value.
    let table1: [(&str, f64); 21] = [
        ("a", 3.55),
        ("b", 2.10),
        ("d", 1.6),
        ("m", 15_399.0),
        ("m_fa", 745.6),
        ("m_ra", 1_355.0),
        ("m_d", 70.0),
        ("m_s", 30.0),
        ("j_y", 150_000.0),
        ("c_c", 20_000.0),
        ("b_c", 200.0),
        ("c_s", 5_000.0),
        ("b_s", 900.0),
        ("c_fa", 350_000.0),
        ("b_fa", 80_000.0),
        ("c_ra", 800_000.0),
        ("b_ra", 90_000.0),
        ("c_ft", 2_000_000.0),
        ("b_ft", 300.0),
        ("c_rt", 4_000_000.0),
        ("b_rt", 600.0),
    ];
    assert_eq!(table1.len(), PARAMS.len());
    for (name, v) in table1 {
        assert_eq!(p.get(name), Some(v), "{name}");
    }
    assert!((p.wheelbase() - 5.65).abs() < 1e-12);
}

#[test]
fn printed_parameters_round_trip() {
    let p = BusParams::ik301();
    let back = BusParams::from_toml_str(&p.to_toml_string(), "printed").unwrap();
    assert_eq!(back, p);
    let json = serde_json::to_string(&p).unwrap();
    assert_eq!(BusParams::from_json_str(&json, "p.json").unwrap(), p);
}

#[test]
fn preset_fills_missing_keys() {
    let p = BusParams::from_toml_str("preset = \"ik301\"\nc_fa = 400000.0\n", "bus.toml").unwrap();
    assert_eq!(p.c_fa, 400_000.0);
    assert_eq!(p.c_ra, 800_000.0);
}

#[test]
fn unknown_key_is_rejected_with_its_line() {
    let e = toml_err("preset = \"ik301\"\n\nc_fx = 1.0\n");
    assert!(e.starts_with("bus.toml:3:"), "{e}");
    assert!(e.contains("c_fx"), "{e}");
    let e = BusParams::from_json_str("{\"preset\": \"ik301\",\n \"mass\": 3}", "p.json")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("p.json:2:") && e.contains("mass"), "{e}");
}

#[test]
fn missing_keys_without_preset_are_listed() {
    let e = toml_err("a = 3.55\n");
    assert!(
        e.contains("missing parameters") && e.contains("c_fa") && e.contains("preset"),
        "{e}"
    );
}

#[test]
fn bad_values_name_the_parameter_the_line_and_what_is_allowed() {
    let cases = [
        ("m = -1.0", "m ", "positive"),
        ("j_y = 0.0", "j_y", "positive"),
        ("c_fa = 0.0", "c_fa", "positive"),
        ("b_ra = -5.0", "b_ra", "zero or a positive"),
        ("m_d = nan", "m_d", "finite"),
        ("c_rt = inf", "c_rt", "finite"),
        ("d = 4.0", "seat", "within the wheelbase"),
        ("d = -2.5", "seat", "within the wheelbase"),
        ("a = -1.0", "parameter a", "positive"),
    ];
    for (line, name, allowed) in cases {
        let e = toml_err(&format!("preset = \"ik301\"\n{line}\n"));
        assert!(e.starts_with("bus.toml:2:"), "{line}: {e}");
        assert!(e.contains(name) && e.contains(allowed), "{line}: {e}");
    }
    assert!(toml_err("preset = \"ik302\"\n").contains("ik301"));
    assert!(toml_err("c_fa = \"soft\"\n").starts_with("bus.toml:1:"));
}

#[test]
fn validate_catches_values_set_in_code() {
    let mut p = BusParams::ik301();
    p.c_s = f64::NAN;
    assert!(matches!(
        p.validate(),
        Err(BusdynError::InvalidValue { .. })
    ));
    assert!(p.set("c_zz", 1.0).unwrap_err().to_string().contains("c_fa"));
}

#[test]
fn table_lists_every_field_once() {
    assert_eq!(PARAMS.len(), 21);
    let names = param_names();
    let p = BusParams::ik301();
    for n in &names {
        assert!(p.get(n).is_some(), "{n}");
    }
    let mut sorted = names.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(sorted.len(), names.len());
}

#[test]
fn missing_file_is_an_io_error() {
    let e = BusParams::from_path(std::path::Path::new("/nonexistent/bus.toml")).unwrap_err();
    assert!(matches!(e, BusdynError::Io { .. }), "{e}");
}

#[test]
fn entries_follow_the_rules_of_a_parameter_file() {
    let e = |k: &str, v: f64| (k.to_string(), v);
    let p = BusParams::from_entries(Some("ik301"), &[e("c_fa", 4e5)], "dict").unwrap();
    assert_eq!((p.c_fa, p.c_ra), (4e5, 800_000.0));
    // Without a preset every parameter is needed, and the message lists what is missing.
    let msg = BusParams::from_entries(None, &[e("c_fa", 4e5)], "parameters dict")
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("parameters dict") && msg.contains("m_fa"),
        "{msg}"
    );
    let all: Vec<(String, f64)> = param_names()
        .into_iter()
        .map(|n| (n.to_string(), BusParams::ik301().get(n).unwrap()))
        .collect();
    assert_eq!(
        BusParams::from_entries(None, &all, "d").unwrap(),
        BusParams::ik301()
    );
    let msg = BusParams::from_entries(Some("ik301"), &[e("c_fx", 1.0)], "d")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("c_fx") && msg.contains("c_fa"), "{msg}");
    let msg = BusParams::from_entries(Some("ik301"), &[e("m", -1.0)], "d")
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("parameter m") && msg.contains("positive"),
        "{msg}"
    );
}

#[test]
fn json_is_recognised_by_content() {
    let d = tempfile::tempdir().unwrap();
    let f = d.path().join("bus.params");
    std::fs::write(&f, "{\"preset\": \"ik301\", \"c_fa\": 410000}").unwrap();
    assert_eq!(BusParams::from_path(&f).unwrap().c_fa, 410_000.0);
}

#[test]
fn names_listed_for_the_command_line_parse_to_their_values() {
    use busdyn_core::metrics::weighting::Weighting;
    use busdyn_core::run::InitialState;
    use busdyn_core::solver::SolverKind;
    for n in SolverKind::NAMES {
        assert_eq!(n.parse::<SolverKind>().unwrap().name(), n);
    }
    for n in InitialState::NAMES {
        assert_eq!(n.parse::<InitialState>().unwrap().name(), n);
    }
    for (n, w) in Weighting::NAMES.iter().zip(Weighting::ALL) {
        assert_eq!(n.parse::<Weighting>().unwrap(), w);
        assert_eq!(w.name(), *n);
    }
}

#[test]
fn wrong_types_nulls_and_duplicates_name_the_key() {
    let toml = |t: &str| {
        BusParams::from_toml_str(t, "bus.toml")
            .unwrap_err()
            .to_string()
    };
    let json = |t: &str| {
        BusParams::from_json_str(t, "bus.json")
            .unwrap_err()
            .to_string()
    };
    // TOML: a string where a number belongs, a boolean, a table.
    let e = toml("preset = \"ik301\"\nc_fa = \"stiff\"\n");
    assert!(e.starts_with("bus.toml:2:") && e.contains("c_fa"), "{e}");
    let e = toml("preset = \"ik301\"\nb_ra = true\n");
    assert!(e.contains("b_ra") && e.contains("bus.toml:2:"), "{e}");
    let e = toml("preset = \"ik301\"\n[m]\nx = 1\n");
    assert!(e.contains('m'), "{e}");
    let e = toml("preset = \"ik301\"\nc_fa = 1.0\nc_fa = 2.0\n");
    assert!(e.contains("c_fa") && e.contains("bus.toml:3"), "{e}");
    // JSON: the same, on several lines and on one.
    let e = json("{\n  \"preset\": \"ik301\",\n  \"c_fa\": \"stiff\"\n}");
    assert!(e.starts_with("bus.json:3:") && e.contains("c_fa"), "{e}");
    let e = json("{\"preset\": \"ik301\", \"c_fa\": \"stiff\"}");
    assert!(e.contains("c_fa") && e.contains("column"), "{e}");
    let e = json("{\"preset\": \"ik301\", \"c_fa\": 1, \"c_fa\": 2}");
    assert!(e.contains("duplicate") && e.contains("c_fa"), "{e}");
    let e = json("{\n  \"preset\": \"ik301\",\n  \"m_d\": null\n}");
    assert!(
        e.starts_with("bus.json:3:") && e.contains("m_d") && e.contains("null"),
        "{e}"
    );
    let e = json("{\"preset\": \"ik301\", \"c_fa\": 3e5,}");
    assert!(e.contains("bus.json:1:") && e.contains("column"), "{e}");
    // Nested nonlinear settings too (through the vehicle).
    let e = busdyn_core::Vehicle::from_json_str(
        "{\"preset\": \"ik301\", \"nonlinear\": {\"front\": {\"rebound_ratio\": null}}}",
        "v.json",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("nonlinear.front.rebound_ratio") && e.contains("null"),
        "{e}"
    );
}
