//! busdyn-core: the whole busdyn engine, with no Python and no command line.
//!
//! Data flows one way (see docs/README.md, "How the pieces fit"): [`params::BusParams`] and a
//! [`road::Profile`] build a [`model::Model`] and an [`excitation::SampledInput`]; a [`solver`]
//! integrates them into a [`run::Response`]; [`metrics`] turn responses into comfort and road-load
//! figures; [`assess`] carries them on through road damage and roughness to fuel and CO2.
//! [`freq`] is the frequency-domain view of the same model (modes, FRFs, the stationary
//! response to an ISO 8608 road, road fit; see docs/frequency-domain.md) and [`recommend`] picks
//! a design from evaluated design points.

pub mod assess;
pub mod assessment;
pub(crate) mod block;
pub mod cancel;
pub mod defaults;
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
pub mod recommend;
pub mod road;
pub mod run;
pub mod solver;
pub mod sweep;
pub mod validation;
pub mod vehicle;

pub use error::{BusdynError, Result};
pub use nonlinear::Nonlinear;
pub use params::BusParams;
pub use road::Profile;
pub use run::{
    InitialState, Integrated, Response, RunConfig, Simulation, integrate, simulate,
    simulate_nonlinear,
};
pub use solver::{SolverConfig, SolverKind};
pub use vehicle::Vehicle;
