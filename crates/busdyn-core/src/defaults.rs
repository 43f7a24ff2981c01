//! Every default of busdyn in one place. The command line (`--help`), the Python signatures and
//! the core's `Default` implementations all read these constants, so the three can never
//! disagree. The nominal run is the paper's: IK-301 at 80 km/h for 7 s, sampled at 1 kHz.

/// Forward speed of the nominal run, km/h (the paper's).
pub const SPEED_KMH: f64 = 80.0;
/// Duration of the nominal run, s (the paper's record length).
pub const DURATION_S: f64 = 7.0;
/// Output and input-sampling step, s (1 kHz: ten samples per period at 100 Hz, above the 250 Hz
/// minimum rate the Wk weighting filter needs by a factor of four).
pub const DT_S: f64 = 1e-3;
/// RK4 substeps per output step.
pub const RK4_SUBSTEPS: u32 = 1;
/// Dormand–Prince relative tolerance.
pub const RTOL: f64 = 1e-8;
/// Dormand–Prince absolute tolerance (state units: m, rad, m/s, rad/s).
pub const ATOL: f64 = 1e-10;

/// Seed of a synthetic ISO 8608 road when none is given.
pub const ROAD_SEED: u64 = 1;
/// Largest road seed, 2^53 − 1: every seed survives a trip through a float (a sweep's seed
/// column, JSON, Python) unchanged. The same range holds on the command line and in Python.
pub const MAX_SEED: u64 = (1 << 53) - 1;
/// Length of a synthetic road, m (7 s at 80 km/h plus the wheelbase, with room to spare).
pub const ROAD_LENGTH_M: f64 = 250.0;
/// Point spacing of a synthetic road, m (Nyquist 10 cycles/m, beyond the ISO 8608 band).
pub const ROAD_SPACING_M: f64 = 0.05;
/// Waviness w of a synthetic road (the ISO 8608 class table's).
pub const WAVINESS: f64 = 2.0;
/// Lowest spatial frequency of a synthetic road, cycles/m (ISO 8608 band).
pub const N_MIN_CYCLES_M: f64 = 0.011;
/// Highest spatial frequency of a synthetic road, cycles/m (ISO 8608 band; clamped to the
/// profile's Nyquist frequency 1/(2·spacing)).
pub const N_MAX_CYCLES_M: f64 = 2.83;

/// Wheel tracks of a synthetic road: 1 (one track drives the in-plane model), or 2 correlated
/// left and right tracks whose average does (docs/roads.md, Two tracks).
pub const ROAD_TRACKS: u8 = 1;
/// Distance between the two tracks of a synthetic two-track road, m: the track width of a
/// two-axle intercity coach such as the IK-301 (about 2.0–2.1 m between tyre centres).
pub const TRACK_WIDTH_M: f64 = 2.0;
/// Order of each pass of a zero-phase Butterworth profile filter (forward and backward: the
/// effective order is twice this and the gain at a cut-off is 0.5). ProVAL does not publish its
/// order; 2 per pass is a gentle roll-off that leaves the band's edges recognisable.
pub const BUTTERWORTH_ORDER: u32 = 2;

/// Base length of a cosine bump, m (the default road's 8 m bump).
pub const BUMP_LENGTH_M: f64 = 8.0;
/// Position of a bump's centre along the profile, m (the paper's bump is at about 80 m).
pub const BUMP_AT_M: f64 = 80.0;
/// The paper's moving-average band-pass, short and long wavelengths, m (1–30 Hz at 80 km/h).
pub const BANDPASS_M: (f64, f64) = (0.74, 44.44);

/// Grid points per axis of the paper's stiffness × damping study (−50, −25, 0, +25, +50 %).
pub const SWEEP_STEPS: usize = 5;

/// Cases a command-line sweep runs, writes and drops per chunk: about 7 MB of rows, and a few
/// seconds of work for the nominal 7 s runs, so the per-chunk set-up (worker pool, roads, wheel
/// inputs, well under 1 ms) is noise and memory does not grow with the grid.
pub const SWEEP_CHUNK_CASES: usize = 4096;

/// File `busdyn report` writes when no --out is given.
pub const REPORT_FILE: &str = "report.html";
/// Most worker threads a sweep starts (each has its own stack; more than the cores only waits).
pub const MAX_THREADS: usize = 1024;

/// Worker threads when none are asked for: every core the process may use.
pub fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
