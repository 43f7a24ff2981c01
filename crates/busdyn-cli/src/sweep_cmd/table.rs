//! The row table every route of `busdyn sweep` prints, and how large a grid is printed whole.

use busdyn_core::Result;
use busdyn_core::sweep::{ColumnData, ROWS_SHOWN};

use crate::out::Out;

/// Most points per axis of a grid printed whole; the sweep keeps only its first
/// [`ROWS_SHOWN`] rows (and the lines through nominal), so a printed grid must fit in them.
pub(crate) const GRID_PRINTED_MAX: usize = 11;
const _: () = assert!(GRID_PRINTED_MAX * GRID_PRINTED_MAX <= ROWS_SHOWN);

/// The columns `shown` as a table of their first 200 rows (`n_rows` in all; the rest is in
/// `--out`); text columns as wide as their longest entry.
pub(crate) fn print_row_table(
    out: &mut Out,
    shown: &[&(String, ColumnData)],
    n_rows: usize,
) -> Result<()> {
    let width = |(n, c): &(String, ColumnData)| match c {
        ColumnData::Number(_) => 12.max(n.len()),
        ColumnData::Text(v) => v
            .iter()
            .map(String::len)
            .chain([n.len()])
            .max()
            .unwrap_or(0),
    };
    for col in shown {
        write!(out, "  {:>w$}", col.0, w = width(col))?;
    }
    writeln!(out)?;
    let limit = ROWS_SHOWN;
    for i in 0..n_rows.min(limit) {
        for col in shown {
            let w = width(col);
            match &col.1 {
                ColumnData::Number(v) => write!(out, "  {:>w$.5}", v[i])?,
                ColumnData::Text(v) => write!(out, "  {:>w$}", v[i])?,
            }
        }
        writeln!(out)?;
    }
    if n_rows > limit {
        writeln!(out, "... {} more rows (see --out)", n_rows - limit)?;
    }
    Ok(())
}
