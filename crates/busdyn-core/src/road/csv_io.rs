//! CSV road profiles: `distance_m, elevation_m[, elevation_right_m]` with a header line.

use super::Profile;
use crate::error::{BusdynError, Result};

/// Header names accepted for each column (the first is what busdyn writes).
const DISTANCE: &[&str] = &["distance_m", "x_m", "distance"];
const LEFT: &[&str] = &["elevation_m", "elevation_left_m", "left_m", "elevation"];
const RIGHT: &[&str] = &["elevation_right_m", "right_m"];

/// Parse a CSV profile. One elevation column gives a single track; a second
/// (`elevation_right_m`) gives two tracks whose average drives the in-plane model.
/// Errors name `source` and the 1-based line.
pub fn profile_from_csv_str(text: &str, source: &str) -> Result<Profile> {
    if text.trim().is_empty() {
        return Err(BusdynError::file(
            source,
            0,
            "the file is empty; expected a header `distance_m,elevation_m[,elevation_right_m]` and at least two rows",
        ));
    }
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut records = rdr.records();
    let (header, header_line) = loop {
        match records.next() {
            None => {
                return Err(BusdynError::file(
                    source,
                    0,
                    "no header line; expected `distance_m,elevation_m[,elevation_right_m]`",
                ));
            }
            Some(Err(e)) => return Err(csv_error(source, &e)),
            Some(Ok(r)) if r.iter().all(|c| c.is_empty()) => continue,
            Some(Ok(r)) => {
                let line = r.position().map_or(1, |p| p.line() as usize);
                break (r, line);
            }
        }
    };
    let names: Vec<String> = header.iter().map(|s| s.to_ascii_lowercase()).collect();
    if names.iter().any(|n| n.parse::<f64>().is_ok()) {
        return Err(BusdynError::file(
            source,
            header_line,
            format!(
                "missing header: found numbers `{}`; the first line must name the columns `distance_m,elevation_m[,elevation_right_m]`",
                header.iter().collect::<Vec<_>>().join(",")
            ),
        ));
    }
    let two_track = match names.len() {
        2 => false,
        3 => true,
        n => {
            return Err(BusdynError::file(
                source,
                header_line,
                format!(
                    "bad header: {n} columns `{}`; expected `distance_m,elevation_m` or `distance_m,elevation_m,elevation_right_m`",
                    names.join(",")
                ),
            ));
        }
    };
    let ok = |name: &str, allowed: &[&str]| allowed.contains(&name);
    if !ok(&names[0], DISTANCE) || !ok(&names[1], LEFT) || (two_track && !ok(&names[2], RIGHT)) {
        return Err(BusdynError::file(
            source,
            header_line,
            format!(
                "bad header `{}`; expected `distance_m,elevation_m` or `distance_m,elevation_m,elevation_right_m`",
                names.join(",")
            ),
        ));
    }
    let ncol = names.len();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); ncol];
    for rec in records {
        let rec = rec.map_err(|e| csv_error(source, &e))?;
        let line = rec.position().map_or(0, |p| p.line() as usize);
        if rec.iter().all(|c| c.is_empty()) {
            continue;
        }
        if rec.len() != ncol {
            return Err(BusdynError::file(
                source,
                line,
                format!("{} cells, expected {ncol} as in the header", rec.len()),
            ));
        }
        for (j, cell) in rec.iter().enumerate() {
            let v: f64 = cell.parse().map_err(|_| {
                BusdynError::file(
                    source,
                    line,
                    format!("column `{}`: `{cell}` is not a number", names[j]),
                )
            })?;
            if !v.is_finite() {
                return Err(BusdynError::file(
                    source,
                    line,
                    format!("column `{}`: {cell} is not a finite number", names[j]),
                ));
            }
            if let Some(&prev) = cols[0].last().filter(|_| j == 0)
                && v <= prev
            {
                return Err(BusdynError::file(
                    source,
                    line,
                    format!(
                        "distance {v} m does not increase (previous row {prev} m); distances must be strictly increasing"
                    ),
                ));
            }
            cols[j].push(v);
        }
    }
    if cols[0].len() < 2 {
        return Err(BusdynError::file(
            source,
            0,
            format!(
                "{} data row(s); a profile needs at least two points",
                cols[0].len()
            ),
        ));
    }
    let mut it = cols.into_iter();
    let (x, l) = (it.next().expect("col"), it.next().expect("col"));
    match it.next() {
        Some(r) => Profile::two_track(x, l, r, source),
        None => Profile::new(x, l, source),
    }
}

/// Write a profile as CSV (`distance_m,elevation_m[,elevation_right_m]`), elevations to 1e-12 m.
pub fn profile_to_csv_string(p: &Profile, comment: &str) -> String {
    let mut s = String::new();
    for line in comment.lines() {
        s.push_str("# ");
        s.push_str(line);
        s.push('\n');
    }
    match &p.tracks_m {
        Some((l, r)) => {
            s.push_str("distance_m,elevation_m,elevation_right_m\n");
            for i in 0..p.distance_m.len() {
                s.push_str(&format!("{},{:.12},{:.12}\n", p.distance_m[i], l[i], r[i]));
            }
        }
        None => {
            s.push_str("distance_m,elevation_m\n");
            for i in 0..p.distance_m.len() {
                s.push_str(&format!("{},{:.12}\n", p.distance_m[i], p.elevation_m[i]));
            }
        }
    }
    s
}

fn csv_error(source: &str, e: &csv::Error) -> BusdynError {
    let line = e.position().map_or(0, |p| p.line() as usize);
    BusdynError::file(source, line, format!("unreadable CSV: {e}"))
}
