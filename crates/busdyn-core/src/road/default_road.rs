//! The default road (DESIGN.md §3): a synthetic stand-in for the paper's measured "good asphalt"
//! road — ISO 8608 class A, a 4 cm × 8 m cosine bump at 80 m, band-pass 0.74–44.44 m, shifted to
//! start at zero elevation. Shipped as `data/default_road.csv` and embedded in the binary.

use std::sync::OnceLock;

use super::{Profile, RoadSpec, profile_from_csv_str};
use crate::error::Result;

/// The shipped default road, `data/default_road.csv`.
pub const DEFAULT_ROAD_CSV: &str = include_str!("../../../../data/default_road.csv");

/// Label printed wherever results on the default road are shown.
pub const DEFAULT_ROAD_LABEL: &str = "default road (synthetic stand-in for the paper's measured road: ISO 8608 class A, seed 2021, 4 cm x 8 m bump at 80 m, band-pass 0.74-44.44 m)";

/// Generate the default road from [`RoadSpec::default_road`] (what `data/default_road.csv` holds).
pub fn generate_default_road() -> Result<Profile> {
    let mut p = RoadSpec::default_road().build(None, None)?;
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
