//! busdyn-core: the whole busdyn engine, with no Python and no command line.
//!
//! Data flows one way (see docs/README.md, "How the pieces fit"): [`params::BusParams`] and a
//! [`road::Profile`] build a [`model::Model`] and an [`excitation::SampledInput`]; a [`solver`]
//! integrates them into a [`run::Response`]; [`metrics`] turn responses into comfort and road-load
//! figures; [`assess`] carries them on through road damage and roughness to fuel and CO2.
//! [`freq`] is the frequency-domain view of the same model (modes, FRFs, the stationary
//! response to an ISO 8608 road, road fit; see docs/frequency-domain.md) and [`recommend`] picks
//! a design from evaluated design points.

//!
//! # Layers
//!
//! The top-level modules form layers: each uses only the modules named before it in this list,
//! never one after it, so the data flow above is the only direction of the imports
//! (`tests/it/layers.rs` checks every `crate::` and `super::` path of every source file
//! against this list).
//!
//! 1. `error`, `defaults`, `limits`, `cancel`, `paper`: the error type, the numbers every layer
//!    shares and the one stop request (Ctrl-C, SIGTERM) every long loop checks.
//! 2. `io`: file plumbing (bounded reads, atomic writes, keyed TOML/JSON, CSV tables).
//! 3. `metrics`: ISO 2631-1 comfort, road load and statistics of sampled signals.
//! 4. `road`: profiles, their synthesis, filters, analysis and file formats.
//! 5. `params`, `model`, `eigen`, `parts`, `nonlinear`, `vehicle`: the bus, its equations of
//!    motion, the eigen-decomposition of its state matrix (faer), any in-plane vehicle from a
//!    list of parts, and a vehicle: the bus with its nonlinear settings, loaded from one file.
//! 6. `excitation`, `block`, `solver`, `energy`, `run`: one run in the time domain.
//! 7. `run_metrics`, `parts_metrics`, `record_comparison`, `freq`, `recommend`: analyses of runs
//!    and of the model (`parts_metrics`: of runs of vehicles from parts).
//! 8. `sweep`: grids of runs.
//! 9. `assess`: road damage, roughness, fuel and CO2 from sweeps of cases.

pub mod assess;
pub(crate) mod block;
pub mod cancel;
pub mod defaults;
pub mod eigen;
pub mod energy;
pub mod error;
pub mod excitation;
pub mod freq;
pub mod io;
pub mod limits;
pub mod metrics;
pub mod model;
pub mod nonlinear;
pub mod paper;
pub mod params;
pub mod parts;
pub mod parts_metrics;
pub mod recommend;
pub mod record_comparison;
pub mod road;
pub mod run;
pub mod run_metrics;
pub mod solver;
pub mod sweep;
mod vehicle;

// What a user needs, at the root: the way in for a run and for a sweep, their settings and
// results, and the error type; the modules hold the rest.
pub use error::{BusdynError, Result};
pub use metrics::{AxleLoadMetrics, ComfortMetrics, SignalStats};
pub use nonlinear::Nonlinear;
pub use params::BusParams;
pub use road::Profile;
pub use run::{InitialState, Integrated, Response, RunConfig, Simulation, integrate, simulate};
pub use run_metrics::RunMetrics;
pub use solver::{SolverConfig, SolverKind};
pub use sweep::{Axis, CaseResult, RoadSource, Sweep, SweepControl, SweepResult, SweepSpec};
pub use vehicle::{IK301_NONLINEAR_TOML, Vehicle};
