//! `busdyn report`: the whole study (nominal run, the paper's sweep and tables, every figure,
//! frequency domain, fuel/CO2 assessment) as one self-contained HTML file, built by
//! busdyn-report.

use std::path::PathBuf;

use busdyn_core::sweep::SweepControl;
use busdyn_core::{Result, defaults, io};
use busdyn_report::{Provenance, Study, build_report};
use clap::Args;

use crate::args::{GridArgs, ParamsArgs, RoadArgs, RunArgs};
use crate::out::Out;

/// `busdyn report`.
#[derive(Args, Debug)]
// The shared grid flags, in the words that fit a report.
#[command(
    mut_arg("threads", |a| a.help("Worker threads of the sweep (default: all cores)")),
    mut_arg("vary", |a| a.help(
        "A grid axis NAME=VALUES (repeatable; replaces the paper's study), as for `busdyn sweep`"
    )),
)]
pub struct ReportArgs {
    #[command(flatten)]
    pub params: ParamsArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    #[command(flatten)]
    pub run: RunArgs,
    #[command(flatten)]
    pub grid: GridArgs,
    /// The HTML file to write.
    #[arg(long, short, value_name = "FILE.html", default_value = defaults::REPORT_FILE)]
    pub out: PathBuf,
}

/// Run `busdyn report`; `command_line` is printed in the report's provenance.
pub fn run(a: &ReportArgs, command_line: &str, out: &mut Out) -> Result<()> {
    let threads = a.grid.threads()?;
    let axes = a.grid.axes()?;
    let study = Study {
        params: a.params.load()?,
        road: a.road.build()?,
        run: a.run.config()?,
        axes,
        threads,
    };
    // No input is overwritten by the report: the command's input scope refuses it (core io).
    let started = std::time::Instant::now();
    let report = build_report(
        &study,
        &Provenance::now(command_line),
        SweepControl {
            progress: None,
            cancel: Some(crate::interrupt_flag()),
        },
    )?;
    io::write_bytes(&a.out, report.html.as_bytes())?;
    writeln!(
        out,
        "busdyn report: {} sweep cases, {} figures, {} tables in {:.1} s",
        report.sweep_cases,
        report.figures.len(),
        report.tables.len(),
        started.elapsed().as_secs_f64()
    )?;
    writeln!(out, "road: {}", study.road.describe())?;
    for w in &report.warnings {
        writeln!(out, "warning: {w}")?;
    }
    writeln!(
        out,
        "wrote {} ({} kB)",
        a.out.display(),
        report.html.len().div_ceil(1024)
    )
}
