//! The IPLOS text header of an OpenCRG file: its blocks, the `$ROAD_CRG` keys, the
//! `$KD_DEFINITION` data format and channels, and where the data begin.

use crate::error::{BusdynError, Result};

/// The four OpenCRG data formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CrgFormat {
    /// Big-endian IEEE float32 records.
    Krbi,
    /// Big-endian IEEE float64 records.
    Kdbi,
    /// Text, fixed-width fields of 10 characters, 8 a line.
    Lrfi,
    /// Text, fixed-width fields of 20 characters, 4 a line.
    Ldfi,
}

impl CrgFormat {
    fn parse(s: &str) -> Option<Self> {
        match s.trim().to_ascii_uppercase().as_str() {
            "KRBI" => Some(Self::Krbi),
            "KDBI" => Some(Self::Kdbi),
            "LRFI" => Some(Self::Lrfi),
            "LDFI" => Some(Self::Ldfi),
            _ => None,
        }
    }

    /// `KRBI`, `KDBI`, `LRFI` or `LDFI`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Krbi => "KRBI",
            Self::Kdbi => "KDBI",
            Self::Lrfi => "LRFI",
            Self::Ldfi => "LDFI",
        }
    }

    /// Bytes of one binary value, or characters of one text field.
    pub(super) fn width(self) -> usize {
        match self {
            Self::Krbi => 4,
            Self::Kdbi => 8,
            Self::Lrfi => 10,
            Self::Ldfi => 20,
        }
    }

    /// True for the binary formats.
    pub(super) fn is_binary(self) -> bool {
        matches!(self, Self::Krbi | Self::Kdbi)
    }
}

/// Where a long section lies across the road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum SectionPos {
    /// `long section <k>`: the k-th from the right, placed by the `long_section_v_*` keys.
    Numbered(usize),
    /// `long section at v = <v>`: its own v, m.
    At(f64),
}

/// What one stored data column holds.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Channel {
    /// Elevations of a long section, m.
    Section(SectionPos),
    /// Heading of the reference line, rad.
    Heading,
    /// Slope of the reference line, m/m.
    Slope,
    /// Banking of the reference line, m/m.
    Banking,
    /// Curvature of the reference line, 1/m.
    Curvature,
    /// A channel busdyn does not use.
    Other(String),
}

/// The parsed header.
#[derive(Debug, Clone)]
pub(super) struct Header {
    pub format: CrgFormat,
    /// Numeric `$ROAD_CRG` keys (lower case) with their values and 1-based lines.
    pub keys: Vec<(String, f64, usize)>,
    /// The `U:` channel's start and increment, m, and its line.
    pub u_channel: Option<(f64, f64, usize)>,
    /// The `D:` channels in storage order, with their lines.
    pub channels: Vec<(Channel, usize)>,
    /// Blocks and channels skipped, for the profile's description.
    pub skipped: Vec<String>,
    /// Byte offset of the first data byte.
    pub data_offset: usize,
    /// 1-based line of the separator.
    pub separator_line: usize,
}

impl Header {
    /// A `$ROAD_CRG` key's value and line.
    pub fn key(&self, name: &str) -> Option<(f64, usize)> {
        self.keys
            .iter()
            .rev()
            .find(|(k, _, _)| k == name)
            .map(|&(_, v, l)| (v, l))
    }
}

/// Parse the header of `bytes` (an OpenCRG file); `source` names it in errors.
pub(super) fn parse_header(bytes: &[u8], source: &str) -> Result<Header> {
    let err = |line: usize, msg: String| BusdynError::file(source, line, msg);
    let mut format: Option<CrgFormat> = None;
    let mut keys = Vec::new();
    let mut u_channel = None;
    let mut channels = Vec::new();
    let mut skipped: Vec<String> = Vec::new();
    let mut block = String::new();
    let mut pos = 0;
    let mut line_no = 0;
    loop {
        if pos >= bytes.len() {
            return Err(err(
                line_no,
                "the header has no separator: an OpenCRG file is a text header, a line of `$` \
                 characters, then the data"
                    .into(),
            ));
        }
        let end = bytes[pos..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |i| pos + i);
        let raw = &bytes[pos..end];
        pos = (end + 1).min(bytes.len());
        line_no += 1;
        let raw = if line_no == 1 {
            raw.strip_prefix(b"\xef\xbb\xbf").unwrap_or(raw)
        } else {
            raw
        };
        let line = std::str::from_utf8(raw)
            .map_err(|_| err(line_no, "header line is not text".into()))?
            .trim();
        if line.len() >= 2 && line.bytes().all(|b| b == b'$') {
            let format = format.ok_or_else(|| {
                err(
                    line_no,
                    "missing data format: `$KD_DEFINITION` needs a line `#:KRBI`, `#:KDBI`, \
                     `#:LRFI` or `#:LDFI`"
                        .into(),
                )
            })?;
            return Ok(Header {
                format,
                keys,
                u_channel,
                channels,
                skipped,
                data_offset: pos,
                separator_line: line_no,
            });
        }
        if line == "$" {
            block.clear();
            continue;
        }
        if let Some(name) = line.strip_prefix('$') {
            block = name
                .split(|c: char| c.is_whitespace() || c == '!')
                .next()
                .unwrap_or("")
                .to_ascii_uppercase();
            if block == "ROAD_CRG_FILE" {
                return Err(err(
                    line_no,
                    "`$ROAD_CRG_FILE`: data held in another file is not read; give the file \
                     that holds the data"
                        .into(),
                ));
            }
            if !matches!(block.as_str(), "CT" | "ROAD_CRG" | "KD_DEFINITION") {
                skipped.push(format!("${block}"));
            }
            continue;
        }
        if line.starts_with('*') || line.is_empty() {
            continue;
        }
        match block.as_str() {
            "ROAD_CRG" => {
                if let Some(kv) = parse_key(line, line_no, source)? {
                    keys.push(kv);
                }
            }
            "KD_DEFINITION" => {
                if let Some(f) = line.strip_prefix("#:") {
                    format = Some(CrgFormat::parse(f).ok_or_else(|| {
                        err(
                            line_no,
                            format!(
                                "unknown data format `{}`: KRBI, KDBI, LRFI or LDFI",
                                f.trim()
                            ),
                        )
                    })?);
                } else if let Some(u) = line.strip_prefix("U:") {
                    u_channel = parse_u_channel(u, line_no, source)?;
                } else if let Some(d) = line.strip_prefix("D:") {
                    let c = parse_channel(d, line_no, source)?;
                    if let Channel::Other(name) = &c {
                        skipped.push(format!("channel `{name}`"));
                    }
                    channels.push((c, line_no));
                }
            }
            _ => {}
        }
    }
}

/// A `key = value` line: the numeric value of a key, `None` for a key busdyn does not read
/// whose value is not a number.
fn parse_key(line: &str, line_no: usize, source: &str) -> Result<Option<(String, f64, usize)>> {
    let line = line.split('!').next().unwrap_or("");
    let Some((k, v)) = line.split_once('=') else {
        return Ok(None);
    };
    let key = k.trim().to_ascii_lowercase();
    match parse_number(v) {
        Some(x) => Ok(Some((key, x, line_no))),
        None if key.starts_with("reference_line_") || key.starts_with("long_section_") => {
            Err(BusdynError::file(
                source,
                line_no,
                format!(
                    "`{key}` = `{}` is not a number; a length in m (or an angle in rad)",
                    v.trim()
                ),
            ))
        }
        None => Ok(None),
    }
}

/// A decimal number, also with a Fortran `D` exponent.
pub(super) fn parse_number(s: &str) -> Option<f64> {
    let s = s.trim().replace(['D', 'd'], "E");
    s.parse::<f64>().ok()
}

/// `U:reference line u,m,<start>,<increment>`: start and increment (the header's keys have
/// priority).
fn parse_u_channel(u: &str, line_no: usize, source: &str) -> Result<Option<(f64, f64, usize)>> {
    let parts: Vec<&str> = u.split(',').collect();
    if parts.len() < 4 {
        return Ok(None);
    }
    match (parse_number(parts[2]), parse_number(parts[3])) {
        (Some(a), Some(d)) => Ok(Some((a, d, line_no))),
        _ => Err(BusdynError::file(
            source,
            line_no,
            format!(
                "U channel `{}`: start and increment must be numbers (m)",
                u.trim()
            ),
        )),
    }
}

/// `D:<name>,<unit>`, recognised by name.
fn parse_channel(d: &str, line_no: usize, source: &str) -> Result<Channel> {
    let name = d.split(',').next().unwrap_or("");
    let name = name.split_whitespace().collect::<Vec<_>>().join(" ");
    let lower = name.to_ascii_lowercase();
    let bad = |what: &str| {
        BusdynError::file(
            source,
            line_no,
            format!(
                "channel `{}`: {what}; `long section <k>` or `long section at v = <v>`",
                d.trim()
            ),
        )
    };
    Ok(match lower.as_str() {
        "reference line phi" => Channel::Heading,
        "reference line slope" => Channel::Slope,
        "reference line banking" => Channel::Banking,
        "reference line curvature" => Channel::Curvature,
        _ => match lower.strip_prefix("long section") {
            Some(rest) => {
                let rest = rest.trim();
                if let Some(v) = rest.strip_prefix("at v") {
                    let v = v.trim_start().trim_start_matches('=');
                    Channel::Section(SectionPos::At(
                        parse_number(v).ok_or_else(|| bad("v is not a number"))?,
                    ))
                } else {
                    let k = rest
                        .parse::<usize>()
                        .ok()
                        .filter(|&k| k >= 1)
                        .ok_or_else(|| bad("the section number is not a whole number from 1"))?;
                    Channel::Section(SectionPos::Numbered(k))
                }
            }
            None => Channel::Other(name),
        },
    })
}
