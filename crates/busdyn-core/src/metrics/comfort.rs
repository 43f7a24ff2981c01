//! ISO 2631-1:1997 clause 6 evaluation of a frequency-weighted acceleration a_w(t): the basic
//! method (r.m.s.), the additional methods (running r.m.s., MTVV, VDV), the crest factor and
//! the checks of 6.2.2 / 6.3.3 that say when the basic method is not enough; and
//! [`ComfortMetrics`], which runs all of it on an unweighted signal.
//!
//! Functions named for weighted quantities take the *weighted* signal (m/s², or rad/s² with We),
//! sampled uniformly at `fs_hz`; each sample stands for an interval 1/fs, so a record of N
//! samples lasts T = N/fs.

use serde::Serialize;

use super::comfort_label::{self, ComfortLabel};
use super::freq_domain;
use super::stats;
use super::weighting::Weighting;
use super::{input_checks, reduce};
use crate::error::{BusdynError, Result};

/// Integration time of the running r.m.s. that ISO 2631-1 recommends for MTVV ("slow"), s.
pub const DEFAULT_TAU_S: f64 = 1.0;
/// 6.2.2: above this crest factor the basic method may underestimate the effect of shocks.
pub const CREST_FACTOR_LIMIT: f64 = 9.0;
/// 6.3.3, Eq. (6): additional methods are important when MTVV/a_w exceeds this.
pub const MTVV_RATIO_LIMIT: f64 = 1.5;
/// 6.3.3, Eq. (7): additional methods are important when VDV/(a_w·T^¼) exceeds this.
pub const VDV_RATIO_LIMIT: f64 = 1.75;
/// Factor of the estimated VDV, eVDV = 1.4·a_w·T^¼ (BS 6841; for low crest factors).
pub const EVDV_FACTOR: f64 = 1.4;

/// Weighted r.m.s. a_w = √(mean a_w(t)²) (ISO 2631-1 Eq. 1), in the signal's unit.
/// Errors for an empty or non-finite signal.
pub fn weighted_rms(aw: &[f64]) -> Result<f64> {
    input_checks::signal("weighted r.m.s.", aw, 1, "one value at least")?;
    stats::rms(aw)
}

/// Number of samples in a running-r.m.s. window of `tau_s` seconds at `fs_hz`: round(τ·fs).
/// Errors if τ or fs is not positive and finite, or the window would hold no sample.
pub fn window_samples(fs_hz: f64, tau_s: f64) -> Result<usize> {
    input_checks::sample_rate("running r.m.s.", fs_hz)?;
    input_checks::positive("running r.m.s. integration time tau_s", tau_s, " s")?;
    let n = (tau_s * fs_hz).round();
    if n < 1.0 {
        return Err(BusdynError::invalid(
            "running r.m.s. integration time tau_s",
            tau_s,
            format!("at least one sample period, 1/fs = {} s", 1.0 / fs_hz),
        ));
    }
    Ok(n as usize)
}

/// Calls `emit` with the linear running mean square at every sample (see
/// [`running_rms_linear`]), without storing the history.
fn running_ms_linear(aw: &[f64], n: usize, mut emit: impl FnMut(f64)) {
    let inv = 1.0 / n as f64;
    let mut sum = 0.0;
    // Samples left to the end of the current block: (k + 1) % n == 0 without a division.
    let mut to_block_end = n;
    for (k, &v) in aw.iter().enumerate() {
        sum += v * v;
        if k >= n {
            sum -= aw[k - n] * aw[k - n];
        }
        to_block_end -= 1;
        if to_block_end == 0 {
            to_block_end = n;
            // The window is now exactly one block: re-sum it so add/subtract rounding cannot
            // accumulate (after a large shock the residue would swamp small later values).
            sum = aw[k + 1 - n..=k].iter().map(|x| x * x).sum();
        }
        emit(sum.max(0.0) * inv);
    }
}

/// Linear running r.m.s. (ISO 2631-1 Eq. 2): at each sample k,
/// √((1/τ)∫_{t_k−τ}^{t_k} a_w² dt) = √(mean of a_w² over the last round(τ·fs) samples).
///
/// Start-up convention: the signal is taken as zero before its first sample (a record that
/// starts at rest), so the first τ of the output under-reads; the output has one value per
/// input sample. Errors for an empty or non-finite signal, or a bad fs or τ.
pub fn running_rms_linear(aw: &[f64], fs_hz: f64, tau_s: f64) -> Result<Vec<f64>> {
    input_checks::signal("linear running r.m.s.", aw, 1, "one value at least")?;
    let n = window_samples(fs_hz, tau_s)?;
    let mut out = Vec::with_capacity(aw.len());
    running_ms_linear(aw, n, |ms| out.push(ms.sqrt()));
    Ok(out)
}

/// Exponential running r.m.s. (ISO 2631-1 Eq. 3),
/// √((1/τ)∫_{−∞}^{t} a_w²(s)·e^{(s−t)/τ} ds), discretised as the one-pole recursion
/// m_k = m_{k−1} + α(a_k² − m_{k−1}) with α = 1 − e^{−1/(τ·fs)} (exact for a_w² held over each
/// sample; unit gain for a constant input).
///
/// Start-up convention: m_{−1} = 0 (at rest before the first sample). For a steady sine the
/// output ripples at twice its frequency, so its maximum exceeds a_w. Errors as
/// [`running_rms_linear`].
pub fn running_rms_exponential(aw: &[f64], fs_hz: f64, tau_s: f64) -> Result<Vec<f64>> {
    input_checks::signal("exponential running r.m.s.", aw, 1, "one value at least")?;
    let alpha = exp_alpha(fs_hz, tau_s)?;
    let mut m = 0.0;
    Ok(aw
        .iter()
        .map(|&v| {
            m += alpha * (v * v - m);
            m.sqrt()
        })
        .collect())
}

fn exp_alpha(fs_hz: f64, tau_s: f64) -> Result<f64> {
    input_checks::sample_rate("exponential running r.m.s.", fs_hz)?;
    input_checks::positive("running r.m.s. integration time tau_s", tau_s, " s")?;
    Ok(-(-1.0 / (tau_s * fs_hz)).exp_m1())
}

fn check_mtvv(what: &str, aw: &[f64], fs_hz: f64, tau_s: f64) -> Result<usize> {
    let n = window_samples(fs_hz, tau_s)?;
    input_checks::signal(
        what,
        aw,
        n,
        &format!("one full τ = {tau_s} s window at fs = {fs_hz} Hz"),
    )?;
    Ok(n)
}

/// Maximum transient vibration value (ISO 2631-1 Eq. 4): the largest linear running r.m.s.
/// with integration time `tau_s` (ISO recommends 1 s), in the signal's unit.
///
/// Because the zero-padded start can only lower the running value, this is the maximum over
/// the full windows. Errors if the record is shorter than one window, round(τ·fs) samples.
pub fn mtvv(aw: &[f64], fs_hz: f64, tau_s: f64) -> Result<f64> {
    let n = check_mtvv("MTVV", aw, fs_hz, tau_s)?;
    Ok(mtvv_checked(aw, n))
}

/// [`mtvv`] of a checked signal with a window of `n` samples.
fn mtvv_checked(aw: &[f64], n: usize) -> f64 {
    let mut max_ms = 0.0f64;
    running_ms_linear(aw, n, |ms| max_ms = max_ms.max(ms));
    max_ms.sqrt()
}

/// MTVV from the exponential running r.m.s. ([`running_rms_exponential`]), in the signal's
/// unit. Errors as [`mtvv`] (the record must span at least τ).
pub fn mtvv_exponential(aw: &[f64], fs_hz: f64, tau_s: f64) -> Result<f64> {
    check_mtvv("exponential MTVV", aw, fs_hz, tau_s)?;
    Ok(mtvv_exponential_checked(aw, exp_alpha(fs_hz, tau_s)?))
}

/// [`mtvv_exponential`] of a checked signal with the recursion's α.
fn mtvv_exponential_checked(aw: &[f64], alpha: f64) -> f64 {
    let mut m = ExpRunningMs::new(alpha);
    aw.iter().for_each(|&v| m.push(v));
    m.mtvv()
}

/// The exponential running mean square m_k = m_{k−1} + α (a_k² − m_{k−1}) from m_{−1} = 0,
/// fed one sample at a time, and its largest value.
struct ExpRunningMs {
    alpha: f64,
    m: f64,
    max: f64,
}

impl ExpRunningMs {
    fn new(alpha: f64) -> Self {
        Self {
            alpha,
            m: 0.0,
            max: 0.0,
        }
    }

    #[inline(always)]
    fn push(&mut self, v: f64) {
        self.m += self.alpha * (v * v - self.m);
        self.max = self.max.max(self.m);
    }

    /// The maximum of the running r.m.s., in the signal's unit.
    fn mtvv(&self) -> f64 {
        self.max.sqrt()
    }
}

/// Vibration dose value (ISO 2631-1 Eq. 5), VDV = (∫₀ᵀ a_w⁴ dt)^¼ = (Σ a_k⁴/fs)^¼, in
/// m/s^1.75 for a_w in m/s². Not divided by T (that would be the r.m.q.).
/// Errors for an empty or non-finite signal or fs ≤ 0.
pub fn vdv(aw: &[f64], fs_hz: f64) -> Result<f64> {
    input_checks::sample_rate("VDV", fs_hz)?;
    input_checks::signal("VDV", aw, 1, "one value at least")?;
    Ok(vdv_checked(aw, fs_hz))
}

/// [`vdv`] of a checked signal and sample rate.
fn vdv_checked(aw: &[f64], fs_hz: f64) -> f64 {
    vdv_of(reduce::sum_by(aw, |v| (v * v) * (v * v)), fs_hz)
}

/// VDV from Σ a_k⁴ at `fs_hz`.
fn vdv_of(sum_fourths: f64, fs_hz: f64) -> f64 {
    (sum_fourths / fs_hz).powf(0.25)
}

/// Estimated VDV, eVDV = 1.4·a_w·T^¼ (m/s^1.75), from the r.m.s. `aw_rms` (m/s²) over
/// `duration_s` (s).
pub fn evdv(aw_rms: f64, duration_s: f64) -> f64 {
    EVDV_FACTOR * aw_rms * duration_s.powf(0.25)
}

/// Crest factor (ISO 2631-1 6.2.1): max |a_w(t)| / a_w — both signs of peak count, on the
/// weighted signal. Errors for an empty or non-finite signal, or one that is identically zero
/// (the ratio is undefined).
pub fn crest_factor(aw: &[f64]) -> Result<f64> {
    let rms = weighted_rms(aw)?;
    if rms == 0.0 {
        return Err(BusdynError::signal(
            "crest factor",
            "the weighted signal is identically zero, so max|a_w|/a_w is undefined",
        ));
    }
    Ok(peak(aw) / rms)
}

fn peak(x: &[f64]) -> f64 {
    reduce::max_by(x, 0.0, f64::abs)
}

/// Everything ISO 2631-1 clause 6 (and Annex C) says about one signal on one axis.
///
/// Field units: accelerations in the unit of the input signal (m/s², rad/s² for We), VDV and
/// eVDV in m/s^1.75, times in s, ratios dimensionless. Ratios that divide by a_w are `None`
/// when the weighted signal is identically zero; the indicators are then `false`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComfortMetrics {
    /// Frequency weighting applied ("Wk", …).
    pub weighting: Weighting,
    /// Sample rate, Hz.
    pub fs_hz: f64,
    /// Number of samples.
    pub n_samples: usize,
    /// Record length T = N/fs, s.
    pub duration_s: f64,
    /// Integration time of the running r.m.s. behind `mtvv` and `mtvv_exp`, s (1 s).
    pub tau_s: f64,
    /// R.m.s. of the input as given (unweighted, mean included).
    pub rms_unweighted: f64,
    /// Mean of the input as given (a static offset such as gravity), in its unit.
    pub mean_unweighted: f64,
    /// Weighted r.m.s. a_w from the time-domain filter ([`Weighting::design`]).
    pub aw: f64,
    /// Weighted r.m.s. from the exact analog |W|² on the record's FFT grid
    /// ([`freq_domain::weighted_rms_freq`]); differs from `aw` by the filter's start-up
    /// transient, its small design error, spectral leakage and — for a transient near the end of
    /// the record — the weighted response's ringing after the record ends, which this route
    /// counts and the time-domain a_w over T (the standard's definition) does not.
    pub aw_freq: f64,
    /// MTVV: maximum of the linear running r.m.s. with τ = 1 s.
    pub mtvv: f64,
    /// Maximum of the exponential running r.m.s. with τ = 1 s.
    pub mtvv_exp: f64,
    /// Vibration dose value (∫a_w⁴dt)^¼, m/s^1.75.
    pub vdv: f64,
    /// Estimated VDV 1.4·a_w·T^¼, m/s^1.75.
    pub evdv: f64,
    /// Crest factor max|a_w(t)|/a_w of the weighted signal.
    pub crest_factor: Option<f64>,
    /// MTVV / a_w (linear MTVV).
    pub mtvv_ratio: Option<f64>,
    /// VDV / (a_w·T^¼).
    pub vdv_ratio: Option<f64>,
    /// Crest factor above 9 (6.2.2).
    pub crest_factor_over_9: bool,
    /// MTVV / a_w above 1.5 (6.3.3, Eq. 6).
    pub mtvv_ratio_over_1_5: bool,
    /// VDV / (a_w·T^¼) above 1.75 (6.3.3, Eq. 7).
    pub vdv_ratio_over_1_75: bool,
    /// None of the three indicators is raised: the basic r.m.s. method is normally sufficient.
    pub basic_method_sufficient: bool,
    /// Primary Annex C reaction for `aw` (the most severe matching range, as the paper reports).
    pub comfort_label: ComfortLabel,
    /// Every Annex C reaction whose range contains `aw` (the ranges overlap).
    pub comfort_labels: Vec<ComfortLabel>,
}

impl ComfortMetrics {
    /// A warning when the record carries a large static offset (its mean exceeds 0.5 m/s² and
    /// its own fluctuation): often gravity in an accelerometer record. The weighting removes it,
    /// but the record may also be in the wrong unit or on the wrong axis.
    pub fn offset_warning(&self) -> Option<String> {
        let mean = self.mean_unweighted;
        let fluct = (self.rms_unweighted.powi(2) - mean * mean).max(0.0).sqrt();
        (mean.abs() > 0.5 && mean.abs() > fluct).then(|| {
            format!(
                "the record has a static offset of {mean:.3} (mean) against a fluctuation of \
                 {fluct:.3} (r.m.s. about the mean): gravity in the signal? The {} weighting \
                 removes it (the filter starts at the record's mean), but check the unit \
                 and the axis",
                self.weighting
            )
        })
    }

    /// Memory [`Self::compute`] takes per sample of the record, bytes (the weighted record,
    /// the frequency-domain pass's copy and complex half spectrum, with room to spare).
    pub const BYTES_PER_SAMPLE: f64 = 48.0;

    /// Weights `signal` (unweighted acceleration sampled at `fs_hz`) with `w` and evaluates it.
    ///
    /// The time-domain filter starts in the steady state of the record's mean (as if the
    /// signal had held its mean before the record began). Every ISO 2631-1 weighting blocks DC,
    /// so this is the same as removing the mean and starting from rest: a constant offset such
    /// as gravity on a DC-coupled accelerometer adds nothing, ISO 2631-1 evaluates the
    /// vibration about the static value, and the frequency-domain `aw_freq` (which removes the
    /// mean) counts the same signal. A record that starts in motion still shows a start-up
    /// transient; drop its first seconds (about 5 s for the 0.4 Hz high-pass of Wk) before
    /// calling (docs/metrics.md, "The digital filter"). `mean_unweighted` and
    /// [`Self::offset_warning`] report a large offset. Errors: fs not positive and finite; fewer
    /// samples than one τ = 1 s window (round(fs) samples, at least 2); a non-finite sample (its index is reported); fs below
    /// [`Weighting::min_sample_rate_hz`].
    pub fn compute(signal: &[f64], fs_hz: f64, w: Weighting) -> Result<Self> {
        let what = format!("{w} comfort metrics");
        input_checks::sample_rate(&what, fs_hz)?;
        let tau_s = DEFAULT_TAU_S;
        let n_tau = window_samples(fs_hz, tau_s)?;
        input_checks::signal(
            &what,
            signal,
            n_tau.max(2),
            &format!("one τ = {tau_s} s running-r.m.s. window at fs = {fs_hz} Hz"),
        )?;
        // The weighted record, and the frequency-domain a_w's copy and half spectrum.
        crate::limits::check_memory(
            &what,
            signal.len() as f64 * Self::BYTES_PER_SAMPLE,
            "a shorter record (split it and combine the parts' mean squares)",
        )?;
        let mean = reduce::sum(signal) / signal.len() as f64;
        let n = signal.len();
        let alpha = exp_alpha(fs_hz, tau_s)?;
        // The figures that read a_w once, in order, are formed as the filter hands out its
        // samples (the same sums, maxima and recursion as `rms_checked`, `vdv_checked`, `peak`
        // and `mtvv_exponential_checked`, so the same bits); they overlap the filter's chain.
        let (mut squares, mut fourths) = (reduce::StreamSum::new(n), reduce::StreamSum::new(n));
        let (mut peak_abs, mut finite) = (0.0f64, true);
        let mut exp_ms = ExpRunningMs::new(alpha);
        let weighted = w.design(fs_hz)?.apply_with_history_each(signal, mean, |v| {
            finite &= v.is_finite();
            squares.push(v * v);
            fourths.push((v * v) * (v * v));
            peak_abs = peak_abs.max(v.abs());
            exp_ms.push(v);
        });
        // Between passes over a record of any length.
        crate::cancel::check(&what)?;
        // Both records are checked once here; the figures below read them unchecked.
        if !finite {
            input_checks::finite(&format!("{what} (weighted signal)"), &weighted)?;
        }

        let duration_s = n as f64 / fs_hz;
        let aw = stats::rms_of_sum(squares.total(), n);
        let mtvv_lin = mtvv_checked(&weighted, n_tau);
        let vdv_val = vdv_of(fourths.total(), fs_hz);
        if !(aw.is_finite() && vdv_val.is_finite()) {
            // Finite samples whose squares or fourth powers overflow (|a| above ~1e77 m/s²).
            return Err(BusdynError::signal(
                what,
                format!(
                    "the weighted figures overflow (a_w {aw}, VDV {vdv_val}): the record's values \
                     (peak {peak_abs:e} m/s² weighted) are too large for their fourth powers; a \
                     vertical acceleration of a road vehicle is far smaller — check the column \
                     and its unit"
                ),
            ));
        }
        let t4 = duration_s.powf(0.25);
        let ratio = |x: f64| (aw > 0.0).then(|| x / aw);
        let crest = ratio(peak_abs);
        let mtvv_ratio = ratio(mtvv_lin);
        let vdv_ratio = ratio(vdv_val / t4);
        let over = |r: Option<f64>, limit: f64| r.is_some_and(|r| r > limit);
        let crest_factor_over_9 = over(crest, CREST_FACTOR_LIMIT);
        let mtvv_ratio_over_1_5 = over(mtvv_ratio, MTVV_RATIO_LIMIT);
        let vdv_ratio_over_1_75 = over(vdv_ratio, VDV_RATIO_LIMIT);

        Ok(Self {
            weighting: w,
            fs_hz,
            n_samples: n,
            duration_s,
            tau_s,
            rms_unweighted: stats::rms_checked(signal),
            mean_unweighted: mean,
            aw,
            aw_freq: freq_domain::weighted_rms_freq_checked(signal, fs_hz, w)?,
            mtvv: mtvv_lin,
            mtvv_exp: exp_ms.mtvv(),
            vdv: vdv_val,
            evdv: evdv(aw, duration_s),
            crest_factor: crest,
            mtvv_ratio,
            vdv_ratio,
            crest_factor_over_9,
            mtvv_ratio_over_1_5,
            vdv_ratio_over_1_75,
            basic_method_sufficient: !(crest_factor_over_9
                || mtvv_ratio_over_1_5
                || vdv_ratio_over_1_75),
            comfort_label: comfort_label::comfort_label(aw)?,
            comfort_labels: comfort_label::comfort_labels(aw)?,
        })
    }
}
