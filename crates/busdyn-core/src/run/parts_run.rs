//! One run of any vehicle from parts (docs/vehicles.md, "Running a vehicle from parts"): the
//! road under every tyre, the initial state of [`RunConfig::initial`], the exact solver of any
//! state size and every output history by name.

use nalgebra::DVector;

use crate::error::{BusdynError, Result};
use crate::excitation::{RoadReference, line_fit};
use crate::parts::{Assembly, VehicleParts};
use crate::road::Profile;
use crate::solver::{FohDynamic, SolverKind};

use super::{InitialState, RunConfig};

/// Every time history of a run of a vehicle from parts, SI units, one value per output sample.
/// Forces are total (static + dynamic); accelerations are those of the linear model.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PartsResponse {
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Road elevation under each tyre (in [`Assembly::tyres`] order), m, referred to the road
    /// under the rear-most tyre at t = 0.
    pub road_m: Vec<Vec<f64>>,
    /// Road elevation rate under each tyre, m/s (right-continuous at the samples).
    pub road_rate_m_s: Vec<Vec<f64>>,
    /// Displacement of each coordinate (in [`Assembly::coordinates`] order) from the static
    /// state under gravity on unloaded springs, m (pitch in rad).
    pub displacement: Vec<Vec<f64>>,
    /// Velocity of each coordinate, m/s (pitch rate in rad/s).
    pub velocity: Vec<Vec<f64>>,
    /// Acceleration of each coordinate, m/s² (pitch in rad/s²).
    pub acceleration: Vec<Vec<f64>>,
    /// Force of every link (in link order), static + dynamic, N: positive compresses the link
    /// and pushes its top up; a tyre link's force is its tyre load.
    pub link_force_n: Vec<Vec<f64>>,
    /// Vertical acceleration of each sensor point `z̈_B + (x − x_B)·θ̈_B`, m/s².
    pub sensor_z_m_s2: Vec<Vec<f64>>,
    /// Fore-aft acceleration of each sensor from its body's pitch, `−h·θ̈_B`, m/s².
    pub sensor_x_m_s2: Vec<Vec<f64>>,
}

/// One named, unit-bearing column of a [`PartsResponse`].
pub struct PartsColumn<'a> {
    /// Header, e.g. `acc_driver_m_s2`.
    pub name: String,
    /// Values, one per sample.
    pub values: &'a [f64],
}

/// The result of [`simulate_parts`].
#[derive(Debug, Clone)]
pub struct PartsSimulation {
    /// The vehicle.
    pub parts: VehicleParts,
    /// Its linear model.
    pub assembly: Assembly,
    /// The run settings used.
    pub run: RunConfig,
    /// Every time history.
    pub response: PartsResponse,
    /// The datum, start and mean grade of the road under the tyres.
    pub road_reference: RoadReference,
}

impl PartsSimulation {
    /// Every column in CSV order: `t_s`, `road_<tyre>_m`, `road_rate_<tyre>_m_s`,
    /// `acc_<body>_m_s2` per body, `pitch_acc_<body>_rad_s2` per pitching body,
    /// `tyre_load_<tyre>_n`, `force_<link>_n` per link, `acc_<sensor>_z_m_s2` and
    /// `acc_<sensor>_x_m_s2`.
    pub fn columns<'a>(&'a self) -> Vec<PartsColumn<'a>> {
        let (p, a, r) = (&self.parts, &self.assembly, &self.response);
        let mut c = vec![PartsColumn {
            name: "t_s".into(),
            values: &r.t_s,
        }];
        let mut push = |name: String, values: &'a [f64]| {
            c.push(PartsColumn { name, values });
        };
        let tyre = |i: usize| &p.links()[a.tyres[i].link].name;
        for (i, v) in r.road_m.iter().enumerate() {
            push(format!("road_{}_m", tyre(i)), v);
        }
        for (i, v) in r.road_rate_m_s.iter().enumerate() {
            push(format!("road_rate_{}_m_s", tyre(i)), v);
        }
        for (c, v) in a.coordinates.iter().zip(&r.acceleration) {
            let name = &p.bodies()[c.body].name;
            match c.pitch {
                false => push(format!("acc_{name}_m_s2"), v),
                true => push(format!("pitch_acc_{name}_rad_s2"), v),
            }
        }
        for (i, t) in a.tyres.iter().enumerate() {
            push(format!("tyre_load_{}_n", tyre(i)), &r.link_force_n[t.link]);
        }
        for (l, v) in p.links().iter().zip(&r.link_force_n) {
            push(format!("force_{}_n", l.name), v);
        }
        for (s, (z, x)) in p
            .sensors()
            .iter()
            .zip(r.sensor_z_m_s2.iter().zip(&r.sensor_x_m_s2))
        {
            push(format!("acc_{}_z_m_s2", s.name), z);
            push(format!("acc_{}_x_m_s2", s.name), x);
        }
        c
    }

    /// The column called `name`, if any.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns()
            .into_iter()
            .find(|c| c.name == name)
            .map(|c| c.values)
    }

    /// The acceleration history (m/s²) of body `name`'s bounce, if there is such a body.
    pub fn body_acceleration(&self, name: &str) -> Option<&[f64]> {
        let b = self.parts.bodies().iter().position(|b| b.name == name)?;
        let (z, _) = self.assembly.body_coordinates(b);
        Some(&self.response.acceleration[z])
    }

    /// The load history (N) of tyre `i` (in [`Assembly::tyres`] order).
    pub fn tyre_load(&self, i: usize) -> &[f64] {
        &self.response.link_force_n[self.assembly.tyres[i].link]
    }
}

/// Simulate a vehicle from parts on `road` with `run`: the road under every tyre (the
/// rear-most tyre on the profile's first point), the initial state of `run.initial`, the exact
/// solver ([`FohDynamic`]; `auto` and `exact` select it) and every output history. For the
/// IK-301 parts file the histories equal [`super::simulate`]'s for the preset (bit for bit
/// where the order of arithmetic is the same).
pub fn simulate_parts(
    parts: &VehicleParts,
    road: &Profile,
    run: &RunConfig,
) -> Result<PartsSimulation> {
    run.validate()?;
    if let Some(x) = run.front_start_m {
        return Err(BusdynError::invalid(
            "front-wheel start (m) of a vehicle from parts",
            x,
            "no start (the rear-most tyre starts on the profile's first point); a chosen start \
             is not yet available for vehicles from parts",
        ));
    }
    if !matches!(run.solver.kind, SolverKind::Exact | SolverKind::Auto) {
        return Err(BusdynError::invalid(
            "solver of a vehicle from parts",
            run.solver.kind.name(),
            "exact or auto (RK4 and dopri5 are not yet available for vehicles from parts)",
        ));
    }
    let asm = parts.assemble()?;
    let n = run.n_samples();
    let columns = 3 * asm.nq() + 2 * asm.tyres.len() + parts.links().len();
    crate::limits::check_memory(
        "time histories of the run",
        n as f64 * ((columns + 2 * parts.sensors().len() + 2) * 8) as f64,
        "use fewer samples (a larger dt or a shorter duration)",
    )?;
    let u = asm.road_inputs(road, run.speed_m_s(), run.dt_s, n)?;
    let road_reference = reference(&asm, road, &u, run);
    let x0 = initial_state(&asm, &u, &road_reference, run)?;
    let foh = FohDynamic::from_assembly(&asm, run.dt_s)?;
    let mut out = Outputs::new(parts, &asm, n);
    foh.run(&u, &x0, &mut |k, x| out.push(k, x, &u, run.dt_s))?;
    if let Some(k) = out.first_non_finite {
        return Err(BusdynError::Numerical {
            what: "exact".into(),
            message: format!("non-finite state at t = {} s", k as f64 * run.dt_s),
        });
    }
    Ok(PartsSimulation {
        response: out.finish(n, run.dt_s),
        parts: parts.clone(),
        assembly: asm,
        run: *run,
        road_reference,
    })
}

/// The reference of the tyres' inputs `u` (sample-major): datum, start, mean grade (the mean
/// of every tyre's least-squares slope) and roughness, as [`crate::excitation::WheelPath`]
/// gives them for two wheels.
fn reference(asm: &Assembly, road: &Profile, u: &[f64], run: &RunConfig) -> RoadReference {
    let m = asm.tyres.len();
    let samples = u.len() / m;
    let spread = asm.tyres.iter().map(|t| t.lead_m).fold(0.0, f64::max);
    let (first, _) = road.span();
    let s0 = first + spread;
    let fits: Vec<(f64, f64)> = (0..m)
        .map(|j| line_fit((0..samples).map(|k| u[k * m + j])))
        .collect();
    let ds = run.speed_m_s() * run.dt_s;
    let mean_grade = fits.iter().map(|f| f.1).sum::<f64>() / m as f64 / ds;
    let mut ss = 0.0;
    for k in 0..samples {
        for (j, (a, b)) in fits.iter().enumerate() {
            let e = u[k * m + j] - (a + b * k as f64);
            ss += e * e;
        }
    }
    let front = (0..m).max_by(|&i, &j| asm.tyres[i].lead_m.total_cmp(&asm.tyres[j].lead_m));
    let rear = (0..m).min_by(|&i, &j| asm.tyres[i].lead_m.total_cmp(&asm.tyres[j].lead_m));
    RoadReference {
        datum_m: road.cursor().at(s0 - spread),
        rear_start_m: s0 - spread,
        front_start_m: s0,
        mean_grade,
        start_height_difference_m: match (front, rear) {
            (Some(f), Some(r)) if samples > 0 => u[f] - u[r],
            _ => 0.0,
        },
        roughness_rms_m: (ss / (m * samples).max(1) as f64).sqrt(),
        nonuniform_spacing_m: road.spacing_range_if_nonuniform(),
        suspect_units: road.suspect_units,
    }
}

/// The static deflection `K⁻¹ F_k u` (from the static state under gravity) for road lifts `u`.
fn static_deflection(asm: &Assembly, u: &DVector<f64>) -> Result<DVector<f64>> {
    let rhs = &asm.input_stiffness * u;
    asm.stiffness
        .clone()
        .cholesky()
        .map(|ch| ch.solve(&rhs))
        .ok_or_else(|| BusdynError::Numerical {
            what: "static equilibrium".into(),
            message: "the stiffness matrix is not positive definite".into(),
        })
}

/// The initial state: zero (the paper's), or static equilibrium on the road under every tyre
/// at t = 0 moving with the mean grade's rigid heave `K⁻¹ F_k (V·g)`, as
/// [`RunConfig::initial_state`] for two wheels.
fn initial_state(
    asm: &Assembly,
    u: &[f64],
    reference: &RoadReference,
    run: &RunConfig,
) -> Result<DVector<f64>> {
    let (nq, m) = (asm.nq(), asm.tyres.len());
    let mut x = DVector::zeros(2 * nq);
    if run.initial == InitialState::Zero || u.len() < m {
        return Ok(x);
    }
    let q = static_deflection(asm, &DVector::from_column_slice(&u[..m]))?;
    x.rows_mut(0, nq).copy_from(&q);
    let r = reference.grade_rate_m_s(run.speed_m_s());
    if r != 0.0 {
        let v = static_deflection(asm, &DVector::from_element(m, r))?;
        x.rows_mut(nq, nq).copy_from(&v);
    }
    Ok(x)
}

/// A point of a body: its bounce and pitch coordinates and lever `x − x_B`, m.
#[derive(Debug, Clone, Copy)]
struct Point {
    z: usize,
    pitch: Option<(usize, f64)>,
}

impl Point {
    fn new(asm: &Assembly, parts: &VehicleParts, body: usize, x_m: f64) -> Self {
        let (z, t) = asm.body_coordinates(body);
        Self {
            z,
            pitch: t.map(|t| (t, x_m - parts.bodies()[body].x_m)),
        }
    }

    /// `v_z + lever·v_θ` over the slice `v` of coordinates.
    #[inline]
    fn of(&self, v: &[f64]) -> f64 {
        match self.pitch {
            None => v[self.z],
            Some((t, lever)) => v[self.z] + lever * v[t],
        }
    }
}

/// A link's law: static force plus stiffness and damping on its compression
/// `s = bottom − top` (the bottom of a tyre is the road input `road`).
#[derive(Debug, Clone, Copy)]
struct LinkLaw {
    top: Point,
    bottom: Option<Point>,
    road: Option<usize>,
    static_n: f64,
    k: f64,
    c: f64,
}

/// The output histories as the solver hands over each state.
struct Outputs {
    nq: usize,
    /// Rows of A, B0 and B1 for q̈ as columns (j-major), nalgebra's gemv order.
    a_cols: Vec<Vec<f64>>,
    b0_cols: Vec<Vec<f64>>,
    b1_cols: Vec<Vec<f64>>,
    links: Vec<LinkLaw>,
    sensors: Vec<(Point, Option<usize>, f64)>,
    r: PartsResponse,
    acc: Vec<f64>,
    first_non_finite: Option<usize>,
}

impl Outputs {
    fn new(parts: &VehicleParts, asm: &Assembly, n: usize) -> Self {
        let nq = asm.nq();
        let cols = |m: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
            (0..m.ncols())
                .map(|j| (0..nq).map(|i| m[(nq + i, j)]).collect())
                .collect()
        };
        let index = |name: &str| parts.bodies().iter().position(|b| b.name == name);
        let links = parts
            .links()
            .iter()
            .enumerate()
            .map(|(i, l)| LinkLaw {
                top: Point::new(asm, parts, index(&l.top).expect("checked"), l.x_m),
                bottom: index(&l.bottom).map(|b| Point::new(asm, parts, b, l.x_m)),
                road: asm.tyres.iter().position(|t| t.link == i),
                static_n: asm.static_state.link_forces_n[i],
                k: l.stiffness_n_m,
                c: l.damping_n_s_m,
            })
            .collect();
        let sensors = parts
            .sensors()
            .iter()
            .map(|s| {
                let b = index(&s.body).expect("checked");
                let p = Point::new(asm, parts, b, s.x_m);
                (p, p.pitch.map(|(t, _)| t), s.height_m)
            })
            .collect();
        let hist = |k: usize| (0..k).map(|_| Vec::with_capacity(n)).collect::<Vec<_>>();
        let m = asm.tyres.len();
        Self {
            nq,
            a_cols: cols(&asm.a),
            b0_cols: cols(&asm.b0),
            b1_cols: cols(&asm.b1),
            r: PartsResponse {
                road_m: hist(m),
                road_rate_m_s: hist(m),
                displacement: hist(nq),
                velocity: hist(nq),
                acceleration: hist(nq),
                link_force_n: hist(parts.links().len()),
                sensor_z_m_s2: hist(parts.sensors().len()),
                sensor_x_m_s2: hist(parts.sensors().len()),
                ..PartsResponse::default()
            },
            links,
            sensors,
            acc: vec![0.0; nq],
            first_non_finite: None,
        }
    }

    /// Σ_j cols_j · v_j from the first column on, added into `y` (which starts empty).
    fn product(y: &mut [f64], cols: &[Vec<f64>], v: &[f64]) {
        for (j, (col, &vj)) in cols.iter().zip(v).enumerate() {
            for (yi, &ci) in y.iter_mut().zip(col) {
                *yi = if j == 0 { ci * vj } else { *yi + ci * vj };
            }
        }
    }

    /// Record sample `k` of state `x` on inputs `u` (sample-major) at step `h`.
    fn push(&mut self, k: usize, x: &[f64], u: &[f64], h: f64) {
        let nq = self.nq;
        let m = self.r.road_m.len();
        let samples = u.len() / m;
        let uk = &u[k * m..(k + 1) * m];
        // The right-continuous rate; the last sample takes the interval before it.
        let j = k.min(samples.saturating_sub(2));
        let rate: Vec<f64> = (0..m)
            .map(|i| match samples {
                0 | 1 => 0.0,
                _ => (u[(j + 1) * m + i] - u[j * m + i]) / h,
            })
            .collect();
        if self.first_non_finite.is_none() && !x.iter().all(|v| v.is_finite()) {
            self.first_non_finite = Some(k);
        }
        let (mut ax, mut bu, mut br) = (vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]);
        Self::product(&mut ax, &self.a_cols, x);
        Self::product(&mut bu, &self.b0_cols, uk);
        Self::product(&mut br, &self.b1_cols, &rate);
        for i in 0..nq {
            self.acc[i] = (ax[i] + bu[i]) + br[i];
            self.r.displacement[i].push(x[i]);
            self.r.velocity[i].push(x[nq + i]);
            self.r.acceleration[i].push(self.acc[i]);
        }
        for i in 0..m {
            self.r.road_m[i].push(uk[i]);
            self.r.road_rate_m_s[i].push(rate[i]);
        }
        let (q, qd) = (&x[..nq], &x[nq..]);
        for (l, f) in self.links.iter().zip(&mut self.r.link_force_n) {
            let (s, sd) = match (l.road, l.bottom) {
                (Some(t), _) => (uk[t] - l.top.of(q), rate[t] - l.top.of(qd)),
                (None, Some(b)) => (b.of(q) - l.top.of(q), b.of(qd) - l.top.of(qd)),
                (None, None) => unreachable!("a link's bottom is a body or the road"),
            };
            f.push(l.static_n + l.k * s + l.c * sd);
        }
        for ((p, t, h), (z, xs)) in self.sensors.iter().zip(
            self.r
                .sensor_z_m_s2
                .iter_mut()
                .zip(&mut self.r.sensor_x_m_s2),
        ) {
            z.push(p.of(&self.acc));
            xs.push(t.map_or(0.0, |t| -h * self.acc[t]));
        }
    }

    fn finish(mut self, n: usize, h: f64) -> PartsResponse {
        self.r.t_s = (0..n).map(|k| k as f64 * h).collect();
        self.r
    }
}
