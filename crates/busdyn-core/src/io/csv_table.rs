//! The CSV reading shared by road profiles and signal records: a header line, `#` comments,
//! blank lines skipped, and finite numbers, with every error naming the file and the line.
//! Rows are parsed one at a time into one reused record, so a file is never held twice in
//! memory (the caller streams each row into its columns).

use std::io::Read;

use csv::StringRecord;

use crate::error::{BusdynError, Result};

/// A CSV source positioned after its header; [`CsvTable::next_row`] yields the data rows.
pub(crate) struct CsvTable<R: Read> {
    /// Column names as written.
    pub names: Vec<String>,
    /// 1-based line of the header.
    pub header_line: usize,
    rdr: csv::Reader<NonBlank<R>>,
    rec: StringRecord,
    line: usize,
    rows: usize,
}

/// Read the header of a CSV source; `expected` describes the header for error messages.
pub(crate) fn read_table<R: Read>(reader: R, source: &str, expected: &str) -> Result<CsvTable<R>> {
    let rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .flexible(true)
        .from_reader(NonBlank {
            inner: reader,
            seen_text: false,
            line_bytes: 0,
        });
    let mut t = CsvTable {
        names: Vec::new(),
        header_line: 0,
        rdr,
        rec: StringRecord::new(),
        line: 0,
        rows: 0,
    };
    if t.advance(source)? {
        t.names = t.rec.iter().map(str::to_string).collect();
        t.header_line = t.line;
    } else if !t.rdr.get_ref().seen_text {
        return Err(BusdynError::file(
            source,
            0,
            format!("the file is empty; expected a header {expected} and data rows"),
        ));
    } else {
        return Err(BusdynError::file(
            source,
            0,
            format!("no header line; expected {expected}"),
        ));
    }
    if t.names.iter().all(|n| n.parse::<f64>().is_ok()) {
        return Err(BusdynError::file(
            source,
            t.header_line,
            format!(
                "missing header: found numbers `{}`; the first line must name the columns, {expected}",
                crate::io::echo(&t.names.join(","))
            ),
        ));
    }
    Ok(t)
}

impl<R: Read> CsvTable<R> {
    /// Moves to the next non-blank row; false at the end.
    fn advance(&mut self, source: &str) -> Result<bool> {
        loop {
            self.rows += 1;
            if self.rows.is_multiple_of(crate::cancel::CHECK_EVERY) {
                crate::cancel::check(&format!("reading {source}"))?;
            }
            let more = self.rdr.read_record(&mut self.rec).map_err(|e| {
                BusdynError::file(
                    source,
                    e.position().map_or(0, |p| p.line() as usize),
                    format!("unreadable CSV: {e}"),
                )
            })?;
            if !more {
                return Ok(false);
            }
            if self.rec.iter().all(|c| c.is_empty()) {
                continue;
            }
            self.line = self.rec.position().map_or(0, |p| p.line() as usize);
            return Ok(true);
        }
    }

    /// The next data row's 1-based line, or `None` at the end; read its cells with
    /// [`CsvTable::cells`] and [`CsvTable::number`].
    pub fn next_row(&mut self, source: &str) -> Result<Option<usize>> {
        Ok(self.advance(source)?.then_some(self.line))
    }

    /// Number of cells in the current row.
    pub fn cells(&self) -> usize {
        self.rec.len()
    }

    /// Cell `j` of the current row (at `line`) as a finite number.
    pub fn number(&self, source: &str, line: usize, j: usize) -> Result<f64> {
        let name = &self.names[j];
        let cell = self.rec.get(j).ok_or_else(|| {
            BusdynError::file(
                source,
                line,
                format!(
                    "{} cells, but column `{name}` is number {}",
                    self.rec.len(),
                    j + 1
                ),
            )
        })?;
        let v: f64 = cell.parse().map_err(|_| {
            BusdynError::file(
                source,
                line,
                format!(
                    "column `{}`: `{}` is not a number",
                    crate::error::short_value(name),
                    crate::error::short_value(cell)
                ),
            )
        })?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(BusdynError::file(
                source,
                line,
                format!(
                    "column `{}`: {} is not a finite number",
                    crate::error::short_value(name),
                    crate::error::short_value(cell)
                ),
            ))
        }
    }
}

/// Passes bytes through and notes whether any was not whitespace (to tell an empty file from
/// one holding only comments); fails on a line longer than [`crate::io::MAX_LINE_BYTES`] as it
/// comes through, before the CSV reader's record grows past it.
struct NonBlank<R> {
    inner: R,
    seen_text: bool,
    /// Bytes since the last line break.
    line_bytes: usize,
}

impl<R: Read> Read for NonBlank<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        let got = &buf[..n];
        if !self.seen_text {
            self.seen_text = got.iter().any(|b| !b.is_ascii_whitespace());
        }
        self.line_bytes = match got.iter().rposition(|&b| b == b'\n') {
            Some(i) => n - i - 1,
            None => self.line_bytes + n,
        };
        let cap = crate::io::MAX_LINE_BYTES;
        if self.line_bytes > cap {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("a line longer than {cap} bytes"),
            ));
        }
        Ok(n)
    }
}
