//! Reading one numeric column of a measured or simulated CSV record (what `busdyn metrics`
//! weights), with errors naming the file, the line and the column.

use std::io::Read;

use crate::error::{BusdynError, Result};
use crate::io::csv_table::read_table;

/// A column read from a CSV file, with the sample rate implied by a `t_s` column if present.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalColumn {
    /// The values, in file order.
    pub values: Vec<f64>,
    /// Sample rate from a uniform `t_s` (or `time_s`, `t`) column, Hz.
    pub fs_from_time_hz: Option<f64>,
}

/// Read column `name` from CSV text with a header line (`#` lines are comments).
pub fn read_column(text: &str, source: &str, name: &str) -> Result<SignalColumn> {
    read_column_from(text.as_bytes(), source, name)
}

/// As [`read_column`], streaming the rows from `reader` (only the column and the time axis are
/// kept).
pub fn read_column_from<R: Read>(reader: R, source: &str, name: &str) -> Result<SignalColumn> {
    let mut table = read_table(reader, source, "naming the columns")?;
    let names = table.names.clone();
    let col = names.iter().position(|n| n == name).ok_or_else(|| {
        BusdynError::file(
            source,
            table.header_line,
            format!(
                "no column `{}`; the columns are: {}",
                crate::error::short_value(name),
                names
                    .iter()
                    .take(64)
                    .map(|n| crate::error::short_value(n))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
    })?;
    let tcol = ["t_s", "time_s", "t"]
        .iter()
        .find_map(|t| names.iter().position(|n| n == t));
    let mut values = Vec::new();
    let mut times = Vec::new();
    while let Some(line) = table.next_row(source)? {
        let instead = "a shorter record (or split it)";
        let v = table.number(source, line, col)?;
        crate::limits::push(&mut values, v, "record column", instead)?;
        if let Some(t) = tcol {
            let t = table.number(source, line, t)?;
            crate::limits::push(&mut times, t, "record time axis", instead)?;
        }
    }
    let fs_from_time_hz = uniform_rate(&times);
    Ok(SignalColumn {
        values,
        fs_from_time_hz,
    })
}

/// Column `name` of the CSV file `path`, streamed (at most [`crate::io::MAX_INPUT_BYTES`], a
/// regular file or a pipe): only the column and the time axis are ever held, never the text.
pub fn read_column_file(path: &std::path::Path, name: &str) -> Result<SignalColumn> {
    let file = crate::io::files::open_limited(path, crate::io::MAX_INPUT_BYTES)?;
    let reader = std::io::BufReader::with_capacity(1 << 16, file);
    read_column_from(reader, &path.display().to_string(), name)
}

fn uniform_rate(t: &[f64]) -> Option<f64> {
    if t.len() < 2 {
        return None;
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let uniform = dt > 0.0
        && t.windows(2)
            .all(|w| ((w[1] - w[0]) - dt).abs() <= 1e-6 * dt);
    uniform.then(|| 1.0 / dt)
}
