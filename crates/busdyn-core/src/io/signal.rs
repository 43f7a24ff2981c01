//! Reading one numeric column of a measured or simulated CSV record (what `busdyn metrics`
//! weights), with errors naming the file, the line and the column.

use std::io::Read;

use crate::error::{BusdynError, Result};
use crate::io::csv_table::read_table;

/// Relative departure of one interval of a time column from the median step above which the
/// record counts as not uniformly sampled, and the tolerance within which a given rate agrees
/// with the column's.
pub const TIME_STEP_TOLERANCE: f64 = 1e-6;

/// The time column of a record (`t_s`, `time_s` or `t`, in seconds).
#[derive(Debug, Clone, PartialEq)]
pub struct TimeColumn {
    /// Its header.
    pub name: String,
    /// Mean step (t_last − t_first)/(n − 1), s (0 for fewer than two rows).
    pub step_s: f64,
    /// Median interval, s (the step of the uniform grid a column with one bad row has).
    pub median_step_s: f64,
    /// The first interval that departs from the median step by more than
    /// [`TIME_STEP_TOLERANCE`] of it: its file line (the row that ends it) and length, s;
    /// `None` when the column is uniform.
    pub irregular: Option<(usize, f64)>,
}

/// A column read from a CSV file, with the sample rate implied by a `t_s` column if present.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalColumn {
    /// The values, in file order.
    pub values: Vec<f64>,
    /// Sample rate from a uniform `t_s` (or `time_s`, `t`) column, Hz.
    pub fs_from_time_hz: Option<f64>,
    /// The time column, if the file has one.
    pub time: Option<TimeColumn>,
}

impl SignalColumn {
    /// The sample rate of this record, Hz: the one rule for every record busdyn reads (`metrics`
    /// and `validate` alike). The rate is `given_hz` (`--fs`, `fs=`) or the one a time column
    /// implies; a time column must be uniform and increasing, and when both are present they
    /// must agree (to [`TIME_STEP_TOLERANCE`]); the rate must be at least `min_hz` (what the
    /// computation needs, e.g. 250 Hz for Wk). `source` and `column` name the record in errors.
    pub fn sample_rate(
        &self,
        given_hz: Option<f64>,
        min_hz: f64,
        source: &str,
        column: &str,
    ) -> Result<f64> {
        let column = crate::error::short_value(column);
        if let Some(g) = given_hz {
            let what = format!("record {source}");
            check_record_rate(&what, g, 0.0, "")?;
            crate::limits::check_sample_rate(&what, g)?;
        }
        let from_time = match &self.time {
            None => None,
            Some(t) => Some(time_rate(t, source)?),
        };
        let fs = match (given_hz, from_time) {
            (Some(g), Some((r, t))) => {
                if (g - r).abs() > TIME_STEP_TOLERANCE * r {
                    return Err(BusdynError::file(
                        source,
                        0,
                        format!(
                            "the given sample rate {} Hz (--fs, fs=) disagrees with the `{}` \
                             column, uniform at {r} Hz (step {} s): give the rate only when the \
                             file has no time column, or correct the column",
                            crate::error::short_value(&g.to_string()),
                            t.name,
                            t.step_s
                        ),
                    ));
                }
                r
            }
            (Some(g), None) => g,
            (None, Some((r, _))) => r,
            (None, None) => {
                return Err(BusdynError::file(
                    source,
                    0,
                    format!(
                        "no sample rate for column `{column}`: the file has no t_s column to \
                         infer it from; give the rate in Hz (--fs, fs=)"
                    ),
                ));
            }
        };
        let what = format!("record {source} (column `{column}`)");
        let hint = match (&self.time, given_hz) {
            (Some(t), None) if t.step_s >= 1.0 => format!(
                " (its `{}` column steps by {} s: if it holds milliseconds, convert it to \
                 seconds; a time column is read in seconds)",
                t.name, t.step_s
            ),
            _ => String::new(),
        };
        check_record_rate(&what, fs, min_hz, &hint)?;
        Ok(fs)
    }
}

/// The rate of a time column and the column, or the error for a column that is not uniform or
/// not increasing.
fn time_rate<'a>(t: &'a TimeColumn, source: &str) -> Result<(f64, &'a TimeColumn)> {
    // Times are finite (the reader refuses anything else), so plain comparisons do.
    if t.step_s <= 0.0 {
        return Err(BusdynError::file(
            source,
            0,
            format!(
                "the `{}` column does not increase (mean step {} s): a time column holds the \
                 sample times in seconds, increasing",
                t.name, t.step_s
            ),
        ));
    }
    if let Some((line, step)) = t.irregular {
        return Err(BusdynError::file(
            source,
            line,
            format!(
                "the `{}` column is not uniform: the step ending here is {step:.4e} s against \
                 the median step {:.4e} s; busdyn needs uniformly sampled records (resample the record \
                 onto a uniform time grid)",
                t.name, t.median_step_s
            ),
        ));
    }
    Ok((1.0 / t.step_s, t))
}

/// Refuse a record's sample rate `fs_hz` below `min_hz`, what the computation needs; `what`
/// names the record and `hint` (may be empty) follows the reason.
pub fn check_record_rate(what: &str, fs_hz: f64, min_hz: f64, hint: &str) -> Result<()> {
    if !(fs_hz.is_finite() && fs_hz > 0.0) {
        return Err(BusdynError::invalid(
            format!("sample rate fs of {what} (Hz)"),
            fs_hz,
            "a positive rate",
        ));
    }
    if fs_hz < min_hz {
        return Err(BusdynError::signal(
            what,
            format!(
                "sample rate {fs_hz} Hz is too low{hint}: at least {min_hz} Hz is needed (the \
                 ISO 2631-1 weightings need 2.5 × their band-limiting frequency, 250 Hz for Wk; \
                 a record sampled below it cannot be weighted, and upsampling does not add what \
                 it did not record)"
            ),
        ));
    }
    Ok(())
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
    let mut lines = Vec::new();
    while let Some(line) = table.next_row(source)? {
        let instead = "a shorter record (or split it)";
        let v = table.number(source, line, col)?;
        crate::limits::push(&mut values, v, "record column", instead)?;
        if let Some(t) = tcol {
            let t = table.number(source, line, t)?;
            crate::limits::push(&mut times, t, "record time axis", instead)?;
            lines.push(line);
        }
    }
    let time = tcol.map(|t| time_column(&names[t], &times, &lines));
    let fs_from_time_hz = time
        .as_ref()
        .filter(|t| t.irregular.is_none() && t.step_s > 0.0)
        .map(|t| 1.0 / t.step_s);
    Ok(SignalColumn {
        values,
        fs_from_time_hz,
        time,
    })
}

/// Column `name` of the CSV file `path`, streamed (at most [`crate::io::MAX_INPUT_BYTES`], a
/// regular file or a pipe): only the column and the time axis are ever held, never the text.
pub fn read_column_file(path: &std::path::Path, name: &str) -> Result<SignalColumn> {
    let file = crate::io::files::open_limited(path, crate::io::MAX_INPUT_BYTES)?;
    let reader = std::io::BufReader::with_capacity(1 << 16, file);
    read_column_from(reader, &path.display().to_string(), name)
}

/// The mean step of times `t` (read at file lines `lines`) and their first irregular interval:
/// one that departs from the median interval (the step of a column with a missing or a
/// repeated row) by more than [`TIME_STEP_TOLERANCE`] of it.
fn time_column(name: &str, t: &[f64], lines: &[usize]) -> TimeColumn {
    let mut column = TimeColumn {
        name: name.to_string(),
        step_s: 0.0,
        median_step_s: 0.0,
        irregular: None,
    };
    if t.len() < 2 {
        return column;
    }
    column.step_s = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let mid = steps.len() / 2;
    let median = *steps.select_nth_unstable_by(mid, f64::total_cmp).1;
    column.median_step_s = median;
    column.irregular = t
        .windows(2)
        .position(|w| ((w[1] - w[0]) - median).abs() > TIME_STEP_TOLERANCE * median.abs())
        .map(|i| (lines[i + 1], t[i + 1] - t[i]));
    column
}
