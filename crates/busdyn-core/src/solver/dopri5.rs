use super::{Integrator, SolverStats};
use crate::error::{BusdynError, Result};
use crate::excitation::SampledInput;
use crate::model::{Model, NX, State};

/// Dormand–Prince 5(4) with adaptive steps and error control `rtol`/`atol` (as MATLAB's ode45).
///
/// Every sample of the input is a kink (the rate jumps there), so steps never cross a sample:
/// each input interval is integrated on its own with the step size carried over, and the
/// first-same-as-last stage is recomputed after a kink. Smooth intervals need no rejected steps;
/// stepping across kinks instead makes the controller reject about half its steps
/// (reference/solvers.md §2). Output samples are step ends, so no interpolation is needed.
#[derive(Debug, Clone, Copy)]
pub struct Dopri5 {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
}

// Dormand & Prince (1980) coefficients.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// 5th-order minus embedded 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
const MAX_STEPS_PER_INTERVAL: u32 = 100_000;

impl Integrator for Dopri5 {
    fn integrate(
        &self,
        model: &Model,
        input: &SampledInput,
        x0: &State,
        out: &mut dyn FnMut(usize, &State),
    ) -> Result<SolverStats> {
        let big_h = input.step_s;
        let mut stats = SolverStats::default();
        let mut x = *x0;
        let mut h = big_h;
        out(0, &x);
        for k in 0..input.len() - 1 {
            let u0 = input.samples[k];
            let r = input.rate(k);
            let f = |tau: f64, y: &State| model.rhs(y, &(u0 + r * tau), &r);
            let mut tau = 0.0;
            let mut k1 = f(0.0, &x);
            stats.rhs_evaluations += 1;
            let mut steps = 0;
            while tau < big_h {
                steps += 1;
                if steps > MAX_STEPS_PER_INTERVAL {
                    return Err(BusdynError::Numerical {
                        what: "dopri5".into(),
                        message: format!(
                            "more than {MAX_STEPS_PER_INTERVAL} steps in interval {k}; loosen rtol/atol"
                        ),
                    });
                }
                let last = tau + h >= big_h * (1.0 - 1e-12);
                let hh = if last { big_h - tau } else { h };
                let k2 = f(tau + C2 * hh, &(x + k1 * (A21 * hh)));
                let k3 = f(tau + C3 * hh, &(x + (k1 * A31 + k2 * A32) * hh));
                let k4 = f(tau + C4 * hh, &(x + (k1 * A41 + k2 * A42 + k3 * A43) * hh));
                let k5 = f(
                    tau + C5 * hh,
                    &(x + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * hh),
                );
                let k6 = f(
                    tau + hh,
                    &(x + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * hh),
                );
                let xn = x + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * hh;
                let k7 = f(tau + hh, &xn);
                stats.rhs_evaluations += 6;
                let err_v = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * hh;
                let mut acc = 0.0;
                for i in 0..NX {
                    let sc = self.atol + self.rtol * x[i].abs().max(xn[i].abs());
                    acc += (err_v[i] / sc).powi(2);
                }
                let err = (acc / NX as f64).sqrt();
                if !err.is_finite() {
                    return Err(BusdynError::Numerical {
                        what: "dopri5".into(),
                        message: format!("non-finite error estimate in interval {k}"),
                    });
                }
                let fac = if err == 0.0 {
                    FAC_MAX
                } else {
                    (SAFETY * err.powf(-0.2)).clamp(FAC_MIN, FAC_MAX)
                };
                if err <= 1.0 {
                    tau = if last { big_h } else { tau + hh };
                    x = xn;
                    k1 = k7;
                    stats.accepted_steps += 1;
                    // Keep the controller's proposal, not the shortened last step, for the next interval.
                    h = if last { h.max(hh * fac) } else { hh * fac }.min(big_h);
                } else {
                    stats.rejected_steps += 1;
                    h = hh * fac.min(1.0);
                    if h < big_h * 1e-12 {
                        return Err(BusdynError::Numerical {
                            what: "dopri5".into(),
                            message: format!("step size underflow in interval {k}"),
                        });
                    }
                }
            }
            out(k + 1, &x);
        }
        Ok(stats)
    }
}
