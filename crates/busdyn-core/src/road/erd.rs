//! UMTRI ERD text profiles (see docs/roads.md, File formats), the format profilers, RoadRuf and
//! ProVAL exchange: a text header, then the numbers.
//!
//! ```text
//! ERDFILEV2.00
//!       3,   6295,     -1,      1,      5,       0.0250,     -1,
//! TITLE   LTPP SPS Section 06B410SF: Run 1
//! UNITSNAMmm      mm      mm
//! XUNITS  m
//! END
//!  0.0 0.0 0.0
//! ```
//!
//! Line 1 starts with `ERDFILEV`. Line 2 holds seven comma-separated numbers: the number of
//! channels, the number of samples per channel, four storage fields (3, 4, 5, 7) and the sample
//! interval (field 6) in `XUNITS`. Keyword lines follow until `END`: the keyword fills columns
//! 1–8; `UNITSNAM` and `SHORTNAM` hold one 8-column field per channel. After `END` come the
//! samples, one row per sample with one number per channel (read as a stream of numbers, so
//! wrapped rows read too); the distance is implicit, `x_i = x0 + i·Δx`.
//!
//! Only the text layout of LTPP/ProVAL exports (storage fields −1, 1, 5, −1) is read; the
//! meaning of the other codes is not published, so other layouts — binary ERD among them,
//! whose numbers live in `<file>.bin` — are refused rather than guessed. busdyn writes an
//! `XSTART` keyword (distance of the first sample, in `XUNITS`) when the profile does not start
//! at 0; other readers ignore it as an unknown keyword.

use std::fmt::Write as _;
use std::io::{BufRead, Read};

use serde::{Deserialize, Serialize};

use crate::error::{BusdynError, Result};
use crate::limits::{MAX_PROFILE_SPACING_M, MIN_PROFILE_SPACING_M};
use crate::road::{MAX_ABS_DISTANCE_M, MAX_POINTS, Profile};

/// Storage fields 3, 4, 5 and 7 of line 2 in the text layout busdyn reads and writes.
pub const ERD_TEXT_STORAGE: [i64; 4] = [-1, 1, 5, -1];
/// Most channels an ERD file may declare.
pub const ERD_MAX_CHANNELS: usize = 64;

/// A length unit of an ERD channel or distance axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LengthUnit {
    /// Metre.
    M,
    /// Centimetre.
    Cm,
    /// Millimetre.
    Mm,
    /// Inch (25.4 mm).
    In,
    /// Foot (0.3048 m).
    Ft,
}

impl LengthUnit {
    /// Names accepted (case-insensitive), for messages.
    pub const ACCEPTED: &'static str = "m, cm, mm, in (inch, inches), ft (foot, feet)";

    /// The unit named `s` (case-insensitive), if known.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s.trim().to_ascii_lowercase().as_str() {
            "m" | "meter" | "meters" | "metre" | "metres" => Self::M,
            "cm" => Self::Cm,
            "mm" => Self::Mm,
            "in" | "inch" | "inches" | "\"" => Self::In,
            "ft" | "foot" | "feet" | "'" => Self::Ft,
            _ => return None,
        })
    }

    /// One unit in metres.
    pub fn metres(self) -> f64 {
        match self {
            Self::M => 1.0,
            Self::Cm => 0.01,
            Self::Mm => 1e-3,
            Self::In => 0.0254,
            Self::Ft => 0.3048,
        }
    }

    /// The unit as ERD writes it.
    pub fn name(self) -> &'static str {
        match self {
            Self::M => "m",
            Self::Cm => "cm",
            Self::Mm => "mm",
            Self::In => "in",
            Self::Ft => "ft",
        }
    }
}

/// One channel of an ERD file, converted to metres.
#[derive(Debug, Clone, PartialEq)]
pub struct ErdChannel {
    /// Short name from `SHORTNAM`, if the file gives one.
    pub name: Option<String>,
    /// Unit the file stores the channel in (`UNITSNAM`).
    pub unit: LengthUnit,
    /// The samples, m.
    pub values_m: Vec<f64>,
}

/// A text ERD file, every channel in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct ErdFile {
    /// `TITLE`, if any.
    pub title: Option<String>,
    /// Distance of the first sample (`XSTART`, 0 if absent), m.
    pub start_m: f64,
    /// Sample interval (line 2, field 6, in `XUNITS`), m.
    pub spacing_m: f64,
    /// Unit of the distance axis (`XUNITS`).
    pub x_unit: LengthUnit,
    /// The channels in file order.
    pub channels: Vec<ErdChannel>,
}

impl ErdFile {
    /// The distances of the samples, m.
    pub fn distances_m(&self) -> Vec<f64> {
        let n = self.channels.first().map_or(0, |c| c.values_m.len());
        (0..n)
            .map(|i| self.start_m + i as f64 * self.spacing_m)
            .collect()
    }

    /// The road profile: one channel gives a single track; with two or more, the channels
    /// named left and right (`SHORTNAM` containing "left"/"right", or "L"/"R") are the two
    /// tracks, otherwise the first two channels are (LTPP order: left, right, centre).
    pub fn to_profile(&self, source: &str) -> Result<Profile> {
        let x = self.distances_m();
        let name = |c: &ErdChannel| c.name.as_deref().unwrap_or("").trim().to_ascii_lowercase();
        let find = |long: &str, short: &str| {
            self.channels
                .iter()
                .position(|c| name(c).contains(long) || name(c) == short)
        };
        let label = match &self.title {
            Some(t) if !t.is_empty() => format!("{source} ({t})"),
            _ => source.to_string(),
        };
        match self.channels.len() {
            1 => Profile::new(x, self.channels[0].values_m.clone(), label),
            _ => {
                let (l, r) = match (find("left", "l"), find("right", "r")) {
                    (Some(l), Some(r)) if l != r => (l, r),
                    _ => (0, 1),
                };
                Profile::two_track(
                    x,
                    self.channels[l].values_m.clone(),
                    self.channels[r].values_m.clone(),
                    label,
                )
            }
        }
    }
}

/// Parse text ERD from a string (see the module docs); errors name `source` and the line.
pub fn erd_from_str(text: &str, source: &str) -> Result<ErdFile> {
    read_erd(text.as_bytes(), source)
}

/// A road profile from ERD text: [`erd_from_str`] then [`ErdFile::to_profile`].
pub fn profile_from_erd_str(text: &str, source: &str) -> Result<Profile> {
    erd_from_str(text, source)?.to_profile(source)
}

/// Parse text ERD from a buffered reader, line by line (the numbers are never held twice).
/// Every problem is an error naming `source`, the 1-based line and what was expected: a
/// missing `ERDFILEV` line, a malformed or unsupported line 2, unknown units, a missing `END`,
/// a non-numeric value, fewer or more numbers than line 2 promises.
pub fn read_erd<R: BufRead>(mut reader: R, source: &str) -> Result<ErdFile> {
    let mut lines = Lines {
        reader: &mut reader,
        source,
        line: 0,
        buf: Vec::new(),
        in_header: false,
    };
    let err = |line: usize, msg: String| BusdynError::file(source, line, msg);
    let (nchan, npts, dx) = read_layout(&mut lines)?;
    lines.in_header = true;
    let Header {
        title,
        units,
        names,
        x_unit,
        x_start,
    } = read_header(&mut lines, nchan)?;
    lines.in_header = false;
    let spacing_m = dx * x_unit.metres();
    let (lo, hi) = (MIN_PROFILE_SPACING_M, MAX_PROFILE_SPACING_M);
    if !(lo..=hi).contains(&spacing_m) {
        return Err(err(
            2,
            format!(
                "sample interval {} {} (field 6) is {spacing_m:e} m; expected {lo:e} m to \
                 {hi:e} m (a road profiler samples at millimetres to decimetres: check the \
                 XUNITS line and field 6)",
                crate::error::short_value(&dx.to_string()),
                x_unit.name()
            ),
        ));
    }
    let start_m = x_start * x_unit.metres();
    let span = start_m.abs() + (npts - 1) as f64 * spacing_m;
    if span > MAX_ABS_DISTANCE_M {
        return Err(err(
            2,
            format!(
                "{npts} samples at {spacing_m} m reach {span:e} m; distances are limited to \
                 {MAX_ABS_DISTANCE_M:e} m"
            ),
        ));
    }

    let values = read_values(&mut lines, &units, npts)?;
    let channels = values
        .into_iter()
        .enumerate()
        .map(|(j, values_m)| ErdChannel {
            name: names
                .as_ref()
                .and_then(|n| n.get(j).cloned())
                .filter(|n| !n.is_empty()),
            unit: units[j],
            values_m,
        })
        .collect();
    Ok(ErdFile {
        title,
        start_m,
        spacing_m,
        x_unit,
        channels,
    })
}

/// The ERD keyword lines up to `END` that busdyn uses.
struct Header {
    title: Option<String>,
    units: Vec<LengthUnit>,
    names: Option<Vec<String>>,
    x_unit: LengthUnit,
    x_start: f64,
}

/// Lines 1 and 2 of an ERD file: the `ERDFILEV` tag and the layout, as (channels, samples per
/// channel, sample interval in the file's distance unit).
fn read_layout<R: BufRead>(lines: &mut Lines<'_, R>) -> Result<(usize, usize, f64)> {
    let source = lines.source;
    let err = |line: usize, msg: String| BusdynError::file(source, line, msg);
    let first = lines.next()?.unwrap_or_default();
    let first = first.trim_start_matches('\u{feff}').trim();
    if !first.starts_with("ERDFILEV") {
        return Err(err(
            1,
            format!(
                "not an ERD file: first line `{}`; expected `ERDFILEV2.00`",
                crate::io::echo(first)
            ),
        ));
    }
    let Some(layout) = lines.next()? else {
        return Err(err(
            2,
            "the file ends after line 1; expected the layout line `NCHAN, NPTS, -1, 1, 5, DX, -1,`"
                .into(),
        ));
    };
    let fields: Vec<&str> = layout
        .split(',')
        .map(str::trim)
        .filter(|f| !f.is_empty())
        .collect();
    if fields.len() != 7 {
        return Err(err(
            2,
            format!(
                "layout line has {} fields `{}`; expected 7 comma-separated numbers \
                 `NCHAN, NPTS, -1, 1, 5, DX, -1,`",
                fields.len(),
                crate::io::echo(layout.trim())
            ),
        ));
    }
    let int = |i: usize| -> Result<i64> {
        fields[i].parse::<i64>().map_err(|_| {
            err(
                2,
                format!(
                    "layout field {}: `{}` is not an integer",
                    i + 1,
                    crate::io::echo(fields[i])
                ),
            )
        })
    };
    let nchan = int(0)?;
    let npts = int(1)?;
    let storage = [int(2)?, int(3)?, int(4)?, int(6)?];
    let dx: f64 = fields[5].parse().map_err(|_| {
        err(
            2,
            format!(
                "layout field 6 (sample interval): `{}` is not a number",
                crate::error::short_value(fields[5])
            ),
        )
    })?;
    if !(1..=ERD_MAX_CHANNELS as i64).contains(&nchan) {
        return Err(err(
            2,
            format!("{nchan} channels (field 1); expected 1 to {ERD_MAX_CHANNELS}"),
        ));
    }
    if !(2..=MAX_POINTS as i64).contains(&npts) {
        return Err(err(
            2,
            format!("{npts} samples per channel (field 2); expected 2 to {MAX_POINTS}"),
        ));
    }
    if !(dx.is_finite() && dx > 0.0) {
        return Err(err(
            2,
            format!("sample interval {dx} (field 6); expected a positive number"),
        ));
    }
    if storage != ERD_TEXT_STORAGE {
        return Err(err(
            2,
            format!(
                "storage fields 3, 4, 5, 7 are {}, {}, {}, {}; busdyn reads the text layout of \
                 LTPP/ProVAL exports (-1, 1, 5, -1) only. Binary ERD (numbers in `<file>.bin`) \
                 and other layouts are not supported: export the profile as text ERD or CSV",
                storage[0], storage[1], storage[2], storage[3]
            ),
        ));
    }
    Ok((nchan as usize, npts as usize, dx))
}

/// The keyword lines after the layout, up to `END`; `nchan` channels need one unit each.
fn read_header<R: BufRead>(lines: &mut Lines<'_, R>, nchan: usize) -> Result<Header> {
    let source = lines.source;
    let err = |line: usize, msg: String| BusdynError::file(source, line, msg);
    let mut title = None;
    let mut units: Option<(Vec<LengthUnit>, usize)> = None;
    let mut names: Option<Vec<String>> = None;
    let mut x_unit: Option<LengthUnit> = None;
    let mut x_start = 0.0;
    let unit = |line: usize, what: &str, s: &str| {
        LengthUnit::parse(s).ok_or_else(|| {
            err(
                line,
                format!(
                    "unknown unit `{}` for {what}; expected {}",
                    crate::io::echo(s),
                    LengthUnit::ACCEPTED
                ),
            )
        })
    };
    loop {
        let Some(text) = lines.next()? else {
            return Err(err(
                lines.line,
                "the header has no `END` line; expected keyword lines, then `END`, then the numbers"
                    .into(),
            ));
        };
        let line = lines.line;
        if text.trim().is_empty() {
            continue;
        }
        let (key, rest) = match text.char_indices().nth(8) {
            Some((i, _)) => (text[..i].trim(), &text[i..]),
            None => (text.trim(), ""),
        };
        match key {
            "END" => break,
            "TITLE" => title = Some(rest.trim().to_string()),
            "UNITSNAM" => {
                let u: Vec<&str> = rest.split_whitespace().collect();
                if u.len() != nchan {
                    return Err(err(
                        line,
                        format!(
                            "UNITSNAM names {} unit(s) `{}`; expected one per channel ({nchan})",
                            u.len(),
                            crate::io::echo(rest.trim())
                        ),
                    ));
                }
                let parsed = u
                    .iter()
                    .enumerate()
                    .map(|(j, s)| unit(line, &format!("channel {}", j + 1), s))
                    .collect::<Result<Vec<_>>>()?;
                units = Some((parsed, line));
            }
            "SHORTNAM" => {
                let chars: Vec<char> = rest.chars().collect();
                names = Some(
                    chars
                        .chunks(8)
                        .map(|c| c.iter().collect::<String>().trim().to_string())
                        .collect(),
                );
            }
            "XUNITS" => x_unit = Some(unit(line, "the distance (XUNITS)", rest.trim())?),
            "XSTART" => {
                x_start = rest
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        err(
                            line,
                            format!(
                                "XSTART `{}` is not a number",
                                crate::error::short_value(rest)
                            ),
                        )
                    })?;
            }
            // Other keywords (DATE, LONGNAME, GENNAME, XNAME, …) carry nothing busdyn uses.
            _ => {}
        }
    }
    let end_line = lines.line;
    let (units, _) = units.ok_or_else(|| {
        err(
            end_line,
            format!(
                "no UNITSNAM line before END; the elevation unit of each channel must be given \
                 ({})",
                LengthUnit::ACCEPTED
            ),
        )
    })?;
    let x_unit = x_unit.ok_or_else(|| {
        err(
            end_line,
            format!(
                "no XUNITS line before END; the unit of the sample interval must be given ({})",
                LengthUnit::ACCEPTED
            ),
        )
    })?;
    Ok(Header {
        title,
        units,
        names,
        x_unit,
        x_start,
    })
}

/// The numbers after `END`, sample by sample, one elevation per channel in `units`, as metres
/// per channel; exactly `npts` samples.
fn read_values<R: BufRead>(
    lines: &mut Lines<'_, R>,
    units: &[LengthUnit],
    npts: usize,
) -> Result<Vec<Vec<f64>>> {
    let source = lines.source;
    let err = |line: usize, msg: String| BusdynError::file(source, line, msg);
    let nchan = units.len();
    let total = nchan * npts;
    let cap = npts.min(1 << 20);
    let mut values: Vec<Vec<f64>> = (0..nchan).map(|_| Vec::with_capacity(cap)).collect();
    let mut count = 0usize;
    while let Some(text) = lines.next()? {
        let line = lines.line;
        for tok in text.split(|c: char| c.is_whitespace() || c == ',') {
            if tok.is_empty() {
                continue;
            }
            let v: f64 = tok.parse().map_err(|_| {
                err(
                    line,
                    format!(
                        "`{}` is not a number; expected {nchan} numbers per sample",
                        crate::error::short_value(tok)
                    ),
                )
            })?;
            if !v.is_finite() {
                return Err(err(
                    line,
                    format!("{} is not a finite number", crate::error::short_value(tok)),
                ));
            }
            if count == total {
                return Err(err(
                    line,
                    format!(
                        "more numbers than the header promises ({nchan} channels × {npts} \
                         samples = {total})"
                    ),
                ));
            }
            let j = count % nchan;
            crate::limits::push(
                &mut values[j],
                v * units[j].metres(),
                "ERD channels",
                "a shorter or coarser profile",
            )?;
            count += 1;
        }
    }
    if count < total {
        return Err(err(
            lines.line,
            format!(
                "the data end after {count} of {total} numbers ({nchan} channels × {npts} \
                 samples; sample {} is incomplete or missing): the file is truncated or line 2 \
                 is wrong",
                count / nchan + 1
            ),
        ));
    }
    Ok(values)
}

/// Write a profile as text ERD in metres: one channel (`Elev`) for a single track, two
/// (`Left`, `Right`) for a two-track profile; numbers in the shortest form that reads back
/// exactly. ERD has an implicit distance axis, so the profile must be uniformly spaced.
pub fn profile_to_erd_string(p: &Profile, title: &str) -> Result<String> {
    let dx = p.uniform_spacing().ok_or_else(|| {
        BusdynError::invalid(
            format!("ERD output of road profile {}", p.source),
            "non-uniform point spacing",
            "a uniformly spaced profile (ERD stores only the interval; resample it first)",
        )
    })?;
    let tracks: Vec<(&str, &[f64])> = match &p.tracks_m {
        Some((l, r)) => vec![("Left", l), ("Right", r)],
        None => vec![("Elev", &p.elevation_m)],
    };
    let mut s = String::with_capacity(p.len() * 24 * tracks.len() + 256);
    let [f3, f4, f5, f7] = ERD_TEXT_STORAGE;
    let _ = writeln!(s, "ERDFILEV2.00");
    let _ = writeln!(
        s,
        "{:>7},{:>8},{f3:>8},{f4:>8},{f5:>8},{dx:>14},{f7:>8},",
        tracks.len(),
        p.len()
    );
    let title: String = title.chars().filter(|c| !c.is_control()).collect();
    let _ = writeln!(s, "TITLE   {title}");
    let field = |v: &str| format!("{v:<8}");
    let _ = writeln!(
        s,
        "SHORTNAM{}",
        tracks
            .iter()
            .map(|(n, _)| field(n))
            .collect::<String>()
            .trim_end()
    );
    let _ = writeln!(
        s,
        "UNITSNAM{}",
        tracks
            .iter()
            .map(|_| field("m"))
            .collect::<String>()
            .trim_end()
    );
    let _ = writeln!(s, "XUNITS  m");
    let x0 = p.distance_m[0];
    if x0 != 0.0 {
        let _ = writeln!(s, "XSTART  {x0}");
    }
    let _ = writeln!(s, "END");
    for i in 0..p.len() {
        for (j, (_, z)) in tracks.iter().enumerate() {
            if j > 0 {
                s.push(' ');
            }
            let _ = write!(s, "{}", z[i]);
        }
        s.push('\n');
    }
    Ok(s)
}

/// Line reader that counts lines, strips CR and refuses invalid UTF-8 with the line number,
/// except in the keyword lines of the header (`in_header`), whose free text (a `TITLE` in
/// Latin-1) is decoded lossily as long as it holds no control bytes (binary data does).
struct Lines<'a, R: BufRead> {
    reader: &'a mut R,
    source: &'a str,
    line: usize,
    buf: Vec<u8>,
    in_header: bool,
}

impl<R: BufRead> Lines<'_, R> {
    fn next(&mut self) -> Result<Option<String>> {
        self.buf.clear();
        if (self.line + 1).is_multiple_of(crate::cancel::CHECK_EVERY) {
            crate::cancel::check(&format!("reading {}", self.source))?;
        }
        // One byte past the cap tells a line at the cap from a longer one, which is refused
        // before its buffer grows any further.
        let cap = crate::io::MAX_LINE_BYTES;
        let n = (&mut *self.reader)
            .take(cap as u64 + 1)
            .read_until(b'\n', &mut self.buf)
            .map_err(|e| crate::io::io_error("read", self.source.as_ref(), &e))?;
        if n == 0 {
            return Ok(None);
        }
        self.line += 1;
        if n > cap {
            return Err(BusdynError::file(
                self.source,
                self.line,
                format!("line longer than {cap} bytes (is this a text ERD file?)"),
            ));
        }
        while matches!(self.buf.last(), Some(b'\n' | b'\r')) {
            self.buf.pop();
        }
        let text_bytes = || self.buf.iter().all(|&b| b >= 0x20 || b == b'\t');
        match std::str::from_utf8(&self.buf) {
            Ok(s) => Ok(Some(s.to_string())),
            Err(_) if self.in_header && text_bytes() => {
                Ok(Some(String::from_utf8_lossy(&self.buf).into_owned()))
            }
            Err(_) => Err(BusdynError::file(
                self.source,
                self.line,
                "not text (invalid UTF-8): binary ERD data is not supported; expected text ERD",
            )),
        }
    }
}
