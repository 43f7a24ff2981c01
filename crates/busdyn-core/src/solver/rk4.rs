use super::{Dynamics, DynamicsIntegrator, SolverStats};
use crate::error::Result;
use crate::excitation::SampledInput;
use crate::model::State;

/// Classical fixed-step RK4 with `substeps` steps per input interval. Within an interval the
/// input is linear (its rate constant), so the method keeps its 4th order; kinks fall on step
/// boundaries.
#[derive(Debug, Clone, Copy)]
pub struct Rk4 {
    /// Steps per input interval (≥ 1).
    pub substeps: u32,
}

impl DynamicsIntegrator for Rk4 {
    fn run<D: Dynamics + ?Sized>(
        &self,
        model: &D,
        input: &SampledInput,
        x0: &State,
        out: &mut dyn FnMut(usize, &State),
    ) -> Result<SolverStats> {
        let n = input.len();
        let m = self.substeps.max(1);
        let h = input.step_s / m as f64;
        let mut x = *x0;
        out(0, &x);
        for k in 0..n - 1 {
            // An interval is `m` steps of four evaluations: a check each costs nothing.
            crate::cancel::check("rk4 integration")?;
            let u0 = input.samples[k];
            let r = input.rate(k);
            for j in 0..m {
                let tau = j as f64 * h;
                let ua = u0 + r * tau;
                let um = u0 + r * (tau + 0.5 * h);
                let ub = u0 + r * (tau + h);
                let k1 = model.rhs(&x, &ua, &r);
                let k2 = model.rhs(&(x + k1 * (0.5 * h)), &um, &r);
                let k3 = model.rhs(&(x + k2 * (0.5 * h)), &um, &r);
                let k4 = model.rhs(&(x + k3 * h), &ub, &r);
                x += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
            }
            out(k + 1, &x);
        }
        let steps = (n as u64 - 1) * m as u64;
        Ok(SolverStats {
            rhs_evaluations: 4 * steps,
            accepted_steps: steps,
            rejected_steps: 0,
            located_events: 0,
        })
    }
}
