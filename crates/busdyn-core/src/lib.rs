//! busdyn-core: the whole busdyn engine, with no Python and no command line.
//!
//! Data flows one way (DESIGN.md §1): [`params::BusParams`] and a [`road::Profile`] build a
//! [`model::Model`] and an [`excitation::SampledInput`]; a [`solver`] integrates them into a
//! [`run::Response`]; [`metrics`] turn responses into comfort and road-load figures.

pub mod assessment;
mod csv_table;
pub mod error;
pub mod excitation;
pub mod metrics;
pub mod model;
pub mod paper;
pub mod params;
pub mod road;
pub mod run;
pub mod signal_csv;
pub mod solver;
pub mod sweep;

pub use error::{BusdynError, Result};
pub use params::BusParams;
pub use road::Profile;
pub use run::{InitialState, Response, RunConfig, Simulation, simulate};
pub use solver::{SolverConfig, SolverKind};
