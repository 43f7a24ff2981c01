//! `busdyn.simulate` and its result `busdyn.Simulation`: one run of the core's
//! [`simulate`](busdyn_core::simulate), every time history as numpy arrays named like the CLI's
//! CSV columns.

use std::sync::OnceLock;

use busdyn_core::assessment::RunMetrics;
use busdyn_core::nonlinear::NonlinearSummary;
use busdyn_core::run::{InitialState, Simulation};
use busdyn_core::solver::{SolverConfig, SolverKind};
use busdyn_core::{RunConfig, simulate_nonlinear};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{CoreResult, array1, core_err, int_in, stack_columns};
use crate::model::PyModel;
use crate::params::PyParams;
use crate::road::PyRoad;

/// The run settings of `simulate` as a core [`RunConfig`] (validated).
#[allow(clippy::too_many_arguments)]
pub fn run_config(
    speed_kmh: f64,
    duration: f64,
    dt: f64,
    solver: &str,
    initial: &str,
    substeps: &Bound<'_, PyAny>,
    rtol: f64,
    atol: f64,
    front_start: Option<f64>,
) -> PyResult<RunConfig> {
    let kind: SolverKind = solver.parse().py()?;
    let initial: InitialState = initial.parse().py()?;
    let substeps = int_in(substeps, "rk4 substeps", 1, u32::MAX.into())? as u32;
    let run = RunConfig {
        speed_kmh,
        duration_s: duration,
        dt_s: dt,
        solver: SolverConfig {
            kind,
            rk4_substeps: substeps,
            rtol,
            atol,
        },
        initial,
        front_start_m: front_start,
    };
    run.validate().py()?;
    Ok(run)
}

/// Simulate the bus (every argument explicit; `busdyn.simulate` has the defaults and the
/// documentation). Releases the GIL.
#[pyfunction]
#[pyo3(signature = (params, road, speed_kmh, duration, dt, solver, initial, substeps, rtol, atol, front_start, nonlinear = None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    py: Python<'_>,
    params: Option<&Bound<'_, PyAny>>,
    road: Option<&Bound<'_, PyRoad>>,
    speed_kmh: f64,
    duration: f64,
    dt: f64,
    solver: &str,
    initial: &str,
    substeps: &Bound<'_, PyAny>,
    rtol: f64,
    atol: f64,
    front_start: Option<f64>,
    nonlinear: Option<&Bound<'_, PyAny>>,
) -> PyResult<PySimulation> {
    let p = PyParams::from_arg(params)?;
    let nl = crate::nonlinear::nonlinear_from_arg(nonlinear)?;
    let road = PyRoad::from_arg(road);
    let run = run_config(
        speed_kmh,
        duration,
        dt,
        solver,
        initial,
        substeps,
        rtol,
        atol,
        front_start,
    )?;
    let road_description = road.describe();
    let sim = py
        .detach(move || simulate_nonlinear(&p, &nl, &road.profile, &run))
        .py()?;
    Ok(PySimulation::new(sim, road_description))
}

/// The result of `simulate`: every time history as a numpy array by CSV column name
/// (`result["acc_driver_m_s2"]`, `result.columns`), grouped 2-D views (`.state`,
/// `.acceleration`, ...), the model, the run settings, and `.metrics()`.
///
/// It behaves as a read-only mapping from column name to a fresh array copy, so
/// `pandas.DataFrame(result.to_dict())` gives the CLI's CSV table.
#[pyclass(name = "Simulation", module = "busdyn", frozen)]
pub struct PySimulation {
    /// The core result.
    pub sim: Simulation,
    /// The road's one-line description.
    pub road_description: String,
    /// The run's metrics, once computed.
    metrics: OnceLock<busdyn_core::Result<RunMetrics>>,
}

impl PySimulation {
    /// Wrap a core result.
    pub fn new(sim: Simulation, road_description: String) -> Self {
        Self {
            sim,
            road_description,
            metrics: OnceLock::new(),
        }
    }

    fn column(&self, name: &str) -> Option<&[f64]> {
        self.sim.response.column(name)
    }

    /// The core's [`RunMetrics`] of this run, computed on first use with the GIL released.
    fn run_metrics(&self, py: Python<'_>) -> PyResult<&RunMetrics> {
        // Computed outside any lock: two threads may both compute it (the same value), but
        // no thread ever waits for the cache while holding the GIL.
        if self.metrics.get().is_none() {
            let sim = &self.sim;
            let m = py.detach(|| RunMetrics::of_response(&sim.model, &sim.run, &sim.response));
            let _ = self.metrics.set(m);
        }
        let m = self.metrics.get().expect("set above");
        m.as_ref().map_err(|e| core_err(e.clone()))
    }
}

#[pymethods]
impl PySimulation {
    /// Column names in the CLI's CSV order (`t_s`, `road_front_m`, ..., `acc_driver_m_s2`, ...).
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.sim
            .response
            .columns()
            .into_iter()
            .map(|c| c.name)
            .collect()
    }

    /// Column names (as `columns`).
    fn keys(&self) -> Vec<String> {
        self.columns()
    }

    /// `(name, array)` pairs for every column.
    fn items<'py>(&self, py: Python<'py>) -> Vec<(String, Bound<'py, PyArray1<f64>>)> {
        self.sim
            .response
            .columns()
            .into_iter()
            .map(|c| (c.name, array1(py, c.values)))
            .collect()
    }

    /// Every column as a fresh array, in column order.
    fn values<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray1<f64>>> {
        self.sim
            .response
            .columns()
            .into_iter()
            .map(|c| array1(py, c.values))
            .collect()
    }

    /// Every column as a dict `{name: array}` (what `pandas.DataFrame` takes).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for c in self.sim.response.columns() {
            d.set_item(c.name, array1(py, c.values))?;
        }
        Ok(d)
    }

    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.column(name).map(|v| array1(py, v)).ok_or_else(|| {
            PyKeyError::new_err(format!(
                "no column {name:?}; the columns are {}",
                self.columns().join(", ")
            ))
        })
    }

    fn __contains__(&self, name: &Bound<'_, PyAny>) -> bool {
        name.extract::<&str>()
            .is_ok_and(|n| self.column(n).is_some())
    }

    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let names = PyList::new(py, self.columns())?;
        Ok(names.as_any().try_iter()?.into_any().unbind())
    }

    fn __len__(&self) -> usize {
        self.sim.response.columns().len()
    }

    /// Number of time samples.
    #[getter]
    fn n_samples(&self) -> usize {
        self.sim.response.len()
    }

    /// Time, s (the `t_s` column).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.sim.response.t_s)
    }

    /// State history x = [q, dq/dt], shape (n_samples, 12), in the order of `Model.dof_names()`.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let r = &self.sim.response;
        let cols: Vec<&[f64]> = r
            .displacement
            .iter()
            .chain(r.velocity.iter())
            .map(|v| v.as_slice())
            .collect();
        stack_columns(py, &cols)
    }

    /// Displacements q, shape (n_samples, 6), m (pitch in rad).
    #[getter]
    fn displacement<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        stack_vecs(py, &self.sim.response.displacement)
    }

    /// Velocities dq/dt, shape (n_samples, 6), m/s (pitch rate in rad/s).
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        stack_vecs(py, &self.sim.response.velocity)
    }

    /// Accelerations, shape (n_samples, 6), m/s^2 (pitch in rad/s^2).
    #[getter]
    fn acceleration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        stack_vecs(py, &self.sim.response.acceleration)
    }

    /// Road elevation under the (front, rear) wheel, shape (n_samples, 2), m — the input u.
    #[getter]
    fn road<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let r = &self.sim.response.road_m;
        stack_columns(py, &[&r[0], &r[1]])
    }

    /// Total tyre loads (front, rear), shape (n_samples, 2), N.
    #[getter]
    fn tyre_load<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let r = &self.sim.response.tyre_load_n;
        stack_columns(py, &[&r[0], &r[1]])
    }

    /// The driver's vertical acceleration, m/s^2 (the `acc_driver_m_s2` column).
    #[getter]
    fn acc_driver<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.sim.response.driver_acceleration())
    }

    /// Static tyre loads (front, rear), N.
    #[getter]
    fn static_loads(&self) -> (f64, f64) {
        let s = self.sim.model.static_loads;
        (s[0], s[1])
    }

    /// The parameters of the run.
    #[getter]
    fn params(&self) -> PyParams {
        PyParams {
            inner: self.sim.model.params,
        }
    }

    /// The assembled model of the run.
    #[getter]
    fn model(&self) -> PyModel {
        PyModel {
            inner: self.sim.model.clone(),
        }
    }

    /// Forward speed, km/h.
    #[getter]
    fn speed_kmh(&self) -> f64 {
        self.sim.run.speed_kmh
    }

    /// Duration, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.sim.run.duration_s
    }

    /// Output step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.sim.run.dt_s
    }

    /// Sample rate 1/dt, Hz.
    #[getter]
    fn fs(&self) -> f64 {
        1.0 / self.sim.run.dt_s
    }

    /// The method that integrated the run (`exact`, `rk4` or `dopri5`; `auto` resolved).
    #[getter]
    fn solver(&self) -> &'static str {
        self.sim.solver_used().name()
    }

    /// The initial state (`zero` or `equilibrium`).
    #[getter]
    fn initial(&self) -> &'static str {
        self.sim.run.initial.name()
    }

    /// Solver work counters: `rhs_evaluations`, `accepted_steps`, `rejected_steps`.
    #[getter]
    fn solver_stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.sim.solver_stats;
        let d = PyDict::new(py);
        d.set_item("rhs_evaluations", s.rhs_evaluations)?;
        d.set_item("accepted_steps", s.accepted_steps)?;
        d.set_item("rejected_steps", s.rejected_steps)?;
        Ok(d)
    }

    /// The run's metrics, exactly as `busdyn simulate --metrics-json` writes them under
    /// `"metrics"`: `comfort` (ISO 2631-1 evaluation of the driver's vertical acceleration, Wk),
    /// Table 3 statistics of the driver and axle accelerations, `front_axle_load` /
    /// `rear_axle_load` (DLC, crest factor, Eisenmann's factor, mean (Z/Z_st)^4, lift-off
    /// fraction, ...), `spatial_damage_95` and the driver-seat contact figures. Computed once.
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let m = self.run_metrics(py)?;
        crate::metrics::to_py(py, m)
    }

    /// What only a nonlinear run has (what `busdyn simulate --metrics-json` writes under
    /// `"nonlinear"`): `features`, `events` (lift-offs, airborne fractions, seat separations,
    /// stop impacts), and per axle (`front`, `rear`) the damper force extremes and r.m.s. (N)
    /// and the largest extension and compression (m). None for a linear run.
    fn nonlinear_summary<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        NonlinearSummary::of(&self.sim)
            .map(|s| crate::metrics::to_py(py, &s))
            .transpose()
    }

    /// Warnings a user must see (tyre or seat contact lost, so the linear model is invalid;
    /// ISO 2631-1 indicators that the basic method is not enough), as the CLI prints them.
    fn warnings(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        Ok(self.run_metrics(py)?.warnings())
    }

    /// The road's one-line description (names the synthetic default road as such).
    #[getter]
    fn road_description(&self) -> String {
        self.road_description.clone()
    }

    fn __repr__(&self) -> String {
        let r = &self.sim.run;
        format!(
            "busdyn.Simulation({} km/h, {} s, dt {} s, {} samples, solver {}, road: {})",
            r.speed_kmh,
            r.duration_s,
            r.dt_s,
            self.sim.response.len(),
            r.solver.kind,
            self.road_description
        )
    }
}

/// Stack whole columns (one `Vec` per column) into a 2-D array.
fn stack_vecs<'py>(py: Python<'py>, cols: &[Vec<f64>]) -> Bound<'py, PyArray2<f64>> {
    let refs: Vec<&[f64]> = cols.iter().map(Vec::as_slice).collect();
    stack_columns(py, &refs)
}
