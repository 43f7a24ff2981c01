//! The options of `busdyn sweep`, read by each of its routes (time domain, replicates, spectral).

use std::path::PathBuf;

use busdyn_core::sweep::SweepMethod;
use clap::Args;

use crate::args::{GridArgs, ParamsArgs, RoadArgs, RunArgs};
use crate::parse::{Choice, Int};

/// `busdyn sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    pub params: ParamsArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    #[command(flatten)]
    pub run: RunArgs,
    #[command(flatten)]
    pub grid: GridArgs,
    /// Write every case as a CSV row.
    #[arg(long, short, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Write SVG and PNG heat maps of a_w, DLC and CF into this folder (2-axis grids; with
    /// `--method spectral` a_w and DLC, as `aw_spectral`, ...).
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// time: time-domain runs (every metric); spectral: the stationary response to the road's
    /// ISO 8608 spectrum (a_w, DLC, r.m.s. values; no CF, MTVV, VDV), ~0.1 ms a case.
    #[arg(long, default_value_t = SweepMethod::default(), value_parser = Choice::<SweepMethod>::new(&SweepMethod::NAMES))]
    pub method: SweepMethod,
    /// Run every grid point on N realisations of the synthetic road (seeds derived from the
    /// road's seed) and report each metric's mean, std and 95 % confidence interval.
    #[arg(long, value_name = "N",
          value_parser = Int::<usize>::new(2, busdyn_core::sweep::MAX_REPLICATES as i128))]
    pub replicates: Option<usize>,
}
