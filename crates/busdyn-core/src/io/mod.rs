//! Reading and writing the files busdyn exchanges with its users: CSV tables (road profiles,
//! signal records), UMTRI ERD road profiles and, through [`crate::params`], parameter files.
//! Every reader names the file and the 1-based line in its errors; CLI and Python share these
//! readers and writers.

pub mod csv_out;
pub(crate) mod csv_table;
pub mod erd;
pub mod files;
pub mod keyed;
pub mod road_csv;
pub mod road_file;
pub mod signal;

pub use erd::{
    ErdChannel, ErdFile, LengthUnit, erd_from_str, profile_from_erd_str, profile_to_erd_string,
    read_erd,
};
pub use files::{
    InputScope, MAX_INPUT_BYTES, check_distinct_outputs, io_error, read_bytes, read_text,
    write_bytes, write_err, write_file,
};
pub use road_csv::{profile_from_csv_reader, profile_from_csv_str, profile_to_csv_string};
pub use road_file::{MAX_PROFILE_FILE_BYTES, ProfileFormat, profile_from_reader, write_profile};
pub use signal::{SignalColumn, TimeColumn, check_record_rate, read_column, read_column_from};

/// 1-based line of byte offset `byte` in `text` (for parser errors that give a byte span).
pub(crate) fn line_of(text: &str, byte: usize) -> usize {
    text[..byte.min(text.len())].matches('\n').count() + 1
}
