use crate::error::{BusdynError, Result};
use crate::limits::MIN_PROFILE_SPACING_M;

/// Largest |elevation| a profile may hold, m. Real road profiles stay within a few hundred
/// metres of any datum; the limit keeps averages, slopes and PSDs far from overflow (an
/// elevation of 1e300 would otherwise surface later as `inf`).
pub const MAX_ABS_ELEVATION_M: f64 = 1e3;
/// Largest |distance| along a profile, m (10 000 km): any real road, with room to spare.
pub const MAX_ABS_DISTANCE_M: f64 = 1e7;

/// A longitudinal road profile: elevation against distance along the road.
///
/// `elevation_m` is the track that drives the in-plane model: for a two-track profile it is the
/// average of the left and right tracks, which are kept in `left_m`/`right_m`.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Distance along the road, strictly increasing, m.
    pub distance_m: Vec<f64>,
    /// Elevation of the in-plane track, m.
    pub elevation_m: Vec<f64>,
    /// Left and right tracks when the profile has two, m.
    pub tracks_m: Option<(Vec<f64>, Vec<f64>)>,
    /// Where the profile came from, for messages and output headers.
    pub source: String,
    /// Every feature and filter applied since it was read or generated, in order
    /// (e.g. `bump 0.04 m x 8 m at 80 m`), so its description names them all.
    pub features: Vec<String>,
    /// Spatial-frequency band [n_lo, n_hi] (cycles/m) that the wavelength filters applied to
    /// the profile pass with at least half their power (−3 dB), or `None` if it was not
    /// filtered; the ISO 8608 fit keeps to it (a filter's stop band is not road roughness).
    pub pass_band_cycles_m: Option<[f64; 2]>,
    /// Set when the profile was read from a file whose elevations look like another length
    /// unit than the one they were read in (see [`super::suspect_units`]); every run and
    /// summary of it warns.
    pub suspect_units: Option<super::SuspectUnits>,
}

impl Profile {
    /// A single-track profile; checks finiteness, at least two points and increasing distance.
    pub fn new(
        distance_m: Vec<f64>,
        elevation_m: Vec<f64>,
        source: impl Into<String>,
    ) -> Result<Self> {
        let source = source.into();
        check_axis(&distance_m, &elevation_m, &source)?;
        Ok(Self {
            distance_m,
            elevation_m,
            tracks_m: None,
            source,
            features: Vec::new(),
            pass_band_cycles_m: None,
            suspect_units: None,
        })
    }

    /// A two-track profile; the in-plane track is the average (left + right) / 2.
    pub fn two_track(
        distance_m: Vec<f64>,
        left_m: Vec<f64>,
        right_m: Vec<f64>,
        source: impl Into<String>,
    ) -> Result<Self> {
        let source = source.into();
        check_axis(&distance_m, &left_m, &source)?;
        check_axis(&distance_m, &right_m, &source)?;
        let avg = left_m
            .iter()
            .zip(&right_m)
            .map(|(l, r)| 0.5 * (l + r))
            .collect();
        Ok(Self {
            distance_m,
            elevation_m: avg,
            tracks_m: Some((left_m, right_m)),
            source,
            features: Vec::new(),
            pass_band_cycles_m: None,
            suspect_units: None,
        })
    }

    /// First and last distance, m.
    pub fn span(&self) -> (f64, f64) {
        (
            self.distance_m[0],
            *self.distance_m.last().expect("at least two points"),
        )
    }

    /// Length covered, m.
    pub fn length(&self) -> f64 {
        let (a, b) = self.span();
        b - a
    }

    /// Mean point spacing, m: the length over the number of intervals. Equal to the spacing
    /// only on a uniform grid; for display use [`Profile::spacing`].
    pub fn mean_spacing(&self) -> f64 {
        self.length() / (self.distance_m.len() - 1) as f64
    }

    /// The point spacing, m: the constant spacing of a uniform grid, else the median interval
    /// (what the profile is sampled at; a mean would mix in its coarsest steps).
    pub fn spacing(&self) -> f64 {
        self.uniform_spacing()
            .unwrap_or_else(|| sig(median_step(&self.distance_m)))
    }

    /// Elevation at `x` by linear interpolation, or `None` outside the profile.
    pub fn elevation_at(&self, x: f64) -> Option<f64> {
        let (a, b) = self.span();
        if !(x >= a && x <= b) {
            return None;
        }
        let d = &self.distance_m;
        let i = match d.partition_point(|&v| v <= x) {
            0 => 0,
            n if n >= d.len() => d.len() - 2,
            n => n - 1,
        };
        let t = (x - d[i]) / (d[i + 1] - d[i]);
        Some(self.elevation_m[i] + t * (self.elevation_m[i + 1] - self.elevation_m[i]))
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.distance_m.len()
    }

    /// Always false: a profile has at least two points.
    pub fn is_empty(&self) -> bool {
        self.distance_m.is_empty()
    }

    /// Number of tracks: 1, or 2 for a left/right profile.
    pub fn n_tracks(&self) -> usize {
        if self.tracks_m.is_some() { 2 } else { 1 }
    }

    /// The constant point spacing, m, or `None` when the spacing varies by more than 0.1 %
    /// of the mean (IRI and the PSD need a uniform grid: see [`Profile::resampled`]).
    pub fn uniform_spacing(&self) -> Option<f64> {
        let dx = self.mean_spacing();
        let tol = UNIFORM_SPACING_TOLERANCE * dx;
        self.distance_m
            .windows(2)
            .all(|w| ((w[1] - w[0]) - dx).abs() <= tol)
            .then_some(dx)
    }

    /// The smallest and largest point interval, m, when the spacing is not uniform (see
    /// [`Profile::uniform_spacing`]); `None` for a uniformly spaced profile.
    pub fn spacing_range_if_nonuniform(&self) -> Option<[f64; 2]> {
        if self.uniform_spacing().is_some() {
            return None;
        }
        let (lo, hi) = self
            .distance_m
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold((f64::INFINITY, 0.0_f64), |(lo, hi), d| {
                (lo.min(d), hi.max(d))
            });
        Some([lo, hi])
    }

    /// The profile linearly interpolated onto a uniform grid of `spacing_m` from its first
    /// point (the last point is dropped if the length is not a whole number of spacings).
    /// Every track is resampled; the resampling is recorded in [`features`](Self::features).
    pub fn resampled(&self, spacing_m: f64) -> Result<Self> {
        if !(spacing_m.is_finite() && spacing_m > 0.0) {
            return Err(BusdynError::invalid(
                "resampling spacing (m)",
                spacing_m,
                "a positive length",
            ));
        }
        let (a, _) = self.span();
        let steps = (self.length() / spacing_m * (1.0 + 1e-12)).floor();
        if steps < 1.0 || steps > MAX_POINTS as f64 {
            return Err(BusdynError::invalid(
                "resampling spacing (m)",
                spacing_m,
                format!(
                    "between {} m and the profile length {} m",
                    self.length() / MAX_POINTS as f64,
                    self.length()
                ),
            ));
        }
        let x: Vec<f64> = (0..=steps as usize)
            .map(|i| a + i as f64 * spacing_m)
            .collect();
        let on = |z: &[f64]| -> Vec<f64> {
            let mut c = ProfileCursor::over(&self.distance_m, z);
            x.iter().map(|&xi| c.at(xi)).collect()
        };
        let mut p = match &self.tracks_m {
            Some((l, r)) => Self::two_track(x.clone(), on(l), on(r), self.source.clone())?,
            None => Self::new(x.clone(), on(&self.elevation_m), self.source.clone())?,
        };
        p.features = self.features.clone();
        p.pass_band_cycles_m = self.pass_band_cycles_m;
        p.suspect_units = self.suspect_units;
        p.features
            .push(format!("resampled to {spacing_m} m (linear interpolation)"));
        Ok(p)
    }

    /// This profile on a uniform grid, as IRI and the PSD need it: itself when uniformly
    /// spaced, else resampled at its median spacing by linear interpolation, with a note saying
    /// so (what `busdyn road info` prints).
    pub fn on_uniform_grid(&self) -> Result<(std::borrow::Cow<'_, Self>, Option<String>)> {
        if self.uniform_spacing().is_some() {
            return Ok((std::borrow::Cow::Borrowed(self), None));
        }
        let dx = self.spacing();
        let p = self.resampled(dx)?;
        Ok((
            std::borrow::Cow::Owned(p),
            Some(format!(
                "non-uniform spacing (intervals {}): resampled at the median spacing {dx} m by \
                 linear interpolation",
                self.spacing_range_if_nonuniform()
                    .map_or(String::new(), |[lo, hi]| format!("{lo} m to {hi} m"))
            )),
        ))
    }

    /// One-line description for summaries and CSV comments: the source (for the shipped default
    /// road its label, which says it is a synthetic stand-in), every feature and filter applied
    /// since, then points and length.
    pub fn describe(&self) -> String {
        if self.source == super::DEFAULT_ROAD_SOURCE && self.features.is_empty() {
            return super::DEFAULT_ROAD_LABEL.to_string();
        }
        format!(
            "{} ({} points, {:.2} m)",
            self.label(),
            self.len(),
            self.length()
        )
    }

    /// [`Profile::describe`] without the points and length: what a file's title holds (ERD
    /// `TITLE`), so that reading it back does not repeat them.
    pub fn label(&self) -> String {
        let mut s = if self.source == super::DEFAULT_ROAD_SOURCE {
            super::DEFAULT_ROAD_LABEL.to_string()
        } else {
            self.source.clone()
        };
        for f in &self.features {
            s.push_str(" + ");
            s.push_str(f);
        }
        s
    }

    /// This profile with its pass band narrowed to `band` (cycles/m) by a filter just applied.
    pub fn with_pass_band(mut self, band: [f64; 2]) -> Self {
        self.pass_band_cycles_m = Some(match self.pass_band_cycles_m {
            Some([lo, hi]) => [lo.max(band[0]), hi.min(band[1])],
            None => band,
        });
        self
    }

    /// This profile with `feature` appended to [`features`](Self::features).
    pub fn with_feature(mut self, feature: impl Into<String>) -> Self {
        self.features.push(feature.into());
        self
    }

    /// A cursor for reading the profile at non-decreasing distances in O(1) amortised time.
    pub fn cursor(&self) -> ProfileCursor<'_> {
        ProfileCursor::over(&self.distance_m, &self.elevation_m)
    }

    /// A copy with `f` applied to the in-plane track (and to each track of a two-track profile).
    pub fn map_tracks(&self, f: impl Fn(&[f64], &[f64]) -> Vec<f64>) -> Self {
        let tracks = self
            .tracks_m
            .as_ref()
            .map(|(l, r)| (f(&self.distance_m, l), f(&self.distance_m, r)));
        let elevation = match &tracks {
            Some((l, r)) => l.iter().zip(r).map(|(a, b)| 0.5 * (a + b)).collect(),
            None => f(&self.distance_m, &self.elevation_m),
        };
        Self {
            distance_m: self.distance_m.clone(),
            elevation_m: elevation,
            tracks_m: tracks,
            source: self.source.clone(),
            features: self.features.clone(),
            pass_band_cycles_m: self.pass_band_cycles_m,
            suspect_units: self.suspect_units,
        }
    }
}

/// Relative deviation of a spacing from the mean that still counts as uniform (distances
/// printed with a few decimals, e.g. 0.0254 m written as 0.025).
pub const UNIFORM_SPACING_TOLERANCE: f64 = 1e-3;

/// Most points a profile may have (10^8: 800 MB per track).
pub const MAX_POINTS: usize = 100_000_000;

/// A step between neighbouring points more than this many times the median spacing is a gap
/// in the record (a missing stretch), not road: refused rather than bridged by a straight line.
pub const MAX_GAP_RATIO: f64 = 10.0;

/// Fewest points for the gap rule: a handful of points is a keypoint description (a ramp, a
/// step) whose straight lines are meant, and its median says nothing about a sampling interval.
pub const GAP_RULE_MIN_POINTS: usize = 10;

/// Most intervals the median spacing is taken over; longer profiles use evenly strided
/// intervals (the median of 2^20 of them is the spacing to well within the gap rule's 10×).
const MEDIAN_SAMPLE: usize = 1 << 20;

/// The median interval between neighbouring distances `x` (at least two), m.
pub fn median_step(x: &[f64]) -> f64 {
    let n = x.len() - 1;
    let stride = n.div_ceil(MEDIAN_SAMPLE).max(1);
    let mut steps: Vec<f64> = (0..n).step_by(stride).map(|i| x[i + 1] - x[i]).collect();
    let m = steps.len() / 2;
    let (_, &mut hi, _) = steps.select_nth_unstable_by(m, f64::total_cmp);
    if steps.len() % 2 == 1 {
        return hi;
    }
    let lo = steps[..m].iter().copied().fold(f64::NEG_INFINITY, f64::max);
    0.5 * (lo + hi)
}

/// A gap in a profile: a step over [`MAX_GAP_RATIO`] times the median spacing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpacingGap {
    /// Index of the point after the gap (0-based).
    pub index: usize,
    /// Distance before the gap, m.
    pub from_m: f64,
    /// Distance after the gap, m.
    pub to_m: f64,
    /// Median point spacing of the profile, m.
    pub median_spacing_m: f64,
}

impl SpacingGap {
    /// The first gap in the strictly increasing distances `x`, if any (profiles of fewer than
    /// [`GAP_RULE_MIN_POINTS`] points have none).
    pub fn find(x: &[f64]) -> Option<Self> {
        if x.len() < GAP_RULE_MIN_POINTS {
            return None;
        }
        let median = median_step(x);
        let i = x
            .windows(2)
            .position(|w| w[1] - w[0] > MAX_GAP_RATIO * median)?;
        Some(Self {
            index: i + 1,
            from_m: x[i],
            to_m: x[i + 1],
            median_spacing_m: median,
        })
    }

    /// What is wrong and the way round, for an error at the gap.
    pub fn message(&self) -> String {
        format!(
            "a gap of {} m between distances {} m and {} m, more than {MAX_GAP_RATIO} times the \
             median spacing {} m; a missing stretch is not bridged with a straight line: split \
             the profile at the gap into two, or resample it onto a uniform grid first if a \
             straight line across is what you mean",
            sig(self.to_m - self.from_m),
            sig(self.from_m),
            sig(self.to_m),
            sig(self.median_spacing_m)
        )
    }
}

/// `v` to 9 significant digits, for messages (differences of distances carry rounding:
/// 0.049999999999997 m is a 0.05 m spacing).
fn sig(v: f64) -> f64 {
    format!("{v:.8e}").parse().unwrap_or(v)
}

fn check_axis(x: &[f64], z: &[f64], source: &str) -> Result<()> {
    if x.len() != z.len() {
        return Err(BusdynError::invalid(
            format!("road profile {source}"),
            format!("{} distances and {} elevations", x.len(), z.len()),
            "the same number of distances and elevations",
        ));
    }
    if x.len() < 2 {
        return Err(BusdynError::invalid(
            format!("road profile {source}"),
            format!("{} point(s)", x.len()),
            "at least two points",
        ));
    }
    if x.len() > MAX_POINTS {
        return Err(BusdynError::invalid(
            format!("road profile {source}"),
            format!("{} points", x.len()),
            format!("at most {MAX_POINTS} points"),
        ));
    }
    for (i, (&xi, &zi)) in x.iter().zip(z).enumerate() {
        if !xi.is_finite() || !zi.is_finite() {
            return Err(BusdynError::invalid(
                format!("road profile {source}, point {i}"),
                format!("distance {xi}, elevation {zi}"),
                "finite numbers",
            ));
        }
        if xi.abs() > MAX_ABS_DISTANCE_M {
            return Err(BusdynError::invalid(
                format!("road profile {source}, point {i}"),
                format!("distance {xi:e} m"),
                format!("|distance| ≤ {MAX_ABS_DISTANCE_M:e} m"),
            ));
        }
        if zi.abs() > MAX_ABS_ELEVATION_M {
            return Err(BusdynError::invalid(
                format!("road profile {source}, point {i}"),
                format!("elevation {zi:e} m"),
                format!("|elevation| ≤ {MAX_ABS_ELEVATION_M:e} m"),
            ));
        }
        if i > 0 && xi <= x[i - 1] {
            return Err(BusdynError::invalid(
                format!("road profile {source}, point {i}"),
                format!("distance {xi} after {}", x[i - 1]),
                "strictly increasing distances",
            ));
        }
        if i > 0 && xi - x[i - 1] < MIN_PROFILE_SPACING_M {
            return Err(BusdynError::invalid(
                format!("road profile {source}, step to point {i} (m)"),
                format!("{:e}", xi - x[i - 1]),
                format!(
                    "steps of at least {MIN_PROFILE_SPACING_M:e} m between neighbouring points \
                     (distances {} m and {xi} m; a profiler samples at millimetres to \
                     decimetres: check the distance unit)",
                    x[i - 1]
                ),
            ));
        }
    }
    if let Some(g) = SpacingGap::find(x) {
        return Err(BusdynError::invalid(
            format!("road profile {source}, distance of point {} (m)", g.index),
            sig(g.to_m),
            g.message(),
        ));
    }
    Ok(())
}

/// Reads a [`Profile`] at non-decreasing distances by walking forward from the last segment,
/// which is what sampling a moving wheel needs (a binary search per sample costs ~10× more).
#[derive(Debug, Clone)]
pub struct ProfileCursor<'a> {
    d: &'a [f64],
    z: &'a [f64],
    i: usize,
}

impl<'a> ProfileCursor<'a> {
    /// A cursor over any track `z` sampled at distances `d` (strictly increasing, ≥ 2 points).
    pub(crate) fn over(d: &'a [f64], z: &'a [f64]) -> Self {
        Self { d, z, i: 0 }
    }

    /// Elevation at `x` by linear interpolation (clamped to the profile's ends). Calls with a
    /// smaller `x` than the previous one fall back to a binary search.
    pub fn at(&mut self, x: f64) -> f64 {
        let (d, z) = (self.d, self.z);
        let last = d.len() - 2;
        if x < d[self.i] {
            self.i = d.partition_point(|&v| v <= x).saturating_sub(1).min(last);
        }
        while self.i < last && x > d[self.i + 1] {
            self.i += 1;
        }
        let i = self.i;
        let t = ((x - d[i]) / (d[i + 1] - d[i])).clamp(0.0, 1.0);
        z[i] + t * (z[i + 1] - z[i])
    }
}
