//! `busdyn assess` end to end: the example scenario round trip, the outputs it writes (JSON,
//! per-year CSV, SVG), the defaults, and bad scenarios that exit 2 naming the key and the
//! file:line.

use std::path::Path;

use serde_json::Value;

use super::common::*;

/// The example scenario as `busdyn assess --example` writes it.
fn example_text() -> String {
    ok(&["assess", "--example"])
}

/// Write the example with `from` replaced by `to` into `dir/name`; returns the path and the
/// 1-based line of the replacement.
fn edited(dir: &Path, name: &str, from: &str, to: &str) -> (std::path::PathBuf, usize) {
    let text = example_text();
    let at = text
        .find(from)
        .unwrap_or_else(|| panic!("{from} not in the example"));
    let line = text[..at].matches('\n').count() + 1;
    let path = dir.join(name);
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    (path, line)
}

#[test]
fn example_round_trip_prints_both_cases_and_the_difference() {
    let dir = tempfile::tempdir().unwrap();
    let x = dir.path().join("x.toml");
    let o = ok(&["assess", "--example", "--out", s(&x)]);
    assert!(o.contains("wrote the example scenario"), "{o}");
    // The file is the example, byte for byte, and it is commented.
    let text = std::fs::read_to_string(&x).unwrap();
    assert_eq!(text, example_text());
    assert!(text.starts_with("# busdyn assess scenario"));
    let from_file = ok(&["assess", s(&x)]);
    for needle in [
        "case \"nominal\"",
        "case \"worn dampers\"",
        "difference \"worn dampers\" - \"nominal\"",
        "fuel sensitivity to IRI",
        "(a) empirical",
        "(b) mechanistic",
        "(c) the reference bus's own dissipation",
        "self-effect on the bus",
        "road-mediated dCO2",
        "inputs (value, unit, source)",
        "pavement.environment_m",
        "HDM-III default, Paterson (1987)",
        "notes",
    ] {
        assert!(
            from_file.contains(needle),
            "'{needle}' not in:\n{from_file}"
        );
    }
    assert!(from_file.starts_with(&format!("busdyn assess: {}: 2 case(s)", s(&x))));
    // Ten years and a total row in every year table (2 cases + 1 difference, 2 tables each).
    let totals = from_file
        .lines()
        .filter(|l| {
            let mut w = l.split_whitespace();
            w.next() == Some("total") && w.next().is_some_and(|v| v.parse::<f64>().is_ok())
        })
        .count();
    assert_eq!(totals, 6, "{from_file}");
    // Without FILE: the example itself, the same figures (only the name and the time differ).
    let builtin = ok(&["assess"]);
    assert!(builtin.starts_with("busdyn assess: <example>: 2 case(s)"));
    let body = |t: &str| t.lines().skip(1).collect::<Vec<_>>().join("\n");
    assert_eq!(body(&builtin), body(&from_file));
}

#[test]
fn json_csv_and_plot_are_written_and_agree_with_the_screen() {
    let dir = tempfile::tempdir().unwrap();
    let (json, csv, svg) = (
        dir.path().join("a.json"),
        dir.path().join("a.csv"),
        dir.path().join("a.svg"),
    );
    let o = ok(&[
        "assess",
        "--json",
        s(&json),
        "--csv",
        s(&csv),
        "--plot",
        s(&svg),
    ]);
    for w in [
        "wrote the assessment",
        "wrote the per-year table",
        "wrote the figure",
    ] {
        assert!(o.contains(w), "{o}");
    }
    let a: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    for key in [
        "reference",
        "years",
        "speed_kmh",
        "section_length_km",
        "front_axle",
        "road",
        "bus_mass_kg",
        "bus_fuel_l_per_100km",
        "bus_fuel_source",
        "fuel_routes",
        "cases",
        "differences",
        "settings",
        "notes",
        "warnings",
    ] {
        assert!(a.get(key).is_some(), "no {key} in the JSON");
    }
    assert_eq!(a["reference"], "nominal");
    assert_eq!(a["cases"].as_array().unwrap().len(), 2);
    let d = &a["differences"][0];
    assert_eq!(d["candidate"], "worn dampers");
    assert_eq!(d["years"].as_array().unwrap().len(), 10);
    for k in ["central", "lower", "upper"] {
        assert!(d["total"]["delta_co2_kg"][k].is_f64());
    }
    // Every default in the JSON with its source.
    let settings = a["settings"].as_array().unwrap();
    let env = settings
        .iter()
        .find(|x| x["key"] == "pavement.environment_m")
        .unwrap();
    assert!(env["source"].as_str().unwrap().contains("Paterson"));

    // The screen shows the JSON's numbers: the static ESAL per pass with three decimals, and
    // the total road-mediated ΔCO2 of the difference with four significant digits.
    let esal = a["cases"][0]["esal_per_pass"]["static_loads"]
        .as_f64()
        .unwrap();
    assert!(o.contains(&format!("{esal:.3}")), "{esal} not on screen");
    let dco2 = d["total"]["delta_co2_kg"]["central"].as_f64().unwrap();
    let line = o
        .lines()
        .find(|l| l.contains("road-mediated dCO2") && l.trim_end().ends_with("kg"))
        .unwrap();
    let shown: f64 = line.split_whitespace().nth(2).unwrap().parse().unwrap();
    assert!(
        (shown - dco2).abs() <= 5e-4 * dco2.abs(),
        "{line} vs {dco2}"
    );

    // The CSV: one row per case and year, a total per case, then the difference.
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "case",
        "year",
        "bus_passes",
        "esal_mesal",
        "esal_mesal_lower",
        "esal_mesal_upper",
        "delta_iri_m_km_upper",
        "delta_fuel_l",
        "delta_fuel_pct_lower",
        "delta_co2_kg",
        "delta_co2_t_upper",
        "self_effect_fuel_l",
        "self_effect_co2_kg",
    ] {
        assert!(header.contains(&col), "no {col} in {header:?}");
    }
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3 * 11);
    let last = rows.last().unwrap();
    assert_eq!((last[0], last[1]), ("worn dampers - nominal", "total"));
    let j = header.iter().position(|h| *h == "delta_co2_kg").unwrap();
    assert_eq!(last[j].parse::<f64>().unwrap(), dco2);

    // The figure: an SVG naming both cases.
    let fig = std::fs::read_to_string(&svg).unwrap();
    assert!(fig.starts_with("<svg"));
    assert!(fig.contains("nominal") && fig.contains("worn dampers"));
    assert!(fig.contains("IRI [m/km]") && fig.contains("cumulative dCO2 [t]"));
}

#[test]
fn defaults_lists_every_default_with_its_source() {
    let o = ok(&["assess", "--defaults"]);
    assert!(o.contains("required, with no default: years"), "{o}");
    for (key, source) in [
        ("damage.standard_axle_kn", "AASHTO (1993)"),
        ("fuel.co2_kg_per_kg", "EMEP/EEA"),
        ("vehicle.drivetrain_efficiency", "typical 0.90-0.95"),
        ("road.speed_kmh", "Sekulić et al. (2021)"),
    ] {
        let line = o
            .lines()
            .find(|l| l.trim_start().starts_with(key))
            .unwrap_or_else(|| panic!("no {key} in {o}"));
        assert!(line.contains(source), "{line}");
    }
    // Required keys are not defaults.
    assert!(
        !o.lines()
            .any(|l| l.trim_start().starts_with("pavement.snpk"))
    );
}

#[test]
fn bad_scenarios_exit_2_naming_the_key_and_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // An unknown key (a misspelt one) at its line.
    let (p, line) = edited(
        d,
        "unknown.toml",
        "growth_pct_per_year",
        "growth_pct_per_yr",
    );
    assert_fails(
        &["assess", s(&p)],
        &[&format!("{}:{line}:", s(&p)), "growth_pct_per_yr"],
    );
    // Negative traffic.
    let (p, line) = edited(
        d,
        "negative.toml",
        "bus_passes_per_lane_per_day = 200.0",
        "bus_passes_per_lane_per_day = -5.0",
    );
    assert_fails(
        &["assess", s(&p)],
        &[
            &format!("{}:{line}:", s(&p)),
            "traffic.bus_passes_per_lane_per_day = -5",
            "≥ 0",
        ],
    );
    // Zero years.
    let (p, line) = edited(d, "zero.toml", "years = 10", "years = 0");
    assert_fails(
        &["assess", s(&p)],
        &[&format!("{}:{line}:", s(&p)), "years = 0", "1 to 100"],
    );
    // A reference that names no case.
    let (p, line) = edited(
        d,
        "ref.toml",
        "reference = \"nominal\"",
        "reference = \"nope\"",
    );
    assert_fails(
        &["assess", s(&p)],
        &[
            &format!("{}:{line}:", s(&p)),
            "reference",
            "nominal, worn dampers",
        ],
    );
    // A group the cases cannot scale.
    let (p, _) = edited(
        d,
        "scale.toml",
        "scale = { damping = 0.5 }",
        "scale = { dampng = 0.5 }",
    );
    assert_fails(&["assess", s(&p)], &[s(&p), "dampng"]);
    // A JSON scenario is read by its name; its errors name the key too.
    let json = d.join("s.json");
    std::fs::write(&json, "{\"years\": 10, \"trafic\": {}}").unwrap();
    assert_fails(&["assess", s(&json)], &[s(&json), "trafic"]);
    // A missing file, and two outputs into one file.
    let missing = d.join("missing.toml");
    assert_fails(&["assess", s(&missing)], &["missing.toml"]);
    let same = d.join("same.out");
    assert_fails(
        &["assess", "--json", s(&same), "--csv", s(&same)],
        &["--json", "--csv"],
    );
    assert!(!same.exists());
}

#[test]
fn a_model_outside_its_range_is_a_warning_on_screen_and_in_the_json() {
    let dir = tempfile::tempdir().unwrap();
    let (p, line) = edited(
        dir.path(),
        "fast.toml",
        "speed_kmh = 80.0",
        "speed_kmh = 120.0",
    );
    let json = dir.path().join("fast.json");
    let o = ok(&["assess", s(&p), "--json", s(&json)]);
    let w = o
        .lines()
        .find(|l| l.starts_with("warning:") && l.contains("road.speed_kmh"))
        .unwrap_or_else(|| panic!("no speed warning in {o}"));
    assert!(w.contains(&format!("{}:{line}:", s(&p))), "{w}");
    let a: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(
        a["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|x| x.as_str().unwrap().contains("road.speed_kmh"))
    );
}

/// The worked example of the assessment notes with its illustrative load statistics (no
/// simulation): a coach of 65 kN front (single tyres) and 110 kN rear (duals), good dampers DLC
/// 0.07/0.09 and worn dampers 0.10/0.16, 25 L/100 km, 1.5 % fuel per m/km of IRI.
const WORKED: &str = r#"
years = 10
[traffic]
bus_passes_per_lane_per_day = 200.0
[pavement]
initial_iri_m_km = 2.0
snpk = 4.0
age_years = 5.0
[fuel]
bus_fuel_l_per_100km = 25.0
bus_pct_per_iri = 1.5
[[cases]]
name = "A good"
loads = { dlc_front = 0.07, dlc_rear = 0.09, static_front_kn = 65.0, static_rear_kn = 110.0 }
[[cases]]
name = "B worn dampers"
loads = { dlc_front = 0.10, dlc_rear = 0.16, static_front_kn = 65.0, static_rear_kn = 110.0 }
"#;

#[test]
fn worked_example_by_hand_through_the_command() {
    // Hand figures (fourth power against 80 kN): static ESAL per pass (65/80)^4 + (110/80)^4 =
    // 0.436 + 3.574 = 4.01; random in space x1.047 (good) and x1.145 (worn), i.e. 4.20 and
    // 4.59; spatially repeatable 6.88 and 9.90; 73 000 passes a year.
    let dir = tempfile::tempdir().unwrap();
    let (path, json) = (dir.path().join("worked.toml"), dir.path().join("w.json"));
    std::fs::write(&path, WORKED).unwrap();
    let o = ok(&["assess", s(&path), "--json", s(&json)]);
    assert!(o.contains("given (Gaussian)"), "{o}");
    let a: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let esal = |i: usize, k: &str| a["cases"][i]["esal_per_pass"][k].as_f64().unwrap();
    let st = esal(0, "static_loads");
    assert!((st - 4.01).abs() < 0.005, "{st}");
    assert_eq!(st, esal(1, "static_loads"));
    assert!((esal(0, "random") / st - 1.047).abs() < 0.001);
    assert!((esal(1, "random") / st - 1.145).abs() < 0.001);
    assert!((esal(0, "repeatable") - 6.88).abs() < 0.005);
    assert!((esal(1, "repeatable") - 9.90).abs() < 0.005);
    assert_eq!(
        a["cases"][0]["years"][0]["bus_passes"].as_f64(),
        Some(73_000.0)
    );
    // No simulation: no self-effect, and the screen says so.
    assert!(a["cases"][0]["self_effect"].is_null());
    assert!(o.contains("self-effect on the buses: not known"), "{o}");
}

#[test]
fn a_case_with_loads_and_scale_is_refused_at_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let (p, line) = edited(
        dir.path(),
        "both.toml",
        "scale = { damping = 0.5 }",
        "scale = { damping = 0.5 }\nloads = { dlc_front = 0.07, dlc_rear = 0.09 }",
    );
    // The error points at the case's `[[cases]]` line.
    let o = busdyn(&["assess", s(&p)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    let case_line = (1..=line)
        .rev()
        .find(|&l| {
            std::fs::read_to_string(&p)
                .unwrap()
                .lines()
                .nth(l - 1)
                .unwrap()
                == "[[cases]]"
        })
        .unwrap();
    assert!(
        e.starts_with(&format!(
            "error: {}:{case_line}: case \"worn dampers\"",
            s(&p)
        )),
        "line {case_line}: {e}"
    );
    for n in ["both `loads` and `scale`", "keep `loads`", "drop `loads`"] {
        assert!(e.contains(n), "{n}: {e}");
    }
}
