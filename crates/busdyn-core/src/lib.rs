//! busdyn-core: the whole busdyn engine, with no Python and no command line.
//!
//! Data flows one way (DESIGN.md §1): [`params::BusParams`] and a [`road::Profile`] build a
//! [`model::Model`] and an [`excitation::Excitation`]; a [`solver`] integrates them into a
//! [`response::Response`]; [`metrics`] turn responses into comfort and road-load figures; and
//! [`sweep`] runs many cases in parallel.

pub mod error;
pub mod metrics;

pub use error::{BusdynError, Result};
