//! Road profiles (DESIGN.md §3): elevation against distance, from CSV files, ISO 8608 synthesis
//! and features, with the moving-average band-pass filter the paper applied.

mod csv_io;
mod default_road;
mod features;
mod filter;
mod iso8608;
mod profile;
mod spec;

pub use csv_io::{profile_from_csv_str, profile_to_csv_string};
pub use default_road::{DEFAULT_ROAD_CSV, DEFAULT_ROAD_LABEL, default_road, generate_default_road};
pub use features::Bump;
pub use filter::{MovingAverageBandPass, moving_average};
pub use iso8608::{Iso8608, RoadClass};
pub use profile::{Profile, ProfileCursor};
pub use spec::RoadSpec;
