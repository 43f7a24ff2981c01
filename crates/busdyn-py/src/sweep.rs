//! `busdyn.sweep`: the core's parallel parameter sweep (rayon, deterministic in any thread
//! count), returning its table as a dict of numpy arrays with the CLI's CSV column names.

use std::sync::atomic::{AtomicBool, Ordering};

use busdyn_core::Vehicle;
use busdyn_core::road::RoadClass;
use busdyn_core::sweep::{
    Axis, ColumnData, MAX_PAPER_STEPS, MAX_REPLICATES, MAX_THREADS, Sweep, SweepControl, SweepSpec,
    grid_size, paper_axes, resolve_threads,
};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

use crate::convert::{CoreResult, int_in, interruptible, invalid, repr_of};
use crate::params::PyParams;
use crate::road::PyRoad;

/// One axis from `name` and its values: a string in the CLI's VALUES syntax (`"-50:50:5"`,
/// `"abs:3e5,4e5"`, `"A,B"`), or a sequence of numbers (read as the axis usually reads them:
/// per cent for parameters and groups, km/h for speed, whole numbers for seeds) or of class
/// letters.
fn axis_from(name: &str, values: &Bound<'_, PyAny>) -> PyResult<Axis> {
    if let Ok(s) = values.cast::<PyString>() {
        return Axis::parse_values(name, s.to_str()?).py();
    }
    let items: Vec<Bound<'_, PyAny>> = values
        .try_iter()
        .map_err(|_| {
            invalid(
                &format!("sweep axis {name} values"),
                repr_of(values),
                "a sequence of values or a VALUES string such as \"-50:50:5\"",
            )
        })?
        .collect::<PyResult<_>>()?;
    if !items.is_empty() && items.iter().all(|v| v.is_instance_of::<PyString>()) {
        let classes = items
            .iter()
            .map(|v| v.extract::<String>()?.parse::<RoadClass>().py())
            .collect::<PyResult<Vec<_>>>()?;
        return Axis::classes(classes).py();
    }
    let numbers = items
        .iter()
        .map(|v| {
            if v.is_instance_of::<PyString>() || v.is_instance_of::<pyo3::types::PyBool>() {
                return Err(invalid(
                    &format!("sweep axis {name} value"),
                    repr_of(v),
                    "numbers (or, for class, letters), all of one kind",
                ));
            }
            v.extract::<f64>().map_err(|_| {
                invalid(
                    &format!("sweep axis {name} value"),
                    repr_of(v),
                    "a number or a class letter",
                )
            })
        })
        .collect::<PyResult<Vec<f64>>>()?;
    Axis::numbers_default(name, numbers).py()
}

/// The axes of `vary`: None (the paper's study), one `"NAME=VALUES"` string, a sequence of
/// them, or a dict `{name: values}` (axes in the dict's order, the first varying slowest).
pub(crate) fn axes_from(
    vary: Option<&Bound<'_, PyAny>>,
    steps: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<Axis>> {
    let vary = vary.filter(|v| !v.is_none());
    let steps = steps.filter(|s| !s.is_none());
    match (vary, steps) {
        (None, steps) => {
            let n = match steps {
                Some(s) => int_in(s, "steps", 2, MAX_PAPER_STEPS as i64)? as usize,
                None => busdyn_core::defaults::SWEEP_STEPS,
            };
            paper_axes(n).py()
        }
        (Some(_), Some(s)) => Err(invalid(
            "steps",
            repr_of(s),
            "only with the paper's study (vary=None); give the values in vary instead",
        )),
        (Some(v), None) => {
            if let Ok(s) = v.cast::<PyString>() {
                return Ok(vec![Axis::parse(s.to_str()?).py()?]);
            }
            if let Ok(d) = v.cast::<PyDict>() {
                return d
                    .iter()
                    .map(|(k, vals)| {
                        let name: String = k
                            .extract()
                            .map_err(|_| invalid("sweep axis name", repr_of(&k), "a string"))?;
                        axis_from(&name, &vals)
                    })
                    .collect();
            }
            let items = v.try_iter().map_err(|_| {
                invalid(
                    "vary",
                    repr_of(v),
                    "None, \"NAME=VALUES\", a list of them, or a dict {name: values}",
                )
            })?;
            items
                .map(|it| {
                    let it = it?;
                    let s: String = it.extract().map_err(|_| {
                        invalid("sweep axis", repr_of(&it), "a \"NAME=VALUES\" string")
                    })?;
                    Axis::parse(&s).py()
                })
                .collect()
        }
    }
}

/// Run a sweep (every argument explicit; `busdyn.sweep` has the defaults and the
/// documentation) and return its table as `{column: numpy array}`. Releases the GIL; Ctrl-C
/// stops it with `KeyboardInterrupt`.
///
/// `replicates`: N road realisations per grid point (columns `<metric>_mean`, `_std`,
/// `_ci95_lo`, `_ci95_hi`); `cases`: `(start, stop)`, only the grid points `start..stop` (the
/// chunks of a distributed sweep), with the whole sweep's case numbers.
#[pyfunction]
#[pyo3(signature = (vary, params, road, run, steps, threads, nonlinear=None, replicates=None, cases=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    vary: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
    road: Option<&Bound<'py, PyRoad>>,
    run: &Bound<'py, PyAny>,
    steps: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
    nonlinear: Option<&Bound<'py, PyAny>>,
    replicates: Option<&Bound<'py, PyAny>>,
    cases: Option<(i64, i64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let nl = crate::nonlinear::nonlinear_from_arg(nonlinear)?;
    let threads = match threads.filter(|t| !t.is_none()) {
        None => resolve_threads(None).py()?,
        Some(t) => int_in(t, "threads", 1, MAX_THREADS as i64)? as usize,
    };
    let spec = SweepSpec {
        vehicle: Vehicle {
            params: PyParams::from_arg(params)?,
            nonlinear: nl,
        },
        road: PyRoad::sweep_source(road),
        run: crate::run::run_of(run)?,
        axes: axes_from(vary, steps)?,
    };
    let cancel = AtomicBool::new(false);
    let control = SweepControl {
        progress: None,
        cancel: Some(&cancel),
    };
    let replicates = match replicates.filter(|r| !r.is_none()) {
        None => None,
        Some(r) => Some(int_in(r, "replicates", 2, MAX_REPLICATES as i64)? as usize),
    };
    let range = match cases {
        None => None,
        Some((a, b)) if a >= 0 && b > a => Some(a as usize..b as usize),
        Some((a, b)) => {
            return Err(invalid(
                "sweep cases",
                format!("({a}, {b})"),
                "(start, stop) with 0 <= start < stop",
            ));
        }
    };
    let mut sweep = Sweep::new(&spec).threads(threads).control(control);
    if let Some(r) = range {
        sweep = sweep.cases(r);
    }
    let (result, signal) = interruptible(
        py,
        || cancel.store(true, Ordering::SeqCst),
        || match replicates {
            None => sweep.table(),
            Some(n) => sweep.replicates(n).map(|r| r.columns()),
        },
    )?;
    if let Some(e) = signal {
        return Err(e);
    }
    let columns = result.py()?;
    let out = PyDict::new(py);
    let np = py.import("numpy")?;
    for (name, col) in columns {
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

/// Every name a sweep axis may have.
#[pyfunction]
pub fn sweep_axis_names() -> Vec<String> {
    busdyn_core::sweep::axis_names()
}

/// Number of grid points of a sweep over `vary` (as [`sweep`] reads it; `steps` for the
/// paper's study).
#[pyfunction]
#[pyo3(signature = (vary, steps=None))]
pub fn sweep_size(
    vary: Option<&Bound<'_, PyAny>>,
    steps: Option<&Bound<'_, PyAny>>,
) -> PyResult<usize> {
    Ok(grid_size(&axes_from(vary, steps)?))
}
