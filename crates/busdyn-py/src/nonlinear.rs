//! The nonlinear model from Python (docs/nonlinear.md): the `[nonlinear]` table as a dict of
//! the TOML's shape (`{"tyre_lift_off": True, "front": {"rebound_ratio": 3.0, ...}}`), vehicle
//! files that hold one, and the nonlinear outputs of a run.

use std::path::PathBuf;

use busdyn_core::nonlinear::{Nonlinear, nonlinear_param_names};
use busdyn_core::{BusdynError, Vehicle};
use pyo3::prelude::*;

use crate::convert::CoreResult;
use crate::metrics::to_py;
use crate::params::PyParams;

/// The nonlinear settings of `obj`: None (the linear model) or a dict shaped like the TOML's
/// `[nonlinear]` table; unknown keys and invalid tables are errors naming the key.
pub fn nonlinear_from_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Nonlinear> {
    let Some(o) = obj.filter(|o| !o.is_none()) else {
        return Ok(Nonlinear::default());
    };
    let nl: Nonlinear = pythonize::depythonize(o)
        .map_err(|e| {
            BusdynError::invalid(
                "nonlinear",
                crate::convert::repr_of(o),
                format!("a dict shaped like the [nonlinear] table of a parameter file ({e})"),
            )
        })
        .py()?;
    nl.validate().py()?;
    Ok(nl)
}

/// `(Params, nonlinear dict)` of a loaded vehicle, the nonlinear settings checked against the
/// parameters (static equilibrium).
fn split<'py>(py: Python<'py>, v: Vehicle) -> PyResult<(PyParams, Bound<'py, PyAny>)> {
    v.validate().py()?;
    Ok((PyParams::new_checked(v.params)?, to_py(py, &v.nonlinear)?))
}

/// Load a parameter file that may hold a `[nonlinear]` table (TOML, or JSON with a
/// `"nonlinear"` object): its parameters and the table as a dict. Errors name file and line.
#[pyfunction]
pub fn load_vehicle<'py>(
    py: Python<'py>,
    path: PathBuf,
) -> PyResult<(PyParams, Bound<'py, PyAny>)> {
    split(py, Vehicle::from_path(&path).py()?)
}

/// Parse a TOML parameter document that may hold a `[nonlinear]` table (as `load_vehicle`).
#[pyfunction]
#[pyo3(signature = (text, source = "<string>"))]
pub fn vehicle_from_toml<'py>(
    py: Python<'py>,
    text: &str,
    source: &str,
) -> PyResult<(PyParams, Bound<'py, PyAny>)> {
    split(py, Vehicle::from_toml_str(text, source).py()?)
}

/// The nonlinear settings a sweep axis may name (`front_rebound_ratio`, ...).
#[pyfunction]
pub fn nonlinear_names() -> Vec<&'static str> {
    nonlinear_param_names()
}

/// The nonlinear features of a `[nonlinear]` dict, in words (`tyre lift-off`, `front bump
/// stop`); empty for the linear model.
#[pyfunction]
#[pyo3(signature = (nonlinear))]
pub fn nonlinear_features(nonlinear: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    Ok(nonlinear_from_arg(nonlinear)?.features())
}

/// Register the module's nonlinear functions and the shipped example.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(load_vehicle, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_from_toml, m)?)?;
    m.add_function(wrap_pyfunction!(nonlinear_names, m)?)?;
    m.add_function(wrap_pyfunction!(nonlinear_features, m)?)?;
    m.add("IK301_NONLINEAR_TOML", busdyn_core::IK301_NONLINEAR_TOML)?;
    Ok(())
}
