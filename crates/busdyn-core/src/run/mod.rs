//! One simulation run (docs/excitation.md, "Run settings"): speed, duration, output step, solver
//! and initial state; [`simulate`] returns every time history the CLI writes and Python exposes.

mod nonlinear_summary;
mod parts_run;

use std::str::FromStr;

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::defaults;
use crate::energy::{Dissipation, EnergyMeter};
use crate::error::{BusdynError, Result};
use crate::excitation::{RoadReference, SampledInput, WheelPath};
use crate::model::{Input, Model, NQ, State, Vec6, dof};
use crate::nonlinear::{
    EventCounter, LinkSample, NonlinearEvents, NonlinearModel, linear_laws, link,
};
use crate::params::G;
use crate::road::Profile;
use crate::solver::{SolverConfig, SolverStats};
use crate::vehicle::Vehicle;

pub use nonlinear_summary::{AxleDamperSummary, NonlinearSummary};
pub use parts_run::{PartsColumn, PartsResponse, PartsSimulation, simulate_parts};

/// Initial state of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InitialState {
    /// All displacements and velocities zero: static equilibrium on a level road through the
    /// road under the rear wheel at t = 0, at rest, as in the paper. A front wheel that starts
    /// higher or lower than the rear then starts with a spring preload the road does not cause
    /// (warned when larger than the road's r.m.s.).
    Zero,
    /// Static equilibrium on the road elevations under the wheels at t = 0, moving with the
    /// run's mean grade (so a steady grade starts in its steady state): the default.
    #[default]
    Equilibrium,
}

impl InitialState {
    /// Names accepted on the command line and in Python.
    pub const NAMES: [&'static str; 2] = ["zero", "equilibrium"];

    /// The lowercase name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Zero => "zero",
            Self::Equilibrium => "equilibrium",
        }
    }
}

impl std::fmt::Display for InitialState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for InitialState {
    type Err = BusdynError;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "zero" => Ok(Self::Zero),
            "equilibrium" => Ok(Self::Equilibrium),
            _ => Err(BusdynError::invalid(
                "initial state",
                s,
                "zero or equilibrium",
            )),
        }
    }
}

/// Most RK4 steps one run may take (output steps × substeps): about an hour of integration.
pub const MAX_RK4_STEPS: f64 = 1e10;

/// Bytes a run with every time history holds per output sample: the states, the sampled input
/// and the 32 output columns.
pub const BYTES_PER_SAMPLE: f64 = ((crate::model::NX + 2 + 32) * 8) as f64;

/// Settings of one run; `Default` is the paper's nominal run (80 km/h, 7 s, 1 kHz, exact),
/// started in static equilibrium on the road under the wheels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunConfig {
    /// Forward speed, km/h.
    pub speed_kmh: f64,
    /// Duration T, s.
    pub duration_s: f64,
    /// Output (and input sampling) step, s.
    pub dt_s: f64,
    /// Integrator and its settings.
    pub solver: SolverConfig,
    /// Initial state.
    pub initial: InitialState,
    /// Front-wheel position along the profile at t = 0, m; `None` puts the rear wheel on the
    /// profile's first point.
    pub front_start_m: Option<f64>,
}

impl Default for RunConfig {
    fn default() -> Self {
        Self {
            speed_kmh: defaults::SPEED_KMH,
            duration_s: defaults::DURATION_S,
            dt_s: defaults::DT_S,
            solver: SolverConfig::default(),
            initial: InitialState::default(),
            front_start_m: None,
        }
    }
}

impl RunConfig {
    /// Speed in m/s.
    pub fn speed_m_s(&self) -> f64 {
        self.speed_kmh / 3.6
    }

    /// Number of output samples, `round(T/dt) + 1`.
    pub fn n_samples(&self) -> usize {
        (self.duration_s / self.dt_s).round() as usize + 1
    }

    /// Check speed, duration and step; T must be a whole number of steps.
    pub fn validate(&self) -> Result<()> {
        validate_speed_kmh(self.speed_kmh)?;
        if !(self.duration_s.is_finite() && self.duration_s > 0.0) {
            return Err(BusdynError::invalid(
                "duration (s)",
                self.duration_s,
                "a positive duration",
            ));
        }
        if !(self.dt_s.is_finite() && self.dt_s > 0.0 && self.dt_s <= 0.1) {
            return Err(BusdynError::invalid(
                "output step dt (s)",
                self.dt_s,
                "a step in (0, 0.1] s; 1e-3 (1 kHz) is the default",
            ));
        }
        let steps = self.duration_s / self.dt_s;
        if steps < 1.0 - 1e-9 {
            return Err(BusdynError::invalid(
                "duration (s)",
                self.duration_s,
                format!("at least one step dt = {} s", self.dt_s),
            ));
        }
        if (steps - steps.round()).abs() > 1e-6 * steps.max(1.0) {
            return Err(BusdynError::invalid(
                "duration (s)",
                self.duration_s,
                format!("a whole number of steps dt = {} s", self.dt_s),
            ));
        }
        if let Some(x) = self
            .front_start_m
            .filter(|x| !(x.is_finite() && x.abs() <= 1e9))
        {
            return Err(BusdynError::invalid(
                "front-wheel start (m)",
                x,
                "a position on the profile within ±10^9 m",
            ));
        }
        if steps > 2e8 {
            return Err(BusdynError::invalid(
                "duration/dt",
                steps,
                "at most 2·10^8 steps",
            ));
        }
        if self.solver.kind == crate::solver::SolverKind::Rk4
            && steps * f64::from(self.solver.rk4_substeps) > MAX_RK4_STEPS
        {
            return Err(BusdynError::invalid(
                "rk4 substeps",
                self.solver.rk4_substeps,
                format!(
                    "at most {MAX_RK4_STEPS:e} RK4 steps in all (duration/dt × substeps; here \
                     {steps} output steps); use fewer substeps, a larger dt or the exact solver"
                ),
            ));
        }
        self.solver.validate()
    }

    /// The wheels' path for a vehicle of wheelbase `l`.
    pub fn wheel_path(&self, wheelbase_m: f64) -> WheelPath {
        WheelPath {
            speed_m_s: self.speed_m_s(),
            wheelbase_m,
            front_start_m: self.front_start_m,
        }
    }

    /// Sample the road under both wheels on this run's time grid.
    pub fn sample_input(&self, road: &Profile, wheelbase_m: f64) -> Result<SampledInput> {
        self.validate()?;
        self.wheel_path(wheelbase_m)
            .sample(road, self.dt_s, self.n_samples())
    }

    /// Initial state for `model` and the sampled wheel inputs: zero, or the static equilibrium
    /// on the inputs at t = 0 with the velocity of the run's mean grade — q̇ is the static
    /// response to both wheels rising at the grade's rate V·g (for a vehicle on its tyres, a
    /// rigid heave at V·g), so a steady grade adds nothing but its own rigid motion.
    pub fn initial_state(&self, model: &Model, input: &SampledInput) -> Result<State> {
        let Some(u0) = input.samples.first() else {
            return Ok(State::zeros());
        };
        Ok(match self.initial {
            InitialState::Zero => State::zeros(),
            InitialState::Equilibrium => {
                let q = model.static_deflection(u0)?;
                let r = input.reference.grade_rate_m_s(self.speed_m_s());
                let mut x = State::zeros();
                x.fixed_rows_mut::<NQ>(0).copy_from(&q);
                if r != 0.0 {
                    let v = model.static_deflection(&Input::new(r, r))?;
                    x.fixed_rows_mut::<NQ>(NQ).copy_from(&v);
                }
                x
            }
        })
    }
}

/// Check a forward speed in km/h: finite and in (0, 400] km/h (the one rule for every route,
/// time and frequency domain).
pub fn validate_speed_kmh(speed_kmh: f64) -> Result<()> {
    if speed_kmh.is_finite() && speed_kmh > 0.0 && speed_kmh <= 400.0 {
        Ok(())
    } else {
        Err(BusdynError::invalid(
            "speed (km/h)",
            speed_kmh,
            "a speed in (0, 400] km/h",
        ))
    }
}

/// Every time history of one run, SI units, one value per output sample.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Response {
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Road elevation under the [front, rear] wheel ζ1, ζ2, m.
    pub road_m: [Vec<f64>; 2],
    /// Road elevation rate [ζ̇1, ζ̇2], m/s (right-continuous at the samples).
    pub road_rate_m_s: [Vec<f64>; 2],
    /// Displacements in q order [z_d, z_s, z, θ, z_fa, z_ra], m (θ in rad).
    pub displacement: [Vec<f64>; NQ],
    /// Velocities in q order, m/s (θ̇ in rad/s).
    pub velocity: [Vec<f64>; NQ],
    /// Accelerations in q order, m/s² (θ̈ in rad/s²).
    pub acceleration: [Vec<f64>; NQ],
    /// Total tyre loads [front, rear] Z = Z_st + Z_dyn, N.
    pub tyre_load_n: [Vec<f64>; 2],
    /// Tyre deflections [front, rear] ζ − z_axle (compression positive, from static), m.
    pub tyre_deflection_m: [Vec<f64>; 2],
    /// Suspension deflections [front, rear], body point minus axle (extension positive, from
    /// static) — the rattle space used, m.
    pub suspension_deflection_m: [Vec<f64>; 2],
    /// Dynamic suspension forces [front, rear] c·δ + b·δ̇ (tension positive), N.
    pub suspension_force_n: [Vec<f64>; 2],
    /// Driver–seat contact force F = m_d (g + z̈_d), N (positive: in contact).
    pub contact_force_n: Vec<f64>,
    /// Energy dissipated per damper and tyre, its mean power, energy per km and the run's
    /// energy balance (docs/energy.md).
    pub dissipation: Dissipation,
    /// What only the nonlinear model reports (contact and stop flags, damper forces); `None`
    /// for a linear run.
    pub nonlinear: Option<NonlinearResponse>,
    /// The datum, start and mean grade of the road under the wheels (the `road_*` columns
    /// are referred to its datum).
    pub road_reference: RoadReference,
}

/// Time histories only the nonlinear model has, one value per output sample.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct NonlinearResponse {
    /// 1 while the tyre touches the road, 0 while it is airborne [front, rear].
    pub tyre_contact: [Vec<f64>; 2],
    /// 1 while the driver sits on the cushion, 0 while separated.
    pub seat_contact: Vec<f64>,
    /// Damper force of each axle's suspension [front, rear] (tension positive, like
    /// `suspension_force_n`), N.
    pub damper_force_n: [Vec<f64>; 2],
    /// 1 while the bump stop touches [front, rear, seat].
    pub bump_stop_contact: [Vec<f64>; 3],
    /// 1 while the rebound stop touches [front, rear, seat].
    pub rebound_stop_contact: [Vec<f64>; 3],
    /// Counts and time fractions of lift-offs, separations and stop impacts.
    pub events: NonlinearEvents,
}

/// One named, unit-bearing column of a [`Response`].
pub struct Column<'a> {
    /// Header, e.g. `acc_driver_m_s2`.
    pub name: String,
    /// Values, one per sample.
    pub values: &'a [f64],
}

impl Response {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// True if there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// Every column in CSV order with unit-bearing names.
    pub fn columns<'a>(&'a self) -> Vec<Column<'a>> {
        let mut c: Vec<(String, &[f64])> = Vec::new();
        let mut push = |name: String, values: &'a [f64]| c.push((name, values));
        push("t_s".into(), &self.t_s);
        let axles = ["front", "rear"];
        for (i, a) in axles.iter().enumerate() {
            push(format!("road_{a}_m"), &self.road_m[i]);
        }
        for (i, a) in axles.iter().enumerate() {
            push(format!("road_rate_{a}_m_s"), &self.road_rate_m_s[i]);
        }
        let unit = |j: usize, lin: &str, ang: &str| {
            if j == dof::PITCH {
                ang.to_string()
            } else {
                lin.to_string()
            }
        };
        for (j, n) in dof::NAMES.iter().enumerate() {
            push(
                format!("disp_{n}_{}", unit(j, "m", "rad")),
                &self.displacement[j],
            );
        }
        for (j, n) in dof::NAMES.iter().enumerate() {
            push(
                format!("vel_{n}_{}", unit(j, "m_s", "rad_s")),
                &self.velocity[j],
            );
        }
        for (j, n) in dof::NAMES.iter().enumerate() {
            push(
                format!("acc_{n}_{}", unit(j, "m_s2", "rad_s2")),
                &self.acceleration[j],
            );
        }
        for (i, a) in axles.iter().enumerate() {
            push(format!("tyre_load_{a}_n"), &self.tyre_load_n[i]);
        }
        for (i, a) in axles.iter().enumerate() {
            push(format!("tyre_deflection_{a}_m"), &self.tyre_deflection_m[i]);
        }
        for (i, a) in axles.iter().enumerate() {
            push(
                format!("susp_deflection_{a}_m"),
                &self.suspension_deflection_m[i],
            );
        }
        for (i, a) in axles.iter().enumerate() {
            push(format!("susp_force_{a}_n"), &self.suspension_force_n[i]);
        }
        push("contact_force_driver_seat_n".into(), &self.contact_force_n);
        if let Some(nl) = &self.nonlinear {
            for (i, a) in axles.iter().enumerate() {
                push(format!("tyre_contact_{a}"), &nl.tyre_contact[i]);
            }
            push("seat_contact".into(), &nl.seat_contact);
            for (i, a) in axles.iter().enumerate() {
                push(format!("damper_force_{a}_n"), &nl.damper_force_n[i]);
            }
            for (i, a) in ["front", "rear", "seat"].iter().enumerate() {
                push(format!("bump_stop_{a}"), &nl.bump_stop_contact[i]);
            }
            for (i, a) in ["front", "rear", "seat"].iter().enumerate() {
                push(format!("rebound_stop_{a}"), &nl.rebound_stop_contact[i]);
            }
        }
        c.into_iter()
            .map(|(name, values)| Column { name, values })
            .collect()
    }

    /// The column called `name`, if any.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns()
            .into_iter()
            .find(|c| c.name == name)
            .map(|c| c.values)
    }

    /// The driver's vertical acceleration z̈_d, m/s².
    pub fn driver_acceleration(&self) -> &[f64] {
        &self.acceleration[dof::DRIVER]
    }

    /// Every output of a linear run from the states at the samples and the sampled input, for
    /// a vehicle at `speed_m_s` (which the energy per km needs).
    pub fn from_states(
        model: &Model,
        input: &SampledInput,
        states: &[State],
        speed_m_s: f64,
    ) -> Self {
        let p = &model.params;
        let n = states.len();
        let rates: Vec<Input> = (0..n).map(|k| input.rate(k)).collect();
        let u = &input.samples[..n];
        let acc: Vec<Vec6> = states
            .iter()
            .zip(u)
            .zip(&rates)
            .map(|((x, u), r)| model.accelerations(x, u, r))
            .collect();
        // One pass per column over plain slices: the compiler inlines each closure and drops
        // the bounds checks, which a per-sample loop writing 32 vectors cannot.
        fn column<F: Fn(&State, &Input, &Input, &Vec6) -> f64>(
            s: &[State],
            u: &[Input],
            r: &[Input],
            a: &[Vec6],
            f: F,
        ) -> Vec<f64> {
            s.iter()
                .zip(u)
                .zip(r)
                .zip(a)
                .map(|(((x, u), r), a)| f(x, u, r, a))
                .collect()
        }
        let c =
            |f: &dyn Fn(&State, &Input, &Input, &Vec6) -> f64| column(states, u, &rates, &acc, f);
        let axle = [dof::FRONT_AXLE, dof::REAR_AXLE];
        let arm = [p.a, -p.b];
        let (cs, bs) = ([p.c_fa, p.c_ra], [p.b_fa, p.b_ra]);
        let defl = move |x: &State, i: usize| x[dof::BODY] + arm[i] * x[dof::PITCH] - x[axle[i]];
        let rate = move |x: &State, i: usize| {
            x[NQ + dof::BODY] + arm[i] * x[NQ + dof::PITCH] - x[NQ + axle[i]]
        };
        let h = input.step_s;
        Self {
            t_s: (0..n).map(|k| k as f64 * h).collect(),
            road_m: std::array::from_fn(|i| u.iter().map(|v| v[i]).collect()),
            road_rate_m_s: std::array::from_fn(|i| rates.iter().map(|v| v[i]).collect()),
            displacement: transpose(states, 0),
            velocity: transpose(states, NQ),
            acceleration: transpose(&acc, 0),
            tyre_load_n: std::array::from_fn(|i| c(&|x, u, r, _| model.tyre_loads(x, u, r)[i])),
            tyre_deflection_m: std::array::from_fn(|i| c(&|x, u, _, _| u[i] - x[axle[i]])),
            suspension_deflection_m: std::array::from_fn(|i| c(&|x, _, _, _| defl(x, i))),
            suspension_force_n: std::array::from_fn(|i| {
                c(&|x, _, _, _| cs[i] * defl(x, i) + bs[i] * rate(x, i))
            }),
            contact_force_n: acc.iter().map(|a| p.m_d * (G + a[dof::DRIVER])).collect(),
            dissipation: linear_dissipation(model, input, states, &acc, speed_m_s),
            nonlinear: None,
            road_reference: input.reference,
        }
    }

    /// Every output of a nonlinear run: loads, forces and deflections from the links' laws
    /// (tyre loads and the seat contact force as clipped), plus contact and stop flags.
    pub fn from_nonlinear_states(
        model: &NonlinearModel,
        input: &SampledInput,
        states: &[State],
        speed_m_s: f64,
    ) -> Self {
        let p = &model.params;
        let n = states.len();
        let h = input.step_s;
        let col = || Vec::with_capacity(n);
        let mut r = Self {
            t_s: (0..n).map(|k| k as f64 * h).collect(),
            road_m: [col(), col()],
            road_rate_m_s: [col(), col()],
            displacement: transpose(states, 0),
            velocity: transpose(states, NQ),
            tyre_load_n: [col(), col()],
            tyre_deflection_m: [col(), col()],
            suspension_deflection_m: [col(), col()],
            suspension_force_n: [col(), col()],
            contact_force_n: col(),
            road_reference: input.reference,
            ..Self::default()
        };
        let mut acc = Vec::with_capacity(n);
        let mut nl = NonlinearResponse {
            tyre_contact: [col(), col()],
            seat_contact: col(),
            damper_force_n: [col(), col()],
            bump_stop_contact: [col(), col(), col()],
            rebound_stop_contact: [col(), col(), col()],
            events: NonlinearEvents::default(),
        };
        let mut meter = EnergyMeter::new(p, &model.laws, h);
        let mut counter = EventCounter::default();
        let susp = [link::FRONT_SUSPENSION, link::REAR_SUSPENSION];
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        for (k, x) in states.iter().enumerate() {
            let u = input.samples[k];
            let rate = input.rate(k);
            let left = if k > 0 { input.rate(k - 1) } else { rate };
            let LinkSample {
                s,
                v,
                f,
                acc: a,
                acc_left,
                flags: fl,
            } = model.sample(x, &u, &left, &rate);
            meter.push(k, x, input, &acc_left, &a);
            counter.push(fl);
            for i in 0..2 {
                r.road_m[i].push(u[i]);
                r.road_rate_m_s[i].push(rate[i]);
                let tyre = link::FRONT_TYRE + i;
                r.tyre_load_n[i].push(f[tyre]);
                r.tyre_deflection_m[i].push(s[tyre]);
                let j = susp[i];
                r.suspension_deflection_m[i].push(-s[j]);
                r.suspension_force_n[i].push(-(f[j] - model.laws[j].static_force_n));
                nl.damper_force_n[i].push(-model.laws[j].damper_force(v[j]));
                nl.tyre_contact[i].push(flag(fl.tyre_contact[i]));
            }
            for i in 0..3 {
                nl.bump_stop_contact[i].push(flag(fl.bump_stop[i]));
                nl.rebound_stop_contact[i].push(flag(fl.rebound_stop[i]));
            }
            nl.seat_contact.push(flag(fl.seat_contact));
            r.contact_force_n.push(f[link::CUSHION]);
            acc.push(a);
        }
        r.acceleration = transpose(&acc, 0);
        r.dissipation = meter.finish(speed_m_s);
        nl.events = counter.finish();
        r.nonlinear = Some(nl);
        r
    }
}

/// Dissipation of a linear run from its sampled states and (right-continuous) accelerations.
fn linear_dissipation(
    model: &Model,
    input: &SampledInput,
    states: &[State],
    acc: &[Vec6],
    speed_m_s: f64,
) -> Dissipation {
    let mut meter = EnergyMeter::new(&model.params, &linear_laws(&model.params), input.step_s);
    for (k, (x, a)) in states.iter().zip(acc).enumerate() {
        // The tyre damping makes q̈ jump where the road rate does; the interval before the
        // sample needs its own left-hand value.
        let left = if k > 0 {
            a + model.rate_accelerations(&(input.rate(k - 1) - input.rate(k)))
        } else {
            *a
        };
        meter.push(k, x, input, &left, a);
    }
    meter.finish(speed_m_s)
}

/// Components `offset..offset + 6` of a sequence of vectors as six columns, in cache-sized
/// blocks so each block of vectors is read once for all six columns.
fn transpose<const R: usize>(v: &[SVector<f64, R>], offset: usize) -> [Vec<f64>; NQ] {
    const BLOCK: usize = 512;
    let mut cols: [Vec<f64>; NQ] = std::array::from_fn(|_| Vec::with_capacity(v.len()));
    for chunk in v.chunks(BLOCK) {
        for (j, col) in cols.iter_mut().enumerate() {
            col.extend(chunk.iter().map(|x| x[offset + j]));
        }
    }
    cols
}

/// The result of [`simulate`].
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The assembled model.
    pub model: Model,
    /// The run settings used.
    pub run: RunConfig,
    /// All time histories.
    pub response: Response,
    /// Solver work counters.
    pub solver_stats: SolverStats,
    /// The nonlinear model, for a run with nonlinear features (`model` then holds its linear
    /// parameters, geometry and static loads).
    pub nonlinear: Option<NonlinearModel>,
}

impl Simulation {
    /// The method that integrated the run: the configured solver with `auto` resolved (exact
    /// for the linear model, dopri5 for a nonlinear one).
    pub fn solver_used(&self) -> crate::solver::SolverKind {
        self.run.solver.kind.resolve(self.nonlinear.is_some())
    }
}

/// Simulate `vehicle` on `road` with `run`: validate everything, sample the wheel inputs,
/// integrate with the chosen solver and collect every output. The one way in for a run: a
/// linear vehicle ([`Vehicle::linear`], or any
/// [`BusParams`](crate::params::BusParams) through `From`) runs the paper's
/// model; a vehicle with nonlinear characteristics (docs/nonlinear.md) runs those, with the
/// solver rk4, dopri5 or auto (dopri5). Neutral nonlinear settings are the linear model.
///
/// The paper's nominal run — IK-301 on the default road at 80 km/h for 7 s, 1 kHz output:
///
/// ```
/// use busdyn_core::run_metrics::RunMetrics;
/// use busdyn_core::{BusParams, RunConfig, Vehicle, road, simulate};
///
/// let bus = Vehicle::linear(BusParams::ik301());
/// let sim = simulate(&bus, road::default_road(), &RunConfig::default())?;
/// assert_eq!(sim.response.len(), 7001);
/// // Static tyre loads by moment balance (docs/model.md, "Static tyre loads").
/// let [front, rear] = sim.model.static_loads;
/// assert!((front - 64_104.5).abs() < 0.05 && (rear - 108_547.6).abs() < 0.05);
/// // ISO 2631-1 Wk-weighted r.m.s. of the driver's acceleration, m/s²: a good road.
/// let m = RunMetrics::of_response(&sim.model, &sim.run, &sim.response)?;
/// let aw = m.comfort.as_ref().expect("1 kHz suits the Wk filter").aw;
/// assert!((0.1..0.5).contains(&aw));
/// # Ok::<(), busdyn_core::BusdynError>(())
/// ```
pub fn simulate(vehicle: &Vehicle, road: &Profile, run: &RunConfig) -> Result<Simulation> {
    Ok(integrate(vehicle, road, run)?.into_simulation())
}

/// A run integrated but not yet expanded into its outputs: the states at the output samples
/// and the sampled wheel input, from which [`Integrated::response`] derives every time history.
/// Python's `busdyn.simulate` keeps this and builds the 32 output columns only when one is read.
#[derive(Debug, Clone)]
pub struct Integrated {
    /// The assembled model.
    pub model: Model,
    /// The run settings used.
    pub run: RunConfig,
    /// The road under both wheels at the output samples, m.
    pub input: SampledInput,
    /// The state x = [q, q̇] at each output sample (SI units, θ in rad).
    pub states: Vec<State>,
    /// Solver work counters.
    pub solver_stats: SolverStats,
    /// The nonlinear model, for a run with nonlinear features.
    pub nonlinear: Option<NonlinearModel>,
}

impl Integrated {
    /// Every time history of the run (the same numbers whenever it is computed).
    pub fn response(&self) -> Response {
        let v = self.run.speed_m_s();
        match &self.nonlinear {
            None => Response::from_states(&self.model, &self.input, &self.states, v),
            Some(nl) => Response::from_nonlinear_states(nl, &self.input, &self.states, v),
        }
    }

    /// The run with every output, as [`simulate`] returns it.
    pub fn into_simulation(self) -> Simulation {
        let response = self.response();
        Simulation {
            model: self.model,
            run: self.run,
            response,
            solver_stats: self.solver_stats,
            nonlinear: self.nonlinear,
        }
    }

    /// The run with every output, leaving `self` as it is.
    pub fn simulation(&self) -> Simulation {
        Simulation {
            model: self.model.clone(),
            run: self.run,
            response: self.response(),
            solver_stats: self.solver_stats,
            nonlinear: self.nonlinear.clone(),
        }
    }

    /// The method that integrated the run (`auto` resolved).
    pub fn solver_used(&self) -> crate::solver::SolverKind {
        self.run.solver.kind.resolve(self.nonlinear.is_some())
    }
}

/// Validate everything, sample the wheel inputs and integrate `vehicle` (with its nonlinear
/// characteristics unless they are neutral) on `road` with `run`: [`simulate`] without the
/// outputs, which are left to [`Integrated::response`].
pub fn integrate(vehicle: &Vehicle, road: &Profile, run: &RunConfig) -> Result<Integrated> {
    let (params, nonlinear) = (&vehicle.params, &vehicle.nonlinear);
    run.validate()?;
    crate::limits::check_memory(
        "time histories of the run",
        run.n_samples() as f64 * BYTES_PER_SAMPLE,
        "use fewer samples (a larger dt or a shorter duration), or a sweep, which keeps only \
         each case's metrics",
    )?;
    let nl = if nonlinear.is_linear() {
        None
    } else {
        Some(NonlinearModel::new(params, nonlinear)?)
    };
    let model = Model::new(params)?;
    let input = run.sample_input(road, params.wheelbase())?;
    let x0 = run.initial_state(&model, &input)?;
    let mut states = crate::limits::try_with_capacity(
        input.len(),
        "time histories of the run",
        "use fewer samples (a larger dt or a shorter duration)",
    )?;
    let mut keep = |_: usize, x: &State| states.push(*x);
    let solver_stats = match &nl {
        None => run.solver.integrate(&model, &input, &x0, &mut keep)?,
        Some(nl) => run.solver.integrate_nonlinear(nl, &input, &x0, &mut keep)?,
    };
    if let Some(k) = states.iter().position(|x| !x.iter().all(|v| v.is_finite())) {
        return Err(BusdynError::Numerical {
            what: run.solver.kind.resolve(nl.is_some()).name().into(),
            message: format!("non-finite state at t = {} s", k as f64 * run.dt_s),
        });
    }
    Ok(Integrated {
        model,
        run: *run,
        input,
        states,
        solver_stats,
        nonlinear: nl,
    })
}
