//! The CSV reading shared by road profiles and signal records: a header line, `#` comments,
//! blank lines skipped, and finite numbers, with every error naming the file and the line.

use csv::StringRecord;

use crate::error::{BusdynError, Result};

/// A CSV text split into its header and data rows.
pub(crate) struct CsvTable {
    /// Column names as written.
    pub names: Vec<String>,
    /// 1-based line of the header.
    pub header_line: usize,
    /// Data rows with their 1-based lines (blank rows dropped).
    pub rows: Vec<(usize, StringRecord)>,
}

/// Split `text` into header and rows; `expected` describes the header for error messages.
pub(crate) fn read_table(text: &str, source: &str, expected: &str) -> Result<CsvTable> {
    if text.trim().is_empty() {
        return Err(BusdynError::file(
            source,
            0,
            format!("the file is empty; expected a header {expected} and data rows"),
        ));
    }
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut header: Option<(Vec<String>, usize)> = None;
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| {
            BusdynError::file(
                source,
                e.position().map_or(0, |p| p.line() as usize),
                format!("unreadable CSV: {e}"),
            )
        })?;
        if rec.iter().all(|c| c.is_empty()) {
            continue;
        }
        let line = rec.position().map_or(0, |p| p.line() as usize);
        match header {
            None => header = Some((rec.iter().map(str::to_string).collect(), line)),
            Some(_) => rows.push((line, rec)),
        }
    }
    let (names, header_line) = header.ok_or_else(|| {
        BusdynError::file(source, 0, format!("no header line; expected {expected}"))
    })?;
    if names.iter().all(|n| n.parse::<f64>().is_ok()) {
        return Err(BusdynError::file(
            source,
            header_line,
            format!(
                "missing header: found numbers `{}`; the first line must name the columns, {expected}",
                names.join(",")
            ),
        ));
    }
    Ok(CsvTable {
        names,
        header_line,
        rows,
    })
}

impl CsvTable {
    /// Cell `j` of a row as a finite number.
    pub fn number(&self, source: &str, line: usize, rec: &StringRecord, j: usize) -> Result<f64> {
        let name = &self.names[j];
        let cell = rec.get(j).ok_or_else(|| {
            BusdynError::file(
                source,
                line,
                format!(
                    "{} cells, but column `{name}` is number {}",
                    rec.len(),
                    j + 1
                ),
            )
        })?;
        let v: f64 = cell.parse().map_err(|_| {
            BusdynError::file(
                source,
                line,
                format!("column `{name}`: `{cell}` is not a number"),
            )
        })?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(BusdynError::file(
                source,
                line,
                format!("column `{name}`: {cell} is not a finite number"),
            ))
        }
    }
}
