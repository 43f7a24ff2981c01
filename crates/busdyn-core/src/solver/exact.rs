use nalgebra::SMatrix;

use super::{Integrator, SolverStats};
use crate::error::{BusdynError, Result};
use crate::excitation::SampledInput;
use crate::model::{Mat12, Mat12x2, Model, NU, NX, State};

/// The exact discretisation of `ẋ = A x + B0 u + B1 u̇` for piecewise-linear u with kinks on
/// the sample grid (reference/solvers.md §3).
///
/// The rate term is removed by the change of state `x̃ = x − B1 u`, which gives
/// `ẋ̃ = A x̃ + (B0 + A B1) u`; its first-order-hold recurrence
/// `x̃_{k+1} = Φ x̃_k + (Γ0 − Γ1) u_k + Γ1 u_{k+1}` is exact at the samples. Φ, Γ0 and Γ1 come
/// from one 16×16 matrix exponential (Van Loan's block method), which also covers a singular A.
#[derive(Debug, Clone, Copy)]
pub struct Exact;

/// Φ = e^{Ah} and the FOH input matrices for one model and one step h.
#[derive(Debug, Clone, Copy)]
pub struct FohDiscretisation {
    /// Step h, s.
    pub step_s: f64,
    /// State transition Φ = e^{Ah}.
    pub phi: Mat12,
    /// Γ0 − Γ1, multiplies u_k.
    pub gamma_now: Mat12x2,
    /// Γ1, multiplies u_{k+1}.
    pub gamma_next: Mat12x2,
    /// B1, the map between the physical and the shifted state.
    pub b1: Mat12x2,
}

impl FohDiscretisation {
    /// Discretise `model` at step `h` (one matrix exponential; compute once per parameter set).
    pub fn new(model: &Model, step_s: f64) -> Result<Self> {
        if !(step_s.is_finite() && step_s > 0.0) {
            return Err(BusdynError::invalid("time step (s)", step_s, "a positive finite step"));
        }
        const NB: usize = NX + 2 * NU;
        let b_shift = model.b0 + model.a * model.b1;
        let mut blk = SMatrix::<f64, NB, NB>::zeros();
        blk.fixed_view_mut::<NX, NX>(0, 0).copy_from(&(model.a * step_s));
        blk.fixed_view_mut::<NX, NU>(0, NX).copy_from(&(b_shift * step_s));
        blk.fixed_view_mut::<NU, NU>(NX, NX + NU).copy_from(&SMatrix::<f64, NU, NU>::identity());
        let e = blk.exp();
        if e.iter().any(|v| !v.is_finite()) {
            return Err(BusdynError::Numerical { what: "matrix exponential".into(), message: format!("non-finite result for step {step_s} s") });
        }
        let phi: Mat12 = e.fixed_view::<NX, NX>(0, 0).into_owned();
        let gamma0: Mat12x2 = e.fixed_view::<NX, NU>(0, NX).into_owned();
        let gamma1: Mat12x2 = e.fixed_view::<NX, NU>(0, NX + NU).into_owned();
        Ok(Self { step_s, phi, gamma_now: gamma0 - gamma1, gamma_next: gamma1, b1: model.b1 })
    }

    /// Run the recurrence over `input` (whose step must equal this discretisation's).
    pub fn run(&self, input: &SampledInput, x0: &State, out: &mut dyn FnMut(usize, &State)) -> Result<SolverStats> {
        let rel = (input.step_s - self.step_s).abs() / self.step_s;
        if rel > 1e-12 {
            return Err(BusdynError::invalid("input step (s)", input.step_s, format!("equal to the discretisation step {} s", self.step_s)));
        }
        let u = &input.samples;
        let mut xs = x0 - self.b1 * u[0];
        out(0, x0);
        for k in 0..u.len() - 1 {
            xs = self.phi * xs + self.gamma_now * u[k] + self.gamma_next * u[k + 1];
            let x = xs + self.b1 * u[k + 1];
            out(k + 1, &x);
        }
        let steps = (u.len() - 1) as u64;
        Ok(SolverStats { rhs_evaluations: 0, accepted_steps: steps, rejected_steps: 0 })
    }
}

impl Integrator for Exact {
    fn integrate(&self, model: &Model, input: &SampledInput, x0: &State, out: &mut dyn FnMut(usize, &State)) -> Result<SolverStats> {
        FohDiscretisation::new(model, input.step_s)?.run(input, x0, out)
    }
}
