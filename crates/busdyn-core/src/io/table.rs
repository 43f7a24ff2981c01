//! A table of named columns, numbers or text: what sweeps, the assessment and the CLI hand to
//! the CSV writer ([`super::csv_out`]) and print.

/// A column of a table: numbers or text.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    /// Numeric values.
    Number(Vec<f64>),
    /// Text values (labels, classes).
    Text(Vec<String>),
}
