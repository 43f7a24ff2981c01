//! The road of a sweep: a fixed profile, or a synthetic recipe that can be rebuilt with another
//! seed or ISO 8608 class for each case.

use crate::error::Result;
use crate::road::{Profile, RoadClass, RoadSpec, default_road};

/// The road of a sweep.
#[derive(Debug, Clone)]
pub enum RoadSource {
    /// One profile for every case (a measured road, or the shipped default road).
    Fixed(Profile),
    /// A recipe rebuilt for every seed/class of the grid.
    Synthetic(RoadSpec),
}

impl RoadSource {
    /// The shipped default road; with seed or class axes it is rebuilt from its recipe.
    pub fn default_road() -> Self {
        Self::Synthetic(RoadSpec::default_road())
    }

    /// The profile for one case; a synthetic default road with its own seed and class is the
    /// shipped profile itself (identical to 1e-12 m, see the road tests).
    pub fn build(&self, seed: Option<u64>, class: Option<RoadClass>) -> Result<Profile> {
        match self {
            Self::Fixed(p) => Ok(p.clone()),
            Self::Synthetic(s)
                if seed.is_none() && class.is_none() && *s == RoadSpec::default_road() =>
            {
                Ok(default_road().clone())
            }
            Self::Synthetic(s) => s.build(seed, class),
        }
    }
}
