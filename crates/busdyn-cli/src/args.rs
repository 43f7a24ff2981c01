//! The options shared by the commands that drive the bus: the vehicle, the road, the run and
//! the sweep's grid.
//! Each group only translates flags into the core's description (`BusParams`, `RoadOptions`,
//! `RunConfig`); every default shown in `--help` is read from `busdyn_core::defaults`.

use std::path::PathBuf;

use busdyn_core::defaults;
use busdyn_core::road::{Road, RoadClass, RoadOptions};
use busdyn_core::run::InitialState;
use busdyn_core::solver::{SolverConfig, SolverKind};
use busdyn_core::sweep::{Axis, resolve_threads};
use busdyn_core::{BusParams, Result, RunConfig, Vehicle};
use clap::Args;

use crate::parse::{Choice, Float, Int};

/// Options that choose the vehicle.
#[derive(Args, Debug, Clone, Default)]
pub struct ParamsArgs {
    /// Vehicle parameter file, TOML or JSON (`preset = "ik301"` fills keys it leaves out; an
    /// optional `[nonlinear]` table, which `simulate` and the time-domain `sweep` run, see
    /// data/ik301_nonlinear.toml); default: the built-in IK-301.
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
}

impl ParamsArgs {
    /// Load and validate the parameters.
    pub fn load(&self) -> Result<BusParams> {
        match &self.params {
            Some(p) => BusParams::from_path(p),
            None => Ok(BusParams::ik301()),
        }
    }

    /// Load and validate the vehicle: the parameters with the file's `[nonlinear]` table (the
    /// linear model when it has none).
    pub fn vehicle(&self) -> Result<Vehicle> {
        let v = match &self.params {
            Some(p) => Vehicle::from_path(p)?,
            None => Vehicle::linear(BusParams::ik301()),
        };
        v.validate()?;
        Ok(v)
    }
}

/// The grid of a sweep and the threads that run it (`busdyn sweep`, `busdyn report`).
#[derive(Args, Debug, Clone)]
pub struct GridArgs {
    /// Worker threads (default: all cores).
    #[arg(long, short = 'j', value_name = "N", value_parser = Int::<i128>::new(1, defaults::MAX_THREADS as i128))]
    pub threads: Option<i128>,
    /// Grid points per axis of the paper's study, from -50 % to +50 % (5: the paper's tables).
    #[arg(long, value_name = "N", default_value_t = defaults::SWEEP_STEPS, conflicts_with = "vary",
          value_parser = Int::<usize>::new(2, busdyn_core::sweep::MAX_PAPER_STEPS as i128))]
    pub steps: usize,
    /// A grid axis NAME=VALUES (repeatable; replaces the paper's study). NAME: stiffness, damping,
    /// any parameter (c_fa, b_ra, ...), a nonlinear setting (rebound_ratio, front_bump_stop_gap_m, ...),
    /// speed_kmh, seed, class. VALUES: -50,0,50 or -50:50:5
    /// (per cent by default; `scale:` factors, `abs:` SI values), class letters A,B,C.
    #[arg(long, value_name = "NAME=VALUES")]
    pub vary: Vec<String>,
}

impl GridArgs {
    /// The worker threads (all cores unless `--threads`), checked by the core.
    pub fn threads(&self) -> Result<usize> {
        resolve_threads(self.threads)
    }

    /// The grid's axes: the `--vary` axes, or the paper's study with `--steps` points per axis.
    pub fn axes(&self) -> Result<Vec<Axis>> {
        busdyn_core::sweep::axes_or_paper(&self.vary, self.steps)
    }
}

/// Options of one run.
#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// Forward speed, km/h.
    #[arg(long, value_name = "KMH", default_value_t = defaults::SPEED_KMH, value_parser = Float)]
    pub speed: f64,
    /// Duration, s.
    #[arg(long, value_name = "S", default_value_t = defaults::DURATION_S, value_parser = Float)]
    pub duration: f64,
    /// Output step, s (the road is sampled on the same grid).
    #[arg(long, value_name = "S", default_value_t = defaults::DT_S, value_parser = Float)]
    pub dt: f64,
    /// Integrator: auto (exact for the linear model, dopri5 for a nonlinear one), exact
    /// (first-order-hold matrix exponential), rk4 or dopri5.
    #[arg(long, default_value_t = SolverKind::default(), value_parser = Choice::<SolverKind>::new(&SolverKind::NAMES))]
    pub solver: SolverKind,
    /// RK4 substeps per output step.
    #[arg(long, value_name = "N", default_value_t = defaults::RK4_SUBSTEPS, value_parser = Int::<u32>::new(1, u32::MAX.into()))]
    pub substeps: u32,
    #[arg(long, value_parser = Float, help = with_default("dopri5 relative tolerance", format!("{:e}", defaults::RTOL)))]
    pub rtol: Option<f64>,
    #[arg(long, value_parser = Float, help = with_default("dopri5 absolute tolerance (state units: m, rad, m/s, rad/s)", format!("{:e}", defaults::ATOL)))]
    pub atol: Option<f64>,
    /// Initial state: equilibrium (static equilibrium on the road under the wheels at t = 0,
    /// moving with the mean grade) or zero (the paper's convention: at rest on a level road
    /// through the rear wheel's start).
    #[arg(long, default_value_t = InitialState::default(), value_parser = Choice::<InitialState>::new(&InitialState::NAMES))]
    pub initial: InitialState,
    /// Front-wheel position on the profile at t = 0, m; default: rear wheel on the first point.
    #[arg(long, value_name = "M", value_parser = Float)]
    pub front_start: Option<f64>,
}

impl RunArgs {
    /// The run configuration these options describe (validated).
    pub fn config(&self) -> Result<RunConfig> {
        let run = RunConfig {
            speed_kmh: self.speed,
            duration_s: self.duration,
            dt_s: self.dt,
            solver: SolverConfig {
                kind: self.solver,
                rk4_substeps: self.substeps,
                rtol: self.rtol.unwrap_or(defaults::RTOL),
                atol: self.atol.unwrap_or(defaults::ATOL),
            },
            initial: self.initial,
            front_start_m: self.front_start,
        };
        run.validate()?;
        Ok(run)
    }
}

fn with_default(text: &str, value: impl std::fmt::Display) -> String {
    format!("{text} [default: {value}]")
}

/// Where the road comes from: a CSV or ERD file, an ISO 8608 synthetic road (one or two
/// tracks), or the default road; optionally with a bump added, a band-pass and the tyre
/// footprint applied.
#[derive(Args, Debug, Clone, Default)]
pub struct RoadArgs {
    /// Road profile file, CSV (`distance_m,elevation_m[,elevation_right_m]`) or UMTRI ERD
    /// (told apart by content); default: the embedded default road.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["class", "gd_n0"])]
    pub road: Option<PathBuf>,
    /// Synthetic ISO 8608 road of this class (its geometric-mean Gd(n0)).
    #[arg(long, value_parser = Choice::<RoadClass>::new(&RoadClass::NAMES), ignore_case = true)]
    pub class: Option<RoadClass>,
    /// Synthetic ISO 8608 road with this Gd(n0), m^3 (instead of --class).
    #[arg(long, value_name = "M3", conflicts_with = "class", value_parser = Float)]
    pub gd_n0: Option<f64>,
    #[arg(long, value_parser = Float, help = with_default("Waviness w of the synthetic road", defaults::WAVINESS))]
    pub waviness: Option<f64>,
    #[arg(long, value_parser = Int::<u64>::new(0, defaults::MAX_SEED.into()), help = with_default("Seed of the synthetic road", defaults::ROAD_SEED))]
    pub seed: Option<u64>,
    #[arg(long, value_name = "M", value_parser = Float, help = with_default("Length of the synthetic road, m", defaults::ROAD_LENGTH_M))]
    pub length: Option<f64>,
    #[arg(long, value_name = "M", value_parser = Float, help = with_default("Point spacing of the synthetic road, m", defaults::ROAD_SPACING_M))]
    pub spacing: Option<f64>,
    #[arg(long, value_name = "N", value_parser = Int::<u8>::new(i128::from(u8::MIN), i128::from(u8::MAX)), help = with_default("Wheel tracks of the synthetic road: 1, or 2 correlated left and right tracks whose average drives the model", defaults::ROAD_TRACKS))]
    pub tracks: Option<u8>,
    #[arg(long, value_name = "M", value_parser = Float, help = with_default("Distance between the two tracks, m (with --tracks 2, or the wheel tracks on an OpenCRG surface)", defaults::TRACK_WIDTH_M))]
    pub track_width: Option<f64>,
    /// Add a cosine bump of this height, m (negative: a pothole).
    #[arg(long, value_name = "M", value_parser = Float)]
    pub bump_height: Option<f64>,
    #[arg(long, value_name = "M", value_parser = Float, help = with_default("Bump base length, m", defaults::BUMP_LENGTH_M))]
    pub bump_length: Option<f64>,
    #[arg(long, value_name = "M", value_parser = Float, help = with_default("Bump centre along the profile, m", defaults::BUMP_AT_M))]
    pub bump_at: Option<f64>,
    /// Moving-average band-pass: the short and long cut-off wavelengths, m (the paper's:
    /// 0.74,44.44).
    #[arg(long, value_name = "SHORT,LONG", value_delimiter = ',', value_parser = Float)]
    pub bandpass: Vec<f64>,
    /// Tyre enveloping: average the profile under the wheels over this contact length, m
    /// (fixed-footprint model; applied last, also to every road a sweep rebuilds).
    #[arg(long, value_name = "M", value_parser = Float)]
    pub tyre_contact_length: Option<f64>,
}

impl RoadArgs {
    /// The core's description of the road these flags give.
    pub fn options(&self) -> Result<RoadOptions> {
        let bandpass_m = match self.bandpass.as_slice() {
            [] => None,
            [s, l] => Some((*s, *l)),
            other => {
                return Err(busdyn_core::BusdynError::invalid(
                    "--bandpass",
                    format!("{} value(s)", other.len()),
                    "two wavelengths in m, SHORT,LONG, e.g. 0.74,44.44",
                ));
            }
        };
        Ok(RoadOptions {
            file: self.road.clone(),
            class: self.class,
            gd_n0_m3: self.gd_n0,
            waviness: self.waviness,
            seed: self.seed,
            length_m: self.length,
            spacing_m: self.spacing,
            tracks: self.tracks,
            track_width_m: self.track_width,
            n_min_cycles_m: None,
            n_max_cycles_m: None,
            bump_height_m: self.bump_height,
            bump_length_m: self.bump_length,
            bump_at_m: self.bump_at,
            bandpass_m,
            tyre_contact_length_m: self.tyre_contact_length,
        })
    }

    /// Build the road these options describe.
    pub fn build(&self) -> Result<Road> {
        self.options()?.build()
    }
}
