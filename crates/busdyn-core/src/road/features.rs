//! Localised road features added to a profile.

use super::Profile;
use crate::error::{BusdynError, Result};

/// Largest point spacing, as a fraction of the bump's base length, that [`Bump::apply`]
/// accepts: at spacing L/8 linear interpolation between the points stays within
/// h·π²/256 ≈ 3.9 % of the height h of the exact cosine (error bound f''·Δx²/8).
pub const BUMP_MAX_SPACING_FRACTION: f64 = 0.125;

/// A cosine bump (or, with negative height, a pothole):
/// `Δz(x) = h/2 · (1 − cos(2π (x − x_c + L/2)/L))` for `|x − x_c| ≤ L/2`, zero elsewhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bump {
    /// Peak height h, m (negative for a pothole).
    pub height_m: f64,
    /// Base length L, m.
    pub length_m: f64,
    /// Distance of the bump's centre x_c along the profile, m.
    pub center_m: f64,
}

/// Largest height (or pothole depth) of a bump, m.
pub const MAX_BUMP_HEIGHT_M: f64 = 1.0;
/// Longest bump, m.
pub const MAX_BUMP_LENGTH_M: f64 = 1000.0;

impl Bump {
    /// Check the bump: finite values and a positive length.
    pub fn validate(&self) -> Result<()> {
        if !(self.height_m.is_finite() && self.height_m.abs() <= MAX_BUMP_HEIGHT_M) {
            return Err(BusdynError::invalid(
                "bump height (m)",
                self.height_m,
                format!(
                    "a height within ±{MAX_BUMP_HEIGHT_M} m, negative for a pothole (speed humps \
                     are about 0.1 m)"
                ),
            ));
        }
        if !(self.length_m.is_finite() && self.length_m > 0.0 && self.length_m <= MAX_BUMP_LENGTH_M)
        {
            return Err(BusdynError::invalid(
                "bump length (m)",
                self.length_m,
                format!("a positive length of at most {MAX_BUMP_LENGTH_M} m"),
            ));
        }
        if !self.center_m.is_finite() {
            return Err(BusdynError::invalid(
                "bump position (m)",
                self.center_m,
                "a finite distance",
            ));
        }
        Ok(())
    }

    /// Height added at distance `x`, m.
    pub fn at(&self, x: f64) -> f64 {
        let u = (x - self.center_m) / self.length_m + 0.5;
        if (0.0..=1.0).contains(&u) {
            0.5 * self.height_m * (1.0 - (2.0 * std::f64::consts::PI * u).cos())
        } else {
            0.0
        }
    }

    /// The profile with this bump added to every track; the bump must lie on the profile and be
    /// resolved by its points (at most [`BUMP_MAX_SPACING_FRACTION`] of the base length apart
    /// within the bump, so linear interpolation keeps its shape to 3.9 % of its height): a bump on a coarse
    /// profile would silently vanish between two points. The bump is recorded in
    /// [`Profile::features`].
    pub fn apply(&self, p: &Profile) -> Result<Profile> {
        self.validate()?;
        let (a, b) = p.span();
        let (lo, hi) = (
            self.center_m - 0.5 * self.length_m,
            self.center_m + 0.5 * self.length_m,
        );
        if lo < a || hi > b {
            return Err(BusdynError::invalid(
                "bump extent (m)",
                format!("{lo}..{hi}"),
                format!("within the profile, {a}..{b} m"),
            ));
        }
        // Widest gap between points that touches the bump's base.
        let d = &p.distance_m;
        let first = d.partition_point(|&v| v <= lo).saturating_sub(1);
        let last = d.partition_point(|&v| v < hi).min(d.len() - 1);
        let widest = d[first..=last]
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(0.0, f64::max);
        let allowed = BUMP_MAX_SPACING_FRACTION * self.length_m;
        if widest > allowed * (1.0 + 1e-9) {
            return Err(BusdynError::invalid(
                "bump length (m)",
                self.length_m,
                format!(
                    "resolved by the profile: its points are {widest} m apart at the bump, but a \
                     {} m bump needs a spacing of at most {allowed} m (1/8 of its length); \
                     resample the profile to {allowed} m or finer first, or make the bump longer",
                    self.length_m
                ),
            ));
        }
        Ok(
            p.map_tracks(|x, z| x.iter().zip(z).map(|(&xi, &zi)| zi + self.at(xi)).collect())
                .with_feature(self.describe()),
        )
    }

    /// The bump in words, e.g. `bump 0.04 m x 8 m at 80 m` (`pothole …` when negative).
    pub fn describe(&self) -> String {
        let what = if self.height_m < 0.0 {
            "pothole"
        } else {
            "bump"
        };
        format!(
            "{what} {} m x {} m at {} m",
            self.height_m.abs(),
            self.length_m,
            self.center_m
        )
    }
}
