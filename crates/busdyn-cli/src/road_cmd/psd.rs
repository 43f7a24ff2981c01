//! `busdyn road psd`: the displacement PSD of a road (core `RoadPsd`) as CSV, as a table of
//! one-third-octave bands with the ISO 8608 fit, and as the log-log picture over the class
//! bands that road engineers know from ISO 8608.

use std::path::PathBuf;

use busdyn_core::Result;
use busdyn_core::io::{self, csv_out};
use busdyn_core::road::{N0, RoadClass, RoadPsd};
use busdyn_plot::{Axis, Band, LineChart, Series};
use clap::Args;

use crate::args::RoadArgs;
use crate::out::Out;

/// `busdyn road psd`.
#[derive(Args, Debug)]
pub struct PsdArgs {
    /// Profile file, CSV or ERD (told apart by content); default: the road the options below
    /// describe (the default road without any).
    #[arg(value_name = "FILE", conflicts_with_all = ["road", "class", "gd_n0"])]
    pub file: Option<PathBuf>,
    #[command(flatten)]
    pub road: RoadArgs,
    /// Write the Welch PSD (and the fitted ISO 8608 line) as CSV.
    #[arg(long, short, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Draw the PSD over the ISO 8608 class bands (log-log): SVG for a .svg name, PNG for .png
    /// (other names are refused).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

/// Run `busdyn road psd`.
pub fn run(a: &PsdArgs, out: &mut Out) -> Result<()> {
    let outputs: Vec<(&str, &std::path::Path)> = [("--out", &a.out), ("--plot", &a.plot)]
        .into_iter()
        .filter_map(|(f, p)| p.as_deref().map(|p| (f, p)))
        .collect();
    io::check_distinct_outputs(&outputs)?;
    if let Some(path) = &a.plot {
        busdyn_report::figure_format(path)?;
    }
    let road = super::road_of(&a.file, &a.road)?;
    let (p, note) = road.profile.on_uniform_grid()?;
    let psd = RoadPsd::of_profile(&p)?;
    let label = road.describe();
    if let Some(path) = &a.out {
        let mut names = vec!["n_cycles_m", "psd_m3"];
        let mut cols: Vec<&[f64]> = vec![&psd.n_cycles_m, &psd.psd_m3];
        let fitted: Vec<f64>;
        if let Some(f) = &psd.fit {
            fitted = psd.n_cycles_m.iter().map(|&n| f.psd(n)).collect();
            names.push("fit_psd_m3");
            cols.push(&fitted);
        }
        let comment = format!(
            "busdyn road psd: {label}; Welch, {} Hann segments of {} m, linear detrend",
            psd.segments, psd.segment_m
        );
        io::write_file(path, |w| csv_out::write_columns(w, &comment, &names, &cols))?;
    }
    if let Some(path) = &a.plot {
        busdyn_report::write_figure_file(&figure(&psd)?, path)?;
    }
    print(out, &psd, &label, note.as_deref())?;
    for (flag, path) in outputs {
        writeln!(out, "wrote {} ({flag})", path.display())?;
    }
    Ok(())
}

/// Gd(n0) that a PSD value at `n` has on the class table's w = 2 line.
fn at_w2(n: f64, g: f64) -> f64 {
    g * (n / N0).powi(2)
}

fn print(out: &mut Out, psd: &RoadPsd, label: &str, note: Option<&str>) -> Result<()> {
    writeln!(out, "busdyn road psd: {label}")?;
    if let Some(n) = note {
        writeln!(out, "note: {n}")?;
    }
    writeln!(
        out,
        "Welch: {} half-overlapping Hann segments of {} m, linear detrend; {} bins, {:.4}-{:.4} cycles/m",
        psd.segments,
        psd.segment_m,
        psd.n_cycles_m.len(),
        psd.plot_n_cycles_m[0],
        psd.plot_n_cycles_m[1]
    )?;
    writeln!(out)?;
    writeln!(out, "one-third-octave bands (ISO 8608)")?;
    writeln!(
        out,
        "{:>12} {:>12} {:>14} {:>6} {:>7}",
        "n cycles/m", "Gd(n) m^3", "Gd(n)(n/n0)^2", "class", "in fit"
    )?;
    for (k, (&n, &g)) in psd.band_n_cycles_m.iter().zip(&psd.band_psd_m3).enumerate() {
        let g2 = at_w2(n, g);
        let class = if g2 > 0.0 {
            RoadClass::classify(g2).to_string()
        } else {
            "-".to_string()
        };
        writeln!(
            out,
            "{n:>12.4} {g:>12.3e} {g2:>14.3e} {class:>6} {:>7}",
            if psd.band_in_fit[k] { "yes" } else { "" }
        )?;
    }
    writeln!(out)?;
    match (&psd.fit, &psd.note) {
        (Some(f), _) => {
            let [lo, hi] = f.band_cycles_m;
            writeln!(
                out,
                "ISO 8608 fit over {lo:.3}-{hi:.3} cycles/m ({} bands): Gd(n0) = {:.3e} m^3, w = {:.2} -> class {}",
                f.n_bands, f.gd_n0_m3, f.waviness, f.class
            )?;
            writeln!(
                out,
                "at the class table's w = 2: Gd(n0) = {:.3e} m^3 -> class {}",
                f.gd_n0_w2_m3, f.class_w2
            )?;
        }
        (None, Some(n)) => writeln!(out, "{n}")?,
        (None, None) => writeln!(out, "no ISO 8608 fit")?,
    }
    Ok(())
}

/// Values ≤ 0 cannot sit on a log axis: they become gaps.
fn positive(v: &[f64]) -> Vec<f64> {
    v.iter()
        .map(|&x| if x > 0.0 { x } else { f64::NAN })
        .collect()
}

/// The classes to shade: those the band means fall in at w = 2, and one either side.
fn shown_classes(psd: &RoadPsd) -> std::ops::RangeInclusive<usize> {
    let idx: Vec<usize> = psd
        .band_n_cycles_m
        .iter()
        .zip(&psd.band_psd_m3)
        .filter(|(_, g)| **g > 0.0)
        .map(|(&n, &g)| RoadClass::classify(at_w2(n, g)) as usize)
        .collect();
    let lo = idx.iter().min().copied().unwrap_or(0).saturating_sub(1);
    let hi = (idx.iter().max().copied().unwrap_or(0) + 1).min(RoadClass::ALL.len() - 1);
    lo..=hi
}

fn figure(psd: &RoadPsd) -> Result<busdyn_plot::Figure> {
    let ends = psd.plot_n_cycles_m;
    let welch = positive(&psd.psd_m3);
    let bands = positive(&psd.band_psd_m3);
    // Open-ended classes (A below, H above) are drawn a factor 4 wide, as the others are.
    let limits: Vec<(String, [f64; 2], [f64; 2])> = psd.class_bands[shown_classes(psd)]
        .iter()
        .map(|b| {
            let line = |gd: f64| ends.map(|n| gd * (n / N0).powi(-2));
            let mean = b.class.gd_n0();
            (
                b.class.to_string(),
                b.lower_m3.unwrap_or_else(|| line(mean / 2.0)),
                b.upper_m3.unwrap_or_else(|| line(mean * 2.0)),
            )
        })
        .collect();
    // The y range of the classes shown (and of the data above them): a profile's spectrum
    // beyond its generated or filtered band falls by many decades and would flatten the rest.
    let lowest = limits
        .iter()
        .map(|(_, lo, _)| lo[1])
        .fold(f64::INFINITY, f64::min);
    let highest = limits
        .iter()
        .map(|(_, _, hi)| hi[0])
        .chain(bands.iter().copied().filter(|v| v.is_finite()))
        .fold(0.0, f64::max);
    // The fitted line where it was fitted.
    let fit: Vec<f64> = psd
        .fit_psd_m3
        .iter()
        .zip(&psd.band_in_fit)
        .map(|(&g, &inside)| if inside { g } else { f64::NAN })
        .collect();
    let mut chart = LineChart::new(
        "Road profile PSD over the ISO 8608 classes (limits at w = 2)",
        Axis::log10("spatial frequency n [cycles/m]"),
        Axis::log10("displacement PSD Gd(n) [m^3]").range(lowest / 10.0, highest * 2.0),
    );
    for (name, lo, hi) in &limits {
        chart = chart.band(Band::new(name.as_str(), &ends, lo, hi));
    }
    chart = chart
        .series(Series::new("Welch PSD", &psd.n_cycles_m, &welch))
        .series(Series::new(
            "one-third-octave bands",
            &psd.band_n_cycles_m,
            &bands,
        ));
    if psd.fit.is_some() {
        chart = chart.series(Series::new("ISO 8608 fit", &psd.band_n_cycles_m, &fit));
    }
    chart.draw().map_err(busdyn_report::plot_error)
}
