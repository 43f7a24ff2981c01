//! Road profiles (see docs/roads.md): elevation against distance, from CSV, ERD and OpenCRG files or
//! ISO 8608 synthesis (one or two tracks), with features (bumps) and wavelength filters, and
//! their analysis: IRI, displacement PSD and ISO 8608 class.

mod butterworth;
mod coherence;
mod crg;
mod default_road;
mod erd;
mod features;
mod filter;
mod info;
mod iri;
mod iso8608;
mod options;
mod profile;
mod profile_csv;
mod profile_file;
mod source;
mod spec;
mod spectrum;
mod units;

pub use butterworth::MAX_BUTTERWORTH_ORDER;
pub use coherence::{DEFAULT_BUS_TRACK_WIDTH_M, isotropic_coherence};
pub use crg::{
    CrgFormat, CrgSurface, is_crg, profile_from_crg_bytes, profile_to_crg, read_crg,
    read_road_file, write_crg,
};
pub use default_road::{
    DEFAULT_ROAD_CSV, DEFAULT_ROAD_LABEL, DEFAULT_ROAD_SOURCE, default_road, generate_default_road,
};
pub use erd::{
    ErdChannel, ErdFile, LengthUnit, erd_from_str, profile_from_erd_str, profile_to_erd_string,
    read_erd,
};
pub use features::BUMP_MAX_SPACING_FRACTION;
pub use features::Bump;
pub use filter::{
    IRI_MOVING_AVERAGE_M, MovingAverageBandPass, ProfileFilter, moving_average,
    moving_average_gain, moving_average_points,
};
pub use info::RoadInfo;
pub use iri::{
    GOLDEN_CAR_C, GOLDEN_CAR_K1, GOLDEN_CAR_K2, GOLDEN_CAR_MU, IRI_INIT_LENGTH_M,
    IRI_MAX_SPACING_M, IRI_SPEED_M_S, IriInit, IriSegment, IriSteps, ProfileIri, RoadSegment,
    golden_car_matrices, iri_m_km, prefilter_points,
};
pub use iso8608::{Iso8608, N0, RoadClass};
pub use options::{Road, RoadOptions, Roughness, iso8608};
pub use profile::{
    GAP_RULE_MIN_POINTS, MAX_ABS_DISTANCE_M, MAX_ABS_ELEVATION_M, MAX_GAP_RATIO, MAX_POINTS,
    Profile, ProfileCursor, SpacingGap, UNIFORM_SPACING_TOLERANCE, median_step,
};
pub use profile_csv::{profile_from_csv_reader, profile_from_csv_str, profile_to_csv_string};
pub use profile_file::{MAX_PROFILE_FILE_BYTES, ProfileFormat, profile_from_reader, write_profile};
pub use source::RoadSource;
pub use spec::RoadSpec;
pub use spectrum::{ClassBand, ISO8608_FIT_BAND, Iso8608Fit, MIN_FIT_BANDS, RoadPsd, class_limits};
pub use units::{MIN_UNIT_CHECK_LENGTH_M, PLAUSIBLE_IRI_M_KM, SuspectUnits, suspect_units};
