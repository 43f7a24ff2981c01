//! The default road (docs/excitation.md, "The default road"): a synthetic stand-in for the paper's
//! measured "good asphalt" road — ISO 8608 class A, a 4 cm × 8 m cosine bump at 80 m, band-pass
//! 0.74–44.44 m, shifted to start at zero elevation. Shipped as `data/default_road.csv` and
//! embedded in the binary.

use std::sync::OnceLock;

use super::{Profile, RoadSpec, profile_from_csv_str};
use crate::error::Result;

/// The shipped default road, `data/default_road.csv`.
pub const DEFAULT_ROAD_CSV: &str = include_str!("../../../../data/default_road.csv");

/// The `source` of the default road; [`Profile::describe`] replaces it by [`DEFAULT_ROAD_LABEL`].
pub const DEFAULT_ROAD_SOURCE: &str = "default road";

/// Label printed wherever results on the default road are shown.
pub const DEFAULT_ROAD_LABEL: &str = "default road (synthetic stand-in for the paper's measured road: ISO 8608 class A, seed 2021, 4 cm x 8 m bump at 80 m, band-pass 0.74-44.44 m)";

/// Generate the default road from [`RoadSpec::default_road`] (what `data/default_road.csv` holds).
pub fn generate_default_road() -> Result<Profile> {
    let mut p = RoadSpec::default_road().build(None, None)?;
    p.source = DEFAULT_ROAD_SOURCE.into();
    // The label already names the bump and the band-pass (its pass band is kept).
    p.features.clear();
    Ok(p)
}

/// The embedded default road, parsed once.
pub fn default_road() -> &'static Profile {
    static ROAD: OnceLock<Profile> = OnceLock::new();
    ROAD.get_or_init(|| {
        let mut p = profile_from_csv_str(DEFAULT_ROAD_CSV, DEFAULT_ROAD_SOURCE)
            .expect("the shipped default road parses (tested)");
        // The file holds the filtered road; its recipe says which band the filter passed.
        if let Some(bp) = RoadSpec::default_road().bandpass {
            p.pass_band_cycles_m = Some(bp.as_filter().pass_band(p.mean_spacing()));
        }
        p
    })
}
