//! The data of an OpenCRG file: one record per cross section, one value per channel, in binary
//! (big-endian float32/float64 in 80-byte blocks) or fixed-width text.

use super::header::{CrgFormat, Header};
use crate::error::{BusdynError, Result};

/// Characters of a text data line, and bytes of a binary block.
pub(super) const LINE_WIDTH: usize = 80;

/// The records read: `values` holds `n_records × n_channels` values, record by record.
#[derive(Debug, Clone)]
pub(super) struct Records {
    pub values: Vec<f64>,
    pub n_records: usize,
    /// Where the data end ("byte offset 1234", "line 57"), for messages.
    pub end: String,
}

/// Read the data after `h`'s separator; `expected` records (from the header's u range) keep
/// a binary file's trailing NaN padding from being mistaken for missing road.
pub(super) fn read_records(
    bytes: &[u8],
    h: &Header,
    expected: Option<usize>,
    source: &str,
) -> Result<Records> {
    let nch = h.channels.len();
    if h.format.is_binary() {
        binary(bytes, h.data_offset, h.format, nch, expected, source)
    } else {
        text(bytes, h, nch, source)
    }
}

fn binary(
    bytes: &[u8],
    offset: usize,
    format: CrgFormat,
    nch: usize,
    expected: Option<usize>,
    source: &str,
) -> Result<Records> {
    let w = format.width();
    let data = &bytes[offset..];
    if !data.len().is_multiple_of(w) {
        return Err(BusdynError::file(
            source,
            0,
            format!(
                "truncated data: the {} bytes after the header (from byte offset {offset}) are \
                 not a whole number of {w}-byte {} values; the file ends inside a value",
                data.len(),
                format.name()
            ),
        ));
    }
    let mut values: Vec<f64> = data
        .chunks_exact(w)
        .map(|c| match format {
            CrgFormat::Krbi => f64::from(f32::from_be_bytes([c[0], c[1], c[2], c[3]])),
            _ => f64::from_be_bytes(c.try_into().expect("8 bytes")),
        })
        .collect();
    let full = values.len() / nch;
    if values[full * nch..].iter().any(|v| !v.is_nan()) {
        return Err(BusdynError::file(
            source,
            0,
            format!(
                "truncated data: record {} (byte offset {}) holds {} of its {nch} values",
                full + 1,
                offset + full * nch * w,
                values.len() - full * nch
            ),
        ));
    }
    values.truncate(full * nch);
    // Whole NaN records at the end pad the last 80-byte block.
    let mut n = full;
    while n > expected.unwrap_or(0) && values[(n - 1) * nch..n * nch].iter().all(|v| v.is_nan()) {
        n -= 1;
    }
    values.truncate(n * nch);
    Ok(Records {
        values,
        n_records: n,
        end: format!("byte offset {}", bytes.len()),
    })
}

fn text(bytes: &[u8], h: &Header, nch: usize, source: &str) -> Result<Records> {
    let w = h.format.width();
    let per_line = LINE_WIDTH / w;
    let text = std::str::from_utf8(&bytes[h.data_offset..]).map_err(|e| {
        BusdynError::file(
            source,
            0,
            format!(
                "{} data is text, but byte offset {} is not",
                h.format.name(),
                h.data_offset + e.valid_up_to()
            ),
        )
    })?;
    let lines: Vec<&str> = text.lines().collect();
    let n_lines = lines.len()
        - lines
            .iter()
            .rev()
            .take_while(|l| l.trim().is_empty())
            .count();
    let per_record = nch.div_ceil(per_line);
    let mut values = Vec::with_capacity(n_lines.div_ceil(per_record) * nch);
    let mut li = 0;
    while li < n_lines {
        let record = li / per_record + 1;
        let mut left = nch;
        for _ in 0..per_record {
            let line_no = h.separator_line + li + 1;
            let Some(line) = lines.get(li).filter(|_| li < n_lines) else {
                return Err(BusdynError::file(
                    source,
                    line_no,
                    format!(
                        "truncated data: record {record} holds {} of its {nch} values",
                        nch - left
                    ),
                ));
            };
            let line = line.trim_end_matches('\r');
            let here = left.min(per_line);
            for k in 0..here {
                let field = line.get(k * w..((k + 1) * w).min(line.len())).unwrap_or("");
                values.push(text_value(field, line_no, k * w + 1, source, || {
                    format!(
                        "line holds {k} of the {here} values of record {record} ({w}-character fields)"
                    )
                })?);
            }
            left -= here;
            li += 1;
        }
    }
    Ok(Records {
        n_records: values.len() / nch.max(1),
        values,
        end: format!("line {}", h.separator_line + n_lines),
    })
}

/// One text field: a number, or `*` characters for NaN.
fn text_value(
    field: &str,
    line: usize,
    column: usize,
    source: &str,
    short: impl Fn() -> String,
) -> Result<f64> {
    let t = field.trim();
    if t.is_empty() {
        return Err(BusdynError::file(source, line, short()));
    }
    if t.bytes().all(|b| b == b'*') {
        return Ok(f64::NAN);
    }
    super::header::parse_number(t).ok_or_else(|| {
        BusdynError::file(
            source,
            line,
            format!("column {column}: `{t}` is not a number (or `*` characters for NaN)"),
        )
    })
}
