//! The road of a sweep: a fixed profile, or a synthetic recipe that can be rebuilt with another
//! seed or ISO 8608 class for each case.

use crate::error::Result;
use crate::road::{Profile, ProfileFilter, RoadClass, RoadSpec, default_road};

/// The road of a sweep.
#[derive(Debug, Clone)]
pub enum RoadSource {
    /// One profile for every case (a measured road, or the shipped default road).
    Fixed(Profile),
    /// A recipe rebuilt for every seed/class of the grid.
    Synthetic(RoadSpec),
    /// A synthetic recipe whose every build is then filtered (e.g. the tyre footprint).
    Filtered {
        /// The recipe.
        base: Box<RoadSource>,
        /// Filters applied in order to each built profile.
        filters: Vec<ProfileFilter>,
    },
}

impl RoadSource {
    /// The shipped default road; with seed or class axes it is rebuilt from its recipe.
    pub fn default_road() -> Self {
        Self::Synthetic(RoadSpec::default_road())
    }

    /// This road with `filters` applied to every profile it yields (a fixed profile is filtered
    /// once, now; a recipe after each build). Errors if a filter does not fit a fixed profile.
    pub fn with_filters(self, filters: Vec<ProfileFilter>) -> Result<Self> {
        if filters.is_empty() {
            return Ok(self);
        }
        Ok(match self {
            Self::Fixed(p) => {
                let mut p = p;
                for f in &filters {
                    p = f.apply(&p)?;
                }
                Self::Fixed(p)
            }
            Self::Filtered {
                base,
                filters: mut first,
            } => {
                first.extend(filters);
                Self::Filtered {
                    base,
                    filters: first,
                }
            }
            s @ Self::Synthetic(_) => Self::Filtered {
                base: Box::new(s),
                filters,
            },
        })
    }

    /// The synthetic recipe behind this road, if it is rebuilt per case.
    pub fn recipe(&self) -> Option<&RoadSpec> {
        match self {
            Self::Fixed(_) => None,
            Self::Synthetic(s) => Some(s),
            Self::Filtered { base, .. } => base.recipe(),
        }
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
            Self::Filtered { base, filters } => {
                let mut p = base.build(seed, class)?;
                for f in filters {
                    p = f.apply(&p)?;
                }
                Ok(p)
            }
        }
    }
}
