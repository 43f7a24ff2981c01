//! `busdyn simulate` and `busdyn params`.

use std::path::PathBuf;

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
    #[arg(long, value_name = "KMH", default_value_t = 80.0)]
    pub speed: f64,
    /// Duration, s.
    #[arg(long, value_name = "S", default_value_t = 7.0)]
    pub duration: f64,
    /// Output step, s (the road is sampled on the same grid).
    #[arg(long, value_name = "S", default_value_t = 1e-3)]
    pub dt: f64,
    /// Integrator: exact (first-order-hold matrix exponential), rk4 or dopri5.
    #[arg(long, default_value = "exact")]
    pub solver: String,
    /// RK4 substeps per output step.
    #[arg(long, default_value_t = 1)]
    pub substeps: u32,
    /// dopri5 relative tolerance.
    #[arg(long, default_value_t = 1e-8)]
    pub rtol: f64,
    /// dopri5 absolute tolerance.
    #[arg(long, default_value_t = 1e-10)]
    pub atol: f64,
    /// Initial state: zero (as in the paper) or equilibrium (at rest on the road at t = 0).
    #[arg(long, default_value = "zero")]
    pub initial: String,
    /// Front-wheel position on the profile at t = 0, m; default: rear wheel on the first point.
    #[arg(long, value_name = "M")]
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
    print_summary(&sim, &a.road.describe(&road));
    if let Some(path) = &a.out {
        let cols = sim.response.columns();
        let names: Vec<String> = cols.iter().map(|c| c.name.clone()).collect();
        let values: Vec<&[f64]> = cols.iter().map(|c| c.values).collect();
        write_atomically(path, &columns_csv(&names, &values))?;
        println!(
            "wrote {} samples x {} columns to {}",
            sim.response.len(),
            names.len(),
            path.display()
        );
    }
    Ok(())
}

fn print_summary(sim: &Simulation, road: &str) {
    let r = &sim.run;
    println!("busdyn simulate: IK-301-type 6-DoF in-plane model");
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
