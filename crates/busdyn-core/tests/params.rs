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
    // Paper Table 1 spot checks.
    assert_eq!((p.a, p.b, p.d), (3.55, 2.10, 1.6));
    assert_eq!(
        (p.c_fa, p.b_fa, p.c_ra, p.b_ra),
        (350_000.0, 80_000.0, 800_000.0, 90_000.0)
    );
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
