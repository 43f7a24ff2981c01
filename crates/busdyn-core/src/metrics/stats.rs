//! Descriptive statistics of a sampled signal (the paper's Table 3) and a percentile that
//! matches numpy's default.

use serde::Serialize;

use super::{input_checks, reduce};
use crate::error::{BusdynError, Result};

/// The statistics the paper's Table 3 reports for a time history, in the signal's own unit
/// (e.g. m/s² for an acceleration, N for a tyre load).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SignalStats {
    /// Largest sample.
    pub max: f64,
    /// Smallest sample.
    pub min: f64,
    /// Arithmetic mean.
    pub mean: f64,
    /// Dispersion as the paper uses the word: the population variance Σ(x − mean)²/N (unit²).
    pub dispersion: f64,
    /// Population standard deviation, √dispersion.
    pub std: f64,
    /// Root mean square √(Σx²/N) (includes the mean, unlike `std`).
    pub rms: f64,
}

/// How one statistic is read from a [`SignalStats`].
pub type Statistic = fn(&SignalStats) -> f64;

impl SignalStats {
    /// The rows of the paper's Table 3, in its order: each statistic's name and its value in a
    /// [`SignalStats`] (the dispersion in the signal's unit squared).
    pub const TABLE3_ROWS: [(&'static str, Statistic); 6] = [
        ("maximum", |s| s.max),
        ("minimum", |s| s.min),
        ("mean", |s| s.mean),
        ("dispersion", |s| s.dispersion),
        ("standard deviation", |s| s.std),
        ("RMS", |s| s.rms),
    ];

    /// Statistics of `x`. Errors if `x` is empty or holds a non-finite sample (index reported).
    pub fn of(x: &[f64]) -> Result<Self> {
        input_checks::signal("signal statistics", x, 1, "one value at least")?;
        Ok(Self::of_checked(x))
    }

    /// [`Self::of`] of a signal its caller has already checked (non-empty, finite).
    pub(crate) fn of_checked(x: &[f64]) -> Self {
        let n = x.len() as f64;
        let [max, min, sum] = reduce::lanes3(
            x,
            [f64::NEG_INFINITY, f64::INFINITY, 0.0],
            // Plain comparisons: the record is finite, so f64::max's NaN handling (three more
            // instructions per lane) has nothing to do.
            |a, v| {
                [
                    if v > a[0] { v } else { a[0] },
                    if v < a[1] { v } else { a[1] },
                    a[2] + v,
                ]
            },
            |a, b| [a[0].max(b[0]), a[1].min(b[1]), a[2] + b[2]],
        );
        // Two passes: the variance from Σ(x − mean)² does not cancel catastrophically when the
        // mean is large against the spread (tyre loads: 64 kN ± 5 kN). The second pass also
        // corrects the mean for the rounding of Σx (so a constant signal has exactly zero spread).
        let rough = sum / n;
        let [dev, sq_dev, sq] = reduce::lanes3(
            x,
            [0.0; 3],
            |a, v| {
                let d = v - rough;
                [a[0] + d, a[1] + d * d, a[2] + v * v]
            },
            |a, b| [a[0] + b[0], a[1] + b[1], a[2] + b[2]],
        );
        let mean = rough + dev / n;
        let dispersion = ((sq_dev - dev * dev / n) / n).max(0.0);
        Self {
            max,
            min,
            mean,
            dispersion,
            std: dispersion.sqrt(),
            rms: (sq / n).sqrt(),
        }
    }
}

/// Root mean square √(Σx²/N) of `x`. Errors if `x` is empty or holds a non-finite sample.
pub fn rms(x: &[f64]) -> Result<f64> {
    input_checks::signal("r.m.s.", x, 1, "one value at least")?;
    Ok(rms_checked(x))
}

/// [`rms`] of a signal its caller has already checked (non-empty, finite).
pub(crate) fn rms_checked(x: &[f64]) -> f64 {
    rms_of_sum(reduce::sum_by(x, |v| v * v), x.len())
}

/// R.m.s. √(Σx²/N) from the sum of squares of `n` samples.
pub(crate) fn rms_of_sum(sum_squares: f64, n: usize) -> f64 {
    (sum_squares / n as f64).sqrt()
}

/// The `q`-th percentile (0 ≤ q ≤ 100) of `x` with linear interpolation between order
/// statistics — numpy's default (`method='linear'`): with the values sorted, v[(N − 1)·q/100]
/// interpolated between its two neighbours. Errors for an empty `x`, a non-finite value or a
/// `q` outside 0–100. Runs in O(N) (selection, not a full sort).
pub fn percentile(x: &[f64], q: f64) -> Result<f64> {
    input_checks::signal("percentile", x, 1, "one value at least")?;
    if !(0.0..=100.0).contains(&q) {
        return Err(BusdynError::invalid("percentile q", q, "0 to 100"));
    }
    let mut v = x.to_vec();
    let h = (v.len() - 1) as f64 * q / 100.0;
    let lo = (h.floor() as usize).min(v.len() - 1);
    let frac = h - lo as f64;
    let (_, &mut lo_val, upper) = v.select_nth_unstable_by(lo, f64::total_cmp);
    if frac == 0.0 || upper.is_empty() {
        return Ok(lo_val);
    }
    // The next order statistic is the smallest value above the selected one.
    let hi_val = upper.iter().copied().fold(f64::INFINITY, f64::min);
    Ok(lo_val + frac * (hi_val - lo_val))
}
