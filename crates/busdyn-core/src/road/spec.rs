//! A recipe for a synthetic road: an ISO 8608 track, an optional bump and band-pass.

use super::{Bump, Iso8608, MovingAverageBandPass, Profile, RoadClass};
use crate::error::Result;

/// How to build a synthetic road.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadSpec {
    /// The ISO 8608 track (its seed and Gd(n0) are replaced by seed/class axes).
    pub iso: Iso8608,
    /// The class the track was made from, if any.
    pub class: Option<RoadClass>,
    /// Optional bump added before filtering.
    pub bump: Option<Bump>,
    /// Optional moving-average band-pass.
    pub bandpass: Option<MovingAverageBandPass>,
    /// Shift the result so it starts at zero elevation (as the default road does).
    pub zero_start: bool,
}

impl RoadSpec {
    /// The recipe of the default road (docs/excitation.md, "The default road"): ISO 8608 class A,
    /// seed 2021, 250 m at 0.05 m, a 4 cm × 8 m cosine bump at 80 m, band-pass 0.74–44.44 m,
    /// starting at zero.
    pub fn default_road() -> Self {
        Self {
            iso: Iso8608::class(RoadClass::A, 250.0, 0.05, 2021),
            class: Some(RoadClass::A),
            bump: Some(Bump {
                height_m: 0.04,
                length_m: 8.0,
                center_m: 80.0,
            }),
            bandpass: Some(MovingAverageBandPass::PAPER),
            zero_start: true,
        }
    }

    /// Build the road, optionally with another seed or class.
    pub fn build(&self, seed: Option<u64>, class: Option<RoadClass>) -> Result<Profile> {
        let mut iso = self.iso;
        if let Some(s) = seed {
            iso.seed = s;
        }
        if let Some(c) = class {
            iso.gd_n0 = c.gd_n0();
        }
        let mut p = iso.generate()?;
        if let Some(b) = &self.bump {
            p = b.apply(&p)?;
        }
        if let Some(b) = &self.bandpass {
            p = b.apply(&p)?;
        }
        if self.zero_start {
            let z0 = p.elevation_m[0];
            p = p.map_tracks(|_, z| z.iter().map(|v| v - z0).collect());
        }
        Ok(p)
    }
}
