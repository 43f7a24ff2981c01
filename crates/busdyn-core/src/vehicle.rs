//! A vehicle: the linear parameters of the paper's model with the nonlinear settings of its
//! `[nonlinear]` table (docs/nonlinear.md), loaded together from one parameter file.

use serde::Serialize;

use crate::error::{BusdynError, Result};
use crate::io::key_lines::KeyStyle;
use crate::nonlinear::Nonlinear;
use crate::params::{BusParams, parse_params_file};

/// The shipped example of an IK-301 with nonlinear characteristics (`data/ik301_nonlinear.toml`).
pub const IK301_NONLINEAR_TOML: &str = include_str!("../../../data/ik301_nonlinear.toml");

/// Linear parameters and nonlinear settings of one vehicle.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Vehicle {
    /// The paper's parameters (geometry, masses, and the c, b that the nonlinear settings keep).
    pub params: BusParams,
    /// The nonlinear settings; the default is the linear model.
    pub nonlinear: Nonlinear,
}

impl Vehicle {
    /// The linear vehicle with these parameters.
    pub fn linear(params: BusParams) -> Self {
        Self {
            params,
            nonlinear: Nonlinear::default(),
        }
    }

    /// Parse a TOML parameter file with an optional `[nonlinear]` table (unknown keys are
    /// errors with their file:line; tables and the static equilibrium are checked).
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self> {
        let (params, nl) = parse_vehicle(text, source, KeyStyle::Toml)?;
        Ok(Self {
            params,
            nonlinear: nl.unwrap_or_default(),
        })
    }

    /// Parse a JSON parameter file with an optional `"nonlinear"` object.
    pub fn from_json_str(text: &str, source: &str) -> Result<Self> {
        let (params, nl) = parse_vehicle(text, source, KeyStyle::Json)?;
        Ok(Self {
            params,
            nonlinear: nl.unwrap_or_default(),
        })
    }

    /// Load a parameter file: JSON when its content starts with `{` or its name ends in
    /// `.json`, TOML otherwise.
    pub fn from_path(path: &std::path::Path) -> Result<Self> {
        let (text, source, is_json) = crate::io::keyed::read_structured(path)?;
        if is_json {
            Self::from_json_str(&text, &source)
        } else {
            Self::from_toml_str(&text, &source)
        }
    }

    /// True if the nonlinear settings are neutral (the linear model).
    pub fn is_linear(&self) -> bool {
        self.nonlinear.is_linear()
    }

    /// The parameter value called `name`: a linear parameter (`c_fa`) or a nonlinear setting
    /// (`front_rebound_ratio`); `None` for an unknown name or an unset optional setting.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.params.get(name).or_else(|| self.nonlinear.get(name))
    }

    /// Set the linear parameter or nonlinear setting called `name` (not validated).
    pub fn set(&mut self, name: &str, value: f64) -> Result<()> {
        if crate::params::param_info(name).is_some() {
            self.params.set(name, value)
        } else {
            self.nonlinear.set(name, value)
        }
    }

    /// Check the parameters, the nonlinear settings and the static equilibrium.
    pub fn validate(&self) -> Result<()> {
        self.params.validate()?;
        crate::nonlinear::NonlinearModel::new(&self.params, &self.nonlinear).map(|_| ())
    }

    /// The vehicle as a TOML document: the linear parameters, then the `[nonlinear]` table.
    pub fn to_toml_string(&self) -> String {
        let mut s = self.params.to_toml_string();
        if !self.nonlinear.is_linear() {
            let mut doc = toml::Table::new();
            if let Ok(toml::Value::Table(t)) = toml::Value::try_from(&self.nonlinear) {
                doc.insert("nonlinear".into(), toml::Value::Table(t));
            }
            s.push('\n');
            s.push_str(&toml::to_string(&doc).unwrap_or_default());
        }
        s
    }
}

impl From<BusParams> for Vehicle {
    /// The linear vehicle with these parameters ([`Vehicle::linear`]).
    fn from(params: BusParams) -> Self {
        Self::linear(params)
    }
}

/// Parse a TOML (or JSON) parameter file that may hold a `[nonlinear]` table, checking the
/// table against the parameters (an error names the line of the offending key).
fn parse_vehicle(
    text: &str,
    source: &str,
    style: KeyStyle,
) -> Result<(BusParams, Option<Nonlinear>)> {
    let (params, nl) = parse_params_file::<Nonlinear>(text, source, style)?;
    if let Some(nl) = &nl {
        crate::nonlinear::NonlinearModel::new_keyed(&params, nl).map_err(|(susp, key, e)| {
            BusdynError::file(
                source,
                line_of_nonlinear_key(style, text, susp, key),
                e.to_string(),
            )
        })?;
    }
    Ok((params, nl))
}

/// 1-based line of `key` of suspension `susp` inside the `[nonlinear]` table, in any of the
/// TOML spellings (`[nonlinear.front] key =`, `[nonlinear] front.key =`, dotted at the top,
/// inline tables); falls back to the suspension's or the table's first line.
fn line_of_nonlinear_key(style: KeyStyle, text: &str, susp: &str, key: &str) -> usize {
    let assigns = |t: &str, k: &str| {
        t.strip_prefix(k)
            .is_some_and(|r| r.trim_start().starts_with('='))
    };
    match style {
        KeyStyle::Toml => {
            let mut header = String::new();
            let mut susp_line = 0;
            for (i, line) in text.lines().enumerate() {
                let t = line.trim_start();
                if t.starts_with('[') {
                    header = t
                        .trim_matches(|c| c == '[' || c == ']' || c == ' ')
                        .to_string();
                    if header == format!("nonlinear.{susp}") && susp_line == 0 {
                        susp_line = i + 1;
                    }
                    continue;
                }
                let hit = (header == format!("nonlinear.{susp}") && assigns(t, key))
                    || (header == "nonlinear" && assigns(t, &format!("{susp}.{key}")))
                    || (header.is_empty() && assigns(t, &format!("nonlinear.{susp}.{key}")))
                    || (header == "nonlinear"
                        && assigns(t, susp)
                        && t.contains(&format!("{key} =")));
                if hit {
                    return i + 1;
                }
            }
            if susp_line > 0 {
                susp_line
            } else {
                style.line_of_section(text, "nonlinear")
            }
        }
        KeyStyle::Json => {
            let lines: Vec<&str> = text.lines().collect();
            let find = |from: usize, k: &str| {
                (from..lines.len()).find(|&i| lines[i].contains(&format!("\"{k}\"")))
            };
            let Some(nl) = find(0, "nonlinear") else {
                return 0;
            };
            let Some(s) = find(nl, susp) else {
                return nl + 1;
            };
            find(s, key).map_or(s + 1, |i| i + 1)
        }
    }
}
