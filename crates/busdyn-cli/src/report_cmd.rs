//! `busdyn report`: the whole study (nominal run, the paper's sweep and tables, every figure,
//! frequency domain, fuel/CO2 assessment) as one self-contained HTML file, built by
//! busdyn-report.

use std::path::PathBuf;

use busdyn_core::sweep::{SweepControl, resolve_threads};
use busdyn_core::{Result, defaults, io};
use busdyn_report::{Provenance, Study, build_report};
use clap::Args;

use crate::args::{ParamsArgs, RoadArgs, RunArgs};
use crate::out::Out;
use crate::parse::Int;

/// `busdyn report`.
#[derive(Args, Debug)]
pub struct ReportArgs {
    #[command(flatten)]
    pub params: ParamsArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    #[command(flatten)]
    pub run: RunArgs,
    /// Worker threads of the sweep (default: all cores).
    #[arg(long, short = 'j', value_name = "N", value_parser = Int::<i128>::new(1, busdyn_core::defaults::MAX_THREADS as i128))]
    pub threads: Option<i128>,
    /// Grid points per axis of the paper's study, from -50 % to +50 % (5: the paper's tables).
    #[arg(long, value_name = "N", default_value_t = defaults::SWEEP_STEPS, conflicts_with = "vary",
          value_parser = Int::<usize>::new(2, busdyn_core::sweep::MAX_PAPER_STEPS as i128))]
    pub steps: usize,
    /// A grid axis NAME=VALUES (repeatable; replaces the paper's study), as for `busdyn sweep`.
    #[arg(long, value_name = "NAME=VALUES")]
    pub vary: Vec<String>,
    /// The HTML file to write.
    #[arg(long, short, value_name = "FILE.html", default_value = defaults::REPORT_FILE)]
    pub out: PathBuf,
}

/// Run `busdyn report`; `command_line` is printed in the report's provenance.
pub fn run(a: &ReportArgs, command_line: &str, out: &mut Out) -> Result<()> {
    let threads = resolve_threads(a.threads)?;
    let axes = busdyn_core::sweep::axes_or_paper(&a.vary, a.steps)?;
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
