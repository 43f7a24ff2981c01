//! `busdyn sweep --replicates N`: the sweep on N road realisations per grid point, printed as
//! mean ± 95 % half-width (the core's `Sweep::replicates` does the work; docs/sweeps.md).

use busdyn_core::Result;
use busdyn_core::io::{self, csv_out};
use busdyn_core::sweep::{
    ColumnData, PaperGrid, ReplicateResult, Sweep, SweepControl, SweepSpec, heat_maps,
};

use super::args::SweepArgs;
use super::table::GRID_PRINTED_MAX;
use crate::out::Out;

/// Run the replicated sweep of `spec` and print/write it.
pub fn run(
    spec: &SweepSpec,
    replicates: usize,
    threads: usize,
    road_label: &str,
    a: &SweepArgs,
    out: &mut Out,
) -> Result<()> {
    let points: usize = spec.axes.iter().map(|x| x.len()).product();
    let bar = crate::out::progress_bar(points, "grid points", 1);
    let tick = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let started = std::time::Instant::now();
    let result = Sweep::new(spec)
        .threads(threads)
        .control(SweepControl {
            progress: Some(&tick),
            cancel: Some(crate::interrupt_flag()),
        })
        .replicates(replicates);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let result = result?;
    let secs = started.elapsed().as_secs_f64();
    let runs = points * replicates;
    writeln!(
        out,
        "busdyn sweep: {points} grid points x {replicates} road realisations = {runs} runs on \
         {} thread(s) in {secs:.3} s ({:.0} runs/s)",
        threads.min(runs),
        runs as f64 / secs
    )?;
    let seeds: Vec<String> = result.seeds.iter().take(4).map(u64::to_string).collect();
    writeln!(
        out,
        "road: {road_label}; seeds {}{} (replicate 0 is the road's own seed)",
        seeds.join(", "),
        if result.seeds.len() > 4 { ", ..." } else { "" }
    )?;
    let r = &spec.run;
    writeln!(
        out,
        "run: {} s, dt {} s, solver {}; mean ± 95 % half-width (Student t = {:.3}, {} dof)",
        r.duration_s,
        r.dt_s,
        r.solver.kind.resolve(false),
        result.t_975,
        replicates - 1
    )?;
    writeln!(out)?;
    if let Some(path) = &a.out {
        let comment = format!(
            "busdyn sweep --replicates {replicates}: road: {road_label}; seeds {}",
            result
                .seeds
                .iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(" ")
        );
        io::write_file(path, |w| {
            csv_out::write_table(w, &comment, &result.columns())
        })?;
    }
    match PaperGrid::of(&result.first) {
        Some(g) if g.stiffness.len() <= GRID_PRINTED_MAX && g.damping.len() <= GRID_PRINTED_MAX => {
            print_grids(out, &result, &g)?
        }
        _ => print_rows(out, &result)?,
    }
    if let Some(path) = &a.out {
        writeln!(out, "\nwrote {points} rows to {}", path.display())?;
    }
    if let Some(dir) = &a.plot {
        let maps = busdyn_report::replicate_heat_maps(&result, road_label)?;
        if let Some(why) = maps.skipped {
            writeln!(out, "--plot: {why}; none written")?;
        }
        for f in &maps.figures {
            let (svg, png) = busdyn_report::write_figure(&f.figure, dir, &f.stem)?;
            writeln!(out, "wrote {} and {}", svg.display(), png.display())?;
        }
    }
    Ok(())
}

/// The paper's heat-map grids as mean ± half-width.
fn print_grids(out: &mut Out, r: &ReplicateResult, g: &PaperGrid) -> Result<()> {
    for metric in heat_maps() {
        let figure = metric.paper_figure.unwrap_or("grid");
        writeln!(
            out,
            "{figure} grid - {}, mean ± 95 % half-width: rows stiffness %, columns damping %",
            metric.axis_label
        )?;
        let w = 2 * metric.decimals + 8;
        write!(out, "{:>8}", "")?;
        for d in g.damping {
            write!(out, "  {d:>w$.1}")?;
        }
        writeln!(out)?;
        for (i, s) in g.stiffness.iter().enumerate() {
            write!(out, "{s:>7.1}%")?;
            for j in 0..g.damping.len() {
                let m = r
                    .at(&[i, j])
                    .and_then(|p| p.metric(metric.column))
                    .expect("grid point and metric");
                let cell = format!(
                    "{:.p$} ± {:.p$}",
                    m.mean,
                    m.half_width(),
                    p = metric.decimals
                );
                write!(out, "  {cell:>w$}")?;
            }
            writeln!(out)?;
        }
        writeln!(out)?;
    }
    Ok(())
}

/// One row per grid point: the axis values and the headline metrics as mean ± half-width.
fn print_rows(out: &mut Out, r: &ReplicateResult) -> Result<()> {
    let cols = r.first.columns();
    let axes: Vec<&(String, ColumnData)> = cols
        .iter()
        .filter(|(n, _)| r.first.axes.iter().any(|a| a.column_name() == *n))
        .collect();
    let shown = ["aw_m_s2", "dlc_front", "dlc_rear", "cf_front", "cf_rear"];
    for (n, _) in &axes {
        write!(out, "  {n:>12}")?;
    }
    for n in shown {
        write!(out, "  {n:>19}")?;
    }
    writeln!(out)?;
    let limit = 200;
    for (i, p) in r.points.iter().enumerate().take(limit) {
        for (_, c) in &axes {
            match c {
                ColumnData::Number(v) => write!(out, "  {:>12.5}", v[i])?,
                ColumnData::Text(v) => write!(out, "  {:>12}", v[i])?,
            }
        }
        for n in shown {
            let m = p.metric(n).expect("a swept metric");
            let cell = format!("{:.4} ± {:.4}", m.mean, m.half_width());
            write!(out, "  {cell:>19}")?;
        }
        writeln!(out)?;
    }
    if r.points.len() > limit {
        writeln!(out, "... {} more rows (see --out)", r.points.len() - limit)?;
    }
    Ok(())
}
