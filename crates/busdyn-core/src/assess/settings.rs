//! Every input of a [`Scenario`] with its value, unit and source: the defaults `busdyn assess`
//! prints, and what an [`Assessment`](super::Assessment) records it used.

use std::collections::BTreeMap;

use serde::Serialize;

use super::esal::FrontAxle;
use super::scenario::{
    Damage, Fuel, Origin, Pavement, Road, Scenario, Traffic, Vehicle, d_deflection,
    d_environment_m, d_other_pct, d_texture,
};

/// One input of the assessment with its value and where it comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Setting {
    /// Key path in the scenario (`pavement.environment_m`).
    pub key: String,
    /// The value as text.
    pub value: String,
    /// Unit (empty for dimensionless).
    pub unit: String,
    /// Source of the default, or `scenario` when the value differs from the default.
    pub source: String,
}

/// The source of every default, by key.
const SOURCES: &[(&str, &str)] = &[
    ("reference", "the first case"),
    ("traffic.growth_pct_per_year", "no growth"),
    ("traffic.other_esal_mesal_per_year", "buses only"),
    ("traffic.other_fuel_l_per_km_year", "buses only"),
    (
        "traffic.other_fuel_pct_per_iri",
        "Zaabar & Chatti (NCHRP Report 720; TRR 2155, 2010): passenger cars +2 % per m/km at any speed",
    ),
    (
        "pavement.environment_m",
        "HDM-III default, Paterson (1987); HDM-4 tabulates 0.005-0.1 by climate (not checked against HDM-4 Vol. 6)",
    ),
    (
        "pavement.kgm",
        "HDM-4 default calibration (Odoki & Kerali 2000)",
    ),
    (
        "pavement.kgp",
        "HDM-4 default calibration (Odoki & Kerali 2000)",
    ),
    ("pavement.section_length_km", "results per km of lane"),
    (
        "pavement.texture_depth_mm",
        "illustrative bituminous surface; measure for the section",
    ),
    (
        "pavement.deflection_mm",
        "illustrative sound bituminous pavement; measure for the section",
    ),
    ("pavement.snow_pct", "no driving on snow (HDM-4 FCLIM = 1)"),
    (
        "pavement.wet_pct",
        "no driving on wet roads (HDM-4 FCLIM = 1)",
    ),
    (
        "damage.standard_axle_kn",
        "AASHTO (1993) and HDM-4 YE4: 80 kN (18 kip)",
    ),
    (
        "damage.exponent",
        "fourth-power law, AASHO Road Test; HDM-4 YE4",
    ),
    (
        "damage.front_axle",
        "HDM-4 YE4 counts every axle against the standard axle",
    ),
    (
        "damage.single_tyre_standard_kn",
        "Austroads: 53 kN on single tyres = 80 kN on dual tyres (not checked against the guide)",
    ),
    ("road.speed_kmh", "the nominal run of Sekulić et al. (2021)"),
    ("road.profile", "busdyn's default road"),
    ("road.iri_m_km", "the simulated profile's IRI (ASTM E1926)"),
    ("road.duration_s", "as long as the profile allows"),
    ("road.dt_s", "busdyn's run default (1 kHz)"),
    (
        "vehicle.mass_kg",
        "total mass of the reference case's model (IK-301: the paper's Table 1)",
    ),
    (
        "vehicle.drag_coefficient",
        "coach values 0.33 (Setra ComfortClass) to 0.79 (transit bus, SAE 931788); 0.6 with 8.0 m² gives C_d·A = 4.8 m²",
    ),
    (
        "vehicle.frontal_area_m2",
        "NREL ADVISOR heavy-duty reference 8.0 m² (carculator_bus 13 m coach 8.07 m²)",
    ),
    ("vehicle.air_density_kg_m3", "air at about 20 °C, sea level"),
    ("vehicle.wheels", "two-axle coach, dual tyres at the rear"),
    ("vehicle.wheel_diameter_m", "295/80R22.5 tyre"),
    ("vehicle.tyre_factor_cr1", "HDM-4: radial tyres"),
    (
        "vehicle.kcr2",
        "HDM-4 default (Bennett & Greenwood 2003); an Indonesian truck calibration found 0.6",
    ),
    (
        "vehicle.drivetrain_efficiency",
        "automated manual gearbox 0.97-0.98 times axle 0.96; typical 0.90-0.95",
    ),
    (
        "vehicle.bsfc_marginal_g_kwh",
        "Euro VI heavy-duty diesel, Willans slope typically 190-205 g/kWh",
    ),
    ("vehicle.engine_offset_kw", "Willans offset, illustrative"),
    (
        "vehicle.auxiliary_kw",
        "typical coach auxiliaries (carculator_bus base 3.5 kW)",
    ),
    (
        "fuel.density_kg_l",
        "EN 590 diesel 0.820-0.845 kg/L at 15 °C; EMEP/EEA default",
    ),
    (
        "fuel.co2_kg_per_kg",
        "EMEP/EEA Guidebook Tier 3, fossil diesel r_H:C = 1.86: 3.169 kg/kg, tank-to-wheel",
    ),
    (
        "fuel.bus_fuel_l_per_100km",
        "the cruise model at the initial IRI",
    ),
    (
        "fuel.bus_pct_per_iri",
        "Zaabar & Chatti, heavy trucks: 2.0 % per m/km up to 60 km/h, 1.5 % at 70-80 km/h, 1.0 % from 90 km/h",
    ),
    (
        "fuel.band_pct",
        "±50 % around the empirical values (European evidence is lower)",
    ),
    (
        "fuel.miravec_elasticity",
        "MIRAVEC (Carlson, Hammarström & Eriksson 2013), elasticity 0.002-0.003, low end; secondary source",
    ),
];

/// Keys that have no default (a scenario must give them, and at least one case).
pub const REQUIRED: &[&str] = &[
    "years",
    "traffic.bus_passes_per_lane_per_day",
    "pavement.initial_iri_m_km",
    "pavement.snpk",
    "pavement.age_years",
];

fn num(v: f64) -> String {
    format!("{v}")
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "(derived)".to_string(), num)
}

impl Scenario {
    /// Every input with its value, unit and source (the default's source, or `scenario` for a
    /// value the scenario sets to something else).
    pub fn settings(&self) -> Vec<Setting> {
        let defaults = Self::defaults_only();
        let default_values: BTreeMap<&str, String> = defaults
            .entries()
            .into_iter()
            .map(|(k, v, _)| (k, v))
            .collect();
        self.entries()
            .into_iter()
            .map(|(key, value, unit)| {
                let source = if REQUIRED.contains(&key) {
                    "scenario (required)".to_string()
                } else if default_values.get(key) == Some(&value) {
                    source_of(key).to_string()
                } else {
                    "scenario".to_string()
                };
                Setting {
                    key: key.to_string(),
                    value,
                    unit: unit.to_string(),
                    source,
                }
            })
            .collect()
    }

    /// Every key that has a default, with the default and its source (what `busdyn assess`
    /// prints as the defaults).
    pub fn defaults() -> Vec<Setting> {
        Self::defaults_only()
            .entries()
            .into_iter()
            .filter(|(k, _, _)| !REQUIRED.contains(k))
            .map(|(key, value, unit)| Setting {
                key: key.to_string(),
                value,
                unit: unit.to_string(),
                source: source_of(key).to_string(),
            })
            .collect()
    }

    /// A scenario with every default and the required values unset (NaN, 0).
    fn defaults_only() -> Self {
        Self {
            years: 0,
            reference: None,
            traffic: Traffic {
                bus_passes_per_lane_per_day: f64::NAN,
                growth_pct_per_year: 0.0,
                other_esal_mesal_per_year: 0.0,
                other_fuel_l_per_km_year: 0.0,
                other_fuel_pct_per_iri: d_other_pct(),
            },
            pavement: Pavement {
                initial_iri_m_km: f64::NAN,
                snpk: f64::NAN,
                age_years: f64::NAN,
                environment_m: d_environment_m(),
                kgm: 1.0,
                kgp: 1.0,
                section_length_km: 1.0,
                texture_depth_mm: d_texture(),
                deflection_mm: d_deflection(),
                snow_pct: 0.0,
                wet_pct: 0.0,
            },
            damage: Damage::default(),
            road: Road::default(),
            vehicle: Vehicle::default(),
            fuel: Fuel::default(),
            cases: Vec::new(),
            origin: Origin::default(),
        }
    }

    /// (key, value, unit) of every scalar input.
    fn entries(&self) -> Vec<(&'static str, String, &'static str)> {
        let (t, p, d, r, v, f) = (
            &self.traffic,
            &self.pavement,
            &self.damage,
            &self.road,
            &self.vehicle,
            &self.fuel,
        );
        let road = match (&r.file, r.class, r.gd_n0_m3) {
            (Some(file), _, _) => file.display().to_string(),
            (None, Some(c), _) => format!(
                "ISO 8608 class {c}, seed {}, {} m at {} m, w = {}",
                r.seed.unwrap_or(1),
                r.length_m.unwrap_or(250.0),
                r.spacing_m.unwrap_or(0.05),
                r.waviness.unwrap_or(2.0)
            ),
            (None, None, Some(g)) => format!(
                "ISO 8608 Gd(n0) = {g} m^3, seed {}, {} m at {} m, w = {}",
                r.seed.unwrap_or(1),
                r.length_m.unwrap_or(250.0),
                r.spacing_m.unwrap_or(0.05),
                r.waviness.unwrap_or(2.0)
            ),
            (None, None, None) => "default".to_string(),
        };
        vec![
            ("years", self.years.to_string(), "years"),
            (
                "reference",
                self.reference
                    .clone()
                    .unwrap_or_else(|| "(first case)".into()),
                "",
            ),
            (
                "traffic.bus_passes_per_lane_per_day",
                num(t.bus_passes_per_lane_per_day),
                "passes/lane/day",
            ),
            (
                "traffic.growth_pct_per_year",
                num(t.growth_pct_per_year),
                "%/year",
            ),
            (
                "traffic.other_esal_mesal_per_year",
                num(t.other_esal_mesal_per_year),
                "MESAL/year",
            ),
            (
                "traffic.other_fuel_l_per_km_year",
                num(t.other_fuel_l_per_km_year),
                "L/km/year",
            ),
            (
                "traffic.other_fuel_pct_per_iri",
                num(t.other_fuel_pct_per_iri),
                "% per m/km",
            ),
            ("pavement.initial_iri_m_km", num(p.initial_iri_m_km), "m/km"),
            ("pavement.snpk", num(p.snpk), ""),
            ("pavement.age_years", num(p.age_years), "years"),
            ("pavement.environment_m", num(p.environment_m), "1/year"),
            ("pavement.kgm", num(p.kgm), ""),
            ("pavement.kgp", num(p.kgp), ""),
            ("pavement.section_length_km", num(p.section_length_km), "km"),
            ("pavement.texture_depth_mm", num(p.texture_depth_mm), "mm"),
            ("pavement.deflection_mm", num(p.deflection_mm), "mm"),
            ("pavement.snow_pct", num(p.snow_pct), "%"),
            ("pavement.wet_pct", num(p.wet_pct), "%"),
            ("damage.standard_axle_kn", num(d.standard_axle_kn), "kN"),
            ("damage.exponent", d.exponent.to_string(), ""),
            (
                "damage.front_axle",
                match d.front_axle {
                    FrontAxle::Standard => "standard".into(),
                    FrontAxle::SingleTyre => "single_tyre".into(),
                },
                "",
            ),
            (
                "damage.single_tyre_standard_kn",
                num(d.single_tyre_standard_kn),
                "kN",
            ),
            ("road.speed_kmh", num(r.speed_kmh), "km/h"),
            ("road.profile", road, ""),
            ("road.iri_m_km", opt(r.iri_m_km), "m/km"),
            ("road.duration_s", opt(r.duration_s), "s"),
            ("road.dt_s", num(r.dt_s), "s"),
            ("vehicle.mass_kg", opt(v.mass_kg), "kg"),
            ("vehicle.drag_coefficient", num(v.drag_coefficient), ""),
            ("vehicle.frontal_area_m2", num(v.frontal_area_m2), "m^2"),
            (
                "vehicle.air_density_kg_m3",
                num(v.air_density_kg_m3),
                "kg/m^3",
            ),
            ("vehicle.wheels", v.wheels.to_string(), ""),
            ("vehicle.wheel_diameter_m", num(v.wheel_diameter_m), "m"),
            ("vehicle.tyre_factor_cr1", num(v.tyre_factor_cr1), ""),
            ("vehicle.kcr2", num(v.kcr2), ""),
            (
                "vehicle.drivetrain_efficiency",
                num(v.drivetrain_efficiency),
                "",
            ),
            (
                "vehicle.bsfc_marginal_g_kwh",
                num(v.bsfc_marginal_g_kwh),
                "g/kWh",
            ),
            ("vehicle.engine_offset_kw", num(v.engine_offset_kw), "kW"),
            ("vehicle.auxiliary_kw", num(v.auxiliary_kw), "kW"),
            ("fuel.density_kg_l", num(f.density_kg_l), "kg/L"),
            ("fuel.co2_kg_per_kg", num(f.co2_kg_per_kg), "kg/kg"),
            (
                "fuel.bus_fuel_l_per_100km",
                opt(f.bus_fuel_l_per_100km),
                "L/100 km",
            ),
            ("fuel.bus_pct_per_iri", opt(f.bus_pct_per_iri), "% per m/km"),
            ("fuel.band_pct", num(f.band_pct), "%"),
            ("fuel.miravec_elasticity", num(f.miravec_elasticity), ""),
        ]
    }
}

/// Source of the default of `key` (empty if the key has none).
pub fn source_of(key: &str) -> &'static str {
    SOURCES
        .iter()
        .find(|(k, _)| *k == key)
        .map_or("", |(_, s)| *s)
}
