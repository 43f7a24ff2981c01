//! Zero-phase Butterworth wavelength filters for road profiles (see docs/roads.md, Filters):
//! digital Butterworth low- and high-pass sections designed by the pre-warped bilinear
//! transform in the spatial domain (sample rate 1/Δx samples/m, cut-off n_c = 1/λ_c cycles/m),
//! kept as second-order sections and run forward and backward.
//!
//! One pass of order m has |H(n)|² = 1/(1 + (tan(πnΔx)/tan(πn_cΔx))^{2m}) (low-pass; the
//! high-pass swaps the ratio), exactly 1/2 at the cut-off; forward–backward squares it, so the
//! applied gain at each cut-off wavelength is 0.5 (times the other filter's gain there, for a
//! band-pass).

use std::f64::consts::PI;

use crate::error::{BusdynError, Result};
use crate::metrics::sos::{Biquad, prewarp};

/// Highest Butterworth order accepted (the cascade stays well conditioned far beyond, but
/// profile filters of ProVAL practice use low orders).
pub const MAX_BUTTERWORTH_ORDER: u32 = 10;

/// Which side of the cut-off a Butterworth section keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Pass {
    /// Keeps wavelengths longer than the cut-off.
    Low,
    /// Keeps wavelengths shorter than the cut-off.
    High,
}

/// The order-`order` Butterworth sections for cut-off wavelength `cutoff_m` at spacing
/// `spacing_m`. The caller has checked that the cut-off lies below Nyquist (λ_c > 2Δx).
pub(crate) fn sections(pass: Pass, order: u32, cutoff_m: f64, spacing_m: f64) -> Vec<Biquad> {
    let fs = 1.0 / spacing_m;
    let nc = 1.0 / cutoff_m;
    let c = prewarp(nc, fs);
    let w = 2.0 * PI * nc;
    let m = order as f64;
    let mut out = Vec::new();
    // Conjugate pole pairs of the normalised prototype: s² + 2 sin((2k−1)π/(2m))·s + 1.
    for k in 1..=order / 2 {
        let two_zeta = 2.0 * ((2 * k - 1) as f64 * PI / (2.0 * m)).sin();
        let den = [1.0, two_zeta * w, w * w];
        let num = match pass {
            Pass::Low => [0.0, 0.0, w * w],
            Pass::High => [1.0, 0.0, 0.0],
        };
        out.push(Biquad::bilinear(num, den, c));
    }
    if order % 2 == 1 {
        let num = match pass {
            Pass::Low => [0.0, w],
            Pass::High => [1.0, 0.0],
        };
        out.push(Biquad::bilinear_first_order(num, [1.0, w], c));
    }
    out
}

/// One-pass power gain |H|² of the digital Butterworth at wavelength `lambda_m` (closed form).
pub(crate) fn power_gain(
    pass: Pass,
    order: u32,
    cutoff_m: f64,
    spacing_m: f64,
    lambda_m: f64,
) -> f64 {
    let t = |l: f64| (PI * spacing_m / l).tan();
    let ratio = t(lambda_m) / t(cutoff_m);
    let r = match pass {
        Pass::Low => ratio,
        Pass::High => 1.0 / ratio,
    };
    1.0 / (1.0 + r.powi(2 * order as i32))
}

/// Checks the order and that every cut-off lies strictly between Nyquist (2Δx) and the profile
/// length.
pub(crate) fn validate(order: u32, cutoffs_m: &[f64], spacing_m: f64, length_m: f64) -> Result<()> {
    if !(1..=MAX_BUTTERWORTH_ORDER).contains(&order) {
        return Err(BusdynError::invalid(
            "Butterworth order",
            order,
            format!("1 to {MAX_BUTTERWORTH_ORDER}"),
        ));
    }
    for &c in cutoffs_m {
        if !(c.is_finite() && c > 2.0 * spacing_m * (1.0 + 1e-9) && c <= length_m) {
            return Err(BusdynError::invalid(
                "Butterworth cut-off wavelength (m)",
                c,
                format!(
                    "longer than two point spacings ({} m, the Nyquist wavelength) and at most \
                     the profile length {length_m} m",
                    2.0 * spacing_m
                ),
            ));
        }
    }
    Ok(())
}
