//! `busdyn simulate` and `busdyn params`.

use std::path::PathBuf;

use busdyn_core::assessment::RunMetrics;
use busdyn_core::metrics::psd::{WelchConfig, welch};
use busdyn_core::metrics::stats::SignalStats;
use busdyn_core::run::Simulation;
use busdyn_core::solver::SolverConfig;
use busdyn_core::{BusParams, Result, RunConfig, simulate};
use clap::Args;

use crate::output::{columns_csv, write_atomically};
use crate::road_args::RoadArgs;

/// Options that choose the vehicle.
#[derive(Args, Debug, Clone, Default)]
pub struct ParamsArgs {
    /// Vehicle parameter file, TOML or JSON (`preset = "ik301"` fills keys it leaves out);
    /// default: the built-in IK-301.
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
}

impl ParamsArgs {
    /// Load and validate the parameters.
    pub fn load(&self) -> Result<BusParams> {
        match &self.params {
            Some(p) => BusParams::from_path(p),
            None => Ok(BusParams::ik301()),
        }
    }
}

/// Options of one run.
#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// Forward speed, km/h.
    #[arg(
        long,
        value_name = "KMH",
        default_value_t = 80.0,
        allow_negative_numbers = true
    )]
    pub speed: f64,
    /// Duration, s.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 7.0,
        allow_negative_numbers = true
    )]
    pub duration: f64,
    /// Output step, s (the road is sampled on the same grid).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1e-3,
        allow_negative_numbers = true
    )]
    pub dt: f64,
    /// Integrator: exact (first-order-hold matrix exponential), rk4 or dopri5.
    #[arg(long, default_value = "exact")]
    pub solver: String,
    /// RK4 substeps per output step.
    #[arg(long, default_value_t = 1)]
    pub substeps: u32,
    /// dopri5 relative tolerance.
    #[arg(long, default_value_t = 1e-8, allow_negative_numbers = true)]
    pub rtol: f64,
    /// dopri5 absolute tolerance.
    #[arg(long, default_value_t = 1e-10, allow_negative_numbers = true)]
    pub atol: f64,
    /// Initial state: zero (as in the paper) or equilibrium (at rest on the road at t = 0).
    #[arg(long, default_value = "zero")]
    pub initial: String,
    /// Front-wheel position on the profile at t = 0, m; default: rear wheel on the first point.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub front_start: Option<f64>,
}

impl RunArgs {
    /// The run configuration these options describe.
    pub fn config(&self) -> Result<RunConfig> {
        let solver = SolverConfig {
            kind: self.solver.parse()?,
            rk4_substeps: self.substeps,
            rtol: self.rtol,
            atol: self.atol,
        };
        let run = RunConfig {
            speed_kmh: self.speed,
            duration_s: self.duration,
            dt_s: self.dt,
            solver,
            initial: self.initial.parse()?,
            front_start_m: self.front_start,
        };
        run.validate()?;
        Ok(run)
    }
}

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
}

/// Run `busdyn simulate`.
pub fn run(a: &SimulateArgs) -> Result<()> {
    let params = a.params.load()?;
    let road = a.road.build()?;
    let cfg = a.run.config()?;
    let sim = simulate(&params, &road, &cfg)?;
    if a.print_params {
        println!("# effective parameters");
        print!("{}", params.to_toml_string());
        println!();
    }
    let road_label = road.describe();
    let comment = format!(
        "busdyn simulate: {road_label}; {} km/h, {} s, dt {} s, solver {}",
        cfg.speed_kmh, cfg.duration_s, cfg.dt_s, cfg.solver.kind
    );
    // Time histories first: they exist even when a metric cannot be computed for this run.
    if let Some(path) = &a.out {
        let cols = sim.response.columns();
        let names: Vec<String> = cols.iter().map(|c| c.name.clone()).collect();
        let values: Vec<&[f64]> = cols.iter().map(|c| c.values).collect();
        write_atomically(path, &columns_csv(&comment, &names, &values))?;
        println!(
            "wrote {} samples x {} columns to {}",
            sim.response.len(),
            names.len(),
            path.display()
        );
    }
    if let Some(path) = &a.psd {
        write_atomically(path, &psd_csv(&sim, &comment)?)?;
        println!("wrote PSDs to {}", path.display());
    }
    let metrics = RunMetrics::of_response(&sim.model, &sim.run, &sim.response)?;
    print_summary(&sim, &metrics, &road_label);
    if let Some(path) = &a.metrics_json {
        let json = serde_json::json!({
            "road": road_label,
            "run": sim.run,
            "static_loads_n": sim.model.static_loads,
            "metrics": metrics,
            "warnings": metrics.warnings(),
        });
        write_atomically(
            path,
            serde_json::to_string_pretty(&json)
                .expect("serialisable")
                .as_bytes(),
        )?;
        println!("wrote metrics to {}", path.display());
    }
    Ok(())
}

fn print_summary(sim: &Simulation, m: &RunMetrics, road: &str) {
    let r = &sim.run;
    println!("busdyn simulate: 6-DoF in-plane bus model (IK-301 parameters unless --params)");
    println!("road: {road}");
    println!(
        "run: {} km/h, {} s, dt {} s ({} samples), solver {}, initial {:?}",
        r.speed_kmh,
        r.duration_s,
        r.dt_s,
        sim.response.len(),
        r.solver.kind,
        r.initial
    );
    let st = sim.model.static_loads;
    println!(
        "static tyre loads: front {:.1} N, rear {:.1} N",
        st[0], st[1]
    );
    println!();
    println!("vertical accelerations, m/s^2 (paper Table 3 statistics)");
    println!(
        "{:<20} {:>10} {:>10} {:>10}",
        "", "driver", "front axle", "rear axle"
    );
    let cols = [
        &m.driver_acceleration,
        &m.front_axle_acceleration,
        &m.rear_axle_acceleration,
    ];
    type Row = fn(&SignalStats) -> f64;
    let rows: [(&str, Row); 6] = [
        ("maximum", |s| s.max),
        ("minimum", |s| s.min),
        ("mean", |s| s.mean),
        ("dispersion", |s| s.dispersion),
        ("standard deviation", |s| s.std),
        ("RMS", |s| s.rms),
    ];
    for (name, f) in rows {
        println!(
            "{name:<20} {:>10.4} {:>10.4} {:>10.4}",
            f(cols[0]),
            f(cols[1]),
            f(cols[2])
        );
    }
    println!();
    let c = &m.comfort;
    let opt = |v: Option<f64>| v.map_or("n/a".to_string(), |x| format!("{x:.3}"));
    println!(
        "ride comfort, driver seat (ISO 2631-1, {} weighting)",
        c.weighting
    );
    println!(
        "  a_w (time domain)        {:.4} m/s^2  -> {}",
        c.aw, c.comfort_label
    );
    let labels: Vec<String> = c.comfort_labels.iter().map(|l| l.to_string()).collect();
    println!("  Annex C ranges holding it: {}", labels.join(" / "));
    println!("  a_w (frequency domain)   {:.4} m/s^2", c.aw_freq);
    println!("  VDV                      {:.4} m/s^1.75", c.vdv);
    println!("  MTVV (1 s)               {:.4} m/s^2", c.mtvv);
    println!("  crest factor (weighted)  {}", opt(c.crest_factor));
    println!(
        "  MTVV/a_w {}, VDV/(a_w T^1/4) {}, basic method sufficient: {}",
        opt(c.mtvv_ratio),
        opt(c.vdv_ratio),
        if c.basic_method_sufficient {
            "yes"
        } else {
            "no"
        }
    );
    println!();
    println!("road load per axle");
    println!("{:<26} {:>10} {:>10}", "", "front", "rear");
    let (f, re) = (&m.front_axle_load, &m.rear_axle_load);
    println!(
        "{:<26} {:>10.4} {:>10.4}",
        "DLC = std(Z)/Z_st", f.dlc, re.dlc
    );
    println!(
        "{:<26} {:>10.4} {:>10.4}",
        "CF = max(Z)/Z_st", f.crest_factor, re.crest_factor
    );
    println!(
        "{:<26} {:>10.4} {:>10.4}",
        "Eisenmann 1+6DLC^2+3DLC^4", f.eisenmann, re.eisenmann
    );
    println!(
        "{:<26} {:>10.4} {:>10.4}",
        "mean (Z/Z_st)^4", f.power_mean_factor, re.power_mean_factor
    );
    println!("{:<26} {:>10.0} {:>10.0}", "min Z, N", f.min_n, re.min_n);
    println!("{:<26} {:>10.0} {:>10.0}", "max Z, N", f.max_n, re.max_n);
    println!(
        "spatial damage factor (95th pct aggregate force, n = 4): {}",
        m.spatial_damage_95
            .map_or("n/a".to_string(), |v| format!("{v:.4}"))
    );
    println!(
        "driver-seat contact force: min {:.1} N",
        m.seat_contact_min_n
    );
    let warnings = m.warnings();
    if !warnings.is_empty() {
        println!();
        for w in warnings {
            println!("warning: {w}");
        }
    }
}

fn psd_csv(sim: &Simulation, comment: &str) -> Result<Vec<u8>> {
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
    let names = [
        "freq_hz",
        "psd_acc_driver_m2_s4_hz",
        "psd_dyn_load_front_n2_hz",
        "psd_dyn_load_rear_n2_hz",
    ]
    .map(String::from);
    Ok(columns_csv(
        comment,
        &names,
        &[
            &driver.freq_hz,
            &driver.density,
            &front.density,
            &rear.density,
        ],
    ))
}

/// Run `busdyn params`.
pub fn params(a: &ParamsArgs) -> Result<()> {
    let p = a.load()?;
    match &a.params {
        Some(f) => println!("# effective parameters from {}", f.display()),
        None => println!(
            "# effective parameters: built-in IK-301 preset (Sekulic et al. 2021, Table 1)"
        ),
    }
    print!("{}", p.to_toml_string());
    Ok(())
}
