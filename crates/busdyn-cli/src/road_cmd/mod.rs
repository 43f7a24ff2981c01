//! `busdyn road`: road profiles — describe one (`info`: IRI, ISO 8608 class), make one
//! (`generate`), filter one (`filter`) and draw its spectrum over the ISO 8608 classes (`psd`).
//! Every figure comes from busdyn-core's `road` module; these modules only translate.

mod filter;
mod fit;
mod generate;
mod info;
mod psd;

use busdyn_core::Result;
use clap::{Args, Subcommand};

use crate::out::Out;

/// `busdyn road`.
#[derive(Args, Debug)]
pub struct RoadCmdArgs {
    #[command(subcommand)]
    pub command: RoadCommand,
}

/// The subcommands of `busdyn road`.
#[derive(Subcommand, Debug)]
pub enum RoadCommand {
    /// Describe a road: length, spacing, tracks, elevation statistics, IRI (overall, per
    /// segment; MRI and HRI for two tracks), fitted Gd(n0), waviness and ISO 8608 class.
    #[command(allow_negative_numbers = true)]
    Info(info::InfoArgs),
    /// Build a road (default road, ISO 8608 with one or two tracks, bump, band-pass, tyre
    /// footprint) and write it as CSV (standard output or a .csv file) or ERD (a .erd file).
    #[command(allow_negative_numbers = true)]
    Generate(generate::GenerateArgs),
    /// Filter a profile file by wavelength (moving average, Butterworth, IRI 250 mm, tyre
    /// footprint) and write the result as CSV or ERD (by the output's extension).
    #[command(allow_negative_numbers = true)]
    Filter(filter::FilterArgs),
    /// The displacement PSD of a road over the ISO 8608 class bands: CSV and a log-log SVG.
    #[command(allow_negative_numbers = true)]
    Psd(psd::PsdArgs),
    /// The ISO 8608 road (Gd(n0), w) whose spectral response best matches target figures
    /// (a_w, DLC, ...), the residual per target and its class.
    #[command(allow_negative_numbers = true)]
    Fit(fit::FitArgs),
}

/// Run `busdyn road ...`.
pub fn run(a: &RoadCmdArgs, out: &mut Out) -> Result<()> {
    match &a.command {
        RoadCommand::Info(a) => info::run(a, out),
        RoadCommand::Generate(a) => generate::run(a, out),
        RoadCommand::Filter(a) => filter::run(a, out),
        RoadCommand::Psd(a) => psd::run(a, out),
        RoadCommand::Fit(a) => fit::run(a, out),
    }
}

/// A number for a table: `n/a` when missing.
fn opt(v: Option<f64>, decimals: usize) -> String {
    v.map_or("n/a".to_string(), |x| format!("{x:.decimals$}"))
}

/// The road of `info` and `psd`: the positional FILE if given, else the road options.
fn road_of(
    file: &Option<std::path::PathBuf>,
    road: &crate::args::RoadArgs,
) -> Result<busdyn_core::road::Road> {
    let mut opts = road.options()?;
    if let Some(f) = file {
        opts.file = Some(f.clone());
    }
    opts.build()
}
