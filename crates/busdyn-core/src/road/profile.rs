use crate::error::{BusdynError, Result};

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

    /// Mean point spacing, m.
    pub fn mean_spacing(&self) -> f64 {
        self.length() / (self.distance_m.len() - 1) as f64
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

    /// One-line description for summaries: the default road's label (which says it is a
    /// synthetic stand-in) when this is the shipped default road, else source, points, length.
    pub fn describe(&self) -> String {
        if self == super::default_road() {
            super::DEFAULT_ROAD_LABEL.to_string()
        } else {
            format!(
                "{} ({} points, {:.2} m)",
                self.source,
                self.distance_m.len(),
                self.length()
            )
        }
    }

    /// A cursor for reading the profile at non-decreasing distances in O(1) amortised time.
    pub fn cursor(&self) -> ProfileCursor<'_> {
        ProfileCursor {
            profile: self,
            i: 0,
        }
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
        }
    }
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
    for (i, (&xi, &zi)) in x.iter().zip(z).enumerate() {
        if !xi.is_finite() || !zi.is_finite() {
            return Err(BusdynError::invalid(
                format!("road profile {source}, point {i}"),
                format!("distance {xi}, elevation {zi}"),
                "finite numbers",
            ));
        }
        if i > 0 && xi <= x[i - 1] {
            return Err(BusdynError::invalid(
                format!("road profile {source}, point {i}"),
                format!("distance {xi} after {}", x[i - 1]),
                "strictly increasing distances",
            ));
        }
    }
    Ok(())
}

/// Reads a [`Profile`] at non-decreasing distances by walking forward from the last segment,
/// which is what sampling a moving wheel needs (a binary search per sample costs ~10× more).
#[derive(Debug, Clone)]
pub struct ProfileCursor<'a> {
    profile: &'a Profile,
    i: usize,
}

impl ProfileCursor<'_> {
    /// Elevation at `x` by linear interpolation (clamped to the profile's ends). Calls with a
    /// smaller `x` than the previous one fall back to a binary search.
    pub fn at(&mut self, x: f64) -> f64 {
        let d = &self.profile.distance_m;
        let z = &self.profile.elevation_m;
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
