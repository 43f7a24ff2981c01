//! Power spectral density by Welch's method (averaged modified periodograms), one-sided, in
//! units²/Hz, with the conventions of MATLAB `pwelch` and SciPy `welch` (docs/metrics.md,
//! "Welch power spectral density"):
//! segments of L samples starting every L − overlap samples (trailing samples that do not fill a
//! segment are dropped), each detrended, windowed, zero-padded to nfft and transformed;
//! G(f_k) = c_k·mean |FFT(w·x)|² / (fs·Σw²) at f_k = k·fs/nfft, k = 0..=nfft/2, with c_k = 2
//! except at DC and (even nfft) Nyquist.

use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

use super::freq_domain::one_sided_factor;
use super::input_checks;
use super::weighting::Weighting;
use crate::error::{BusdynError, Result};

/// Data window applied to each segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Window {
    /// Periodic (DFT-even) Hann, `w(n) = 0.5 − 0.5·cos(2πn/L)`: SciPy's default.
    HannPeriodic,
    /// Symmetric Hamming, `w(n) = 0.54 − 0.46·cos(2πn/(L−1))`: MATLAB's `hamming`, pwelch's default.
    HammingSymmetric,
    /// All ones.
    Rectangular,
}

impl Window {
    /// The `len` window coefficients.
    pub fn coefficients(self, len: usize) -> Vec<f64> {
        (0..len)
            .map(|n| match self {
                Window::HannPeriodic => 0.5 - 0.5 * (2.0 * PI * n as f64 / len as f64).cos(),
                Window::HammingSymmetric if len > 1 => {
                    0.54 - 0.46 * (2.0 * PI * n as f64 / (len - 1) as f64).cos()
                }
                Window::HammingSymmetric | Window::Rectangular => 1.0,
            })
            .collect()
    }

    fn name(self) -> &'static str {
        match self {
            Window::HannPeriodic => "hann",
            Window::HammingSymmetric => "hamming",
            Window::Rectangular => "rectangular",
        }
    }
}

impl fmt::Display for Window {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Window {
    type Err = BusdynError;

    /// "hann", "hamming", "rectangular" (also "rect", "boxcar"), case-insensitive.
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "hann" | "hanning" => Ok(Window::HannPeriodic),
            "hamming" => Ok(Window::HammingSymmetric),
            "rectangular" | "rect" | "boxcar" => Ok(Window::Rectangular),
            _ => Err(BusdynError::invalid(
                "window",
                s,
                "hann (periodic), hamming (symmetric) or rectangular",
            )),
        }
    }
}

/// Trend removed from each segment before windowing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Detrend {
    /// Nothing removed (MATLAB pwelch).
    None,
    /// The segment mean (SciPy's default, `detrend='constant'`).
    Constant,
    /// The least-squares straight line over the segment (`detrend='linear'`).
    Linear,
}

impl FromStr for Detrend {
    type Err = BusdynError;

    /// "none", "constant" (or "mean"), "linear", case-insensitive.
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "none" | "false" => Ok(Detrend::None),
            "constant" | "mean" => Ok(Detrend::Constant),
            "linear" => Ok(Detrend::Linear),
            _ => Err(BusdynError::invalid(
                "detrend",
                s,
                "none, constant or linear",
            )),
        }
    }
}

/// Settings of [`welch`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct WelchConfig {
    /// Window applied to each segment.
    pub window: Window,
    /// Segment length L, samples (2 ≤ L ≤ N).
    pub segment_len: usize,
    /// Samples shared by consecutive segments (< L).
    pub overlap: usize,
    /// FFT length (≥ L; the segment is zero-padded). Bin spacing fs/nfft.
    pub nfft: usize,
    /// Trend removed from each segment.
    pub detrend: Detrend,
}

impl WelchConfig {
    /// MATLAB `pwelch(x)` defaults for a record of `n` samples: L = ⌊N/4.5⌋ (eight segments
    /// with 50 % overlap), overlap ⌊L/2⌋, symmetric Hamming, nfft = max(256, next power of two
    /// ≥ L), no detrending. For N = 14 600: L = 3244, overlap 1622, nfft 4096, 8 segments.
    pub fn matlab_default(n: usize) -> Self {
        let l = (n as f64 / 4.5).floor() as usize;
        Self {
            window: Window::HammingSymmetric,
            segment_len: l,
            overlap: l / 2,
            nfft: l.max(1).next_power_of_two().max(256),
            detrend: Detrend::None,
        }
    }

    /// SciPy `welch(x, fs, nperseg=nperseg)` defaults: periodic Hann, overlap ⌊nperseg/2⌋,
    /// nfft = nperseg, constant (mean) detrending.
    pub fn scipy_like(nperseg: usize) -> Self {
        Self {
            window: Window::HannPeriodic,
            segment_len: nperseg,
            overlap: nperseg / 2,
            nfft: nperseg,
            detrend: Detrend::Constant,
        }
    }

    /// Number of segments a record of `n` samples yields: ⌊(N − overlap)/(L − overlap)⌋
    /// (0 if the configuration is invalid for `n`).
    pub fn n_segments(&self, n: usize) -> usize {
        if self.overlap >= self.segment_len || self.segment_len > n {
            return 0;
        }
        (n - self.overlap) / (self.segment_len - self.overlap)
    }

    /// Checks the configuration against a record of `n` samples.
    pub fn validate(&self, n: usize) -> Result<()> {
        let l = self.segment_len;
        if l < 2 || l > n {
            return Err(BusdynError::invalid(
                "Welch segment_len",
                l,
                format!("2 to the record length {n} samples"),
            ));
        }
        if self.overlap >= l {
            return Err(BusdynError::invalid(
                "Welch overlap",
                self.overlap,
                format!("less than segment_len = {l}"),
            ));
        }
        if self.nfft < l {
            return Err(BusdynError::invalid(
                "Welch nfft",
                self.nfft,
                format!("at least segment_len = {l}"),
            ));
        }
        // Zero-padding beyond 2^26 points (512 MiB of spectrum) adds no information and would
        // exhaust memory long before it finished.
        if self.nfft > MAX_NFFT {
            return Err(BusdynError::invalid(
                "Welch nfft",
                self.nfft,
                format!("at most 2^26 = {MAX_NFFT}"),
            ));
        }
        Ok(())
    }
}

/// Largest FFT length Welch accepts.
pub const MAX_NFFT: usize = 1 << 26;

/// A one-sided power spectral density.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Psd {
    /// Bin frequencies k·fs/nfft, Hz, from 0 to fs/2 (or just below for odd nfft).
    pub freq_hz: Vec<f64>,
    /// Density at each bin, (signal unit)²/Hz.
    pub density: Vec<f64>,
}

impl Psd {
    /// Bin spacing fs/nfft, Hz (0 for a single bin).
    pub fn df_hz(&self) -> f64 {
        self.freq_hz.get(1).copied().unwrap_or(0.0)
    }

    /// Σ G(f_k)·Δf over all bins: the mean square of the (detrended, windowed) record, in
    /// (signal unit)². Equals the record's mean square exactly for a rectangular window
    /// without overlap or detrending when the segments tile the record.
    pub fn total_power(&self) -> f64 {
        self.density.iter().sum::<f64>() * self.df_hz()
    }

    /// Σ G·Δf over the bins with f_lo ≤ f ≤ f_hi, (signal unit)².
    pub fn band_power(&self, f_lo_hz: f64, f_hi_hz: f64) -> f64 {
        self.freq_hz
            .iter()
            .zip(&self.density)
            .filter(|(f, _)| (f_lo_hz..=f_hi_hz).contains(*f))
            .map(|(_, g)| g)
            .sum::<f64>()
            * self.df_hz()
    }

    /// Weighted r.m.s. by the PSD route, a_w = √(Σ |W(f_k)|²·G(f_k)·Δf) (ISO 2631-1 6.4 with
    /// |W|², not |W|), over all bins 0…fs/2 with the exact analog weighting.
    pub fn weighted_rms(&self, w: Weighting) -> f64 {
        let sum: f64 = self
            .freq_hz
            .iter()
            .zip(&self.density)
            .map(|(&f, &g)| w.magnitude(f).powi(2) * g)
            .sum();
        (sum * self.df_hz()).sqrt()
    }
}

/// Welch PSD of `x` sampled at `fs_hz` (see the module docs for the exact definition). Errors
/// for fs ≤ 0, a non-finite sample (index reported), or a configuration that does not fit the
/// record (segment_len < 2 or > N, overlap ≥ segment_len, nfft < segment_len).
///
/// A sine of amplitude A has power A²/2 (Parseval), all of it at its frequency:
///
/// ```
/// use busdyn_core::metrics::psd::{WelchConfig, welch};
///
/// let (fs, a, f0) = (1000.0, 2.0, 50.0);
/// let x: Vec<f64> = (0..10_000)
///     .map(|i| a * (2.0 * std::f64::consts::PI * f0 * i as f64 / fs).sin())
///     .collect();
/// let psd = welch(&x, fs, &WelchConfig::scipy_like(1000))?; // Hann, 1 Hz bins
/// assert!((psd.total_power() - a * a / 2.0).abs() < 1e-9);
/// assert!((psd.band_power(49.0, 51.0) - a * a / 2.0).abs() < 1e-9);
/// # Ok::<(), busdyn_core::BusdynError>(())
/// ```
pub fn welch(x: &[f64], fs_hz: f64, cfg: &WelchConfig) -> Result<Psd> {
    let what = "Welch PSD";
    input_checks::sample_rate(what, fs_hz)?;
    input_checks::signal(what, x, 2, "two samples make the shortest segment")?;
    cfg.validate(x.len())?;
    let (l, nfft) = (cfg.segment_len, cfg.nfft);
    let hop = l - cfg.overlap;
    let n_seg = cfg.n_segments(x.len());

    let window = cfg.window.coefficients(l);
    let win_power: f64 = window.iter().map(|w| w * w).sum();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(nfft);
    // Buffers reused across segments: no allocation inside the loop.
    let mut buf = fft.make_input_vec();
    let mut spectrum = fft.make_output_vec();
    let mut scratch = fft.make_scratch_vec();
    let mut acc = vec![0.0; spectrum.len()];
    for s in 0..n_seg {
        let seg = &x[s * hop..s * hop + l];
        buf[..l].copy_from_slice(seg);
        buf[l..].fill(0.0); // realfft leaves its input as scratch: re-pad every time
        detrend(&mut buf[..l], cfg.detrend);
        buf[..l].iter_mut().zip(&window).for_each(|(v, w)| *v *= w);
        fft.process_with_scratch(&mut buf, &mut spectrum, &mut scratch)
            .map_err(|e| BusdynError::Numerical {
                what: what.into(),
                message: format!("FFT failed: {e}"),
            })?;
        acc.iter_mut()
            .zip(&spectrum)
            .for_each(|(a, c)| *a += c.norm_sqr());
    }
    let scale = 1.0 / (n_seg as f64 * fs_hz * win_power);
    let density = acc
        .iter()
        .enumerate()
        .map(|(k, a)| a * scale * one_sided_factor(k, nfft))
        .collect();
    let freq_hz = (0..acc.len())
        .map(|k| k as f64 * fs_hz / nfft as f64)
        .collect();
    Ok(Psd { freq_hz, density })
}

/// Removes the mean or the least-squares line from `seg` in place.
fn detrend(seg: &mut [f64], how: Detrend) {
    let n = seg.len() as f64;
    match how {
        Detrend::None => {}
        Detrend::Constant => {
            let mean = seg.iter().sum::<f64>() / n;
            seg.iter_mut().for_each(|v| *v -= mean);
        }
        Detrend::Linear => {
            // Centred abscissa: slope = Σ(t − t̄)(x − x̄) / Σ(t − t̄)², intercept at t̄ = mean.
            let t_mean = (n - 1.0) / 2.0;
            let x_mean = seg.iter().sum::<f64>() / n;
            let (mut sxy, mut sxx) = (0.0, 0.0);
            for (i, &v) in seg.iter().enumerate() {
                let dt = i as f64 - t_mean;
                sxy += dt * (v - x_mean);
                sxx += dt * dt;
            }
            let slope = sxy / sxx;
            for (i, v) in seg.iter_mut().enumerate() {
                *v -= x_mean + slope * (i as f64 - t_mean);
            }
        }
    }
}
