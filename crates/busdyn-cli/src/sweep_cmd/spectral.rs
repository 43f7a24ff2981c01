//! `busdyn sweep --method spectral`: the same grid as `busdyn sweep`, each case by the spectral
//! route (core `sweep::run_spectral_sweep`); prints a_w and DLC over a stiffness x damping grid
//! (or the rows), writes every case with `--out`. CF, MTVV and VDV are absent and the output
//! says so.

use busdyn_core::io::{self, csv_out};
use busdyn_core::sweep::{
    Axis, ColumnData, SPECTRAL_METRICS, SpectralSweepResult, SweepControl, SweepSpec, Target,
    run_spectral_sweep,
};
use busdyn_core::{BusdynError, Result};

use super::args::SweepArgs;
use super::table::{GRID_PRINTED_MAX, print_row_table};
use crate::out::Out;

/// Run `busdyn sweep --method spectral`.
pub fn run(a: &SweepArgs, out: &mut Out) -> Result<()> {
    if let Some(n) = a.replicates {
        return Err(BusdynError::invalid(
            "--replicates with --method spectral",
            n.to_string(),
            "no --replicates (the spectral response is the ensemble mean itself, not a sample)",
        ));
    }
    if let Some(dir) = a.plot.as_ref().filter(|d| !d.is_dir()) {
        std::fs::create_dir_all(dir).map_err(|e| io::io_error("write", dir, &e))?;
    }
    let threads = a.grid.threads()?;
    let params = a.params.load()?;
    let road = a.road.build()?;
    let axes = a.grid.axes()?;
    let spec = SweepSpec {
        vehicle: params.into(),
        road: road.sweep_source(),
        run: a.run.config()?,
        axes,
    };
    let total: usize = spec.axes.iter().map(Axis::len).product();
    let bar = crate::out::progress_bar(total, "cases", 1000);
    let tick = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let started = std::time::Instant::now();
    let result = run_spectral_sweep(
        &spec,
        threads,
        SweepControl {
            progress: Some(&tick),
            cancel: Some(crate::interrupt_flag()),
        },
    );
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let r = result?;
    let secs = started.elapsed().as_secs_f64();
    writeln!(
        out,
        "busdyn sweep --method spectral: {total} cases on {} thread(s) in {secs:.3} s ({:.0} cases/s)",
        threads.min(total),
        total as f64 / secs
    )?;
    writeln!(out, "road: {} (bump, if any, left out)", r.road.describe())?;
    let speed = if spec.axes.iter().any(|a| a.target == Target::Speed) {
        "speed from the grid".to_string()
    } else {
        format!("{} km/h", spec.run.speed_kmh)
    };
    writeln!(out, "run: {speed}; stationary response, no time history")?;
    writeln!(out, "absent: {} ({})", r.absent_columns.join(", "), r.note)?;
    writeln!(out)?;
    if let Some(path) = &a.out {
        let comment = format!(
            "busdyn sweep --method spectral: road: {}; absent (time domain only): {}",
            r.road.describe(),
            r.absent_columns.join(" ")
        );
        io::write_file(path, |w| csv_out::write_table(w, &comment, &r.columns()))?;
    }
    if let Some(dir) = &a.plot {
        let maps = busdyn_report::spectral_heat_maps(&r, &r.road.describe())?;
        if let Some(why) = maps.skipped {
            writeln!(out, "--plot: {why}; none written")?;
        }
        for f in &maps.figures {
            let (svg, png) = busdyn_report::write_figure(&f.figure, dir, &f.stem)?;
            writeln!(out, "wrote {} and {}", svg.display(), png.display())?;
        }
    }
    print_grid_or_rows(out, &r)?;
    if let Some(path) = &a.out {
        writeln!(out, "\nwrote {} rows to {}", r.cases.len(), path.display())?;
    }
    Ok(())
}

fn print_grid_or_rows(out: &mut Out, r: &SpectralSweepResult) -> Result<()> {
    let two_numeric = r.axes.len() == 2 && r.axes.iter().all(|a| a.numbers().is_some());
    if two_numeric && r.axes[0].len() <= GRID_PRINTED_MAX && r.axes[1].len() <= GRID_PRINTED_MAX {
        let (x, y) = (&r.axes[0], &r.axes[1]);
        for col in ["aw_m_s2", "dlc_front", "dlc_rear"] {
            let m = SPECTRAL_METRICS
                .iter()
                .find(|m| m.column == col)
                .expect("known column");
            writeln!(
                out,
                "{}: rows {}, columns {}",
                m.axis_label,
                x.column_name(),
                y.column_name()
            )?;
            write!(out, "{:>9}", "")?;
            for j in 0..y.len() {
                write!(out, "  {:>8}", y.value_label(j))?;
            }
            writeln!(out)?;
            for i in 0..x.len() {
                write!(out, "{:>9}", x.value_label(i))?;
                for j in 0..y.len() {
                    let c = r.at(&[i, j]).expect("in grid");
                    write!(out, "  {:>8.prec$}", (m.get)(&c.result), prec = m.decimals)?;
                }
                writeln!(out)?;
            }
            writeln!(out)?;
        }
        return Ok(());
    }
    if two_numeric {
        writeln!(
            out,
            "(full grid {} x {} - see --out)",
            r.axes[0].len(),
            r.axes[1].len()
        )?;
        return Ok(());
    }
    let cols = r.columns();
    let keep = |n: &str| {
        r.axes.iter().any(|a| a.column_name() == n)
            || ["aw_m_s2", "comfort", "dlc_front", "dlc_rear"].contains(&n)
    };
    let shown: Vec<&(String, ColumnData)> = cols.iter().filter(|(n, _)| keep(n)).collect();
    print_row_table(out, &shown, r.cases.len())
}
