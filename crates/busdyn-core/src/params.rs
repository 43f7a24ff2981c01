//! Vehicle parameters of the 6-DoF in-plane bus model (the paper's Table 1), the built-in IK-301
//! preset, loading from TOML/JSON with unknown-key rejection, and validation.

use serde::de::{DeserializeOwned, IgnoredAny};
use serde::{Deserialize, Serialize};

use crate::error::{BusdynError, Result};
use crate::io::key_lines::KeyStyle;

/// Gravitational acceleration used for static loads and the seat contact force, m/s².
/// 9.81, the value behind the static loads of docs/model.md, "Static tyre loads".
pub const G: f64 = 9.81;

/// The IK-301 preset as shipped in `data/ik301.toml` (embedded so the binary needs no files).
pub const IK301_TOML: &str = include_str!("../../../data/ik301.toml");

/// All parameters of the 6-DoF in-plane bus model, SI units, named after the paper's symbols.
///
/// Geometry: the front suspension acts at `z + aθ`, the rear at `z − bθ`, the seat base at
/// `z + dθ` (the driver sits a distance `d` ahead of the centre of gravity).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BusParams {
    /// Distance from the front axle to the centre of gravity, m.
    pub a: f64,
    /// Distance from the rear axle to the centre of gravity, m.
    pub b: f64,
    /// Distance of the driver's seat ahead of the centre of gravity, m (negative: behind it).
    pub d: f64,
    /// Sprung (body) mass m, kg.
    pub m: f64,
    /// Front axle (unsprung) mass m_fa, kg.
    pub m_fa: f64,
    /// Rear axle (unsprung) mass m_ra, kg.
    pub m_ra: f64,
    /// Driver mass m_d, kg.
    pub m_d: f64,
    /// Seat mass m_s, kg.
    pub m_s: f64,
    /// Body pitch moment of inertia about the y-axis J_y, kg m².
    pub j_y: f64,
    /// Seat cushion stiffness c_c, N/m.
    pub c_c: f64,
    /// Seat cushion damping b_c, N s/m.
    pub b_c: f64,
    /// Seat suspension stiffness c_s, N/m.
    pub c_s: f64,
    /// Seat suspension damping b_s, N s/m.
    pub b_s: f64,
    /// Front axle equivalent suspension stiffness c_fa, N/m.
    pub c_fa: f64,
    /// Front axle equivalent suspension damping b_fa, N s/m.
    pub b_fa: f64,
    /// Rear axle equivalent suspension stiffness c_ra, N/m.
    pub c_ra: f64,
    /// Rear axle equivalent suspension damping b_ra, N s/m.
    pub b_ra: f64,
    /// Front axle equivalent tyre stiffness c_ft, N/m.
    pub c_ft: f64,
    /// Front axle equivalent tyre damping b_ft, N s/m.
    pub b_ft: f64,
    /// Rear axle equivalent tyre stiffness c_rt, N/m.
    pub c_rt: f64,
    /// Rear axle equivalent tyre damping b_rt, N s/m.
    pub b_rt: f64,
}

/// What kind of quantity a parameter is; decides what validation allows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    /// A geometric distance, m.
    Length,
    /// A mass, kg (must be positive).
    Mass,
    /// A moment of inertia, kg m² (must be positive).
    Inertia,
    /// A stiffness, N/m (must be positive).
    Stiffness,
    /// A viscous damping coefficient, N s/m (must be non-negative).
    Damping,
}

impl ParamInfo {
    /// The unit as it appears in column names: lower case, `_` for spaces and `/`
    /// (`N s/m` → `n_s_m`, `kg m^2` → `kg_m2`).
    pub fn unit_tag(&self) -> String {
        self.unit
            .to_ascii_lowercase()
            .replace([' ', '/'], "_")
            .replace('^', "")
    }
}

/// Name, unit, kind and meaning of one parameter.
#[derive(Debug, Clone, Copy)]
pub struct ParamInfo {
    /// Field name as used in files, sweeps and Python (`c_fa`).
    pub name: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// Kind of quantity.
    pub kind: ParamKind,
    /// One-line description.
    pub description: &'static str,
}

macro_rules! param_table {
    ($( $field:ident, $unit:literal, $kind:ident, $desc:literal; )*) => {
        /// Every parameter, in the order of the paper's Table 1 (as listed in docs/model.md,
        /// "IK-301 parameters").
        pub const PARAMS: &[ParamInfo] = &[
            $( ParamInfo { name: stringify!($field), unit: $unit, kind: ParamKind::$kind, description: $desc }, )*
        ];

        impl BusParams {
            /// The value of the parameter called `name`, or `None` if there is no such parameter.
            pub fn get(&self, name: &str) -> Option<f64> {
                match name {
                    $( stringify!($field) => Some(self.$field), )*
                    _ => None,
                }
            }

            /// Every parameter set to `v` (a blank to fill from a complete file).
            fn filled(v: f64) -> Self {
                Self { $( $field: v, )* }
            }

            /// Set the parameter called `name` (not validated; call [`BusParams::validate`]).
            pub fn set(&mut self, name: &str, value: f64) -> Result<()> {
                match name {
                    $( stringify!($field) => { self.$field = value; Ok(()) } )*
                    _ => Err(unknown_param(name)),
                }
            }
        }

        /// A parameter file: every key optional so a file may start from a preset. Its
        /// `nonlinear` table is read as `N` by the layer that knows it ([`crate::vehicle`]);
        /// the linear loaders only note that it is there.
        #[derive(Debug, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub(crate) struct ParamsFile<N> {
            preset: Option<String>,
            nonlinear: Option<N>,
            $( $field: Option<f64>, )*
        }

        impl<N> ParamsFile<N> {
            /// Keys present in the file, with their values.
            fn present(&self) -> Vec<(&'static str, f64)> {
                let mut v = Vec::new();
                $( if let Some(x) = self.$field { v.push((stringify!($field), x)); } )*
                v
            }
        }
    };
}

param_table! {
    a, "m", Length, "distance from the front axle to the centre of gravity";
    b, "m", Length, "distance from the rear axle to the centre of gravity";
    d, "m", Length, "distance of the driver's seat ahead of the centre of gravity";
    m, "kg", Mass, "sprung (body) mass";
    m_fa, "kg", Mass, "front axle mass";
    m_ra, "kg", Mass, "rear axle mass";
    m_d, "kg", Mass, "driver mass";
    m_s, "kg", Mass, "seat mass";
    j_y, "kg m^2", Inertia, "body pitch moment of inertia";
    c_c, "N/m", Stiffness, "seat cushion stiffness";
    b_c, "N s/m", Damping, "seat cushion damping";
    c_s, "N/m", Stiffness, "seat suspension stiffness";
    b_s, "N s/m", Damping, "seat suspension damping";
    c_fa, "N/m", Stiffness, "front axle equivalent suspension stiffness";
    b_fa, "N s/m", Damping, "front axle equivalent suspension damping";
    c_ra, "N/m", Stiffness, "rear axle equivalent suspension stiffness";
    b_ra, "N s/m", Damping, "rear axle equivalent suspension damping";
    c_ft, "N/m", Stiffness, "front axle equivalent tyre stiffness";
    b_ft, "N s/m", Damping, "front axle equivalent tyre damping";
    c_rt, "N/m", Stiffness, "rear axle equivalent tyre stiffness";
    b_rt, "N s/m", Damping, "rear axle equivalent tyre damping";
}

/// Names of the built-in presets.
pub const PRESETS: &[&str] = &["ik301"];

fn unknown_param(name: &str) -> BusdynError {
    BusdynError::invalid(
        "parameter name",
        name,
        format!("one of {}", param_names().join(", ")),
    )
}

/// All parameter names, in table order.
pub fn param_names() -> Vec<&'static str> {
    PARAMS.iter().map(|p| p.name).collect()
}

/// Information on the parameter called `name`.
pub fn param_info(name: &str) -> Option<&'static ParamInfo> {
    PARAMS.iter().find(|p| p.name == name)
}

impl Default for BusParams {
    fn default() -> Self {
        Self::ik301()
    }
}

impl BusParams {
    /// The Ikarbus IK-301 intercity bus, the paper's Table 1 (equivalent values per axle), as
    /// shipped in `data/ik301.toml` — the one source of the preset — parsed once.
    pub fn ik301() -> Self {
        static IK301: std::sync::OnceLock<BusParams> = std::sync::OnceLock::new();
        *IK301.get_or_init(|| {
            Self::from_toml_str(IK301_TOML, "data/ik301.toml")
                .expect("the shipped IK-301 preset parses (tested)")
        })
    }

    /// A built-in preset by name (see [`PRESETS`]).
    pub fn preset(name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "ik301" | "ik-301" => Ok(Self::ik301()),
            _ => Err(BusdynError::invalid(
                "preset",
                name,
                format!("one of {}", PRESETS.join(", ")),
            )),
        }
    }

    /// Wheelbase l = a + b, m.
    pub fn wheelbase(&self) -> f64 {
        self.a + self.b
    }

    /// Check every value: masses, inertia and stiffnesses finite and positive, damping finite and
    /// non-negative, a and b positive, and the seat inside the wheelbase (−b ≤ d ≤ a).
    pub fn validate(&self) -> Result<()> {
        for p in PARAMS {
            let v = self.get(p.name).expect("table and struct agree");
            check_one(p, v)?;
        }
        if self.d < -self.b || self.d > self.a {
            return Err(BusdynError::invalid(
                "parameter d (seat position ahead of the CG, m)",
                self.d,
                format!(
                    "the seat must lie within the wheelbase: -b <= d <= a, i.e. {} <= d <= {}",
                    -self.b, self.a
                ),
            ));
        }
        Ok(())
    }

    /// Parse a TOML parameter file. Keys are the field names; `preset = "ik301"` fills the keys
    /// the file leaves out, otherwise every key is required. `source` names the file in errors.
    /// A file with a `[nonlinear]` table is refused: load it with [`crate::Vehicle`].
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self> {
        let (p, nl) = parse_params_file::<IgnoredAny>(text, source, KeyStyle::Toml)?;
        linear_only(p, nl, text, source, KeyStyle::Toml)
    }

    /// Parse a JSON parameter file (same keys as TOML; `"preset": "ik301"` allowed).
    pub fn from_json_str(text: &str, source: &str) -> Result<Self> {
        let (p, nl) = parse_params_file::<IgnoredAny>(text, source, KeyStyle::Json)?;
        linear_only(p, nl, text, source, KeyStyle::Json)
    }

    /// Load a parameter file: JSON when its content starts with `{` (after white space) or its
    /// name ends in `.json`, TOML otherwise.
    pub fn from_path(path: &std::path::Path) -> Result<Self> {
        let (text, source, is_json) = crate::io::keyed::read_structured(path)?;
        if is_json {
            Self::from_json_str(&text, &source)
        } else {
            Self::from_toml_str(&text, &source)
        }
    }

    /// Parameters from `(name, value)` entries with the rules of a parameter file: with a
    /// `preset` the entries override it, without one every parameter must be given; unknown
    /// names and invalid values are errors naming the entry. `source` names the origin in
    /// errors (e.g. `parameters dict`).
    pub fn from_entries(
        preset: Option<&str>,
        entries: &[(String, f64)],
        source: &str,
    ) -> Result<Self> {
        let mut params = match preset {
            Some(name) => Self::preset(name)?,
            None => {
                let missing: Vec<&str> = PARAMS
                    .iter()
                    .map(|p| p.name)
                    .filter(|n| !entries.iter().any(|(k, _)| k == n))
                    .collect();
                if !missing.is_empty() {
                    return Err(BusdynError::invalid(
                        source,
                        format!("missing {}", missing.join(", ")),
                        "every parameter, or a preset (\"ik301\") to fill the missing ones",
                    ));
                }
                Self::filled(f64::NAN)
            }
        };
        for (name, value) in entries {
            let info = param_info(name).ok_or_else(|| unknown_param(name))?;
            check_one(info, *value)?;
            params.set(name, *value)?;
        }
        params.validate()?;
        Ok(params)
    }

    fn from_file<N>(
        file: ParamsFile<N>,
        text: &str,
        source: &str,
        style: KeyStyle,
    ) -> Result<(Self, Option<N>)> {
        let present = file.present();
        let mut params = match &file.preset {
            Some(name) => Self::preset(name).map_err(|e| {
                BusdynError::file(source, style.line_of_key(text, "preset"), e.to_string())
            })?,
            None => {
                let missing: Vec<&str> = PARAMS
                    .iter()
                    .map(|p| p.name)
                    .filter(|n| !present.iter().any(|(k, _)| k == n))
                    .collect();
                if !missing.is_empty() {
                    return Err(BusdynError::file(
                        source,
                        0,
                        format!(
                            "missing parameters {}; give every parameter or start from a preset \
                             with `preset = \"ik301\"`",
                            missing.join(", ")
                        ),
                    ));
                }
                // Every key is present and set below.
                Self::filled(f64::NAN)
            }
        };
        for (name, value) in &present {
            params.set(name, *value)?;
            let info = param_info(name).expect("known key");
            check_one(info, *value).map_err(|e| {
                BusdynError::file(source, style.line_of_key(text, name), e.to_string())
            })?;
        }
        params
            .validate()
            .map_err(|e| BusdynError::file(source, style.line_of_key(text, "d"), e.to_string()))?;
        Ok((params, file.nonlinear))
    }

    /// The parameters as a TOML document with units in comments (what `busdyn params` prints).
    pub fn to_toml_string(&self) -> String {
        let mut s = String::new();
        for p in PARAMS {
            let v = self.get(p.name).expect("known");
            s.push_str(&format!(
                "{:<5} = {:<12} # {}, {}\n",
                p.name,
                fmt_num(v),
                p.description,
                p.unit
            ));
        }
        s
    }
}

fn fmt_num(v: f64) -> String {
    // TOML floats need a decimal point or exponent; `{:?}` always gives one.
    format!("{v:?}")
}

/// Check `value` for the parameter `name` against the range a parameter file allows (masses
/// positive, damping non-negative, …; the seat position's bounds need the whole vehicle, see
/// [`BusParams::validate`]).
pub fn check_param(name: &str, value: f64) -> Result<()> {
    check_one(param_info(name).ok_or_else(|| unknown_param(name))?, value)
}

fn check_one(p: &ParamInfo, v: f64) -> Result<()> {
    let allowed = if !v.is_finite() {
        "a finite number"
    } else {
        match p.kind {
            ParamKind::Mass | ParamKind::Inertia | ParamKind::Stiffness if v <= 0.0 => {
                "a positive number"
            }
            ParamKind::Damping if v < 0.0 => "zero or a positive number",
            ParamKind::Length if (p.name == "a" || p.name == "b") && v <= 0.0 => {
                "a positive distance"
            }
            _ => return Ok(()),
        }
    };
    // The name is formatted only on failure: sweeps validate every case.
    let name = format!("parameter {} ({}, {})", p.name, p.description, p.unit);
    Err(BusdynError::invalid(name, v, allowed))
}

/// Parse a TOML (or JSON) parameter file, reading its `[nonlinear]` table, if any, as `N`
/// (checked by the caller).
pub(crate) fn parse_params_file<N: DeserializeOwned>(
    text: &str,
    source: &str,
    style: KeyStyle,
) -> Result<(BusParams, Option<N>)> {
    let file: ParamsFile<N> = match style {
        KeyStyle::Json => crate::io::keyed::from_json(text, source)?,
        KeyStyle::Toml => crate::io::keyed::from_toml(
            text,
            source,
            " (check the spelling; `busdyn params` lists every parameter)",
        )?,
    };
    BusParams::from_file(file, text, source, style)
}

fn linear_only(
    p: BusParams,
    nl: Option<IgnoredAny>,
    text: &str,
    source: &str,
    style: KeyStyle,
) -> Result<BusParams> {
    match nl {
        None => Ok(p),
        Some(_) => Err(BusdynError::file(
            source,
            style.line_of_section(text, "nonlinear"),
            "this file has a [nonlinear] table, and this computation uses the linear model only \
             (modes, frequency responses, the spectral route, recommendations, validation, the \
             report); time-domain runs take it (busdyn simulate and sweep; Python simulate and \
             sweep with nonlinear=...; in Rust, Vehicle::from_path): give a file without the \
             table here",
        )),
    }
}
