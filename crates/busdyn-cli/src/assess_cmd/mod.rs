//! `busdyn assess`: the fuel/CO2 assessment chain of a scenario (suspension → axle loads →
//! road damage → IRI → fuel → CO2), every figure with its bounds; `--example` writes the
//! commented example scenario, `--defaults` lists every default with its source.

use std::path::{Path, PathBuf};
use std::time::Instant;

use busdyn_core::Result;
use busdyn_core::assess::{EXAMPLE_TOML, Scenario, assess};
use busdyn_core::io::{self, csv_out, write_err};
use clap::Args;

use crate::out::Out;

mod plot;
mod table;

/// `busdyn assess`.
#[derive(Args, Debug)]
pub struct AssessArgs {
    /// Scenario file: TOML, or JSON for a `.json` name (`busdyn assess --example` writes one
    /// with every key); default: the example scenario.
    #[arg(value_name = "FILE")]
    pub file: Option<PathBuf>,
    /// Write the commented example scenario (a nominal IK-301 and one with worn dampers) to
    /// --out or standard output, and stop.
    #[arg(long, conflicts_with_all = ["file", "defaults", "json", "csv", "plot"])]
    pub example: bool,
    /// With --example: the file to write instead of standard output.
    #[arg(long, short, value_name = "FILE.toml", requires = "example")]
    pub out: Option<PathBuf>,
    /// List every key that has a default, with the default and its source, and stop.
    #[arg(long, conflicts_with_all = ["file", "json", "csv", "plot"])]
    pub defaults: bool,
    /// Write the whole assessment as JSON (what `busdyn.assess()` returns in Python).
    #[arg(long, value_name = "FILE.json")]
    pub json: Option<PathBuf>,
    /// Write the per-year table of every case and difference, with the bounds, as CSV.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// Draw IRI and cumulative ΔCO2 over the years per case, with their bounds: SVG for a .svg
    /// name, PNG for .png (other names are refused).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

impl AssessArgs {
    fn outputs(&self) -> Vec<(&'static str, &Path)> {
        [
            ("--json", &self.json),
            ("--csv", &self.csv),
            ("--plot", &self.plot),
        ]
        .into_iter()
        .filter_map(|(flag, p)| p.as_deref().map(|p| (flag, p)))
        .collect()
    }
}

/// Run `busdyn assess`.
pub fn run(a: &AssessArgs, out: &mut Out) -> Result<()> {
    if a.example {
        return match &a.out {
            Some(path) => {
                io::write_bytes(path, EXAMPLE_TOML.as_bytes())?;
                writeln!(out, "wrote the example scenario to {}", path.display())
            }
            None => out.write_all(EXAMPLE_TOML.as_bytes()),
        };
    }
    if a.defaults {
        return table::print_defaults(out, &Scenario::defaults());
    }
    io::check_distinct_outputs(&a.outputs())?;
    if let Some(path) = &a.plot {
        busdyn_report::figure_format(path)?;
    }
    let scenario = match &a.file {
        Some(path) => Scenario::from_path(path)?,
        None => Scenario::example(),
    };
    let started = Instant::now();
    let assessment = assess(&scenario)?;
    let secs = started.elapsed().as_secs_f64();
    // Files before the long tables: a reader that stops early must not cost the files.
    if let Some(path) = &a.json {
        io::write_file(path, |w| {
            serde_json::to_writer_pretty(&mut *w, &assessment)
                .map_err(|e| write_err(path)(e.into()))?;
            writeln!(w).map_err(write_err(path))
        })?;
    }
    if let Some(path) = &a.csv {
        let comment = format!(
            "busdyn assess: {}; per {} km of lane; columns X, X_lower, X_upper",
            scenario.source(),
            assessment.section_length_km
        );
        io::write_file(path, |w| {
            csv_out::write_table(w, &comment, &assessment.table())
        })?;
    }
    if let Some(path) = &a.plot {
        busdyn_report::write_figure_file(&plot::figure(&assessment)?, path)?;
    }
    table::print(out, &assessment, scenario.source(), secs)?;
    for (flag, path) in a.outputs() {
        let what = match flag {
            "--json" => "the assessment",
            "--csv" => "the per-year table",
            _ => "the figure",
        };
        writeln!(out, "wrote {what} to {}", path.display())?;
    }
    Ok(())
}
