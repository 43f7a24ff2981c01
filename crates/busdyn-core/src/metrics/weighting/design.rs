//! Digital design of the weighting stages (see [`Weighting::design`](super::Weighting::design)
//! for the choice of method per stage and the accuracy it gives).

use std::f64::consts::PI;

use super::{AnalogStage, StageKind, Weighting};
use crate::error::{BusdynError, Result};
use crate::metrics::sos::{Biquad, SosFilter, prewarp};

/// Frequencies in the numerator fit.
const FIT_POINTS: usize = 256;
/// The fit grid starts at the stage's corner divided by this (where the stage is flat).
const FIT_START_BELOW_CORNER: f64 = 30.0;
/// Relative weight of fit points above the band-limiting corner f2, where |W| is small and
/// matters little to any metric; the band below is matched first.
const FIT_WEIGHT_ABOVE_F2: f64 = 0.1;

pub(super) fn design(w: Weighting, fs_hz: f64) -> Result<SosFilter> {
    let f2 = w.params().f2_hz;
    let sections = w
        .stages()
        .map(|st| match st.kind {
            StageKind::HighPass | StageKind::Step => Ok(Biquad::bilinear(
                st.num,
                st.den,
                prewarp(st.corner_hz, fs_hz),
            )),
            StageKind::LowPass | StageKind::Transition => matched_fit(&st, fs_hz, f2),
        })
        .collect::<Result<Vec<_>>>()?;
    SosFilter::new(fs_hz, sections)
}

/// Denominator with the analog poles mapped by z = e^{pT}: returns a1, a2 and the values
/// A(1) = 1 + a1 + a2 and A(−1) = 1 − a1 + a2, A(1) computed without cancellation (it is
/// ~(ωT)², tiny for a low corner at a high rate).
fn matched_denominator(den: [f64; 3], fs_hz: f64) -> ([f64; 2], f64, f64) {
    let t = 1.0 / fs_hz;
    let [d2, d1, d0] = den;
    let (b, c) = (d1 / d2, d0 / d2); // s² + b s + c
    let disc = b * b - 4.0 * c;
    if disc < 0.0 {
        // Complex pair −σ ± jωd: a1 = −2r cos θ, a2 = r², r = e^{−σT}, θ = ωd T.
        let (sigma, wd) = (b / 2.0, (-disc).sqrt() / 2.0);
        let r = (-sigma * t).exp();
        let theta = wd * t;
        let one_minus_r = -(-sigma * t).exp_m1();
        let sin_half = (theta / 2.0).sin();
        let a_dc = one_minus_r * one_minus_r + 4.0 * r * sin_half * sin_half;
        let a1 = -2.0 * r * theta.cos();
        let a2 = r * r;
        ([a1, a2], a_dc, 1.0 - a1 + a2)
    } else {
        let sq = disc.sqrt();
        let (p1, p2) = ((-b + sq) / 2.0, (-b - sq) / 2.0);
        let (z1, z2) = ((p1 * t).exp(), (p2 * t).exp());
        (
            [-(z1 + z2), z1 * z2],
            (p1 * t).exp_m1() * (p2 * t).exp_m1(),
            (1.0 + z1) * (1.0 + z2),
        )
    }
}

/// Matched poles plus a least-squares-fitted minimum-phase numerator.
///
/// With φ0 = cos²(ω/2), φ1 = sin²(ω/2), φ2 = sin²ω, the squared magnitude of any real
/// second-order polynomial is linear in three numbers: |B(e^{jω})|² = B0φ0 + B1φ1 + B2φ2 with
/// B0 = B(1)², B1 = B(−1)², B2 = −4 b0 b2. Matching |B|² to |H_analog|²·|A|² is therefore a
/// linear least-squares problem; the basis is well scaled at any sample rate (it does not
/// degenerate like 1, cos ω, cos 2ω for ω → 0).
fn matched_fit(st: &AnalogStage, fs_hz: f64, f2_hz: f64) -> Result<Biquad> {
    let (a, a_dc, a_ny) = matched_denominator(st.den, fs_hz);
    let big_a = [a_dc * a_dc, a_ny * a_ny, -4.0 * a[1]];
    let f_hi = 0.999 * fs_hz / 2.0;
    let f_lo = (st.corner_hz / FIT_START_BELOW_CORNER).min(f_hi / 100.0);
    let mut rows = [[0.0; 3]; FIT_POINTS];
    let mut rhs = [0.0; FIT_POINTS];
    for (i, (row, y)) in rows.iter_mut().zip(rhs.iter_mut()).enumerate() {
        let f = f_lo * (f_hi / f_lo).powf(i as f64 / (FIT_POINTS - 1) as f64);
        let phi = basis(2.0 * PI * f / fs_hz);
        let target = st.response(f).norm_sqr() * dot(&big_a, &phi);
        let wt = if f > f2_hz { FIT_WEIGHT_ABOVE_F2 } else { 1.0 } / target;
        *row = phi.map(|p| p * wt);
        *y = wt * target;
    }
    let fit_failed = |why: &str| BusdynError::Numerical {
        what: "weighting filter design".into(),
        message: format!(
            "{why} for a stage with corner {} Hz at fs = {fs_hz} Hz",
            st.corner_hz
        ),
    };
    let big_b = lstsq3(&mut rows, &mut rhs).ok_or_else(|| fit_failed("singular fit"))?;
    let b = min_phase(big_b).ok_or_else(|| fit_failed("fitted |B|² is not factorable"))?;
    Ok(Biquad { b, a })
}

fn basis(omega: f64) -> [f64; 3] {
    let s = (omega / 2.0).sin();
    let p1 = s * s;
    let p0 = 1.0 - p1;
    [p0, p1, 4.0 * p0 * p1]
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Least squares min ‖R·x − y‖ for an M×3 system by Householder QR (in place). `None` if the
/// columns are (numerically) dependent.
fn lstsq3(rows: &mut [[f64; 3]], y: &mut [f64]) -> Option<[f64; 3]> {
    let col_norm =
        |rows: &[[f64; 3]], k: usize| rows.iter().map(|row| row[k] * row[k]).sum::<f64>().sqrt();
    let original = [col_norm(rows, 0), col_norm(rows, 1), col_norm(rows, 2)];
    let mut r = [[0.0; 3]; 3];
    for k in 0..3 {
        let (rows, y) = (&mut rows[k..], &mut y[k..]);
        let norm = col_norm(rows, k);
        // What is left of column k after removing its components along the earlier columns:
        // (almost) nothing means the basis functions are dependent on this grid.
        if !norm.is_finite() || norm <= 1e-12 * original[k] {
            return None;
        }
        // Householder vector v = x − αe₁ with α = −sign(x₁)‖x‖ (no cancellation in v₁).
        let alpha = if rows[0][k] > 0.0 { -norm } else { norm };
        let mut v: Vec<f64> = rows.iter().map(|row| row[k]).collect();
        v[0] -= alpha;
        let vv = v.iter().map(|a| a * a).sum::<f64>();
        // Reflect the remaining columns and the right-hand side: x ← x − 2v(v·x)/(v·v).
        for j in k + 1..3 {
            let s = 2.0 * rows.iter().zip(&v).map(|(row, a)| a * row[j]).sum::<f64>() / vv;
            rows.iter_mut().zip(&v).for_each(|(row, a)| row[j] -= s * a);
        }
        let s = 2.0 * y.iter().zip(&v).map(|(b, a)| a * b).sum::<f64>() / vv;
        y.iter_mut().zip(&v).for_each(|(b, a)| *b -= s * a);
        r[k][k] = alpha;
        r[k][k + 1..].copy_from_slice(&rows[0][k + 1..]);
    }
    let mut x = [0.0; 3];
    for k in (0..3).rev() {
        let s = y[k] - (k + 1..3).map(|j| r[k][j] * x[j]).sum::<f64>();
        x[k] = s / r[k][k];
    }
    x.iter().all(|c| c.is_finite()).then_some(x)
}

/// A real numerator b0 + b1 z⁻¹ + b2 z⁻² with B(1) > 0, zeros inside or on the unit circle and
/// |B|² = B0φ0 + B1φ1 + B2φ2. The four real factorisations differ in the sign of B(−1) and in
/// which of b0, b2 is the larger; exactly the minimum-phase one is kept.
fn min_phase(big_b: [f64; 3]) -> Option<[f64; 3]> {
    let scale = big_b.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    // Clamp rounding-level negatives of the squared end-point gains.
    let clamp = |x: f64| if x < 0.0 && x > -1e-9 * scale { 0.0 } else { x };
    let (b_dc, b_ny) = (clamp(big_b[0]), clamp(big_b[1]));
    if b_dc <= 0.0 || b_ny < 0.0 {
        return None;
    }
    let (r_dc, r_ny) = (b_dc.sqrt(), b_ny.sqrt());
    for sign in [1.0, -1.0] {
        let w = (r_dc + sign * r_ny) / 2.0; // b0 + b2
        let b1 = (r_dc - sign * r_ny) / 2.0;
        let d = w * w + big_b[2]; // (b0 − b2)²
        if d < -1e-12 * w * w {
            continue;
        }
        let root = d.max(0.0).sqrt();
        for (b0, b2) in [
            ((w + root) / 2.0, (w - root) / 2.0),
            ((w - root) / 2.0, (w + root) / 2.0),
        ] {
            if b0 <= 0.0 {
                continue;
            }
            let (c1, c2) = (b1 / b0, b2 / b0);
            // Jury test for z² + c1 z + c2 (boundary allowed: zeros on the circle are fine).
            let tol = 1e-12;
            if c2.abs() <= 1.0 + tol && c1.abs() <= 1.0 + c2 + tol {
                return Some([b0, b1, b2]);
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// |b0 + b1 e^{−jω} + b2 e^{−2jω}|², straight from the coefficients.
    fn mag2(b: [f64; 3], omega: f64) -> f64 {
        let re = b[0] + b[1] * omega.cos() + b[2] * (2.0 * omega).cos();
        let im = b[1] * omega.sin() + b[2] * (2.0 * omega).sin();
        re * re + im * im
    }

    /// The three numbers (B(1)², B(−1)², −4 b0 b2) that `basis` combines into |B|².
    fn big_b(b: [f64; 3]) -> [f64; 3] {
        let (dc, ny) = (b[0] + b[1] + b[2], b[0] - b[1] + b[2]);
        [dc * dc, ny * ny, -4.0 * b[0] * b[2]]
    }

    fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= tol)
    }

    #[test]
    fn basis_gives_the_squared_magnitude_of_any_real_second_order_numerator() {
        // Expanding |B|² = b0² + b1² + b2² + 2 b1 (b0 + b2) cos ω + 2 b0 b2 cos 2ω and using
        // cos²(ω/2) = (1 + cos ω)/2, sin²(ω/2) = (1 − cos ω)/2, sin²ω = (1 − cos 2ω)/2 gives
        // B(1)² cos²(ω/2) + B(−1)² sin²(ω/2) − 4 b0 b2 sin²ω.
        for b in [
            [1.0, -1.2, 0.72],
            [0.3, 2.0, -0.7],
            [1.0, 2.0, 1.0],
            [2.0, -2.0, 0.5],
        ] {
            for k in 0..=64 {
                let omega = PI * k as f64 / 64.0;
                let want = mag2(b, omega);
                let got = dot(&big_b(b), &basis(omega));
                assert!(
                    (got - want).abs() <= 1e-12 * (1.0 + want),
                    "{b:?} at ω = {omega}"
                );
            }
        }
    }

    #[test]
    fn lstsq3_recovers_an_exact_fit_on_the_design_basis() {
        // Rows of the real use (the basis on a log grid up to Nyquist); y = R x exactly.
        let x_true = [0.25, 20.25, -4.0];
        let mut rows: Vec<[f64; 3]> = (0..256)
            .map(|i| basis(PI * 1e-3f64.powf(1.0 - i as f64 / 255.0)))
            .collect();
        let mut y: Vec<f64> = rows.iter().map(|r| dot(r, &x_true)).collect();
        let x = lstsq3(&mut rows, &mut y).unwrap();
        assert!(close(x, x_true, 1e-11), "{x:?}");
    }

    #[test]
    fn lstsq3_equals_the_normal_equations_solved_by_cramers_rule() {
        // An inconsistent, well-conditioned system: min ‖R x − y‖ solves (RᵀR) x = Rᵀy, which is
        // solved here independently by Cramer's rule.
        let rows: Vec<[f64; 3]> = (0..40)
            .map(|i| {
                let t = i as f64 / 39.0;
                [1.0, t, (3.0 * t).sin()]
            })
            .collect();
        let y: Vec<f64> = (0..40).map(|i| ((i * 7 % 11) as f64 - 5.0) / 3.0).collect();
        let mut n = [[0.0; 3]; 3];
        let mut rhs = [0.0; 3];
        for (r, yi) in rows.iter().zip(&y) {
            for j in 0..3 {
                rhs[j] += r[j] * yi;
                for k in 0..3 {
                    n[j][k] += r[j] * r[k];
                }
            }
        }
        let det = |m: [[f64; 3]; 3]| {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        };
        let d = det(n);
        let cramer: [f64; 3] = std::array::from_fn(|c| {
            let mut m = n;
            for (row, r) in m.iter_mut().zip(&rhs) {
                row[c] = *r;
            }
            det(m) / d
        });
        let x = lstsq3(&mut rows.clone(), &mut y.clone()).unwrap();
        let scale = cramer.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(close(x, cramer, 1e-10 * scale), "{x:?} vs {cramer:?}");
    }

    #[test]
    fn lstsq3_refuses_dependent_columns() {
        // Third column = first + second: the basis would be degenerate on this grid.
        let mut rows: Vec<[f64; 3]> = (0..10).map(|i| [1.0, i as f64, 1.0 + i as f64]).collect();
        let mut y = vec![1.0; 10];
        assert!(lstsq3(&mut rows, &mut y).is_none());
        let mut zero_col: Vec<[f64; 3]> = (0..10).map(|i| [1.0, 0.0, i as f64]).collect();
        assert!(lstsq3(&mut zero_col, &mut [1.0; 10]).is_none());
    }

    #[test]
    fn min_phase_returns_the_minimum_phase_numerator_of_a_squared_magnitude() {
        // Complex zeros inside the circle (|z| = √0.72): the polynomial itself.
        let b = [1.0, -1.2, 0.72];
        assert!(close(min_phase(big_b(b)).unwrap(), b, 1e-12));
        // Its mirror image [0.72, −1.2, 1] (zeros outside) has the same |B|: same answer.
        assert!(close(
            min_phase(big_b([0.72, -1.2, 1.0])).unwrap(),
            b,
            1e-12
        ));
        // Real zeros 0.5 and 2, B(1) < 0: reflecting 2 → 1/2 (gain |2|) and flipping the sign
        // gives 2 (1 − 0.5 z⁻¹)² = [2, −2, 0.5].
        assert!(close(
            min_phase(big_b([1.0, -2.5, 1.0])).unwrap(),
            [2.0, -2.0, 0.5],
            1e-12
        ));
        // A double zero on the circle at z = −1 (a low-pass numerator) is kept.
        assert!(close(
            min_phase(big_b([1.0, 2.0, 1.0])).unwrap(),
            [1.0, 2.0, 1.0],
            1e-12
        ));
    }

    #[test]
    fn min_phase_refuses_what_is_not_a_squared_magnitude() {
        // B(1)² = 0: no numerator with B(1) > 0.
        assert!(min_phase(big_b([1.0, 0.0, -1.0])).is_none());
        // B(−1)² < 0 cannot be a square.
        assert!(min_phase([1.0, -0.5, 0.0]).is_none());
        // 1 − 3 sin²ω is negative at ω = π/2: no real polynomial has it as |B|².
        assert!(min_phase([1.0, 1.0, -3.0]).is_none());
    }
}
