//! Reading one numeric column of a measured or simulated CSV record (what `busdyn metrics`
//! weights), with errors naming the file, the line and the column.

use crate::error::{BusdynError, Result};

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
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut records = rdr.records();
    let header = loop {
        match records.next() {
            None => {
                return Err(BusdynError::file(
                    source,
                    0,
                    "the file is empty; expected a header line naming the columns",
                ));
            }
            Some(Err(e)) => {
                return Err(BusdynError::file(
                    source,
                    e.position().map_or(0, |p| p.line() as usize),
                    format!("unreadable CSV: {e}"),
                ));
            }
            Some(Ok(r)) if r.iter().all(|c| c.is_empty()) => continue,
            Some(Ok(r)) => break r,
        }
    };
    let hline = header.position().map_or(1, |p| p.line() as usize);
    let names: Vec<String> = header.iter().map(str::to_string).collect();
    if names.iter().all(|n| n.parse::<f64>().is_ok()) {
        return Err(BusdynError::file(
            source,
            hline,
            "missing header: the first line holds numbers; it must name the columns",
        ));
    }
    let col = names.iter().position(|n| n == name).ok_or_else(|| {
        BusdynError::file(
            source,
            hline,
            format!("no column `{name}`; the columns are: {}", names.join(", ")),
        )
    })?;
    let tcol = ["t_s", "time_s", "t"]
        .iter()
        .find_map(|t| names.iter().position(|n| n == t));
    let mut values = Vec::new();
    let mut times = Vec::new();
    for rec in records {
        let rec = rec.map_err(|e| {
            BusdynError::file(
                source,
                e.position().map_or(0, |p| p.line() as usize),
                format!("unreadable CSV: {e}"),
            )
        })?;
        let line = rec.position().map_or(0, |p| p.line() as usize);
        if rec.iter().all(|c| c.is_empty()) {
            continue;
        }
        let cell = |j: usize| -> Result<f64> {
            let c = rec.get(j).ok_or_else(|| {
                BusdynError::file(
                    source,
                    line,
                    format!(
                        "{} cells, but column `{}` is number {}",
                        rec.len(),
                        names[j],
                        j + 1
                    ),
                )
            })?;
            let v: f64 = c.parse().map_err(|_| {
                BusdynError::file(
                    source,
                    line,
                    format!("column `{}`: `{c}` is not a number", names[j]),
                )
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(BusdynError::file(
                    source,
                    line,
                    format!("column `{}`: {c} is not a finite number", names[j]),
                ))
            }
        };
        values.push(cell(col)?);
        if let Some(t) = tcol {
            times.push(cell(t)?);
        }
    }
    let fs_from_time_hz = uniform_rate(&times);
    Ok(SignalColumn {
        values,
        fs_from_time_hz,
    })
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
