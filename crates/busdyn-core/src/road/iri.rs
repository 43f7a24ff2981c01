//! International Roughness Index (see docs/roads.md, IRI): the Golden Car quarter car of
//! ASTM E1926 / Sayers (1995) driven at 80 km/h over the profile, IRI = mean |ż_s − ż_u|/V.
//!
//! With `z = [z_s, ż_s, z_u, ż_u]` normalised by the sprung mass, `ż = A z + B y`:
//! `A = [[0, 1, 0, 0], [−k2, −c, k2, c], [0, 0, 0, 1], [k2/μ, c/μ, −(k1+k2)/μ, −c/μ]]`,
//! `B = [0, 0, 0, k1/μ]ᵀ`, k1 = 653 s⁻², k2 = 63.3 s⁻², c = 6 s⁻¹, μ = 0.15. The profile enters
//! as its slope over the 250 mm pre-filter base, `s_i = (y[i+K−1] − y[i])/((K−1)Δx)` with
//! `K = max(2, ⌊0.25/Δx + 0.5⌋ + 1)` (differentiating a moving average is a slope over its
//! base), held constant over each step of Δt = Δx/V, so the exact discretisation is
//! `z ← ST·z + PR·s_i`, `ST = e^{AΔt}`, `PR = A⁻¹(ST − I)B`. The states are then slopes and
//! |z₁ − z₃| is the rectified suspension slope; IRI is its mean, in m/m (×1000 for m/km).
//! The car starts in steady state on the mean grade of the first 11 m (0.5 s at 80 km/h).

use nalgebra::{Matrix4, Vector4};
use serde::{Deserialize, Serialize};

use super::Profile;
use crate::error::{BusdynError, Result};

/// Golden Car tyre stiffness over sprung mass k1 = k_t/m_s, s⁻².
pub const GOLDEN_CAR_K1: f64 = 653.0;
/// Golden Car suspension stiffness over sprung mass k2 = k_s/m_s, s⁻² (63.3, not 62.3).
pub const GOLDEN_CAR_K2: f64 = 63.3;
/// Golden Car suspension damping over sprung mass c = c_s/m_s, s⁻¹.
pub const GOLDEN_CAR_C: f64 = 6.0;
/// Golden Car unsprung-to-sprung mass ratio μ.
pub const GOLDEN_CAR_MU: f64 = 0.15;
/// IRI simulation speed, 80 km/h in m/s.
pub const IRI_SPEED_M_S: f64 = 80.0 / 3.6;
/// Length over which the initial grade is taken, m (0.5 s at 80 km/h).
pub const IRI_INIT_LENGTH_M: f64 = 11.0;
/// Coarsest point spacing accepted for IRI, m (1 ft): coarser grids under-resolve the
/// Golden Car's wheel-hop gain peak at 2.3 m wavelength.
pub const IRI_MAX_SPACING_M: f64 = 0.3048;

/// How the Golden Car's initial state is set: z₁ = z₃ = grade of the first 11 m, z₂ = z₄ = 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IriInit {
    /// ASTM E1926 / WTP-46: (y(11 m) − y(0))/11 m.
    #[default]
    Astm,
    /// The EN 13036-5 reference software: the same difference divided by 11 m + Δx (as if the
    /// first sample lay at x = Δx).
    En13036,
}

/// The Golden Car's exact step matrices for spacing Δx: `ST = e^{AΔx/V}` (state transition) and
/// `PR = A⁻¹(ST − I)B` (response to a unit slope held over the step).
pub fn golden_car_matrices(spacing_m: f64) -> (Matrix4<f64>, Vector4<f64>) {
    let (k1, k2, c, mu) = (GOLDEN_CAR_K1, GOLDEN_CAR_K2, GOLDEN_CAR_C, GOLDEN_CAR_MU);
    #[rustfmt::skip]
    let a = Matrix4::new(
        0.0, 1.0, 0.0, 0.0,
        -k2, -c, k2, c,
        0.0, 0.0, 0.0, 1.0,
        k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu,
    );
    let b = Vector4::new(0.0, 0.0, 0.0, k1 / mu);
    let st = (a * (spacing_m / IRI_SPEED_M_S)).exp();
    // A is invertible: det A = k1·k2/μ ≠ 0.
    let a_inv = a.try_inverse().expect("Golden Car A is invertible");
    let pr = a_inv * (st - Matrix4::identity()) * b;
    (st, pr)
}

/// Number of points K spanning the 250 mm pre-filter base at spacing Δx,
/// `max(2, ⌊0.25/Δx + 0.5⌋ + 1)` (a small slack keeps 0.25/0.1 + 0.5 = 3 exact).
pub fn prefilter_points(spacing_m: f64) -> usize {
    let k = (0.25 / spacing_m + 0.5 + 1e-9).floor() as usize + 1;
    k.max(2)
}

/// The rectified suspension slope |z₁ − z₃| (m/m) after each slope step of a profile: the
/// quantity whose mean is the IRI. Step i uses `y[i]..y[i+K−1]` and is located at `x_i`.
#[derive(Debug, Clone, PartialEq)]
pub struct IriSteps {
    /// Point spacing Δx, m.
    pub spacing_m: f64,
    /// Pre-filter base (K − 1)·Δx, m.
    pub base_m: f64,
    /// |z₁ − z₃| after each step, m/m.
    pub rectified: Vec<f64>,
}

impl IriSteps {
    /// Run the Golden Car over elevations `elevation_m` (m) sampled every `spacing_m` (m).
    /// Errors for a spacing that is not positive or coarser than [`IRI_MAX_SPACING_M`], fewer
    /// points than the pre-filter base needs, or a non-finite elevation.
    pub fn compute(elevation_m: &[f64], spacing_m: f64, init: IriInit) -> Result<Self> {
        if !(spacing_m.is_finite() && spacing_m > 0.0 && spacing_m <= IRI_MAX_SPACING_M) {
            return Err(BusdynError::invalid(
                "IRI point spacing (m)",
                spacing_m,
                format!(
                    "in (0, {IRI_MAX_SPACING_M}] m: coarser profiles do not resolve the Golden \
                     Car's 2.3 m wheel-hop response"
                ),
            ));
        }
        let n = elevation_m.len();
        let k = prefilter_points(spacing_m);
        if n < k {
            return Err(BusdynError::invalid(
                "IRI profile",
                format!("{n} points at {spacing_m} m"),
                format!("at least {k} points (one 250 mm pre-filter base)"),
            ));
        }
        if let Some(i) = elevation_m.iter().position(|v| !v.is_finite()) {
            return Err(BusdynError::invalid(
                format!("IRI profile elevation {i}"),
                elevation_m[i],
                "a finite elevation",
            ));
        }
        let base = (k - 1) as f64 * spacing_m;
        let (st, pr) = golden_car_matrices(spacing_m);
        // Point 11 m from the start (or the last point of a shorter profile).
        let i11 = ((IRI_INIT_LENGTH_M / spacing_m + 0.5 + 1e-9).floor() as usize).min(n - 1);
        let divisor = match init {
            IriInit::Astm if i11 == n - 1 => i11 as f64 * spacing_m,
            IriInit::Astm => IRI_INIT_LENGTH_M,
            IriInit::En13036 => (i11 + 1) as f64 * spacing_m,
        };
        let s0 = (elevation_m[i11] - elevation_m[0]) / divisor;
        let mut z = Vector4::new(s0, 0.0, s0, 0.0);
        let rectified = elevation_m
            .windows(k)
            .map(|w| {
                z = st * z + pr * ((w[k - 1] - w[0]) / base);
                (z[0] - z[2]).abs()
            })
            .collect();
        Ok(Self {
            spacing_m,
            base_m: base,
            rectified,
        })
    }

    /// IRI over the whole profile, m/km.
    pub fn iri_m_km(&self) -> f64 {
        1000.0 * self.rectified.iter().sum::<f64>() / self.rectified.len() as f64
    }

    /// Running IRI from the start to the end of each step, m/km (WTP-46's test table).
    pub fn running_m_km(&self) -> Vec<f64> {
        let mut sum = 0.0;
        self.rectified
            .iter()
            .enumerate()
            .map(|(i, r)| {
                sum += r;
                1000.0 * sum / (i + 1) as f64
            })
            .collect()
    }

    /// IRI per consecutive segment of `segment_m` from the first point (at distance `start_m`),
    /// m/km. The car runs continuously (its state carries across boundaries); a step belongs to
    /// the segment holding its start point. The last segment may be shorter (its `end_m` says
    /// so). Errors for a segment shorter than one spacing or not finite.
    pub fn segments(&self, start_m: f64, segment_m: f64) -> Result<Vec<IriSegment>> {
        if !(segment_m.is_finite() && segment_m >= self.spacing_m) {
            return Err(BusdynError::invalid(
                "IRI segment length (m)",
                segment_m,
                format!("at least one point spacing, {} m", self.spacing_m),
            ));
        }
        let n_steps = self.rectified.len();
        // Distance of the last point the steps reach.
        let end = start_m
            + (n_steps + (self.base_m / self.spacing_m).round() as usize - 1) as f64
                * self.spacing_m;
        let mut out: Vec<IriSegment> = Vec::new();
        let (mut sum, mut count, mut seg) = (0.0, 0usize, 0usize);
        let flush = |out: &mut Vec<IriSegment>, seg: usize, sum: f64, count: usize| {
            if count > 0 {
                let s = start_m + seg as f64 * segment_m;
                out.push(IriSegment {
                    start_m: s,
                    end_m: (s + segment_m).min(end),
                    iri_m_km: 1000.0 * sum / count as f64,
                });
            }
        };
        for (i, r) in self.rectified.iter().enumerate() {
            // Relative slack: a step exactly on a boundary starts the next segment.
            let k = ((i as f64 * self.spacing_m) / segment_m + 1e-9).floor() as usize;
            if k != seg {
                flush(&mut out, seg, sum, count);
                (sum, count, seg) = (0.0, 0, k);
            }
            sum += r;
            count += 1;
        }
        flush(&mut out, seg, sum, count);
        Ok(out)
    }
}

/// IRI of one segment of a profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IriSegment {
    /// Start of the segment along the profile, m.
    pub start_m: f64,
    /// End of the segment, m.
    pub end_m: f64,
    /// IRI over the segment, m/km.
    pub iri_m_km: f64,
}

/// IRI of elevations `elevation_m` (m) sampled every `spacing_m` (m), m/km (ASTM E1926).
pub fn iri_m_km(elevation_m: &[f64], spacing_m: f64) -> Result<f64> {
    Ok(IriSteps::compute(elevation_m, spacing_m, IriInit::Astm)?.iri_m_km())
}

/// IRI of a profile: its in-plane track and, for two tracks, each wheel track, MRI and HRI.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProfileIri {
    /// IRI of the in-plane track (the average of two tracks), m/km.
    pub iri_m_km: f64,
    /// IRI of the left track (two-track profiles), m/km.
    pub iri_left_m_km: Option<f64>,
    /// IRI of the right track, m/km.
    pub iri_right_m_km: Option<f64>,
    /// Mean roughness index: (IRI_left + IRI_right)/2, m/km.
    pub mri_m_km: Option<f64>,
    /// Half-car roughness index: the IRI of the point-by-point average of the two tracks
    /// (Sayers 1989), which is the in-plane track, m/km.
    pub hri_m_km: Option<f64>,
    /// Per-segment IRI of the in-plane track (and of each track), empty without a segment
    /// length.
    pub segments: Vec<RoadSegment>,
}

/// One segment of [`ProfileIri::segments`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RoadSegment {
    /// Start, m.
    pub start_m: f64,
    /// End, m.
    pub end_m: f64,
    /// IRI of the in-plane track over the segment, m/km.
    pub iri_m_km: f64,
    /// IRI of the left track over the segment (two tracks), m/km.
    pub iri_left_m_km: Option<f64>,
    /// IRI of the right track over the segment (two tracks), m/km.
    pub iri_right_m_km: Option<f64>,
    /// Mean of the left and right segment IRIs (two tracks), m/km.
    pub mri_m_km: Option<f64>,
}

impl ProfileIri {
    /// IRI of a uniformly spaced profile, optionally per segment of `segment_m` (m). Errors for
    /// a non-uniform spacing (resample the profile first, [`Profile::resampled`]) and as
    /// [`IriSteps::compute`] and [`IriSteps::segments`].
    pub fn of(p: &Profile, segment_m: Option<f64>) -> Result<Self> {
        let dx = p.uniform_spacing().ok_or_else(|| {
            BusdynError::invalid(
                format!("IRI of road profile {}", p.source),
                "non-uniform point spacing",
                "a uniformly spaced profile (resample it first)",
            )
        })?;
        let steps = |z: &[f64]| IriSteps::compute(z, dx, IriInit::Astm);
        let main = steps(&p.elevation_m)?;
        let sides = match &p.tracks_m {
            Some((l, r)) => Some((steps(l)?, steps(r)?)),
            None => None,
        };
        let x0 = p.distance_m[0];
        let segments = match segment_m {
            None => Vec::new(),
            Some(seg) => {
                let m = main.segments(x0, seg)?;
                let lr = match &sides {
                    Some((l, r)) => Some((l.segments(x0, seg)?, r.segments(x0, seg)?)),
                    None => None,
                };
                m.iter()
                    .enumerate()
                    .map(|(i, s)| {
                        let (l, r) = match &lr {
                            Some((l, r)) => (Some(l[i].iri_m_km), Some(r[i].iri_m_km)),
                            None => (None, None),
                        };
                        RoadSegment {
                            start_m: s.start_m,
                            end_m: s.end_m,
                            iri_m_km: s.iri_m_km,
                            iri_left_m_km: l,
                            iri_right_m_km: r,
                            mri_m_km: l.zip(r).map(|(l, r)| 0.5 * (l + r)),
                        }
                    })
                    .collect()
            }
        };
        let iri = main.iri_m_km();
        let (l, r) = match &sides {
            Some((l, r)) => (Some(l.iri_m_km()), Some(r.iri_m_km())),
            None => (None, None),
        };
        Ok(Self {
            iri_m_km: iri,
            iri_left_m_km: l,
            iri_right_m_km: r,
            mri_m_km: l.zip(r).map(|(l, r)| 0.5 * (l + r)),
            hri_m_km: sides.as_ref().map(|_| iri),
            segments,
        })
    }
}
