//! Digital design of the weighting stages (see [`Weighting::design`](super::Weighting::design)
//! for the choice of method per stage and the accuracy it gives).

use std::f64::consts::PI;

use super::{AnalogStage, StageKind, Weighting};
use crate::error::{BusdynError, Result};
use crate::metrics::sos::{Biquad, SosFilter};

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
            StageKind::HighPass | StageKind::Step => {
                Ok(bilinear(&st, prewarp(st.corner_hz, fs_hz)))
            }
            StageKind::LowPass | StageKind::Transition => matched_fit(&st, fs_hz, f2),
        })
        .collect::<Result<Vec<_>>>()?;
    SosFilter::new(fs_hz, sections)
}

/// Bilinear-transform constant c (s = c·(1 − z⁻¹)/(1 + z⁻¹)) that maps the analog frequency
/// `f_hz` exactly onto the same digital frequency.
fn prewarp(f_hz: f64, fs_hz: f64) -> f64 {
    let w = 2.0 * PI * f_hz;
    w / (w / (2.0 * fs_hz)).tan()
}

/// Bilinear transform of one analog biquad with constant `c`.
fn bilinear(st: &AnalogStage, c: f64) -> Biquad {
    let [n2, n1, n0] = st.num;
    let [d2, d1, d0] = st.den;
    let c2 = c * c;
    let a0 = d2 * c2 + d1 * c + d0;
    Biquad {
        b: [
            (n2 * c2 + n1 * c + n0) / a0,
            2.0 * (n0 - n2 * c2) / a0,
            (n2 * c2 - n1 * c + n0) / a0,
        ],
        a: [2.0 * (d0 - d2 * c2) / a0, (d2 * c2 - d1 * c + d0) / a0],
    }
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
