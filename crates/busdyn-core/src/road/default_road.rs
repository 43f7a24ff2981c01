//! The default road (DESIGN.md §3): a synthetic stand-in for the paper's measured "good asphalt"
//! road — ISO 8608 class A, a 4 cm × 8 m cosine bump at 80 m, band-pass 0.74–44.44 m, shifted to
//! start at zero elevation. Shipped as `data/default_road.csv` and embedded in the binary.

use std::sync::OnceLock;

use super::{Bump, Iso8608, MovingAverageBandPass, Profile, RoadClass, profile_from_csv_str};
use crate::error::Result;

/// The shipped default road, `data/default_road.csv`.
pub const DEFAULT_ROAD_CSV: &str = include_str!("../../../../data/default_road.csv");

/// Label printed wherever results on the default road are shown.
pub const DEFAULT_ROAD_LABEL: &str = "default road (synthetic stand-in for the paper's measured road: ISO 8608 class A, seed 2021, 4 cm x 8 m bump at 80 m, band-pass 0.74-44.44 m)";

/// How the default road is generated: the synthetic track, the bump and the band-pass.
pub fn default_road_spec() -> (Iso8608, Bump, MovingAverageBandPass) {
    (
        Iso8608::class(RoadClass::A, 250.0, 0.05, 2021),
        Bump {
            height_m: 0.04,
            length_m: 8.0,
            center_m: 80.0,
        },
        MovingAverageBandPass::PAPER,
    )
}

/// Generate the default road from [`default_road_spec`] (what `data/default_road.csv` holds).
pub fn generate_default_road() -> Result<Profile> {
    let (iso, bump, band) = default_road_spec();
    let track = band.apply(&bump.apply(&iso.generate()?)?)?;
    let z0 = track.elevation_m[0];
    let mut p = track.map_tracks(|_, z| z.iter().map(|v| v - z0).collect());
    p.source = "default road".into();
    Ok(p)
}

/// The embedded default road, parsed once.
pub fn default_road() -> &'static Profile {
    static ROAD: OnceLock<Profile> = OnceLock::new();
    ROAD.get_or_init(|| {
        profile_from_csv_str(DEFAULT_ROAD_CSV, "default road")
            .expect("the shipped default road parses (tested)")
    })
}
