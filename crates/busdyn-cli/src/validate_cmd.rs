//! `busdyn validate`: measured records next to a simulation of the same run (core
//! `validation`): the paper's Table 3 statistics side by side with their differences, a_w for
//! the driver, JSON, and overlay plots of the PSDs and time histories.

use std::path::{Path, PathBuf};

use busdyn_core::io::{self, write_err};
use busdyn_core::record_comparison::{
    MeasuredQuantity, MeasuredRecord, RecordComparison, ValidationReport, onto_grid,
};
use busdyn_core::{Result, Simulation, simulate};
use busdyn_plot::{Axis, LineChart, Series};
use busdyn_report::{plot_error, write_figure};
use clap::builder::ValueParser;
use clap::error::ErrorKind;
use clap::{Arg, ArgAction, ArgMatches, Args, FromArgMatches};

use crate::args::{ParamsArgs, RoadArgs, RunArgs};
use crate::out::Out;
use crate::parse::{Choice, Float};

/// `busdyn validate`.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    #[command(flatten)]
    pub records: RecordArgs,
    #[command(flatten)]
    pub params: ParamsArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    #[command(flatten)]
    pub run: RunArgs,
    /// Write the comparison (statistics, a_w, both PSDs per record) as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub json: Option<PathBuf>,
    /// Write SVG and PNG overlays of the PSDs and time histories of each record into this
    /// folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
}

/// One measured record as given on the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordArg {
    /// The CSV file.
    pub file: PathBuf,
    /// The column; default: the simulation's column of the quantity.
    pub column: Option<String>,
    /// The sample rate, Hz; default: from the file's `t_s` column.
    pub fs: Option<f64>,
    /// What the record holds.
    pub quantity: MeasuredQuantity,
}

/// The records: each `--measured FILE` with the `--quantity`, `--column` and `--fs` that
/// follow it (up to the next `--measured`). Parsed by hand because the flags pair by position.
#[derive(Debug, Clone, Default)]
pub struct RecordArgs {
    /// The records in the order given.
    pub records: Vec<RecordArg>,
}

const MEASURED: &str = "measured";
const COLUMN: &str = "column";
const FS: &str = "fs";
const QUANTITY: &str = "quantity";

impl Args for RecordArgs {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        let append = |id: &'static str| Arg::new(id).long(id).action(ArgAction::Append);
        cmd.arg(
            append(MEASURED)
                .value_name("FILE")
                .required(true)
                .value_parser(ValueParser::path_buf())
                .help(
                    "A measured record, CSV with a header line (repeatable); the --quantity, \
                     --column and --fs after it belong to it",
                ),
        )
        .arg(
            append(QUANTITY)
                .value_name("Q")
                .value_parser(Choice::<MeasuredQuantity>::new(&MeasuredQuantity::NAMES))
                .help("What the record holds (a vertical acceleration, m/s^2)"),
        )
        .arg(append(COLUMN).value_name("NAME").help(
            "Column of the record's file [default: the simulation's column of the quantity, \
             e.g. acc_driver_m_s2]",
        ))
        .arg(
            append(FS)
                .value_name("HZ")
                .value_parser(Float)
                .help("Sample rate of the record, Hz [default: from a uniform t_s column]"),
        )
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

fn usage_error(kind: ErrorKind, message: String) -> clap::Error {
    clap::Error::raw(
        kind,
        format!(
            "{message}\n(give each record as --measured FILE --quantity Q [--column NAME] [--fs HZ])"
        ),
    )
}

impl FromArgMatches for RecordArgs {
    fn from_arg_matches(m: &ArgMatches) -> std::result::Result<Self, clap::Error> {
        let mut records: Vec<(usize, RecordArg, [bool; 3])> = Vec::new();
        let files = m.get_many::<PathBuf>(MEASURED).into_iter().flatten();
        let at = m.indices_of(MEASURED).into_iter().flatten();
        for (i, f) in at.zip(files) {
            let placeholder = RecordArg {
                file: f.clone(),
                column: None,
                fs: None,
                quantity: MeasuredQuantity::Driver,
            };
            records.push((i, placeholder, [false; 3]));
        }
        // Each companion flag belongs to the closest --measured before it.
        let mut companions: Vec<(usize, &str, Companion)> = Vec::new();
        if let (Some(v), Some(ix)) = (
            m.get_many::<MeasuredQuantity>(QUANTITY),
            m.indices_of(QUANTITY),
        ) {
            companions.extend(
                ix.zip(v)
                    .map(|(i, q)| (i, QUANTITY, Companion::Quantity(*q))),
            );
        }
        if let (Some(v), Some(ix)) = (m.get_many::<String>(COLUMN), m.indices_of(COLUMN)) {
            companions.extend(
                ix.zip(v)
                    .map(|(i, c)| (i, COLUMN, Companion::Column(c.clone()))),
            );
        }
        if let (Some(v), Some(ix)) = (m.get_many::<f64>(FS), m.indices_of(FS)) {
            companions.extend(ix.zip(v).map(|(i, f)| (i, FS, Companion::Fs(*f))));
        }
        for (index, flag, value) in companions {
            let shown = value.shown();
            let Some((_, rec, seen)) = records.iter_mut().rev().find(|(i, _, _)| *i < index) else {
                return Err(usage_error(
                    ErrorKind::ArgumentConflict,
                    format!("--{flag} {shown} comes before any --measured FILE"),
                ));
            };
            let slot = match value {
                Companion::Quantity(_) => 0,
                Companion::Column(_) => 1,
                Companion::Fs(_) => 2,
            };
            if seen[slot] {
                return Err(usage_error(
                    ErrorKind::ArgumentConflict,
                    format!(
                        "record {} has a second --{flag} ({shown})",
                        rec.file.display()
                    ),
                ));
            }
            seen[slot] = true;
            match value {
                Companion::Quantity(q) => rec.quantity = q,
                Companion::Column(c) => rec.column = Some(c),
                Companion::Fs(f) => rec.fs = Some(f),
            }
        }
        if let Some((_, r, _)) = records.iter().find(|(_, _, seen)| !seen[0]) {
            return Err(usage_error(
                ErrorKind::MissingRequiredArgument,
                format!(
                    "record {} has no --quantity (one of {})",
                    r.file.display(),
                    MeasuredQuantity::NAMES.join(", ")
                ),
            ));
        }
        Ok(Self {
            records: records.into_iter().map(|(_, r, _)| r).collect(),
        })
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> std::result::Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

enum Companion {
    Quantity(MeasuredQuantity),
    Column(String),
    Fs(f64),
}

impl Companion {
    fn shown(&self) -> String {
        match self {
            Self::Quantity(q) => q.name().to_string(),
            Self::Column(c) => busdyn_core::error::short_value(c),
            Self::Fs(f) => f.to_string(),
        }
    }
}

/// Run `busdyn validate`.
pub fn run(a: &ValidateArgs, out: &mut Out) -> Result<()> {
    // The figures' names are known now: none may be the JSON file (or one another).
    let figures: Vec<PathBuf> = match &a.plot {
        Some(dir) => a
            .records
            .records
            .iter()
            .enumerate()
            .flat_map(|(k, r)| {
                let stem = format!("record{}_{}", k + 1, r.quantity.name());
                ["psd.svg", "psd.png", "time.svg", "time.png"]
                    .map(|end| dir.join(format!("{stem}_{end}")))
            })
            .collect(),
        None => Vec::new(),
    };
    let outputs: Vec<(&str, &Path)> = a
        .json
        .iter()
        .map(|j| ("--json", j.as_path()))
        .chain(figures.iter().map(|f| ("--plot", f.as_path())))
        .collect();
    io::check_distinct_outputs(&outputs)?;
    let records = a
        .records
        .records
        .iter()
        .map(|r| {
            let column = r.column.as_deref().unwrap_or(r.quantity.column());
            MeasuredRecord::from_csv(&r.file, column, r.fs, r.quantity)
        })
        .collect::<Result<Vec<_>>>()?;
    let params = a.params.load()?;
    let road = a.road.build()?;
    let cfg = a.run.config()?;
    let sim = simulate(&params.into(), &road.profile, &cfg)?;
    let report = ValidationReport::of(&road.describe(), &sim, &records)?;
    if let Some(path) = &a.json {
        io::write_file(path, |w| {
            serde_json::to_writer_pretty(&mut *w, &report)
                .map_err(|e| write_err(path)(e.into()))?;
            writeln!(w).map_err(write_err(path))
        })?;
    }
    let mut written = Vec::new();
    if let Some(dir) = &a.plot {
        if !dir.is_dir() {
            std::fs::create_dir_all(dir).map_err(|e| io::io_error("write", dir, &e))?;
        }
        for (k, (rec, cmp)) in records.iter().zip(&report.records).enumerate() {
            written.extend(plots(dir, k + 1, rec, cmp, &sim)?);
        }
    }
    print(out, &report, &records, &a.records.records)?;
    if let Some(path) = &a.json {
        writeln!(out, "wrote {}", path.display())?;
    }
    for p in written {
        writeln!(out, "wrote {}", p.display())?;
    }
    Ok(())
}

fn print(
    out: &mut Out,
    v: &ValidationReport,
    records: &[MeasuredRecord],
    given: &[RecordArg],
) -> Result<()> {
    let r = &v.run;
    writeln!(
        out,
        "busdyn validate: measured records next to the 6-DoF model (IK-301 parameters unless --params)"
    )?;
    writeln!(out, "road: {}", v.road)?;
    writeln!(
        out,
        "run: {} km/h, {} s, dt {} s ({} Hz), solver {}, initial {}",
        r.speed_kmh,
        r.duration_s,
        r.dt_s,
        v.fs_hz,
        r.solver.kind.resolve(false),
        r.initial.name()
    )?;
    for (k, ((c, rec), arg)) in v.records.iter().zip(records).zip(given).enumerate() {
        writeln!(out)?;
        writeln!(
            out,
            "record {}: {} (vs {}) from {} column `{}`, {} samples at {} Hz",
            k + 1,
            c.quantity.name(),
            c.column,
            c.source,
            arg.column.as_deref().unwrap_or(c.column.as_str()),
            rec.values.len(),
            c.fs_measured_hz
        )?;
        match &c.resampling {
            Some(how) => writeln!(
                out,
                "  resampled from {} Hz to {} Hz by {how}",
                c.fs_measured_hz, c.fs_hz
            )?,
            None => writeln!(out, "  at the run's rate: used sample for sample")?,
        }
        writeln!(
            out,
            "  compared over {} s from t = 0 ({} samples)",
            c.duration_s, c.samples
        )?;
        table(out, c)?;
    }
    Ok(())
}

fn table(out: &mut Out, c: &RecordComparison) -> Result<()> {
    writeln!(
        out,
        "  {:<28} {:>11} {:>11} {:>11}",
        "Table 3 statistic, m/s^2", "measured", "simulated", "sim - meas"
    )?;
    let (m, s, d) = (&c.measured, &c.simulated, &c.difference);
    let rows = [
        ("maximum", m.max, s.max, d.max),
        ("minimum", m.min, s.min, d.min),
        ("mean", m.mean, s.mean, d.mean),
        (
            "dispersion, m^2/s^4",
            m.dispersion,
            s.dispersion,
            d.dispersion,
        ),
        ("standard deviation", m.std, s.std, d.std),
        ("RMS", m.rms, s.rms, d.rms),
    ];
    for (name, a, b, diff) in rows {
        writeln!(out, "  {name:<28} {a:>11.4} {b:>11.4} {diff:>11.4}")?;
    }
    if let (Some(a), Some(b)) = (c.aw_measured_m_s2, c.aw_simulated_m_s2) {
        writeln!(
            out,
            "  {:<28} {a:>11.4} {b:>11.4} {:>11.4}",
            "a_w (ISO 2631-1, Wk)",
            b - a
        )?;
    }
    Ok(())
}

/// Values ≤ 0 cannot sit on a log axis: they become gaps.
fn positive(v: &[f64]) -> Vec<f64> {
    v.iter()
        .map(|&x| if x > 0.0 { x } else { f64::NAN })
        .collect()
}

fn plots(
    dir: &Path,
    k: usize,
    rec: &MeasuredRecord,
    c: &RecordComparison,
    sim: &Simulation,
) -> Result<Vec<PathBuf>> {
    let q = c.quantity.name();
    // The PSD overlay, without the 0 Hz bin (a log axis).
    let f = &c.psd.freq_hz[1..];
    let (pm, ps) = (
        positive(&c.psd.measured[1..]),
        positive(&c.psd.simulated[1..]),
    );
    let fig = LineChart::new(
        format!("Record {k}: {q} acceleration PSD (Welch)"),
        Axis::log10("frequency f [Hz]"),
        Axis::log10("PSD [(m/s^2)^2/Hz]"),
    )
    .series(Series::new("measured", f, &pm))
    .series(Series::new("simulated", f, &ps))
    .draw()
    .map_err(plot_error)?;
    let (a, b) = write_figure(&fig, dir, &format!("record{k}_{q}_psd"))?;
    // The time histories on the run's grid (the record as compared: resampled if it had to be).
    let what = format!("measured record {} ({q})", rec.source);
    let (measured, _) = onto_grid(&what, &rec.values, rec.fs_hz, c.fs_hz, c.samples)?;
    let simulated = sim.response.column(&c.column).unwrap_or_default();
    let t = &sim.response.t_s;
    let fig = LineChart::new(
        format!("Record {k}: {q} vertical acceleration"),
        Axis::linear("time t [s]"),
        Axis::linear("acceleration [m/s^2]"),
    )
    .series(Series::new("measured", t, &measured))
    .series(Series::new("simulated", t, simulated))
    .draw()
    .map_err(plot_error)?;
    let (c2, d2) = write_figure(&fig, dir, &format!("record{k}_{q}_time"))?;
    Ok(vec![a, b, c2, d2])
}
