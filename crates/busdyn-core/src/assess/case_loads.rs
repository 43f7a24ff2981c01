//! Step 1 input per case: the axle loads of a suspension case, simulated through the engine or
//! given as DLCs, turned into damage factors, ESAL per pass and (for a simulated case) the
//! dissipated power of route (c).

use super::damage::{
    AxleDamage, AxleFactors, REPEATABLE_PERCENTILE, SENSITIVITY_EXPONENTS, axle_damage_from_dlc,
    axle_damage_from_history,
};
use super::dissipation::{DissipationInput, dissipation_from_simulation};
use super::esal::{esal_per_pass, load_equivalency, repeatable_esal_from_histories};
use super::report::{EsalPerPass, RelativeDamage};
use super::scenario::{GivenLoads, Scenario};
use super::scenario_checks::TYPICAL_DLC_MAX;
use crate::error::{BusdynError, Result};
use crate::metrics::road_load::spatial_damage_percentile;
use crate::model::static_loads;
use crate::params::BusParams;
use crate::road::Profile;
use crate::run::{InitialState, RunConfig, simulate};
use crate::run_metrics::RunMetrics;
use crate::vehicle::Vehicle;

/// What the chain needs of one case's loads.
pub(super) struct CaseLoads {
    /// Load statistics and damage factors [front, rear].
    pub(super) axles: [AxleDamage; 2],
    /// Aggregate 95th-percentile factors per sensitivity exponent (simulated cases).
    pub(super) spatial_factors: Option<Vec<f64>>,
    /// ESAL per pass at the scenario's exponent.
    pub(super) esal: EsalPerPass,
    /// Dynamic over static ESAL per sensitivity exponent.
    pub(super) relative_damage: Vec<RelativeDamage>,
    /// The driver's weighted r.m.s. acceleration, m/s² (simulated cases).
    pub(super) aw_m_s2: Option<f64>,
    /// Mean dissipated power per element (simulated cases).
    pub(super) dissipation: Option<DissipationInput>,
}

/// Loads of a case with given DLCs (Gaussian).
pub(super) fn given_loads(
    l: &GivenLoads,
    p: &BusParams,
    standards: [f64; 2],
    n: u32,
) -> Result<CaseLoads> {
    let model_static = static_loads(p);
    let st = [
        l.static_front_kn.map_or(model_static[0], |k| k * 1e3),
        l.static_rear_kn.map_or(model_static[1], |k| k * 1e3),
    ];
    let axles = [
        axle_damage_from_dlc(st[0], l.dlc_front)?,
        axle_damage_from_dlc(st[1], l.dlc_rear)?,
    ];
    let per_pass = |k: u32, f: fn(&AxleFactors) -> f64| {
        let eq = [0, 1].map(|j| load_equivalency(st[j], standards[j], k));
        let factor = [0, 1].map(|j| f(axles[j].for_exponent(k).expect("evaluated exponent")));
        (esal_per_pass(eq, [1.0, 1.0]), esal_per_pass(eq, factor))
    };
    let (static_esal, random) = per_pass(n, |f| f.mean);
    let (_, repeatable) = per_pass(n, |f| f.repeatable);
    let relative_damage = SENSITIVITY_EXPONENTS
        .iter()
        .map(|&k| {
            let (st_k, random_k) = per_pass(k, |f| f.mean);
            let (_, rep_k) = per_pass(k, |f| f.repeatable);
            RelativeDamage {
                exponent: k,
                random: random_k / st_k,
                repeatable: rep_k / st_k,
            }
        })
        .collect();
    Ok(CaseLoads {
        axles,
        spatial_factors: None,
        esal: EsalPerPass {
            static_loads: static_esal,
            random,
            repeatable,
        },
        relative_damage,
        aw_m_s2: None,
        dissipation: None,
    })
}

/// The longest run on `road` for wheelbase `l_m` at `speed_m_s`, a whole number of steps `dt_s`.
fn longest_run_s(road: &Profile, l_m: f64, speed_m_s: f64, dt_s: f64) -> Result<f64> {
    let steps = ((road.length() - l_m) / (speed_m_s * dt_s) * (1.0 - 1e-12)).floor();
    if steps < 2.0 {
        return Err(BusdynError::invalid(
            "road profile length (m)",
            road.length(),
            format!(
                "a profile longer than the wheelbase {l_m} m plus two steps of {} m",
                speed_m_s * dt_s
            ),
        ));
    }
    Ok(steps * dt_s)
}

/// Loads of a simulated case: one run through the engine.
pub(super) fn simulated_loads(
    s: &Scenario,
    p: &BusParams,
    road: &Profile,
    standards: [f64; 2],
    n: u32,
    warnings: &mut Vec<String>,
    name: &str,
) -> Result<CaseLoads> {
    let r = &s.road;
    let speed_m_s = r.speed_kmh / 3.6;
    let l = p.wheelbase();
    let duration_s = match r.duration_s {
        Some(d) => d,
        None => longest_run_s(road, l, speed_m_s, r.dt_s)?,
    };
    let run = RunConfig {
        speed_kmh: r.speed_kmh,
        duration_s,
        dt_s: r.dt_s,
        initial: InitialState::Equilibrium,
        ..RunConfig::default()
    };
    let sim = simulate(&Vehicle::linear(*p), road, &run)?;
    let st = sim.model.static_loads;
    let z = &sim.response.tyre_load_n;
    let axles = [
        axle_damage_from_history(&z[0], st[0])?,
        axle_damage_from_history(&z[1], st[1])?,
    ];
    let delay = l / speed_m_s;
    let spatial_factors = SENSITIVITY_EXPONENTS
        .iter()
        .map(|&k| {
            spatial_damage_percentile(
                &z[0],
                st[0],
                &z[1],
                st[1],
                run.dt_s,
                delay,
                f64::from(k),
                REPEATABLE_PERCENTILE,
            )
        })
        .collect::<Result<Vec<_>>>()?;
    let per_pass = |k: u32| -> Result<(f64, f64, f64)> {
        let eq = [0, 1].map(|j| load_equivalency(st[j], standards[j], k));
        let mean = [0, 1].map(|j| axles[j].for_exponent(k).expect("evaluated exponent").mean);
        let repeatable =
            repeatable_esal_from_histories([&z[0], &z[1]], standards, run.dt_s, delay, k)?;
        Ok((
            esal_per_pass(eq, [1.0, 1.0]),
            esal_per_pass(eq, mean),
            repeatable,
        ))
    };
    let (static_loads, random, repeatable) = per_pass(n)?;
    let relative_damage = SENSITIVITY_EXPONENTS
        .iter()
        .map(|&k| {
            let (st_k, random_k, rep_k) = per_pass(k)?;
            Ok(RelativeDamage {
                exponent: k,
                random: random_k / st_k,
                repeatable: rep_k / st_k,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    for (axle, a) in ["front", "rear"].iter().zip(&axles) {
        if a.zero_load_fraction > 0.0 {
            warnings.push(format!(
                "case \"{name}\": the {axle} tyre load reaches zero in {:.2} % of the run: the wheel leaves the road, the linear model and its damage factors no longer hold",
                100.0 * a.zero_load_fraction
            ));
        }
        if a.dlc > TYPICAL_DLC_MAX {
            warnings.push(format!(
                "case \"{name}\": {axle} DLC {:.3} is above the DLC of heavy vehicles in service (0.05-{TYPICAL_DLC_MAX})",
                a.dlc
            ));
        }
    }
    let metrics = RunMetrics::of_response(&sim.model, &sim.run, &sim.response)?;
    Ok(CaseLoads {
        axles,
        spatial_factors: Some(spatial_factors),
        esal: EsalPerPass {
            static_loads,
            random,
            repeatable,
        },
        relative_damage,
        aw_m_s2: metrics.comfort.as_ref().map(|c| c.aw),
        dissipation: Some(dissipation_from_simulation(&sim)?),
    })
}
