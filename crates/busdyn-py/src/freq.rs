//! `busdyn.modes`, `busdyn.frf`, `busdyn.spectral`, `busdyn.fit_road`, `busdyn.recommend` and
//! `busdyn.sweep(method="spectral")`: the core's frequency-domain route and design
//! recommendation, returning what the CLI's `--json` writes (the Python layer turns the long
//! lists into numpy arrays). Every argument is explicit here; `python/busdyn/_freq.py` has the
//! defaults (read from the core) and the documentation.

use std::sync::atomic::{AtomicBool, Ordering};

use busdyn_core::freq::{
    RoadFitConfig, SpectralRoadOptions, fit_road as core_fit_road, frf as core_frf,
    log_frequencies, modes as core_modes, parse_targets,
};
use busdyn_core::recommend::{RecommendConfig, RecommendRule, recommend as core_recommend};
use busdyn_core::road::{MovingAverageBandPass, RoadClass};
use busdyn_core::sweep::{
    ColumnData, MAX_THREADS, Sweep, SweepControl, SweepMethod, SweepSpec, resolve_threads,
    run_spectral_sweep,
};
use busdyn_core::{BusParams, RunConfig};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{CoreResult, int_in, interruptible, invalid, repr_of};
use crate::metrics::to_py;
use crate::params::PyParams;
use crate::road::PyRoad;
use crate::sweep::axes_from;

/// The road spectrum of `spectral` and `fit_road`: `bandpass` is None (the default), `"none"`
/// or a pair (short, long) in m.
fn spectrum(
    road_class: Option<&str>,
    gd_n0: Option<f64>,
    waviness: Option<f64>,
    n_min: Option<f64>,
    n_max: Option<f64>,
    bandpass: Option<&Bound<'_, PyAny>>,
) -> PyResult<busdyn_core::freq::SpectralRoad> {
    let class = road_class
        .map(|c| c.parse::<RoadClass>())
        .transpose()
        .py()?;
    let bandpass = match bandpass.filter(|b| !b.is_none()) {
        None => None,
        Some(b) => {
            if b.extract::<String>()
                .is_ok_and(|s| s.eq_ignore_ascii_case("none"))
            {
                Some(None)
            } else {
                let (short_m, long_m): (f64, f64) = b.extract().map_err(|_| {
                    invalid(
                        "bandpass",
                        repr_of(b),
                        "None, \"none\" or a pair (short, long) of wavelengths in m",
                    )
                })?;
                Some(Some(MovingAverageBandPass { short_m, long_m }))
            }
        }
    };
    SpectralRoadOptions {
        class,
        gd_n0_m3: gd_n0,
        waviness,
        n_min_cycles_m: n_min,
        n_max_cycles_m: n_max,
        bandpass,
    }
    .build()
    .py()
}

/// The modal analysis (what `busdyn modes --json` writes).
#[pyfunction]
#[pyo3(signature = (params))]
pub fn modes<'py>(
    py: Python<'py>,
    params: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let p = PyParams::from_arg(params)?;
    to_py(py, &core_modes(&p).py()?)
}

/// Frequency responses at `points` log-spaced frequencies (what `busdyn frf --json` writes).
#[pyfunction]
#[pyo3(signature = (params, speed_kmh, f_min_hz, f_max_hz, points))]
pub fn frf<'py>(
    py: Python<'py>,
    params: Option<&Bound<'py, PyAny>>,
    speed_kmh: f64,
    f_min_hz: f64,
    f_max_hz: f64,
    points: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let p = PyParams::from_arg(params)?;
    let n = int_in(points, "points", 2, 1_000_000)? as usize;
    let f = log_frequencies(f_min_hz, f_max_hz, n).py()?;
    let r = crate::convert::detach(py, || core_frf(&p, speed_kmh, &f)).py()?;
    to_py(py, &r)
}

/// The stationary response to a road spectrum (what `busdyn spectral --json` writes).
#[pyfunction]
#[pyo3(signature = (params, road_class, gd_n0, waviness, n_min, n_max, bandpass, speed_kmh))]
#[allow(clippy::too_many_arguments)]
pub fn spectral<'py>(
    py: Python<'py>,
    params: Option<&Bound<'py, PyAny>>,
    road_class: Option<&str>,
    gd_n0: Option<f64>,
    waviness: Option<f64>,
    n_min: Option<f64>,
    n_max: Option<f64>,
    bandpass: Option<&Bound<'py, PyAny>>,
    speed_kmh: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let p = PyParams::from_arg(params)?;
    let road = spectrum(road_class, gd_n0, waviness, n_min, n_max, bandpass)?;
    let r = busdyn_core::freq::evaluate(&p, &road, speed_kmh).py()?;
    to_py(py, &r)
}

/// The ISO 8608 road matching `targets` (`"aw=0.418,dlc_front=0.074"` or a dict), what
/// `busdyn road fit --json` writes.
#[pyfunction]
#[pyo3(signature = (targets, params, speed_kmh, fix_waviness, n_min, n_max, bandpass))]
#[allow(clippy::too_many_arguments)]
pub fn fit_road<'py>(
    py: Python<'py>,
    targets: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyAny>>,
    speed_kmh: f64,
    fix_waviness: Option<f64>,
    n_min: Option<f64>,
    n_max: Option<f64>,
    bandpass: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let text: String = if let Ok(s) = targets.extract::<String>() {
        s
    } else if let Ok(d) = targets.cast::<PyDict>() {
        d.iter()
            .map(|(k, v)| {
                let k: String = k
                    .extract()
                    .map_err(|_| invalid("fit target name", repr_of(&k), "a string"))?;
                let v: f64 = v
                    .extract()
                    .map_err(|_| invalid(&format!("fit target {k}"), repr_of(&v), "a number"))?;
                Ok(format!("{k}={v:e}"))
            })
            .collect::<PyResult<Vec<_>>>()?
            .join(",")
    } else {
        return Err(invalid(
            "targets",
            repr_of(targets),
            "\"name=value,...\" or a dict {name: value}",
        ));
    };
    let t = parse_targets(&text).py()?;
    let p = PyParams::from_arg(params)?;
    let config = RoadFitConfig {
        speed_kmh,
        road: spectrum(None, None, None, n_min, n_max, bandpass)?,
        fixed_waviness: fix_waviness,
        ..RoadFitConfig::default()
    };
    let r = crate::convert::detach(py, || core_fit_road(&p, &t, &config)).py()?;
    to_py(py, &r)
}

fn threads_of(threads: Option<&Bound<'_, PyAny>>) -> PyResult<usize> {
    match threads.filter(|t| !t.is_none()) {
        None => resolve_threads(None).py(),
        Some(t) => Ok(int_in(t, "threads", 1, MAX_THREADS as i64)? as usize),
    }
}

/// A spectral sweep's table as `{column: numpy array}` (the columns of
/// `busdyn sweep --method spectral --out`).
#[pyfunction]
#[pyo3(signature = (vary, params, road, speed_kmh, steps, threads))]
pub fn spectral_sweep<'py>(
    py: Python<'py>,
    vary: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
    road: Option<&Bound<'py, PyRoad>>,
    speed_kmh: f64,
    steps: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let threads = threads_of(threads)?;
    let spec = SweepSpec {
        vehicle: PyParams::from_arg(params)?.into(),
        road: PyRoad::sweep_source(road),
        run: RunConfig {
            speed_kmh,
            ..RunConfig::default()
        },
        axes: axes_from(vary, steps)?,
    };
    let cancel = AtomicBool::new(false);
    let control = SweepControl {
        progress: None,
        cancel: Some(&cancel),
    };
    let (result, signal) = interruptible(
        py,
        || cancel.store(true, Ordering::SeqCst),
        || run_spectral_sweep(&spec, threads, control),
    )?;
    if let Some(e) = signal {
        return Err(e);
    }
    let result = result.py()?;
    let out = PyDict::new(py);
    let np = py.import("numpy")?;
    for (name, col) in result.columns() {
        match col {
            ColumnData::Number(v) => out.set_item(name, PyArray1::from_vec(py, v))?,
            ColumnData::Text(v) => {
                let list = PyList::new(py, v)?;
                out.set_item(name, np.call_method1("array", (list, "str"))?)?
            }
        }
    }
    Ok(out)
}

/// The recommendation over the grid (what `busdyn recommend --json` writes). `run` carries the
/// time-domain settings (`busdyn.recommend` builds it like `simulate`'s).
#[pyfunction]
#[pyo3(signature = (params, road, method, vary, steps, dlc_tolerance_pct, require_road_friendly, travel, threads, run))]
#[allow(clippy::too_many_arguments)]
pub fn recommend<'py>(
    py: Python<'py>,
    params: Option<&Bound<'py, PyAny>>,
    road: Option<&Bound<'py, PyRoad>>,
    method: &str,
    vary: Option<&Bound<'py, PyAny>>,
    steps: Option<&Bound<'py, PyAny>>,
    dlc_tolerance_pct: f64,
    require_road_friendly: bool,
    travel: bool,
    threads: Option<&Bound<'py, PyAny>>,
    run: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let method: SweepMethod = method.parse().py()?;
    if travel && method == SweepMethod::Time {
        return Err(invalid(
            "travel",
            "True with method=\"time\"",
            "method=\"spectral\" (the time-domain sweep reports no suspension travel)",
        ));
    }
    let threads = threads_of(threads)?;
    let params: BusParams = PyParams::from_arg(params)?;
    let road = PyRoad::from_arg(road);
    let run = crate::run::run_of(run)?;
    let spec = SweepSpec {
        vehicle: params.into(),
        road: road.sweep_source(),
        run,
        axes: axes_from(vary, steps)?,
    };
    let cancel = AtomicBool::new(false);
    let control = SweepControl {
        progress: None,
        cancel: Some(&cancel),
    };
    let work = || -> busdyn_core::Result<_> {
        Ok(match method {
            SweepMethod::Time => {
                let r = Sweep::new(&spec).threads(threads).control(control).run()?;
                (r.design_points()?, road.describe())
            }
            SweepMethod::Spectral => {
                let r = run_spectral_sweep(&spec, threads, control)?;
                (r.design_points()?, r.road.describe())
            }
        })
    };
    let (result, signal) = interruptible(py, || cancel.store(true, Ordering::SeqCst), work)?;
    if let Some(e) = signal {
        return Err(e);
    }
    let (points, label) = result.py()?;
    let config = RecommendConfig {
        rule: RecommendRule {
            dlc_tolerance_pct,
            require_road_friendly,
        },
        include_travel: travel,
    };
    // On the calling thread (a full-size stack for the modal analyses), GIL released.
    let rec = crate::convert::detach(py, || core_recommend(&points, &config)).py()?;
    let d = to_py(py, &rec)?;
    let dict = d.cast::<PyDict>()?;
    dict.set_item("method", method.as_str())?;
    dict.set_item("road", label)?;
    Ok(d)
}

/// The canonical name of sweep method `name` (`"time"` or `"spectral"`), or the core's error.
#[pyfunction]
pub fn sweep_method(name: &str) -> PyResult<&'static str> {
    Ok(name.parse::<SweepMethod>().py()?.as_str())
}
