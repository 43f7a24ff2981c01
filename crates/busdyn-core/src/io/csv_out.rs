//! CSV output: named columns of numbers (time histories, PSDs), sweep tables of numbers and
//! text, each after `# ...` lines that say where the numbers came from (busdyn's readers,
//! pandas' `comment="#"` and numpy's `loadtxt` skip them). Rows are streamed into the writer,
//! so a long record is never held twice in memory.

use std::io::Write;

use super::table::ColumnData;
use crate::error::{BusdynError, Result};

fn csv_err(e: csv::Error) -> BusdynError {
    match e.into_kind() {
        csv::ErrorKind::Io(e) => BusdynError::Io {
            action: "write".into(),
            file: "CSV output".into(),
            message: e.to_string(),
            kind: e.kind(),
        },
        other => BusdynError::Numerical {
            what: "CSV output".into(),
            message: format!("{other:?}"),
        },
    }
}

/// `# text` lines, one per line of `text`.
pub fn write_comment(w: &mut dyn Write, text: &str) -> Result<()> {
    for line in text.lines() {
        writeln!(w, "# {line}")
            .map_err(|e| crate::io::io_error("write", "CSV output".as_ref(), &e))?;
    }
    Ok(())
}

/// Named numeric columns of equal length as CSV (numbers in shortest round-trip scientific
/// form, `1.234e-5`), after the comment.
pub fn write_columns(
    w: &mut dyn Write,
    comment: &str,
    names: &[&str],
    columns: &[&[f64]],
) -> Result<()> {
    write_comment(w, comment)?;
    let n = columns.first().map_or(0, |c| c.len());
    if names.len() != columns.len() || columns.iter().any(|c| c.len() != n) {
        return Err(BusdynError::invalid(
            "CSV columns",
            format!(
                "{} names, lengths {:?}",
                names.len(),
                columns.iter().map(|c| c.len()).collect::<Vec<_>>()
            ),
            "one name per column and columns of equal length",
        ));
    }
    let mut out = csv::Writer::from_writer(w);
    out.write_record(names).map_err(csv_err)?;
    let mut row: Vec<String> = Vec::with_capacity(columns.len());
    for i in 0..n {
        row.clear();
        row.extend(columns.iter().map(|c| format!("{:e}", c[i])));
        out.write_record(&row).map_err(csv_err)?;
    }
    out.flush()
        .map_err(|e| crate::io::io_error("write", "CSV output".as_ref(), &e))
}

/// A table of numeric and text columns (a sweep's rows) as CSV, after the comment.
pub fn write_table(
    w: &mut dyn Write,
    comment: &str,
    columns: &[(String, ColumnData)],
) -> Result<()> {
    write_comment(w, comment)?;
    let mut out = csv::Writer::from_writer(&mut *w);
    out.write_record(columns.iter().map(|(n, _)| n.as_str()))
        .map_err(csv_err)?;
    out.flush()
        .map_err(|e| crate::io::io_error("write", "CSV output".as_ref(), &e))?;
    drop(out);
    write_table_rows(w, columns)
}

/// The rows of a table of numeric and text columns as CSV, without comment or header: the
/// next chunk of a table begun by [`write_table`] with the same columns.
pub fn write_table_rows(w: &mut dyn Write, columns: &[(String, ColumnData)]) -> Result<()> {
    let len = |c: &ColumnData| match c {
        ColumnData::Number(v) => v.len(),
        ColumnData::Text(v) => v.len(),
    };
    let n = columns.first().map_or(0, |(_, c)| len(c));
    let mut out = csv::Writer::from_writer(w);
    let mut row: Vec<String> = Vec::with_capacity(columns.len());
    for i in 0..n {
        row.clear();
        row.extend(columns.iter().map(|(_, c)| match c {
            ColumnData::Number(v) => format!("{:e}", v[i]),
            ColumnData::Text(v) => v[i].clone(),
        }));
        out.write_record(&row).map_err(csv_err)?;
    }
    out.flush()
        .map_err(|e| crate::io::io_error("write", "CSV output".as_ref(), &e))
}
