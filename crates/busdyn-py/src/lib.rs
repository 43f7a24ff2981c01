//! `busdyn._core`: the Python extension module of busdyn (PyO3 + numpy). It only translates
//! between Python objects and busdyn-core types; every number comes from busdyn-core, so Python
//! and the `busdyn` command line give identical results for identical inputs.
//!
//! The public Python API is `python/busdyn/` (which supplies keyword defaults from
//! [`busdyn_core::defaults`] via `DEFAULTS`); the typed contract of this module is
//! `python/busdyn/_core.pyi`, checked by `mypy.stubtest`.

mod assess;
mod cli;
mod convert;
mod freq;
mod metrics;
mod model;
mod nonlinear;
mod params;
mod report;
mod road;
mod run;
mod simulate;
mod sweep;
mod validate;

use busdyn_core::defaults as d;
use pyo3::prelude::*;
use pyo3::types::PyDict;

// Every run allocates megabytes of time histories; mimalloc keeps freed pages instead of
// handing them back to the OS and faulting them in again on the next run.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The core's defaults, for the Python signatures.
fn defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let m = PyDict::new(py);
    m.set_item("speed_kmh", d::SPEED_KMH)?;
    m.set_item("duration_s", d::DURATION_S)?;
    m.set_item("dt_s", d::DT_S)?;
    m.set_item("solver", busdyn_core::SolverKind::default().name())?;
    m.set_item("initial", busdyn_core::InitialState::default().name())?;
    m.set_item("rk4_substeps", d::RK4_SUBSTEPS)?;
    m.set_item("rtol", d::RTOL)?;
    m.set_item("atol", d::ATOL)?;
    m.set_item("road_seed", d::ROAD_SEED)?;
    m.set_item("max_seed", d::MAX_SEED)?;
    m.set_item("road_length_m", d::ROAD_LENGTH_M)?;
    m.set_item("road_spacing_m", d::ROAD_SPACING_M)?;
    m.set_item("waviness", d::WAVINESS)?;
    m.set_item("n_min_cycles_m", d::N_MIN_CYCLES_M)?;
    m.set_item("n_max_cycles_m", d::N_MAX_CYCLES_M)?;
    m.set_item("bump_length_m", d::BUMP_LENGTH_M)?;
    m.set_item("bump_at_m", d::BUMP_AT_M)?;
    m.set_item("bandpass_short_m", d::BANDPASS_M.0)?;
    m.set_item("bandpass_long_m", d::BANDPASS_M.1)?;
    m.set_item("road_tracks", d::ROAD_TRACKS)?;
    m.set_item("track_width_m", d::TRACK_WIDTH_M)?;
    m.set_item("butterworth_order", d::BUTTERWORTH_ORDER)?;
    m.set_item(
        "max_butterworth_order",
        busdyn_core::road::MAX_BUTTERWORTH_ORDER,
    )?;
    m.set_item("sweep_steps", d::SWEEP_STEPS)?;
    m.set_item("report_file", d::REPORT_FILE)?;
    m.set_item("max_threads", d::MAX_THREADS)?;
    let (f_lo, f_hi, n_frf) = busdyn_core::freq::frf::DEFAULT_FRF_BAND_HZ;
    m.set_item("frf_f_min_hz", f_lo)?;
    m.set_item("frf_f_max_hz", f_hi)?;
    m.set_item("frf_points", n_frf)?;
    m.set_item(
        "dlc_tolerance_pct",
        busdyn_core::recommend::RecommendRule::default().dlc_tolerance_pct,
    )?;
    Ok(m)
}

/// The extension module `busdyn._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DEFAULTS", defaults(py)?)?;
    m.add("DEFAULT_ROAD_LABEL", busdyn_core::road::DEFAULT_ROAD_LABEL)?;
    m.add("SOLVERS", busdyn_core::solver::SolverKind::NAMES.to_vec())?;
    m.add_class::<params::PyParams>()?;
    m.add_class::<road::PyRoad>()?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<simulate::PySimulation>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(run::check_run, m)?)?;
    metrics::register(m)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_axis_names, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_size, m)?)?;
    m.add_function(wrap_pyfunction!(validate::validate, m)?)?;
    m.add(
        "MEASURED_QUANTITIES",
        busdyn_core::record_comparison::MeasuredQuantity::NAMES.to_vec(),
    )?;
    m.add(
        "FILTER_KINDS",
        busdyn_core::road::ProfileFilter::KINDS.to_vec(),
    )?;
    m.add_function(wrap_pyfunction!(cli::cli_main, m)?)?;
    m.add_function(wrap_pyfunction!(assess::assess, m)?)?;
    m.add_function(wrap_pyfunction!(assess::assess_example, m)?)?;
    nonlinear::register(m)?;
    m.add_function(wrap_pyfunction!(freq::modes, m)?)?;
    m.add_function(wrap_pyfunction!(freq::frf, m)?)?;
    m.add_function(wrap_pyfunction!(freq::spectral, m)?)?;
    m.add_function(wrap_pyfunction!(freq::fit_road, m)?)?;
    m.add_function(wrap_pyfunction!(freq::spectral_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(freq::recommend, m)?)?;
    m.add_function(wrap_pyfunction!(freq::sweep_method, m)?)?;
    m.add_function(wrap_pyfunction!(report::report, m)?)?;
    Ok(())
}
