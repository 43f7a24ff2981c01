//! The road as a stationary random input: the ISO 8608 displacement PSD
//! `Gd(n) = Gd(n0)·(n/n0)^(−w)` on `[n_min, n_max]` cycles/m, optionally through the paper's
//! moving-average band-pass (zero phase, gain `S(B_s n)·(1 − S(B_l n))`, `S(x) = sin(πx)/(πx)`),
//! seen at speed V as the temporal PSD `G(f) = Gd(f/V)/V` of the elevation under the front
//! wheel. See docs/frequency-domain.md, "Road spectrum".

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::error::{BusdynError, Result};
use crate::road::{Iso8608, MovingAverageBandPass, RoadClass, RoadSpec};

/// A stationary road for the spectral route: one in-plane track, both wheels on it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpectralRoad {
    /// Gd(n0) at n0 = 0.1 cycles/m, m³.
    pub gd_n0_m3: f64,
    /// Waviness w (2 for the ISO 8608 class table).
    pub waviness: f64,
    /// Lowest spatial frequency of the road, cycles/m.
    pub n_min_cycles_m: f64,
    /// Highest spatial frequency of the road, cycles/m.
    pub n_max_cycles_m: f64,
    /// The moving-average band-pass the profile went through, if any.
    pub bandpass: Option<MovingAverageBandPass>,
}

impl SpectralRoad {
    /// An ISO 8608 class-table road: the class's geometric-mean Gd(n0), w = 2, 0.011–2.83
    /// cycles/m, no band-pass (the same defaults as [`Iso8608::class`]).
    pub fn class(class: RoadClass) -> Self {
        Self::from_iso(&Iso8608::class(class, 100.0, 0.05, 0), None)
    }

    /// The spectrum an [`Iso8608`] generator realises, optionally band-passed.
    pub fn from_iso(iso: &Iso8608, bandpass: Option<MovingAverageBandPass>) -> Self {
        Self {
            gd_n0_m3: iso.gd_n0,
            waviness: iso.waviness,
            n_min_cycles_m: iso.n_min,
            n_max_cycles_m: iso.n_max,
            bandpass,
        }
    }

    /// The spectrum of a synthetic road recipe: its ISO 8608 track and band-pass (a bump is a
    /// transient, not part of a stationary spectrum, and is left out).
    pub fn from_spec(spec: &RoadSpec) -> Self {
        Self::from_iso(&spec.iso, spec.bandpass)
    }

    /// The spectrum of the default road: ISO 8608 class A, w = 2, 0.011–2.83 cycles/m, band-pass
    /// 0.74–44.44 m (its 4 cm bump is not stationary and is not included).
    pub fn default_road() -> Self {
        Self::from_spec(&RoadSpec::default_road())
    }

    /// The same road with another Gd(n0) (m³) and waviness.
    pub fn with_level(&self, gd_n0_m3: f64, waviness: f64) -> Self {
        Self {
            gd_n0_m3,
            waviness,
            ..*self
        }
    }

    /// Check Gd(n0), w and the band with the rules of the ISO 8608 generator, and the band-pass
    /// cut-offs (positive, long above short).
    pub fn validate(&self) -> Result<()> {
        // The generator's own checks; length and spacing chosen so they cannot fail.
        let spacing = if self.n_max_cycles_m.is_finite() && self.n_max_cycles_m > 0.0 {
            0.5 / self.n_max_cycles_m
        } else {
            1.0
        };
        Iso8608 {
            gd_n0: self.gd_n0_m3,
            waviness: self.waviness,
            n_min: self.n_min_cycles_m,
            n_max: self.n_max_cycles_m,
            length_m: 10.0 * spacing,
            spacing_m: spacing,
            seed: 0,
            tracks: 1,
            track_width_m: crate::road::DEFAULT_BUS_TRACK_WIDTH_M,
        }
        .validate()?;
        if let Some(b) = &self.bandpass {
            if !(b.short_m.is_finite() && b.short_m > 0.0) {
                return Err(BusdynError::invalid(
                    "band-pass short wavelength (m)",
                    b.short_m,
                    "a positive length",
                ));
            }
            if !(b.long_m.is_finite() && b.long_m > b.short_m) {
                return Err(BusdynError::invalid(
                    "band-pass long wavelength (m)",
                    b.long_m,
                    format!("longer than the short cut-off {} m", b.short_m),
                ));
            }
        }
        Ok(())
    }

    /// Gain of the band-pass at spatial frequency `n` (cycles/m); 1 without a band-pass.
    pub fn bandpass_gain(&self, n: f64) -> f64 {
        match &self.bandpass {
            Some(b) => sinc(b.short_m * n) * (1.0 - sinc(b.long_m * n)),
            None => 1.0,
        }
    }

    /// One-sided displacement PSD of the (band-passed) profile at `n` cycles/m, m³; zero
    /// outside `[n_min, n_max]`.
    pub fn spatial_psd(&self, n: f64) -> f64 {
        if !(n >= self.n_min_cycles_m && n <= self.n_max_cycles_m) {
            return 0.0;
        }
        let g = self.bandpass_gain(n);
        self.gd_n0_m3 * (n / crate::road::N0).powf(-self.waviness) * g * g
    }

    /// One-sided PSD of the elevation under a wheel at `f_hz` for speed `speed_m_s`,
    /// `G(f) = Gd(f/V)/V`, m²/Hz.
    pub fn temporal_psd(&self, f_hz: f64, speed_m_s: f64) -> f64 {
        self.spatial_psd(f_hz / speed_m_s) / speed_m_s
    }

    /// The road's temporal band `[V n_min, V n_max]` at `speed_m_s`, Hz.
    pub fn band_hz(&self, speed_m_s: f64) -> (f64, f64) {
        (
            self.n_min_cycles_m * speed_m_s,
            self.n_max_cycles_m * speed_m_s,
        )
    }
}

/// A road spectrum as users describe it (command line and Python read their defaults here).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpectralRoadOptions {
    /// ISO 8608 class (its geometric-mean Gd(n0)).
    pub class: Option<RoadClass>,
    /// Gd(n0), m³ (instead of a class).
    pub gd_n0_m3: Option<f64>,
    /// Waviness; default 2 (the class table's).
    pub waviness: Option<f64>,
    /// Lowest spatial frequency, cycles/m; default the ISO 8608 band's 0.011.
    pub n_min_cycles_m: Option<f64>,
    /// Highest spatial frequency, cycles/m; default 2.83.
    pub n_max_cycles_m: Option<f64>,
    /// `Some(None)`: no band-pass; `Some(Some(b))`: band-pass `b`; `None`: the default — none
    /// for a class or Gd(n0), the paper's on the default road.
    pub bandpass: Option<Option<MovingAverageBandPass>>,
}

impl SpectralRoadOptions {
    /// The spectrum: with neither class nor Gd(n0), the default road's ([`SpectralRoad::default_road`]);
    /// otherwise that level, w = 2, 0.011–2.83 cycles/m and no band-pass; then each option given
    /// replaces its part. Validated.
    pub fn build(&self) -> Result<SpectralRoad> {
        let mut road = match (self.class, self.gd_n0_m3) {
            (Some(_), Some(g)) => {
                return Err(BusdynError::invalid(
                    "road level",
                    format!("a class and Gd(n0) = {g} m^3"),
                    "either a class or Gd(n0), not both",
                ));
            }
            (Some(c), None) => SpectralRoad::class(c),
            (None, Some(g)) => SpectralRoad {
                gd_n0_m3: g,
                ..SpectralRoad::class(RoadClass::A)
            },
            (None, None) => SpectralRoad::default_road(),
        };
        if let Some(w) = self.waviness {
            road.waviness = w;
        }
        if let Some(n) = self.n_min_cycles_m {
            road.n_min_cycles_m = n;
        }
        if let Some(n) = self.n_max_cycles_m {
            road.n_max_cycles_m = n;
        }
        if let Some(b) = self.bandpass {
            road.bandpass = b;
        }
        road.validate()?;
        Ok(road)
    }
}

impl SpectralRoad {
    /// One line naming the spectrum (for headers and summaries).
    pub fn describe(&self) -> String {
        let bp = self.bandpass.map_or("no band-pass".to_string(), |b| {
            format!("band-pass {}-{} m", b.short_m, b.long_m)
        });
        format!(
            "ISO 8608 spectrum Gd(n0) = {:.3e} m^3 (class {}), w = {}, {}-{} cycles/m, {bp}",
            self.gd_n0_m3,
            RoadClass::classify(self.gd_n0_m3),
            self.waviness,
            self.n_min_cycles_m,
            self.n_max_cycles_m
        )
    }
}

/// sin(πx)/(πx), 1 at 0.
fn sinc(x: f64) -> f64 {
    let a = PI * x;
    if a.abs() < 1e-8 { 1.0 } else { a.sin() / a }
}
