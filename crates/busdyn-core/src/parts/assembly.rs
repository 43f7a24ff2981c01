//! The linear model of a parts description (docs/vehicles.md, "Assembly"): coordinates, M, C,
//! K, the road-input matrices, the state space and the static state.

use nalgebra::{DMatrix, DVector};

use super::VehicleParts;
use crate::error::{BusdynError, Result};
use crate::params::G;

/// One coordinate of q: a body's bounce z_B (m, up positive) or pitch θ_B (rad, front up).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Coordinate {
    /// Index of the body in [`VehicleParts::bodies`].
    pub body: usize,
    /// Whether this is the body's pitch (else its bounce).
    pub pitch: bool,
}

/// A tyre: a link whose bottom is the road, with the road input it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Tyre {
    /// Index of the link in [`VehicleParts::links`].
    pub link: usize,
    /// Position of the tyre, m forward of the reference point.
    pub x_m: f64,
    /// Distance ahead of the rear-most tyre, m (zero for it): the rear-most tyre starts on the
    /// first point of the profile, this one `lead_m` further on, so at speed V its road input
    /// runs `lead_m / V` seconds ahead of the rear-most tyre's.
    pub lead_m: f64,
}

/// The static state under gravity from unloaded springs: K q = −W.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticState {
    /// Static displacements q_st (m and rad), in coordinate order.
    pub q: DVector<f64>,
    /// Every link's static force, N, in link order: its compression times its stiffness
    /// (positive pushes the top up).
    pub link_forces_n: Vec<f64>,
    /// Each tyre's static load, N, in tyre order (the static forces of the tyre links).
    pub tyre_loads_n: Vec<f64>,
}

/// The linear model `M q̈ + C q̇ + K q = F_k u + F_c u̇` of a parts description, with one road
/// input u_i (m) per tyre, and its state space `ẋ = A x + B0 u + B1 u̇`, `x = [q, q̇]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembly {
    /// The coordinates of q: for each body in order its bounce, then its pitch if it has a
    /// pitch inertia.
    pub coordinates: Vec<Coordinate>,
    /// The tyres, in link order; input i of u is the road under tyre i.
    pub tyres: Vec<Tyre>,
    /// Mass matrix (diagonal: masses, kg, and pitch inertias, kg m²).
    pub mass: DMatrix<f64>,
    /// Damping matrix C = Σ c g gᵀ over the links (g the link's compression row), N s/m.
    pub damping: DMatrix<f64>,
    /// Stiffness matrix K = Σ k g gᵀ, N/m.
    pub stiffness: DMatrix<f64>,
    /// Generalised force per unit road elevation F_k (nq × tyres), N/m.
    pub input_stiffness: DMatrix<f64>,
    /// Generalised force per unit road rate F_c (nq × tyres), N s/m.
    pub input_damping: DMatrix<f64>,
    /// State matrix A (2nq × 2nq), 1/s.
    pub a: DMatrix<f64>,
    /// Input matrix of the road elevations B0 (2nq × tyres).
    pub b0: DMatrix<f64>,
    /// Input matrix of the road rates B1 (2nq × tyres).
    pub b1: DMatrix<f64>,
    /// The static state under gravity.
    pub static_state: StaticState,
    /// For each body, the index of its bounce and of its pitch (if any) in q.
    body_dofs: Vec<(usize, Option<usize>)>,
    /// For each body, its centre of gravity x, m.
    body_x: Vec<f64>,
}

/// The coordinates of q for `parts`.
pub(super) fn coordinates(parts: &VehicleParts) -> Vec<Coordinate> {
    let mut c = Vec::new();
    for (body, b) in parts.bodies.iter().enumerate() {
        c.push(Coordinate { body, pitch: false });
        if b.pitch_inertia_kg_m2.is_some() {
            c.push(Coordinate { body, pitch: true });
        }
    }
    c
}

fn body_dofs(coords: &[Coordinate], n_bodies: usize) -> Vec<(usize, Option<usize>)> {
    (0..n_bodies)
        .map(|b| {
            let z = coords.iter().position(|c| c.body == b && !c.pitch);
            let t = coords.iter().position(|c| c.body == b && c.pitch);
            (z.expect("every body bounces"), t)
        })
        .collect()
}

/// Add `sign` times the displacement of point `x` of body `b` to `row`: `z_B + (x − x_B)·θ_B`.
fn add_point(row: &mut DVector<f64>, dofs: (usize, Option<usize>), x_body: f64, x: f64, sign: f64) {
    row[dofs.0] += sign;
    if let Some(t) = dofs.1 {
        row[t] += sign * (x - x_body);
    }
}

/// The compression rows g of the links (s = g·q, plus the road for a tyre), in link order.
fn compression_rows(parts: &VehicleParts, coords: &[Coordinate]) -> Vec<DVector<f64>> {
    let dofs = body_dofs(coords, parts.bodies.len());
    let index = |name: &str| parts.bodies.iter().position(|b| b.name == name);
    parts
        .links
        .iter()
        .map(|l| {
            let mut g = DVector::zeros(coords.len());
            let top = index(&l.top).expect("checked");
            add_point(&mut g, dofs[top], parts.bodies[top].x_m, l.x_m, -1.0);
            if let Some(bot) = index(&l.bottom) {
                add_point(&mut g, dofs[bot], parts.bodies[bot].x_m, l.x_m, 1.0);
            }
            g
        })
        .collect()
}

/// M, C and K of `parts` over `coords`.
pub(super) fn mass_damping_stiffness(
    parts: &VehicleParts,
    coords: &[Coordinate],
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let n = coords.len();
    let m = DMatrix::from_diagonal(&DVector::from_iterator(
        n,
        coords.iter().map(|c| {
            let b = &parts.bodies[c.body];
            if c.pitch {
                b.pitch_inertia_kg_m2
                    .expect("a pitch coordinate has an inertia")
            } else {
                b.mass_kg
            }
        }),
    ));
    let mut cm = DMatrix::zeros(n, n);
    let mut km = DMatrix::zeros(n, n);
    // Entry by entry (g_i g_j)·k summed over the links in order: the arithmetic of
    // `model::Model::new`, so a parts file of the IK-301 gives its matrices bit for bit.
    for (l, g) in parts.links.iter().zip(compression_rows(parts, coords)) {
        for j in 0..n {
            for i in 0..n {
                let gg = g[i] * g[j];
                km[(i, j)] += gg * l.stiffness_n_m;
                cm[(i, j)] += gg * l.damping_n_s_m;
            }
        }
    }
    (m, cm, km)
}

impl Assembly {
    /// Assemble the model of checked parts.
    pub fn new(parts: &VehicleParts) -> Result<Self> {
        let coords = coordinates(parts);
        let n = coords.len();
        let (mass, damping, stiffness) = mass_damping_stiffness(parts, &coords);
        let rows = compression_rows(parts, &coords);
        let tyre_links: Vec<usize> = (0..parts.links.len())
            .filter(|&i| parts.links[i].is_tyre())
            .collect();
        let rear = tyre_links
            .iter()
            .map(|&i| parts.links[i].x_m)
            .fold(f64::INFINITY, f64::min);
        let tyres: Vec<Tyre> = tyre_links
            .iter()
            .map(|&link| Tyre {
                link,
                x_m: parts.links[link].x_m,
                lead_m: parts.links[link].x_m - rear,
            })
            .collect();
        let nt = tyres.len();
        // A tyre's force k (u − (−g)·q) acts along −g (its top's point row).
        let mut input_stiffness = DMatrix::zeros(n, nt);
        let mut input_damping = DMatrix::zeros(n, nt);
        for (j, t) in tyres.iter().enumerate() {
            let l = &parts.links[t.link];
            let top = -&rows[t.link];
            input_stiffness.set_column(j, &(&top * l.stiffness_n_m));
            input_damping.set_column(j, &(&top * l.damping_n_s_m));
        }
        let inv: Vec<f64> = (0..n).map(|i| 1.0 / mass[(i, i)]).collect();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        let mut b0 = DMatrix::zeros(2 * n, nt);
        let mut b1 = DMatrix::zeros(2 * n, nt);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -inv[i] * stiffness[(i, j)];
                a[(n + i, n + j)] = -inv[i] * damping[(i, j)];
            }
            for j in 0..nt {
                b0[(n + i, j)] = inv[i] * input_stiffness[(i, j)];
                b1[(n + i, j)] = inv[i] * input_damping[(i, j)];
            }
        }
        if let Some(v) = a
            .iter()
            .chain(b0.iter())
            .chain(b1.iter())
            .find(|v| !v.is_finite())
        {
            return Err(BusdynError::invalid(
                format!("vehicle parts of \"{}\"", parts.name),
                format!("a state-matrix entry of {v}"),
                "parts whose ratios (stiffness or damping over mass) are finite numbers",
            ));
        }
        let static_state = static_state(parts, &coords, &stiffness, &rows, &tyres)?;
        Ok(Self {
            body_dofs: body_dofs(&coords, parts.bodies.len()),
            body_x: parts.bodies.iter().map(|b| b.x_m).collect(),
            coordinates: coords,
            tyres,
            mass,
            damping,
            stiffness,
            input_stiffness,
            input_damping,
            a,
            b0,
            b1,
            static_state,
        })
    }

    /// Number of coordinates nq (the state has 2nq entries).
    pub fn nq(&self) -> usize {
        self.coordinates.len()
    }

    /// Index in q of body `body`'s bounce and of its pitch (`None` for a bounce-only body).
    pub fn body_coordinates(&self, body: usize) -> (usize, Option<usize>) {
        self.body_dofs[body]
    }

    /// The row over q whose product with q is the vertical displacement (m) of point `x_m` of
    /// body `body`: `z_B + (x − x_B)·θ_B`.
    pub fn point_row(&self, body: usize, x_m: f64) -> DVector<f64> {
        let mut row = DVector::zeros(self.nq());
        add_point(&mut row, self.body_dofs[body], self.body_x[body], x_m, 1.0);
        row
    }
}

/// K q = −W (W the weights m_B g on the bounce coordinates), every link's force k·s and the
/// tyre loads.
fn static_state(
    parts: &VehicleParts,
    coords: &[Coordinate],
    stiffness: &DMatrix<f64>,
    rows: &[DVector<f64>],
    tyres: &[Tyre],
) -> Result<StaticState> {
    let w = DVector::from_iterator(
        coords.len(),
        coords.iter().map(|c| {
            if c.pitch {
                0.0
            } else {
                -parts.bodies[c.body].mass_kg * G
            }
        }),
    );
    let q = stiffness
        .clone()
        .cholesky()
        .map(|ch| ch.solve(&w))
        .ok_or_else(|| BusdynError::Numerical {
            what: "static state of the vehicle parts".into(),
            message: "the stiffness matrix is not positive definite".into(),
        })?;
    let link_forces_n: Vec<f64> = parts
        .links
        .iter()
        .zip(rows)
        .map(|(l, g)| l.stiffness_n_m * g.dot(&q))
        .collect();
    let tyre_loads_n = tyres.iter().map(|t| link_forces_n[t.link]).collect();
    Ok(StaticState {
        q,
        link_forces_n,
        tyre_loads_n,
    })
}
