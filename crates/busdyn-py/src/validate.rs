//! `busdyn.validate`: measured records next to a simulation (core `validation`), returning the
//! dictionary `busdyn validate --json` writes, with the PSD lists as numpy arrays.

use std::path::PathBuf;

use busdyn_core::record_comparison::{MeasuredQuantity, MeasuredRecord, ValidationReport};
use busdyn_core::simulate as core_simulate;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyMapping};

use crate::convert::{CoreResult, array1, invalid, repr_of, vec_f64};
use crate::metrics::to_py;
use crate::params::PyParams;
use crate::road::PyRoad;

/// The keys a record may have.
const KEYS: [&str; 6] = ["quantity", "file", "column", "values", "fs", "source"];

/// One record from a mapping: `quantity`, and either `file` (with `column`, default the
/// simulation's column of the quantity, and `fs`, default from the file's `t_s` column) or
/// `values` with `fs` (and `source`, a name for messages).
fn record(i: usize, obj: &Bound<'_, PyAny>) -> PyResult<MeasuredRecord> {
    let what = format!("measured record {i}");
    let map = obj.cast::<PyMapping>().map_err(|_| {
        invalid(
            &what,
            repr_of(obj),
            "a dict with quantity and either file or values (and fs)",
        )
    })?;
    for key in map.keys()?.iter() {
        let k: String = key.extract().unwrap_or_else(|_| repr_of(&key));
        if !KEYS.contains(&k.as_str()) {
            return Err(invalid(
                &format!("{what} key"),
                k,
                &format!("one of {}", KEYS.join(", ")),
            ));
        }
    }
    let get = |k: &str| -> PyResult<Option<Bound<'_, PyAny>>> {
        Ok(map.get_item(k).ok().filter(|v| !v.is_none()))
    };
    let quantity: MeasuredQuantity = match get("quantity")? {
        Some(q) => q
            .extract::<String>()
            .map_err(|_| invalid(&format!("{what} quantity"), repr_of(&q), "a string"))?
            .parse()
            .py()?,
        None => {
            return Err(invalid(
                &format!("{what} quantity"),
                "missing",
                "driver, front_axle or rear_axle",
            ));
        }
    };
    let fs = get("fs")?.map(|f| f.extract::<f64>()).transpose()?;
    let text = |k: &str| -> PyResult<Option<String>> {
        get(k)?.map(|v| v.extract::<String>()).transpose()
    };
    match (get("file")?, get("values")?) {
        (Some(f), None) => {
            let path: PathBuf = f.extract()?;
            let column = text("column")?.unwrap_or_else(|| quantity.column().to_string());
            if get("source")?.is_some() {
                return Err(invalid(
                    &format!("{what} source"),
                    "given with a file",
                    "only with values (a file names itself)",
                ));
            }
            crate::convert::detach(obj.py(), move || {
                MeasuredRecord::from_csv(&path, &column, fs, quantity)
            })
            .py()
        }
        (None, Some(v)) => {
            if get("column")?.is_some() {
                return Err(invalid(
                    &format!("{what} column"),
                    "given with values",
                    "only with a file",
                ));
            }
            let fs_hz = fs.ok_or_else(|| {
                invalid(
                    &format!("{what} fs"),
                    "missing",
                    "the sample rate of the values in Hz",
                )
            })?;
            Ok(MeasuredRecord {
                quantity,
                values: vec_f64(&v, &format!("{what} values"))?,
                fs_hz,
                source: text("source")?.unwrap_or_else(|| format!("record {i}")),
            })
        }
        (Some(_), Some(_)) => Err(invalid(
            &what,
            "both file and values",
            "either a file or values",
        )),
        (None, None) => Err(invalid(
            &what,
            "neither file nor values",
            "a file or values",
        )),
    }
}

/// Compare measured records with a simulation with the settings of the `busdyn.Run` `run`
/// (`busdyn.validate` has the defaults and the documentation). Releases the GIL.
#[pyfunction]
#[pyo3(signature = (records, params, road, run))]
pub fn validate<'py>(
    py: Python<'py>,
    records: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyAny>>,
    road: Option<&Bound<'py, PyRoad>>,
    run: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    if records.is_instance_of::<PyDict>() || records.is_instance_of::<pyo3::types::PyString>() {
        return Err(invalid(
            "measured records",
            repr_of(records),
            "a list of records (dicts), not one",
        ));
    }
    let recs = records
        .try_iter()?
        .enumerate()
        .map(|(i, r)| record(i, &r?))
        .collect::<PyResult<Vec<_>>>()?;
    let p = PyParams::from_arg(params)?;
    let road = PyRoad::from_arg(road);
    let run = crate::run::run_of(run)?;
    let report = crate::convert::detach(py, move || {
        let sim = core_simulate(&p.into(), &road.profile, &run)?;
        ValidationReport::of(&road.describe(), &sim, &recs)
    })
    .py()?;
    let out = to_py(py, &report)?;
    // The PSDs as numpy arrays (the JSON's lists).
    let list = out.get_item("records")?;
    let list = list.cast::<PyList>()?;
    for (item, rec) in list.iter().zip(&report.records) {
        let psd = item.get_item("psd")?;
        let psd = psd.cast::<PyDict>()?;
        psd.set_item("freq_hz", array1(py, &rec.psd.freq_hz))?;
        psd.set_item("measured", array1(py, &rec.psd.measured))?;
        psd.set_item("simulated", array1(py, &rec.psd.simulated))?;
    }
    Ok(out)
}
