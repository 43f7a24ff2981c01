//! Metrics: pure functions that turn time histories into the figures the paper and ISO 2631-1
//! report (see docs/metrics.md). Nothing here knows about the bus model; every function takes
//! plain slices with their sample rate and returns plain data or a
//! [`BusdynError`](crate::BusdynError).
//!
//! - [`stats`]: the paper's Table 3 statistics and a numpy-compatible percentile;
//! - [`weighting`]: ISO 2631-1 / ISO 8041 frequency weightings (analog cascade and the digital
//!   filter design), built on the generic second-order-section filter of [`sos`];
//! - [`comfort`]: a_w, running r.m.s., MTVV, VDV, crest factor, the 6.2/6.3 checks and the
//!   bundled [`comfort::ComfortMetrics`]; [`comfort_label`]: ISO 2631-1 Annex C reactions;
//!   [`freq_domain`]: exact frequency-domain a_w and weighting via the FFT;
//! - [`psd`]: Welch power spectral density (MATLAB `pwelch` / SciPy `welch` conventions);
//! - [`road_load`]: dynamic load coefficient, Eisenmann's factor, n-th power and spatial
//!   (95th percentile aggregate force) damage factors.

pub mod comfort;
pub mod comfort_label;
pub mod freq_domain;
pub mod psd;
pub mod road_load;
pub mod sos;
pub mod stats;
pub mod weighting;

mod input_checks;
mod reduce;

pub use comfort::ComfortMetrics;

pub use comfort_label::ComfortLabel;
pub use psd::{Detrend, Psd, WelchConfig, Window, welch};
pub use road_load::{AxleLoadMetrics, spatial_damage_95};
pub use sos::{Biquad, SosFilter};
pub use stats::SignalStats;
pub use weighting::{Weighting, weight};
