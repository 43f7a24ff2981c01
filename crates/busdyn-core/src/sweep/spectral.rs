//! The spectral sweep: the grid of a [`SweepSpec`] evaluated in the frequency domain, one
//! eigen-decomposition and a few hundred frequencies per case ([`crate::freq::SpectralModel`])
//! instead of a time history. Same axes, same grid order, same thread pool as [`super::Sweep`];
//! the columns are what a stationary r.m.s. response defines (a_w, DLC, r.m.s. values). Crest
//! factors, MTVV and VDV need the time domain and are absent ([`TIME_DOMAIN_ONLY_COLUMNS`]).
//! See docs/frequency-domain.md, "Spectral sweeps".

use std::sync::atomic::Ordering;

use rayon::prelude::*;
use serde::Serialize;

use super::{
    Axis, AxisValues, ColumnData, RoadSource, SweepControl, SweepSpec, Target, check_distinct,
    describe_case,
};
use crate::error::{BusdynError, Result};
use crate::freq::spectral::{TIME_DOMAIN_ONLY_COLUMNS, TIME_DOMAIN_ONLY_NOTE};
use crate::freq::{GridSettings, SpectralModel, SpectralResult, SpectralRoad};
use crate::params::BusParams;
use crate::road::RoadClass;

/// One metric of a spectral sweep row.
#[derive(Debug, Clone, Copy)]
pub struct SpectralMetric {
    /// Column name with its unit (the time-domain sweep's name where both define it).
    pub column: &'static str,
    /// Quantity and unit for axis labels.
    pub axis_label: &'static str,
    /// Decimals when printed in a grid.
    pub decimals: usize,
    /// The value of one case.
    pub get: fn(&SpectralResult) -> f64,
}

/// Every numeric column of a spectral sweep row, in order (the comfort label follows a_w).
pub const SPECTRAL_METRICS: &[SpectralMetric] = &[
    SpectralMetric {
        column: "aw_m_s2",
        axis_label: "a_w [m/s²]",
        decimals: 3,
        get: |r| r.aw_m_s2,
    },
    SpectralMetric {
        column: "driver_acc_rms_m_s2",
        axis_label: "driver r.m.s. acceleration [m/s²]",
        decimals: 3,
        get: |r| r.acc_driver_rms_m_s2,
    },
    SpectralMetric {
        column: "front_axle_acc_rms_m_s2",
        axis_label: "front axle r.m.s. acceleration [m/s²]",
        decimals: 3,
        get: |r| r.acc_front_axle_rms_m_s2,
    },
    SpectralMetric {
        column: "rear_axle_acc_rms_m_s2",
        axis_label: "rear axle r.m.s. acceleration [m/s²]",
        decimals: 3,
        get: |r| r.acc_rear_axle_rms_m_s2,
    },
    SpectralMetric {
        column: "dlc_front",
        axis_label: "DLC front [-]",
        decimals: 4,
        get: |r| r.dlc_front,
    },
    SpectralMetric {
        column: "dlc_rear",
        axis_label: "DLC rear [-]",
        decimals: 4,
        get: |r| r.dlc_rear,
    },
    SpectralMetric {
        column: "eisenmann_front",
        axis_label: "Eisenmann factor front [-]",
        decimals: 4,
        get: |r| r.eisenmann_front,
    },
    SpectralMetric {
        column: "eisenmann_rear",
        axis_label: "Eisenmann factor rear [-]",
        decimals: 4,
        get: |r| r.eisenmann_rear,
    },
    SpectralMetric {
        column: "tyre_load_rms_front_n",
        axis_label: "front r.m.s. dynamic tyre load [N]",
        decimals: 1,
        get: |r| r.tyre_load_rms_front_n,
    },
    SpectralMetric {
        column: "tyre_load_rms_rear_n",
        axis_label: "rear r.m.s. dynamic tyre load [N]",
        decimals: 1,
        get: |r| r.tyre_load_rms_rear_n,
    },
    SpectralMetric {
        column: "susp_travel_rms_front_m",
        axis_label: "front r.m.s. suspension travel [m]",
        decimals: 5,
        get: |r| r.susp_travel_rms_front_m,
    },
    SpectralMetric {
        column: "susp_travel_rms_rear_m",
        axis_label: "rear r.m.s. suspension travel [m]",
        decimals: 5,
        get: |r| r.susp_travel_rms_rear_m,
    },
    SpectralMetric {
        column: "road_rms_m",
        axis_label: "road r.m.s. elevation [m]",
        decimals: 5,
        get: |r| r.road_rms_m,
    },
    SpectralMetric {
        column: "spectral_rel_error",
        axis_label: "estimated relative integration error [-]",
        decimals: 6,
        get: |r| r.rel_error_estimate,
    },
];

/// One case of a spectral sweep.
#[derive(Debug, Clone, Serialize)]
pub struct SpectralCase {
    /// Position in grid order.
    pub index: usize,
    /// Index along each axis.
    pub coords: Vec<usize>,
    /// The parameters of this case.
    pub params: BusParams,
    /// Speed of this case, km/h.
    pub speed_kmh: f64,
    /// Road class of this case, if it came from a class axis.
    pub class: Option<RoadClass>,
    /// The spectral figures.
    pub result: SpectralResult,
}

/// All cases of a spectral sweep, in grid order.
#[derive(Debug, Clone, Serialize)]
pub struct SpectralSweepResult {
    /// Always `spectral`.
    pub method: &'static str,
    /// The axes, as given.
    pub axes: Vec<Axis>,
    /// The base road spectrum (a class axis replaces its Gd(n0)).
    pub road: SpectralRoad,
    /// The time-domain sweep's columns this route does not have.
    pub absent_columns: Vec<&'static str>,
    /// Why they are absent.
    pub note: &'static str,
    /// One result per case.
    pub cases: Vec<SpectralCase>,
}

/// The road spectrum of a sweep's road: the ISO 8608 recipe's spectrum (a bump is a transient
/// and is left out). Refuses a profile (file or fixed), a footprint-filtered recipe and two
/// tracks, whose spectra the spectral route does not model.
pub fn spectral_road(source: &RoadSource) -> Result<SpectralRoad> {
    let what = "road of a spectral sweep";
    match source {
        RoadSource::Fixed(_) => Err(BusdynError::invalid(
            what,
            "a road profile (a file or fixed profile)",
            "an ISO 8608 road given by its spectrum (the default road, --class or --gd-n0): the \
             spectral route integrates the road's PSD, a profile has none to integrate; use \
             --method time for a measured road",
        )),
        RoadSource::Filtered { .. } => Err(BusdynError::invalid(
            what,
            "an ISO 8608 road with a tyre-footprint filter",
            "an ISO 8608 road without --tyre-contact-length (the spectral route does not model \
             the footprint); use --method time",
        )),
        RoadSource::Synthetic(s) if s.iso.tracks != 1 => Err(BusdynError::invalid(
            what,
            format!("an ISO 8608 road with {} tracks", s.iso.tracks),
            "one track (--tracks 1): the spectral route drives both wheels on one track",
        )),
        RoadSource::Synthetic(s) => Ok(SpectralRoad::from_spec(s)),
    }
}

/// Stack of each worker thread, bytes.
const WORKER_STACK_BYTES: usize = 16 << 20;

struct Case {
    coords: Vec<usize>,
    params: BusParams,
    speed_kmh: f64,
    class: Option<RoadClass>,
}

fn prepare(spec: &SweepSpec) -> Result<Vec<Case>> {
    for a in &spec.axes {
        let refuse = |why: &str| {
            Err(BusdynError::invalid(
                "axis of a spectral sweep",
                &a.name,
                format!("vehicle parameter, speed_kmh or class axes ({why}); use --method time"),
            ))
        };
        match a.target {
            Target::Seed => {
                return refuse(
                    "the spectral response is the expectation over every seed, a seed axis \
                     would repeat it",
                );
            }
            Target::Nonlinear(_) => return refuse("the spectral route is for the linear model"),
            _ => {}
        }
    }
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
    let mut cases = Vec::with_capacity(total);
    for index in 0..total {
        let mut rem = index;
        let mut coords = vec![0; dims.len()];
        for j in (0..dims.len()).rev() {
            coords[j] = rem % dims[j];
            rem /= dims[j];
        }
        let mut params = spec.vehicle.params;
        let mut speed_kmh = spec.run.speed_kmh;
        let mut class = None;
        for (a, &i) in spec.axes.iter().zip(&coords) {
            match (&a.target, &a.values) {
                (Target::Params(_), _) => a.apply_params(i, &spec.vehicle.params, &mut params)?,
                (Target::Speed, AxisValues::Numbers(v)) => speed_kmh = v[i],
                (Target::Class, AxisValues::Classes(c)) => class = Some(c[i]),
                _ => unreachable!("seed and nonlinear axes are refused above"),
            }
        }
        params
            .validate()
            .map_err(|e| describe_case(spec, &coords, e))?;
        cases.push(Case {
            coords,
            params,
            speed_kmh,
            class,
        });
    }
    Ok(cases)
}

/// Run the grid of `spec` by the spectral route on a pool of exactly `threads` workers (the
/// run's speed; duration, step and solver are not used). Rows come back in grid order.
pub fn run_spectral_sweep(
    spec: &SweepSpec,
    threads: usize,
    control: SweepControl<'_>,
) -> Result<SpectralSweepResult> {
    run_spectral_sweep_on(spec, threads, control, &GridSettings::default())
}

/// [`run_spectral_sweep`] with the integration grid `grid` (for convergence checks).
pub fn run_spectral_sweep_on(
    spec: &SweepSpec,
    threads: usize,
    control: SweepControl<'_>,
    grid: &GridSettings,
) -> Result<SpectralSweepResult> {
    let cancelled = || control.cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    super::check_threads_and_axes(spec, threads)?;
    grid.validate()?;
    spec.vehicle.params.validate()?;
    if !spec.vehicle.is_linear() {
        return Err(BusdynError::invalid(
            "vehicle of a spectral sweep",
            "nonlinear characteristics",
            "the linear model (the spectral route is linear); use --method time",
        ));
    }
    check_distinct(&spec.axes)?;
    let road = spectral_road(&spec.road)?;
    road.validate()?;
    let cases = prepare(spec)?;
    let threads = threads.min(cases.len()).max(1);
    // The eigen-decomposition's 12 x 12 complex work arrays live on the stack: unoptimised
    // builds need more than rayon's default 2 MiB per worker.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .stack_size(WORKER_STACK_BYTES)
        .build()
        .map_err(|e| {
            BusdynError::invalid(
                "threads",
                threads,
                format!("a pool that can be started ({e})"),
            )
        })?;
    let results: Vec<Result<SpectralCase>> = pool.install(|| {
        cases
            .par_iter()
            .enumerate()
            .map(|(index, case)| {
                if cancelled() {
                    return Err(BusdynError::Interrupted {
                        what: "sweep".into(),
                    });
                }
                let r = case
                    .class
                    .map_or(road, |c| road.with_level(c.gd_n0(), road.waviness));
                let result = SpectralModel::new(&case.params, &r, case.speed_kmh, grid)
                    .and_then(|m| m.response(&r))
                    .map_err(|e| describe_case(spec, &case.coords, e));
                if let Some(p) = control.progress {
                    p();
                }
                result.map(|result| SpectralCase {
                    index,
                    coords: case.coords.clone(),
                    params: case.params,
                    speed_kmh: case.speed_kmh,
                    class: case.class,
                    result,
                })
            })
            .collect()
    });
    if cancelled() {
        let done = results.iter().filter(|r| r.is_ok()).count();
        return Err(BusdynError::Interrupted {
            what: format!("sweep after {done} of {} cases", results.len()),
        });
    }
    Ok(SpectralSweepResult {
        method: "spectral",
        axes: spec.axes.clone(),
        road,
        absent_columns: TIME_DOMAIN_ONLY_COLUMNS.to_vec(),
        note: TIME_DOMAIN_ONLY_NOTE,
        cases: results.into_iter().collect::<Result<Vec<_>>>()?,
    })
}

impl SpectralSweepResult {
    /// Every column in table order: case index, axis values, the varied parameters' absolute
    /// values, then [`SPECTRAL_METRICS`] (with the comfort label after a_w).
    pub fn columns(&self) -> Vec<(String, ColumnData)> {
        let num = |f: &dyn Fn(&SpectralCase) -> f64| {
            ColumnData::Number(self.cases.iter().map(f).collect())
        };
        let mut cols = super::grid_columns::grid_columns(&self.axes, &self.cases);
        for (k, m) in SPECTRAL_METRICS.iter().enumerate() {
            cols.push((m.column.to_string(), num(&|c| (m.get)(&c.result))));
            if k == 0 {
                cols.push((
                    "comfort".to_string(),
                    ColumnData::Text(
                        self.cases
                            .iter()
                            .map(|c| c.result.comfort.to_string())
                            .collect(),
                    ),
                ));
            }
        }
        cols
    }

    /// The case at grid coordinates `coords`, if any.
    pub fn at(&self, coords: &[usize]) -> Option<&SpectralCase> {
        let dims: Vec<usize> = self.axes.iter().map(Axis::len).collect();
        if coords.len() != dims.len() || coords.iter().zip(&dims).any(|(c, d)| c >= d) {
            return None;
        }
        let idx = coords.iter().zip(&dims).fold(0, |acc, (c, d)| acc * d + c);
        self.cases.get(idx)
    }
}

/// How a sweep evaluates its cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SweepMethod {
    /// Time-domain runs on the road profile (every metric, CF, MTVV, VDV included).
    #[default]
    Time,
    /// The stationary spectral response to the road's ISO 8608 spectrum (r.m.s. figures only,
    /// about 0.1 ms a case).
    Spectral,
}

impl SweepMethod {
    /// The names, in order.
    pub const NAMES: [&'static str; 2] = ["time", "spectral"];

    /// The name.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Time => "time",
            Self::Spectral => "spectral",
        }
    }
}

impl std::fmt::Display for SweepMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for SweepMethod {
    type Err = BusdynError;

    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "time" => Ok(Self::Time),
            "spectral" => Ok(Self::Spectral),
            _ => Err(BusdynError::invalid(
                "sweep method",
                s,
                "time (time-domain runs) or spectral (stationary response to the road spectrum)",
            )),
        }
    }
}
