//! The metrics of a run of any vehicle from parts (docs/vehicles.md, "Metrics of a vehicle
//! from parts"): road load per tyre and per axle group (with the group's load-sharing
//! coefficients), the driver's ISO 2631-1 comfort from the body named `driver`, and the
//! weighted r.m.s. acceleration at every sensor — each computed as [`crate::run_metrics`]
//! computes the IK-301's.

use serde::Serialize;

use crate::error::{BusdynError, Result};
use crate::metrics::comfort::ComfortMetrics;
use crate::metrics::road_load::{AxleLoadMetrics, spatial_damage_95};
use crate::metrics::stats::{SignalStats, percentile};
use crate::metrics::weighting::Weighting;
use crate::run::PartsSimulation;
use crate::run_metrics::DAMAGE_EXPONENT;

/// Largest spacing of adjacent tyres that puts them in one axle group, m. Directive
/// 96/53/EC (Annex I, 3.4–3.5) rates tandem axles by their spacing d in classes from d < 1.0 m
/// to d ≥ 1.8 m; 2.0 m takes in its widest class with a margin and keeps apart axles that
/// carry their loads on their own (a coach's front and drive axles are some 6–7 m apart).
pub const AXLE_GROUP_SPACING_M: f64 = 2.0;

/// The body whose acceleration the comfort figures are of.
pub const DRIVER_BODY: &str = "driver";

/// Road-load figures of one tyre link.
#[derive(Debug, Clone, Serialize)]
pub struct TyreFigures {
    /// The tyre link's name.
    pub tyre: String,
    /// Its position, m forward of the reference point.
    pub x_m: f64,
    /// DLC, crest factor, Eisenmann factor and the power-mean damage factor of its load.
    pub load: AxleLoadMetrics,
}

/// Road-load figures of an axle group: adjacent tyres no further apart than
/// [`AXLE_GROUP_SPACING_M`] (a single tyre is a group of one).
#[derive(Debug, Clone, Serialize)]
pub struct AxleGroupFigures {
    /// The group's tyre links, front to rear.
    pub tyres: Vec<String>,
    /// Figures of the group's summed load against its summed static load.
    pub load: AxleLoadMetrics,
    /// Load-sharing coefficient of each tyre of a group of two or more, in `tyres` order:
    /// `LSC_i = n · mean(F_i) / Σ_j mean(F_j)` over the run (1 for equal shares); empty for a
    /// group of one.
    pub load_sharing: Vec<f64>,
}

/// The ISO 2631-1 weighted r.m.s. accelerations at one sensor (seated person, comfort:
/// multiplying factors 1).
#[derive(Debug, Clone, Serialize)]
pub struct SensorComfort {
    /// The sensor's name.
    pub sensor: String,
    /// Wk-weighted r.m.s. vertical acceleration, m/s².
    pub aw_z_m_s2: f64,
    /// Wd-weighted r.m.s. fore-aft acceleration (from pitch), m/s².
    pub aw_x_m_s2: f64,
}

/// Everything busdyn reports about one run of a vehicle from parts.
#[derive(Debug, Clone, Serialize)]
pub struct PartsMetrics {
    /// ISO 2631-1 comfort of the driver's vertical acceleration (Wk); `None` when the run
    /// cannot give them (too short or too coarse; `skipped` says why).
    pub comfort: Option<ComfortMetrics>,
    /// Metrics that could not be computed, each with the reason.
    pub skipped: Vec<String>,
    /// Statistics of every body's vertical acceleration, m/s², in body order (name, figures).
    pub body_acceleration: Vec<(String, SignalStats)>,
    /// Road load of every tyre, in tyre order.
    pub tyres: Vec<TyreFigures>,
    /// Road load of every axle group, front to rear.
    pub groups: Vec<AxleGroupFigures>,
    /// 95th-percentile aggregate-force (spatial) damage factor of all tyres; `None` when the
    /// run ends before the rear-most tyre reaches where the front-most was.
    pub spatial_damage_95: Option<f64>,
    /// Weighted accelerations at every sensor, in sensor order.
    pub sensors: Vec<SensorComfort>,
}

impl PartsMetrics {
    /// The metrics of `sim`. Errors when the vehicle has no body named [`DRIVER_BODY`] (the
    /// comfort figures are the driver's and are never taken from another body silently), or
    /// for histories that are not finite.
    pub fn of_simulation(sim: &PartsSimulation) -> Result<Self> {
        let driver = sim.body_acceleration(DRIVER_BODY).ok_or_else(|| {
            BusdynError::invalid(
                format!("bodies of the vehicle \"{}\"", sim.parts.name()),
                "no body named \"driver\"",
                "a body named \"driver\", whose acceleration the comfort figures are of",
            )
        })?;
        let fs = 1.0 / sim.run.dt_s;
        let mut skipped = Vec::new();
        let comfort = match ComfortMetrics::compute(driver, fs, Weighting::Wk) {
            Ok(c) => Some(c),
            Err(e @ BusdynError::Signal { .. }) => {
                skipped.push(format!("ISO 2631-1 comfort metrics of the driver ({e})"));
                None
            }
            Err(e) => return Err(e),
        };
        let body_acceleration = sim
            .parts
            .bodies()
            .iter()
            .map(|b| {
                let a = sim.body_acceleration(&b.name).expect("every body bounces");
                Ok((b.name.clone(), SignalStats::of(a)?))
            })
            .collect::<Result<_>>()?;
        let tyres = tyre_figures(sim)?;
        let groups = axle_groups(sim, AXLE_GROUP_SPACING_M)?;
        let sensors = sensor_comfort(sim, &mut skipped)?;
        Ok(Self {
            comfort,
            skipped,
            body_acceleration,
            tyres,
            groups,
            spatial_damage_95: spatial_damage(sim),
            sensors,
        })
    }
}

fn tyre_figures(sim: &PartsSimulation) -> Result<Vec<TyreFigures>> {
    let st = &sim.assembly.static_state.tyre_loads_n;
    sim.assembly
        .tyres
        .iter()
        .enumerate()
        .map(|(i, t)| {
            Ok(TyreFigures {
                tyre: sim.parts.links()[t.link].name.clone(),
                x_m: t.x_m,
                load: AxleLoadMetrics::compute(sim.tyre_load(i), st[i], DAMAGE_EXPONENT)?,
            })
        })
        .collect()
}

/// The tyres (indices in [`crate::parts::Assembly::tyres`]) grouped front to rear: a tyre
/// joins the group ahead when it is at most `spacing_m` behind that group's last tyre.
pub fn group_tyres(tyre_x_m: &[f64], spacing_m: f64) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..tyre_x_m.len()).collect();
    order.sort_by(|&a, &b| tyre_x_m[b].total_cmp(&tyre_x_m[a]));
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for i in order {
        match groups.last_mut() {
            Some(g) if tyre_x_m[*g.last().expect("non-empty")] - tyre_x_m[i] <= spacing_m => {
                g.push(i)
            }
            _ => groups.push(vec![i]),
        }
    }
    groups
}

fn axle_groups(sim: &PartsSimulation, spacing_m: f64) -> Result<Vec<AxleGroupFigures>> {
    let asm = &sim.assembly;
    let x: Vec<f64> = asm.tyres.iter().map(|t| t.x_m).collect();
    let st = &asm.static_state.tyre_loads_n;
    group_tyres(&x, spacing_m)
        .into_iter()
        .map(|g| {
            let n = sim.response.t_s.len();
            let mut sum = vec![0.0; n];
            for &i in &g {
                for (s, f) in sum.iter_mut().zip(sim.tyre_load(i)) {
                    *s += f;
                }
            }
            let static_n: f64 = g.iter().map(|&i| st[i]).sum();
            let means: Vec<f64> = g
                .iter()
                .map(|&i| sim.tyre_load(i).iter().sum::<f64>() / n as f64)
                .collect();
            let total: f64 = means.iter().sum();
            let load_sharing = match g.len() {
                1 => Vec::new(),
                k => means.iter().map(|m| k as f64 * m / total).collect(),
            };
            Ok(AxleGroupFigures {
                tyres: g
                    .iter()
                    .map(|&i| sim.parts.links()[asm.tyres[i].link].name.clone())
                    .collect(),
                load: AxleLoadMetrics::compute(&sum, static_n, DAMAGE_EXPONENT)?,
                load_sharing,
            })
        })
        .collect()
}

fn sensor_comfort(sim: &PartsSimulation, skipped: &mut Vec<String>) -> Result<Vec<SensorComfort>> {
    let fs = 1.0 / sim.run.dt_s;
    let mut out = Vec::new();
    for (i, s) in sim.parts.sensors().iter().enumerate() {
        let r = &sim.response;
        let z = ComfortMetrics::compute(&r.sensor_z_m_s2[i], fs, Weighting::Wk);
        let x = ComfortMetrics::compute(&r.sensor_x_m_s2[i], fs, Weighting::Wd);
        match (z, x) {
            (Ok(z), Ok(x)) => out.push(SensorComfort {
                sensor: s.name.clone(),
                aw_z_m_s2: z.aw,
                aw_x_m_s2: x.aw,
            }),
            (Err(e @ BusdynError::Signal { .. }), _) | (_, Err(e @ BusdynError::Signal { .. })) => {
                skipped.push(format!("weighted accelerations at sensor {} ({e})", s.name))
            }
            (Err(e), _) | (_, Err(e)) => return Err(e),
        }
    }
    Ok(out)
}

/// The spatial damage factor of all tyres: today's two-axle figure for two tyres, the
/// N-tyre aggregate ([`spatial_damage_95_tyres`]) otherwise.
fn spatial_damage(sim: &PartsSimulation) -> Option<f64> {
    let asm = &sim.assembly;
    let st = &asm.static_state.tyre_loads_n;
    let v = sim.run.speed_m_s();
    let front = asm.tyres.iter().map(|t| t.lead_m).fold(0.0, f64::max);
    let delays: Vec<f64> = asm.tyres.iter().map(|t| (front - t.lead_m) / v).collect();
    let loads: Vec<&[f64]> = (0..asm.tyres.len()).map(|i| sim.tyre_load(i)).collect();
    let n = DAMAGE_EXPONENT;
    if asm.tyres.len() == 2 {
        let (f, r) = if delays[0] <= delays[1] {
            (0, 1)
        } else {
            (1, 0)
        };
        let delay = asm.tyres[f].lead_m - asm.tyres[r].lead_m;
        return spatial_damage_95(loads[f], st[f], loads[r], st[r], sim.run.dt_s, delay / v, n)
            .ok();
    }
    spatial_damage_95_tyres(&loads, st, &delays, sim.run.dt_s, n).ok()
}

/// The 95th percentile over road locations of Cebon's aggregate force
/// `A(x) = Σ_i P_i(x)^n / Σ_i P_i,st^n` of any number of tyres (docs/metrics.md, "Road load
/// per axle"): location x_k is where a tyre with zero delay is at t_k = k·dt; tyre i reaches
/// it `delays_s[i]` later (its history there linearly interpolated). Only locations every tyre
/// reaches inside its record count; negative loads count as zero. For two tyres it is
/// [`spatial_damage_95`]'s figure.
pub fn spatial_damage_95_tyres(
    loads_n: &[&[f64]],
    static_n: &[f64],
    delays_s: &[f64],
    dt_s: f64,
    n: f64,
) -> Result<f64> {
    let what = "spatial damage factor";
    let len = loads_n.first().map_or(0, |l| l.len());
    if loads_n.is_empty()
        || loads_n.iter().any(|l| l.len() != len)
        || static_n.len() != loads_n.len()
        || delays_s.len() != loads_n.len()
        || len == 0
    {
        return Err(BusdynError::invalid(
            "tyre load histories",
            format!("{} histories", loads_n.len()),
            "one non-empty history, static load and delay per tyre, on one time grid",
        ));
    }
    if !(dt_s > 0.0 && n > 0.0) || static_n.iter().any(|s| s.is_nan() || *s <= 0.0) {
        return Err(BusdynError::invalid(
            "spatial damage inputs",
            format!("dt {dt_s} s, exponent {n}"),
            "a positive step, exponent and static loads",
        ));
    }
    let pow = |z: f64| z.max(0.0).powf(n);
    let last = (len - 1) as f64;
    let longest = delays_s.iter().fold(0.0, |a: f64, &d| a.max(d / dt_s));
    let covered = ((last - longest) * (1.0 + 1e-12) + 1e-9).floor();
    if covered < 0.0 {
        return Err(BusdynError::signal(
            what,
            format!(
                "the records ({len} samples) end before the rear-most tyre reaches the front-most tyre's first location"
            ),
        ));
    }
    let norm: f64 = static_n.iter().map(|&s| pow(s)).sum();
    let aggregate: Vec<f64> = (0..=covered as usize)
        .map(|k| {
            let mut a = 0.0;
            for (l, d) in loads_n.iter().zip(delays_s) {
                let shift = d / dt_s;
                let (whole, frac) = (shift.floor() as usize, shift - shift.floor());
                let j = (k + whole).min(len - 1);
                let p = if frac > 0.0 && j < len - 1 {
                    l[j] + frac * (l[j + 1] - l[j])
                } else {
                    l[j]
                };
                a += pow(p);
            }
            a / norm
        })
        .collect();
    percentile(&aggregate, 95.0)
}
