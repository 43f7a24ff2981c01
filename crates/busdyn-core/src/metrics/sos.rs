//! A digital IIR filter as a cascade of second-order sections (biquads), run in transposed
//! direct form II in f64. Keeping the sections separate (never multiplying them into one
//! high-order polynomial) keeps poles near z = 1 — e.g. a 0.4 Hz high-pass at 1 kHz — accurate.

use std::f64::consts::PI;

use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use super::validate;
use crate::error::{BusdynError, Result};

/// One second-order section
/// `H(z) = (b[0] + b[1]·z⁻¹ + b[2]·z⁻²) / (1 + a[0]·z⁻¹ + a[1]·z⁻²)` (denominator normalised so
/// its leading coefficient is 1; `a[0]`, `a[1]` are the usual a1, a2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Biquad {
    /// Numerator b0, b1, b2 (dimensionless).
    pub b: [f64; 3],
    /// Denominator a1, a2 (a0 = 1).
    pub a: [f64; 2],
}

impl Biquad {
    /// Frequency response at `f_hz` for sample rate `fs_hz`: H(e^{j2πf/fs}).
    pub fn response(&self, f_hz: f64, fs_hz: f64) -> Complex<f64> {
        let z1 = Complex::from_polar(1.0, -2.0 * PI * f_hz / fs_hz);
        let z2 = z1 * z1;
        (self.b[0] + z1 * self.b[1] + z2 * self.b[2]) / (1.0 + z1 * self.a[0] + z2 * self.a[1])
    }

    /// True when both poles lie strictly inside the unit circle (the Jury conditions
    /// |a2| < 1 and |a1| < 1 + a2).
    pub fn is_stable(&self) -> bool {
        let [a1, a2] = self.a;
        a2.abs() < 1.0 && a1.abs() < 1.0 + a2
    }
}

/// A causal digital filter: second-order sections in cascade at a fixed sample rate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SosFilter {
    fs_hz: f64,
    sections: Vec<Biquad>,
}

impl SosFilter {
    /// A filter from its sections, applied in the order given. Errors if `fs_hz` is not a
    /// positive finite number, a coefficient is not finite or a section is unstable.
    pub fn new(fs_hz: f64, sections: Vec<Biquad>) -> Result<Self> {
        validate::sample_rate("SOS filter", fs_hz)?;
        for (i, s) in sections.iter().enumerate() {
            if s.b.iter().chain(&s.a).any(|c| !c.is_finite()) {
                return Err(BusdynError::signal(
                    "SOS filter",
                    format!("section {i} has a non-finite coefficient: {s:?}"),
                ));
            }
            if !s.is_stable() {
                return Err(BusdynError::signal(
                    "SOS filter",
                    format!("section {i} has a pole on or outside the unit circle: {s:?}"),
                ));
            }
        }
        Ok(Self { fs_hz, sections })
    }

    /// Sample rate the coefficients were designed for, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// The sections, in the order they are applied.
    pub fn sections(&self) -> &[Biquad] {
        &self.sections
    }

    /// Filters `x` (sampled at [`fs_hz`](Self::fs_hz)) from a zero initial state: the input is
    /// taken as zero before its first sample. Output has the length and unit of `x`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let mut y = x.to_vec();
        self.apply_in_place(&mut y);
        y
    }

    /// As [`apply`](Self::apply), overwriting `x` with the output (no allocation).
    pub fn apply_in_place(&self, x: &mut [f64]) {
        // One section over the whole buffer at a time: the state stays in registers and the
        // buffer is streamed once per section.
        for s in &self.sections {
            let [b0, b1, b2] = s.b;
            let [a1, a2] = s.a;
            let (mut s1, mut s2) = (0.0, 0.0);
            for v in x.iter_mut() {
                let u = *v;
                let y = b0 * u + s1;
                s1 = b1 * u - a1 * y + s2;
                s2 = b2 * u - a2 * y;
                *v = y;
            }
        }
    }

    /// Digital frequency response at `f_hz`: the product of the sections' H(e^{j2πf/fs}).
    pub fn response(&self, f_hz: f64) -> Complex<f64> {
        self.sections
            .iter()
            .map(|s| s.response(f_hz, self.fs_hz))
            .product()
    }

    /// |H| at `f_hz` (dimensionless).
    pub fn magnitude(&self, f_hz: f64) -> f64 {
        self.response(f_hz).norm()
    }
}
