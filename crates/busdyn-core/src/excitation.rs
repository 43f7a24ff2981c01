//! Wheel inputs in time (docs/excitation.md, "Wheel positions"): the front wheel is at `s0 + V t`,
//! the rear at `s0 + V t − l`. Each wheel's elevation is sampled at its exact position on a uniform
//! time grid (so the wheelbase delay l/V is exact at every sample, never rounded to whole steps),
//! and the input between samples is the straight line through them. Every solver integrates this
//! same piecewise-linear input, so they can be compared to round-off.

use crate::error::{BusdynError, Result};
use crate::model::Input;
use crate::road::Profile;

/// Road elevation under both wheels on a uniform time grid `t_k = k·h`.
#[derive(Debug, Clone)]
pub struct SampledInput {
    /// Sample step h, s.
    pub step_s: f64,
    /// `[ζ1, ζ2]` at each sample, m.
    pub samples: Vec<Input>,
}

impl SampledInput {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// True if there are no samples.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Input rate on the interval starting at sample k, m/s (the last sample uses the interval
    /// before it; an input of fewer than two samples has no interval and a zero rate). The rate
    /// is right-continuous: at a kink it is the slope of the segment ahead.
    #[inline]
    pub fn rate(&self, k: usize) -> Input {
        let n = self.samples.len();
        if n < 2 {
            return Input::zeros();
        }
        let k = k.min(n - 2);
        (self.samples[k + 1] - self.samples[k]) / self.step_s
    }

    /// Input and rate at time t (clamped to the grid), by linear interpolation.
    #[inline]
    pub fn at(&self, t: f64) -> (Input, Input) {
        let n = self.samples.len();
        let s = (t / self.step_s).max(0.0);
        let k = (s.floor() as usize).min(n - 2);
        let frac = s - k as f64;
        let r = self.rate(k);
        (self.samples[k] + r * (frac * self.step_s), r)
    }

    /// Time of the last sample, s.
    pub fn end_time(&self) -> f64 {
        (self.samples.len() - 1) as f64 * self.step_s
    }
}

/// Where the wheels are and how fast they go.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelPath {
    /// Forward speed V, m/s.
    pub speed_m_s: f64,
    /// Wheelbase l, m.
    pub wheelbase_m: f64,
    /// Front-wheel position s0 at t = 0 along the profile, m; `None` puts the rear wheel on the
    /// profile's first point (s0 = first distance + l).
    pub front_start_m: Option<f64>,
}

impl WheelPath {
    /// Sample both wheel inputs for `n` samples at step `h`; errors if a wheel leaves the profile
    /// and says how long the profile must be.
    pub fn sample(&self, road: &Profile, step_s: f64, n: usize) -> Result<SampledInput> {
        if n < 2 {
            return Err(BusdynError::invalid(
                "number of time samples",
                n,
                "at least 2",
            ));
        }
        if !(self.speed_m_s.is_finite() && self.speed_m_s > 0.0) {
            return Err(BusdynError::invalid(
                "speed (m/s)",
                self.speed_m_s,
                "a positive finite speed",
            ));
        }
        let (first, last) = road.span();
        let s0 = self.front_start_m.unwrap_or(first + self.wheelbase_m);
        if !s0.is_finite() {
            return Err(BusdynError::invalid(
                "front-wheel start position (m)",
                s0,
                "a finite distance",
            ));
        }
        let duration = (n - 1) as f64 * step_s;
        let need_from = s0 - self.wheelbase_m;
        let need_to = s0 + self.speed_m_s * duration;
        // A relative slack absorbs round-off in V·T when the profile is exactly long enough.
        let slack = 1e-9 * need_to.abs().max(1.0);
        if need_from < first - slack {
            return Err(BusdynError::invalid(
                "front-wheel start position (m)",
                s0,
                format!(
                    "at least {:.3} m: the rear wheel, a wheelbase {} m behind, would start at {need_from:.3} m, before the profile's first point {first:.3} m",
                    first + self.wheelbase_m,
                    self.wheelbase_m
                ),
            ));
        }
        if need_to > last + slack {
            return Err(BusdynError::RoadTooShort {
                needed_from_m: need_from,
                needed_to_m: need_to,
                needed_length_m: need_to - need_from,
                profile_from_m: first,
                profile_to_m: last,
                speed_m_s: self.speed_m_s,
                duration_s: duration,
                wheelbase_m: self.wheelbase_m,
            });
        }
        let (mut front, mut rear) = (road.cursor(), road.cursor());
        let mut samples = Vec::with_capacity(n);
        for k in 0..n {
            let xf = s0 + self.speed_m_s * (k as f64 * step_s);
            samples.push(Input::new(front.at(xf), rear.at(xf - self.wheelbase_m)));
        }
        Ok(SampledInput { step_s, samples })
    }
}
