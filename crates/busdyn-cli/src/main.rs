//! `busdyn`: the command-line face of busdyn-core. It parses arguments, calls the core and
//! prints or writes what the core returns; every number comes from busdyn-core.

mod metrics_cmd;
mod output;
mod plot;
mod road_args;
mod simulate_cmd;
mod sweep_cmd;
mod sweep_plots;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

// Runs and sweeps allocate and free megabytes of time histories; the system allocator hands
// them back to the OS and page-faults them in again every run (~500 faults per nominal run),
// mimalloc keeps them.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Bus suspension vs ride comfort (ISO 2631-1), dynamic road loads and road damage.
#[derive(Parser)]
#[command(name = "busdyn", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one run (defaults: the paper's nominal run, IK-301 on the default road).
    Simulate(simulate_cmd::SimulateArgs),
    /// Sweep suspension parameters (default: the paper's stiffness x damping study, 5 x 5).
    Sweep(sweep_cmd::SweepArgs),
    /// ISO 2631-1 comfort metrics of one column of a CSV record.
    Metrics(metrics_cmd::MetricsArgs),
    /// Print the effective vehicle parameters as TOML (IK-301 unless --params is given).
    Params(simulate_cmd::ParamsArgs),
    /// Build a road profile (default road, ISO 8608, bump, band-pass) and write it as CSV.
    Road(road_args::RoadCmdArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(a) => simulate_cmd::run(&a),
        Command::Sweep(a) => sweep_cmd::run(&a),
        Command::Metrics(a) => metrics_cmd::run(&a),
        Command::Params(a) => simulate_cmd::params(&a),
        Command::Road(a) => road_args::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
