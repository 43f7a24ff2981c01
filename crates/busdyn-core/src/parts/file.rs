//! The TOML parts file (docs/vehicles.md, "The parts file"): unknown keys, wrong types and
//! duplicate keys are refused by the reader, every other rule by [`super::check`], each at
//! its file line.

use serde::Deserialize;

use super::{Body, Link, Sensor, VehicleParts, check};
use crate::error::Result;
use crate::io::key_lines::KeyLines;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PartsFile {
    name: String,
    #[serde(default = "in_plane")]
    model: String,
    #[serde(default)]
    body: Vec<BodyEntry>,
    #[serde(default)]
    link: Vec<LinkEntry>,
    #[serde(default)]
    sensor: Vec<SensorEntry>,
}

fn in_plane() -> String {
    "in-plane".into()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BodyEntry {
    name: String,
    mass_kg: f64,
    x_m: f64,
    pitch_inertia_kg_m2: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkEntry {
    name: String,
    top: String,
    bottom: String,
    x_m: f64,
    stiffness_n_m: f64,
    damping_n_s_m: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SensorEntry {
    name: String,
    body: String,
    x_m: f64,
    #[serde(default)]
    height_m: f64,
}

impl VehicleParts {
    /// Read a TOML parts file; `source` names it in errors (`file:line: key: what is wrong`).
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self> {
        let f: PartsFile = crate::io::keyed::from_toml(
            text,
            source,
            " (docs/vehicles.md lists the keys of a parts file)",
        )?;
        let lines = KeyLines::of_toml(text);
        let at = |path: &str| lines.line(path);
        let model = check::model(&f.model).map_err(|r| r.in_file(source, at))?;
        let bodies = f
            .body
            .into_iter()
            .map(|b| Body {
                name: b.name,
                mass_kg: b.mass_kg,
                x_m: b.x_m,
                pitch_inertia_kg_m2: b.pitch_inertia_kg_m2,
            })
            .collect();
        let links = f
            .link
            .into_iter()
            .map(|l| {
                Link::new(
                    l.name,
                    l.top,
                    l.bottom,
                    l.x_m,
                    l.stiffness_n_m,
                    l.damping_n_s_m,
                )
            })
            .collect();
        let sensors = f
            .sensor
            .into_iter()
            .map(|s| Sensor::new(s.name, s.body, s.x_m, s.height_m))
            .collect();
        check::check(f.name, model, bodies, links, sensors).map_err(|r| r.in_file(source, at))
    }

    /// Read a TOML parts file from `path`.
    pub fn from_path(path: &std::path::Path) -> Result<Self> {
        let text = crate::io::read_text(path)?;
        Self::from_toml_str(&text, &path.display().to_string())
    }
}
