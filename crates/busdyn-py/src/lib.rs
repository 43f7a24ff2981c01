//! `busdyn._core`: the Python extension module of busdyn (PyO3 + numpy). It only translates
//! between Python objects and busdyn-core types; every number comes from busdyn-core, so Python
//! and the `busdyn` command line give identical results for identical inputs.
//!
//! The public Python API is re-exported by `python/busdyn/__init__.py`; its typed contract is
//! `python/busdyn/_core.pyi`.

#![warn(missing_docs)]

mod convert;
mod metrics;
mod model;
mod params;
mod road;
mod simulate;
mod sweep;

use pyo3::prelude::*;

pub use convert::BusdynError;

// Every run allocates megabytes of time histories; mimalloc keeps freed pages instead of
// handing them back to the OS and faulting them in again on the next run.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The extension module `busdyn._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("BusdynError", py.get_type::<BusdynError>())?;
    m.add("DEFAULT_ROAD_LABEL", busdyn_core::road::DEFAULT_ROAD_LABEL)?;
    m.add("SOLVERS", busdyn_core::solver::SolverKind::NAMES.to_vec())?;
    m.add_class::<params::PyParams>()?;
    m.add_class::<road::PyRoad>()?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<simulate::PySimulation>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    metrics::register(m)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_axis_names, m)?)?;
    Ok(())
}
