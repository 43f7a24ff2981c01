//! `busdyn.Params`: the vehicle parameters (core [`BusParams`]), with attribute and item access
//! by name, dict and file conversion, and the core's validation.

use std::path::PathBuf;

use busdyn_core::BusParams;
use busdyn_core::params::{PARAMS, PRESETS, param_info, param_names};
use pyo3::exceptions::{PyAttributeError, PyKeyError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{CoreResult, invalid, repr_of};

/// Vehicle parameters of the 6-DoF in-plane bus model (the paper's Table 1), SI units.
///
/// `Params()` is the IK-301 preset; keyword arguments override single values, e.g.
/// `Params(c_fa=4.2e5)`. Every parameter is an attribute (`p.c_fa`, `p.c_fa = 4e5`) and an item
/// (`p["c_fa"]`); every change is validated and a rejected change leaves the object unchanged.
#[pyclass(name = "Params", module = "busdyn", eq)]
#[derive(Clone, PartialEq)]
pub struct PyParams {
    /// The core parameters.
    pub inner: BusParams,
}

/// A Python number as a parameter value, or a `BusdynError` naming the parameter.
fn value_of(name: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    crate::convert::float_of(value, &format!("parameter {name}"))
}

/// The core's error for an unknown parameter name (it lists the known names).
fn unknown_core(name: &str) -> busdyn_core::BusdynError {
    let mut p = BusParams::ik301();
    p.set(name, 0.0).expect_err("the name is unknown")
}

/// The message for an unknown parameter name, with the list of known names.
fn unknown(name: &str) -> String {
    format!(
        "invalid parameter name = {name}: one of {}",
        param_names().join(", ")
    )
}

impl PyParams {
    /// Wrap validated core parameters.
    pub fn new_checked(p: BusParams) -> PyResult<Self> {
        p.validate().py()?;
        Ok(Self { inner: p })
    }

    /// A copy of `base` with every (key, value) of `values` applied, validated as a whole.
    pub fn with_overrides(base: BusParams, values: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut p = base;
        if let Some(d) = values {
            for (k, v) in d.iter() {
                let key: String = k
                    .extract()
                    .map_err(|_| invalid("parameter name", repr_of(&k), "a string"))?;
                let x = value_of(&key, &v)?;
                p.set(&key, x).py()?;
            }
        }
        Self::new_checked(p)
    }

    /// Parameters from `Params`, a mapping of overrides on IK-301, or `None` (IK-301).
    pub fn from_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<BusParams> {
        match obj {
            None => Ok(BusParams::ik301()),
            Some(o) if o.is_none() => Ok(BusParams::ik301()),
            Some(o) => {
                if let Ok(p) = o.cast::<PyParams>() {
                    return Ok(p.borrow().inner);
                }
                if let Ok(d) = o.cast::<PyDict>() {
                    return Ok(Self::with_overrides(BusParams::ik301(), Some(d))?.inner);
                }
                Err(PyTypeError::new_err(format!(
                    "params must be busdyn.Params, a dict of parameter overrides or None, not {}",
                    o.get_type()
                        .name()
                        .map(|n| n.to_string())
                        .unwrap_or_default()
                )))
            }
        }
    }

    fn set_checked(&mut self, name: &str, value: f64) -> PyResult<()> {
        let mut p = self.inner;
        p.set(name, value).py()?;
        p.validate().py()?;
        self.inner = p;
        Ok(())
    }
}

#[pymethods]
impl PyParams {
    /// IK-301 with the given keyword overrides (validated).
    #[new]
    #[pyo3(signature = (**values))]
    fn py_new(values: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Self::with_overrides(BusParams::ik301(), values)
    }

    /// The Ikarbus IK-301 intercity bus, the paper's Table 1.
    #[staticmethod]
    fn ik301() -> Self {
        Self {
            inner: BusParams::ik301(),
        }
    }

    /// A built-in preset by name (`"ik301"`).
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        Ok(Self {
            inner: BusParams::preset(name).py()?,
        })
    }

    /// Names of the built-in presets.
    #[staticmethod]
    fn presets() -> Vec<&'static str> {
        PRESETS.to_vec()
    }

    /// Every parameter name, in the order of the paper's Table 1.
    #[staticmethod]
    fn names() -> Vec<&'static str> {
        param_names()
    }

    /// The SI unit of every parameter, `{name: unit}` in table order.
    #[staticmethod]
    fn units(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let d = PyDict::new(py);
        for p in PARAMS {
            d.set_item(p.name, p.unit)?;
        }
        Ok(d)
    }

    /// The one-line description of every parameter, `{name: description}` in table order.
    #[staticmethod]
    fn descriptions(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let d = PyDict::new(py);
        for p in PARAMS {
            d.set_item(p.name, p.description)?;
        }
        Ok(d)
    }

    /// Load a TOML parameter file (`preset = "ik301"` fills the keys it leaves out; otherwise
    /// every key is required). Errors name the file and line.
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Self> {
        let text = busdyn_core::io::read_text(&path).py()?;
        Ok(Self {
            inner: BusParams::from_toml_str(&text, &path.display().to_string()).py()?,
        })
    }

    /// Load a parameter file: JSON if it starts with `{` or its name ends in `.json`, TOML
    /// otherwise.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Ok(Self {
            inner: BusParams::from_path(&path).py()?,
        })
    }

    /// Parse parameters from TOML text (the rules of a parameter file).
    #[staticmethod]
    #[pyo3(signature = (text, source = "<string>"))]
    fn from_toml_string(text: &str, source: &str) -> PyResult<Self> {
        Ok(Self {
            inner: BusParams::from_toml_str(text, source).py()?,
        })
    }

    /// Parameters from a dict with the rules of a parameter file: keys are parameter names;
    /// `"preset": "ik301"` fills the keys the dict leaves out, otherwise every key is required;
    /// an unknown key is an error.
    #[staticmethod]
    fn from_dict(values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut preset: Option<String> = None;
        let mut given: Vec<(String, f64)> = Vec::new();
        for (k, v) in values.iter() {
            let key: String = k
                .extract()
                .map_err(|_| invalid("parameter name", repr_of(&k), "a string"))?;
            if key == "preset" {
                preset = Some(v.extract().map_err(|_| {
                    invalid("preset", repr_of(&v), "a preset name such as \"ik301\"")
                })?);
                continue;
            }
            let x = value_of(&key, &v)?;
            given.push((key, x));
        }
        Ok(Self {
            inner: BusParams::from_entries(preset.as_deref(), &given, "parameters dict").py()?,
        })
    }

    /// Every parameter as a dict `{name: value}` in table order.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for n in param_names() {
            d.set_item(n, self.inner.get(n))?;
        }
        Ok(d)
    }

    /// The parameters as a TOML document with units in comments (what `busdyn params` prints).
    fn to_toml(&self) -> String {
        self.inner.to_toml_string()
    }

    /// A copy with the given keyword overrides, validated as a whole.
    #[pyo3(signature = (**values))]
    fn replace(&self, values: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Self::with_overrides(self.inner, values)
    }

    /// A copy.
    fn copy(&self) -> Self {
        self.clone()
    }

    /// Check every value (raises `BusdynError`); always true for a `Params` built by busdyn.
    fn validate(&self) -> PyResult<()> {
        self.inner.validate().py()
    }

    /// Wheelbase l = a + b, m.
    #[getter]
    fn wheelbase(&self) -> f64 {
        self.inner.wheelbase()
    }

    fn __getattr__(&self, name: &str) -> PyResult<f64> {
        self.inner.get(name).ok_or_else(|| {
            PyAttributeError::new_err(format!("'Params' object has no attribute '{name}'"))
        })
    }

    fn __setattr__(&mut self, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        if param_info(name).is_none() {
            return Err(PyAttributeError::new_err(format!(
                "'Params' has no parameter '{name}'; {}",
                unknown(name)
            )));
        }
        let x = value_of(name, value)?;
        self.set_checked(name, x)
    }

    fn __getitem__(&self, name: &str) -> PyResult<f64> {
        self.inner
            .get(name)
            .ok_or_else(|| PyKeyError::new_err(unknown(name)))
    }

    fn __setitem__(&mut self, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        if param_info(name).is_none() {
            return Err(crate::convert::core_err(unknown_core(name)));
        }
        let x = value_of(name, value)?;
        self.set_checked(name, x)
    }

    fn __contains__(&self, name: &Bound<'_, PyAny>) -> bool {
        name.extract::<&str>()
            .is_ok_and(|n| param_info(n).is_some())
    }

    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let names = pyo3::types::PyList::new(py, param_names())?;
        Ok(names.as_any().try_iter()?.into_any().unbind())
    }

    fn __len__(&self) -> usize {
        PARAMS.len()
    }

    /// Every parameter name (as `names()`), so that `dict(params)` works.
    fn keys(&self) -> Vec<&'static str> {
        param_names()
    }

    fn __dir__(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        let ty = py.get_type::<PyParams>();
        let mut names: Vec<String> = ty
            .dir()?
            .iter()
            .filter_map(|n| n.extract::<String>().ok())
            .collect();
        names.extend(param_names().into_iter().map(String::from));
        names.sort();
        names.dedup();
        Ok(names)
    }

    fn __repr__(&self) -> String {
        let body: Vec<String> = param_names()
            .into_iter()
            .map(|n| format!("{n}={:?}", self.inner.get(n).unwrap_or(f64::NAN)))
            .collect();
        format!("busdyn.Params({})", body.join(", "))
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }
}
