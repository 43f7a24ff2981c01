//! The stability limit of the explicit RK4 step on the linear model (docs/solvers.md, "RK4 with
//! substeps"). One RK4 step of `ẋ = λx` multiplies x by `R(hλ)` with
//! `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`; the step is stable for an eigenvalue λ of the state
//! matrix when `|R(hλ)| ≤ 1`. A step beyond the limit of the fastest eigenvalue grows the
//! solution by |R| per step whatever the road, so the figures of such a run are noise.

use nalgebra::Complex;

use crate::error::{BusdynError, Result};
use crate::model::Model;

/// The RK4 stability limit on the negative real axis: the real root of `R(−x) = 1`, i.e. of
/// `x³ − 4x² + 12x − 24 = 0` (h·|λ| ≤ 2.7853 for a real eigenvalue λ < 0).
pub const RK4_REAL_AXIS_LIMIT: f64 = 2.785_293_563_405_282;

/// The factor below the linear model's limit that a nonlinear run's RK4 step should keep: bump
/// stops and progressive springs are stiffer than the linearisation at static equilibrium, so
/// their eigenvalues are faster.
pub const NONLINEAR_STEP_MARGIN: f64 = 2.0;

/// `|R(z)|`, the growth of one RK4 step of `ẋ = λx` at `z = hλ`.
pub fn rk4_amplification(z: Complex<f64>) -> f64 {
    let one = Complex::new(1.0, 0.0);
    // Horner: 1 + z(1 + z/2 (1 + z/3 (1 + z/4))).
    (one + z * (one + z / 2.0 * (one + z / 3.0 * (one + z / 4.0)))).norm()
}

/// Largest `h·|λ|` along the direction of `lambda` such that every step up to it is stable
/// (`|R| ≤ 1` on the whole segment from 0); infinite for λ = 0. A positive real part is taken
/// as zero: the eigenvalues reach here checked for passivity ([`crate::eigen::state_eigen`]),
/// so what is left of it is rounding on an undamped mode.
fn stable_radius(lambda: Complex<f64>) -> f64 {
    let norm = lambda.norm();
    if norm == 0.0 {
        return f64::INFINITY;
    }
    let dir = Complex::new(lambda.re.min(0.0), lambda.im) / norm;
    // The region lies inside |z| < 3; scan in steps of 0.01 for the first unstable point, then
    // bisect between it and the last stable one.
    const STEP: f64 = 0.01;
    let unstable = |r: f64| rk4_amplification(dir * r) > 1.0;
    let mut lo = 0.0;
    let mut hi = f64::NAN;
    for i in 1..=400 {
        let r = i as f64 * STEP;
        if unstable(r) {
            hi = r;
            break;
        }
        lo = r;
    }
    if hi.is_nan() {
        return f64::INFINITY; // never reached for RK4; kept so the result is never wrong
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if unstable(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    lo
}

/// The largest stable RK4 step for a set of eigenvalues and the eigenvalue that sets it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4StepLimit {
    /// Largest step h, s, with |R(hλ)| ≤ 1 for every eigenvalue (and every smaller step).
    pub max_step_s: f64,
    /// The eigenvalue that sets the limit, 1/s.
    pub eigenvalue: Complex<f64>,
}

/// The largest stable RK4 step for the eigenvalues `eigenvalues` (1/s).
pub fn rk4_step_limit(eigenvalues: &[Complex<f64>]) -> Rk4StepLimit {
    let mut best = Rk4StepLimit {
        max_step_s: f64::INFINITY,
        eigenvalue: Complex::new(0.0, 0.0),
    };
    for &l in eigenvalues {
        let h = stable_radius(l) / l.norm();
        if h < best.max_step_s {
            best = Rk4StepLimit {
                max_step_s: h,
                eigenvalue: l,
            };
        }
    }
    best
}

/// The largest stable RK4 step of `model` (from the eigenvalues of its state matrix).
pub fn model_rk4_limit(model: &Model) -> Result<Rk4StepLimit> {
    let eig = crate::eigen::state_eigen(model)?;
    Ok(rk4_step_limit(eig.values.as_slice()))
}

/// Refuse an RK4 step `step_s` (s) beyond the stability limit of `model`; `what` names the
/// model in the message (`the model`, `the nonlinear model's linearisation`).
pub fn check_rk4_step(model: &Model, step_s: f64, what: &str) -> Result<Rk4StepLimit> {
    let limit = model_rk4_limit(model)?;
    if step_s > limit.max_step_s {
        let l = limit.eigenvalue;
        let lambda = if l.im == 0.0 {
            format!("{:.4} 1/s", l.re)
        } else {
            format!("{:.4} ± {:.4}j 1/s", l.re, l.im.abs())
        };
        return Err(BusdynError::invalid(
            "rk4 step (s)",
            format!("{step_s:e}"),
            format!(
                "at most {:.6e} s, the largest stable RK4 step for the fastest eigenvalue of \
                 {what}, λ = {lambda} (at this step one RK4 step multiplies that mode by \
                 |R(hλ)| = {:.3} > 1, so the run grows without bound); use at least {} substeps, \
                 a smaller dt, or the exact or dopri5 solver",
                limit.max_step_s,
                rk4_amplification(l * step_s),
                substeps_needed(step_s, limit.max_step_s),
            ),
        ));
    }
    Ok(limit)
}

/// Substeps that bring a step `step_s` within `max_step_s`.
fn substeps_needed(step_s: f64, max_step_s: f64) -> u64 {
    (step_s / max_step_s).ceil().min(u64::MAX as f64) as u64
}

/// The warning for a nonlinear run whose RK4 step `step_s` (s) is within the limit of the
/// linearisation `linear` but closer to it than [`NONLINEAR_STEP_MARGIN`] allows; `None`
/// otherwise (and when the eigenvalues cannot be computed: the run was checked before).
pub fn nonlinear_rk4_warning(linear: &Model, step_s: f64) -> Option<String> {
    let limit = model_rk4_limit(linear).ok()?;
    let safe = limit.max_step_s / NONLINEAR_STEP_MARGIN;
    (step_s > safe).then(|| {
        format!(
            "rk4 step {step_s:e} s is above half the stability limit of the linearised model \
             ({:.4e} s): stops and progressive springs are stiffer, so the run may be unstable \
             while they act; use at least {} substeps or dopri5",
            limit.max_step_s,
            substeps_needed(step_s, safe)
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amplification_is_the_taylor_polynomial() {
        // R(-1) = 1 - 1 + 1/2 - 1/6 + 1/24 = 3/8.
        assert!((rk4_amplification(Complex::new(-1.0, 0.0)) - 0.375).abs() < 1e-15);
        assert_eq!(rk4_amplification(Complex::new(0.0, 0.0)), 1.0);
    }

    #[test]
    fn rounding_on_an_undamped_mode_and_zero_eigenvalues() {
        // Re λ = +1e-15 on an undamped mode is rounding: the imaginary-axis limit holds.
        let r = stable_radius(Complex::new(1e-15, 5.0));
        assert!((r - 8f64.sqrt()).abs() < 1e-9, "{r}");
        assert_eq!(stable_radius(Complex::new(0.0, 0.0)), f64::INFINITY);
    }

    #[test]
    fn imaginary_axis_limit_is_two_root_two() {
        // |R(iy)|² = 1 − y⁶/72 + y⁸/576 ≤ 1 ⇔ y² ≤ 8.
        let r = stable_radius(Complex::new(0.0, 5.0));
        assert!((r - 8f64.sqrt()).abs() < 1e-9, "{r}");
    }
}
