//! The frequency domain (see docs/frequency-domain.md): the model is linear and time-invariant,
//! so a stationary random road's effect is `|H(jω)|²` times the road spectrum.
//!
//! - [`eigen`]: the eigen-decomposition `A = VΛV⁻¹` (the only place faer is used);
//! - [`modal`]: modes, damping ratios, mode shapes and the EU road-friendly criteria;
//! - [`outputs`]: the outputs as rows over the state plus direct road terms;
//! - [`frf`]: frequency responses with the exact wheelbase delay, O(n) per frequency;
//! - [`road_spectrum`]: the ISO 8608 road as a temporal PSD at the vehicle's speed;
//! - [`grid`]: the integration grid, refined at every resonance;
//! - [`spectral`]: output PSDs and r.m.s. values (a_w, DLC, suspension travel), fast per case;
//! - [`fit`]: the ISO 8608 road (Gd(n0), w) that best matches target responses.

pub use crate::eigen;
pub mod fit;
pub mod frf;
pub mod grid;
pub mod modal;
pub mod outputs;
pub mod road_spectrum;
pub mod spectral;

pub use fit::{FitTarget, RoadFitConfig, RoadFitResult, fit_road, parse_targets};
pub use frf::{FrequencyResponse, FrfResult, frf, log_frequencies};
pub use grid::GridSettings;
pub use modal::{ModalAnalysis, Mode, RoadFriendly, modes};
pub use road_spectrum::{SpectralRoad, SpectralRoadOptions};
pub use spectral::{SpectralModel, SpectralPsd, SpectralResult, evaluate};
