//! CSV road profiles: `distance_m, elevation_m[, elevation_right_m]` with a header line.

use std::io::Read;

use crate::error::{BusdynError, Result};
use crate::io::csv_table::read_table;
use crate::road::Profile;

/// Header names accepted for each column (the first is what busdyn writes).
const DISTANCE: &[&str] = &["distance_m", "x_m", "distance"];
const LEFT: &[&str] = &["elevation_m", "elevation_left_m", "left_m", "elevation"];
const RIGHT: &[&str] = &["elevation_right_m", "right_m"];

/// Parse a CSV profile. One elevation column gives a single track; a second
/// (`elevation_right_m`) gives two tracks whose average drives the in-plane model.
/// Errors name `source` and the 1-based line.
pub fn profile_from_csv_str(text: &str, source: &str) -> Result<Profile> {
    profile_from_csv_reader(text.as_bytes(), source)
}

/// As [`profile_from_csv_str`], streaming the rows from `reader` straight into the columns.
pub fn profile_from_csv_reader<R: Read>(reader: R, source: &str) -> Result<Profile> {
    const EXPECTED: &str = "`distance_m,elevation_m[,elevation_right_m]`";
    let mut table = read_table(reader, source, EXPECTED)?;
    let names: Vec<String> = table.names.iter().map(|s| s.to_ascii_lowercase()).collect();
    let ok = |name: &str, allowed: &[&str]| allowed.contains(&name);
    let two_track = names.len() == 3;
    let valid = matches!(names.len(), 2 | 3)
        && ok(&names[0], DISTANCE)
        && ok(&names[1], LEFT)
        && (!two_track || ok(&names[2], RIGHT));
    if !valid {
        return Err(BusdynError::file(
            source,
            table.header_line,
            format!(
                "bad header: {} column(s) `{}`; expected `distance_m,elevation_m` or `distance_m,elevation_m,elevation_right_m`",
                names.len(),
                crate::io::echo(&names.join(","))
            ),
        ));
    }
    let ncol = names.len();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); ncol];
    // (row, line) wherever a row does not follow its predecessor's line (comments, blank
    // lines): few entries, yet every row's line can be told for an error found at the end.
    let mut jumps: Vec<(usize, usize)> = Vec::new();
    let mut last_line = 0;
    while let Some(line) = table.next_row(source)? {
        if line != last_line + 1 {
            jumps.push((cols[0].len(), line));
        }
        last_line = line;
        if table.cells() != ncol {
            return Err(BusdynError::file(
                source,
                line,
                format!("{} cells, expected {ncol} as in the header", table.cells()),
            ));
        }
        if cols[0].len() >= crate::road::MAX_POINTS {
            return Err(BusdynError::file(
                source,
                line,
                format!(
                    "more than {} rows; a profile holds at most that many points",
                    crate::road::MAX_POINTS
                ),
            ));
        }
        for (j, col) in cols.iter_mut().enumerate() {
            let v = table.number(source, line, j)?;
            if let Some(&prev) = col.last().filter(|_| j == 0)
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
            crate::limits::push(col, v, "profile columns", "a shorter or coarser profile")?;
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
    if let Some(g) = crate::road::SpacingGap::find(&cols[0]) {
        let (row, line) = jumps[jumps.partition_point(|&(r, _)| r <= g.index) - 1];
        return Err(BusdynError::file(
            source,
            line + (g.index - row),
            g.message(),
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
