//! Moving-average wavelength filters, as applied by ProVAL and the paper (DESIGN.md §3,
//! reference/road.md §3.1): a centred box of base length B has the real, zero-phase response
//! `sin(πB/λ)/(πB/λ)`; the base length is set equal to the cut-off wavelength.

use super::Profile;
use crate::error::{BusdynError, Result};

/// Centred moving average of base length `base_m` over uniformly or non-uniformly spaced points.
/// The window is the points within ±B/2 of each point; near the ends it shrinks symmetrically so
/// that it stays centred (zero phase) — the ends are therefore smoothed less.
pub fn moving_average(x: &[f64], z: &[f64], base_m: f64) -> Vec<f64> {
    let n = z.len();
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0);
    for &v in z {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + v);
    }
    // A relative slack keeps points exactly B/2 away inside the window despite round-off.
    let half = 0.5 * base_m * (1.0 + 1e-9);
    let (mut lo, mut hi) = (0usize, 0usize);
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        while x[i] - x[lo] > half {
            lo += 1;
        }
        hi = hi.max(i);
        while hi + 1 < n && x[hi + 1] - x[i] <= half {
            hi += 1;
        }
        // Symmetric in index count so the window stays centred at the ends.
        let k = (i - lo).min(hi - i);
        let (a, b) = (i - k, i + k);
        out.push((prefix[b + 1] - prefix[a]) / (b - a + 1) as f64);
    }
    out
}

/// The moving-average band-pass: keep wavelengths between `short_m` and `long_m`.
/// Low-pass with base `short_m`, then subtract a moving average of base `long_m` of that.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingAverageBandPass {
    /// Short-wavelength cut-off (base length of the smoothing average), m.
    pub short_m: f64,
    /// Long-wavelength cut-off (base length of the trend average), m.
    pub long_m: f64,
}

impl MovingAverageBandPass {
    /// The paper's band: 0.74–44.44 m, i.e. 1–30 Hz at 80 km/h (λ = V/f).
    pub const PAPER: Self = Self {
        short_m: 0.74,
        long_m: 44.44,
    };

    /// The band that passes `f_lo_hz..f_hi_hz` at `speed_m_s`.
    pub fn for_frequencies(speed_m_s: f64, f_lo_hz: f64, f_hi_hz: f64) -> Self {
        Self {
            short_m: speed_m_s / f_hi_hz,
            long_m: speed_m_s / f_lo_hz,
        }
    }

    /// Check the cut-offs against each other and against the profile spacing and length.
    pub fn validate(&self, p: &Profile) -> Result<()> {
        let dx = p.mean_spacing();
        if !(self.short_m.is_finite() && self.short_m > 0.0) {
            return Err(BusdynError::invalid(
                "band-pass short wavelength (m)",
                self.short_m,
                "a positive length",
            ));
        }
        if !(self.long_m.is_finite() && self.long_m > self.short_m) {
            return Err(BusdynError::invalid(
                "band-pass long wavelength (m)",
                self.long_m,
                format!("longer than the short cut-off {} m", self.short_m),
            ));
        }
        if self.short_m < 2.0 * dx {
            return Err(BusdynError::invalid(
                "band-pass short wavelength (m)",
                self.short_m,
                format!("at least two point spacings, {} m", 2.0 * dx),
            ));
        }
        if self.long_m > p.length() {
            return Err(BusdynError::invalid(
                "band-pass long wavelength (m)",
                self.long_m,
                format!("at most the profile length, {} m", p.length()),
            ));
        }
        Ok(())
    }

    /// Filter every track of the profile.
    pub fn apply(&self, p: &Profile) -> Result<Profile> {
        self.validate(p)?;
        Ok(p.map_tracks(|x, z| {
            let smooth = moving_average(x, z, self.short_m);
            let trend = moving_average(x, &smooth, self.long_m);
            smooth.iter().zip(&trend).map(|(s, t)| s - t).collect()
        }))
    }
}
