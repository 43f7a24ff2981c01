//! The `busdyn` command line as a library. [`run`] parses the arguments, calls busdyn-core and
//! prints or writes what it returns; every number comes from busdyn-core. The `busdyn` binary
//! and the Python package's `busdyn` command (`python -m busdyn`) both call [`run`], so they
//! take the same options and print the same bytes.
//!
//! Exit codes: 0 success (also when the reader of standard output went away: the rest of the
//! output is dropped quietly and the files asked for are still written), 2 an error (the
//! message on standard error), 130 interrupted by [`interrupt`] (Ctrl-C, SIGTERM or SIGHUP:
//! the command stops at its next check and leaves no partial output file).

mod args;
mod assess_cmd;
mod frf_cmd;
mod metrics_cmd;
mod modes_cmd;
mod nonlinear_out;
mod out;
mod parse;
mod recommend_cmd;
mod report_cmd;
mod road_cmd;
mod simulate_cmd;
mod spectral_cmd;
mod sweep_cmd;
mod validate_cmd;

use std::ffi::OsString;
use std::io::Write;
use std::sync::atomic::AtomicBool;

use busdyn_core::BusdynError;
use clap::{Parser, Subcommand};

pub use out::Out;

/// Exit code of a command interrupted by Ctrl-C (128 + SIGINT, the shell's convention).
pub const EXIT_INTERRUPTED: i32 = 130;
/// Exit code of a command that failed.
pub const EXIT_ERROR: i32 = 2;

/// Ask the running command to stop (what Ctrl-C and SIGTERM do): every long loop of the core
/// ends at its next check ([`busdyn_core::cancel`]), temporary files are removed, and [`run`]
/// returns [`EXIT_INTERRUPTED`].
pub fn interrupt() {
    busdyn_core::cancel::request();
}

/// The flag [`interrupt`] sets, for the core's long loops.
pub(crate) fn interrupt_flag() -> &'static AtomicBool {
    busdyn_core::cancel::flag()
}

/// Bus suspension vs ride comfort (ISO 2631-1), dynamic road loads and road damage.
#[derive(Parser)]
#[command(name = "busdyn", version, about, long_about = None, allow_negative_numbers = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one run (defaults: the paper's nominal run, IK-301 on the default road).
    #[command(allow_negative_numbers = true)]
    Simulate(simulate_cmd::SimulateArgs),
    /// Sweep suspension parameters (default: the paper's stiffness x damping study, 5 x 5).
    #[command(allow_negative_numbers = true)]
    Sweep(sweep_cmd::SweepArgs),
    /// ISO 2631-1 comfort metrics of one column of a CSV record.
    #[command(allow_negative_numbers = true)]
    Metrics(metrics_cmd::MetricsArgs),
    /// Print the effective vehicle parameters as TOML (IK-301 unless --params is given).
    Params(simulate_cmd::ParamsCmdArgs),
    /// Road profiles: info (IRI, ISO 8608 class), generate, filter, psd.
    #[command(allow_negative_numbers = true)]
    Road(road_cmd::RoadCmdArgs),
    /// Fuel and CO2 of suspension cases through road damage, IRI and the bus's own dissipation
    /// (default: the example scenario; --example writes it).
    #[command(allow_negative_numbers = true)]
    Assess(assess_cmd::AssessArgs),
    /// Measured accelerations next to a simulation of the same run (the paper's Table 3).
    #[command(allow_negative_numbers = true)]
    Validate(validate_cmd::ValidateArgs),
    /// Modes of the bus: eigenvalues, natural and damped frequencies, damping ratios, mode
    /// shapes, and the EU road-friendly criteria (Directive 96/53/EC Annex II).
    Modes(modes_cmd::ModesArgs),
    /// Frequency responses from the road to accelerations, tyre loads and deflections
    /// (magnitude and phase, CSV and plot).
    #[command(allow_negative_numbers = true)]
    Frf(frf_cmd::FrfArgs),
    /// Stationary response to an ISO 8608 road spectrum: a_w, DLC, r.m.s. values, PSDs.
    #[command(allow_negative_numbers = true)]
    Spectral(spectral_cmd::SpectralArgs),
    /// The recommended suspension design over a stiffness x damping grid: Pareto front of
    /// comfort and road load, road-friendly flags, the choice under a stated rule.
    #[command(allow_negative_numbers = true)]
    Recommend(recommend_cmd::RecommendArgs),
    /// The whole study as one self-contained HTML file: nominal run, the paper's sweep and
    /// tables, every figure, frequency domain, fuel/CO2 assessment (sweep options apply).
    #[command(allow_negative_numbers = true)]
    Report(report_cmd::ReportArgs),
}

/// Run the command line `args` (the first item is the program name) and return the exit code.
pub fn run<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    busdyn_core::cancel::clear();
    let args: Vec<OsString> = args.into_iter().map(Into::into).collect();
    // The command as typed, for the provenance of `busdyn report`.
    let command_line = command_line(&args);
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            // Help and version go to standard output, usage errors to standard error; a
            // closed pipe is not worth a second error, but any other failure to write them
            // (a full device) is an error, as for every output.
            let printed = e.print().and_then(|()| {
                std::io::stdout().flush()?;
                std::io::stderr().flush()
            });
            return match printed {
                Err(w) if w.kind() != std::io::ErrorKind::BrokenPipe => {
                    let to = if e.use_stderr() {
                        "standard error"
                    } else {
                        "standard output"
                    };
                    let _ = writeln!(std::io::stderr(), "error: cannot write {to}: {w}");
                    EXIT_ERROR
                }
                _ => e.exit_code(),
            };
        }
    };
    let mut out = Out::stdout();
    // No output of this command may replace a file it read.
    let _inputs = busdyn_core::io::InputScope::start();
    let result = match &cli.command {
        Command::Simulate(a) => simulate_cmd::run(a, &mut out),
        Command::Sweep(a) => sweep_cmd::run(a, &mut out),
        Command::Metrics(a) => metrics_cmd::run(a, &mut out),
        Command::Params(a) => simulate_cmd::params(a, &mut out),
        Command::Road(a) => road_cmd::run(a, &mut out),
        Command::Assess(a) => assess_cmd::run(a, &mut out),
        Command::Validate(a) => validate_cmd::run(a, &mut out),
        Command::Modes(a) => modes_cmd::run(a, &mut out),
        Command::Frf(a) => frf_cmd::run(a, &mut out),
        Command::Spectral(a) => spectral_cmd::run(a, &mut out),
        Command::Recommend(a) => recommend_cmd::run(a, &mut out),
        Command::Report(a) => report_cmd::run(a, &command_line, &mut out),
    };
    let flushed = out.flush();
    let mut stderr = std::io::stderr();
    let result = result.and(flushed);
    // Whatever a stopped loop's error became on its way up (a sweep case's error, a reader's),
    // the command was interrupted; the request ends with the command.
    let interrupted = busdyn_core::cancel::requested();
    busdyn_core::cancel::clear();
    match result {
        Err(e) if interrupted && !matches!(e, BusdynError::Interrupted { .. }) => {
            let _ = writeln!(stderr, "busdyn: interrupted");
            EXIT_INTERRUPTED
        }
        Ok(()) => 0,
        // An output named as a pipe (`--out /dev/stdout | head`) whose reader stopped ends as
        // standard output does: quietly.
        Err(BusdynError::Io {
            kind: std::io::ErrorKind::BrokenPipe,
            ..
        }) => 0,
        Err(BusdynError::Interrupted { what }) => {
            let _ = writeln!(stderr, "busdyn: interrupted ({what})");
            EXIT_INTERRUPTED
        }
        Err(e) => {
            let _ = writeln!(stderr, "error: {e}");
            EXIT_ERROR
        }
    }
}

/// `busdyn ARG ...`, each argument quoted when it holds a space or a quote.
fn command_line(args: &[OsString]) -> String {
    let words = args.iter().skip(1).map(|a| {
        let a = a.to_string_lossy();
        if a.is_empty() || a.contains([' ', '\'', '"']) {
            format!("'{}'", a.replace('\'', "'\\''"))
        } else {
            a.into_owned()
        }
    });
    std::iter::once("busdyn".to_string())
        .chain(words)
        .collect::<Vec<_>>()
        .join(" ")
}
