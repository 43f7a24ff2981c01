//! `busdyn.simulate` and its result `busdyn.Simulation`: one run of the core's
//! [`simulate`](busdyn_core::simulate), every time history as numpy arrays named like the CLI's
//! CSV columns.

use std::sync::OnceLock;

use busdyn_core::model::NQ;
use busdyn_core::run::NonlinearSummary;
use busdyn_core::run::{Integrated, Simulation};
use busdyn_core::run_metrics::RunMetrics;
use busdyn_core::{Vehicle, integrate};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{CoreResult, array1, core_err, stack_columns};
use crate::model::PyModel;
use crate::params::PyParams;
use crate::road::PyRoad;

/// Simulate the bus with the run settings of the `busdyn.Run` `run` (`busdyn.simulate` has
/// the defaults and the documentation). Releases the GIL.
#[pyfunction]
#[pyo3(signature = (params, road, run, nonlinear = None))]
pub fn simulate(
    py: Python<'_>,
    params: Option<&Bound<'_, PyAny>>,
    road: Option<&Bound<'_, PyRoad>>,
    run: &Bound<'_, PyAny>,
    nonlinear: Option<&Bound<'_, PyAny>>,
) -> PyResult<PySimulation> {
    let p = PyParams::from_arg(params)?;
    let nl = crate::nonlinear::nonlinear_from_arg(nonlinear)?;
    let road = PyRoad::from_arg(road);
    let run = crate::run::run_of(run)?;
    let road_description = road.describe();
    let run = crate::convert::detach(py, move || {
        integrate(
            &Vehicle {
                params: p,
                nonlinear: nl,
            },
            &road.profile,
            &run,
        )
    })
    .py()?;
    Ok(PySimulation::new(run, road_description))
}

/// The result of `simulate`: every time history as a numpy array by CSV column name
/// (`result["acc_driver_m_s2"]`, `result.columns`), grouped 2-D views (`.state`,
/// `.acceleration`, ...), the model, the run settings, and `.metrics()`.
///
/// It behaves as a read-only mapping from column name to a fresh array copy, so
/// `pandas.DataFrame(result.to_dict())` gives the CLI's CSV table.
///
/// Lazy: `simulate` only integrates; the state, time and road views come straight from the
/// integration, and the derived outputs (accelerations, loads, deflections, forces, energy)
/// and the metrics are computed once, on first use, with the GIL released.
#[pyclass(name = "Simulation", module = "busdyn", frozen)]
pub struct PySimulation {
    /// The integrated run.
    run: Integrated,
    /// The road's one-line description.
    pub road_description: String,
    /// Every output of the run, once one is asked for.
    sim: OnceLock<Simulation>,
    /// The run's metrics, once computed.
    metrics: OnceLock<busdyn_core::Result<RunMetrics>>,
}

impl PySimulation {
    /// Wrap an integrated run.
    pub fn new(run: Integrated, road_description: String) -> Self {
        Self {
            run,
            road_description,
            sim: OnceLock::new(),
            metrics: OnceLock::new(),
        }
    }

    /// Every output of the run, computed on first use with the GIL released.
    fn sim(&self, py: Python<'_>) -> &Simulation {
        // Computed outside any lock: two threads may both compute it (the same value), but
        // no thread ever waits for the cache while holding the GIL.
        if self.sim.get().is_none() {
            let s = py.detach(|| self.run.simulation());
            let _ = self.sim.set(s);
        }
        self.sim.get().expect("set above")
    }

    fn column(&self, py: Python<'_>, name: &str) -> Option<&[f64]> {
        self.sim(py).response.column(name)
    }

    /// Components `offset..offset + k` of every state as an (n_samples, k) array.
    fn states<'py>(&self, py: Python<'py>, offset: usize, k: usize) -> Bound<'py, PyArray2<f64>> {
        let x = &self.run.states;
        Array2::from_shape_fn((x.len(), k), |(i, j)| x[i][offset + j]).into_pyarray(py)
    }

    /// The core's [`RunMetrics`] of this run, computed on first use with the GIL released.
    fn run_metrics(&self, py: Python<'_>) -> PyResult<&RunMetrics> {
        if self.metrics.get().is_none() {
            let sim = self.sim(py);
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
    fn columns(&self, py: Python<'_>) -> Vec<String> {
        self.sim(py)
            .response
            .columns()
            .into_iter()
            .map(|c| c.name)
            .collect()
    }

    /// Column names (as `columns`).
    fn keys(&self, py: Python<'_>) -> Vec<String> {
        self.columns(py)
    }

    /// `(name, array)` pairs for every column.
    fn items<'py>(&self, py: Python<'py>) -> Vec<(String, Bound<'py, PyArray1<f64>>)> {
        self.sim(py)
            .response
            .columns()
            .into_iter()
            .map(|c| (c.name, array1(py, c.values)))
            .collect()
    }

    /// Every column as a fresh array, in column order.
    fn values<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray1<f64>>> {
        self.sim(py)
            .response
            .columns()
            .into_iter()
            .map(|c| array1(py, c.values))
            .collect()
    }

    /// Every column as a dict `{name: array}` (what `pandas.DataFrame` takes).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for c in self.sim(py).response.columns() {
            d.set_item(c.name, array1(py, c.values))?;
        }
        Ok(d)
    }

    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.column(py, name).map(|v| array1(py, v)).ok_or_else(|| {
            PyKeyError::new_err(format!(
                "no column {name:?}; the columns are {}",
                self.columns(py).join(", ")
            ))
        })
    }

    fn __contains__(&self, py: Python<'_>, name: &Bound<'_, PyAny>) -> bool {
        name.extract::<&str>()
            .is_ok_and(|n| self.column(py, n).is_some())
    }

    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let names = PyList::new(py, self.columns(py))?;
        Ok(names.as_any().try_iter()?.into_any().unbind())
    }

    fn __len__(&self, py: Python<'_>) -> usize {
        self.sim(py).response.columns().len()
    }

    /// Number of time samples.
    #[getter]
    fn n_samples(&self) -> usize {
        self.run.states.len()
    }

    /// Time, s (the `t_s` column).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let h = self.run.input.step_s;
        let t: Vec<f64> = (0..self.run.states.len()).map(|k| k as f64 * h).collect();
        array1(py, &t)
    }

    /// State history x = [q, dq/dt], shape (n_samples, 12), in the order of `Model.dof_names()`.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.states(py, 0, 2 * NQ)
    }

    /// Displacements q, shape (n_samples, 6), m (pitch in rad).
    #[getter]
    fn displacement<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.states(py, 0, NQ)
    }

    /// Velocities dq/dt, shape (n_samples, 6), m/s (pitch rate in rad/s).
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.states(py, NQ, NQ)
    }

    /// Accelerations, shape (n_samples, 6), m/s^2 (pitch in rad/s^2).
    #[getter]
    fn acceleration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        stack_vecs(py, &self.sim(py).response.acceleration)
    }

    /// Road elevation under the (front, rear) wheel, shape (n_samples, 2), m — the input u,
    /// referred to the road under the rear wheel at t = 0 (`metrics()["road"]` has the datum).
    #[getter]
    fn road<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let u = &self.run.input.samples[..self.run.states.len()];
        Array2::from_shape_fn((u.len(), 2), |(i, j)| u[i][j]).into_pyarray(py)
    }

    /// Total tyre loads (front, rear), shape (n_samples, 2), N.
    #[getter]
    fn tyre_load<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let r = &self.sim(py).response.tyre_load_n;
        stack_columns(py, &[&r[0], &r[1]])
    }

    /// The driver's vertical acceleration, m/s^2 (the `acc_driver_m_s2` column).
    #[getter]
    fn acc_driver<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.sim(py).response.driver_acceleration())
    }

    /// Static tyre loads (front, rear), N.
    #[getter]
    fn static_loads(&self) -> (f64, f64) {
        let s = self.run.model.static_loads;
        (s[0], s[1])
    }

    /// The parameters of the run.
    #[getter]
    fn params(&self) -> PyParams {
        PyParams {
            inner: self.run.model.params,
        }
    }

    /// The assembled model of the run.
    #[getter]
    fn model(&self) -> PyModel {
        PyModel {
            inner: self.run.model.clone(),
        }
    }

    /// Forward speed, km/h.
    #[getter]
    fn speed_kmh(&self) -> f64 {
        self.run.run.speed_kmh
    }

    /// Duration, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.run.run.duration_s
    }

    /// Output step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.run.run.dt_s
    }

    /// Sample rate 1/dt, Hz.
    #[getter]
    fn fs(&self) -> f64 {
        1.0 / self.run.run.dt_s
    }

    /// The method that integrated the run (`exact`, `rk4` or `dopri5`; `auto` resolved).
    #[getter]
    fn solver(&self) -> &'static str {
        self.run.solver_used().name()
    }

    /// The initial state (`zero` or `equilibrium`).
    #[getter]
    fn initial(&self) -> &'static str {
        self.run.run.initial.name()
    }

    /// Solver work counters: `rhs_evaluations`, `accepted_steps`, `rejected_steps`.
    #[getter]
    fn solver_stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.run.solver_stats;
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
        NonlinearSummary::of(self.sim(py))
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
        let r = &self.run.run;
        format!(
            "busdyn.Simulation({} km/h, {} s, dt {} s, {} samples, solver {}, road: {})",
            r.speed_kmh,
            r.duration_s,
            r.dt_s,
            self.run.states.len(),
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
