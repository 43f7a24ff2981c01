//! OpenCRG road surfaces (docs/roads-opencrg.md): a grid of elevations over the reference line's
//! u (along) and v (across, positive to the left), read from any of the four data formats and
//! sampled into two wheel tracks at v = ±track width / 2; and written as KRBI.

mod data;
mod header;
mod write;

use std::io::Read;
use std::path::Path;

pub use header::CrgFormat;
use header::{Channel, Header, SectionPos};
pub use write::{profile_to_crg, write_crg};

use crate::error::{BusdynError, Result};
use crate::road::Profile;

/// True when `head` (the start of a file, after a UTF-8 BOM and whitespace) opens an IPLOS
/// header, as OpenCRG files do (`$CT`, `$ROAD_CRG`, ...); no CSV or ERD file starts with `$`.
pub fn is_crg(head: &[u8]) -> bool {
    let head = head.strip_prefix(b"\xef\xbb\xbf").unwrap_or(head);
    head.iter()
        .find(|b| !b.is_ascii_whitespace())
        .is_some_and(|&b| b == b'$')
}

/// An OpenCRG surface on a straight reference line.
#[derive(Debug, Clone, PartialEq)]
pub struct CrgSurface {
    /// Data format the file held.
    pub format: CrgFormat,
    /// u of the first cross section, m.
    pub u_start_m: f64,
    /// u step between cross sections, m.
    pub u_increment_m: f64,
    /// v of each long section, increasing (right to left), m.
    pub v_m: Vec<f64>,
    /// Elevations per long section (in the order of `v_m`), per cross section, m; NaN where
    /// the file has no surface.
    pub z_m: Vec<Vec<f64>>,
    /// Elevation of the reference line per cross section, m: its start z plus the integrated
    /// slope (trapezoidal rule), zero without either.
    pub reference_z_m: Vec<f64>,
    /// Banking per cross section, m/m (elevation gain per m of v), if the file has it.
    pub banking: Option<Vec<f64>>,
    /// What the surface holds that busdyn reports and ignores (heading, curvature, skipped
    /// blocks and channels).
    pub ignored: Vec<String>,
}

impl CrgSurface {
    /// Parse an OpenCRG file's bytes; `source` names it in errors (with the header line, or
    /// the data's byte offset or line).
    pub fn from_bytes(bytes: &[u8], source: &str) -> Result<Self> {
        let h = header::parse_header(bytes, source)?;
        let sections = section_positions(&h, source)?;
        let (u_start, du, expected) = u_grid(&h, source)?;
        let recs = data::read_records(bytes, &h, expected, source)?;
        let n = recs.n_records;
        if let Some(e) = expected.filter(|&e| e != n) {
            let (end_u, line) = h.key("reference_line_end_u").expect("expected from end_u");
            let msg = if n < e {
                format!(
                    "truncated data: the u range {u_start} to {end_u} m by {du} m needs {e} cross \
                     sections of {} values, the data end ({}) after {n}",
                    h.channels.len(),
                    recs.end
                )
            } else {
                format!(
                    "the header disagrees with the data: the u range {u_start} to {end_u} m by \
                     {du} m gives {e} cross sections of {} values, the data hold {n}",
                    h.channels.len()
                )
            };
            return Err(BusdynError::file(source, line, msg));
        }
        if n < 2 {
            return Err(BusdynError::file(
                source,
                h.separator_line,
                format!("{n} cross section(s) of data; at least 2 are needed"),
            ));
        }
        let nch = h.channels.len();
        let column = |c: usize| -> Vec<f64> { (0..n).map(|i| recs.values[i * nch + c]).collect() };
        let find = |want: Channel| h.channels.iter().position(|(c, _)| *c == want);
        let slope = find(Channel::Slope).map(column);
        let banking = find(Channel::Banking).map(column);
        let mut ignored = Vec::new();
        if find(Channel::Heading).is_some() || h.key("reference_line_start_phi").is_some() {
            ignored.push("reference-line heading".to_string());
        }
        if find(Channel::Curvature).is_some() {
            ignored.push("reference-line curvature".to_string());
        }
        ignored.extend(h.skipped.iter().cloned());
        let z0 = h.key("reference_line_start_z").map_or(0.0, |(z, _)| z);
        let reference_z_m = reference_elevation(z0, slope.as_deref(), n, u_start, du, source)?;
        Ok(Self {
            format: h.format,
            u_start_m: u_start,
            u_increment_m: du,
            v_m: sections.iter().map(|s| s.1).collect(),
            z_m: sections.iter().map(|s| column(s.0)).collect(),
            reference_z_m,
            banking,
            ignored,
        })
    }

    /// Number of cross sections.
    pub fn len(&self) -> usize {
        self.reference_z_m.len()
    }

    /// Always false: a surface has at least two cross sections.
    pub fn is_empty(&self) -> bool {
        self.reference_z_m.is_empty()
    }

    /// u of cross section `i`, m.
    pub fn u(&self, i: usize) -> f64 {
        self.u_start_m + i as f64 * self.u_increment_m
    }

    /// The wheel track at `v` (m, positive to the left): per cross section, the grid linearly
    /// interpolated across v between the two neighbouring long sections, plus the reference
    /// line's elevation and banking × v. Errors when v lies outside the long sections or the
    /// track crosses a NaN cell (naming u and v).
    pub fn track(&self, v: f64, source: &str) -> Result<Vec<f64>> {
        let (lo, hi) = (self.v_m[0], *self.v_m.last().expect("a section"));
        if !(v >= lo && v <= hi) {
            return Err(BusdynError::file(
                source,
                0,
                format!(
                    "a wheel track at v = {v} m lies outside the surface's long sections \
                     (v from {lo} to {hi} m); give a track width of at most {} m",
                    2.0 * lo.abs().min(hi.abs())
                ),
            ));
        }
        let j = self.v_m.partition_point(|&s| s <= v).saturating_sub(1);
        let j = j.min(self.v_m.len().saturating_sub(2));
        let pairs: Vec<(usize, f64)> = if self.v_m.len() == 1 {
            vec![(0, 1.0)]
        } else {
            let t = (v - self.v_m[j]) / (self.v_m[j + 1] - self.v_m[j]);
            vec![(j, 1.0 - t), (j + 1, t)]
        };
        (0..self.len())
            .map(|i| {
                let mut z = 0.0;
                for &(k, wgt) in pairs.iter().filter(|p| p.1 != 0.0) {
                    let zk = self.z_m[k][i];
                    if zk.is_nan() {
                        return Err(BusdynError::file(
                            source,
                            0,
                            format!(
                                "the wheel track at v = {v} m crosses a NaN cell (no road \
                                 surface) at u = {} m, v = {} m",
                                self.u(i),
                                self.v_m[k]
                            ),
                        ));
                    }
                    z += wgt * zk;
                }
                let bank = self.banking.as_ref().map_or(0.0, |b| b[i]);
                if bank.is_nan() {
                    return Err(BusdynError::file(
                        source,
                        0,
                        format!("the banking at u = {} m is NaN", self.u(i)),
                    ));
                }
                Ok(z + self.reference_z_m[i] + v * bank)
            })
            .collect()
    }

    /// The two-track profile at v = ±`track_width_m`/2 (left at +, right at −).
    pub fn to_profile(&self, track_width_m: f64, source: &str) -> Result<Profile> {
        check_track_width(track_width_m)?;
        let half = 0.5 * track_width_m;
        let left = self.track(half, source)?;
        let right = self.track(-half, source)?;
        let u = (0..self.len()).map(|i| self.u(i)).collect();
        let mut label = format!(
            "{source} (OpenCRG {}, tracks at v = ±{half} m",
            self.format.name()
        );
        if !self.ignored.is_empty() {
            label.push_str(&format!("; ignored: {}", self.ignored.join(", ")));
        }
        label.push(')');
        Profile::two_track(u, left, right, label)
    }
}

/// The track width must be a positive distance of a road vehicle.
fn check_track_width(w: f64) -> Result<()> {
    if w.is_finite() && w > 0.0 && w <= 10.0 {
        Ok(())
    } else {
        Err(BusdynError::invalid(
            "track width",
            w,
            format!(
                "a distance in (0, 10] m between the wheel tracks ({} m for a bus)",
                crate::defaults::TRACK_WIDTH_M
            ),
        ))
    }
}

/// (channel index, v) of each long section, sorted by v.
fn section_positions(h: &Header, source: &str) -> Result<Vec<(usize, f64)>> {
    let err = |line: usize, msg: String| BusdynError::file(source, line, msg);
    let mut numbered = Vec::new();
    let mut at = Vec::new();
    for (i, (c, line)) in h.channels.iter().enumerate() {
        match c {
            Channel::Section(SectionPos::Numbered(k)) => numbered.push((i, *k, *line)),
            Channel::Section(SectionPos::At(v)) => at.push((i, *v)),
            _ => {}
        }
    }
    let mut out = match (numbered.is_empty(), at.is_empty()) {
        (true, true) => {
            return Err(err(
                h.separator_line,
                "no long section: `$KD_DEFINITION` needs `D:long section <k>,m` or \
                 `D:long section at v = <v>,m` channels"
                    .into(),
            ));
        }
        (false, false) => {
            return Err(err(
                numbered[0].2,
                "the long sections mix `long section <k>` and `long section at v = <v>`; a \
                 file uses one form"
                    .into(),
            ));
        }
        (true, false) => at,
        (false, true) => numbered_v(h, &numbered, source)?,
    };
    out.sort_by(|a, b| a.1.total_cmp(&b.1));
    if let Some(w) = out.windows(2).find(|w| w[0].1 == w[1].1) {
        return Err(err(
            h.channels[w[1].0].1,
            format!("two long sections at v = {} m", w[0].1),
        ));
    }
    Ok(out)
}

/// v of numbered sections from `long_section_v_right/left/increment` (right to left).
fn numbered_v(
    h: &Header,
    numbered: &[(usize, usize, usize)],
    source: &str,
) -> Result<Vec<(usize, f64)>> {
    let n = numbered.len();
    let line = numbered[0].2;
    let missing = |key: &str| {
        BusdynError::file(
            source,
            line,
            format!(
                "missing mandatory key `{key}` in $ROAD_CRG: numbered long sections take their \
                 v from long_section_v_right and long_section_v_left (m)"
            ),
        )
    };
    let (right, rl) = h
        .key("long_section_v_right")
        .ok_or_else(|| missing("long_section_v_right"))?;
    let (left, _) = h
        .key("long_section_v_left")
        .ok_or_else(|| missing("long_section_v_left"))?;
    let mut ks: Vec<usize> = numbered.iter().map(|s| s.1).collect();
    ks.sort_unstable();
    if ks != (1..=n).collect::<Vec<_>>() {
        return Err(BusdynError::file(
            source,
            line,
            format!("long sections numbered {ks:?}; expected 1 to {n}, each once"),
        ));
    }
    let sections = if let Some((dv, dl)) = h.key("long_section_v_increment") {
        let r = (left - right) / dv;
        let m = r.round() as i64 + 1;
        if !(dv > 0.0 && (r - r.round()).abs() <= 1e-6 * r.abs().max(1.0)) || m != n as i64 {
            return Err(BusdynError::file(
                source,
                dl,
                format!(
                    "the header disagrees with the data: v from {right} to {left} m by {dv} m \
                     gives {} long sections, $KD_DEFINITION defines {n}",
                    if dv > 0.0 { r + 1.0 } else { f64::NAN }
                ),
            ));
        }
        n
    } else {
        n
    };
    if sections > 1 && left <= right {
        return Err(BusdynError::file(
            source,
            rl,
            format!(
                "long_section_v_right = {right} m is not right of long_section_v_left = {left} m"
            ),
        ));
    }
    let step = if n > 1 {
        (left - right) / (n - 1) as f64
    } else {
        0.0
    };
    Ok(numbered
        .iter()
        .map(|&(i, k, _)| (i, right + (k - 1) as f64 * step))
        .collect())
}

/// (start u, increment, expected number of cross sections from the end u) of the u grid.
fn u_grid(h: &Header, source: &str) -> Result<(f64, f64, Option<usize>)> {
    let (du, line) = h
        .key("reference_line_increment")
        .or(h.u_channel.map(|(_, d, l)| (d, l)))
        .ok_or_else(|| {
            BusdynError::file(
                source,
                h.separator_line,
                "missing mandatory key `reference_line_increment` in $ROAD_CRG (or a \
                 `U:reference line u,m,<start>,<increment>` channel): the u step, m",
            )
        })?;
    if !(du.is_finite() && du > 0.0) {
        return Err(BusdynError::file(
            source,
            line,
            format!("u increment {du} m; a positive step in m"),
        ));
    }
    let start = h
        .key("reference_line_start_u")
        .map(|k| k.0)
        .or(h.u_channel.map(|u| u.0))
        .unwrap_or(0.0);
    let Some((end, el)) = h.key("reference_line_end_u") else {
        return Ok((start, du, None));
    };
    let r = (end - start) / du;
    if !(r >= 1.0 - 1e-9 && (r - r.round()).abs() <= 1e-6 * r.max(1.0)) {
        return Err(BusdynError::file(
            source,
            el,
            format!(
                "the u range {start} to {end} m is not a whole number (at least 1) of the \
                 increment {du} m"
            ),
        ));
    }
    Ok((start, du, Some(r.round() as usize + 1)))
}

/// The reference line's elevation: `z0` plus the slope integrated along u (trapezoidal).
fn reference_elevation(
    z0: f64,
    slope: Option<&[f64]>,
    n: usize,
    u_start: f64,
    du: f64,
    source: &str,
) -> Result<Vec<f64>> {
    let Some(s) = slope else {
        return Ok(vec![z0; n]);
    };
    if let Some(i) = s.iter().position(|x| x.is_nan()) {
        return Err(BusdynError::file(
            source,
            0,
            format!("the slope at u = {} m is NaN", u_start + i as f64 * du),
        ));
    }
    let mut z = Vec::with_capacity(s.len());
    let mut acc = z0;
    z.push(acc);
    for w in s.windows(2) {
        acc += 0.5 * (w[0] + w[1]) * du;
        z.push(acc);
    }
    Ok(z)
}

/// Read an OpenCRG file's bytes as a two-track profile at v = ±`track_width_m`/2 (the default
/// [`crate::defaults::TRACK_WIDTH_M`] when `None`).
pub fn profile_from_crg_bytes(
    bytes: &[u8],
    source: &str,
    track_width_m: Option<f64>,
) -> Result<Profile> {
    let w = track_width_m.unwrap_or(crate::defaults::TRACK_WIDTH_M);
    CrgSurface::from_bytes(bytes, source)?.to_profile(w, source)
}

/// Read all of `reader` (an OpenCRG file) as a two-track profile (see
/// [`profile_from_crg_bytes`]).
pub fn read_crg<R: Read>(
    mut reader: R,
    source: &str,
    track_width_m: Option<f64>,
) -> Result<Profile> {
    let mut bytes = Vec::new();
    reader
        .read_to_end(&mut bytes)
        .map_err(|e| crate::io::io_error("read", source.as_ref(), &e))?;
    profile_from_crg_bytes(&bytes, source, track_width_m)
}

/// Read a road file as [`Profile::from_path`] does; with a track width the file must be an
/// OpenCRG surface, whose wheel tracks it places at v = ±width/2.
pub fn read_road_file(path: &Path, track_width_m: Option<f64>) -> Result<Profile> {
    let Some(w) = track_width_m else {
        return Profile::from_path(path);
    };
    let source = path.display().to_string();
    let file = crate::io::files::open_limited(path, super::MAX_PROFILE_FILE_BYTES)?;
    let mut bytes = Vec::new();
    std::io::BufReader::new(file)
        .read_to_end(&mut bytes)
        .map_err(|e| crate::io::io_error("read", path, &e))?;
    if !is_crg(&bytes[..bytes.len().min(4096)]) {
        return Err(BusdynError::invalid(
            "track width",
            format!("{w} m with the profile file {source}"),
            "only with an OpenCRG surface (the width places its wheel tracks) or a synthetic \
             two-track road; a CSV or ERD file holds its tracks already",
        ));
    }
    let mut p = profile_from_crg_bytes(&bytes, &source, Some(w))?;
    p.suspect_units = crate::road::suspect_units(&p);
    Ok(p)
}
