//! Parameter sweeps (see docs/sweeps.md): a grid over named parameters (scale factors, per cent
//! changes or absolute values, alone or in the paper's groups), speed, road seed and class, run
//! in parallel with rayon on a pool of exactly N threads. Each case yields one row of metrics;
//! time histories live only while their case runs, the rows come back in grid order whatever
//! the thread count, and [`Sweep::chunked`] hands them over a chunk at a time so that a
//! sweep's memory stays bounded as the grid grows. [`Sweep`] is the one way in for a grid of
//! time-domain runs, for linear and nonlinear vehicles alike.

mod axis;
mod design_points;
mod digest;
mod grid_columns;
mod metric_table;
mod paper_grid;
mod replicates;
mod spectral;
mod streaming;

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::Serialize;

pub use crate::io::ColumnData;
pub use crate::road::{RoadSource, RoadSpec};
pub use axis::{Axis, AxisValues, GROUPS, Target, ValueMode, axis_names};
pub use digest::{ROWS_SHOWN, SweepDigest};
pub use metric_table::{METRICS, SweptMetric, heat_maps, metric};
pub use paper_grid::{PaperGrid, PaperSlice, nominal_index, paper_axes_of};
pub use replicates::{
    MAX_REPLICATES, MetricSummary, ReplicatePoint, ReplicateResult, replicate_seed, student_t_975,
};
pub use spectral::{
    SPECTRAL_METRICS, SpectralCase, SpectralMetric, SpectralSweepResult, SweepMethod,
    run_spectral_sweep, run_spectral_sweep_on, spectral_road,
};

use crate::energy::EnergyMeter;
use crate::error::{BusdynError, Result};
use crate::excitation::SampledInput;
use crate::model::{Model, dof};
use crate::nonlinear::{EventCounter, Nonlinear, NonlinearEvents, NonlinearModel, link};
use crate::params::BusParams;
use crate::road::{Profile, RoadClass};
use crate::run::RunConfig;
use crate::run_metrics::{RunExtras, RunMetrics};
use crate::vehicle::Vehicle;

pub use crate::defaults::MAX_THREADS;

/// The number of worker threads for a request: all cores when `None`, else 1 to
/// [`MAX_THREADS`]. Takes a wide integer so callers need not narrow a user's number first.
pub fn resolve_threads(requested: Option<i128>) -> Result<usize> {
    match requested {
        None => Ok(crate::defaults::threads().min(MAX_THREADS)),
        Some(n) if (1..=MAX_THREADS as i128).contains(&n) => Ok(n as usize),
        Some(n) => Err(BusdynError::invalid(
            "threads",
            n,
            format!("a whole number from 1 to {MAX_THREADS}"),
        )),
    }
}

/// What to sweep: a base vehicle, road and run, and the axes of the grid (first axis slowest).
#[derive(Debug, Clone)]
pub struct SweepSpec {
    /// The base vehicle: the parameters that per cent and scale changes refer to, and the
    /// nonlinear settings that nonlinear axes change (the default: the linear model). Cases
    /// whose settings are neutral run the linear model; the others run the nonlinear model
    /// with the spec's solver (`auto`: dopri5).
    pub vehicle: Vehicle,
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
    if !(2..=MAX_PAPER_STEPS).contains(&steps) {
        return Err(BusdynError::invalid(
            "steps",
            steps,
            format!(
                "2 to {MAX_PAPER_STEPS} per axis (5 gives the paper's -50, -25, 0, +25, +50 %); \
                 for finer studies of one axis use an axis of its own"
            ),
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

/// The axes of a sweep given as `NAME=VALUES` texts (`Axis::parse`), or the paper's study at
/// `steps` points per axis when there are none: the rule of `--vary`/`--steps` for every
/// command that sweeps.
pub fn axes_or_paper(vary: &[String], steps: usize) -> Result<Vec<Axis>> {
    if vary.is_empty() {
        paper_axes(steps)
    } else {
        vary.iter().map(|s| Axis::parse(s)).collect()
    }
}

/// Memory one case of a sweep holds until the sweep returns, bytes (its parameters, metrics
/// and grid position, with room for the allocator).
const BYTES_PER_CASE: f64 = (2 * std::mem::size_of::<CaseResult>() + 64) as f64;

/// Most points per axis of the paper's study (1000 × 1000 = 10^6 cases).
pub const MAX_PAPER_STEPS: usize = 1000;

/// One case of a sweep: where it sits in the grid, what it ran and what it gave.
#[derive(Debug, Clone, Serialize)]
pub struct CaseResult {
    /// Position in grid order.
    pub index: usize,
    /// Index along each axis.
    pub coords: Vec<usize>,
    /// The parameters of this case.
    pub params: BusParams,
    /// The nonlinear settings of this case (`None`: the linear model).
    pub nonlinear: Option<Nonlinear>,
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
    /// One result per case, in grid order (all of the grid, a contiguous chunk of it, or the
    /// cases a caller kept from a chunked sweep).
    pub cases: Vec<CaseResult>,
    /// Some case of the whole grid runs the nonlinear model, so the table has the event
    /// columns (decided for the grid, so every chunk of it has the same columns).
    pub events: bool,
}

impl CaseResult {
    /// The vehicle this case ran: its parameters with its nonlinear settings (linear if none).
    pub fn vehicle(&self) -> Vehicle {
        Vehicle {
            params: self.params,
            nonlinear: self.nonlinear.clone().unwrap_or_default(),
        }
    }
}

impl SweepResult {
    /// Every result column in table order: case index, axis values, the varied parameters'
    /// absolute values, then the metrics with unit-bearing names.
    pub fn columns(&self) -> Vec<(String, ColumnData)> {
        let num =
            |f: &dyn Fn(&CaseResult) -> f64| ColumnData::Number(self.cases.iter().map(f).collect());
        let mut cols = grid_columns::grid_columns(&self.axes, &self.cases);
        for (k, metric) in METRICS.iter().enumerate() {
            cols.push((
                metric.column.to_string(),
                ColumnData::Number(
                    self.cases
                        .iter()
                        .map(|c| (metric.get)(&c.metrics))
                        .collect(),
                ),
            ));
            if k == 1 {
                // The comfort label stands beside the a_w it names.
                cols.push((
                    "comfort".to_string(),
                    ColumnData::Text(
                        self.cases
                            .iter()
                            .map(|c| {
                                c.metrics
                                    .comfort
                                    .as_ref()
                                    .map_or("n/a".to_string(), |m| m.comfort_label.to_string())
                            })
                            .collect(),
                    ),
                ));
            }
        }
        // Event columns only when a case runs the nonlinear model: linear tables stay as they were.
        if self.events {
            for (name, get) in EVENT_COLUMNS {
                cols.push((
                    name.to_string(),
                    num(&|c| c.metrics.events.as_ref().map_or(0.0, get)),
                ));
            }
        }
        cols
    }

    /// The case at grid coordinates `coords`, if this result holds it.
    pub fn at(&self, coords: &[usize]) -> Option<&CaseResult> {
        let idx = grid_index(&self.axes, coords)?;
        // By grid index: a chunk (Sweep::cases) or the kept cases of a chunked sweep hold
        // only some of the grid.
        let k = self.cases.binary_search_by_key(&idx, |c| c.index).ok()?;
        self.cases.get(k)
    }
}

/// How an event column reads its value from a case's events.
pub type EventReader = fn(&NonlinearEvents) -> f64;

/// The event columns of a sweep with nonlinear cases, and how to read them (counts as numbers;
/// a linear case among them has none: 0).
pub const EVENT_COLUMNS: &[(&str, EventReader)] = &[
    ("airborne_fraction_front", |e| e.tyre_airborne_fraction[0]),
    ("airborne_fraction_rear", |e| e.tyre_airborne_fraction[1]),
    ("lift_offs_front", |e| e.tyre_lift_offs[0] as f64),
    ("lift_offs_rear", |e| e.tyre_lift_offs[1] as f64),
    ("seat_separated_fraction", |e| e.seat_separated_fraction),
    ("seat_separations", |e| e.seat_separations as f64),
    ("bump_stop_impacts_front", |e| e.bump_stop_impacts[0] as f64),
    ("bump_stop_impacts_rear", |e| e.bump_stop_impacts[1] as f64),
    ("bump_stop_impacts_seat", |e| e.bump_stop_impacts[2] as f64),
    ("rebound_stop_impacts_front", |e| {
        e.rebound_stop_impacts[0] as f64
    }),
    ("rebound_stop_impacts_rear", |e| {
        e.rebound_stop_impacts[1] as f64
    }),
    ("rebound_stop_impacts_seat", |e| {
        e.rebound_stop_impacts[2] as f64
    }),
];

/// The event columns a printed sweep table shows (the CSV has all of [`EVENT_COLUMNS`]).
pub const EVENT_COLUMNS_SHOWN: &[&str] = &[
    "airborne_fraction_front",
    "airborne_fraction_rear",
    "seat_separated_fraction",
    "bump_stop_impacts_front",
    "bump_stop_impacts_rear",
];

/// One prepared case: its grid position and what it runs.
struct Case {
    coords: Vec<usize>,
    params: BusParams,
    /// The nonlinear model of this case, `None` when its settings are neutral (linear model).
    nonlinear: Option<NonlinearModel>,
    run: RunConfig,
    road: usize,
    seed: Option<u64>,
    class: Option<RoadClass>,
}

/// What a caller can do to a running sweep: be told of each finished case, and stop it.
#[derive(Default, Clone, Copy)]
pub struct SweepControl<'a> {
    /// Called after each case (from worker threads).
    pub progress: Option<&'a (dyn Fn() + Sync)>,
    /// When set (e.g. by a Ctrl-C handler), the cases not yet started are skipped and the sweep
    /// returns [`BusdynError::Interrupted`].
    pub cancel: Option<&'a AtomicBool>,
}

/// A sweep of a [`SweepSpec`] ready to run: the one way in for a grid of time-domain runs.
/// Set the worker count ([`Sweep::threads`], default all cores), what the caller can do to
/// the running sweep ([`Sweep::control`]) and the cases to run ([`Sweep::cases`], default the
/// whole grid), then take the rows whole ([`Sweep::run`]), a chunk at a time
/// ([`Sweep::chunked`]), as one table ([`Sweep::table`]) or over road realisations
/// ([`Sweep::replicates`]). The rows are the same on any number of threads.
///
/// A 2 × 2 grid of the paper's stiffness and damping changes (first axis slowest):
///
/// ```
/// use busdyn_core::sweep::{Axis, RoadSource, Sweep, SweepSpec};
/// use busdyn_core::{BusParams, RunConfig};
///
/// let spec = SweepSpec {
///     vehicle: BusParams::ik301().into(),
///     road: RoadSource::default_road(),
///     run: RunConfig::default(),
///     axes: vec![Axis::parse("stiffness=-50,50")?, Axis::parse("damping=-50,50")?],
/// };
/// let result = Sweep::new(&spec).threads(2).run()?;
/// assert_eq!(result.cases.len(), 4);
/// let aw = |i: usize, j: usize| result.at(&[i, j]).unwrap().metrics.comfort.as_ref().unwrap().aw;
/// assert!(aw(1, 0) > aw(0, 0), "stiffer springs, rougher ride");
/// assert_eq!(result.at(&[1, 0]).unwrap().params.c_ra, 1_200_000.0);
/// assert_eq!(Sweep::new(&spec).threads(1).run()?.columns(), result.columns());
/// # Ok::<(), busdyn_core::BusdynError>(())
/// ```
#[derive(Clone)]
pub struct Sweep<'a> {
    spec: &'a SweepSpec,
    threads: usize,
    control: SweepControl<'a>,
    cases: Option<std::ops::Range<usize>>,
}

impl<'a> Sweep<'a> {
    /// The whole grid of `spec` on all cores (at most [`MAX_THREADS`]), with no progress
    /// reports and no stop request.
    pub fn new(spec: &'a SweepSpec) -> Self {
        Self {
            spec,
            threads: crate::defaults::threads().min(MAX_THREADS),
            control: SweepControl::default(),
            cases: None,
        }
    }

    /// Run on a pool of exactly `threads` workers (1 to [`MAX_THREADS`]; no more than there
    /// are cases are started).
    pub fn threads(mut self, threads: usize) -> Self {
        self.threads = threads;
        self
    }

    /// Report each finished case to, and take stop requests from, `control`.
    pub fn control(mut self, control: SweepControl<'a>) -> Self {
        self.control = control;
        self
    }

    /// Run only the cases `cases` of the grid (grid order; for [`Sweep::replicates`], the grid
    /// points): the rows are exactly those of the whole sweep (same `index` and values), so
    /// chunks run on different machines and concatenated in order equal the whole sweep.
    pub fn cases(mut self, cases: std::ops::Range<usize>) -> Self {
        self.cases = Some(cases);
        self
    }

    /// Run the cases and return their rows in grid order.
    pub fn run(&self) -> Result<SweepResult> {
        let spec = self.spec;
        let plan = Plan::new(spec, self.threads, self.cases.clone())?;
        let events = grid_has_nonlinear_cases(spec);
        plan.run(spec, self.control, events, (0, plan.cases.len()))
    }

    /// Run the cases in consecutive chunks of `chunk_cases` cases, each handed to `sink` as soon
    /// as it is done and dropped before the next starts: the memory a sweep holds is one
    /// chunk's rows whatever the grid's size. The chunks, concatenated, are the sweep's rows
    /// (same `index`, values and columns); an error in `sink` or in a case stops the sweep there.
    pub fn chunked(
        &self,
        chunk_cases: usize,
        sink: &mut dyn FnMut(SweepResult) -> Result<()>,
    ) -> Result<()> {
        let spec = self.spec;
        if chunk_cases == 0 {
            return Err(BusdynError::invalid(
                "sweep chunk size",
                chunk_cases,
                "at least 1 case per chunk",
            ));
        }
        let range = case_range(
            self.cases.clone(),
            grid_size(&spec.axes),
            "sweep cases",
            "case indices",
        )?;
        let events = grid_has_nonlinear_cases(spec);
        // One plan (checks, worker pool, shared wheel inputs) for every chunk; only the cases
        // and their roads are prepared per chunk.
        let mut start = range.start;
        let mut end = range.end.min(start + chunk_cases);
        let mut plan = Plan::new(spec, self.threads, Some(start..end))?;
        loop {
            sink(plan.run(
                spec,
                self.control,
                events,
                (start - range.start, range.len()),
            )?)?;
            if end == range.end {
                return Ok(());
            }
            start = end;
            end = range.end.min(start + chunk_cases);
            plan.load(spec, start..end)?;
        }
    }

    /// The table ([`SweepResult::columns`]) of the cases, built chunk by chunk
    /// ([`Sweep::chunked`]) so that only the table, about 0.4 kB a row, is ever held, not every
    /// case's full result (about 3.3 kB while a sweep collects it).
    pub fn table(&self) -> Result<Vec<(String, ColumnData)>> {
        let n = self
            .cases
            .as_ref()
            .map_or(grid_size(&self.spec.axes), |r| r.len());
        crate::limits::check_memory(
            "sweep table",
            n as f64 * BYTES_PER_TABLE_ROW,
            "write the rows as they come (busdyn sweep --out, or Python's busdyn.sweep(..., \
             out=...) with Parquet parts), or split the grid",
        )?;
        let mut table: Vec<(String, ColumnData)> = Vec::new();
        self.chunked(crate::defaults::SWEEP_CHUNK_CASES, &mut |part| {
            append_columns(&mut table, part.columns());
            Ok(())
        })?;
        Ok(table)
    }

    /// Run every grid point on `replicates` realisations of the spec's synthetic road (docs/
    /// sweeps.md, "Replicates"); [`Sweep::cases`] picks grid points, and progress is one call
    /// per grid point.
    ///
    /// Errors: fewer than 2 or more than [`MAX_REPLICATES`] replicates; a fixed (measured)
    /// road, which has no seed to vary; a seed axis (the replicates vary the seed).
    pub fn replicates(&self, replicates: usize) -> Result<ReplicateResult> {
        replicates::run_replicate_points(
            self.spec,
            replicates,
            self.cases.clone(),
            self.threads,
            self.control,
        )
    }
}

/// Grid-order index (first axis slowest) of the case at `coords` on `axes`, or `None` for
/// coordinates outside the grid.
pub fn grid_index(axes: &[Axis], coords: &[usize]) -> Option<usize> {
    if coords.len() != axes.len() {
        return None;
    }
    axes.iter()
        .zip(coords)
        .try_fold(0, |acc, (a, &c)| (c < a.len()).then(|| acc * a.len() + c))
}

/// Number of cases of the grid of `axes` (the product of their lengths).
pub fn grid_size(axes: &[Axis]) -> usize {
    axes.iter().map(Axis::len).product()
}

/// Memory one row of a sweep table holds, bytes (its numeric columns and the comfort label,
/// with room to spare: a linear sweep's row has about 45 numbers).
const BYTES_PER_TABLE_ROW: f64 = 1024.0;

/// Append the rows of `part` to the table `table` (empty: take `part` as it is); both have the
/// same columns, as the chunks of one sweep do.
fn append_columns(table: &mut Vec<(String, ColumnData)>, part: Vec<(String, ColumnData)>) {
    if table.is_empty() {
        *table = part;
        return;
    }
    for ((name, col), (part_name, part_col)) in table.iter_mut().zip(part) {
        debug_assert_eq!(*name, part_name);
        match (col, part_col) {
            (ColumnData::Number(a), ColumnData::Number(b)) => a.extend(b),
            (ColumnData::Text(a), ColumnData::Text(b)) => a.extend(b),
            _ => unreachable!("a column keeps its kind across the chunks of one sweep"),
        }
    }
}

/// Whether some case of the grid runs the nonlinear model: the base settings, changed by
/// every combination of the nonlinear axes' values (the other axes cannot make a case
/// nonlinear). A combination that cannot be applied is left to the case that uses it to report.
pub(crate) fn grid_has_nonlinear_cases(spec: &SweepSpec) -> bool {
    let base = &spec.vehicle.nonlinear;
    let axes: Vec<&Axis> = spec
        .axes
        .iter()
        .filter(|a| matches!(a.target, Target::Nonlinear(_)))
        .collect();
    let combos: usize = axes.iter().map(|a| a.len()).product();
    (0..combos).any(|mut k| {
        let mut nl = base.clone();
        for a in axes.iter().rev() {
            let i = k % a.len();
            k /= a.len();
            if a.apply_nonlinear(i, base, &mut nl).is_err() {
                return false;
            }
        }
        !nl.is_linear()
    })
}

/// A checked sweep ready to run: its cases, the distinct roads they use, the worker pool and
/// the wheel inputs when every case shares them.
struct Plan {
    /// Grid index of `cases[0]`.
    first: usize,
    cases: Vec<Case>,
    roads: Vec<Profile>,
    pool: rayon::ThreadPool,
    shared_input: Option<SampledInput>,
}

impl Plan {
    /// Validate `spec`, expand the grid and start a pool of `threads` workers (no more than
    /// there are cases).
    fn new(
        spec: &SweepSpec,
        threads: usize,
        range: Option<std::ops::Range<usize>>,
    ) -> Result<Self> {
        Self::check(spec, threads)?;
        let range = case_range(range, grid_size(&spec.axes), "sweep cases", "case indices")?;
        let first = range.start;
        let (cases, roads) = prepare(spec, range)?;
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
            Some(
                spec.run
                    .sample_input(&roads[0], spec.vehicle.params.wheelbase())?,
            )
        };
        Ok(Self {
            first,
            cases,
            roads,
            pool,
            shared_input,
        })
    }

    /// Make the plan run the cases `range` (within the grid) instead, keeping its worker pool
    /// and the shared wheel inputs: the next chunk of a chunked sweep.
    fn load(&mut self, spec: &SweepSpec, range: std::ops::Range<usize>) -> Result<()> {
        self.first = range.start;
        // The previous chunk's cases go first, so two chunks are never held at once.
        self.cases = Vec::new();
        (self.cases, self.roads) = prepare(spec, range)?;
        Ok(())
    }

    /// Run every case of the plan under `control`, as rows of a sweep with (or without) the
    /// event columns; `(done_before, total)` place the plan in the whole sweep for the message
    /// of an interruption.
    fn run(
        &self,
        spec: &SweepSpec,
        control: SweepControl<'_>,
        events: bool,
        (done_before, total): (usize, usize),
    ) -> Result<SweepResult> {
        let progress = control.progress;
        let cancelled = || control.cancel.is_some_and(|c| c.load(Ordering::Relaxed));
        let results: Vec<Result<CaseResult>> = self.pool.install(|| {
            (0..self.cases.len())
                .into_par_iter()
                .map(|index| {
                    if cancelled() {
                        return Err(BusdynError::Interrupted {
                            what: "sweep".into(),
                        });
                    }
                    let r = self.run_case(spec, index);
                    if let Some(p) = progress {
                        p();
                    }
                    r
                })
                .collect()
        });
        if cancelled() {
            let done = done_before + results.iter().filter(|r| r.is_ok()).count();
            return Err(BusdynError::Interrupted {
                what: format!("sweep after {done} of {total} cases"),
            });
        }
        let cases = results.into_iter().collect::<Result<Vec<_>>>()?;
        Ok(SweepResult {
            axes: spec.axes.clone(),
            cases,
            events,
        })
    }

    /// The checks of a sweep that do not depend on which of its cases run.
    fn check(spec: &SweepSpec, threads: usize) -> Result<()> {
        check_threads_and_axes(spec, threads)?;
        spec.run.validate()?;
        spec.vehicle.params.validate()?;
        spec.vehicle.nonlinear.validate()?;
        check_distinct(&spec.axes)?;
        for a in &spec.axes {
            a.check_against(&spec.vehicle.params, &spec.vehicle.nonlinear, &spec.axes)?;
        }
        Ok(())
    }

    /// Run the plan's case `i` (grid index `first + i`) of `spec`; an error names the case's
    /// axis values.
    fn run_case(&self, spec: &SweepSpec, i: usize) -> Result<CaseResult> {
        let case = &self.cases[i];
        let index = self.first + i;
        let metrics = evaluate(case, &self.roads[case.road], self.shared_input.as_ref())
            .map_err(|e| describe_case(spec, &case.coords, e))?;
        Ok(CaseResult {
            index,
            coords: case.coords.clone(),
            params: case.params,
            nonlinear: case.nonlinear.as_ref().map(|m| m.nonlinear.clone()),
            speed_kmh: case.run.speed_kmh,
            seed: case.seed,
            class: case.class,
            metrics,
        })
    }
}

/// `range` (`None`: all of `0..total`) if it is a non-empty part of `0..total`; `name` and
/// `what` (`case indices`, `grid points`) word the error.
pub(crate) fn case_range(
    range: Option<std::ops::Range<usize>>,
    total: usize,
    name: &str,
    what: &str,
) -> Result<std::ops::Range<usize>> {
    let range = range.unwrap_or(0..total);
    if range.start >= range.end || range.end > total {
        return Err(BusdynError::invalid(
            name,
            format!("{}..{}", range.start, range.end),
            format!("a non-empty range of {what} within 0..{total}"),
        ));
    }
    Ok(range)
}

/// A pool of 1 to [`MAX_THREADS`] workers and at least one axis: what every kind of sweep needs.
pub(crate) fn check_threads_and_axes(spec: &SweepSpec, threads: usize) -> Result<()> {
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
    Ok(())
}

/// Two axes may not change the same thing: the later one would silently override the earlier.
fn check_distinct(axes: &[Axis]) -> Result<()> {
    let touched = |a: &Axis| -> Vec<&'static str> {
        match &a.target {
            Target::Params(n) | Target::Nonlinear(n) => n.clone(),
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
        Target::Nonlinear(_) => false,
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
    let x0 = case.run.initial_state(&model, input)?;
    let Some(nl) = &case.nonlinear else {
        return streaming::linear_case_metrics(&model, &case.run, input, &x0);
    };
    let n = input.len();
    let mut driver = Vec::with_capacity(n);
    let mut axle = [Vec::with_capacity(n), Vec::with_capacity(n)];
    let mut load = [Vec::with_capacity(n), Vec::with_capacity(n)];
    let mut record = |acc: &crate::model::Vec6, z: [f64; 2]| {
        driver.push(acc[dof::DRIVER]);
        axle[0].push(acc[dof::FRONT_AXLE]);
        axle[1].push(acc[dof::REAR_AXLE]);
        load[0].push(z[0]);
        load[1].push(z[1]);
    };
    let mut meter = EnergyMeter::new(&case.params, &nl.laws, input.step_s);
    let mut events = EventCounter::default();
    let mut contact = Vec::with_capacity(n);
    case.run
        .solver
        .integrate_nonlinear(nl, input, &x0, &mut |k, x| {
            let u = input.samples[k];
            let r = input.rate(k);
            let left = if k > 0 { input.rate(k - 1) } else { r };
            let smp = nl.sample(x, &u, &left, &r);
            meter.push(k, x, input, &smp.acc_left, &smp.acc);
            events.push(smp.flags);
            contact.push(smp.f[link::CUSHION]);
            record(&smp.acc, [smp.f[link::FRONT_TYRE], smp.f[link::REAR_TYRE]]);
        })?;
    RunMetrics::compute(
        &model,
        &case.run,
        &driver,
        [&axle[0], &axle[1]],
        [&load[0], &load[1]],
        RunExtras {
            seat_contact_force_n: Some(&contact),
            dissipation: meter.finish(case.run.speed_m_s()),
            events: Some(events.finish()),
            road: Some(input.reference),
        },
    )
}

/// `e` tagged with the axis values of the case at `coords`.
fn describe_case(spec: &SweepSpec, coords: &[usize], e: BusdynError) -> BusdynError {
    let coords: Vec<String> = spec
        .axes
        .iter()
        .zip(coords)
        .map(|(a, &i)| match &a.values {
            AxisValues::Classes(_) => format!("{} = {}", a.name, a.value_label(i)),
            AxisValues::Numbers(_) => format!("{} = {}", a.column_name(), a.value_label(i)),
        })
        .collect();
    BusdynError::InCase {
        case: coords.join(", "),
        error: Box::new(e),
    }
}

/// Expand the grid into cases and build the distinct roads they need.
fn prepare(spec: &SweepSpec, range: std::ops::Range<usize>) -> Result<(Vec<Case>, Vec<Profile>)> {
    let (base, base_nl) = (&spec.vehicle.params, &spec.vehicle.nonlinear);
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
    crate::limits::check_memory(
        "sweep results",
        range.len().min(total) as f64 * BYTES_PER_CASE,
        "split the grid into several sweeps (each writes its own --out file), or use Python's \
         busdyn.sweep(..., out=...) which writes rows as it goes",
    )?;
    let road_axes = spec
        .axes
        .iter()
        .any(|a| matches!(a.target, Target::Seed | Target::Class));
    if road_axes && spec.road.recipe().is_none() {
        return Err(BusdynError::invalid(
            "sweep axis seed/class",
            "a fixed road profile",
            "a synthetic road (the default road, or --class/--gd-n0); a measured profile has no seed or class",
        ));
    }
    let mut roads: Vec<Profile> = Vec::new();
    let mut road_keys: Vec<(Option<u64>, Option<RoadClass>)> = Vec::new();
    let mut cases = crate::limits::try_with_capacity(
        range.len().min(total),
        "sweep results",
        "split the grid into several sweeps, or use fewer steps",
    )?;
    for index in range {
        let mut rem = index;
        let mut coords = vec![0; dims.len()];
        for j in (0..dims.len()).rev() {
            coords[j] = rem % dims[j];
            rem /= dims[j];
        }
        let mut params = *base;
        let mut nl = base_nl.clone();
        let mut run = spec.run;
        let (mut seed, mut class) = (None, None);
        for (a, &i) in spec.axes.iter().zip(&coords) {
            match (&a.target, &a.values) {
                (Target::Params(_), _) => a.apply_params(i, base, &mut params)?,
                (Target::Nonlinear(_), _) => a
                    .apply_nonlinear(i, base_nl, &mut nl)
                    .map_err(|e| describe_case(spec, &coords, e))?,
                (Target::Speed, AxisValues::Numbers(v)) => run.speed_kmh = v[i],
                (Target::Seed, AxisValues::Numbers(v)) => seed = Some(v[i] as u64),
                (Target::Class, AxisValues::Classes(c)) => class = Some(c[i]),
                _ => unreachable!("axis constructors pair targets with their kind of values"),
            }
        }
        params
            .validate()
            .map_err(|e| describe_case(spec, &coords, e))?;
        let nonlinear = if nl.is_linear() {
            None
        } else {
            Some(NonlinearModel::new(&params, &nl).map_err(|e| describe_case(spec, &coords, e))?)
        };
        let key = (seed, class);
        let road = match road_keys.iter().position(|k| *k == key) {
            Some(r) => r,
            None => {
                roads.push(spec.road.build(seed, class)?);
                road_keys.push(key);
                roads.len() - 1
            }
        };
        let (seed, class) = match spec.road.recipe() {
            Some(s) => (Some(seed.unwrap_or(s.iso.seed)), class.or(s.class)),
            None => (None, None),
        };
        cases.push(Case {
            coords,
            params,
            nonlinear,
            run,
            road,
            seed,
            class,
        });
    }
    Ok((cases, roads))
}
