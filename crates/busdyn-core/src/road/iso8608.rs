//! ISO 8608 synthetic road profiles (docs/excitation.md, "ISO 8608 synthesis"): displacement PSD
//! `Gd(n) = Gd(n0)·(n/n0)^(−w)`, n0 = 0.1 cycles/m, realised as a sum of cosines on the FFT grid
//! with deterministic amplitudes `A_k = sqrt(2·Gd(n_k)·Δn)` and seeded uniform random phases.
//!
//! Random phases with exact amplitudes give a nearly Gaussian profile whose periodogram equals
//! the target at every bin (no sampling scatter), which is what a reproducible test road needs.

use std::f64::consts::PI;
use std::str::FromStr;

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use realfft::RealFftPlanner;
use realfft::num_complex::Complex;

use super::Profile;
use super::coherence::{DEFAULT_BUS_TRACK_WIDTH_M, isotropic_coherence};
use crate::error::{BusdynError, Result};

/// Reference spatial frequency n0, cycles/m.
pub const N0: f64 = 0.1;

/// ISO 8608 road classes A (very good) to H (very poor).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum RoadClass {
    /// Gd(n0) = 16·10⁻⁶ m³ (geometric mean of the class).
    A,
    /// 64·10⁻⁶ m³.
    B,
    /// 256·10⁻⁶ m³.
    C,
    /// 1024·10⁻⁶ m³.
    D,
    /// 4096·10⁻⁶ m³.
    E,
    /// 16384·10⁻⁶ m³.
    F,
    /// 65536·10⁻⁶ m³.
    G,
    /// 262144·10⁻⁶ m³.
    H,
}

impl RoadClass {
    /// Every class, best first.
    pub const ALL: [RoadClass; 8] = [
        Self::A,
        Self::B,
        Self::C,
        Self::D,
        Self::E,
        Self::F,
        Self::G,
        Self::H,
    ];

    /// Class letters, best first (accepted in either case).
    pub const NAMES: [&'static str; 8] = ["A", "B", "C", "D", "E", "F", "G", "H"];

    /// Geometric-mean Gd(n0) of the class, m³ (ISO 8608 class table; docs/excitation.md, "ISO 8608
    /// synthesis").
    pub fn gd_n0(self) -> f64 {
        16e-6 * 4f64.powi(self as i32)
    }

    /// The class whose limits contain `gd_n0` (m³); the upper limits are 32, 128, …, 131072·10⁻⁶.
    pub fn classify(gd_n0: f64) -> Self {
        Self::ALL
            .into_iter()
            .find(|c| gd_n0 < 2.0 * c.gd_n0())
            .unwrap_or(Self::H)
    }
}

impl FromStr for RoadClass {
    type Err = BusdynError;
    fn from_str(s: &str) -> Result<Self> {
        let i = match s.trim().to_ascii_uppercase().as_str() {
            "A" => 0,
            "B" => 1,
            "C" => 2,
            "D" => 3,
            "E" => 4,
            "F" => 5,
            "G" => 6,
            "H" => 7,
            _ => {
                return Err(BusdynError::invalid(
                    "ISO 8608 road class",
                    s,
                    "one of A, B, C, D, E, F, G, H",
                ));
            }
        };
        Ok(Self::ALL[i])
    }
}

impl std::fmt::Display for RoadClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{self:?}")
    }
}

/// Largest Gd(n0) a synthetic road may have, m³ (about 4× class H's 0.262 m³, the roughest).
pub const MAX_GD_N0_M3: f64 = 1.0;
/// Largest point spacing of a synthetic road, m.
pub const MAX_SPACING_M: f64 = 10.0;

/// Settings of an ISO 8608 synthetic profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iso8608 {
    /// Gd(n0), m³ (a class's geometric mean or any value).
    pub gd_n0: f64,
    /// Waviness w (2 for the class table).
    pub waviness: f64,
    /// Lowest spatial frequency generated, cycles/m.
    pub n_min: f64,
    /// Highest spatial frequency generated, cycles/m (at most the Nyquist 1/(2·spacing)).
    pub n_max: f64,
    /// Profile length, m.
    pub length_m: f64,
    /// Point spacing, m.
    pub spacing_m: f64,
    /// Seed of the phase generator (ChaCha8, the same numbers on every platform).
    pub seed: u64,
    /// Number of wheel tracks: 1, or 2 for correlated left and right tracks whose average
    /// drives the in-plane model (the left track is the one-track road of the same seed).
    pub tracks: u8,
    /// Distance between the two tracks B, m (coherence model; see
    /// [`isotropic_coherence`](super::isotropic_coherence)).
    pub track_width_m: f64,
}

impl Iso8608 {
    /// A class-table road: w = 2 and the class-table band 0.011–2.83 cycles/m (docs/excitation.md,
    /// "ISO 8608 synthesis").
    pub fn class(class: RoadClass, length_m: f64, spacing_m: f64, seed: u64) -> Self {
        Self {
            gd_n0: class.gd_n0(),
            waviness: crate::defaults::WAVINESS,
            n_min: crate::defaults::N_MIN_CYCLES_M,
            n_max: crate::defaults::N_MAX_CYCLES_M,
            length_m,
            spacing_m,
            seed,
            tracks: 1,
            track_width_m: DEFAULT_BUS_TRACK_WIDTH_M,
        }
    }

    /// The same road with two correlated tracks `track_width_m` apart.
    pub fn two_tracks(self, track_width_m: f64) -> Self {
        Self {
            tracks: 2,
            track_width_m,
            ..self
        }
    }

    /// Target one-sided displacement PSD at `n` cycles/m, m³.
    pub fn psd(&self, n: f64) -> f64 {
        self.gd_n0 * (n / N0).powf(-self.waviness)
    }

    /// Number of points: `length/spacing` rounded, plus one (saturating: [`Self::validate`]
    /// refuses more than 10^8).
    pub fn n_points(&self) -> usize {
        ((self.length_m / self.spacing_m).round() as usize).saturating_add(1)
    }

    /// Check every setting and say what is allowed.
    pub fn validate(&self) -> Result<()> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(BusdynError::invalid(name, v, "a positive finite number"))
            }
        };
        pos("ISO 8608 Gd(n0) (m^3)", self.gd_n0)?;
        pos("ISO 8608 length (m)", self.length_m)?;
        pos("ISO 8608 spacing (m)", self.spacing_m)?;
        // Beyond these no road exists and the synthesis would overflow: refuse at the input.
        if self.gd_n0 > MAX_GD_N0_M3 {
            return Err(BusdynError::invalid(
                "ISO 8608 Gd(n0) (m^3)",
                self.gd_n0,
                format!(
                    "at most {MAX_GD_N0_M3} m^3 (the classes' Gd(n0) run from 16e-6 m^3, A, to \
                     0.262 m^3, H)"
                ),
            ));
        }
        let intervals = self.length_m / self.spacing_m;
        if intervals > 1e8 {
            return Err(BusdynError::invalid(
                "ISO 8608 length/spacing",
                intervals,
                "at most 10^8 points",
            ));
        }
        pos("ISO 8608 n_min (cycles/m)", self.n_min)?;
        if self.seed > crate::defaults::MAX_SEED {
            return Err(BusdynError::invalid(
                "ISO 8608 seed",
                self.seed,
                format!(
                    "a whole number from 0 to {} (2^53 - 1)",
                    crate::defaults::MAX_SEED
                ),
            ));
        }
        if !(self.waviness.is_finite() && (0.0..=5.0).contains(&self.waviness)) {
            return Err(BusdynError::invalid(
                "ISO 8608 waviness w",
                self.waviness,
                "a number in 0..5 (measured roads: about 1.8–2.2)",
            ));
        }
        let nyq = 0.5 / self.spacing_m;
        if !(self.n_max.is_finite() && self.n_max > self.n_min && self.n_max <= nyq * (1.0 + 1e-12))
        {
            return Err(BusdynError::invalid(
                "ISO 8608 n_max (cycles/m)",
                self.n_max,
                format!(
                    "above n_min = {} and at most the Nyquist frequency 1/(2·spacing) = {nyq}",
                    self.n_min
                ),
            ));
        }
        if self.spacing_m > MAX_SPACING_M {
            return Err(BusdynError::invalid(
                "ISO 8608 spacing (m)",
                self.spacing_m,
                format!("at most {MAX_SPACING_M} m between points"),
            ));
        }
        if !matches!(self.tracks, 1 | 2) {
            return Err(BusdynError::invalid(
                "ISO 8608 tracks",
                self.tracks,
                "1 (one track) or 2 (left and right)",
            ));
        }
        if self.tracks == 2 {
            if !(self.track_width_m.is_finite()
                && self.track_width_m > 0.0
                && self.track_width_m <= 10.0)
            {
                return Err(BusdynError::invalid(
                    "ISO 8608 track width (m)",
                    self.track_width_m,
                    format!(
                        "a distance in (0, 10] m between the wheel tracks ({DEFAULT_BUS_TRACK_WIDTH_M} m for a bus)"
                    ),
                ));
            }
            if self.waviness < 0.5 {
                return Err(BusdynError::invalid(
                    "ISO 8608 waviness w for two tracks",
                    self.waviness,
                    "at least 0.5 (the isotropic coherence model needs w > 0)",
                ));
            }
        }
        if self.n_points() < 4 {
            return Err(BusdynError::invalid(
                "ISO 8608 length (m)",
                self.length_m,
                "at least three spacings",
            ));
        }
        if self.n_points() > 100_000_000 {
            return Err(BusdynError::invalid(
                "ISO 8608 length/spacing",
                self.n_points(),
                "at most 10^8 points",
            ));
        }
        Ok(())
    }

    /// Generate the profile (distance from 0 m). The realisation is periodic with period
    /// `N·spacing` (N = points rounded up to even), and its periodogram is `Gd(n_k)` at each bin
    /// `n_k = k/(N·spacing)` inside `[n_min, n_max]`; wavelengths longer than the period are absent.
    pub fn generate(&self) -> Result<Profile> {
        self.validate()?;
        let npts = self.n_points();
        // One extra point makes the FFT period N·dx; the profile keeps the first `npts` points.
        let n = npts.next_multiple_of(2);
        // Per point: the half spectrum (16 B per two points), the FFT's output and scratch, the
        // distances and the elevations; a second track adds its spectrum and elevations.
        let per_point = if self.tracks == 2 { 56.0 } else { 40.0 };
        crate::limits::check_memory(
            "ISO 8608 road profile",
            n as f64 * per_point,
            "a shorter road (length) or a coarser spacing",
        )?;
        let dx = self.spacing_m;
        let dn = 1.0 / (n as f64 * dx);
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        // The right track's phase signs come from a separate stream, so the left track is the
        // one-track road of the same seed.
        let mut signs = ChaCha8Rng::seed_from_u64(self.seed);
        signs.set_stream(1);
        let mut left = vec![Complex::new(0.0, 0.0); n / 2 + 1];
        let mut right = (self.tracks == 2).then(|| left.clone());
        for k in 1..n / 2 {
            // Draw a phase for every bin, in band or not, so the band does not change the phases.
            let phi = 2.0 * PI * uniform(&mut rng);
            let flip = signs.next_u64() >> 63 == 1;
            let nk = k as f64 * dn;
            if nk >= self.n_min && nk <= self.n_max {
                // Unnormalised inverse real FFT: x_j = Σ 2 Re(X_k e^{i2πkj/N}), so X_k = A_k/2.
                let amp = 0.5 * (2.0 * self.psd(nk) * dn).sqrt();
                left[k] = Complex::from_polar(amp, phi);
                if let Some(r) = right.as_mut() {
                    // Same amplitude, phase shifted by ±arccos γ: Re(X_L X_R*) = γ|X|², so the
                    // ensemble coherence is γ and both periodograms stay exactly on target.
                    let theta = isotropic_coherence(nk, self.track_width_m, self.waviness).acos();
                    let shift = if flip { -theta } else { theta };
                    r[k] = Complex::from_polar(amp, phi + shift);
                }
            }
        }
        let mut planner = RealFftPlanner::<f64>::new();
        let c2r = planner.plan_fft_inverse(n);
        let to_space = |spec: &mut [Complex<f64>]| -> Result<Vec<f64>> {
            let mut out = c2r.make_output_vec();
            c2r.process(spec, &mut out)
                .map_err(|e| BusdynError::Numerical {
                    what: "ISO 8608 inverse FFT".into(),
                    message: e.to_string(),
                })?;
            out.truncate(npts);
            Ok(out)
        };
        let z_left = to_space(&mut left)?;
        let x: Vec<f64> = (0..npts).map(|i| i as f64 * dx).collect();
        let mut source = format!(
            "ISO 8608 Gd(n0)={:.3e} m^3 w={} seed={}",
            self.gd_n0, self.waviness, self.seed
        );
        match right {
            Some(mut r) => {
                let z_right = to_space(&mut r)?;
                source.push_str(&format!(
                    " two tracks {} m apart (isotropic coherence)",
                    self.track_width_m
                ));
                Profile::two_track(x, z_left, z_right, source)
            }
            None => Profile::new(x, z_left, source),
        }
    }
}

/// Uniform [0, 1) from the top 53 bits.
fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}
