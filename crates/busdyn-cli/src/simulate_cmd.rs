//! `busdyn simulate` and `busdyn params`.

use std::io::Write;
use std::path::PathBuf;

use busdyn_core::io::{self, csv_out, write_err};
use busdyn_core::metrics::psd::{WelchConfig, welch};
use busdyn_core::metrics::stats::SignalStats;
use busdyn_core::run::NonlinearSummary;
use busdyn_core::run::Simulation;
use busdyn_core::run_metrics::RunMetrics;
use busdyn_core::{Result, simulate};
use clap::Args;

use crate::args::{ParamsArgs, RoadArgs, RunArgs};
use crate::out::Out;

/// `busdyn simulate`.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub params: ParamsArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    #[command(flatten)]
    pub run: RunArgs,
    /// Write every time history to this CSV file.
    #[arg(long, short, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Print the effective parameters before the summary.
    #[arg(long)]
    pub print_params: bool,
    /// Write the run's metrics (comfort, Table 3 statistics, road load) as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub metrics_json: Option<PathBuf>,
    /// Write Welch PSDs (MATLAB pwelch defaults) of the driver acceleration and the dynamic
    /// axle loads as CSV.
    #[arg(long, value_name = "FILE.csv")]
    pub psd: Option<PathBuf>,
    /// Write the run's figures into this folder, SVG and PNG each: accelerations, tyre loads,
    /// seat contact force, PSDs of the driver acceleration and axle loads, the road under the
    /// wheels (see docs/plots.md).
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
}

impl SimulateArgs {
    fn outputs(&self) -> Vec<(&'static str, &std::path::Path)> {
        [
            ("--out", &self.out),
            ("--metrics-json", &self.metrics_json),
            ("--psd", &self.psd),
        ]
        .into_iter()
        .filter_map(|(flag, p)| p.as_deref().map(|p| (flag, p)))
        .collect()
    }
}

/// Run `busdyn simulate`.
pub fn run(a: &SimulateArgs, out: &mut Out) -> Result<()> {
    io::check_distinct_outputs(&a.outputs())?;
    let vehicle = a.params.vehicle()?;
    let road = a.road.build()?;
    let cfg = a.run.config()?;
    let sim = simulate(&vehicle, &road.profile, &cfg)?;
    let nonlinear = NonlinearSummary::of(&sim);
    if a.print_params {
        writeln!(out, "# effective parameters")?;
        write!(out, "{}", vehicle.to_toml_string())?;
        writeln!(out)?;
    }
    let road_label = road.describe();
    let comment = format!(
        "busdyn simulate: {road_label}; {} km/h, {} s, dt {} s, solver {}",
        cfg.speed_kmh,
        cfg.duration_s,
        cfg.dt_s,
        sim.solver_used()
    );
    // Time histories first: they exist even when a metric cannot be computed for this run.
    if let Some(path) = &a.out {
        let cols = sim.response.columns();
        let names: Vec<&str> = cols.iter().map(|c| c.name.as_str()).collect();
        let values: Vec<&[f64]> = cols.iter().map(|c| c.values).collect();
        io::write_file(path, |w| {
            csv_out::write_columns(w, &comment, &names, &values)
        })?;
        writeln!(
            out,
            "wrote {} samples x {} columns to {}",
            sim.response.len(),
            names.len(),
            path.display()
        )?;
    }
    if let Some(path) = &a.psd {
        io::write_file(path, |w| write_psd(w, &sim, &comment))?;
        writeln!(out, "wrote PSDs to {}", path.display())?;
    }
    if let Some(dir) = &a.plot {
        write_plots(&sim, &road_label, dir, out)?;
    }
    let metrics = RunMetrics::of_response(&sim.model, &sim.run, &sim.response)?;
    if let Some(path) = &a.metrics_json {
        let mut json = serde_json::json!({
            "road": road_label,
            "run": sim.run,
            "static_loads_n": sim.model.static_loads,
            "metrics": metrics,
            "warnings": metrics.warnings(),
        });
        if let Some(nl) = &nonlinear {
            json["nonlinear"] = serde_json::json!(nl);
        }
        io::write_file(path, |w| {
            serde_json::to_writer_pretty(&mut *w, &json).map_err(|e| write_err(path)(e.into()))?;
            writeln!(w).map_err(write_err(path))
        })?;
        writeln!(out, "wrote metrics to {}", path.display())?;
    }
    print_summary(out, &sim, &metrics, &road_label, nonlinear.as_ref())
}

/// `--plot DIR`: every figure of the run, drawn by busdyn-report, as SVG and PNG.
fn write_plots(
    sim: &Simulation,
    road_label: &str,
    dir: &std::path::Path,
    out: &mut Out,
) -> Result<()> {
    if !dir.is_dir() {
        std::fs::create_dir_all(dir).map_err(|e| io::io_error("write", dir, &e))?;
    }
    for f in busdyn_report::run_figures(sim, road_label)? {
        let (svg, png) = busdyn_report::write_figure(&f.figure, dir, &f.stem)?;
        writeln!(out, "wrote {} and {}", svg.display(), png.display())?;
    }
    Ok(())
}

fn print_summary(
    out: &mut Out,
    sim: &Simulation,
    m: &RunMetrics,
    road: &str,
    nonlinear: Option<&NonlinearSummary>,
) -> Result<()> {
    let r = &sim.run;
    writeln!(
        out,
        "busdyn simulate: 6-DoF in-plane bus model (IK-301 parameters unless --params)"
    )?;
    writeln!(out, "road: {road}")?;
    writeln!(
        out,
        "road datum: {}",
        sim.response.road_reference.describe()
    )?;
    writeln!(
        out,
        "run: {} km/h, {} s, dt {} s ({} samples), solver {}, initial {}",
        r.speed_kmh,
        r.duration_s,
        r.dt_s,
        sim.response.len(),
        sim.solver_used(),
        r.initial.name()
    )?;
    let st = sim.model.static_loads;
    writeln!(
        out,
        "static tyre loads: front {:.1} N, rear {:.1} N",
        st[0], st[1]
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "vertical accelerations, m/s^2 (paper Table 3 statistics)"
    )?;
    writeln!(
        out,
        "{:<20} {:>10} {:>10} {:>10}",
        "", "driver", "front axle", "rear axle"
    )?;
    let cols = [
        &m.driver_acceleration,
        &m.front_axle_acceleration,
        &m.rear_axle_acceleration,
    ];
    for (name, f) in SignalStats::TABLE3_ROWS {
        writeln!(
            out,
            "{name:<20} {:>10.4} {:>10.4} {:>10.4}",
            f(cols[0]),
            f(cols[1]),
            f(cols[2])
        )?;
    }
    writeln!(out)?;
    let opt = |v: Option<f64>| v.map_or("n/a".to_string(), |x| format!("{x:.3}"));
    match &m.comfort {
        Some(c) => {
            writeln!(
                out,
                "ride comfort, driver seat (ISO 2631-1, {} weighting)",
                c.weighting
            )?;
            writeln!(
                out,
                "  a_w (time domain)        {:.4} m/s^2  -> {}",
                c.aw, c.comfort_label
            )?;
            let labels: Vec<String> = c.comfort_labels.iter().map(|l| l.to_string()).collect();
            writeln!(out, "  Annex C ranges holding it: {}", labels.join(" / "))?;
            writeln!(out, "  a_w (frequency domain)   {:.4} m/s^2", c.aw_freq)?;
            writeln!(out, "  VDV                      {:.4} m/s^1.75", c.vdv)?;
            writeln!(out, "  MTVV (1 s)               {:.4} m/s^2", c.mtvv)?;
            writeln!(out, "  crest factor (weighted)  {}", opt(c.crest_factor))?;
            writeln!(
                out,
                "  MTVV/a_w {}, VDV/(a_w T^1/4) {}, basic method sufficient: {}",
                opt(c.mtvv_ratio),
                opt(c.vdv_ratio),
                if c.basic_method_sufficient {
                    "yes"
                } else {
                    "no"
                }
            )?;
        }
        None => writeln!(
            out,
            "ride comfort, driver seat (ISO 2631-1): not computed for this run (see the warnings)"
        )?,
    }
    writeln!(out)?;
    writeln!(out, "road load per axle")?;
    writeln!(out, "{:<26} {:>10} {:>10}", "", "front", "rear")?;
    let (f, re) = (&m.front_axle_load, &m.rear_axle_load);
    let rows: [(&str, f64, f64, usize); 6] = [
        ("DLC = std(Z)/Z_st", f.dlc, re.dlc, 4),
        ("CF = max(Z)/Z_st", f.crest_factor, re.crest_factor, 4),
        ("Eisenmann 1+6DLC^2+3DLC^4", f.eisenmann, re.eisenmann, 4),
        (
            "mean (Z/Z_st)^4",
            f.power_mean_factor,
            re.power_mean_factor,
            4,
        ),
        ("min Z, N", f.min_n, re.min_n, 0),
        ("max Z, N", f.max_n, re.max_n, 0),
    ];
    for (name, front, rear, d) in rows {
        writeln!(out, "{name:<26} {front:>10.d$} {rear:>10.d$}")?;
    }
    writeln!(
        out,
        "spatial damage factor (95th pct aggregate force, n = 4): {}",
        m.spatial_damage_95
            .map_or("n/a".to_string(), |v| format!("{v:.4}"))
    )?;
    writeln!(
        out,
        "driver-seat contact force: min {:.1} N",
        m.seat_contact_min_n
    )?;
    if let Some(nl) = nonlinear {
        crate::nonlinear_out::print_summary(out, nl)?;
    }
    let warnings = m.warnings();
    if !warnings.is_empty() {
        writeln!(out)?;
        for w in warnings {
            writeln!(out, "warning: {w}")?;
        }
    }
    Ok(())
}

fn write_psd(w: &mut dyn Write, sim: &Simulation, comment: &str) -> Result<()> {
    let r = &sim.response;
    let fs = 1.0 / sim.run.dt_s;
    let cfg = WelchConfig::matlab_default(r.len());
    let st = sim.model.static_loads;
    let dynamic = |i: usize| {
        r.tyre_load_n[i]
            .iter()
            .map(|z| z - st[i])
            .collect::<Vec<f64>>()
    };
    let driver = welch(r.driver_acceleration(), fs, &cfg)?;
    let front = welch(&dynamic(0), fs, &cfg)?;
    let rear = welch(&dynamic(1), fs, &cfg)?;
    csv_out::write_columns(
        w,
        comment,
        &[
            "freq_hz",
            "psd_acc_driver_m2_s4_hz",
            "psd_dyn_load_front_n2_hz",
            "psd_dyn_load_rear_n2_hz",
        ],
        &[
            &driver.freq_hz,
            &driver.density,
            &front.density,
            &rear.density,
        ],
    )
}

/// `busdyn params`.
#[derive(Args, Debug)]
pub struct ParamsCmdArgs {
    #[command(flatten)]
    pub params: ParamsArgs,
}

/// Run `busdyn params`.
pub fn params(a: &ParamsCmdArgs, out: &mut Out) -> Result<()> {
    let p = a.params.vehicle()?;
    match &a.params.params {
        Some(f) => writeln!(out, "# effective parameters from {}", f.display())?,
        None => writeln!(
            out,
            "# effective parameters: built-in IK-301 preset (Sekulic et al. 2021, Table 1)"
        )?,
    }
    write!(out, "{}", p.to_toml_string())
}
