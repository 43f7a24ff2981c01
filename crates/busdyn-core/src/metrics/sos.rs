//! A digital IIR filter as a cascade of second-order sections (biquads), run in transposed
//! direct form II in f64. Keeping the sections separate (never multiplying them into one
//! high-order polynomial) keeps poles near z = 1 — e.g. a 0.4 Hz high-pass at 1 kHz — accurate.

use std::f64::consts::PI;

use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use super::input_checks;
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

/// Bilinear-transform constant c (s = c·(1 − z⁻¹)/(1 + z⁻¹)) that maps the analog frequency
/// `f_hz` exactly onto the same digital frequency at sample rate `fs_hz` (any consistent units:
/// cycles/m and samples/m for a road profile).
pub fn prewarp(f_hz: f64, fs_hz: f64) -> f64 {
    let w = 2.0 * PI * f_hz;
    w / (w / (2.0 * fs_hz)).tan()
}

impl Biquad {
    /// Bilinear transform with constant `c` of the analog section
    /// `(n2 s² + n1 s + n0)/(d2 s² + d1 s + d0)` (descending powers of s, ω in rad/s).
    pub fn bilinear(num: [f64; 3], den: [f64; 3], c: f64) -> Self {
        let [n2, n1, n0] = num;
        let [d2, d1, d0] = den;
        let c2 = c * c;
        let a0 = d2 * c2 + d1 * c + d0;
        Self {
            b: [
                (n2 * c2 + n1 * c + n0) / a0,
                2.0 * (n0 - n2 * c2) / a0,
                (n2 * c2 - n1 * c + n0) / a0,
            ],
            a: [2.0 * (d0 - d2 * c2) / a0, (d2 * c2 - d1 * c + d0) / a0],
        }
    }

    /// Bilinear transform with constant `c` of the first-order analog section
    /// `(n1 s + n0)/(d1 s + d0)`, as a biquad with b2 = a2 = 0 (the second-order formula would
    /// leave a pole and a zero on z = −1).
    pub fn bilinear_first_order(num: [f64; 2], den: [f64; 2], c: f64) -> Self {
        let [n1, n0] = num;
        let [d1, d0] = den;
        let a0 = d1 * c + d0;
        Self {
            b: [(n1 * c + n0) / a0, (n0 - n1 * c) / a0, 0.0],
            a: [(d0 - d1 * c) / a0, 0.0],
        }
    }

    /// Gain at zero frequency, H(z = 1).
    pub fn dc_gain(&self) -> f64 {
        (self.b[0] + self.b[1] + self.b[2]) / (1.0 + self.a[0] + self.a[1])
    }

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

    /// Filter `x` in place starting in the steady state of a constant input `u0` held before
    /// the first sample (transposed direct form II); returns that steady output, G(1)·u0, which
    /// is the steady input of the next section of a cascade.
    fn run_from(&self, x: &mut [f64], u0: f64) -> f64 {
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let y0 = self.dc_gain() * u0;
        let mut s2 = b2 * u0 - a2 * y0;
        let mut s1 = b1 * u0 - a1 * y0 + s2;
        for v in x.iter_mut() {
            let u = *v;
            let y = b0 * u + s1;
            s1 = b1 * u - a1 * y + s2;
            s2 = b2 * u - a2 * y;
            *v = y;
        }
        y0
    }
}

/// [`Biquad::run_from`] of each section in turn, sample by sample: the cascade filters `x` in
/// place from the steady state of the input `before`.
#[inline(always)]
fn run_interleaved<const N: usize>(
    sections: [&Biquad; N],
    x: &mut [f64],
    before: f64,
    each: &mut impl FnMut(f64),
) {
    // Steady state of each section: its input is `before` times the DC gains ahead of it.
    let mut u0 = before;
    let mut state = [[0.0f64; 2]; N];
    for (s, st) in sections.iter().zip(&mut state) {
        let [_, b1, b2] = s.b;
        let [a1, a2] = s.a;
        let y0 = s.dc_gain() * u0;
        let s2 = b2 * u0 - a2 * y0;
        *st = [b1 * u0 - a1 * y0 + s2, s2];
        u0 = y0;
    }
    let coef: [([f64; 3], [f64; 2]); N] = std::array::from_fn(|i| (sections[i].b, sections[i].a));
    // Section i filters sample k − i in step k, so the sections of one step do not wait on
    // each other and only each section's own state recursion is a chain. pipe[i] is the
    // input waiting for section i (the output of section i − 1 one step ago).
    let n = x.len();
    let mut pipe = [0.0f64; N];
    for k in 0..n + N - 1 {
        if k >= N - 1 && k < n {
            // Every section busy (the steady part): no range tests.
            pipeline_step::<N, false>(&coef, k, x, &mut pipe, &mut state, each);
        } else {
            pipeline_step::<N, true>(&coef, k, x, &mut pipe, &mut state, each);
        }
    }
}

/// Step `k` of [`run_interleaved`]'s pipeline: section i filters sample k − i; with `EDGE`,
/// sections whose sample lies outside the record idle. Each finished sample goes to `each`.
#[inline(always)]
fn pipeline_step<const N: usize, const EDGE: bool>(
    coef: &[([f64; 3], [f64; 2]); N],
    k: usize,
    x: &mut [f64],
    pipe: &mut [f64; N],
    state: &mut [[f64; 2]; N],
    each: &mut impl FnMut(f64),
) {
    for i in (0..N).rev() {
        if EDGE && (k < i || k - i >= x.len()) {
            continue;
        }
        let (b, a) = &coef[i];
        let st = &mut state[i];
        let u = if i == 0 { x[k] } else { pipe[i] };
        let y = b[0] * u + st[0];
        st[0] = b[1] * u - a[0] * y + st[1];
        st[1] = b[2] * u - a[1] * y;
        if i + 1 < N {
            pipe[i + 1] = y;
        } else {
            x[k - i] = y;
            each(y);
        }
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
        input_checks::sample_rate("SOS filter", fs_hz)?;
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

    /// Filters `x` as if the input had held the value `before` forever before its first sample
    /// (the filter starts in that steady state). With `before` = the record's mean, a constant
    /// offset (gravity on an accelerometer) causes no start-up transient; with `before` = 0 this
    /// is exactly [`apply`](Self::apply).
    pub fn apply_with_history(&self, x: &[f64], before: f64) -> Vec<f64> {
        self.apply_with_history_each(x, before, |_| {})
    }

    /// [`Self::apply_with_history`], handing each output sample to `each` in record order as
    /// it leaves the cascade, so that figures of the output can be formed in the same loop.
    pub(crate) fn apply_with_history_each(
        &self,
        x: &[f64],
        before: f64,
        mut each: impl FnMut(f64),
    ) -> Vec<f64> {
        let mut y = x.to_vec();
        let each = &mut each;
        // Each section alone is one long chain of dependent multiply-adds; run sample by sample
        // through all of them, the chains of neighbouring sections overlap in the CPU. Same
        // arithmetic per section, so the same numbers as section after section.
        match self.sections.as_slice() {
            [a] => run_interleaved([a], &mut y, before, each),
            [a, b] => run_interleaved([a, b], &mut y, before, each),
            [a, b, c] => run_interleaved([a, b, c], &mut y, before, each),
            [a, b, c, d] => run_interleaved([a, b, c, d], &mut y, before, each),
            [a, b, c, d, e] => run_interleaved([a, b, c, d, e], &mut y, before, each),
            sections => {
                // The input of each section at steady state: `before` times the DC gains ahead.
                let mut u0 = before;
                for s in sections {
                    u0 = s.run_from(&mut y, u0);
                }
                y.iter().for_each(|&v| each(v));
            }
        }
        y
    }

    /// Zero-phase (forward–backward) filtering of `x`: the filter runs forward, then backward
    /// over the reversed output, so the phase cancels and the magnitude response is |H|² (a
    /// Butterworth's −3 dB cut-off becomes a gain of 0.5). To tame the start-up transients at
    /// both ends, `x` is extended by `pad` samples of its odd reflection about each end value
    /// (2·x₀ − x_k) and each pass starts in the steady state for the first input value
    /// (as SciPy's `sosfiltfilt` does); `pad` is clamped to N − 1. Output has the length of `x`.
    pub fn apply_zero_phase(&self, x: &[f64], pad: usize) -> Vec<f64> {
        let n = x.len();
        if n == 0 {
            return Vec::new();
        }
        let pad = pad.min(n - 1);
        let (first, last) = (x[0], x[n - 1]);
        let mut ext = Vec::with_capacity(n + 2 * pad);
        ext.extend((1..=pad).rev().map(|k| 2.0 * first - x[k]));
        ext.extend_from_slice(x);
        ext.extend((1..=pad).map(|k| 2.0 * last - x[n - 1 - k]));
        self.run_from_steady_state(&mut ext);
        ext.reverse();
        self.run_from_steady_state(&mut ext);
        ext.reverse();
        ext.drain(..pad);
        ext.truncate(n);
        ext
    }

    /// Runs the cascade over `x` in place, each section starting in the state it would have
    /// after a long constant input equal to its first input sample.
    fn run_from_steady_state(&self, x: &mut [f64]) {
        for s in &self.sections {
            let u0 = x.first().copied().unwrap_or(0.0);
            s.run_from(x, u0);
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
