//! `busdyn.sweep`: the core's parallel parameter sweep (rayon, deterministic in any thread
//! count), returning its table as a dict of numpy arrays with the CLI's CSV column names.

use busdyn_core::sweep::{Axis, ColumnData, SweepSpec, paper_axes, run_sweep};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

use crate::convert::{CoreResult, invalid, repr_of};
use crate::params::PyParams;
use crate::road::PyRoad;
use crate::simulate::run_config;

/// One axis from `name` and its values: a string in the CLI's VALUES syntax (`"-50:50:5"`,
/// `"abs:3e5,4e5"`, `"A,B"`), or a sequence of numbers (per cent for parameters and groups,
/// km/h for speed, whole numbers for seed) or of class letters.
fn axis_from(name: &str, values: &Bound<'_, PyAny>) -> PyResult<Axis> {
    if let Ok(s) = values.cast::<PyString>() {
        return Axis::parse(&format!("{name}={}", s.to_str()?)).py();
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
    let mut parts = Vec::with_capacity(items.len());
    for v in &items {
        if let Ok(s) = v.cast::<PyString>() {
            parts.push(s.to_str()?.to_string());
        } else if let Ok(x) = v.extract::<f64>() {
            // `{:?}` prints the shortest text that parses back to the same f64.
            parts.push(format!("{x:?}"));
        } else {
            return Err(invalid(
                &format!("sweep axis {name} value"),
                repr_of(v),
                "a number or a class letter",
            ));
        }
    }
    Axis::parse(&format!("{name}={}", parts.join(","))).py()
}

/// The axes of `vary`: None (the paper's study), one `"NAME=VALUES"` string, a sequence of
/// them, or a dict `{name: values}` (axes in the dict's order, the first varying slowest).
fn axes_from(vary: Option<&Bound<'_, PyAny>>, steps: Option<i64>) -> PyResult<Vec<Axis>> {
    let vary = vary.filter(|v| !v.is_none());
    match (vary, steps) {
        (None, steps) => {
            let n = steps.unwrap_or(5);
            let n = usize::try_from(n).map_err(|_| invalid("steps", n, "a positive integer"))?;
            paper_axes(n).py()
        }
        (Some(_), Some(s)) => Err(invalid(
            "steps",
            s,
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

/// Run a sweep and return its table as `{column: numpy array}` (numbers as float64, labels as
/// str), in the CLI's `busdyn sweep --out` column order; `pandas.DataFrame(result)` is the table.
///
/// `vary` chooses the grid: None gives the paper's stiffness x damping study at `steps` values
/// from -50 % to +50 % (5 by default); otherwise one `"NAME=VALUES"` string, a list of them, or
/// a dict `{name: values}`. NAME: `stiffness`, `damping`, `tyre_stiffness`, `seat_stiffness`,
/// `seat_damping`, any parameter (`c_fa`, ...), `speed_kmh`, `seed`, `class`. VALUES: `-50,0,50`
/// or `-50:50:5` (per cent; prefix `scale:` for factors or `abs:` for SI values), class letters.
/// The other arguments are those of `simulate` (the base case); `threads` workers (default: all
/// cores). The rows do not depend on the thread count. Releases the GIL.
#[pyfunction]
#[pyo3(signature = (vary = None, params = None, road = None, speed_kmh = 80.0, duration = 7.0, dt = 1e-3, solver = "exact", initial = "zero", *, steps = None, threads = None, substeps = 1, rtol = 1e-8, atol = 1e-10, front_start = None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    vary: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
    road: Option<&Bound<'py, PyRoad>>,
    speed_kmh: f64,
    duration: f64,
    dt: f64,
    solver: &str,
    initial: &str,
    steps: Option<i64>,
    threads: Option<i64>,
    substeps: i64,
    rtol: f64,
    atol: f64,
    front_start: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let threads = match threads {
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        Some(n) if n >= 1 => usize::try_from(n).map_err(|_| invalid("threads", n, "at least 1"))?,
        Some(n) => return Err(invalid("threads", n, "at least 1")),
    };
    let spec = SweepSpec {
        params: PyParams::from_arg(params)?,
        road: PyRoad::sweep_source(road),
        run: run_config(
            speed_kmh,
            duration,
            dt,
            solver,
            initial,
            substeps,
            rtol,
            atol,
            front_start,
        )?,
        axes: axes_from(vary, steps)?,
    };
    let result = py.detach(move || run_sweep(&spec, threads, None)).py()?;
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

/// Every name a sweep axis may have.
#[pyfunction]
pub fn sweep_axis_names() -> Vec<String> {
    busdyn_core::sweep::axis_names()
}
