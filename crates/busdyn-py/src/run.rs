//! `busdyn.Run`, the run settings as one value: turned into the core's [`RunConfig`] here and
//! nowhere else, for `simulate`, `sweep`, `validate`, `report` and `recommend` alike (their
//! run keywords build a `busdyn.Run` in Python first).

use busdyn_core::run::InitialState;
use busdyn_core::solver::{SolverConfig, SolverKind};
use busdyn_core::{BusdynError, RunConfig};
use pyo3::prelude::*;

use crate::convert::{CoreResult, core_err, int_in, repr_of};

/// The fields of `busdyn.Run` with the names the core's checks give them, so that an error of
/// [`RunConfig::validate`] is told against the field the user set.
const FIELDS: [(&str, &[&str]); 9] = [
    ("speed_kmh", &["speed (km/h)"]),
    ("duration", &["duration (s)", "duration/dt"]),
    ("dt", &["output step dt (s)"]),
    ("solver", &["solver"]),
    ("initial", &["initial state"]),
    ("substeps", &["rk4 substeps"]),
    ("rtol", &["rtol"]),
    ("atol", &["atol"]),
    ("front_start", &["front-wheel start (m)"]),
];

/// The core [`RunConfig`] of `run` (a `busdyn.Run`, or any object with its nine attributes),
/// validated. A bad value raises the core's `busdyn` exception (message, key, value and allowed
/// as the core words them, so the CLI's and Python's errors stay one text) with the field's
/// name in `.field`; a value of the wrong type names the field in its message too.
pub fn run_of(run: &Bound<'_, PyAny>) -> PyResult<RunConfig> {
    let get = |field: &str| run.getattr(field);
    let number = |field: &str| -> PyResult<f64> {
        let v = get(field)?;
        v.extract::<f64>()
            .map_err(|_| named(core_err(not_a(field, &v, "a number")), field))
    };
    let text = |field: &str| -> PyResult<String> {
        let v = get(field)?;
        v.extract::<String>()
            .map_err(|_| named(core_err(not_a(field, &v, "a name (str)")), field))
    };
    let speed_kmh = number("speed_kmh")?;
    let duration_s = number("duration")?;
    let dt_s = number("dt")?;
    let kind: SolverKind = text("solver")?
        .parse()
        .py()
        .map_err(|e| named(e, "solver"))?;
    let initial: InitialState = text("initial")?
        .parse()
        .py()
        .map_err(|e| named(e, "initial"))?;
    let substeps = int_in(&get("substeps")?, "rk4 substeps", 1, u32::MAX.into())
        .map_err(|e| named(e, "substeps"))? as u32;
    let rtol = number("rtol")?;
    let atol = number("atol")?;
    let front = get("front_start")?;
    let front_start_m = if front.is_none() {
        None
    } else {
        Some(number("front_start")?)
    };
    let config = RunConfig {
        speed_kmh,
        duration_s,
        dt_s,
        solver: SolverConfig {
            kind,
            rk4_substeps: substeps,
            rtol,
            atol,
        },
        initial,
        front_start_m,
    };
    config.validate().map_err(|e| {
        let field = match &e {
            BusdynError::InvalidValue { name, .. } => FIELDS
                .iter()
                .find(|(_, names)| names.contains(&name.as_str()))
                .map(|(f, _)| *f),
            _ => None,
        };
        let err = core_err(e);
        match field {
            Some(f) => named(err, f),
            None => err,
        }
    })?;
    Ok(config)
}

/// The error of a field holding a value of the wrong type.
fn not_a(field: &str, value: &Bound<'_, PyAny>, allowed: &str) -> BusdynError {
    BusdynError::invalid(format!("run setting {field}"), repr_of(value), allowed)
}

/// `err` with the run setting `field` it is about in `.field`.
fn named(err: PyErr, field: &str) -> PyErr {
    Python::attach(|py| {
        // Best effort: an exception that refuses attributes keeps the core's.
        let _ = err.value(py).setattr("field", field);
    });
    err
}

/// Check the run settings of a `busdyn.Run` (its `__post_init__`): the errors of [`run_of`].
#[pyfunction]
pub fn check_run(run: &Bound<'_, PyAny>) -> PyResult<()> {
    run_of(run).map(|_| ())
}
