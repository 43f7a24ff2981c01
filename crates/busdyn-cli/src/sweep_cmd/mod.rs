//! `busdyn sweep`: the paper's stiffness × damping study by default, any grid with `--vary`.

use busdyn_core::io::{self, csv_out};
use busdyn_core::run_metrics::RunMetrics;
use busdyn_core::sweep::{
    Axis, ColumnData, PaperGrid, Sweep, SweepControl, SweepDigest, SweepMethod, SweepResult,
    SweepSpec, Target, heat_maps,
};
use busdyn_core::{Result, defaults, paper};

use crate::out::Out;

mod args;
mod plots;
mod replicates;
mod spectral;
mod table;

pub use args::SweepArgs;
use table::{GRID_PRINTED_MAX, print_row_table};

/// Run `busdyn sweep`.
pub fn run(a: &SweepArgs, out: &mut Out) -> Result<()> {
    if a.method == SweepMethod::Spectral {
        return spectral::run(a, out);
    }
    let threads = a.grid.threads()?;
    let vehicle = a.params.vehicle()?;
    let road = a.road.build()?;
    let road_label = road.describe();
    let axes = a.grid.axes()?;
    if let Some(dir) = a.plot.as_ref().filter(|d| !d.is_dir()) {
        std::fs::create_dir_all(dir).map_err(|e| io::io_error("write", dir, &e))?;
    }
    let spec = SweepSpec {
        vehicle,
        road: road.sweep_source(),
        run: a.run.config()?,
        axes,
    };
    if let Some(n) = a.replicates {
        return replicates::run(&spec, n, threads, &road_label, a, out);
    }
    let total: usize = spec.axes.iter().map(Axis::len).product();
    let bar = crate::out::progress_bar(total, "cases", 1);
    let tick = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let control = SweepControl {
        progress: Some(&tick),
        cancel: Some(crate::interrupt_flag()),
    };
    let started = std::time::Instant::now();
    // The rows stream into --out chunk by chunk; the digest keeps what the tables and figures
    // need (every case of a grid small enough to print whole), so memory does not grow with
    // the grid.
    let chunk = defaults::SWEEP_CHUNK_CASES;
    let mut digest = SweepDigest::new(&spec.axes, a.plot.is_some());
    let comment = format!("busdyn sweep: road: {road_label}");
    let mut run_all = |mut csv: Option<&mut dyn std::io::Write>| -> Result<()> {
        let mut first = true;
        Sweep::new(&spec)
            .threads(threads)
            .control(control)
            .chunked(chunk, &mut |part| {
                if let Some(w) = csv.as_deref_mut() {
                    let cols = part.columns();
                    if first {
                        csv_out::write_table(w, &comment, &cols)?;
                    } else {
                        csv_out::write_table_rows(w, &cols)?;
                    }
                }
                first = false;
                digest.take(part);
                Ok(())
            })
    };
    // Files before the long tables: a reader that stops early must not cost the files.
    let ran = match &a.out {
        Some(path) => io::write_file(path, |w| run_all(Some(w))),
        None => run_all(None),
    };
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    ran?;
    let secs = started.elapsed().as_secs_f64();
    let result = digest.kept();
    writeln!(
        out,
        "busdyn sweep: {total} cases on {} thread(s) in {secs:.3} s ({:.0} runs/s)",
        threads.min(total),
        total as f64 / secs
    )?;
    let varies = |t: Target| spec.axes.iter().any(|a| a.target == t);
    if varies(Target::Seed) || varies(Target::Class) {
        writeln!(
            out,
            "road: {road_label}; rebuilt per case with the grid's seed/class"
        )?;
    } else {
        writeln!(out, "road: {road_label}")?;
    }
    let r = &spec.run;
    let speed = if varies(Target::Speed) {
        "speed from the grid".to_string()
    } else {
        format!("{} km/h", r.speed_kmh)
    };
    writeln!(
        out,
        "run: {speed}, {} s, dt {} s, solver {}",
        r.duration_s,
        r.dt_s,
        r.solver
            .kind
            .resolve(!spec.vehicle.is_linear() || varies_nonlinear(&spec.axes))
    )?;
    writeln!(out)?;
    if let Some(dir) = &a.plot {
        let maps = busdyn_report::heat_maps_of(
            &spec.axes,
            &|m, c| digest.mapped_value(m, c).unwrap_or(f64::NAN),
            &road_label,
        )?;
        plots::write(&spec, &result, maps, &road_label, dir, out)?;
    }
    match PaperGrid::of(&result) {
        Some(g) => print_paper_study(out, &g)?,
        None => print_rows(out, &result, total)?,
    }
    if let Some(path) = &a.out {
        writeln!(out, "\nwrote {total} rows to {}", path.display())?;
    }
    Ok(())
}

fn varies_nonlinear(axes: &[Axis]) -> bool {
    axes.iter()
        .any(|a| matches!(a.target, Target::Nonlinear(_)))
}

fn comfort_text(m: &RunMetrics) -> (f64, String) {
    m.comfort.as_ref().map_or((f64::NAN, "n/a".into()), |c| {
        (c.aw, c.comfort_label.to_string())
    })
}

fn print_paper_study(out: &mut Out, g: &PaperGrid) -> Result<()> {
    let is_paper = g.is_paper();
    if let Some(sl) = g.slices() {
        let paper_head = |h: &'static str| if is_paper { h } else { "" };
        writeln!(
            out,
            "Table 4 - weighted r.m.s. driver vertical acceleration a_w (Wk) and ISO 2631-1 comfort"
        )?;
        let table4 = [paper::TABLE4_AW_STIFFNESS, paper::TABLE4_AW_DAMPING];
        for s in &sl {
            writeln!(
                out,
                "{:>10}  {:>9}  {:<26}{}",
                s.name,
                "a_w m/s2",
                "comfort",
                paper_head("  paper")
            )?;
            for (k, (v, m)) in s.values.iter().zip(&s.cases).enumerate() {
                let p = if is_paper {
                    format!("  {:.3}", table4[s.paper_index][k])
                } else {
                    String::new()
                };
                let (aw, label) = comfort_text(m);
                writeln!(out, "{v:>9.1}%  {aw:>9.3}  {label:<26}{p}")?;
            }
        }
        writeln!(out)?;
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
            writeln!(out, "{title}")?;
            for s in &sl {
                writeln!(
                    out,
                    "{:>10}  {:>8}  {:>8}{}",
                    s.name,
                    "front",
                    "rear",
                    paper_head("  paper front  paper rear")
                )?;
                for (k, (v, m)) in s.values.iter().zip(&s.cases).enumerate() {
                    let [front, rear] = f(m);
                    let pv = &published[s.paper_index];
                    let p = if is_paper {
                        format!("  {:>11.3}  {:>10.3}", pv[0][k], pv[1][k])
                    } else {
                        String::new()
                    };
                    writeln!(out, "{v:>9.1}%  {front:>8.4}  {rear:>8.4}{p}")?;
                }
            }
            writeln!(out)?;
        }
    }
    if g.stiffness.len() > GRID_PRINTED_MAX || g.damping.len() > GRID_PRINTED_MAX {
        writeln!(
            out,
            "(full grids: {} x {} - see --out and --plot)",
            g.stiffness.len(),
            g.damping.len()
        )?;
        return Ok(());
    }
    for metric in heat_maps() {
        let figure = metric.paper_figure.unwrap_or("grid");
        writeln!(
            out,
            "{figure} grid - {}: rows stiffness %, columns damping %",
            metric.axis_label
        )?;
        write!(out, "{:>8}", "")?;
        for d in g.damping {
            write!(out, "  {d:>7.1}")?;
        }
        writeln!(out)?;
        let z = g.surface(metric.get);
        for (s, row) in g.stiffness.iter().zip(&z) {
            write!(out, "{s:>7.1}%")?;
            for v in row {
                write!(out, "  {v:>7.prec$}", prec = metric.decimals)?;
            }
            writeln!(out)?;
        }
        writeln!(out)?;
    }
    Ok(())
}

/// The headline columns of the first [`ROWS_SHOWN`](busdyn_core::sweep::ROWS_SHOWN) of `n_rows` rows (`r` holds at least those).
fn print_rows(out: &mut Out, r: &SweepResult, n_rows: usize) -> Result<()> {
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
            || busdyn_core::sweep::EVENT_COLUMNS_SHOWN.contains(&n)
    };
    let shown: Vec<&(String, ColumnData)> = cols.iter().filter(|(n, _)| keep(n)).collect();
    print_row_table(out, &shown, n_rows)
}
