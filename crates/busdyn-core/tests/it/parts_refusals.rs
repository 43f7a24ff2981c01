//! Every refusal of a parts file (docs/vehicles.md, "What is refused"), each at its file line,
//! and the same rules for the builder.

use busdyn_core::parts::{Body, Link, ROAD, VehicleParts};

/// A small pitching vehicle; the line numbers below refer to this text.
const BASE: &str = r#"name = "test"
model = "in-plane"
[[body]]
name = "body"
mass_kg = 1000.0
x_m = 0.0
pitch_inertia_kg_m2 = 1000.0
[[body]]
name = "front_axle"
mass_kg = 50.0
x_m = 1.0
[[link]]
name = "front_suspension"
top = "body"
bottom = "front_axle"
x_m = 1.0
stiffness_n_m = 30000.0
damping_n_s_m = 2000.0
[[link]]
name = "front_tyre"
top = "front_axle"
bottom = "road"
x_m = 1.0
stiffness_n_m = 300000.0
damping_n_s_m = 0.0
[[link]]
name = "rear_corner"
top = "body"
bottom = "road"
x_m = -1.5
stiffness_n_m = 25000.0
damping_n_s_m = 2000.0
[[sensor]]
name = "seat"
body = "body"
x_m = 0.5
height_m = 1.0
"#;

/// BASE with line `line` (1-based) replaced by `with`.
fn edit(line: usize, with: &str) -> String {
    let mut lines: Vec<&str> = BASE.lines().collect();
    lines[line - 1] = with;
    lines.join("\n") + "\n"
}

fn refused(text: &str, line: usize, words: &[&str]) {
    let e = VehicleParts::from_toml_str(text, "test.toml")
        .unwrap_err()
        .to_string();
    let at = format!("test.toml:{line}:");
    assert!(e.starts_with(&at), "want {at}: {e}");
    for w in words {
        assert!(e.contains(w), "want {w:?} in: {e}");
    }
    println!("{e}");
}

#[test]
fn the_base_file_is_accepted() {
    let p = VehicleParts::from_toml_str(BASE, "test.toml").unwrap();
    assert_eq!(p.bodies().len(), 2);
    assert_eq!(p.assemble().unwrap().tyres.len(), 2);
}

#[test]
fn unknown_keys_are_refused_at_their_line() {
    refused(&edit(6, "x = 0.0"), 6, &["unknown field `x`", "body[0]"]);
    refused(
        &edit(2, "modle = \"in-plane\""),
        2,
        &["unknown field `modle`"],
    );
    refused(&edit(32, "dampnig_n_s_m = 1.0"), 32, &["dampnig_n_s_m"]);
}

#[test]
fn duplicate_names_are_refused() {
    refused(
        &edit(9, "name = \"body\""),
        9,
        &["body[1].name", "\"body\"", "no other body"],
    );
    refused(
        &edit(20, "name = \"front_suspension\""),
        20,
        &["link[1].name", "no other link"],
    );
    refused(&edit(4, "name = \"front axle\""), 4, &["letters, digits"]);
    refused(
        &edit(9, "name = \"road\""),
        9,
        &["\"road\" is the bottom of a tyre"],
    );
}

#[test]
fn links_to_unknown_bodies_or_to_themselves_are_refused() {
    refused(
        &edit(15, "bottom = \"rear_axle\""),
        15,
        &[
            "link[0].bottom",
            "rear_axle",
            "one of the bodies (body, front_axle)",
        ],
    );
    refused(
        &edit(14, "top = \"road\""),
        14,
        &["link[0].top", "the road is a link's bottom"],
    );
    refused(
        &edit(15, "bottom = \"body\""),
        15,
        &["a body other than its top"],
    );
    refused(
        &edit(35, "body = \"chassis\""),
        35,
        &["sensor[0].body", "chassis"],
    );
}

#[test]
fn a_body_no_link_holds_is_refused() {
    // The front axle hangs on nothing once its links name the body instead.
    let text = edit(15, "bottom = \"road\"").replace("top = \"front_axle\"", "top = \"body\"");
    refused(&text, 8, &["body[1]", "front_axle", "held by no link"]);
}

#[test]
fn a_free_mechanism_is_refused_naming_the_free_motion() {
    // Without the rear corner the body pivots about the front suspension: pitch is free.
    refused(
        &edit(31, "stiffness_n_m = 0.0"),
        3,
        &["free", "pitch of \"body\"", "K's eigenvalues 8.5"],
    );
    // A body on a single link at its centre pitches freely too.
    let one_point = edit(30, "x_m = 1.0");
    refused(&one_point, 3, &["free", "pitch of \"body\""]);
}

#[test]
fn non_positive_masses_and_negative_springs_are_refused() {
    refused(
        &edit(5, "mass_kg = 0.0"),
        5,
        &["body[0].mass_kg", "a positive number"],
    );
    refused(
        &edit(10, "mass_kg = -50.0"),
        10,
        &["body[1].mass_kg", "-50"],
    );
    refused(
        &edit(7, "pitch_inertia_kg_m2 = -1.0"),
        7,
        &["pitch_inertia_kg_m2", "positive"],
    );
    refused(
        &edit(17, "stiffness_n_m = -1.0"),
        17,
        &["link[0].stiffness_n_m", "zero or a positive"],
    );
    refused(
        &edit(18, "damping_n_s_m = -1.0"),
        18,
        &["link[0].damping_n_s_m"],
    );
}

#[test]
fn non_finite_numbers_are_refused() {
    refused(&edit(5, "mass_kg = inf"), 5, &["mass_kg", "finite"]);
    refused(&edit(16, "x_m = nan"), 16, &["link[0].x_m", "finite"]);
    refused(&edit(36, "x_m = -inf"), 36, &["sensor[0].x_m", "finite"]);
    refused(&edit(37, "height_m = nan"), 37, &["height_m", "finite"]);
}

#[test]
fn other_models_are_refused() {
    refused(
        &edit(2, "model = \"full\""),
        2,
        &["\"full\"", "later version"],
    );
    refused(&edit(2, "model = \"3d\""), 2, &["\"in-plane\""]);
}

#[test]
fn masses_too_far_apart_are_refused() {
    refused(
        &edit(10, "mass_kg = 1e-12"),
        8,
        &["masses and inertias", "numerically meaningless"],
    );
}

#[test]
fn wrong_types_and_duplicate_keys_are_refused_at_their_line() {
    refused(&edit(5, "mass_kg = \"heavy\""), 5, &["mass_kg"]);
    refused(&edit(6, "mass_kg = 2.0"), 6, &["duplicate key"]);
}

#[test]
fn the_builder_keeps_the_same_rules_and_names_the_part() {
    let base = || {
        VehicleParts::builder()
            .name("b")
            .body(Body::bounce("body", 100.0, 0.0))
            .link(Link::new("tyre", "body", ROAD, 0.0, 1e5, 0.0))
    };
    assert!(base().build().is_ok());
    let e = base()
        .body(Body::bounce("wheel", -1.0, 0.0))
        .build()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("body \"wheel\" mass_kg (kg) = -1") && e.contains("positive"),
        "{e}"
    );
    let e = base()
        .link(Link::new("tyre", "body", ROAD, 0.0, 1e5, 0.0))
        .build()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("link name") && e.contains("no other link"),
        "{e}"
    );
    let e = base().name("").build().unwrap_err().to_string();
    assert!(e.contains("vehicle name"), "{e}");
    let e = VehicleParts::builder()
        .name("b")
        .body(Body::pitching("body", 100.0, 0.0, 10.0))
        .link(Link::new("tyre", "body", ROAD, 0.0, 1e5, 0.0))
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.contains("free") && e.contains("pitch of \"body\""), "{e}");
}

#[test]
fn one_value_changes_by_its_key_and_is_checked_again() {
    let p = VehicleParts::from_toml_str(BASE, "test.toml").unwrap();
    let q = p.with_value("rear_corner.damping_n_s_m", 3000.0).unwrap();
    assert_eq!(q.link("rear_corner").unwrap().damping_n_s_m, 3000.0);
    assert_eq!(p.link("rear_corner").unwrap().damping_n_s_m, 2000.0);
    let q = q.with_value("body.pitch_inertia_kg_m2", 1200.0).unwrap();
    assert_eq!(q.body("body").unwrap().pitch_inertia_kg_m2, Some(1200.0));
    let e = |k: &str, v: f64| p.with_value(k, v).unwrap_err().to_string();
    assert!(e("front_axle.mass_kg", -1.0).contains("body \"front_axle\" mass_kg (kg) = -1"));
    assert!(e("front_axle.stiffness_n_m", 1.0).contains("a body's mass_kg, x_m"));
    assert!(e("tag.damping_n_s_m", 1.0).contains("body, front_axle, front_suspension"));
    assert!(e("damping", 1.0).contains("<part name>.<field>"));
    assert!(e("rear_corner.stiffness_n_m", 0.0).contains("free"));
}
