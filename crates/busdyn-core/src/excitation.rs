//! Wheel inputs in time (docs/excitation.md, "Wheel positions"): the front wheel is at `s0 + V t`,
//! the rear at `s0 + V t − l`. Each wheel's elevation is sampled at its exact position on a uniform
//! time grid (so the wheelbase delay l/V is exact at every sample, never rounded to whole steps),
//! and the input between samples is the straight line through them. Every solver integrates this
//! same piecewise-linear input, so they can be compared to round-off.
//!
//! Elevations are referred to the road under the rear wheel at t = 0 (docs/excitation.md,
//! "Datum, start and grade"): an absolute datum (a profile at 583 m above sea level) is a
//! constant that a vehicle model of displacements from equilibrium cannot see, and removing it
//! keeps the state small, so round-off does not eat the millimetres of roughness.

use serde::Serialize;

use crate::error::{BusdynError, Result};
use crate::model::Input;
use crate::road::Profile;

/// Road elevation under both wheels on a uniform time grid `t_k = k·h`.
#[derive(Debug, Clone)]
pub struct SampledInput {
    /// Sample step h, s.
    pub step_s: f64,
    /// `[ζ1, ζ2]` at each sample, referred to [`RoadReference::datum_m`], m.
    pub samples: Vec<Input>,
    /// Where the profile's elevations were referred from, and what the run saw of its grade.
    pub reference: RoadReference,
}

/// How a run's wheel inputs relate to the profile they were sampled from: the datum removed,
/// where on the profile the run starts, and the mean grade the wheels climb.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct RoadReference {
    /// Profile elevation under the rear wheel at t = 0, subtracted from every input, m.
    pub datum_m: f64,
    /// Rear-wheel position along the profile at t = 0 (the profile's own distance axis), m.
    pub rear_start_m: f64,
    /// Front-wheel position along the profile at t = 0, m.
    pub front_start_m: f64,
    /// Mean grade over the run (least-squares slope of both wheels' elevation against distance;
    /// positive uphill), m/m.
    pub mean_grade: f64,
    /// Front-wheel elevation minus rear-wheel elevation at t = 0, m.
    pub start_height_difference_m: f64,
    /// R.m.s. of the wheels' elevations about the mean-grade line over the run (the road's own
    /// roughness as the wheels meet it), m.
    pub roughness_rms_m: f64,
    /// The profile's points are not uniformly spaced: [smallest, largest] interval, m (the
    /// wheel inputs are linearly interpolated at the wheels' exact positions either way).
    pub nonuniform_spacing_m: Option<[f64; 2]>,
    /// The profile's elevations look like another length unit (see
    /// [`crate::road::suspect_units`]).
    pub suspect_units: Option<crate::road::SuspectUnits>,
}

impl RoadReference {
    /// The mean grade's rate under wheels moving at `speed_m_s`, m/s.
    pub fn grade_rate_m_s(&self, speed_m_s: f64) -> f64 {
        self.mean_grade * speed_m_s
    }

    /// One line for summaries: datum, start and mean grade (and the spacing when irregular).
    pub fn describe(&self) -> String {
        let mut s = format!(
            "elevations referred to the road under the rear wheel at t = 0 ({:.4} m on the profile's datum); rear wheel starts at {:.3} m, front at {:.3} m; mean grade {:+.3} %",
            self.datum_m,
            self.rear_start_m,
            self.front_start_m,
            100.0 * self.mean_grade
        );
        if let Some([lo, hi]) = self.nonuniform_spacing_m {
            s.push_str(&format!(
                "; non-uniform spacing {lo:.4}-{hi:.4} m, linearly interpolated at the wheels' positions"
            ));
        }
        s
    }

    /// What a user must be told about these inputs whatever the start: elevations that look
    /// like another length unit.
    pub fn warnings(&self) -> Vec<String> {
        self.suspect_units.iter().map(|s| s.message()).collect()
    }

    /// What a user of the zero initial state (the paper's convention: the vehicle at rest in
    /// its static equilibrium on a level road) must be told: the front wheel starts at another
    /// height than the rear by more than the road's r.m.s., so the run begins with a spring
    /// preload that the road does not cause.
    pub fn zero_start_warning(&self) -> Option<String> {
        let d = self.start_height_difference_m;
        (d.abs() > self.roughness_rms_m).then(|| {
            format!(
                "zero initial state: the front wheel starts {:.4} m {} the rear (the road's \
                 r.m.s. over the run is {:.4} m), so the run starts with a transient the road \
                 does not cause; the default initial state (equilibrium) starts at rest on the \
                 road under the wheels",
                d.abs(),
                if d > 0.0 { "above" } else { "below" },
                self.roughness_rms_m
            )
        })
    }
}

/// Least-squares line `a + b·i` through `y` at i = 0, 1, …: (a, b).
pub(crate) fn line_fit(y: impl ExactSizeIterator<Item = f64> + Clone) -> (f64, f64) {
    let n = y.len() as f64;
    if n < 2.0 {
        return (y.clone().next().unwrap_or(0.0), 0.0);
    }
    let im = 0.5 * (n - 1.0);
    let ym = y.clone().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, v) in y.enumerate() {
        let di = i as f64 - im;
        sxy += di * (v - ym);
        sxx += di * di;
    }
    let b = sxy / sxx;
    (ym - b * im, b)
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
        let datum = rear.at(need_from);
        for k in 0..n {
            let xf = s0 + self.speed_m_s * (k as f64 * step_s);
            samples.push(Input::new(
                front.at(xf) - datum,
                rear.at(xf - self.wheelbase_m) - datum,
            ));
        }
        let reference = self.reference(road, datum, s0, step_s, &samples);
        Ok(SampledInput {
            step_s,
            samples,
            reference,
        })
    }

    /// The reference of inputs sampled from `road` with the rear wheel's elevation `datum`
    /// at t = 0 removed and the front wheel starting at `s0`.
    fn reference(
        &self,
        road: &Profile,
        datum: f64,
        s0: f64,
        step_s: f64,
        samples: &[Input],
    ) -> RoadReference {
        // Both wheels' elevations against time; the slope over distance is rate / V.
        let fits = [0, 1].map(|j| line_fit(samples.iter().map(move |u| u[j])));
        let ds = self.speed_m_s * step_s;
        let mean_grade = 0.5 * (fits[0].1 + fits[1].1) / ds;
        let mut ss = 0.0;
        for (k, u) in samples.iter().enumerate() {
            for (j, (a, b)) in fits.iter().enumerate() {
                let e = u[j] - (a + b * k as f64);
                ss += e * e;
            }
        }
        let roughness_rms_m = (ss / (2 * samples.len()).max(1) as f64).sqrt();
        RoadReference {
            datum_m: datum,
            rear_start_m: s0 - self.wheelbase_m,
            front_start_m: s0,
            mean_grade,
            start_height_difference_m: samples.first().map_or(0.0, |u| u[0] - u[1]),
            roughness_rms_m,
            nonuniform_spacing_m: road.spacing_range_if_nonuniform(),
            suspect_units: road.suspect_units,
        }
    }
}
