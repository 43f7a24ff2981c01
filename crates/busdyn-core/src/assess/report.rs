//! The result of an assessment: per case and per difference from the reference, per year and in
//! total, every figure with its bounds; and the per-year table the CLI writes as CSV (see
//! docs/assessment.md, "Output").

use serde::Serialize;

use super::damage::AxleDamage;
use super::dissipation::ElementPower;
use super::fuel_sensitivity::Sensitivity;
use super::settings::Setting;
use crate::sweep::ColumnData;

/// A figure and its bounds, `lower ≤ central ≤ upper`.
///
/// `central` assumes dynamic loads fall at random places along the road (Eisenmann's mean) and
/// the central fuel sensitivity. The bounds span that and spatially repeatable loading (every
/// pass hits the same spots: the 95th-percentile factor) combined with the lowest and highest
/// fuel sensitivities of the routes. For ESAL and IRI, which do not involve fuel, the random
/// case is the central value and one of the bounds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Range {
    /// The headline estimate.
    pub central: f64,
    /// The smallest value of the span.
    pub lower: f64,
    /// The largest value of the span.
    pub upper: f64,
}

impl Range {
    /// `central` with bounds spanning it and `others`.
    pub fn spanning(central: f64, others: impl IntoIterator<Item = f64>) -> Self {
        let (lower, upper) = others
            .into_iter()
            .fold((central, central), |(lo, hi), v| (lo.min(v), hi.max(v)));
        Self {
            central,
            lower,
            upper,
        }
    }

    /// Every field multiplied by `factor` (> 0), e.g. kg to t.
    pub fn scaled(self, factor: f64) -> Self {
        Self {
            central: self.central * factor,
            lower: self.lower * factor,
            upper: self.upper * factor,
        }
    }
}

/// The figures of one year (or of the whole period) for a case or a difference. For a
/// difference every field is the candidate's minus the reference's, with bounds from the same
/// assumptions applied to both.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figures {
    /// Bus passes on the lane (in the year, or in the period).
    pub bus_passes: f64,
    /// ESAL of the bus passes, millions (the year's, or the period's sum).
    pub esal_mesal: Range,
    /// IRI at the end of the year (or period), m/km.
    pub iri_m_km: Range,
    /// IRI increase since the start of the analysis, m/km.
    pub delta_iri_m_km: Range,
    /// Extra fuel of the traffic on the section from that increase (road-mediated: buses and,
    /// if given, the other traffic), L.
    pub delta_fuel_l: Range,
    /// The same as a share of the traffic's fuel at the initial IRI, %.
    pub delta_fuel_pct: Range,
    /// CO2 of the extra fuel, kg.
    pub delta_co2_kg: Range,
    /// CO2 of the extra fuel, t.
    pub delta_co2_t: Range,
    /// Fuel the buses burn to supply the power dissipated in their dampers and tyres (the
    /// self-effect on the bus, route c), L; `None` for cases with given loads.
    pub self_effect_fuel_l: Option<f64>,
    /// CO2 of the self-effect fuel, kg.
    pub self_effect_co2_kg: Option<f64>,
}

/// The figures of one analysis year.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Year {
    /// Analysis year, 1 = the first.
    pub year: u32,
    /// Its figures.
    #[serde(flatten)]
    pub figures: Figures,
}

/// Standard axles of one bus pass at the scenario's exponent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EsalPerPass {
    /// At static loads.
    pub static_loads: f64,
    /// Loads random in space (Φ_mean).
    pub random: f64,
    /// Spatially repeatable loads (95th percentile along the road).
    pub repeatable: f64,
}

/// Damage of one pass relative to the same bus at static loads, for one exponent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RelativeDamage {
    /// Damage-law exponent n.
    pub exponent: u32,
    /// ESAL ratio dynamic/static, loads random in space.
    pub random: f64,
    /// ESAL ratio dynamic/static, spatially repeatable loads.
    pub repeatable: f64,
}

/// Energy the bus dissipates in its viscous elements on the simulated road (route c).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SelfEffect {
    /// Mean power per element on the simulated road, W.
    pub elements: Vec<ElementPower>,
    /// Total mean power on the simulated road, W.
    pub total_w: f64,
    /// The same as energy per km, kJ/km.
    pub energy_kj_per_km: f64,
    /// Total power scaled to the section's initial IRI, W.
    pub at_initial_iri_w: f64,
    /// Fuel that supplies it at the initial IRI, L/100 km.
    pub fuel_l_per_100km: f64,
    /// The same as a share of the bus's fuel, %.
    pub fuel_share_pct: f64,
}

/// Everything about one suspension case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResult {
    /// The case's name.
    pub name: String,
    /// True for a simulated case, false for given load statistics.
    pub simulated: bool,
    /// Load statistics and damage factors [front, rear].
    pub axles: [AxleDamage; 2],
    /// Aggregate 95th-percentile damage factor of both axles along the road, per exponent
    /// (2, 4, 6); `None` for given loads.
    pub spatial_factors: Option<Vec<f64>>,
    /// ESAL per pass at the scenario's exponent.
    pub esal_per_pass: EsalPerPass,
    /// Relative damage per pass for each sensitivity exponent.
    pub relative_damage: Vec<RelativeDamage>,
    /// The driver's ISO 2631-1 weighted r.m.s. acceleration a_w, m/s² (simulated cases).
    pub aw_m_s2: Option<f64>,
    /// Route (c) on the simulated road; `None` for given loads.
    pub self_effect: Option<SelfEffect>,
    /// Year by year.
    pub years: Vec<Year>,
    /// The whole period: sums, and IRI at the end.
    pub total: Figures,
}

/// A candidate case compared with the reference.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Difference {
    /// The candidate's name.
    pub candidate: String,
    /// The reference's name.
    pub reference: String,
    /// Year by year, candidate minus reference.
    pub years: Vec<Year>,
    /// The whole period, candidate minus reference.
    pub total: Figures,
}

/// The fuel sensitivities to IRI by route, % fuel per m/km, at the scenario's speed and the
/// section's initial IRI.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FuelRoutes {
    /// (a) Zaabar & Chatti for heavy vehicles at the speed.
    pub zaabar_chatti: f64,
    /// (b) HDM-4 rolling resistance through the cruise model.
    pub mechanistic: f64,
    /// HDM-4 rolling resistance of the coach at the initial IRI, N.
    pub rolling_resistance_n: f64,
    /// Its growth per m/km of IRI, N.
    pub rolling_resistance_per_iri_n: f64,
    /// (c) the reference bus's own dissipation (IRI² scaling); `None` for given loads.
    pub dissipation: Option<f64>,
    /// The MIRAVEC low bound.
    pub miravec: f64,
    /// The buses' sensitivity the assessment uses, with bounds over the routes.
    pub bus: Sensitivity,
    /// The other traffic's sensitivity, with bounds.
    pub other_traffic: Sensitivity,
}

/// The result of [`assess`](super::assess).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Assessment {
    /// Name of the reference case.
    pub reference: String,
    /// Analysis period, years.
    pub years: u32,
    /// Speed of the runs and the fuel models, km/h.
    pub speed_kmh: f64,
    /// Section length the results are summed over, km.
    pub section_length_km: f64,
    /// How the front axle is counted.
    pub front_axle: String,
    /// The road the cases were simulated on.
    pub road: String,
    /// Mass of the coach in the fuel model, kg.
    pub bus_mass_kg: f64,
    /// The buses' fuel consumption at the initial IRI, L/100 km.
    pub bus_fuel_l_per_100km: f64,
    /// Where that figure comes from.
    pub bus_fuel_source: String,
    /// The fuel sensitivities by route.
    pub fuel_routes: FuelRoutes,
    /// Every case.
    pub cases: Vec<CaseResult>,
    /// Every non-reference case against the reference.
    pub differences: Vec<Difference>,
    /// Every input with its source.
    pub settings: Vec<Setting>,
    /// Statements about the models that hold for every scenario (assumptions, unverified
    /// coefficients).
    pub notes: Vec<String>,
    /// Models used outside their sources' range, and run validity problems.
    pub warnings: Vec<String>,
}

impl Assessment {
    /// The per-year table: one row per case and year, a `total` row per case, then the same for
    /// every difference (`case` = `candidate - reference`). Columns: `case`, `year`,
    /// `bus_passes`, then for every ranged figure its central value and `_lower`/`_upper`, then
    /// the self-effect (NaN where it does not apply).
    pub fn table(&self) -> Vec<(String, ColumnData)> {
        let mut rows: Vec<(String, String, &Figures)> = Vec::new();
        for c in &self.cases {
            rows.extend(
                c.years
                    .iter()
                    .map(|y| (c.name.clone(), y.year.to_string(), &y.figures)),
            );
            rows.push((c.name.clone(), "total".into(), &c.total));
        }
        for d in &self.differences {
            let name = format!("{} - {}", d.candidate, d.reference);
            rows.extend(
                d.years
                    .iter()
                    .map(|y| (name.clone(), y.year.to_string(), &y.figures)),
            );
            rows.push((name, "total".into(), &d.total));
        }
        let text = |f: &dyn Fn(&(String, String, &Figures)) -> String| {
            ColumnData::Text(rows.iter().map(f).collect())
        };
        let number =
            |f: &dyn Fn(&Figures) -> f64| ColumnData::Number(rows.iter().map(|r| f(r.2)).collect());
        let mut cols = vec![
            ("case".to_string(), text(&|r| r.0.clone())),
            ("year".to_string(), text(&|r| r.1.clone())),
            ("bus_passes".to_string(), number(&|f| f.bus_passes)),
        ];
        type Get = fn(&Figures) -> Range;
        let ranged: [(&str, Get); 7] = [
            ("esal_mesal", |f| f.esal_mesal),
            ("iri_m_km", |f| f.iri_m_km),
            ("delta_iri_m_km", |f| f.delta_iri_m_km),
            ("delta_fuel_l", |f| f.delta_fuel_l),
            ("delta_fuel_pct", |f| f.delta_fuel_pct),
            ("delta_co2_kg", |f| f.delta_co2_kg),
            ("delta_co2_t", |f| f.delta_co2_t),
        ];
        for (name, get) in ranged {
            cols.push((name.to_string(), number(&|f| get(f).central)));
            cols.push((format!("{name}_lower"), number(&|f| get(f).lower)));
            cols.push((format!("{name}_upper"), number(&|f| get(f).upper)));
        }
        cols.push((
            "self_effect_fuel_l".to_string(),
            number(&|f| f.self_effect_fuel_l.unwrap_or(f64::NAN)),
        ));
        cols.push((
            "self_effect_co2_kg".to_string(),
            number(&|f| f.self_effect_co2_kg.unwrap_or(f64::NAN)),
        ));
        cols
    }
}
