//! `busdyn frf`: frequency responses from the road to every output (core `freq::frf`, the exact
//! wheelbase delay on the rear input) as CSV and a magnitude + phase plot on a log frequency
//! axis, with the ISO 2631-1 Wk weighting overlaid on the driver's curve.

use std::path::PathBuf;

use busdyn_core::freq::frf::{DEFAULT_FRF_BAND_HZ, FrfResult};
use busdyn_core::freq::{frf, log_frequencies};
use busdyn_core::io::{self, csv_out};
use busdyn_core::{Result, defaults};
use busdyn_plot::{Axis, LineChart, Series};
use clap::Args;

use crate::args::ParamsArgs;
use crate::out::Out;
use crate::parse::{Float, Int};

/// `busdyn frf`.
#[derive(Args, Debug)]
pub struct FrfArgs {
    #[command(flatten)]
    pub params: ParamsArgs,
    /// Forward speed, km/h (sets the wheelbase delay l/V of the rear input).
    #[arg(long, value_name = "KMH", default_value_t = defaults::SPEED_KMH, value_parser = Float)]
    pub speed: f64,
    /// Lowest frequency, Hz.
    #[arg(long, value_name = "HZ", default_value_t = DEFAULT_FRF_BAND_HZ.0, value_parser = Float)]
    pub f_min: f64,
    /// Highest frequency, Hz.
    #[arg(long, value_name = "HZ", default_value_t = DEFAULT_FRF_BAND_HZ.1, value_parser = Float)]
    pub f_max: f64,
    /// Log-spaced frequencies.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_FRF_BAND_HZ.2, value_parser = Int::<usize>::new(2, 1_000_000))]
    pub points: usize,
    /// Write frequency, |Wk| and magnitude and phase of every output as CSV.
    #[arg(long, short, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Draw magnitude and phase of the driver, body, axle and tyre-load responses, into exactly
    /// this file: SVG for a .svg name, PNG for .png (other names are refused).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Write the core's result as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub json: Option<PathBuf>,
}

/// Run `busdyn frf`.
pub fn run(a: &FrfArgs, out: &mut Out) -> Result<()> {
    let outputs: Vec<(&str, &std::path::Path)> =
        [("--out", &a.out), ("--plot", &a.plot), ("--json", &a.json)]
            .into_iter()
            .filter_map(|(f, p)| p.as_deref().map(|p| (f, p)))
            .collect();
    io::check_distinct_outputs(&outputs)?;
    if let Some(path) = &a.plot {
        busdyn_report::figure_format(path)?;
    }
    let params = a.params.load()?;
    let f = log_frequencies(a.f_min, a.f_max, a.points)?;
    let r = frf(&params, a.speed, &f)?;
    if let Some(path) = &a.out {
        let mut names: Vec<String> = vec!["frequency_hz".into(), "wk_magnitude".into()];
        let mut cols: Vec<&[f64]> = vec![&r.frequency_hz, &r.wk_magnitude];
        for c in &r.outputs {
            names.push(format!("{}_mag", c.name));
            names.push(format!("{}_phase_deg", c.name));
            cols.push(&c.magnitude);
            cols.push(&c.phase_deg);
        }
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let comment = format!(
            "busdyn frf: {} km/h, wheelbase delay {:.4} s; magnitude per m of road elevation",
            r.speed_kmh, r.wheelbase_delay_s
        );
        io::write_file(path, |w| csv_out::write_columns(w, &comment, &names, &cols))?;
    }
    if let Some(path) = &a.plot {
        busdyn_report::write_figure_file(&figure(&r)?, path)?;
    }
    if let Some(path) = &a.json {
        crate::modes_cmd::write_json(path, &r)?;
    }
    print(out, &r)?;
    for (flag, path) in outputs {
        writeln!(out, "wrote {} ({flag})", path.display())?;
    }
    Ok(())
}

const PLOTTED: [&str; 5] = [
    "acc_driver_m_s2",
    "acc_body_m_s2",
    "acc_front_axle_m_s2",
    "acc_rear_axle_m_s2",
    "load_front_tyre_n",
];

fn curve<'a>(r: &'a FrfResult, name: &str) -> Option<&'a busdyn_core::freq::frf::FrfCurve> {
    r.outputs.iter().find(|c| c.name == name)
}

fn figure(r: &FrfResult) -> Result<busdyn_plot::Figure> {
    let title = format!(
        "Transmissibility from the road at {} km/h (rear input delayed {:.3} s)",
        r.speed_kmh, r.wheelbase_delay_s
    );
    let driver = curve(r, "acc_driver_m_s2");
    let weighted: Vec<f64> = driver.map_or(Vec::new(), |d| {
        d.magnitude
            .iter()
            .zip(&r.wk_magnitude)
            .map(|(m, w)| m * w)
            .collect()
    });
    let mut chart = LineChart::new(
        title,
        Axis::log10("frequency [Hz]"),
        Axis::log10("acceleration per road elevation [1/s²]"),
    );
    for name in PLOTTED.iter().take(4) {
        if let Some(c) = curve(r, name) {
            chart = chart.series(Series::new(*name, &r.frequency_hz, &c.magnitude));
        }
    }
    if driver.is_some() {
        chart = chart.series(Series::new(
            "acc_driver x Wk (ISO 2631-1)",
            &r.frequency_hz,
            &weighted,
        ));
    }
    chart = chart.panel(Axis::linear("phase [deg]"));
    for name in PLOTTED.iter().take(4) {
        if let Some(c) = curve(r, name) {
            chart = chart.series(Series::new(*name, &r.frequency_hz, &c.phase_deg));
        }
    }
    chart.draw().map_err(busdyn_report::plot_error)
}

fn print(out: &mut Out, r: &FrfResult) -> Result<()> {
    writeln!(
        out,
        "busdyn frf: {} frequencies {:.3}-{:.1} Hz at {} km/h (wheelbase delay {:.4} s, {} route)",
        r.frequency_hz.len(),
        r.frequency_hz[0],
        r.frequency_hz[r.frequency_hz.len() - 1],
        r.speed_kmh,
        r.wheelbase_delay_s,
        if r.modal { "modal" } else { "direct-solve" }
    )?;
    writeln!(out, "{:<36} {:>12} {:>10}", "output", "peak |H|", "at Hz")?;
    for c in &r.outputs {
        let (k, m) = c
            .magnitude
            .iter()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |acc, (k, &m)| {
                    if m > acc.1 { (k, m) } else { acc }
                },
            );
        writeln!(
            out,
            "{:<36} {:>12.4e} {:>10.3}  {}",
            c.name, m, r.frequency_hz[k], c.unit
        )?;
    }
    Ok(())
}
