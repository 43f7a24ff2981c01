//! ISO 2631-1 frequency weightings (ISO 2631-1:1997 Annex A, ISO 8041-1:2017 Table 3): the
//! analog definition, its exact complex response, and a digital filter for sampled signals (see
//! docs/metrics.md, "Frequency weightings").
//!
//! Every weighting is one cascade of four analog stages (s = j2πf):
//! band-limiting high-pass `Hh = s²/(s² + ω1/Q1·s + ω1²)`, band-limiting low-pass
//! `Hl = ω2²/(s² + ω2/Q2·s + ω2²)` (Q1 = Q2 = 1/√2), acceleration–velocity transition
//! `Ht = K·(ω4²/ω3)·(s + ω3)/(s² + ω4/Q4·s + ω4²)` (numerator K·ω4² when f3 = ∞) and upward
//! step `Hs = (s² + ω5/Q5·s + ω5²)/(s² + ω6/Q6·s + ω6²)` (unity gain at high frequency, DC gain
//! (f5/f6)²). A stage whose corner is ∞ in the table is absent.

mod design;

use std::cell::RefCell;
use std::f64::consts::{FRAC_1_SQRT_2, PI};
use std::fmt;
use std::str::FromStr;

use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use super::input_checks;
use super::sos::SosFilter;
use crate::error::{BusdynError, Result};

/// Quality factor of both band-limiting Butterworth stages, 1/√2 exactly (ISO 8041-1 NOTE 1).
pub const Q_BAND_LIMIT: f64 = FRAC_1_SQRT_2;

/// Ratio of the lowest accepted sample rate to the band-limiting low-pass corner f2 (see
/// [`Weighting::min_sample_rate_hz`]).
pub const MIN_FS_OVER_F2: f64 = 2.5;

/// A frequency weighting of ISO 2631-1 (and Wb of ISO 2631-4 / ISO 8041-1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Weighting {
    /// Vertical (z) seat surface; vertical standing and recumbent (not head); feet.
    Wk,
    /// Horizontal (x, y) seat surface, standing, horizontal recumbent; backrest y, z.
    Wd,
    /// Seat-back, x axis.
    Wc,
    /// Rotational (rx, ry, rz) on the seat; input in rad/s².
    We,
    /// Motion sickness, vertical (0.1–0.5 Hz).
    Wf,
    /// Vertical recumbent, under the head.
    Wj,
    /// Vertical, rail-vehicle comfort (ISO 2631-4; ISO 8041-1 parameters, K = 1.024).
    Wb,
}

/// The parameters of one weighting (ISO 8041-1 Table 3); frequencies in Hz, `None` = ∞.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WeightingParams {
    /// High-pass band-limiting corner f1, Hz.
    pub f1_hz: f64,
    /// Low-pass band-limiting corner f2, Hz.
    pub f2_hz: f64,
    /// Transition numerator corner f3, Hz (`None`: no numerator zero).
    pub f3_hz: Option<f64>,
    /// Transition denominator corner f4, Hz (`None`: no transition stage).
    pub f4_hz: Option<f64>,
    /// Transition quality factor Q4.
    pub q4: f64,
    /// Upward-step numerator corner f5, Hz (`None` with `f6_hz`: no step stage).
    pub f5_hz: Option<f64>,
    /// Upward-step numerator quality factor Q5.
    pub q5: f64,
    /// Upward-step denominator corner f6, Hz.
    pub f6_hz: Option<f64>,
    /// Upward-step denominator quality factor Q6.
    pub q6: f64,
    /// Gain K of the transition stage (1, except Wb: 1.024).
    pub k: f64,
}

/// Which of the four analog stages a section implements (decides how it is discretised).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StageKind {
    HighPass,
    LowPass,
    Transition,
    Step,
}

/// One analog stage `(n2 s² + n1 s + n0)/(d2 s² + d1 s + d0)`, coefficients in descending
/// powers of s (ω in rad/s), with the frequency that characterises it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AnalogStage {
    pub kind: StageKind,
    pub num: [f64; 3],
    pub den: [f64; 3],
    pub corner_hz: f64,
}

impl AnalogStage {
    pub(crate) fn response(&self, f_hz: f64) -> Complex<f64> {
        let s = Complex::new(0.0, 2.0 * PI * f_hz);
        let [n2, n1, n0] = self.num;
        let [d2, d1, d0] = self.den;
        (s * s * n2 + s * n1 + n0) / (s * s * d2 + s * d1 + d0)
    }
}

impl Weighting {
    /// Names accepted on the command line and in Python, in the order of [`Weighting::ALL`].
    pub const NAMES: [&'static str; 7] = ["Wk", "Wd", "Wc", "We", "Wf", "Wj", "Wb"];

    /// All weightings, in the order ISO 2631-1 introduces them.
    pub const ALL: [Weighting; 7] = [
        Weighting::Wk,
        Weighting::Wd,
        Weighting::Wc,
        Weighting::We,
        Weighting::Wf,
        Weighting::Wj,
        Weighting::Wb,
    ];

    /// The name as ISO writes it ("Wk").
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
            Weighting::Wc => "Wc",
            Weighting::We => "We",
            Weighting::Wf => "Wf",
            Weighting::Wj => "Wj",
            Weighting::Wb => "Wb",
        }
    }

    /// All names, comma-separated, for messages ("Wk, Wd, Wc, We, Wf, Wj, Wb").
    pub fn names() -> String {
        Self::ALL.map(Weighting::name).join(", ")
    }

    /// What the weighting is for (ISO 2631-1 Tables 1–2, ISO 2631-4).
    pub fn description(self) -> &'static str {
        match self {
            Weighting::Wk => "vertical (z) seat surface, standing, recumbent; feet",
            Weighting::Wd => "horizontal (x, y) seat surface, standing, recumbent; backrest y, z",
            Weighting::Wc => "seat-back x axis",
            Weighting::We => "rotational vibration on the seat (rad/s²)",
            Weighting::Wf => "motion sickness, vertical, 0.1–0.5 Hz",
            Weighting::Wj => "vertical recumbent, under the head",
            Weighting::Wb => "vertical, rail-vehicle comfort (ISO 2631-4)",
        }
    }

    /// The weighting's parameters (ISO 8041-1 Table 3; the same as ISO 2631-1 Annex A).
    pub fn params(self) -> WeightingParams {
        let p = |f1, f2, f3, f4, q4, f5, q5, f6, q6, k| WeightingParams {
            f1_hz: f1,
            f2_hz: f2,
            f3_hz: f3,
            f4_hz: f4,
            q4,
            f5_hz: f5,
            q5,
            f6_hz: f6,
            q6,
            k,
        };
        // Absent stages keep Q = 1 only so the struct is total; it is never used.
        #[rustfmt::skip]
        let params = match self {
            Weighting::Wk => p(0.4, 100.0, Some(12.5), Some(12.5), 0.63, Some(2.37), 0.91, Some(3.35), 0.91, 1.0),
            Weighting::Wd => p(0.4, 100.0, Some(2.0), Some(2.0), 0.63, None, 1.0, None, 1.0, 1.0),
            Weighting::Wc => p(0.4, 100.0, Some(8.0), Some(8.0), 0.63, None, 1.0, None, 1.0, 1.0),
            Weighting::We => p(0.4, 100.0, Some(1.0), Some(1.0), 0.63, None, 1.0, None, 1.0, 1.0),
            Weighting::Wf => p(0.08, 0.63, None, Some(0.25), 0.86, Some(0.0625), 0.80, Some(0.10), 0.80, 1.0),
            Weighting::Wj => p(0.4, 100.0, None, None, 1.0, Some(3.75), 0.91, Some(5.32), 0.91, 1.0),
            Weighting::Wb => p(0.4, 100.0, Some(16.0), Some(16.0), 0.55, Some(2.5), 0.90, Some(4.0), 0.95, 1.024),
        };
        params
    }

    /// The frequency range the weighting is defined for in ISO 2631-1, Hz: 0.5–80 Hz, except
    /// Wf (motion sickness) 0.1–0.5 Hz.
    pub fn band_hz(self) -> (f64, f64) {
        match self {
            Weighting::Wf => (0.1, 0.5),
            _ => (0.5, 80.0),
        }
    }

    /// The analog stages present for this weighting, in the order Hh, Hl, Ht, Hs.
    pub(crate) fn stages(self) -> impl Iterator<Item = AnalogStage> {
        let p = self.params();
        let w = |f: f64| 2.0 * PI * f;
        let (w1, w2) = (w(p.f1_hz), w(p.f2_hz));
        let hh = AnalogStage {
            kind: StageKind::HighPass,
            num: [1.0, 0.0, 0.0],
            den: [1.0, w1 / Q_BAND_LIMIT, w1 * w1],
            corner_hz: p.f1_hz,
        };
        // K belongs to Ht (ISO 8041); a weighting without Ht would carry it on Hl.
        let k_on_hl = if p.f4_hz.is_none() { p.k } else { 1.0 };
        let hl = AnalogStage {
            kind: StageKind::LowPass,
            num: [0.0, 0.0, k_on_hl * w2 * w2],
            den: [1.0, w2 / Q_BAND_LIMIT, w2 * w2],
            corner_hz: p.f2_hz,
        };
        let ht = p.f4_hz.map(|f4| {
            let w4 = w(f4);
            let num = match p.f3_hz {
                Some(f3) => [0.0, p.k * w4 * w4 / w(f3), p.k * w4 * w4],
                None => [0.0, 0.0, p.k * w4 * w4],
            };
            AnalogStage {
                kind: StageKind::Transition,
                num,
                den: [1.0, w4 / p.q4, w4 * w4],
                corner_hz: f4,
            }
        });
        let hs = match (p.f5_hz, p.f6_hz) {
            (Some(f5), Some(f6)) => {
                let (w5, w6) = (w(f5), w(f6));
                Some(AnalogStage {
                    kind: StageKind::Step,
                    num: [1.0, w5 / p.q5, w5 * w5],
                    den: [1.0, w6 / p.q6, w6 * w6],
                    corner_hz: (f5 * f6).sqrt(),
                })
            }
            _ => None,
        };
        [Some(hh), Some(hl), ht, hs].into_iter().flatten()
    }

    /// Exact complex response of the analog cascade at `f_hz` (dimensionless; negative
    /// frequencies give the complex conjugate). H(0) = 0 for every weighting.
    pub fn response(self, f_hz: f64) -> Complex<f64> {
        self.stages().map(|s| s.response(f_hz)).product()
    }

    /// Weighting factor |H(j2πf)| at `f_hz` (dimensionless; ISO tables list it ×1000).
    pub fn magnitude(self, f_hz: f64) -> f64 {
        self.response(f_hz).norm()
    }

    /// [`response`](Self::response) at a frequency given by a user: a non-finite frequency is
    /// an error, not a NaN.
    pub fn response_at(self, f_hz: f64) -> Result<Complex<f64>> {
        if !f_hz.is_finite() {
            return Err(BusdynError::invalid(
                format!("{self} weighting frequency (Hz)"),
                f_hz,
                "a finite frequency",
            ));
        }
        Ok(self.response(f_hz))
    }

    /// Lowest sample rate [`design`](Self::design) accepts, Hz: 2.5·f2 = 250 Hz for the
    /// weightings band-limited at 100 Hz, 1.575 Hz for Wf.
    ///
    /// Why 2.5·f2 rather than the bare 2·f2: the band-limiting pole pair at f2 must lie below the
    /// Nyquist frequency to be realised at all, and with the 25 % margin the whole ISO 2631-1
    /// band (80 Hz, or 0.5 Hz for Wf) lies below 0.64 × Nyquist, where the designed filter stays
    /// within 0.15 dB of the analog weighting and meets the ISO 8041-1 Table 5 tolerances (which
    /// it does in every one-third-octave band up to 125 Hz below 0.9 × Nyquist). Nearer 2·f2
    /// the upper bands degrade quickly.
    pub fn min_sample_rate_hz(self) -> f64 {
        MIN_FS_OVER_F2 * self.params().f2_hz
    }

    /// Digital filter for sample rate `fs_hz`: one second-order section per analog stage.
    ///
    /// Design (chosen so |H_digital| follows the analog magnitude closely up to the band top):
    /// - Hh and Hs: bilinear transform pre-warped at the stage's corner (f1; √(f5·f6)). Both are
    ///   flat from a decade above their corners, where warping only compresses a flat response,
    ///   and the high-pass keeps its exact double zero at DC.
    /// - Hl and Ht: poles matched exactly (z = e^{sT}), numerator fitted by weighted least
    ///   squares to the analog |H|² (relative error, 256 log-spaced frequencies from a thirtieth
    ///   of the corner to Nyquist, weight 0.1 above f2) and factored to minimum phase. These
    ///   stages roll off across the upper band, where a bilinear transform loses 0.1–0.5 dB.
    ///
    /// Result: within 0.03 dB of the analog magnitude over the band at fs ≥ 1 kHz (0.05 dB at
    /// 500 Hz); see the crate tests for the measured figures. The phase equals the analog phase
    /// plus a pure time advance of about one sample (the minimum-phase digital filter does not
    /// reproduce the delay implied by the analog roll-off beyond Nyquist); a constant time shift
    /// changes none of the ISO 2631-1 metrics.
    ///
    /// Errors if `fs_hz` is not positive and finite, or is below
    /// [`min_sample_rate_hz`](Self::min_sample_rate_hz).
    ///
    /// ISO 2631-1:1997 Table 3 gives Wk a factor of 1.054 at 6.3 Hz (its maximum) and 0.482 at
    /// 1 Hz; the filter at 1 kHz follows:
    ///
    /// ```
    /// use busdyn_core::metrics::weighting::Weighting;
    ///
    /// let wk = Weighting::Wk.design(1000.0)?;
    /// assert!((wk.magnitude(6.3) / 1.054 - 1.0).abs() < 3e-3);
    /// assert!((wk.magnitude(1.0) / 0.482 - 1.0).abs() < 3e-3);
    /// assert!(Weighting::Wk.design(200.0).is_err()); // below 2.5 × 100 Hz
    /// # Ok::<(), busdyn_core::BusdynError>(())
    /// ```
    pub fn design(self, fs_hz: f64) -> Result<SosFilter> {
        input_checks::sample_rate(&format!("{self} weighting"), fs_hz)?;
        let min = self.min_sample_rate_hz();
        if fs_hz < min {
            return Err(BusdynError::signal(
                format!("{self} weighting"),
                format!(
                    "sample rate {fs_hz} Hz is too low: {self} needs fs ≥ {min} Hz \
                     ({MIN_FS_OVER_F2} × its {} Hz band-limiting frequency, so the digital filter \
                     follows the ISO weighting over its band); use a smaller time step",
                    self.params().f2_hz
                ),
            ));
        }
        // A sweep designs the same filter for every case: the least-squares fit behind it costs
        // more than filtering a 7 s record, so each thread keeps its last few designs.
        type Key = (Weighting, u64);
        thread_local! {
            static DESIGNS: RefCell<Vec<(Key, SosFilter)>> = const { RefCell::new(Vec::new()) };
        }
        let key = (self, fs_hz.to_bits());
        if let Some(f) = DESIGNS.with(|c| {
            c.borrow()
                .iter()
                .find(|(k, _)| *k == key)
                .map(|(_, f)| f.clone())
        }) {
            return Ok(f);
        }
        let filter = design::design(self, fs_hz)?;
        DESIGNS.with(|c| {
            let mut c = c.borrow_mut();
            if c.len() >= 8 {
                c.remove(0);
            }
            c.push((key, filter.clone()));
        });
        Ok(filter)
    }
}

impl fmt::Display for Weighting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Weighting {
    type Err = BusdynError;

    /// Parses a name case-insensitively ("Wk", "wk", "WK").
    fn from_str(s: &str) -> Result<Self> {
        let t = s.trim();
        Self::ALL
            .into_iter()
            .find(|w| w.name().eq_ignore_ascii_case(t))
            .ok_or_else(|| {
                BusdynError::invalid("weighting", s, format!("one of {}", Self::names()))
            })
    }
}

/// Weights `signal` (sampled at `fs_hz`, any unit) with `w` through the digital filter of
/// [`Weighting::design`], causally, starting in the steady state of the record's mean (see
/// [`crate::metrics::SosFilter::apply_with_history`]): the same as removing the mean and
/// filtering from rest, since every weighting blocks DC. Output has the unit of the input.
/// Errors for an empty or non-finite signal and for a sample rate the weighting cannot use.
pub fn weight(signal: &[f64], fs_hz: f64, w: Weighting) -> Result<Vec<f64>> {
    let what = format!("{w} weighting");
    input_checks::signal(&what, signal, 1, "a signal to weight")?;
    let filter = w.design(fs_hz)?;
    let mean = super::reduce::sum(signal) / signal.len() as f64;
    Ok(filter.apply_with_history(signal, mean))
}
