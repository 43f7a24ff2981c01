//! `busdyn.Model`: the assembled linear model of one parameter set (core [`Model`]):
//! M, C, K, the state space ẋ = A x + B0 u + B1 u̇, static loads and modal figures.

use busdyn_core::model::{Model, dof};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::convert::{CoreResult, matrix};
use crate::params::PyParams;

/// The 6-DoF in-plane bus model of one parameter set. Coordinates
/// `q = [z_d, z_s, z, theta, z_fa, z_ra]` (driver, seat, body CG, pitch, front axle, rear axle),
/// state `x = [q, dq/dt]` (12), inputs `u = [zeta_front, zeta_rear]` (road under each wheel);
/// `dx/dt = A x + B0 u + B1 du/dt`.
#[pyclass(name = "Model", module = "busdyn", frozen)]
pub struct PyModel {
    /// The core model.
    pub inner: Model,
}

#[pymethods]
impl PyModel {
    /// Assemble the model of `params` (IK-301 if None; a dict is a set of overrides on IK-301).
    #[new]
    #[pyo3(signature = (params = None))]
    fn py_new(params: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let p = PyParams::from_arg(params)?;
        Ok(Self {
            inner: Model::new(&p).py()?,
        })
    }

    /// The parameters the model was built from.
    #[getter]
    fn params(&self) -> PyParams {
        PyParams {
            inner: self.inner.params,
        }
    }

    /// State matrix A (12 x 12), 1/s.
    #[getter(A)]
    fn a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.inner.a)
    }

    /// Input matrix of the road elevation, B0 (12 x 2).
    #[getter(B0)]
    fn b0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.inner.b0)
    }

    /// Input matrix of the road elevation rate, B1 (12 x 2).
    #[getter(B1)]
    fn b1<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.inner.b1)
    }

    /// Mass matrix M = diag(m_d, m_s, m, J_y, m_fa, m_ra) (6 x 6).
    #[getter]
    fn mass<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.inner.mass)
    }

    /// Stiffness matrix K (6 x 6), N/m.
    #[getter]
    fn stiffness<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.inner.stiffness)
    }

    /// Damping matrix C (6 x 6), N s/m.
    #[getter]
    fn damping<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.inner.damping)
    }

    /// Generalised force per unit road elevation F_k (6 x 2), N/m.
    #[getter]
    fn input_stiffness<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.inner.input_stiffness)
    }

    /// Generalised force per unit road rate F_c (6 x 2), N s/m.
    #[getter]
    fn input_damping<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.inner.input_damping)
    }

    /// Static tyre loads (front, rear), N.
    #[getter]
    fn static_loads(&self) -> (f64, f64) {
        (self.inner.static_loads[0], self.inner.static_loads[1])
    }

    /// Names of the coordinates q, in order.
    #[staticmethod]
    fn dof_names() -> Vec<&'static str> {
        dof::NAMES.to_vec()
    }

    /// Undamped natural frequencies from K phi = omega^2 M phi, ascending, Hz (6).
    fn natural_frequencies_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.natural_frequencies_hz())
    }

    /// Eigenvalues of A, 1/s, complex (12), sorted by real then imaginary part.
    fn eigenvalues<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<numpy::Complex64>> {
        let ev: Vec<numpy::Complex64> = self
            .inner
            .eigenvalues()
            .into_iter()
            .map(|c| numpy::Complex64::new(c.re, c.im))
            .collect();
        PyArray1::from_vec(py, ev)
    }

    /// Static deflection q (6) for a constant road lift (front, rear), m: K q = F_k u.
    fn static_deflection<'py>(
        &self,
        py: Python<'py>,
        front: f64,
        rear: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self
            .inner
            .static_deflection(&busdyn_core::model::Input::new(front, rear))
            .py()?;
        Ok(PyArray1::from_slice(py, q.as_slice()))
    }

    fn __repr__(&self) -> String {
        let f = self.inner.natural_frequencies_hz();
        format!(
            "busdyn.Model(natural frequencies {} Hz, static loads {:.1} N / {:.1} N)",
            f.iter()
                .map(|x| format!("{x:.3}"))
                .collect::<Vec<_>>()
                .join(", "),
            self.inner.static_loads[0],
            self.inner.static_loads[1]
        )
    }
}
