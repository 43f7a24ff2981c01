//! Whether a profile's elevations look as if they were read in the wrong length unit: a
//! profile logged in millimetres and read as metres has an IRI a thousand times too large
//! (2 292 m/km instead of 2.3), one in metres read as millimetres a thousand times too small.
//! Real roads lie between a new motorway's IRI of about 0.5 m/km and an unpaved track's 20-25
//! (Sayers, Gillespie and Paterson, World Bank Technical Paper 46, 1986, Fig. 1.1), so an IRI
//! outside [`PLAUSIBLE_IRI_M_KM`] names both readings.

use serde::Serialize;

use super::iri::{IRI_MAX_SPACING_M, iri_m_km};
use super::profile::Profile;

/// IRI range of real roads read in the right unit, m/km: below it or above it (by the margin
/// of a factor 10 on each side of the World Bank scale) the unit is suspect.
pub const PLAUSIBLE_IRI_M_KM: [f64; 2] = [0.05, 50.0];

/// Shortest profile whose IRI is judged, m (a few IRI initialisation lengths).
pub const MIN_UNIT_CHECK_LENGTH_M: f64 = 50.0;

/// A profile whose elevations look like another unit than the one they were read in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SuspectUnits {
    /// IRI of the profile as read, m/km.
    pub iri_as_read_m_km: f64,
    /// Factor that would bring the elevations to metres if the suspicion is right (1e-3: the
    /// values are millimetres; 1e3: they are kilometres' worth of metres, i.e. metres read as
    /// millimetres).
    pub factor: f64,
}

impl SuspectUnits {
    /// The warning, naming both readings.
    pub fn message(&self) -> String {
        let (what, other) = if self.factor < 1.0 {
            ("millimetres read as metres", "millimetres")
        } else {
            ("metres read as millimetres", "metres")
        };
        format!(
            "the profile's elevations look like {what}: IRI {:.4} m/km as read, {:.4} m/km read \
             as {other} (real roads: about 0.5-25 m/km); check the elevation unit (CSV \
             `elevation_m` is metres; ERD `UNITSNAM` names the unit)",
            self.iri_as_read_m_km,
            self.iri_as_read_m_km * self.factor
        )
    }
}

/// The suspicion for `p`, if its IRI is outside [`PLAUSIBLE_IRI_M_KM`]; `None` for a plausible,
/// exactly flat, too short or too coarsely spaced profile.
pub fn suspect_units(p: &Profile) -> Option<SuspectUnits> {
    if p.length() < MIN_UNIT_CHECK_LENGTH_M {
        return None;
    }
    let (q, _) = p.on_uniform_grid().ok()?;
    let dx = q.mean_spacing();
    if dx > IRI_MAX_SPACING_M {
        return None;
    }
    let iri = iri_m_km(&q.elevation_m, dx).ok()?;
    let [lo, hi] = PLAUSIBLE_IRI_M_KM;
    let factor = if iri > hi {
        1e-3
    } else if iri > 0.0 && iri < lo {
        1e3
    } else {
        return None;
    };
    Some(SuspectUnits {
        iri_as_read_m_km: iri,
        factor,
    })
}
