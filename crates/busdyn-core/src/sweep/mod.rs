//! Parameter sweeps (DESIGN.md §6): a grid over named parameters (scale factors, per cent
//! changes or absolute values, alone or in the paper's groups), speed, road seed and class, run
//! in parallel with rayon on a pool of exactly N threads. Each case yields one row of metrics;
//! time histories live only while their case runs, so memory stays flat as the grid grows, and
//! the rows come back in grid order whatever the thread count.

mod axis;
mod road_source;

use rayon::prelude::*;
use serde::Serialize;

pub use crate::road::RoadSpec;
pub use axis::{Axis, GROUPS, Target, ValueMode, axis_names};
pub use road_source::RoadSource;

use crate::assessment::RunMetrics;
use crate::error::{BusdynError, Result};
use crate::excitation::SampledInput;
use crate::model::{Model, dof};
use crate::params::BusParams;
use crate::road::{Profile, RoadClass};
use crate::run::RunConfig;

/// Most worker threads a sweep starts (each has its own stack; more than the cores only waits).
pub const MAX_THREADS: usize = 1024;

/// What to sweep: a base vehicle, road and run, and the axes of the grid (first axis slowest).
#[derive(Debug, Clone)]
pub struct SweepSpec {
    /// Base parameters that per cent and scale changes refer to.
    pub params: BusParams,
    /// The road, fixed or regenerated per seed/class.
    pub road: RoadSource,
    /// Base run settings (speed is overridden by a speed axis).
    pub run: RunConfig,
    /// Grid axes; the cases are their Cartesian product.
    pub axes: Vec<Axis>,
}

/// The paper's study (Tables 4, 6, 7 and Figs. 9, 12, 13): stiffness (c_fa, c_ra together) and
/// damping (b_fa, b_ra together) at `steps` values from −50 % to +50 % (5 steps: the paper's).
pub fn paper_axes(steps: usize) -> Result<Vec<Axis>> {
    if steps < 2 {
        return Err(BusdynError::invalid(
            "--steps",
            steps,
            "at least 2 (5 gives the paper's -50, -25, 0, +25, +50 %)",
        ));
    }
    let v: Vec<f64> = (0..steps)
        .map(|i| -50.0 + 100.0 * i as f64 / (steps - 1) as f64)
        .collect();
    Ok(vec![
        Axis::percent("stiffness", &v)?,
        Axis::percent("damping", &v)?,
    ])
}

/// One case of a sweep: where it sits in the grid, what it ran and what it gave.
#[derive(Debug, Clone, Serialize)]
pub struct CaseResult {
    /// Position in grid order.
    pub index: usize,
    /// Index along each axis.
    pub coords: Vec<usize>,
    /// The parameters of this case.
    pub params: BusParams,
    /// Speed of this case, km/h.
    pub speed_kmh: f64,
    /// Road seed of this case, if the road is synthetic.
    pub seed: Option<u64>,
    /// Road class of this case, if it came from a class axis or a class road.
    pub class: Option<RoadClass>,
    /// The metrics.
    pub metrics: RunMetrics,
}

/// All cases of a sweep, in grid order.
#[derive(Debug, Clone, Serialize)]
pub struct SweepResult {
    /// The axes, as given.
    pub axes: Vec<Axis>,
    /// One result per case.
    pub cases: Vec<CaseResult>,
}

/// A column of a sweep table: numbers or text.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    /// Numeric values.
    Number(Vec<f64>),
    /// Text values (labels, classes).
    Text(Vec<String>),
}

impl SweepResult {
    /// Every result column in table order: case index, axis values, the varied parameters'
    /// absolute values, then the metrics with unit-bearing names.
    pub fn columns(&self) -> Vec<(String, ColumnData)> {
        let num =
            |f: &dyn Fn(&CaseResult) -> f64| ColumnData::Number(self.cases.iter().map(f).collect());
        let mut cols = vec![("case".to_string(), num(&|c| c.index as f64))];
        for (j, a) in self.axes.iter().enumerate() {
            let col = if a.target == Target::Class {
                ColumnData::Text(
                    self.cases
                        .iter()
                        .map(|c| a.classes[c.coords[j]].to_string())
                        .collect(),
                )
            } else {
                num(&|c| a.values[c.coords[j]])
            };
            cols.push((a.column_name(), col));
        }
        let mut varied: Vec<&'static str> = Vec::new();
        for a in &self.axes {
            if let Target::Params(names) = &a.target {
                for n in names {
                    if !varied.contains(n) {
                        varied.push(n);
                    }
                }
            }
        }
        for n in varied {
            let unit = crate::params::param_info(n).map_or(String::new(), |p| p.unit_tag());
            let name = format!("{n}_{unit}");
            if cols.iter().any(|(c, _)| *c == name) {
                continue; // an absolute axis on this parameter already holds its values
            }
            cols.push((name, num(&|c| c.params.get(n).expect("known"))));
        }
        let m = |f: fn(&RunMetrics) -> f64| {
            ColumnData::Number(self.cases.iter().map(|c| f(&c.metrics)).collect())
        };
        cols.extend([
            ("aw_m_s2".to_string(), m(|r| r.comfort.aw)),
            ("aw_freq_m_s2".to_string(), m(|r| r.comfort.aw_freq)),
            (
                "comfort".to_string(),
                ColumnData::Text(
                    self.cases
                        .iter()
                        .map(|c| c.metrics.comfort.comfort_label.to_string())
                        .collect(),
                ),
            ),
            ("vdv_m_s175".to_string(), m(|r| r.comfort.vdv)),
            ("mtvv_m_s2".to_string(), m(|r| r.comfort.mtvv)),
            (
                "crest_factor_aw".to_string(),
                m(|r| r.comfort.crest_factor.unwrap_or(f64::NAN)),
            ),
            ("dlc_front".to_string(), m(|r| r.front_axle_load.dlc)),
            ("dlc_rear".to_string(), m(|r| r.rear_axle_load.dlc)),
            (
                "cf_front".to_string(),
                m(|r| r.front_axle_load.crest_factor),
            ),
            ("cf_rear".to_string(), m(|r| r.rear_axle_load.crest_factor)),
            (
                "eisenmann_front".to_string(),
                m(|r| r.front_axle_load.eisenmann),
            ),
            (
                "eisenmann_rear".to_string(),
                m(|r| r.rear_axle_load.eisenmann),
            ),
            (
                "damage4_front".to_string(),
                m(|r| r.front_axle_load.power_mean_factor),
            ),
            (
                "damage4_rear".to_string(),
                m(|r| r.rear_axle_load.power_mean_factor),
            ),
            (
                "spatial_damage95".to_string(),
                m(|r| r.spatial_damage_95.unwrap_or(f64::NAN)),
            ),
            (
                "zero_load_fraction_front".to_string(),
                m(|r| r.front_axle_load.zero_load_fraction),
            ),
            (
                "zero_load_fraction_rear".to_string(),
                m(|r| r.rear_axle_load.zero_load_fraction),
            ),
            (
                "seat_contact_min_n".to_string(),
                m(|r| r.seat_contact_min_n),
            ),
            (
                "driver_acc_rms_m_s2".to_string(),
                m(|r| r.driver_acceleration.rms),
            ),
        ]);
        cols
    }

    /// The case at grid coordinates `coords`, if any.
    pub fn at(&self, coords: &[usize]) -> Option<&CaseResult> {
        let dims: Vec<usize> = self.axes.iter().map(Axis::len).collect();
        if coords.len() != dims.len() || coords.iter().zip(&dims).any(|(c, d)| c >= d) {
            return None;
        }
        let idx = coords.iter().zip(&dims).fold(0, |acc, (c, d)| acc * d + c);
        self.cases.get(idx)
    }
}

/// One prepared case: its grid position and what it runs.
struct Case {
    coords: Vec<usize>,
    params: BusParams,
    run: RunConfig,
    road: usize,
    seed: Option<u64>,
    class: Option<RoadClass>,
}

/// Run the sweep on a pool of exactly `threads` workers, calling `progress()` after each case.
pub fn run_sweep(
    spec: &SweepSpec,
    threads: usize,
    progress: Option<&(dyn Fn() + Sync)>,
) -> Result<SweepResult> {
    if !(1..=MAX_THREADS).contains(&threads) {
        return Err(BusdynError::invalid(
            "threads",
            threads,
            format!("1 to {MAX_THREADS}"),
        ));
    }
    if spec.axes.is_empty() {
        return Err(BusdynError::invalid(
            "sweep axes",
            "none",
            "at least one axis",
        ));
    }
    spec.run.validate()?;
    spec.params.validate()?;
    check_distinct(&spec.axes)?;
    let (cases, roads) = prepare(spec)?;
    // More workers than cases would only start idle threads.
    let threads = threads.min(cases.len());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| {
            BusdynError::invalid(
                "threads",
                threads,
                format!("a pool that can be started ({e})"),
            )
        })?;
    // Geometry, speed and road fixed across the grid: sample the wheel inputs once.
    let shared_input = if varies_input(&spec.axes) {
        None
    } else {
        Some(spec.run.sample_input(&roads[0], spec.params.wheelbase())?)
    };
    let results: Vec<Result<CaseResult>> = pool.install(|| {
        cases
            .par_iter()
            .enumerate()
            .map(|(index, case)| {
                let r = evaluate(case, &roads[case.road], shared_input.as_ref())
                    .map_err(|e| describe_case(spec, &case.coords, e));
                if let Some(p) = progress {
                    p();
                }
                r.map(|metrics| CaseResult {
                    index,
                    coords: case.coords.clone(),
                    params: case.params,
                    speed_kmh: case.run.speed_kmh,
                    seed: case.seed,
                    class: case.class,
                    metrics,
                })
            })
            .collect()
    });
    let cases = results.into_iter().collect::<Result<Vec<_>>>()?;
    Ok(SweepResult {
        axes: spec.axes.clone(),
        cases,
    })
}

/// Two axes may not change the same thing: the later one would silently override the earlier.
fn check_distinct(axes: &[Axis]) -> Result<()> {
    let touched = |a: &Axis| -> Vec<&'static str> {
        match &a.target {
            Target::Params(n) => n.clone(),
            Target::Speed => vec!["speed_kmh"],
            Target::Seed => vec!["seed"],
            Target::Class => vec!["class"],
        }
    };
    for (i, a) in axes.iter().enumerate() {
        for b in &axes[..i] {
            if let Some(t) = touched(a).into_iter().find(|t| touched(b).contains(t)) {
                return Err(BusdynError::invalid(
                    "sweep axes",
                    format!("{} and {}", b.name, a.name),
                    format!("axes that change different things (both change {t})"),
                ));
            }
        }
    }
    Ok(())
}

fn varies_input(axes: &[Axis]) -> bool {
    axes.iter().any(|a| match &a.target {
        Target::Params(n) => n.iter().any(|p| *p == "a" || *p == "b"),
        _ => true,
    })
}

/// Metrics of one case: integrate with the case's solver and compute [`RunMetrics`].
fn evaluate(case: &Case, road: &Profile, shared: Option<&SampledInput>) -> Result<RunMetrics> {
    let model = Model::new(&case.params)?;
    let owned;
    let input = match shared {
        Some(i) => i,
        None => {
            owned = case.run.sample_input(road, case.params.wheelbase())?;
            &owned
        }
    };
    let x0 = case.run.initial_state(&model, &input.samples[0])?;
    let n = input.len();
    let mut driver = Vec::with_capacity(n);
    let mut axle = [Vec::with_capacity(n), Vec::with_capacity(n)];
    let mut load = [Vec::with_capacity(n), Vec::with_capacity(n)];
    case.run.solver.integrate(&model, input, &x0, &mut |k, x| {
        let u = input.samples[k];
        let r = input.rate(k);
        let acc = model.accelerations(x, &u, &r);
        let z = model.tyre_loads(x, &u, &r);
        driver.push(acc[dof::DRIVER]);
        axle[0].push(acc[dof::FRONT_AXLE]);
        axle[1].push(acc[dof::REAR_AXLE]);
        load[0].push(z[0]);
        load[1].push(z[1]);
    })?;
    RunMetrics::compute(
        &model,
        &case.run,
        &driver,
        [&axle[0], &axle[1]],
        [&load[0], &load[1]],
    )
}

/// `e` tagged with the axis values of the case at `coords`.
fn describe_case(spec: &SweepSpec, coords: &[usize], e: BusdynError) -> BusdynError {
    let coords: Vec<String> = spec
        .axes
        .iter()
        .zip(coords)
        .map(|(a, &i)| {
            if a.target == Target::Class {
                format!("{} = {}", a.name, a.classes[i])
            } else {
                format!("{} = {}", a.column_name(), a.values[i])
            }
        })
        .collect();
    BusdynError::InCase {
        case: coords.join(", "),
        error: Box::new(e),
    }
}

/// Expand the grid into cases and build the distinct roads they need.
fn prepare(spec: &SweepSpec) -> Result<(Vec<Case>, Vec<Profile>)> {
    let dims: Vec<usize> = spec.axes.iter().map(Axis::len).collect();
    let total: usize = dims
        .iter()
        .try_fold(1usize, |acc, &d| acc.checked_mul(d))
        .filter(|&t| t <= 10_000_000)
        .ok_or_else(|| {
            BusdynError::invalid(
                "sweep grid size",
                dims.iter()
                    .map(|d| d.to_string())
                    .collect::<Vec<_>>()
                    .join(" x "),
                "at most 10^7 cases",
            )
        })?;
    let road_axes = spec
        .axes
        .iter()
        .any(|a| matches!(a.target, Target::Seed | Target::Class));
    if road_axes && matches!(spec.road, RoadSource::Fixed(_)) {
        return Err(BusdynError::invalid(
            "sweep axis seed/class",
            "a fixed road profile",
            "a synthetic road (the default road, or --class/--gd-n0); a measured profile has no seed or class",
        ));
    }
    let mut roads: Vec<Profile> = Vec::new();
    let mut road_keys: Vec<(Option<u64>, Option<RoadClass>)> = Vec::new();
    let mut cases = Vec::with_capacity(total);
    for index in 0..total {
        let mut rem = index;
        let mut coords = vec![0; dims.len()];
        for j in (0..dims.len()).rev() {
            coords[j] = rem % dims[j];
            rem /= dims[j];
        }
        let mut params = spec.params;
        let mut run = spec.run;
        let (mut seed, mut class) = (None, None);
        for (a, &i) in spec.axes.iter().zip(&coords) {
            match a.target {
                Target::Params(_) => a.apply_params(i, &spec.params, &mut params)?,
                Target::Speed => run.speed_kmh = a.values[i],
                Target::Seed => seed = Some(a.values[i] as u64),
                Target::Class => class = Some(a.classes[i]),
            }
        }
        params
            .validate()
            .map_err(|e| describe_case(spec, &coords, e))?;
        let key = (seed, class);
        let road = match road_keys.iter().position(|k| *k == key) {
            Some(r) => r,
            None => {
                roads.push(spec.road.build(seed, class)?);
                road_keys.push(key);
                roads.len() - 1
            }
        };
        let (seed, class) = match &spec.road {
            RoadSource::Synthetic(s) => (Some(seed.unwrap_or(s.iso.seed)), class.or(s.class)),
            RoadSource::Fixed(_) => (None, None),
        };
        cases.push(Case {
            coords,
            params,
            run,
            road,
            seed,
            class,
        });
    }
    Ok((cases, roads))
}
