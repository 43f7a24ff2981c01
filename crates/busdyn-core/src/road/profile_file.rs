//! Reading a road profile from a file or text in whichever format it holds: the format is
//! chosen by content (an `ERDFILEV` first line means ERD, a `$` opening an IPLOS header means
//! OpenCRG, anything else is read as CSV); the
//! `.erd` extension only sharpens the message when the content is not ERD.

use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::erd::{profile_from_erd_str, read_erd};
use super::profile_csv::{profile_from_csv_reader, profile_from_csv_str};
use crate::error::{BusdynError, Result};
use crate::road::Profile;

/// Largest road-profile file read, bytes (4 GiB: 10^8 points of three columns in CSV).
pub const MAX_PROFILE_FILE_BYTES: u64 = 4 << 30;

/// The formats a road profile is read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ProfileFormat {
    /// `distance_m,elevation_m[,elevation_right_m]` with a header line.
    Csv,
    /// UMTRI ERD text.
    Erd,
    /// OpenCRG surface (any of its four data formats; written as KRBI).
    Crg,
}

/// The format of profile text whose beginning is `head` (a UTF-8 BOM and leading whitespace
/// are skipped), or an error for binary content. `ext_erd`: the file name ends in `.erd`.
fn detect(head: &[u8], source: &str, ext_erd: bool) -> Result<ProfileFormat> {
    let head = head.strip_prefix(b"\xef\xbb\xbf").unwrap_or(head);
    let start = head
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(head.len());
    let head = &head[start..];
    if super::crg::is_crg(head) {
        return Ok(ProfileFormat::Crg);
    }
    if head.starts_with(b"ERDFILEV") {
        return Ok(ProfileFormat::Erd);
    }
    if head.contains(&0) {
        return Err(BusdynError::file(
            source,
            0,
            "binary content; road profiles are read from CSV text \
             (`distance_m,elevation_m[,elevation_right_m]`) or text ERD",
        ));
    }
    if ext_erd {
        let first = String::from_utf8_lossy(head.split(|&b| b == b'\n').next().unwrap_or(&[]));
        return Err(BusdynError::file(
            source,
            1,
            format!(
                "named .erd but not an ERD file: first line `{}`; expected `ERDFILEV2.00`",
                crate::io::echo(first.trim_end())
            ),
        ));
    }
    Ok(ProfileFormat::Csv)
}

fn is_erd_name(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("erd"))
}

impl Profile {
    /// Read a profile from a file, CSV, text ERD or OpenCRG chosen by content: a regular file or a pipe
    /// (`--road <(zcat road.csv.gz)`), never a device or folder, at most
    /// [`MAX_PROFILE_FILE_BYTES`] (a longer stream is an error, not a cut profile), streamed row
    /// by row into the columns. Errors name the file and, for content, the line.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let source = path.display().to_string();
        let file = crate::io::files::open_limited(path, MAX_PROFILE_FILE_BYTES)?;
        let mut reader = BufReader::with_capacity(1 << 16, file);
        let head = reader
            .fill_buf()
            .map_err(|e| crate::io::io_error("read", path, &e))?;
        let p = match detect(head, &source, is_erd_name(path))? {
            ProfileFormat::Erd => read_erd(reader, &source)?.to_profile(&source)?,
            ProfileFormat::Csv => profile_from_csv_reader(reader, &source)?,
            ProfileFormat::Crg => super::crg::read_crg(reader, &source, None)?,
        };
        Ok(p.with_unit_check())
    }

    /// The profile with [`Profile::suspect_units`] judged from its IRI: what every reader of
    /// measured data does.
    fn with_unit_check(mut self) -> Self {
        self.suspect_units = crate::road::suspect_units(&self);
        self
    }

    /// Parse profile text (CSV, text ERD or OpenCRG, chosen by content); `source` names it in errors.
    pub fn from_text(text: &str, source: &str) -> Result<Self> {
        let p = match detect(text.as_bytes(), source, false)? {
            ProfileFormat::Erd => profile_from_erd_str(text, source)?,
            ProfileFormat::Csv => profile_from_csv_str(text, source)?,
            ProfileFormat::Crg => {
                super::crg::profile_from_crg_bytes(text.as_bytes(), source, None)?
            }
        };
        Ok(p.with_unit_check())
    }

    /// The format `Profile::from_text` would read `text` as.
    pub fn detect_format(text: &str) -> Result<ProfileFormat> {
        detect(text.as_bytes(), "text", false)
    }
}

impl ProfileFormat {
    /// `CSV` or `ERD`, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Self::Csv => "CSV",
            Self::Erd => "ERD",
            Self::Crg => "OpenCRG KRBI",
        }
    }

    /// The format a profile is written in to `path`: ERD for a name ending in `.erd`, OpenCRG
    /// for `.crg` (any case), CSV for anything else.
    pub fn for_output(path: &Path) -> Self {
        if is_erd_name(path) {
            Self::Erd
        } else if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("crg"))
        {
            Self::Crg
        } else {
            Self::Csv
        }
    }

    /// The profile as text of this format; `comment` becomes the CSV's `#` lines or the ERD's
    /// `TITLE` (ERD needs a uniformly spaced profile).
    pub fn to_text(self, p: &Profile, comment: &str) -> Result<String> {
        match self {
            Self::Csv => Ok(super::profile_csv::profile_to_csv_string(p, comment)),
            Self::Erd => super::erd::profile_to_erd_string(p, comment),
            Self::Crg => Err(BusdynError::invalid(
                "text output format",
                "OpenCRG",
                "CSV or ERD (OpenCRG KRBI is binary: write it to a .crg file)",
            )),
        }
    }
}

/// Write `p` to `path` as ERD, OpenCRG or CSV by the file name ([`ProfileFormat::for_output`]), safely
/// ([`crate::io::write_bytes`]); returns the format written.
pub fn write_profile(path: &Path, p: &Profile, comment: &str) -> Result<ProfileFormat> {
    let format = ProfileFormat::for_output(path);
    if format == ProfileFormat::Crg {
        super::crg::write_crg(path, p, comment, None)?;
        return Ok(format);
    }
    let text = format.to_text(p, comment)?;
    crate::io::write_bytes(path, text.as_bytes())?;
    Ok(format)
}

/// Read all of `reader` as a profile (CSV or ERD by content); for streams that are not files.
pub fn profile_from_reader<R: Read>(reader: R, source: &str) -> Result<Profile> {
    let mut reader = BufReader::with_capacity(1 << 16, reader.take(MAX_PROFILE_FILE_BYTES));
    let head = reader
        .fill_buf()
        .map_err(|e| crate::io::io_error("read", source.as_ref(), &e))?;
    match detect(head, source, false)? {
        ProfileFormat::Erd => read_erd(reader, source)?.to_profile(source),
        ProfileFormat::Csv => profile_from_csv_reader(reader, source),
        ProfileFormat::Crg => super::crg::read_crg(reader, source, None),
    }
}
