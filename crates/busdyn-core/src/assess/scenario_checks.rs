//! Validation of a [`Scenario`]: every impossible value is an error naming its key (and line),
//! every model used outside its source's range a warning (see docs/assessment.md, "Scenario").

use super::esal::STANDARD_AXLE_KN;
use super::fuel_sensitivity::ZAABAR_CHATTI_SPEED_RANGE_KMH;
use super::roughness::SNPK_MIN;
use super::scenario::{Scenario, scaled_params};
use crate::error::Result;
use crate::params::{param_info, param_names};
use crate::sweep::GROUPS;

/// Most analysis years accepted.
pub const MAX_YEARS: u32 = 100;

/// Highest initial IRI accepted, m/km (damaged unpaved roads reach about 20 m/km).
pub const MAX_IRI_M_KM: f64 = 30.0;

/// Diesel densities of EN 590 at 15 °C, kg/L.
pub const EN590_DENSITY_KG_L: (f64, f64) = (0.820, 0.845);

/// Range of HDM-4's tabulated environmental coefficients m, 1/year.
pub const HDM4_ENVIRONMENT_M_RANGE: (f64, f64) = (0.005, 0.1);

/// DLC range reported for heavy vehicles in service (Cebon 1989; OECD DIVINE 1998).
pub const TYPICAL_DLC_MAX: f64 = 0.3;

impl Scenario {
    /// Check every value; returns the warnings for models used outside their sources' range.
    pub fn validate(&self) -> Result<Vec<String>> {
        let mut w = Vec::new();
        if self.years == 0 || self.years > MAX_YEARS {
            return Err(self.invalid("years", self.years, &format!("1 to {MAX_YEARS} years")));
        }
        self.validate_traffic()?;
        self.validate_pavement(&mut w)?;
        self.validate_damage(&mut w)?;
        self.validate_road(&mut w)?;
        self.validate_vehicle()?;
        self.validate_fuel(&mut w)?;
        self.validate_cases(&mut w)?;
        self.reference_index()?;
        Ok(w)
    }

    fn check(&self, key: &str, v: f64, ok: bool, allowed: &str) -> Result<()> {
        if v.is_finite() && ok {
            Ok(())
        } else {
            Err(self.invalid(key, v, allowed))
        }
    }

    fn positive(&self, key: &str, v: f64) -> Result<()> {
        self.check(key, v, v > 0.0, "a finite value > 0")
    }

    fn non_negative(&self, key: &str, v: f64) -> Result<()> {
        self.check(key, v, v >= 0.0, "a finite value ≥ 0")
    }

    fn validate_traffic(&self) -> Result<()> {
        let t = &self.traffic;
        self.non_negative(
            "traffic.bus_passes_per_lane_per_day",
            t.bus_passes_per_lane_per_day,
        )?;
        self.check(
            "traffic.growth_pct_per_year",
            t.growth_pct_per_year,
            t.growth_pct_per_year > -100.0,
            "a finite growth > -100 % per year",
        )?;
        self.non_negative(
            "traffic.other_esal_mesal_per_year",
            t.other_esal_mesal_per_year,
        )?;
        self.non_negative(
            "traffic.other_fuel_l_per_km_year",
            t.other_fuel_l_per_km_year,
        )?;
        self.non_negative("traffic.other_fuel_pct_per_iri", t.other_fuel_pct_per_iri)
    }

    fn validate_pavement(&self, w: &mut Vec<String>) -> Result<()> {
        let p = &self.pavement;
        self.check(
            "pavement.initial_iri_m_km",
            p.initial_iri_m_km,
            p.initial_iri_m_km > 0.0 && p.initial_iri_m_km <= MAX_IRI_M_KM,
            &format!("an IRI in (0, {MAX_IRI_M_KM}] m/km"),
        )?;
        self.positive("pavement.snpk", p.snpk)?;
        if p.snpk < SNPK_MIN {
            w.push(self.warning(
                "pavement.snpk",
                format!(
                    "{} is below HDM-4's lower bound {SNPK_MIN}; the structural term uses {SNPK_MIN}",
                    p.snpk
                ),
            ));
        }
        self.non_negative("pavement.age_years", p.age_years)?;
        self.non_negative("pavement.environment_m", p.environment_m)?;
        let (lo, hi) = HDM4_ENVIRONMENT_M_RANGE;
        if !(lo..=hi).contains(&p.environment_m) {
            w.push(self.warning(
                "pavement.environment_m",
                format!(
                    "{} is outside the range of HDM-4's table ({lo}-{hi} per year)",
                    p.environment_m
                ),
            ));
        }
        self.positive("pavement.kgm", p.kgm)?;
        self.positive("pavement.kgp", p.kgp)?;
        self.positive("pavement.section_length_km", p.section_length_km)?;
        self.non_negative("pavement.texture_depth_mm", p.texture_depth_mm)?;
        self.non_negative("pavement.deflection_mm", p.deflection_mm)?;
        for (key, v) in [
            ("pavement.snow_pct", p.snow_pct),
            ("pavement.wet_pct", p.wet_pct),
        ] {
            self.check(key, v, (0.0..=100.0).contains(&v), "0 to 100 %")?;
        }
        self.check(
            "pavement.wet_pct",
            p.snow_pct + p.wet_pct,
            p.snow_pct + p.wet_pct <= 100.0,
            "a share that leaves snow_pct + wet_pct ≤ 100 %",
        )
    }

    fn validate_damage(&self, w: &mut Vec<String>) -> Result<()> {
        let d = &self.damage;
        self.positive("damage.standard_axle_kn", d.standard_axle_kn)?;
        self.positive("damage.single_tyre_standard_kn", d.single_tyre_standard_kn)?;
        if !super::damage::SENSITIVITY_EXPONENTS.contains(&d.exponent) {
            return Err(self.invalid(
                "damage.exponent",
                d.exponent,
                "2, 4 or 6 (HDM-4 is calibrated for 4)",
            ));
        }
        if d.exponent != 4 {
            w.push(self.warning(
                "damage.exponent",
                format!(
                    "HDM-4's structural roughness term is calibrated with fourth-power ESAL; exponent {} makes its YE4 a sensitivity, not a prediction",
                    d.exponent
                ),
            ));
        }
        if (d.standard_axle_kn - STANDARD_AXLE_KN).abs() > 1e-9 {
            w.push(self.warning(
                "damage.standard_axle_kn",
                format!(
                    "HDM-4's structural roughness term is calibrated in {STANDARD_AXLE_KN} kN ESAL; convert national standard axles only for reporting"
                ),
            ));
        }
        Ok(())
    }

    fn validate_road(&self, w: &mut Vec<String>) -> Result<()> {
        let r = &self.road;
        self.check(
            "road.speed_kmh",
            r.speed_kmh,
            r.speed_kmh > 0.0 && r.speed_kmh <= 400.0,
            "a speed in (0, 400] km/h",
        )?;
        let (lo, hi) = ZAABAR_CHATTI_SPEED_RANGE_KMH;
        if !(lo..=hi).contains(&r.speed_kmh) {
            w.push(self.warning(
                "road.speed_kmh",
                format!(
                    "{} km/h is outside the speeds of Zaabar & Chatti's heavy-vehicle results ({lo}-{hi} km/h); the empirical fuel route is extrapolated",
                    r.speed_kmh
                ),
            ));
        }
        let synthetic = r.class.is_some() || r.gd_n0_m3.is_some();
        if let (Some(file), true) = (&r.file, synthetic) {
            return Err(self.invalid(
                "road.file",
                file.display(),
                "either a profile file or a synthetic road (class or gd_n0_m3), not both",
            ));
        }
        if r.class.is_some() && r.gd_n0_m3.is_some() {
            return Err(self.invalid(
                "road.gd_n0_m3",
                r.gd_n0_m3.map_or(String::new(), |g| g.to_string()),
                "either class or gd_n0_m3, not both",
            ));
        }
        for (key, given) in [
            ("road.seed", r.seed.is_some()),
            ("road.length_m", r.length_m.is_some()),
            ("road.spacing_m", r.spacing_m.is_some()),
            ("road.waviness", r.waviness.is_some()),
        ] {
            if given && !synthetic {
                return Err(self.invalid(
                    key,
                    "given",
                    "only together with a synthetic road (class or gd_n0_m3)",
                ));
            }
        }
        for (key, v) in [
            ("road.gd_n0_m3", r.gd_n0_m3),
            ("road.length_m", r.length_m),
            ("road.spacing_m", r.spacing_m),
            ("road.waviness", r.waviness),
            ("road.iri_m_km", r.iri_m_km),
            ("road.duration_s", r.duration_s),
        ] {
            if let Some(v) = v {
                self.positive(key, v)?;
            }
        }
        self.check(
            "road.dt_s",
            r.dt_s,
            r.dt_s > 0.0 && r.dt_s <= 0.1,
            "a step in (0, 0.1] s",
        )
    }

    fn validate_vehicle(&self) -> Result<()> {
        let v = &self.vehicle;
        if let Some(m) = v.mass_kg {
            self.positive("vehicle.mass_kg", m)?;
        }
        self.positive("vehicle.drag_coefficient", v.drag_coefficient)?;
        self.positive("vehicle.frontal_area_m2", v.frontal_area_m2)?;
        self.positive("vehicle.air_density_kg_m3", v.air_density_kg_m3)?;
        if v.wheels == 0 {
            return Err(self.invalid("vehicle.wheels", 0, "at least 1 wheel"));
        }
        self.positive("vehicle.wheel_diameter_m", v.wheel_diameter_m)?;
        self.positive("vehicle.tyre_factor_cr1", v.tyre_factor_cr1)?;
        self.positive("vehicle.kcr2", v.kcr2)?;
        self.check(
            "vehicle.drivetrain_efficiency",
            v.drivetrain_efficiency,
            v.drivetrain_efficiency > 0.0 && v.drivetrain_efficiency <= 1.0,
            "an efficiency in (0, 1]",
        )?;
        self.positive("vehicle.bsfc_marginal_g_kwh", v.bsfc_marginal_g_kwh)?;
        self.non_negative("vehicle.engine_offset_kw", v.engine_offset_kw)?;
        self.non_negative("vehicle.auxiliary_kw", v.auxiliary_kw)
    }

    fn validate_fuel(&self, w: &mut Vec<String>) -> Result<()> {
        let f = &self.fuel;
        self.positive("fuel.density_kg_l", f.density_kg_l)?;
        let (lo, hi) = EN590_DENSITY_KG_L;
        if !(lo..=hi).contains(&f.density_kg_l) {
            w.push(self.warning(
                "fuel.density_kg_l",
                format!(
                    "{} kg/L is outside EN 590 diesel ({lo}-{hi} kg/L); the CO2 factor is for diesel",
                    f.density_kg_l
                ),
            ));
        }
        self.positive("fuel.co2_kg_per_kg", f.co2_kg_per_kg)?;
        if let Some(v) = f.bus_fuel_l_per_100km {
            self.positive("fuel.bus_fuel_l_per_100km", v)?;
        }
        if let Some(v) = f.bus_pct_per_iri {
            self.non_negative("fuel.bus_pct_per_iri", v)?;
        }
        self.check(
            "fuel.band_pct",
            f.band_pct,
            (0.0..=100.0).contains(&f.band_pct),
            "0 to 100 %",
        )?;
        self.non_negative("fuel.miravec_elasticity", f.miravec_elasticity)
    }

    fn validate_cases(&self, w: &mut Vec<String>) -> Result<()> {
        if self.cases.is_empty() {
            return Err(self.invalid(
                "cases",
                "none",
                "at least one [[cases]] table (a reference and the candidates)",
            ));
        }
        for (i, c) in self.cases.iter().enumerate() {
            let key = |k: &str| format!("cases[{i}].{k}");
            if c.name.trim().is_empty() {
                return Err(self.invalid(&key("name"), "\"\"", "a non-empty name"));
            }
            if self.cases[..i].iter().any(|o| o.name == c.name) {
                return Err(self.invalid(
                    &key("name"),
                    format!("\"{}\"", c.name),
                    "a name no other case has",
                ));
            }
            if let (Some(_), Some(file)) = (&c.preset, &c.params_file) {
                return Err(self.invalid(
                    &key("params_file"),
                    file.display(),
                    "either a preset or a parameter file, not both",
                ));
            }
            for (k, &v) in &c.scale {
                if param_info(k).is_none() && !GROUPS.iter().any(|(g, _)| g == k) {
                    let groups: Vec<&str> = GROUPS.iter().map(|(g, _)| *g).collect();
                    return Err(self.invalid(
                        &key(&format!("scale.{k}")),
                        v,
                        &format!(
                            "a parameter ({}) or group ({})",
                            param_names().join(", "),
                            groups.join(", ")
                        ),
                    ));
                }
                self.positive(&key(&format!("scale.{k}")), v)?;
            }
            let scaled = scaled_params(&c.scale);
            if let Some(dup) = scaled
                .iter()
                .enumerate()
                .find_map(|(j, p)| scaled[..j].contains(p).then_some(*p))
            {
                return Err(self.invalid(
                    &key("scale"),
                    dup,
                    "keys that change different parameters (a group and one of its members both scale this one)",
                ));
            }
            for (k, &v) in &c.set {
                if param_info(k).is_none() {
                    return Err(self.invalid(
                        &key(&format!("set.{k}")),
                        v,
                        &format!("a parameter: {}", param_names().join(", ")),
                    ));
                }
                if scaled.contains(&k.as_str()) {
                    return Err(self.invalid(
                        &key(&format!("set.{k}")),
                        v,
                        "a parameter that `scale` does not change as well",
                    ));
                }
            }
            if let Some(l) = &c.loads {
                self.check_loads_alone(i)?;
                for (k, v) in [
                    ("loads.dlc_front", l.dlc_front),
                    ("loads.dlc_rear", l.dlc_rear),
                ] {
                    self.check(&key(k), v, (0.0..=1.0).contains(&v), "a DLC from 0 to 1")?;
                    if v > TYPICAL_DLC_MAX {
                        w.push(self.warning(
                            &key(k),
                            format!(
                                "{v} is above the DLC of heavy vehicles in service (0.05-{TYPICAL_DLC_MAX}); Gaussian loads with this DLC often leave the road"
                            ),
                        ));
                    }
                }
                for (k, v) in [
                    ("loads.static_front_kn", l.static_front_kn),
                    ("loads.static_rear_kn", l.static_rear_kn),
                ] {
                    if let Some(v) = v {
                        self.positive(&key(k), v)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// A case with given `loads` is not simulated: `scale` or `set` beside it would change
    /// nothing but the static loads, so the pair is refused at the case's line, saying which
    /// to keep.
    fn check_loads_alone(&self, i: usize) -> Result<()> {
        let c = &self.cases[i];
        let other = match (c.scale.is_empty(), c.set.is_empty()) {
            (false, _) => "scale",
            (true, false) => "set",
            (true, true) => return Ok(()),
        };
        let why = format!(
            "given loads are not simulated, so `{other}` would change nothing but the static \
             loads; keep `loads` for measured or published load statistics \
             (static_front_kn/static_rear_kn in it give other static loads), or keep `{other}` \
             and drop `loads` to simulate the changed bus"
        );
        let name = format!("cases[{i}]");
        if self.origin.source.is_none() {
            return Err(crate::BusdynError::invalid(
                format!("{name} (\"{}\")", c.name),
                format!("loads and {other}"),
                format!("either `loads` or `{other}`: {why}"),
            ));
        }
        Err(crate::BusdynError::file(
            self.source(),
            self.line_of(&name),
            format!("case \"{}\" has both `loads` and `{other}`: {why}", c.name),
        ))
    }
}
