//! `busdyn recommend`: the design recommendation over a stiffness x damping grid (default: the
//! paper's ±50 % on the default road), from time-domain or spectral sweeps (core
//! `recommend::recommend`): the Pareto front for comfort (a_w) and road load (DLC and, in the
//! time domain, CF per axle), each design's ISO 2631-1 label and EU road-friendly verdict, the
//! design chosen under the stated rule, a plain-language summary and an SVG of the front.

use std::path::PathBuf;

use busdyn_core::recommend::{RecommendConfig, RecommendRule, Recommendation, recommend};
use busdyn_core::sweep::{Sweep, SweepControl, SweepMethod, SweepSpec, run_spectral_sweep};
use busdyn_core::{BusdynError, Result};
use busdyn_plot::{Axis as PlotAxis, Scatter};
use clap::Args;
use serde::Serialize;

use crate::args::{GridArgs, ParamsArgs, RoadArgs, RunArgs};
use crate::out::Out;
use crate::parse::{Choice, Float};

/// `busdyn recommend`.
#[derive(Args, Debug)]
pub struct RecommendArgs {
    #[command(flatten)]
    pub params: ParamsArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    #[command(flatten)]
    pub run: RunArgs,
    /// time: time-domain sweep (a_w, DLC and CF); spectral: the stationary response to the
    /// road's ISO 8608 spectrum (a_w, DLC; no CF), much faster.
    #[arg(long, default_value_t = SweepMethod::default(), value_parser = Choice::<SweepMethod>::new(&SweepMethod::NAMES))]
    pub method: SweepMethod,
    #[command(flatten)]
    pub grid: GridArgs,
    /// The rule's tolerance: designs whose DLC on each axle is within this many per cent of
    /// that axle's lowest DLC qualify.
    #[arg(long, value_name = "PCT", default_value_t = RecommendRule::default().dlc_tolerance_pct, value_parser = Float)]
    pub dlc_tolerance: f64,
    /// Let designs that miss the EU road-friendly criteria be recommended.
    #[arg(long)]
    pub allow_not_road_friendly: bool,
    /// Add r.m.s. suspension travel to the objectives (spectral method).
    #[arg(long)]
    pub travel: bool,
    /// Write the recommendation (every design, the front, the choice, the summary) as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub json: Option<PathBuf>,
    /// Draw a_w against DLC (the larger axle's) with the Pareto front and the choice, into
    /// exactly this file: SVG for a .svg name, PNG for .png (other names are refused).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

/// What `--json` writes (and Python's `busdyn.recommend()` returns).
#[derive(Debug, Serialize)]
pub struct RecommendReport<'a> {
    /// Time-domain or spectral.
    pub method: SweepMethod,
    /// The road used.
    pub road: String,
    /// The recommendation.
    #[serde(flatten)]
    pub recommendation: &'a Recommendation,
}

/// Run `busdyn recommend`.
pub fn run(a: &RecommendArgs, out: &mut Out) -> Result<()> {
    let outputs: Vec<(&str, &std::path::Path)> = [("--json", &a.json), ("--plot", &a.plot)]
        .into_iter()
        .filter_map(|(f, p)| p.as_deref().map(|p| (f, p)))
        .collect();
    busdyn_core::io::check_distinct_outputs(&outputs)?;
    if let Some(path) = &a.plot {
        busdyn_report::figure_format(path)?;
    }
    if a.travel && a.method == SweepMethod::Time {
        return Err(BusdynError::invalid(
            "--travel",
            "with --method time",
            "--method spectral (the time-domain sweep reports no suspension travel)",
        ));
    }
    let threads = a.grid.threads()?;
    let road = a.road.build()?;
    let axes = a.grid.axes()?;
    let spec = SweepSpec {
        vehicle: a.params.load()?.into(),
        road: road.sweep_source(),
        run: a.run.config()?,
        axes,
    };
    let control = SweepControl {
        progress: None,
        cancel: Some(crate::interrupt_flag()),
    };
    let (points, road_label) = match a.method {
        SweepMethod::Time => {
            let r = Sweep::new(&spec).threads(threads).control(control).run()?;
            (r.design_points()?, road.describe())
        }
        SweepMethod::Spectral => {
            let r = run_spectral_sweep(&spec, threads, control)?;
            (r.design_points()?, r.road.describe())
        }
    };
    let config = RecommendConfig {
        rule: RecommendRule {
            dlc_tolerance_pct: a.dlc_tolerance,
            require_road_friendly: !a.allow_not_road_friendly,
        },
        include_travel: a.travel,
    };
    let rec = recommend(&points, &config)?;
    let report = RecommendReport {
        method: a.method,
        road: road_label,
        recommendation: &rec,
    };
    if let Some(path) = &a.json {
        crate::modes_cmd::write_json(path, &report)?;
    }
    if let Some(path) = &a.plot {
        busdyn_report::write_figure_file(&figure(&rec, a.method)?, path)?;
    }
    print(out, &report)?;
    for (flag, path) in outputs {
        writeln!(out, "wrote {} ({flag})", path.display())?;
    }
    Ok(())
}

fn short(d: &busdyn_core::recommend::DesignAssessment) -> String {
    d.point
        .coords
        .iter()
        .map(|c| format!("{:+}", c.value))
        .collect::<Vec<_>>()
        .join("/")
}

fn figure(r: &Recommendation, method: SweepMethod) -> Result<busdyn_plot::Figure> {
    let aw: Vec<f64> = r.designs.iter().map(|d| d.point.aw_m_s2).collect();
    let dlc: Vec<f64> = r
        .designs
        .iter()
        .map(|d| d.point.dlc_front.max(d.point.dlc_rear))
        .collect();
    let axes: Vec<String> = r
        .designs
        .first()
        .map(|d| d.point.coords.iter().map(|c| c.name.clone()).collect())
        .unwrap_or_default();
    let mut s = Scatter::new(
        format!(
            "Comfort against road load ({method} domain; labels: {})",
            axes.join("/")
        ),
        PlotAxis::linear("a_w [m/s²]"),
        PlotAxis::linear("DLC, larger axle [-]"),
        &aw,
        &dlc,
    )
    .front(&r.front, "Pareto-optimal");
    if let Some(c) = r.choice {
        s = s.recommend(c, format!("recommended {}", short(&r.designs[c])));
    }
    for &i in r.front.iter().take(12) {
        if Some(i) != r.choice {
            s = s.label(i, short(&r.designs[i]));
        }
    }
    s.draw().map_err(busdyn_report::plot_error)
}

fn print(out: &mut Out, rep: &RecommendReport<'_>) -> Result<()> {
    let r = rep.recommendation;
    writeln!(
        out,
        "busdyn recommend: {} designs, {} domain; road: {}",
        r.designs.len(),
        rep.method,
        rep.road
    )?;
    writeln!(out, "objectives (minimised): {}", r.objectives.join(", "))?;
    writeln!(out, "rule: {}", r.rule)?;
    writeln!(out)?;
    let names: Vec<String> = r
        .designs
        .first()
        .map(|d| d.point.coords.iter().map(|c| c.name.clone()).collect())
        .unwrap_or_default();
    let has_cf = r.objectives.iter().any(|o| o == "cf_front");
    write!(out, "Pareto front (by a_w):")?;
    writeln!(out)?;
    for n in &names {
        write!(out, "{n:>14}")?;
    }
    write!(
        out,
        "  {:>8} {:<26} {:>8} {:>8}",
        "a_w", "comfort", "DLC f", "DLC r"
    )?;
    if has_cf {
        write!(out, " {:>7} {:>7}", "CF f", "CF r")?;
    }
    writeln!(out, "  {:>9} {:>7}  road-friendly", "bounce Hz", "zeta %")?;
    for &i in &r.front {
        let d = &r.designs[i];
        for c in &d.point.coords {
            write!(out, "{:>14}", c.value)?;
        }
        write!(
            out,
            "  {:>8.3} {:<26} {:>8.4} {:>8.4}",
            d.point.aw_m_s2,
            d.point.comfort.map_or("", |c| c.as_str()),
            d.point.dlc_front,
            d.point.dlc_rear
        )?;
        if has_cf {
            write!(
                out,
                " {:>7.3} {:>7.3}",
                d.point.cf_front.unwrap_or(f64::NAN),
                d.point.cf_rear.unwrap_or(f64::NAN)
            )?;
        }
        writeln!(
            out,
            "  {:>9.3} {:>7.1}  {}{}",
            d.road_friendly.body_bounce_hz,
            100.0 * d.road_friendly.body_bounce_damping_ratio,
            if d.road_friendly.road_friendly {
                "yes"
            } else {
                "no"
            },
            if Some(i) == r.choice {
                "  <- recommended"
            } else {
                ""
            }
        )?;
    }
    writeln!(out)?;
    // One sentence a paragraph line, wrapped (a sentence ends at ". " before a capital).
    let mut sentence = String::new();
    let words: Vec<&str> = r.summary.split_whitespace().collect();
    for (k, w) in words.iter().enumerate() {
        if !sentence.is_empty() {
            sentence.push(' ');
        }
        sentence.push_str(w);
        let next_capital = words
            .get(k + 1)
            .is_none_or(|n| n.starts_with(|c: char| c.is_ascii_uppercase()));
        if w.ends_with('.') && next_capital {
            for line in wrap(&sentence, 100) {
                writeln!(out, "{line}")?;
            }
            sentence.clear();
        }
    }
    for line in wrap(&sentence, 100) {
        writeln!(out, "{line}")?;
    }
    Ok(())
}

/// `text` broken into lines of at most `width` characters at spaces.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.len() + 1 + word.len() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}
