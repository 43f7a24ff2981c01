//! The summary of a road profile that `busdyn road info` prints: length, spacing, IRI (in-plane
//! track, each track, MRI and HRI, per segment), the ISO 8608 fit and class, and elevation
//! statistics (see docs/roads.md).

use serde::Serialize;

use super::Profile;
use super::iri::{IRI_MAX_SPACING_M, ProfileIri, RoadSegment};
use super::iso8608::RoadClass;
use super::spectrum::RoadPsd;
use crate::error::Result;
use crate::metrics::SignalStats;

/// How far the fitted waviness may be from the class table's w = 2 before the summary notes
/// it (and the class at w = 2 beside the fitted one).
pub const WAVINESS_NOTE_DEVIATION: f64 = 0.5;

/// Summary figures of a road profile; serialises to the JSON of `busdyn road info`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RoadInfo {
    /// The profile's description ([`Profile::describe`]).
    pub description: String,
    /// Length covered, m.
    pub length_m: f64,
    /// Point spacing of the analysed grid, m.
    pub spacing_m: f64,
    /// Number of points.
    pub points: usize,
    /// Number of tracks (1 or 2).
    pub tracks: usize,
    /// IRI of the in-plane track (the average of two tracks), m/km; `None` if the spacing is
    /// too coarse for IRI (see `notes`).
    pub iri_m_km: Option<f64>,
    /// IRI of the left track (two tracks), m/km.
    pub iri_left_m_km: Option<f64>,
    /// IRI of the right track (two tracks), m/km.
    pub iri_right_m_km: Option<f64>,
    /// Mean roughness index (IRI_left + IRI_right)/2 (two tracks), m/km.
    pub mri_m_km: Option<f64>,
    /// Half-car roughness index, the IRI of the averaged profile (two tracks), m/km.
    pub hri_m_km: Option<f64>,
    /// IRI per segment (empty without a segment length).
    pub segments: Vec<RoadSegment>,
    /// Fitted Gd(n0) of the in-plane track, m³.
    pub gd_n0_m3: Option<f64>,
    /// Fitted waviness w of the in-plane track.
    pub waviness: Option<f64>,
    /// ISO 8608 class of the in-plane track from the fitted Gd(n0).
    pub iso8608_class: Option<RoadClass>,
    /// Gd(n0) of the in-plane track fitted with w = 2, m³.
    pub gd_n0_w2_m3: Option<f64>,
    /// ISO 8608 class from `gd_n0_w2_m3`.
    pub iso8608_class_w2: Option<RoadClass>,
    /// ISO 8608 class of the left track (two tracks; each track is rougher than their average).
    pub iso8608_class_left: Option<RoadClass>,
    /// ISO 8608 class of the right track (two tracks).
    pub iso8608_class_right: Option<RoadClass>,
    /// Spatial-frequency band of the fit [n_lo, n_hi], cycles/m.
    pub fit_band_cycles_m: Option<[f64; 2]>,
    /// Statistics of the in-plane elevation, m (max, min, mean, dispersion in m², std, r.m.s.).
    pub elevation_m: SignalStats,
    /// What was done to make the figures possible or why one is missing (resampling, too
    /// coarse for IRI, too short for a PSD fit).
    pub notes: Vec<String>,
}

impl RoadInfo {
    /// Summarise `profile`, with IRI per segment of `segment_m` (m) if given. A non-uniformly
    /// spaced profile is first resampled at its median spacing (noted); IRI needs a spacing of at
    /// most 0.3048 m and the ISO 8608 fit a record long enough for three one-third-octave
    /// bands — a figure that cannot be computed is `None` with a note. Errors for a bad
    /// segment length.
    pub fn of(profile: &Profile, segment_m: Option<f64>) -> Result<Self> {
        let (p, note) = profile.on_uniform_grid()?;
        let p = p.as_ref();
        let mut notes: Vec<String> = note.into_iter().collect();
        notes.extend(profile.suspect_units.map(|s| s.message()));
        let dx = p.spacing();
        let iri = if dx <= IRI_MAX_SPACING_M {
            Some(ProfileIri::of(p, segment_m)?)
        } else {
            notes.push(format!(
                "no IRI: spacing {dx} m is coarser than {IRI_MAX_SPACING_M} m"
            ));
            None
        };
        let band = p.pass_band_cycles_m;
        let fit_of = |z: &[f64], notes: &mut Vec<String>| -> Result<_> {
            if z.len() < 64 {
                notes.push(format!(
                    "no ISO 8608 fit: {} points, at least 64 needed",
                    z.len()
                ));
                return Ok(None);
            }
            let psd = RoadPsd::of_in_band(z, dx, band)?;
            if let Some(n) = &psd.note {
                notes.push(n.clone());
            }
            Ok(psd.fit)
        };
        let fit = fit_of(&p.elevation_m, &mut notes)?;
        if let Some(f) = fit.filter(|f| (f.waviness - 2.0).abs() > WAVINESS_NOTE_DEVIATION) {
            notes.push(format!(
                "the fitted waviness w = {:.2} is far from the class table's w = 2: the spectrum \
                 is not the n^-2 line the classes assume (a localised feature such as a bump, or a \
                 filter, bends it); at w = 2 the class is {}",
                f.waviness, f.class_w2
            ));
        }
        let (class_l, class_r) = match &p.tracks_m {
            Some((l, r)) => {
                let mut ignore = Vec::new();
                (
                    fit_of(l, &mut ignore)?.map(|f| f.class),
                    fit_of(r, &mut ignore)?.map(|f| f.class),
                )
            }
            None => (None, None),
        };
        Ok(Self {
            description: profile.describe(),
            length_m: p.length(),
            spacing_m: dx,
            points: p.len(),
            tracks: p.n_tracks(),
            iri_m_km: iri.as_ref().map(|i| i.iri_m_km),
            iri_left_m_km: iri.as_ref().and_then(|i| i.iri_left_m_km),
            iri_right_m_km: iri.as_ref().and_then(|i| i.iri_right_m_km),
            mri_m_km: iri.as_ref().and_then(|i| i.mri_m_km),
            hri_m_km: iri.as_ref().and_then(|i| i.hri_m_km),
            segments: iri.map(|i| i.segments).unwrap_or_default(),
            gd_n0_m3: fit.map(|f| f.gd_n0_m3),
            waviness: fit.map(|f| f.waviness),
            iso8608_class: fit.map(|f| f.class),
            gd_n0_w2_m3: fit.map(|f| f.gd_n0_w2_m3),
            iso8608_class_w2: fit.map(|f| f.class_w2),
            iso8608_class_left: class_l,
            iso8608_class_right: class_r,
            fit_band_cycles_m: fit.map(|f| f.band_cycles_m),
            elevation_m: SignalStats::of(&p.elevation_m)?,
            notes,
        })
    }
}
