//! Time integrators (DESIGN.md §4) behind one small trait. All integrate
//! `ẋ = A x + B0 u + B1 u̇` with the piecewise-linear input of [`SampledInput`], on nalgebra
//! static matrices, with no allocation in the step loop; each hands every output sample to a
//! callback so a sweep never stores time histories.

mod dopri5;
mod exact;
mod rk4;

use std::str::FromStr;

pub use dopri5::Dopri5;
pub use exact::{Exact, Foh, FohDiscretisation};
pub use rk4::Rk4;

use crate::error::{BusdynError, Result};
use crate::excitation::SampledInput;
use crate::model::{Model, State};

/// Work counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct SolverStats {
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps (adaptive methods only).
    pub rejected_steps: u64,
}

/// An integrator of the linear bus model.
pub trait Integrator {
    /// Integrate from `x0` at t = 0 over every sample of `input`, calling `out(k, &x_k)` for each
    /// output sample k = 0, 1, …, every `input.len() − 1` steps (output step = input step).
    fn integrate(
        &self,
        model: &Model,
        input: &SampledInput,
        x0: &State,
        out: &mut dyn FnMut(usize, &State),
    ) -> Result<SolverStats>;
}

/// Which integrator to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverKind {
    /// Classical fixed-step Runge–Kutta 4.
    Rk4,
    /// Dormand–Prince 5(4), adaptive, stepping to the input's kinks.
    Dopri5,
    /// Exact discretisation for piecewise-linear input (first-order hold); the default.
    #[default]
    Exact,
}

impl SolverKind {
    /// Names accepted on the command line and in Python.
    pub const NAMES: [&'static str; 3] = ["rk4", "dopri5", "exact"];

    /// The lowercase name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rk4 => "rk4",
            Self::Dopri5 => "dopri5",
            Self::Exact => "exact",
        }
    }
}

impl FromStr for SolverKind {
    type Err = BusdynError;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "rk4" => Ok(Self::Rk4),
            "dopri5" | "ode45" => Ok(Self::Dopri5),
            "exact" | "foh" => Ok(Self::Exact),
            _ => Err(BusdynError::invalid(
                "solver",
                s,
                "one of rk4, dopri5, exact",
            )),
        }
    }
}

impl std::fmt::Display for SolverKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Solver settings: the method and its accuracy controls.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverConfig {
    /// The method.
    pub kind: SolverKind,
    /// RK4 substeps per input/output step (≥ 1).
    pub rk4_substeps: u32,
    /// dopri5 relative tolerance.
    pub rtol: f64,
    /// dopri5 absolute tolerance (state units: m, rad, m/s, rad/s).
    pub atol: f64,
}

impl Default for SolverConfig {
    fn default() -> Self {
        Self {
            kind: SolverKind::Exact,
            rk4_substeps: 1,
            rtol: 1e-8,
            atol: 1e-10,
        }
    }
}

impl SolverConfig {
    /// The default settings for `kind`.
    pub fn of(kind: SolverKind) -> Self {
        Self {
            kind,
            ..Self::default()
        }
    }

    /// Check the settings.
    pub fn validate(&self) -> Result<()> {
        if self.rk4_substeps == 0 {
            return Err(BusdynError::invalid("rk4 substeps", 0, "at least 1"));
        }
        if !(self.rtol.is_finite() && self.rtol > 0.0 && self.rtol < 1.0) {
            return Err(BusdynError::invalid(
                "rtol",
                self.rtol,
                "a number in (0, 1)",
            ));
        }
        if !(self.atol.is_finite() && self.atol > 0.0 && self.atol <= 1.0) {
            // States are displacements (m, rad) and velocities: an atol above 1 turns error
            // control off without saying so.
            return Err(BusdynError::invalid(
                "atol",
                self.atol,
                "a number in (0, 1] (state units: m, rad, m/s, rad/s)",
            ));
        }
        Ok(())
    }

    /// Run the configured integrator.
    pub fn integrate(
        &self,
        model: &Model,
        input: &SampledInput,
        x0: &State,
        out: &mut dyn FnMut(usize, &State),
    ) -> Result<SolverStats> {
        self.validate()?;
        if input.len() < 2 {
            return Err(BusdynError::invalid(
                "number of time samples",
                input.len(),
                "at least 2",
            ));
        }
        match self.kind {
            SolverKind::Rk4 => Rk4 {
                substeps: self.rk4_substeps,
            }
            .integrate(model, input, x0, out),
            SolverKind::Dopri5 => Dopri5 {
                rtol: self.rtol,
                atol: self.atol,
            }
            .integrate(model, input, x0, out),
            SolverKind::Exact => Exact.integrate(model, input, x0, out),
        }
    }
}
