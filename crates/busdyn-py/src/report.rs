//! `busdyn.report`: the study report of busdyn-report (the CLI's `busdyn report`) written to a
//! path, with a summary of what it holds returned as a dict.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use busdyn_core::sweep::{MAX_THREADS, SweepControl, resolve_threads};
use busdyn_report::{Provenance, Study, build_report};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{CoreResult, int_in, interruptible};
use crate::params::PyParams;
use crate::road::PyRoad;
use crate::sweep::axes_from;

/// Build the report (every argument explicit; `busdyn.report` has the defaults and the
/// documentation), write it to `path` and return `{path, bytes, sweep_cases, figures, tables,
/// warnings}`. Releases the GIL; Ctrl-C stops it with `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (path, command, vary, params, road, run, steps, threads))]
#[allow(clippy::too_many_arguments)]
pub fn report<'py>(
    py: Python<'py>,
    path: PathBuf,
    command: &str,
    vary: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
    road: Option<&Bound<'py, PyRoad>>,
    run: &Bound<'py, PyAny>,
    steps: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let threads = match threads.filter(|t| !t.is_none()) {
        None => resolve_threads(None).py()?,
        Some(t) => int_in(t, "threads", 1, MAX_THREADS as i64)? as usize,
    };
    let road_files = PyRoad::files_of(road);
    let study = Study {
        params: PyParams::from_arg(params)?,
        road: PyRoad::from_arg(road),
        run: crate::run::run_of(run)?,
        axes: axes_from(vary, steps)?,
        threads,
    };
    let prov = Provenance::now(command);
    let cancel = AtomicBool::new(false);
    let control = SweepControl {
        progress: None,
        cancel: Some(&cancel),
    };
    let (result, signal) = interruptible(
        py,
        || cancel.store(true, Ordering::SeqCst),
        || build_report(&study, &prov, control),
    )?;
    if let Some(e) = signal {
        return Err(e);
    }
    let rep = result.py()?;
    crate::convert::write_output(&path, &road_files, rep.html.as_bytes())?;
    let out = PyDict::new(py);
    out.set_item("path", path.display().to_string())?;
    out.set_item("bytes", rep.html.len())?;
    out.set_item("sweep_cases", rep.sweep_cases)?;
    out.set_item("figures", rep.figures)?;
    out.set_item("tables", rep.tables)?;
    out.set_item("warnings", rep.warnings)?;
    Ok(out)
}
