//! The assessment scenario (see docs/assessment.md, "Scenario"): analysis period, traffic,
//! pavement, road-damage settings, the road and speed the bus is simulated on, the coach of the
//! fuel model, fuel data, and the suspension cases. Read from TOML (or JSON); unknown keys are
//! errors; every default has its source ([`super::settings`]); every rejected value is reported
//! with its key and, for files, its line ([`Scenario::validate`]).

use std::collections::BTreeMap;
use std::fmt::Display;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::co2::{CO2_KG_PER_KG_DIESEL, DIESEL_DENSITY_KG_L};
use super::esal::{FrontAxle, SINGLE_TYRE_STANDARD_KN, STANDARD_AXLE_KN};
use super::fuel_sensitivity::{
    MIRAVEC_ELASTICITY_LOW, PASSENGER_CAR_PCT_PER_IRI, UNCERTAINTY_BAND_PCT,
};
use super::roughness::HDM3_ENVIRONMENT_M;
use crate::error::{BusdynError, Result};
use crate::io::key_lines::KeyLines;
use crate::io::read_text;
use crate::params::{BusParams, PRESETS, param_info};
use crate::road::{Iso8608, Profile, RoadClass, default_road};
use crate::sweep::GROUPS;

/// The example scenario `busdyn assess --example` writes: a nominal IK-301 and one with worn
/// dampers, under the traffic and pavement of docs/assessment.md's worked example.
pub const EXAMPLE_TOML: &str = include_str!("../../../../data/assess_example.toml");

/// A whole assessment scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Length of the analysis period, years (1 to 100).
    pub years: u32,
    /// Name of the reference case the others are compared with; default: the first case.
    #[serde(default)]
    pub reference: Option<String>,
    /// Traffic on the lane.
    pub traffic: Traffic,
    /// The pavement section.
    pub pavement: Pavement,
    /// How axle loads are counted as road damage.
    #[serde(default)]
    pub damage: Damage,
    /// The road and speed the bus is simulated on.
    #[serde(default)]
    pub road: Road,
    /// The coach of the fuel model.
    #[serde(default)]
    pub vehicle: Vehicle,
    /// Fuel and CO2 data.
    #[serde(default)]
    pub fuel: Fuel,
    /// The suspension cases (at least one; the first is the reference unless `reference` names
    /// another).
    pub cases: Vec<Case>,
    #[serde(skip)]
    pub(super) origin: Origin,
}

/// Where a scenario came from, for messages and relative paths.
#[derive(Debug, Clone, Default, PartialEq)]
pub(super) struct Origin {
    /// File name used in messages (`scenario` for one built in code).
    pub(super) source: Option<String>,
    /// Lines of the keys.
    lines: KeyLines,
}

/// Traffic on the lane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Traffic {
    /// Bus passes per lane per day in the first year (≥ 0).
    pub bus_passes_per_lane_per_day: f64,
    /// Yearly growth of the bus passes, % per year (> −100).
    #[serde(default)]
    pub growth_pct_per_year: f64,
    /// ESAL of all other traffic on the lane, millions per year (≥ 0); it raises both cases'
    /// IRI alike and cancels in their difference.
    #[serde(default)]
    pub other_esal_mesal_per_year: f64,
    /// Fuel of all other vehicles on the lane, litres per km of road per year (≥ 0); they bear
    /// the roughness the buses cause too.
    #[serde(default)]
    pub other_fuel_l_per_km_year: f64,
    /// Fuel sensitivity of the other vehicles to IRI, % per m/km (≥ 0).
    #[serde(default = "d_other_pct")]
    pub other_fuel_pct_per_iri: f64,
}

/// The pavement section (bituminous).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pavement {
    /// IRI at the start of the analysis, m/km: an input. For a measured profile,
    /// `busdyn road info FILE` prints its IRI (ASTM E1926); `assess` does not compute it from
    /// the road it simulates.
    pub initial_iri_m_km: f64,
    /// Adjusted structural number SNPK (> 0; HDM-4 uses at least 1.5).
    pub snpk: f64,
    /// Pavement age at the start of the analysis, years since the last overlay (AGE3, ≥ 0).
    pub age_years: f64,
    /// HDM-4 environmental coefficient m, 1/year (≥ 0).
    #[serde(default = "d_environment_m")]
    pub environment_m: f64,
    /// HDM-4 calibration factor of the environmental term, Kgm (> 0).
    #[serde(default = "one")]
    pub kgm: f64,
    /// HDM-4 calibration factor of the load-related term, Kgp (> 0).
    #[serde(default = "one")]
    pub kgp: f64,
    /// Length of the section the results are summed over, km (> 0).
    #[serde(default = "one")]
    pub section_length_km: f64,
    /// Sand-patch texture depth Tdsp, mm (≥ 0), for HDM-4's rolling resistance.
    #[serde(default = "d_texture")]
    pub texture_depth_mm: f64,
    /// Benkelman beam deflection DEF, mm (≥ 0), for HDM-4's rolling resistance.
    #[serde(default = "d_deflection")]
    pub deflection_mm: f64,
    /// Share of driving on snow, % (0–100).
    #[serde(default)]
    pub snow_pct: f64,
    /// Share of driving on wet roads, % (0–100).
    #[serde(default)]
    pub wet_pct: f64,
}

/// How axle loads are counted as road damage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Damage {
    /// Standard axle, kN (HDM-4's YE4 is counted in 80 kN axles).
    #[serde(default = "d_standard_axle")]
    pub standard_axle_kn: f64,
    /// Damage-law exponent n of the ESAL fed to HDM-4: 2, 4 or 6 (HDM-4 is calibrated for 4).
    #[serde(default = "d_exponent")]
    pub exponent: u32,
    /// How the single-tyre front axle is counted.
    #[serde(default)]
    pub front_axle: FrontAxle,
    /// Standard load of a single-tyre axle for `front_axle = "single_tyre"`, kN.
    #[serde(default = "d_single_tyre")]
    pub single_tyre_standard_kn: f64,
}

impl Default for Damage {
    fn default() -> Self {
        Self {
            standard_axle_kn: d_standard_axle(),
            exponent: d_exponent(),
            front_axle: FrontAxle::default(),
            single_tyre_standard_kn: d_single_tyre(),
        }
    }
}

/// The road and speed of the simulated runs: the default road, a profile CSV or an ISO 8608
/// synthetic road.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Road {
    /// Speed of the bus, km/h (also the speed of the fuel models).
    #[serde(default = "d_speed")]
    pub speed_kmh: f64,
    /// Road profile CSV (`distance_m,elevation_m[,elevation_right_m]`), relative to the scenario
    /// file; default: the embedded default road.
    #[serde(default)]
    pub file: Option<PathBuf>,
    /// ISO 8608 class A–H of a synthetic road.
    #[serde(default)]
    pub class: Option<RoadClass>,
    /// Gd(n0) of a synthetic road, m³ (instead of `class`).
    #[serde(default)]
    pub gd_n0_m3: Option<f64>,
    /// Seed of the synthetic road (default 1).
    #[serde(default)]
    pub seed: Option<u64>,
    /// Length of the synthetic road, m (default 250).
    #[serde(default)]
    pub length_m: Option<f64>,
    /// Point spacing of the synthetic road, m (default 0.05).
    #[serde(default)]
    pub spacing_m: Option<f64>,
    /// Waviness w of the synthetic road (default 2).
    #[serde(default)]
    pub waviness: Option<f64>,
    /// IRI of the simulated road, m/km; default: the simulated profile's own IRI (ASTM E1926),
    /// or the pavement's initial IRI where that cannot be computed (with a warning). The dissipation
    /// route scales the simulated power from it to the section's IRI.
    #[serde(default)]
    pub iri_m_km: Option<f64>,
    /// Duration of each run, s; default: as long as the profile allows.
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// Output step of the runs, s.
    #[serde(default = "d_dt")]
    pub dt_s: f64,
}

impl Default for Road {
    fn default() -> Self {
        Self {
            speed_kmh: d_speed(),
            file: None,
            class: None,
            gd_n0_m3: None,
            seed: None,
            length_m: None,
            spacing_m: None,
            waviness: None,
            iri_m_km: None,
            duration_s: None,
            dt_s: d_dt(),
        }
    }
}

/// The coach of the fuel model (route b) and of the fuel base.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Mass, kg; default: the total mass of the reference case's model.
    #[serde(default)]
    pub mass_kg: Option<f64>,
    /// Drag coefficient C_d.
    #[serde(default = "d_cd")]
    pub drag_coefficient: f64,
    /// Frontal area A, m².
    #[serde(default = "d_area")]
    pub frontal_area_m2: f64,
    /// Air density, kg/m³.
    #[serde(default = "d_air")]
    pub air_density_kg_m3: f64,
    /// Number of wheels Nw.
    #[serde(default = "d_wheels")]
    pub wheels: u32,
    /// Wheel diameter Dw, m.
    #[serde(default = "d_wheel_diameter")]
    pub wheel_diameter_m: f64,
    /// HDM-4 tyre factor CR1 (1.0 radial, 1.3 bias-ply).
    #[serde(default = "one")]
    pub tyre_factor_cr1: f64,
    /// HDM-4 rolling-resistance calibration factor Kcr2.
    #[serde(default = "one")]
    pub kcr2: f64,
    /// Drivetrain efficiency η_dt (0 < η ≤ 1).
    #[serde(default = "d_eta")]
    pub drivetrain_efficiency: f64,
    /// Marginal brake-specific fuel consumption (Willans slope), g/kWh.
    #[serde(default = "d_bsfc")]
    pub bsfc_marginal_g_kwh: f64,
    /// Willans offset P_0 (engine friction and idle), kW.
    #[serde(default = "d_p0")]
    pub engine_offset_kw: f64,
    /// Auxiliary power, kW.
    #[serde(default = "d_aux")]
    pub auxiliary_kw: f64,
}

impl Default for Vehicle {
    fn default() -> Self {
        Self {
            mass_kg: None,
            drag_coefficient: d_cd(),
            frontal_area_m2: d_area(),
            air_density_kg_m3: d_air(),
            wheels: d_wheels(),
            wheel_diameter_m: d_wheel_diameter(),
            tyre_factor_cr1: 1.0,
            kcr2: 1.0,
            drivetrain_efficiency: d_eta(),
            bsfc_marginal_g_kwh: d_bsfc(),
            engine_offset_kw: d_p0(),
            auxiliary_kw: d_aux(),
        }
    }
}

/// Fuel and CO2 data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fuel {
    /// Fuel density, kg/L.
    #[serde(default = "d_density")]
    pub density_kg_l: f64,
    /// Fossil CO2 per kg of fuel, tank-to-wheel, kg/kg.
    #[serde(default = "d_co2")]
    pub co2_kg_per_kg: f64,
    /// The buses' fuel consumption, L/100 km; default: the cruise model's at the initial IRI.
    #[serde(default)]
    pub bus_fuel_l_per_100km: Option<f64>,
    /// The buses' fuel sensitivity to IRI, % per m/km; default: Zaabar & Chatti at the speed.
    #[serde(default)]
    pub bus_pct_per_iri: Option<f64>,
    /// Uncertainty band around the central sensitivities, ± %.
    #[serde(default = "d_band")]
    pub band_pct: f64,
    /// Fuel elasticity to IRI of the low bound (MIRAVEC).
    #[serde(default = "d_miravec")]
    pub miravec_elasticity: f64,
}

impl Default for Fuel {
    fn default() -> Self {
        Self {
            density_kg_l: d_density(),
            co2_kg_per_kg: d_co2(),
            bus_fuel_l_per_100km: None,
            bus_pct_per_iri: None,
            band_pct: d_band(),
            miravec_elasticity: d_miravec(),
        }
    }
}

/// One suspension case: a bus to simulate (a preset or parameter file with overrides), or
/// given load statistics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Name used in the output (unique, not empty).
    pub name: String,
    /// Built-in parameter preset (default `ik301` when no file is given).
    #[serde(default)]
    pub preset: Option<String>,
    /// Parameter file (TOML or JSON), relative to the scenario file.
    #[serde(default)]
    pub params_file: Option<PathBuf>,
    /// Factors on parameters or parameter groups (`damping = 0.5` halves b_fa and b_ra).
    #[serde(default)]
    pub scale: BTreeMap<String, f64>,
    /// Absolute parameter values, SI units.
    #[serde(default)]
    pub set: BTreeMap<String, f64>,
    /// Given load statistics instead of a simulation.
    #[serde(default)]
    pub loads: Option<GivenLoads>,
}

/// Axle-load statistics given instead of simulated (measured, or from the literature); the
/// loads are taken as Gaussian.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GivenLoads {
    /// Dynamic load coefficient of the front axle.
    pub dlc_front: f64,
    /// Dynamic load coefficient of the rear axle.
    pub dlc_rear: f64,
    /// Static front axle load, kN; default: the case's model.
    #[serde(default)]
    pub static_front_kn: Option<f64>,
    /// Static rear axle load, kN; default: the case's model.
    #[serde(default)]
    pub static_rear_kn: Option<f64>,
}

// Defaults; `settings` holds the source of each.
fn one() -> f64 {
    1.0
}
pub(super) fn d_other_pct() -> f64 {
    PASSENGER_CAR_PCT_PER_IRI
}
pub(super) fn d_environment_m() -> f64 {
    HDM3_ENVIRONMENT_M
}
pub(super) fn d_texture() -> f64 {
    0.7
}
pub(super) fn d_deflection() -> f64 {
    0.25
}
fn d_standard_axle() -> f64 {
    STANDARD_AXLE_KN
}
fn d_exponent() -> u32 {
    4
}
fn d_single_tyre() -> f64 {
    SINGLE_TYRE_STANDARD_KN
}
fn d_speed() -> f64 {
    80.0
}
fn d_dt() -> f64 {
    1e-3
}
fn d_cd() -> f64 {
    0.6
}
fn d_area() -> f64 {
    8.0
}
fn d_air() -> f64 {
    1.2
}
fn d_wheels() -> u32 {
    6
}
fn d_wheel_diameter() -> f64 {
    1.04
}
fn d_eta() -> f64 {
    0.93
}
fn d_bsfc() -> f64 {
    200.0
}
fn d_p0() -> f64 {
    8.0
}
fn d_aux() -> f64 {
    4.0
}
fn d_density() -> f64 {
    DIESEL_DENSITY_KG_L
}
fn d_co2() -> f64 {
    CO2_KG_PER_KG_DIESEL
}
fn d_band() -> f64 {
    UNCERTAINTY_BAND_PCT
}
fn d_miravec() -> f64 {
    MIRAVEC_ELASTICITY_LOW
}

impl Scenario {
    /// Parse a TOML scenario; `source` names the file in messages, and relative paths in it
    /// are taken from the file's directory.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self> {
        // Errors name the file, the line and the key (`fuel.density_kg_l: invalid type ...`).
        let mut s: Scenario = crate::io::keyed::from_toml(text, source, UNKNOWN_KEY_HINT)?;
        s.origin = Origin {
            source: Some(source.to_string()),
            lines: KeyLines::of_toml(text),
        };
        Ok(s)
    }

    /// Parse a JSON scenario (the same keys; e.g. a Python dict); `source` names it in messages.
    pub fn from_json_str(text: &str, source: &str) -> Result<Self> {
        // A null is a key left out here (Python's None), so serde_json reads it directly.
        let mut s: Scenario = serde_json::from_str(text)
            .map_err(|e| BusdynError::file(source, e.line(), crate::io::keyed::json_message(&e)))?;
        s.origin.source = Some(source.to_string());
        Ok(s)
    }

    /// Read a scenario file: JSON for `.json`, TOML otherwise.
    pub fn from_path(path: &Path) -> Result<Self> {
        let source = path.display().to_string();
        let text = read_text(path)?;
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        {
            Self::from_json_str(&text, &source)
        } else {
            Self::from_toml_str(&text, &source)
        }
    }

    /// The example scenario ([`EXAMPLE_TOML`]).
    pub fn example() -> Self {
        Self::from_toml_str(EXAMPLE_TOML, "<example>").expect("the shipped example parses (tested)")
    }

    /// Name of the scenario's source in messages.
    pub fn source(&self) -> &str {
        self.origin.source.as_deref().unwrap_or("scenario")
    }

    /// Directory relative paths are taken from.
    fn base_dir(&self) -> PathBuf {
        self.origin
            .source
            .as_deref()
            .and_then(|s| Path::new(s).parent())
            .map(Path::to_path_buf)
            .unwrap_or_default()
    }

    /// 1-based line of `key` in the scenario file (0 if not known).
    pub fn line_of(&self, key: &str) -> usize {
        self.origin.lines.line(key)
    }

    /// An error about the value of `key`: at the key's line of the scenario's file, or, for a
    /// scenario with no file behind it (built in code, or a Python dict), an invalid value
    /// named by its key.
    pub(crate) fn invalid(&self, key: &str, value: impl Display, allowed: &str) -> BusdynError {
        if self.origin.source.is_none() {
            return BusdynError::invalid(key, value, allowed);
        }
        BusdynError::file(
            self.source(),
            self.line_of(key),
            format!("invalid {key} = {value}: {allowed}"),
        )
    }

    /// An error about the case at `index`, at its line (with no file behind the scenario, an
    /// invalid value keeps its kind and gains the case's name).
    pub(crate) fn case_error(&self, index: usize, e: BusdynError) -> BusdynError {
        let name = &self.cases[index].name;
        match (&self.origin.source, e) {
            (
                None,
                BusdynError::InvalidValue {
                    name: what,
                    value,
                    allowed,
                },
            ) => BusdynError::InvalidValue {
                name: format!("cases[{index}] (\"{name}\") {what}"),
                value,
                allowed,
            },
            (_, e) => BusdynError::file(
                self.source(),
                self.line_of(&format!("cases[{index}]")),
                format!("case \"{name}\": {e}"),
            ),
        }
    }

    /// A warning about `key`, prefixed with the place in the file.
    pub(super) fn warning(&self, key: &str, message: String) -> String {
        let line = self.line_of(key);
        if line > 0 {
            format!("{}:{line}: {key}: {message}", self.source())
        } else {
            format!("{key}: {message}")
        }
    }

    /// Index of the reference case.
    pub fn reference_index(&self) -> Result<usize> {
        match &self.reference {
            None => Ok(0),
            Some(r) => self.cases.iter().position(|c| &c.name == r).ok_or_else(|| {
                let names: Vec<&str> = self.cases.iter().map(|c| c.name.as_str()).collect();
                self.invalid(
                    "reference",
                    format!("\"{r}\""),
                    &format!("the name of a case: {}", names.join(", ")),
                )
            }),
        }
    }

    /// The bus parameters of case `index`: the preset (default IK-301) or parameter file, with
    /// `scale` and then `set` applied.
    pub fn case_params(&self, index: usize) -> Result<BusParams> {
        let c = &self.cases[index];
        let key = |k: &str| format!("cases[{index}].{k}");
        let mut p = match (&c.preset, &c.params_file) {
            (_, Some(file)) => BusParams::from_path(&self.base_dir().join(file))?,
            (Some(name), None) => BusParams::preset(name).map_err(|_| {
                self.invalid(
                    &key("preset"),
                    format!("\"{name}\""),
                    &format!("one of {}", PRESETS.join(", ")),
                )
            })?,
            (None, None) => BusParams::ik301(),
        };
        let base = p;
        for (k, &factor) in &c.scale {
            for name in params_of(k) {
                let v = base.get(name).expect("validated name");
                p.set(name, v * factor)?;
            }
        }
        for (k, &v) in &c.set {
            p.set(k, v)?;
        }
        p.validate().map_err(|e| self.case_error(index, e))?;
        Ok(p)
    }

    /// The road profile of the simulated runs.
    pub fn road_profile(&self) -> Result<Profile> {
        let r = &self.road;
        if let Some(file) = &r.file {
            let path = self.base_dir().join(file);
            // The readers every road file goes through: CSV or ERD by content, streamed.
            return Profile::from_path(&path);
        }
        let gd = match (r.class, r.gd_n0_m3) {
            (Some(c), _) => c.gd_n0(),
            (None, Some(g)) => g,
            (None, None) => return Ok(default_road().clone()),
        };
        let mut iso = Iso8608::class(
            RoadClass::A,
            r.length_m.unwrap_or(250.0),
            r.spacing_m.unwrap_or(0.05),
            r.seed.unwrap_or(1),
        );
        iso.gd_n0 = gd;
        iso.waviness = r.waviness.unwrap_or(2.0);
        iso.generate()
    }
}

/// The parameters a scale key changes: the group's members, or the parameter itself.
fn params_of(key: &str) -> Vec<&'static str> {
    match GROUPS.iter().find(|(g, _)| *g == key) {
        Some((_, members)) => members.to_vec(),
        None => param_info(key).map(|p| vec![p.name]).unwrap_or_default(),
    }
}

pub(super) fn scaled_params(scale: &BTreeMap<String, f64>) -> Vec<&'static str> {
    scale.keys().flat_map(|k| params_of(k)).collect()
}

/// Appended to a message about an unknown key.
const UNKNOWN_KEY_HINT: &str = " (check the spelling; docs/assessment.md lists every key)";
