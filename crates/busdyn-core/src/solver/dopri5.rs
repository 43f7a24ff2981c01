use super::{Dynamics, DynamicsIntegrator, SolverStats};
use crate::error::{BusdynError, Result};
use crate::excitation::SampledInput;
use crate::model::{Input, NX, State};

/// Dormand–Prince 5(4) with adaptive steps and error control `rtol`/`atol` (as MATLAB's ode45).
///
/// Nonlinear models: where an accepted step changes the model's regime ([`Dynamics::regime`]:
/// a tyre or the driver leaving or regaining contact, a stop engaging, a damper crossing zero
/// velocity, its blow-off knee or a table point), the switch is located by bisection on the
/// step's cubic Hermite interpolant and the step is redone to end just past it
/// (docs/nonlinear.md, "Events"). The linear model has a single regime and never pays for this.
///
/// Every sample of the input is a kink (the rate jumps there), so steps never cross a sample:
/// each input interval is integrated on its own with the step size carried over, and the
/// first-same-as-last stage is recomputed after a kink. Smooth intervals need no rejected steps;
/// stepping across kinks instead makes the controller reject about half its steps
/// (docs/solvers.md, "Dormand–Prince 5(4), stepping to the kinks"). Output samples are step
/// ends, so no interpolation is needed.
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
/// Bisections that locate a regime switch: the switch is bracketed to 2⁻¹⁴ of the step.
const LOCATE_BISECTIONS: u32 = 14;

/// The fractions (θ_before, θ_after) of the step (tau, tau + hh) that bracket the first change
/// of regime to 2⁻¹⁴, found by bisection on the cubic Hermite interpolant through
/// `ends` = [x0, ẋ0, x1, ẋ1]; θ_before < 1.
fn locate_switch<D: Dynamics + ?Sized>(
    model: &D,
    ends: [&State; 4],
    (tau, hh): (f64, f64),
    u0: &Input,
    r: &Input,
    regime: u64,
) -> (f64, f64) {
    let [x0, k1, x1, k7] = ends;
    let at = |t: f64| {
        let (t2, t3) = (t * t, t * t * t);
        let y = x0 * (2.0 * t3 - 3.0 * t2 + 1.0)
            + k1 * (hh * (t3 - 2.0 * t2 + t))
            + x1 * (3.0 * t2 - 2.0 * t3)
            + k7 * (hh * (t3 - t2));
        model.regime(&y, &(u0 + r * (tau + t * hh)), r)
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..LOCATE_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if at(mid) == regime {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo, hi)
}

impl DynamicsIntegrator for Dopri5 {
    fn run<D: Dynamics + ?Sized>(
        &self,
        model: &D,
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
            crate::cancel::check("dopri5 integration")?;
            let u0 = input.samples[k];
            let r = input.rate(k);
            let f = |tau: f64, y: &State| model.rhs(y, &(u0 + r * tau), &r);
            // The first and last stage also label the regime at the step's ends.
            let f_reg = |tau: f64, y: &State| model.rhs_regime(y, &(u0 + r * tau), &r);
            // One Dormand–Prince step of size hh from (tau, y) with first stage k1:
            // the 5th-order result, its last stage and the embedded error vector.
            let step = |tau: f64, hh: f64, y: &State, k1: &State| {
                let k2 = f(tau + C2 * hh, &(y + k1 * (A21 * hh)));
                let k3 = f(tau + C3 * hh, &(y + (k1 * A31 + k2 * A32) * hh));
                let k4 = f(tau + C4 * hh, &(y + (k1 * A41 + k2 * A42 + k3 * A43) * hh));
                let k5 = f(
                    tau + C5 * hh,
                    &(y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * hh),
                );
                let k6 = f(
                    tau + hh,
                    &(y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * hh),
                );
                let yn = y + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * hh;
                let (k7, label) = f_reg(tau + hh, &yn);
                let err_v = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * hh;
                (yn, k7, err_v, label)
            };
            let mut tau = 0.0;
            let (mut k1, mut regime) = f_reg(0.0, &x);
            stats.rhs_evaluations += 1;
            let mut steps = 0u32;
            while tau < big_h {
                steps += 1;
                // Tight tolerances may take up to MAX_STEPS_PER_INTERVAL steps here.
                if steps.is_multiple_of(1024) {
                    crate::cancel::check("dopri5 integration")?;
                }
                if steps > MAX_STEPS_PER_INTERVAL {
                    return Err(BusdynError::Numerical {
                        what: "dopri5".into(),
                        message: format!(
                            "more than {MAX_STEPS_PER_INTERVAL} steps in interval {k}; loosen rtol/atol"
                        ),
                    });
                }
                let mut last = tau + h >= big_h * (1.0 - 1e-12);
                let hh = if last { big_h - tau } else { h };
                let (mut xn, mut k7, err_v, label) = step(tau, hh, &x, &k1);
                stats.rhs_evaluations += 6;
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
                    let mut t_end = if last { big_h } else { tau + hh };
                    let mut new_regime = label;
                    if new_regime != regime {
                        // A contact, stop or characteristic kink inside the step: find where
                        // on the step's cubic Hermite interpolant the regime first changes and
                        // end the step just past it, so no step straddles the kink.
                        let (_, theta) =
                            locate_switch(model, [&x, &k1, &xn, &k7], (tau, hh), &u0, &r, regime);
                        if theta < 1.0 - 1e-6 {
                            let (x2, k72, _, label2) = step(tau, theta * hh, &x, &k1);
                            stats.rhs_evaluations += 6;
                            stats.located_events += 1;
                            xn = x2;
                            k7 = k72;
                            t_end = tau + theta * hh;
                            last = false;
                            new_regime = label2;
                        }
                    }
                    regime = new_regime;
                    tau = t_end;
                    x = xn;
                    k1 = k7;
                    stats.accepted_steps += 1;
                    // Keep the controller's proposal, not the shortened last step, for the next interval.
                    h = if last { h.max(hh * fac) } else { hh * fac }.min(big_h);
                } else {
                    stats.rejected_steps += 1;
                    h = hh * fac.min(1.0);
                    // A step that fails across a regime switch is retried up to the switch
                    // rather than shrunk blindly (the step after it starts on the new piece).
                    if label != regime {
                        // Up to just before the switch: a smooth step, likely accepted.
                        let (before, _) =
                            locate_switch(model, [&x, &k1, &xn, &k7], (tau, hh), &u0, &r, regime);
                        h = h.max(before * hh);
                    }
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
