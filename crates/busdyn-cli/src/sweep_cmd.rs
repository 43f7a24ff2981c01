//! `busdyn sweep`: the paper's stiffness × damping study by default, any grid with `--vary`.

use std::io::IsTerminal;
use std::path::PathBuf;

use busdyn_core::assessment::RunMetrics;
use busdyn_core::paper;
use busdyn_core::sweep::{
    Axis, ColumnData, RoadSource, RoadSpec, SweepResult, SweepSpec, Target, ValueMode, paper_axes,
    run_sweep,
};
use busdyn_core::{BusdynError, Result};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use crate::output::write_atomically;
use crate::road_args::RoadArgs;
use crate::simulate_cmd::{ParamsArgs, RunArgs};

/// `busdyn sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    pub params: ParamsArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    #[command(flatten)]
    pub run: RunArgs,
    /// Worker threads (default: all cores).
    #[arg(long, short = 'j', value_name = "N")]
    pub threads: Option<usize>,
    /// Grid points per axis of the paper's study, from -50 % to +50 % (5: the paper's tables).
    #[arg(long, value_name = "N", default_value_t = 5, conflicts_with = "vary")]
    pub steps: usize,
    /// A grid axis NAME=VALUES (repeatable; replaces the paper's study). NAME: stiffness, damping,
    /// any parameter (c_fa, b_ra, ...), speed_kmh, seed, class. VALUES: -50,0,50 or -50:50:5
    /// (per cent by default; `scale:` factors, `abs:` SI values), class letters A,B,C.
    #[arg(long, value_name = "NAME=VALUES")]
    pub vary: Vec<String>,
    /// Write every case as a CSV row.
    #[arg(long, short, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Write SVG and PNG heat maps of a_w, DLC and CF into this folder (2-axis grids).
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
}

/// Run `busdyn sweep`.
pub fn run(a: &SweepArgs) -> Result<()> {
    let threads = match a.threads {
        Some(0) => return Err(BusdynError::invalid("--threads", 0, "at least 1")),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let params = a.params.load()?;
    a.road.check_applicable()?;
    let road_label;
    let road = if a.road.is_default() {
        road_label = busdyn_core::road::DEFAULT_ROAD_LABEL.to_string();
        RoadSource::Synthetic(RoadSpec::default_road())
    } else {
        let p = a.road.build()?;
        road_label = p.describe();
        match a.road.synthetic_spec()? {
            Some(spec) => RoadSource::Synthetic(spec),
            None => RoadSource::Fixed(p),
        }
    };
    let axes = if a.vary.is_empty() {
        paper_axes(a.steps)?
    } else {
        a.vary
            .iter()
            .map(|s| Axis::parse(s))
            .collect::<Result<Vec<_>>>()?
    };
    if let Some(dir) = a.plot.as_ref().filter(|d| !d.is_dir()) {
        std::fs::create_dir_all(dir).map_err(|e| BusdynError::Io {
            action: "write".into(),
            file: dir.display().to_string(),
            message: e.to_string(),
        })?;
    }
    let spec = SweepSpec {
        params,
        road,
        run: a.run.config()?,
        axes,
    };
    let total: usize = spec.axes.iter().map(Axis::len).product();
    let bar = if std::io::stderr().is_terminal() && total > 1 {
        let b = ProgressBar::new(total as u64);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} cases {per_sec} eta {eta}")
                .expect("valid template"),
        );
        Some(b)
    } else {
        None
    };
    let tick = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let started = std::time::Instant::now();
    let result = run_sweep(&spec, threads, Some(&tick))?;
    let secs = started.elapsed().as_secs_f64();
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    println!(
        "busdyn sweep: {total} cases on {threads} thread(s) in {secs:.3} s ({:.0} runs/s)",
        total as f64 / secs
    );
    let varies = |t: Target| spec.axes.iter().any(|a| a.target == t);
    if varies(Target::Seed) || varies(Target::Class) {
        println!("road: {road_label}; rebuilt per case with the grid's seed/class");
    } else {
        println!("road: {road_label}");
    }
    let r = &spec.run;
    let speed = if varies(Target::Speed) {
        "speed from the grid".to_string()
    } else {
        format!("{} km/h", r.speed_kmh)
    };
    println!(
        "run: {speed}, {} s, dt {} s, solver {}",
        r.duration_s, r.dt_s, r.solver.kind
    );
    println!();
    match paper_grid(&result) {
        Some(g) => print_paper_study(&g),
        None => print_rows(&result),
    }
    if let Some(path) = &a.out {
        write_atomically(
            path,
            &result_csv(&result, &format!("busdyn sweep: road: {road_label}")),
        )?;
        println!("\nwrote {} rows to {}", result.cases.len(), path.display());
    }
    if let Some(dir) = &a.plot {
        crate::sweep_plots::write(&result, dir)?;
    }
    Ok(())
}

/// A 2-axis stiffness × damping per-cent grid (the paper's study, any resolution).
pub struct PaperGrid<'a> {
    /// The result.
    pub result: &'a SweepResult,
    /// Stiffness changes, %.
    pub stiffness: &'a [f64],
    /// Damping changes, %.
    pub damping: &'a [f64],
}

impl PaperGrid<'_> {
    /// Value of `f` at stiffness index i and damping index j.
    pub fn value(&self, i: usize, j: usize, f: fn(&RunMetrics) -> f64) -> f64 {
        f(&self.result.at(&[i, j]).expect("in grid").metrics)
    }
}

/// The result as the paper's grid, if its axes are stiffness then damping in per cent.
pub fn paper_grid(r: &SweepResult) -> Option<PaperGrid<'_>> {
    match r.axes.as_slice() {
        [s, d]
            if s.name == "stiffness"
                && d.name == "damping"
                && s.mode == ValueMode::Percent
                && d.mode == ValueMode::Percent =>
        {
            Some(PaperGrid {
                result: r,
                stiffness: &s.values,
                damping: &d.values,
            })
        }
        _ => None,
    }
}

fn nominal_index(v: &[f64]) -> Option<usize> {
    v.iter().position(|x| x.abs() < 1e-9)
}

/// One axis of the paper's grid varied at the other's nominal value (its one-at-a-time tables).
struct Slice<'a> {
    name: &'static str,
    values: &'a [f64],
    cases: Vec<&'a RunMetrics>,
    /// Index of this slice in the paper's tables (0 stiffness, 1 damping).
    paper: usize,
}

fn slices<'a>(g: &PaperGrid<'a>, i0: usize, j0: usize) -> [Slice<'a>; 2] {
    let at = |i: usize, j: usize| &g.result.at(&[i, j]).expect("in grid").metrics;
    [
        Slice {
            name: "stiffness",
            values: g.stiffness,
            cases: (0..g.stiffness.len()).map(|i| at(i, j0)).collect(),
            paper: 0,
        },
        Slice {
            name: "damping",
            values: g.damping,
            cases: (0..g.damping.len()).map(|j| at(i0, j)).collect(),
            paper: 1,
        },
    ]
}

fn print_paper_study(g: &PaperGrid) {
    let is_paper = g.stiffness == paper::STEPS_PCT && g.damping == paper::STEPS_PCT;
    if let (Some(i0), Some(j0)) = (nominal_index(g.stiffness), nominal_index(g.damping)) {
        let sl = slices(g, i0, j0);
        let paper_head = |h: &'static str| if is_paper { h } else { "" };
        println!(
            "Table 4 - weighted r.m.s. driver vertical acceleration a_w (Wk) and ISO 2631-1 comfort"
        );
        let table4 = [paper::TABLE4_AW_STIFFNESS, paper::TABLE4_AW_DAMPING];
        for s in &sl {
            println!(
                "{:>10}  {:>9}  {:<26}{}",
                s.name,
                "a_w m/s2",
                "comfort",
                paper_head("  paper")
            );
            for (k, (v, m)) in s.values.iter().zip(&s.cases).enumerate() {
                let p = if is_paper {
                    format!("  {:.3}", table4[s.paper][k])
                } else {
                    String::new()
                };
                println!(
                    "{v:>9.1}%  {:>9.3}  {:<26}{p}",
                    m.comfort.aw,
                    m.comfort.comfort_label.to_string()
                );
            }
        }
        println!();
        type Pair = fn(&RunMetrics) -> [f64; 2];
        // Published [stiffness, damping] slices, each [front, rear] over the five steps.
        type Published = [[[f64; 5]; 2]; 2];
        let tables: [(&str, Pair, Published); 2] = [
            (
                "Table 6 - dynamic load coefficient DLC = std(Z)/Z_st",
                |m| [m.front_axle_load.dlc, m.rear_axle_load.dlc],
                [paper::TABLE6_DLC_STIFFNESS, paper::TABLE6_DLC_DAMPING],
            ),
            (
                "Table 7 - crest factor CF = max(Z)/Z_st",
                |m| {
                    [
                        m.front_axle_load.crest_factor,
                        m.rear_axle_load.crest_factor,
                    ]
                },
                [paper::TABLE7_CF_STIFFNESS, paper::TABLE7_CF_DAMPING],
            ),
        ];
        for (title, f, published) in tables {
            println!("{title}");
            for s in &sl {
                println!(
                    "{:>10}  {:>8}  {:>8}{}",
                    s.name,
                    "front",
                    "rear",
                    paper_head("  paper front  paper rear")
                );
                for (k, (v, m)) in s.values.iter().zip(&s.cases).enumerate() {
                    let [front, rear] = f(m);
                    let pv = &published[s.paper];
                    let p = if is_paper {
                        format!("  {:>11.3}  {:>10.3}", pv[0][k], pv[1][k])
                    } else {
                        String::new()
                    };
                    println!("{v:>9.1}%  {front:>8.4}  {rear:>8.4}{p}");
                }
            }
            println!();
        }
    }
    type F = fn(&RunMetrics) -> f64;
    let grids: [(&str, F, usize); 5] = [
        ("Fig. 9 grid - a_w (m/s2)", |m| m.comfort.aw, 3),
        ("Fig. 12a grid - DLC front", |m| m.front_axle_load.dlc, 4),
        ("Fig. 12b grid - DLC rear", |m| m.rear_axle_load.dlc, 4),
        (
            "Fig. 13a grid - CF front",
            |m| m.front_axle_load.crest_factor,
            3,
        ),
        (
            "Fig. 13b grid - CF rear",
            |m| m.rear_axle_load.crest_factor,
            3,
        ),
    ];
    if g.stiffness.len() > 11 || g.damping.len() > 11 {
        println!(
            "(full grids: {} x {} - see --out and --plot)",
            g.stiffness.len(),
            g.damping.len()
        );
        return;
    }
    for (title, f, prec) in grids {
        println!("{title}: rows stiffness %, columns damping %");
        print!("{:>8}", "");
        for d in g.damping {
            print!("  {:>7.1}", d);
        }
        println!();
        for (i, s) in g.stiffness.iter().enumerate() {
            print!("{:>7.1}%", s);
            for j in 0..g.damping.len() {
                print!("  {:>7.prec$}", g.value(i, j, f));
            }
            println!();
        }
        println!();
    }
}

fn print_rows(r: &SweepResult) {
    let cols = r.columns();
    let keep = |n: &str| {
        r.axes.iter().any(|a| a.column_name() == n)
            || [
                "aw_m_s2",
                "comfort",
                "dlc_front",
                "dlc_rear",
                "cf_front",
                "cf_rear",
            ]
            .contains(&n)
    };
    let shown: Vec<&(String, ColumnData)> = cols.iter().filter(|(n, _)| keep(n)).collect();
    // Text columns (comfort labels, classes) as wide as their longest entry.
    let width = |(n, c): &(String, ColumnData)| match c {
        ColumnData::Number(_) => 12.max(n.len()),
        ColumnData::Text(v) => v
            .iter()
            .map(String::len)
            .chain([n.len()])
            .max()
            .unwrap_or(0),
    };
    for col in &shown {
        print!("  {:>w$}", col.0, w = width(col));
    }
    println!();
    let limit = 200;
    for i in 0..r.cases.len().min(limit) {
        for col in &shown {
            let w = width(col);
            match &col.1 {
                ColumnData::Number(v) => print!("  {:>w$.5}", v[i]),
                ColumnData::Text(v) => print!("  {:>w$}", v[i]),
            }
        }
        println!();
    }
    if r.cases.len() > limit {
        println!("... {} more rows (see --out)", r.cases.len() - limit);
    }
}

/// Every case as CSV: one header with unit-bearing names, one row per case.
pub fn result_csv(r: &SweepResult, comment: &str) -> Vec<u8> {
    let cols = r.columns();
    let mut w = csv::Writer::from_writer(crate::output::comment_line(comment));
    w.write_record(cols.iter().map(|(n, _)| n.as_str()))
        .expect("in-memory write");
    for i in 0..r.cases.len() {
        let row: Vec<String> = cols
            .iter()
            .map(|(_, c)| match c {
                ColumnData::Number(v) => format!("{:e}", v[i]),
                ColumnData::Text(v) => v[i].clone(),
            })
            .collect();
        w.write_record(&row).expect("in-memory write");
    }
    w.into_inner().expect("in-memory buffer")
}
