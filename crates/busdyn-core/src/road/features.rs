//! Localised road features added to a profile.

use super::Profile;
use crate::error::{BusdynError, Result};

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

impl Bump {
    /// Check the bump: finite values and a positive length.
    pub fn validate(&self) -> Result<()> {
        if !self.height_m.is_finite() {
            return Err(BusdynError::invalid(
                "bump height (m)",
                self.height_m,
                "a finite number",
            ));
        }
        if !(self.length_m.is_finite() && self.length_m > 0.0) {
            return Err(BusdynError::invalid(
                "bump length (m)",
                self.length_m,
                "a positive length",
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

    /// The profile with this bump added to every track; the bump must lie on the profile.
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
        Ok(p.map_tracks(|x, z| x.iter().zip(z).map(|(&xi, &zi)| zi + self.at(xi)).collect()))
    }
}
