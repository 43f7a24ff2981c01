//! Time integrators (see docs/solvers.md) behind one small trait. All integrate
//! `ẋ = A x + B0 u + B1 u̇` with the piecewise-linear input of [`SampledInput`], on nalgebra
//! static matrices, with no allocation in the step loop; each hands every output sample to a
//! callback so a sweep never stores time histories.

mod dopri5;
mod exact;
mod exact_n;
mod rk4;
pub mod stability;

use std::str::FromStr;

pub use dopri5::Dopri5;
pub(crate) use exact::avx2_available;
pub use exact::{Exact, Foh, FohDiscretisation, SampleSink};
pub use exact_n::FohDynamic;
pub use rk4::Rk4;

use crate::error::{BusdynError, Result};
use crate::excitation::SampledInput;
use crate::model::{Input, Model, State};
use crate::nonlinear::NonlinearModel;

/// A right-hand side `ẋ = f(x, u, u̇)` that rk4 and dopri5 integrate: the linear [`Model`] or
/// the [`NonlinearModel`].
pub trait Dynamics {
    /// ẋ at state `x` with road input `u` (m) and its rate `u_dot` (m/s).
    fn rhs(&self, x: &State, u: &Input, u_dot: &Input) -> State;

    /// A label of the smooth piece of the right-hand side that holds at (x, u, u̇): it changes
    /// exactly where the right-hand side has a kink or a jump (contact, stops, damper kinks).
    /// The linear model has one piece.
    #[inline]
    fn regime(&self, _x: &State, _u: &Input, _u_dot: &Input) -> u64 {
        0
    }

    /// [`Dynamics::rhs`] and [`Dynamics::regime`] together (one pass over the links).
    #[inline]
    fn rhs_regime(&self, x: &State, u: &Input, u_dot: &Input) -> (State, u64) {
        (self.rhs(x, u, u_dot), self.regime(x, u, u_dot))
    }
}

impl Dynamics for Model {
    #[inline]
    fn rhs(&self, x: &State, u: &Input, u_dot: &Input) -> State {
        Model::rhs(self, x, u, u_dot)
    }
}

impl Dynamics for NonlinearModel {
    #[inline]
    fn rhs(&self, x: &State, u: &Input, u_dot: &Input) -> State {
        NonlinearModel::rhs(self, x, u, u_dot)
    }

    #[inline]
    fn regime(&self, x: &State, u: &Input, u_dot: &Input) -> u64 {
        NonlinearModel::regime(self, x, u, u_dot)
    }

    #[inline]
    fn rhs_regime(&self, x: &State, u: &Input, u_dot: &Input) -> (State, u64) {
        NonlinearModel::rhs_regime(self, x, u, u_dot)
    }
}

/// Work counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct SolverStats {
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps (adaptive methods only).
    pub rejected_steps: u64,
    /// Regime switches (contact, stops, kinks) located by dopri5 on a nonlinear model.
    pub located_events: u64,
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

/// An integrator of any [`Dynamics`], linear or nonlinear (rk4, dopri5). Its
/// [`Integrator`] on the linear model is the one blanket wrapper below.
pub trait DynamicsIntegrator {
    /// Integrate `model` from `x0` over `input`, as [`Integrator::integrate`].
    fn run<D: Dynamics + ?Sized>(
        &self,
        model: &D,
        input: &SampledInput,
        x0: &State,
        out: &mut dyn FnMut(usize, &State),
    ) -> Result<SolverStats>;
}

impl<T: DynamicsIntegrator> Integrator for T {
    fn integrate(
        &self,
        model: &Model,
        input: &SampledInput,
        x0: &State,
        out: &mut dyn FnMut(usize, &State),
    ) -> Result<SolverStats> {
        self.run(model, input, x0, out)
    }
}

/// Which integrator to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverKind {
    /// Classical fixed-step Runge–Kutta 4.
    Rk4,
    /// Dormand–Prince 5(4), adaptive, stepping to the input's kinks.
    Dopri5,
    /// Exact discretisation for piecewise-linear input (first-order hold); linear model only.
    Exact,
    /// The default: exact for the linear model, dopri5 for a nonlinear one.
    #[default]
    Auto,
}

impl SolverKind {
    /// Names accepted on the command line and in Python.
    pub const NAMES: [&'static str; 4] = ["auto", "rk4", "dopri5", "exact"];

    /// The lowercase name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rk4 => "rk4",
            Self::Dopri5 => "dopri5",
            Self::Exact => "exact",
            Self::Auto => "auto",
        }
    }

    /// The method actually used: `Auto` becomes exact for a linear model and dopri5 for a
    /// nonlinear one; the others stay.
    pub fn resolve(self, nonlinear: bool) -> Self {
        match (self, nonlinear) {
            (Self::Auto, false) => Self::Exact,
            (Self::Auto, true) => Self::Dopri5,
            (k, _) => k,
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
            "auto" => Ok(Self::Auto),
            _ => Err(BusdynError::invalid(
                "solver",
                s,
                "one of auto (exact for the linear model, dopri5 for a nonlinear one), rk4, \
                 dopri5, exact",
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
            kind: SolverKind::Auto,
            rk4_substeps: crate::defaults::RK4_SUBSTEPS,
            rtol: crate::defaults::RTOL,
            atol: crate::defaults::ATOL,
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

    /// Run the configured integrator on the linear model (`auto` is exact).
    pub fn integrate(
        &self,
        model: &Model,
        input: &SampledInput,
        x0: &State,
        out: &mut dyn FnMut(usize, &State),
    ) -> Result<SolverStats> {
        self.check_run(input)?;
        match self.kind.resolve(false) {
            SolverKind::Rk4 => {
                stability::check_rk4_step(model, self.rk4_step_s(input), "the model")?;
                Rk4 {
                    substeps: self.rk4_substeps,
                }
                .integrate(model, input, x0, out)
            }
            SolverKind::Dopri5 => Dopri5 {
                rtol: self.rtol,
                atol: self.atol,
            }
            .integrate(model, input, x0, out),
            SolverKind::Exact | SolverKind::Auto => Exact.integrate(model, input, x0, out),
        }
    }

    /// Run the configured integrator on a nonlinear model (`auto` is dopri5). The exact solver
    /// refuses a model with nonlinear features and names them; with neutral settings the model
    /// is the linear one and the exact solver runs it.
    pub fn integrate_nonlinear(
        &self,
        model: &NonlinearModel,
        input: &SampledInput,
        x0: &State,
        out: &mut dyn FnMut(usize, &State),
    ) -> Result<SolverStats> {
        self.check_run(input)?;
        let nonlinear = !model.nonlinear.is_linear();
        match self.kind.resolve(nonlinear) {
            SolverKind::Rk4 => {
                // Near static equilibrium the nonlinear model is its linearisation: a step
                // beyond that model's limit grows there whatever the stops do.
                stability::check_rk4_step(
                    &model.linear_model()?,
                    self.rk4_step_s(input),
                    "the nonlinear model's linearisation at static equilibrium",
                )?;
                Rk4 {
                    substeps: self.rk4_substeps,
                }
                .run(model, input, x0, out)
            }
            SolverKind::Dopri5 => Dopri5 {
                rtol: self.rtol,
                atol: self.atol,
            }
            .run(model, input, x0, out),
            SolverKind::Exact | SolverKind::Auto if nonlinear => Err(BusdynError::invalid(
                "solver",
                "exact",
                format!(
                    "rk4, dopri5 or auto for a nonlinear model (nonlinear features: {}); the \
                     exact solver takes the linear model only",
                    model.nonlinear.features().join(", ")
                ),
            )),
            SolverKind::Exact | SolverKind::Auto => {
                Exact.integrate(&model.linear_model()?, input, x0, out)
            }
        }
    }

    /// The RK4 step of a run on `input`: the sample interval over the substeps, s.
    pub fn rk4_step_s(&self, input: &SampledInput) -> f64 {
        input.step_s / f64::from(self.rk4_substeps.max(1))
    }

    /// Check the settings and that the input has two samples at least.
    pub(crate) fn check_run(&self, input: &SampledInput) -> Result<()> {
        self.validate()?;
        if input.len() < 2 {
            return Err(BusdynError::invalid(
                "number of time samples",
                input.len(),
                "at least 2",
            ));
        }
        Ok(())
    }
}
