//! Modal analysis of the 12-state model: eigenvalues of A, natural and damped frequencies,
//! damping ratios, mode shapes over the six coordinates, each mode named by the coordinate
//! holding most of its kinetic energy; the undamped frequencies of `Kφ = ω²Mφ`; and the EU
//! road-friendly suspension criteria evaluated on the body bounce mode.
//! See docs/frequency-domain.md, "Modes".

use std::f64::consts::PI;

use nalgebra::Complex;
use serde::Serialize;

use super::eigen::{EigenDecomposition, state_eigen};
use crate::error::Result;
use crate::model::{Model, NQ, NX, dof};
use crate::params::BusParams;

/// What each coordinate's mode is called when it dominates, in q order.
pub const MODE_NAMES: [&str; NQ] = [
    "driver",
    "seat",
    "body bounce",
    "pitch",
    "front axle hop",
    "rear axle hop",
];

/// Highest body bounce frequency of a road-friendly suspension, Hz (Directive 96/53/EC Annex II:
/// sprung-mass frequency in free vertical vibration ≤ 2.0 Hz).
pub const ROAD_FRIENDLY_MAX_HZ: f64 = 2.0;

/// Lowest damping ratio of the body bounce mode of a road-friendly suspension (Directive
/// 96/53/EC Annex II: mean damping ratio above 20 % of critical).
pub const ROAD_FRIENDLY_MIN_DAMPING: f64 = 0.20;

/// Relative size of the imaginary part below which an eigenvalue is taken as real.
const REAL_TOL: f64 = 1e-9;

/// One coordinate's part in a mode shape.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShapeComponent {
    /// Coordinate name (`driver`, `seat`, `body`, `pitch`, `front_axle`, `rear_axle`).
    pub dof: String,
    /// Amplitude relative to the dominant coordinate (m/m, or rad/m and m/rad across pitch).
    pub magnitude: f64,
    /// Phase relative to the dominant coordinate, degrees in (−180, 180].
    pub phase_deg: f64,
    /// Share of the mode's kinetic energy `m_j |φ_j|² / Σ m_k |φ_k|²` (0..1).
    pub energy_fraction: f64,
}

/// One mode: a complex-conjugate pair of eigenvalues (listed once, Im λ > 0) or one real
/// eigenvalue (an overdamped, non-oscillating mode).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// Re λ, 1/s.
    pub eigenvalue_re: f64,
    /// Im λ, 1/s (≥ 0; 0 for a real eigenvalue).
    pub eigenvalue_im: f64,
    /// Natural frequency |λ|/2π, Hz.
    pub natural_hz: f64,
    /// Damped frequency Im λ/2π, Hz (0 for a real eigenvalue).
    pub damped_hz: f64,
    /// Damping ratio ζ = −Re λ/|λ| (1 for a real negative eigenvalue).
    pub damping_ratio: f64,
    /// The mode's name after its dominant coordinate ([`MODE_NAMES`]).
    pub dominant_dof: String,
    /// Mode shape over the six coordinates, normalised to 1∠0° on the dominant one.
    pub shape: Vec<ShapeComponent>,
}

/// The EU road-friendly suspension criteria (Directive 96/53/EC Annex II) on the body bounce
/// mode — the oscillating mode with the largest share of kinetic energy in body heave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RoadFriendly {
    /// Damped frequency of the body bounce mode, Hz (what a free-vibration test measures).
    pub body_bounce_hz: f64,
    /// Natural frequency |λ|/2π of the body bounce mode, Hz.
    pub body_bounce_natural_hz: f64,
    /// Damping ratio of the body bounce mode.
    pub body_bounce_damping_ratio: f64,
    /// Limit on the frequency, Hz ([`ROAD_FRIENDLY_MAX_HZ`]).
    pub max_frequency_hz: f64,
    /// Limit on the damping ratio ([`ROAD_FRIENDLY_MIN_DAMPING`]).
    pub min_damping_ratio: f64,
    /// Frequency criterion met (damped frequency ≤ limit).
    pub frequency_ok: bool,
    /// Damping criterion met (damping ratio ≥ limit).
    pub damping_ok: bool,
    /// Both criteria met.
    pub road_friendly: bool,
}

/// Everything the modal analysis reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalAnalysis {
    /// Modes sorted by natural frequency.
    pub modes: Vec<Mode>,
    /// Undamped natural frequencies from `Kφ = ω²Mφ`, ascending, Hz.
    pub undamped_hz: Vec<f64>,
    /// The EU road-friendly criteria on the body bounce mode.
    pub road_friendly: RoadFriendly,
}

/// Modal analysis of the bus with `params`.
pub fn modes(params: &BusParams) -> Result<ModalAnalysis> {
    let model = Model::new(params)?;
    let eig = state_eigen(&model)?;
    Ok(analyse(&model, &eig))
}

/// Modal analysis of `model` from an eigen-decomposition of its state matrix.
pub fn analyse(model: &Model, eig: &EigenDecomposition<NX>) -> ModalAnalysis {
    let masses = model.mass.diagonal();
    let mut modes: Vec<Mode> = Vec::with_capacity(NX);
    for i in 0..NX {
        let lambda = eig.values[i];
        let is_real = lambda.im.abs() <= REAL_TOL * lambda.norm();
        if !is_real && lambda.im < 0.0 {
            continue; // the conjugate of a mode listed with Im λ > 0
        }
        let phi: [Complex<f64>; NQ] = std::array::from_fn(|j| eig.vectors[(j, i)]);
        let energy: [f64; NQ] = std::array::from_fn(|j| masses[j] * phi[j].norm_sqr());
        let total: f64 = energy.iter().sum();
        let dom = (0..NQ)
            .max_by(|&a, &b| energy[a].total_cmp(&energy[b]))
            .unwrap_or(0);
        let reference = phi[dom];
        let shape = (0..NQ)
            .map(|j| {
                let r = if reference.norm() > 0.0 {
                    phi[j] / reference
                } else {
                    Complex::new(0.0, 0.0)
                };
                ShapeComponent {
                    dof: dof::NAMES[j].to_string(),
                    magnitude: r.norm(),
                    phase_deg: r.arg().to_degrees(),
                    energy_fraction: if total > 0.0 { energy[j] / total } else { 0.0 },
                }
            })
            .collect();
        let (re, im) = (lambda.re, if is_real { 0.0 } else { lambda.im });
        let wn = lambda.norm();
        modes.push(Mode {
            eigenvalue_re: re,
            eigenvalue_im: im,
            natural_hz: wn / (2.0 * PI),
            damped_hz: im / (2.0 * PI),
            damping_ratio: if wn > 0.0 { -re / wn } else { 0.0 },
            dominant_dof: MODE_NAMES[dom].to_string(),
            shape,
        });
    }
    modes.sort_by(|a, b| a.natural_hz.total_cmp(&b.natural_hz));
    let road_friendly = road_friendly(&modes);
    ModalAnalysis {
        modes,
        undamped_hz: model.natural_frequencies_hz().to_vec(),
        road_friendly,
    }
}

fn road_friendly(modes: &[Mode]) -> RoadFriendly {
    let body_share = |m: &Mode| m.shape[dof::BODY].energy_fraction;
    // Prefer an oscillating mode; an overdamped body (no oscillating mode at all) still gets
    // a verdict from its real mode.
    let pick = modes
        .iter()
        .filter(|m| m.damped_hz > 0.0)
        .max_by(|a, b| body_share(a).total_cmp(&body_share(b)))
        .or_else(|| {
            modes
                .iter()
                .max_by(|a, b| body_share(a).total_cmp(&body_share(b)))
        });
    let (hz, nat, zeta) = pick.map_or((f64::NAN, f64::NAN, f64::NAN), |m| {
        (m.damped_hz, m.natural_hz, m.damping_ratio)
    });
    let frequency_ok = hz <= ROAD_FRIENDLY_MAX_HZ;
    let damping_ok = zeta >= ROAD_FRIENDLY_MIN_DAMPING;
    RoadFriendly {
        body_bounce_hz: hz,
        body_bounce_natural_hz: nat,
        body_bounce_damping_ratio: zeta,
        max_frequency_hz: ROAD_FRIENDLY_MAX_HZ,
        min_damping_ratio: ROAD_FRIENDLY_MIN_DAMPING,
        frequency_ok,
        damping_ok,
        road_friendly: frequency_ok && damping_ok,
    }
}
