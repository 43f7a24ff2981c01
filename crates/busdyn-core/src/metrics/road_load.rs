//! Road-load figures of a tyre/axle load history (docs/metrics.md, "Road load per axle"): dynamic
//! load coefficient, crest factor, Eisenmann's dynamic road stress factor, the n-th power mean
//! damage factor, loss of contact, and the 95th-percentile aggregate-force (spatial) damage factor
//! of two axles.

use serde::Serialize;

use super::stats::{self, SignalStats};
use super::{input_checks, reduce};
use crate::error::{BusdynError, Result};

/// Road-load figures of one axle (loads in N, everything else dimensionless).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxleLoadMetrics {
    /// Static load Z_st the history is compared with, N.
    pub static_load_n: f64,
    /// Mean load, N.
    pub mean_n: f64,
    /// Population standard deviation of the load about its mean, N.
    pub std_n: f64,
    /// Smallest load, N.
    pub min_n: f64,
    /// Largest load, N.
    pub max_n: f64,
    /// Dynamic load coefficient DLC = σ(Z)/Z_st (Sweatman 1983).
    pub dlc: f64,
    /// Crest (impact) factor Z_max/Z_st.
    pub crest_factor: f64,
    /// Eisenmann's dynamic road stress factor 1 + 6·DLC² + 3·DLC⁴ (= E[(Z/Z_st)⁴] for a
    /// Gaussian load with mean Z_st), from the measured DLC.
    pub eisenmann: f64,
    /// Mean over samples of (Z/Z_st)^n, with negative loads clipped to 0 (a wheel off the
    /// ground applies no force) — the damage of the history relative to the static load.
    pub power_mean_factor: f64,
    /// The damage-law exponent n used for `power_mean_factor` (4 for the fourth-power law).
    pub exponent_n: f64,
    /// Fraction of samples with Z ≤ 0 (tyre lift-off: the linear model is then invalid).
    pub zero_load_fraction: f64,
}

fn check_static(name: &str, z_st: f64) -> Result<()> {
    input_checks::positive(name, z_st, " N")
}

fn check_exponent(n: f64) -> Result<()> {
    input_checks::positive("damage exponent n", n, "")
}

/// Z^n for a load, with negative loads clipped to zero.
fn clipped_pow(z: f64, n: f64) -> f64 {
    // Whole exponents (the usual 2, 4, 6) by repeated multiplication: 5–10× faster than powf
    // in sweeps that evaluate millions of samples, and exact to rounding.
    if n == 4.0 {
        // The fourth-power law of every sweep row: the same two squarings powi does.
        let z = z.max(0.0);
        let z2 = z * z;
        z2 * z2
    } else if n.fract() == 0.0 && n <= 64.0 {
        z.max(0.0).powi(n as i32)
    } else {
        z.max(0.0).powf(n)
    }
}

impl AxleLoadMetrics {
    /// Figures of the load history `load_n` (N, any sampling) against the static load
    /// `static_load_n` (N, > 0), damage exponent `n` (> 0). Errors for an empty history, a
    /// non-finite sample (index reported), or a non-positive static load or exponent.
    pub fn compute(load_n: &[f64], static_load_n: f64, n: f64) -> Result<Self> {
        check_static("static load static_load_n", static_load_n)?;
        check_exponent(n)?;
        input_checks::signal("axle load metrics", load_n, 1, "one load value at least")?;
        let s = SignalStats::of_checked(load_n);
        let dlc = s.std / static_load_n;
        let power_sum = reduce::sum_by(load_n, |z| clipped_pow(z / static_load_n, n));
        let zero = load_n.iter().filter(|&&z| z <= 0.0).count();
        let len = load_n.len() as f64;
        Ok(Self {
            static_load_n,
            mean_n: s.mean,
            std_n: s.std,
            min_n: s.min,
            max_n: s.max,
            dlc,
            crest_factor: s.max / static_load_n,
            eisenmann: eisenmann_factor(dlc),
            power_mean_factor: power_sum / len,
            exponent_n: n,
            zero_load_fraction: zero as f64 / len,
        })
    }
}

/// Eisenmann's dynamic road stress factor 1 + 6·s² + 3·s⁴ for dynamic load coefficient `dlc`
/// = s: the mean fourth power of a Gaussian load Z_st(1 + s·ξ), ξ ~ N(0, 1), relative to Z_st⁴.
pub fn eisenmann_factor(dlc: f64) -> f64 {
    let s2 = dlc * dlc;
    1.0 + 6.0 * s2 + 3.0 * s2 * s2
}

/// E[(1 + s·ξ)^n] for ξ ~ N(0, 1) and integer `n`: Σ_{k even ≤ n} C(n, k)·s^k·(k − 1)!!
/// (docs/metrics.md, "Road load per axle"). n = 4 gives Eisenmann's factor, n = 2 gives
/// 1 + s², n = 6 gives 1 + 15s² + 45s⁴ + 15s⁶. (This is the unclipped Gaussian moment; for the
/// small DLCs of road vehicles the probability of a negative load is negligible.) Errors for a
/// negative or non-finite `dlc`.
pub fn gaussian_eisenmann_n(dlc: f64, n: u32) -> Result<f64> {
    if !(dlc.is_finite() && dlc >= 0.0) {
        return Err(BusdynError::invalid(
            "dynamic load coefficient dlc",
            dlc,
            "a finite value ≥ 0",
        ));
    }
    let mut sum = 0.0;
    let mut binom = 1.0; // C(n, k)
    let mut double_fact = 1.0; // (k − 1)!!, with (−1)!! = 1
    for k in 0..=n {
        if k % 2 == 0 {
            if k >= 2 {
                double_fact *= (k - 1) as f64;
            }
            sum += binom * dlc.powi(k as i32) * double_fact;
        }
        binom = binom * (n - k) as f64 / (k + 1) as f64;
    }
    Ok(sum)
}

/// The 95th percentile of the normalised aggregate force of two axles over the road
/// (Cebon's aggregate-force criterion; docs/metrics.md, "Road load per axle"). See
/// [`spatial_damage_percentile`].
pub fn spatial_damage_95(
    front_n: &[f64],
    front_static_n: f64,
    rear_n: &[f64],
    rear_static_n: f64,
    dt_s: f64,
    delay_s: f64,
    n: f64,
) -> Result<f64> {
    spatial_damage_percentile(
        front_n,
        front_static_n,
        rear_n,
        rear_static_n,
        dt_s,
        delay_s,
        n,
        95.0,
    )
}

/// The `q`-th percentile over road locations of
/// A(x) = (P_f(x)^n + P_r(x)^n) / (P_f,st^n + P_r,st^n).
///
/// Both histories are sampled uniformly in time from t = 0 at `dt_s`. Location x_i is where the
/// front axle is at t_i = i·dt; the rear axle reaches it `delay_s` = wheelbase/V later, so
/// P_r(x_i) is the rear history at t_i + delay, interpolated linearly between its samples. Only
/// the locations both axles cover inside the records are used (i·dt + delay ≤ (N_r − 1)·dt).
/// Negative loads count as 0. The percentile is numpy's default (linear interpolation between
/// order statistics, [`stats::percentile`]).
///
/// Errors for empty or non-finite histories, histories of different lengths, non-positive
/// static loads, exponent, dt or a
/// negative delay, `q` outside 0–100, or records too short for the rear axle to reach any
/// location the front axle covered (the message says how many rear samples are needed).
#[allow(clippy::too_many_arguments)]
pub fn spatial_damage_percentile(
    front_n: &[f64],
    front_static_n: f64,
    rear_n: &[f64],
    rear_static_n: f64,
    dt_s: f64,
    delay_s: f64,
    n: f64,
    q: f64,
) -> Result<f64> {
    let what = "spatial damage factor";
    check_static("front static load front_static_n", front_static_n)?;
    check_static("rear static load rear_static_n", rear_static_n)?;
    check_exponent(n)?;
    input_checks::positive("time step dt_s", dt_s, " s")?;
    if !(delay_s.is_finite() && delay_s >= 0.0) {
        return Err(BusdynError::invalid(
            "front-to-rear delay delay_s",
            delay_s,
            "a finite value ≥ 0 s (wheelbase / speed)",
        ));
    }
    input_checks::signal(
        &format!("{what} (front axle)"),
        front_n,
        1,
        "one load value at least",
    )?;
    input_checks::signal(
        &format!("{what} (rear axle)"),
        rear_n,
        1,
        "one load value at least",
    )?;
    if front_n.len() != rear_n.len() {
        // Two records of one run share their time grid; different lengths mean they do not.
        return Err(BusdynError::invalid(
            "axle load histories",
            format!("{} front and {} rear samples", front_n.len(), rear_n.len()),
            "front and rear loads of the same run, sampled on one time grid (equal lengths)",
        ));
    }

    let shift = delay_s / dt_s; // rear index offset, in samples
    let last_rear = (rear_n.len() - 1) as f64;
    // Locations i with i + shift ≤ last rear index (a hair of tolerance for rounding in shift).
    let covered = ((last_rear - shift) * (1.0 + 1e-12) + 1e-9).floor();
    if covered < 0.0 {
        return Err(BusdynError::signal(
            what,
            format!(
                "the rear-axle record ({} samples) ends before the rear axle reaches the front \
                 axle's first location {delay_s} s later: it needs at least {} samples at dt = {dt_s} s",
                rear_n.len(),
                shift.ceil() as usize + 1
            ),
        ));
    }
    let m = (covered as usize + 1).min(front_n.len());
    let norm = clipped_pow(front_static_n, n) + clipped_pow(rear_static_n, n);
    // The rear index of location i is i + shift: one whole offset and one fraction for all i.
    let whole = shift.floor();
    let frac = shift - whole;
    let whole = whole as usize;
    let last = rear_n.len() - 1;
    let aggregate: Vec<f64> = (0..m)
        .map(|i| {
            let j = (i + whole).min(last);
            let rear = if frac > 0.0 && j < last {
                rear_n[j] + frac * (rear_n[j + 1] - rear_n[j])
            } else {
                rear_n[j]
            };
            (clipped_pow(front_n[i], n) + clipped_pow(rear, n)) / norm
        })
        .collect();
    stats::percentile(&aggregate, q)
}
