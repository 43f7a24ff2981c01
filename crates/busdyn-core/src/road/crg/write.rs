//! Writing a profile as an OpenCRG KRBI file: two long sections (right, left) at
//! v = ∓track width / 2, big-endian float32 in 80-byte blocks padded with NaN.

use std::path::Path;

use super::data::LINE_WIDTH;
use crate::error::{BusdynError, Result};
use crate::road::Profile;

/// Longest header line, characters.
const MAX_HEADER_LINE: usize = 72;

/// `p` as the bytes of an OpenCRG KRBI file whose long sections 1 (right, v = −w/2) and 2
/// (left, v = +w/2) hold its tracks (a one-track profile gives both the same elevations);
/// `comment` becomes the `$CT` block. Needs a uniformly spaced profile.
pub fn profile_to_crg(p: &Profile, track_width_m: f64, comment: &str) -> Result<Vec<u8>> {
    super::check_track_width(track_width_m)?;
    let dx = p.uniform_spacing().ok_or_else(|| {
        BusdynError::invalid(
            format!("OpenCRG output of {}", p.source),
            "a non-uniformly spaced profile",
            "a uniform spacing (OpenCRG stores u as start + k·increment; resample first)",
        )
    })?;
    let (u0, u1) = p.span();
    let half = 0.5 * track_width_m;
    let mut h = String::from("$CT\n");
    for line in comment.lines() {
        h.extend(line.chars().take(MAX_HEADER_LINE));
        h.push('\n');
    }
    h.push_str("$\n$ROAD_CRG\n");
    for (k, v) in [
        ("reference_line_start_u", u0),
        ("reference_line_end_u", u1),
        ("reference_line_increment", dx),
        ("long_section_v_right", -half),
        ("long_section_v_left", half),
        ("long_section_v_increment", track_width_m),
    ] {
        h.push_str(&format!("{k:<25}= {v}\n"));
    }
    h.push_str("$\n$KD_DEFINITION\n#:KRBI\n");
    h.push_str(&format!("U:reference line u,m,{u0},{dx}\n"));
    h.push_str("D:long section 1,m\nD:long section 2,m\n$\n");
    h.push_str(&"$".repeat(MAX_HEADER_LINE));
    h.push('\n');
    let (left, right) = match &p.tracks_m {
        Some((l, r)) => (l, r),
        None => (&p.elevation_m, &p.elevation_m),
    };
    let mut bytes = h.into_bytes();
    let data_start = bytes.len();
    for (r, l) in right.iter().zip(left) {
        bytes.extend((*r as f32).to_be_bytes());
        bytes.extend((*l as f32).to_be_bytes());
    }
    while !(bytes.len() - data_start).is_multiple_of(LINE_WIDTH) {
        bytes.extend(f32::NAN.to_be_bytes());
    }
    Ok(bytes)
}

/// Write `p` to `path` as OpenCRG KRBI ([`profile_to_crg`]) with its tracks `track_width_m`
/// apart ([`crate::defaults::TRACK_WIDTH_M`] when `None`), safely ([`crate::io::write_bytes`]).
pub fn write_crg(
    path: &Path,
    p: &Profile,
    comment: &str,
    track_width_m: Option<f64>,
) -> Result<()> {
    let w = track_width_m.unwrap_or(crate::defaults::TRACK_WIDTH_M);
    crate::io::write_bytes(path, &profile_to_crg(p, w, comment)?)
}
