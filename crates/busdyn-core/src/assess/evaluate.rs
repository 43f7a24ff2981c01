//! [`assess`]: the whole chain for a [`Scenario`] — simulate (or take) each case's axle loads,
//! damage factors, ESAL, HDM-4 IRI trajectories, fuel and CO2, per year and in total, for every
//! case and every difference from the reference.

use super::case_loads::{CaseLoads, given_loads, simulated_loads};
use super::cruise_fuel::{Cruise, l_per_100km};
use super::dissipation::{DissipationInput, scaled_to_iri};
use super::esal::{mesal, passes_in_year, standard_loads_n};
use super::fuel_sensitivity::{
    Sensitivity, elasticity_pct_per_iri, marginal_pct_per_iri, span,
    zaabar_chatti_heavy_pct_per_iri,
};
use super::report::{
    Assessment, CaseResult, Difference, Figures, FuelRoutes, Range, SelfEffect, Year,
};
use super::rolling_resistance::{HEAVY_VEHICLE_MIN_KG, RollingResistance};
use super::roughness::{Hdm4Pavement, iri_trajectory};
use super::scenario::Scenario;
use crate::error::{BusdynError, Result};
use crate::params::G;
use crate::road::Profile;

/// The damage assumptions the bounds span: loads random in space, spatially repeatable.
const RANDOM: usize = 0;
const REPEATABLE: usize = 1;
/// Fuel sensitivities: lower, central, upper.
const SENSITIVITIES: usize = 3;
const CENTRAL: usize = 1;

/// Run the assessment chain for `scenario` (see docs/assessment.md): validates the scenario,
/// runs one simulation per simulated case through the engine, and returns every figure with its
/// bounds, the fuel routes side by side, every input with its source, notes and warnings.
pub fn assess(scenario: &Scenario) -> Result<Assessment> {
    let s = scenario;
    let mut warnings = s.validate()?;
    let reference = s.reference_index()?;
    let (road, loads) = case_loads(s, &mut warnings)?;

    let speed_m_s = s.road.speed_kmh / 3.6;
    let iri0 = s.pavement.initial_iri_m_km;
    let road_iri = simulated_road_iri(s, road.as_ref(), &mut warnings);
    let (fuel, veh, pav) = (&s.fuel, &s.vehicle, &s.pavement);
    let ref_static = loads[reference].axles.each_ref().map(|a| a.static_load_n);
    let mass_kg = veh.mass_kg.unwrap_or((ref_static[0] + ref_static[1]) / G);
    let (rolling, cruise) = vehicle_models(s);
    if mass_kg <= HEAVY_VEHICLE_MIN_KG {
        warnings.push(format!(
            "{}: the coach's mass {mass_kg:.0} kg is below {HEAVY_VEHICLE_MIN_KG} kg, the lightest vehicle HDM-4's heavy-vehicle rolling resistance is for",
            s.source()
        ));
    }
    let fr0 = rolling.force_n(mass_kg, speed_m_s, iri0);
    let model_g_km = cruise.fuel_g_per_km(fr0 + cruise.drag_n(speed_m_s), speed_m_s);
    let g_per_l = fuel.density_kg_l * 1e3;
    let (bus_g_km, bus_fuel_source) = match fuel.bus_fuel_l_per_100km {
        Some(l) => (
            l / 100.0 * g_per_l,
            "the scenario (fuel.bus_fuel_l_per_100km)".to_string(),
        ),
        None => (
            model_g_km,
            format!(
                "the cruise model: HDM-4 rolling resistance at IRI {iri0} m/km, drag, Willans engine"
            ),
        ),
    };

    // Fuel sensitivities by route, % per m/km at the initial IRI.
    let zaabar_chatti = zaabar_chatti_heavy_pct_per_iri(s.road.speed_kmh);
    let dfr = rolling.force_per_iri_n(mass_kg, speed_m_s);
    let mechanistic = marginal_pct_per_iri(
        cruise.marginal_fuel_g_per_km(dfr * speed_m_s, speed_m_s),
        bus_g_km,
    );
    // P(IRI) = P_sim·(IRI/IRI_road)², so dP/dIRI = 2·P(IRI_0)/IRI_0.
    let dissipation = loads[reference].dissipation.as_ref().map(|d| {
        let p0 = scaled_to_iri(d.total_w(), road_iri, iri0);
        marginal_pct_per_iri(
            cruise.marginal_fuel_g_per_km(2.0 * p0 / iri0, speed_m_s),
            bus_g_km,
        )
    });
    let miravec = elasticity_pct_per_iri(fuel.miravec_elasticity, iri0);
    let central = fuel.bus_pct_per_iri.unwrap_or(zaabar_chatti);
    let routes: Vec<f64> = [zaabar_chatti, mechanistic, miravec]
        .into_iter()
        .chain(dissipation)
        .collect();
    let bus_sensitivity = span(central, fuel.band_pct, &routes);
    let other_sensitivity = span(s.traffic.other_fuel_pct_per_iri, fuel.band_pct, &[miravec]);

    let chain = Chain {
        s,
        hdm4: Hdm4Pavement {
            snpk: pav.snpk,
            environment_m: pav.environment_m,
            kgm: pav.kgm,
            kgp: pav.kgp,
            initial_age_years: pav.age_years,
        },
        passes: (1..=s.years)
            .map(|y| {
                passes_in_year(
                    s.traffic.bus_passes_per_lane_per_day,
                    s.traffic.growth_pct_per_year,
                    y,
                )
            })
            .collect::<Result<Vec<_>>>()?,
        bus_l_per_km: bus_g_km / g_per_l,
        sensitivities: [bus_sensitivity, other_sensitivity],
        cruise,
        speed_m_s,
        road_iri,
        co2_per_l: fuel.density_kg_l * fuel.co2_kg_per_kg,
    };
    let points: Vec<Vec<Point>> = loads.iter().map(|l| chain.points(l)).collect();
    let (cases, differences) = results(&chain, loads, &points, reference, bus_g_km);
    let front_axle = s
        .damage
        .front_axle
        .describe(s.damage.standard_axle_kn, s.damage.single_tyre_standard_kn);
    let road_label = road.as_ref().map_or(
        "none (every case has given loads)".to_string(),
        Profile::describe,
    );
    let notes = notes(s, &front_axle, road.is_some().then_some(road_iri));
    if s.cases.len() == 1 {
        warnings.push(format!(
            "{}: only one case: there is no difference to report",
            s.source()
        ));
    }
    Ok(Assessment {
        reference: s.cases[reference].name.clone(),
        years: s.years,
        speed_kmh: s.road.speed_kmh,
        section_length_km: pav.section_length_km,
        front_axle,
        road: road_label,
        bus_mass_kg: mass_kg,
        bus_fuel_l_per_100km: l_per_100km(bus_g_km, fuel.density_kg_l),
        bus_fuel_source,
        fuel_routes: FuelRoutes {
            zaabar_chatti,
            mechanistic,
            rolling_resistance_n: fr0,
            rolling_resistance_per_iri_n: dfr,
            dissipation,
            miravec,
            bus: bus_sensitivity,
            other_traffic: other_sensitivity,
        },
        cases,
        differences,
        settings: s.settings(),
        notes,
        warnings,
    })
}

/// Each case's axle loads, given or simulated on the scenario's road (built only when a case
/// is simulated, and returned for the rest of the chain).
fn case_loads(
    s: &Scenario,
    warnings: &mut Vec<String>,
) -> Result<(Option<Profile>, Vec<CaseLoads>)> {
    let n = s.damage.exponent;
    let standards = standard_loads_n(
        s.damage.front_axle,
        s.damage.standard_axle_kn,
        s.damage.single_tyre_standard_kn,
    );
    let road = if s.cases.iter().any(|c| c.loads.is_none()) {
        Some(s.road_profile().map_err(|e| in_road(s, e))?)
    } else {
        None
    };
    let mut loads = Vec::with_capacity(s.cases.len());
    for (i, case) in s.cases.iter().enumerate() {
        crate::cancel::check("assessment")?;
        let p = s.case_params(i)?;
        let l = match (&case.loads, &road) {
            (Some(given), _) => given_loads(given, &p, standards, n),
            (None, Some(road)) => simulated_loads(s, &p, road, standards, n, warnings, &case.name),
            // A road is built above whenever a case is simulated.
            (None, None) => Err(BusdynError::invalid(
                "road",
                "none",
                "a road for the simulated cases",
            )),
        }
        .map_err(|e| s.case_error(i, e))?;
        loads.push(l);
    }

    Ok((road, loads))
}

/// The coach's rolling resistance (HDM-4) and cruise model (drag, Willans engine) from the
/// scenario's vehicle and pavement.
fn vehicle_models(s: &Scenario) -> (RollingResistance, Cruise) {
    let (veh, pav) = (&s.vehicle, &s.pavement);
    let rolling = RollingResistance {
        wheels: f64::from(veh.wheels),
        wheel_diameter_m: veh.wheel_diameter_m,
        cr1: veh.tyre_factor_cr1,
        kcr2: veh.kcr2,
        texture_depth_mm: pav.texture_depth_mm,
        deflection_mm: pav.deflection_mm,
        snow_pct: pav.snow_pct,
        wet_pct: pav.wet_pct,
    };
    let cruise = Cruise {
        drag_area_m2: veh.drag_coefficient * veh.frontal_area_m2,
        air_density_kg_m3: veh.air_density_kg_m3,
        drivetrain_efficiency: veh.drivetrain_efficiency,
        bsfc_marginal_g_kwh: veh.bsfc_marginal_g_kwh,
        engine_offset_kw: veh.engine_offset_kw,
        auxiliary_kw: veh.auxiliary_kw,
    };
    (rolling, cruise)
}

/// Every case's figures, and every case's difference from the reference case.
fn results(
    chain: &Chain<'_>,
    loads: Vec<CaseLoads>,
    points: &[Vec<Point>],
    reference: usize,
    bus_g_km: f64,
) -> (Vec<CaseResult>, Vec<Difference>) {
    let s = chain.s;
    let cases: Vec<CaseResult> = s
        .cases
        .iter()
        .zip(loads)
        .zip(points)
        .map(|((case, l), p)| {
            let (years, total) = chain.report(p);
            CaseResult {
                name: case.name.clone(),
                simulated: case.loads.is_none(),
                self_effect: l
                    .dissipation
                    .as_ref()
                    .map(|d| chain.self_effect(d, bus_g_km)),
                axles: l.axles,
                spatial_factors: l.spatial_factors,
                esal_per_pass: l.esal,
                relative_damage: l.relative_damage,
                aw_m_s2: l.aw_m_s2,
                years,
                total,
            }
        })
        .collect();
    let differences = points
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != reference)
        .map(|(i, p)| {
            let d: Vec<Point> = p
                .iter()
                .zip(&points[reference])
                .map(|(c, r)| c.minus(r))
                .collect();
            let (years, total) = chain.report(&d);
            Difference {
                candidate: s.cases[i].name.clone(),
                reference: s.cases[reference].name.clone(),
                years,
                total,
            }
        })
        .collect();
    (cases, differences)
}

fn in_road(s: &Scenario, e: BusdynError) -> BusdynError {
    match e {
        // A CSV error already names its file and line.
        BusdynError::File { .. } | BusdynError::Io { .. } => e,
        other => BusdynError::file(s.source(), s.line_of("road"), format!("road: {other}")),
    }
}

/// The values of one year (or of the period) of a case or difference under each assumption the
/// bounds span.
#[derive(Clone, Copy)]
struct Point {
    passes: f64,
    /// MESAL of the bus passes, [random, repeatable].
    esal: [f64; 2],
    /// IRI at the end, m/km.
    iri: [f64; 2],
    /// IRI increase since the start, at the end, m/km.
    delta: [f64; 2],
    /// Extra traffic fuel, L, [damage][sensitivity lower, central, upper].
    fuel: [[f64; SENSITIVITIES]; 2],
    /// Fuel of the traffic at the initial IRI, L.
    traffic_fuel: f64,
    /// Self-effect fuel of the buses, L.
    self_fuel: Option<f64>,
}

impl Point {
    /// `self` minus `other` (the traffic's fuel stays `other`'s: the same traffic).
    fn minus(&self, other: &Point) -> Point {
        let sub = |a: [f64; 2], b: [f64; 2]| [a[0] - b[0], a[1] - b[1]];
        Point {
            passes: self.passes - other.passes,
            esal: sub(self.esal, other.esal),
            iri: sub(self.iri, other.iri),
            delta: sub(self.delta, other.delta),
            fuel: std::array::from_fn(|d| {
                std::array::from_fn(|k| self.fuel[d][k] - other.fuel[d][k])
            }),
            traffic_fuel: other.traffic_fuel,
            self_fuel: self.self_fuel.zip(other.self_fuel).map(|(a, b)| a - b),
        }
    }

    /// The period of the years `years`: sums, and IRI at the end.
    fn period(years: &[Point]) -> Point {
        let last = years.last().expect("at least one year");
        let sum = |f: &dyn Fn(&Point) -> f64| years.iter().map(f).sum::<f64>();
        Point {
            passes: sum(&|p| p.passes),
            esal: [0, 1].map(|d| sum(&|p| p.esal[d])),
            iri: last.iri,
            delta: last.delta,
            fuel: std::array::from_fn(|d| std::array::from_fn(|k| sum(&|p| p.fuel[d][k]))),
            traffic_fuel: sum(&|p| p.traffic_fuel),
            self_fuel: years.iter().map(|p| p.self_fuel).sum::<Option<f64>>(),
        }
    }
}

/// What every case's chain shares.
struct Chain<'a> {
    s: &'a Scenario,
    hdm4: Hdm4Pavement,
    passes: Vec<f64>,
    bus_l_per_km: f64,
    /// [buses, other traffic].
    sensitivities: [Sensitivity; 2],
    cruise: Cruise,
    speed_m_s: f64,
    road_iri: f64,
    co2_per_l: f64,
}

impl Chain<'_> {
    /// Every year of a case with loads `l`.
    fn points(&self, l: &CaseLoads) -> Vec<Point> {
        let s = self.s;
        let km = s.pavement.section_length_km;
        let iri0 = s.pavement.initial_iri_m_km;
        let other_fuel = s.traffic.other_fuel_l_per_km_year * km;
        let per_pass = [l.esal.random, l.esal.repeatable];
        let esal: Vec<[f64; 2]> = self
            .passes
            .iter()
            .map(|&p| per_pass.map(|e| mesal(e, p)))
            .collect();
        let trajectories = [RANDOM, REPEATABLE].map(|d| {
            let ye4: Vec<f64> = esal
                .iter()
                .map(|e| e[d] + s.traffic.other_esal_mesal_per_year)
                .collect();
            iri_trajectory(iri0, &ye4, &self.hdm4)
        });
        let [bus_s, other_s] = self.sensitivities;
        let pick = |s: &Sensitivity, k: usize| [s.lower, s.central, s.upper][k];
        let mut previous_delta = [0.0; 2];
        (0..self.passes.len())
            .map(|y| {
                let iri = [trajectories[RANDOM][y], trajectories[REPEATABLE][y]];
                let delta = iri.map(|v| v - iri0);
                // The year's fuel follows its mean roughness: the average of its start and end.
                let mid = [0, 1].map(|d| 0.5 * (previous_delta[d] + delta[d]));
                previous_delta = delta;
                let bus_fuel = self.passes[y] * km * self.bus_l_per_km;
                let fuel = std::array::from_fn(|d| {
                    std::array::from_fn(|k| {
                        (bus_fuel * pick(&bus_s, k) + other_fuel * pick(&other_s, k)) / 100.0
                            * mid[d]
                    })
                });
                let self_fuel = l.dissipation.as_ref().map(|diss| {
                    let p = scaled_to_iri(diss.total_w(), self.road_iri, iri0 + mid[RANDOM]);
                    let g_km = self.cruise.marginal_fuel_g_per_km(p, self.speed_m_s);
                    self.passes[y] * km * g_km / (s.fuel.density_kg_l * 1e3)
                });
                Point {
                    passes: self.passes[y],
                    esal: esal[y],
                    iri,
                    delta,
                    fuel,
                    traffic_fuel: bus_fuel + other_fuel,
                    self_fuel,
                }
            })
            .collect()
    }

    fn figures(&self, p: &Point) -> Figures {
        let damage_range = |v: [f64; 2]| Range::spanning(v[RANDOM], [v[REPEATABLE]]);
        // The bounds combine each damage assumption with the lowest and highest sensitivity.
        let fuel_range = |f: &dyn Fn(f64) -> f64| {
            Range::spanning(
                f(p.fuel[RANDOM][CENTRAL]),
                p.fuel.iter().flat_map(|d| [f(d[0]), f(d[2])]),
            )
        };
        let co2 = fuel_range(&|l| l * self.co2_per_l);
        Figures {
            bus_passes: p.passes,
            esal_mesal: damage_range(p.esal),
            iri_m_km: damage_range(p.iri),
            delta_iri_m_km: damage_range(p.delta),
            delta_fuel_l: fuel_range(&|l| l),
            // No traffic, no fuel and no change: 0 %.
            delta_fuel_pct: fuel_range(&|l| {
                if p.traffic_fuel > 0.0 {
                    100.0 * l / p.traffic_fuel
                } else {
                    0.0
                }
            }),
            delta_co2_kg: co2,
            delta_co2_t: co2.scaled(1e-3),
            self_effect_fuel_l: p.self_fuel,
            self_effect_co2_kg: p.self_fuel.map(|l| l * self.co2_per_l),
        }
    }

    /// Year rows and the period's figures.
    fn report(&self, points: &[Point]) -> (Vec<Year>, Figures) {
        let years = points
            .iter()
            .enumerate()
            .map(|(y, p)| Year {
                year: y as u32 + 1,
                figures: self.figures(p),
            })
            .collect();
        (years, self.figures(&Point::period(points)))
    }

    fn self_effect(&self, d: &DissipationInput, bus_g_km: f64) -> SelfEffect {
        let iri0 = self.s.pavement.initial_iri_m_km;
        let at_initial = scaled_to_iri(d.total_w(), self.road_iri, iri0);
        let g_km = self
            .cruise
            .marginal_fuel_g_per_km(at_initial, self.speed_m_s);
        SelfEffect {
            elements: d.elements.clone(),
            total_w: d.total_w(),
            energy_kj_per_km: d.energy_j_per_km() / 1e3,
            at_initial_iri_w: at_initial,
            fuel_l_per_100km: l_per_100km(g_km, self.s.fuel.density_kg_l),
            fuel_share_pct: 100.0 * g_km / bus_g_km,
        }
    }
}

/// Statements that hold for every assessment: assumptions and unverified coefficients.
/// The IRI of the road the cases were simulated on, m/km: `road.iri_m_km` if given, else the
/// profile's own (ASTM E1926 quarter car, as `busdyn road info`); the section's initial IRI
/// when no case is simulated (route c then has no simulated power to scale), or with a warning
/// when the profile's IRI cannot be computed (non-uniform spacing, too short).
fn simulated_road_iri(s: &Scenario, road: Option<&Profile>, warnings: &mut Vec<String>) -> f64 {
    let iri0 = s.pavement.initial_iri_m_km;
    match (s.road.iri_m_km, road) {
        (Some(v), _) => v,
        (None, None) => iri0,
        (None, Some(p)) => match crate::road::ProfileIri::of(p, None) {
            Ok(iri) => iri.iri_m_km,
            Err(e) => {
                warnings.push(format!(
                    "{}: the IRI of the simulated road could not be computed ({e}); route (c) takes it equal to the section's initial IRI {iri0} m/km: give road.iri_m_km",
                    s.source()
                ));
                iri0
            }
        },
    }
}

fn notes(s: &Scenario, front_axle: &str, simulated_iri: Option<f64>) -> Vec<String> {
    let f = &s.fuel;
    let mut v = vec![
        format!("ESAL: {front_axle}; exponent {} for HDM-4, 2/4/6 as sensitivity", s.damage.exponent),
        "bounds: central = dynamic loads random in space (Eisenmann) with the central fuel sensitivity; upper/lower span spatially repeatable loads (95th percentile, Cebon; every pass hits the same spots, which Potter et al. 1996 found for about half the vehicles) and the lowest/highest fuel sensitivity".to_string(),
        "roughness: HDM-4 structural and environmental terms only; its cracking, rutting and potholing terms also grow with loading, so the load-driven IRI increase is underestimated".to_string(),
        "unverified coefficients: HDM-4's structural 134·(1+SNPK)^-5 and rolling resistance CR2 = 0.57 + 0.04 Tdsp + 0.04 IRI + 1.34 DEF are as widely reproduced, not checked against HDM-4 Vols. 6 and 7".to_string(),
        "route (a): buses were not a vehicle class in NCHRP Report 720; the heavy-truck results stand in".to_string(),
        "low bound: MIRAVEC's fuel elasticity comes from a secondary source (magnitudes only)".to_string(),
        format!(
            "CO2: fossil, tank-to-wheel, {} kg per kg of fuel at {} kg/L = {:.3} kg per L; no biofuel share, no well-to-wheel",
            f.co2_kg_per_kg,
            f.density_kg_l,
            f.co2_kg_per_kg * f.density_kg_l
        ),
        "self-effect (route c) and road-mediated effect are separate: the self-effect is fuel the buses burn for their own dampers and tyres at the section's IRI, the road-mediated effect falls on all traffic through the IRI the loading adds over the years".to_string(),
    ];
    if let Some(iri) = simulated_iri {
        v.push(format!(
            "simulated loads are held for the whole period; route (c) scales the dissipated power with IRI² (Louhghalam et al. 2015) from the simulated road's IRI {iri:.3} m/km{}",
            if s.road.iri_m_km.is_none() {
                " (road.iri_m_km not given: the IRI of the simulated profile, ASTM E1926)"
            } else {
                " (road.iri_m_km)"
            }
        ));
    }
    v
}
