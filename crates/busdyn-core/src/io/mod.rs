//! The file plumbing every reader and writer shares: bounded reads and atomic writes, keyed
//! TOML/JSON documents (parameter files, scenarios), CSV tables (signal records) and the CSV
//! writer of named columns. The road's own formats (CSV and UMTRI ERD profiles) are in
//! [`crate::road`], on top of this. Every reader names the file and the 1-based line in its
//! errors; CLI and Python share these readers and writers.

pub mod csv_out;
pub(crate) mod csv_table;
pub mod files;
pub(crate) mod key_lines;
pub mod keyed;
pub mod signal;
mod table;

pub use files::{
    InputScope, MAX_INPUT_BYTES, MAX_LINE_BYTES, MAX_TEXT_FILE_BYTES, check_distinct_outputs,
    io_error, read_bytes, read_text, write_bytes, write_err, write_file,
};
pub use signal::{
    SignalColumn, TimeColumn, check_record_rate, read_column, read_column_file, read_column_from,
};
pub use table::ColumnData;

/// 1-based line of byte offset `byte` in `text` (for parser errors that give a byte span).
pub(crate) fn line_of(text: &str, byte: usize) -> usize {
    text[..byte.min(text.len())].matches('\n').count() + 1
}

/// Most characters of a file's header or line echoed in an error message: enough to see what
/// the line holds, not a 100 000-column header copied into the message.
pub const MAX_ECHO_CHARS: usize = 200;

/// `text` as an error message quotes it: the first [`MAX_ECHO_CHARS`] characters, then
/// `… (N more characters)` when it is longer.
pub fn echo(text: &str) -> String {
    match text.char_indices().nth(MAX_ECHO_CHARS) {
        None => text.to_string(),
        Some((i, _)) => format!(
            "{}… ({} more characters)",
            &text[..i],
            text[i..].chars().count()
        ),
    }
}
