//! The outputs whose frequency response busdyn evaluates, as rows over the state plus direct
//! road terms: `y = c·x + d0·u + d1·u̇`, with `x = [q, q̇]` and `u = [ζ1, ζ2]` (front, rear
//! wheel). Accelerations use the lower half of the state matrix, deflections and tyre loads
//! come from the model's list of spring–damper links, so a new link brings its outputs along.

use nalgebra::SVector;

use crate::model::{Model, NQ, NU, NX, dof, links};

/// One linear output `y = c·x + d0·u + d1·u̇` of the bus model.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Unit-bearing name of the output (`acc_driver_m_s2`, `load_front_tyre_n`).
    pub name: String,
    /// Unit of its frequency response per metre of road elevation (`1/s2`, `m/m`, `N/m`).
    pub frf_unit: &'static str,
    /// Row over the state x = [q, q̇].
    pub c: SVector<f64, NX>,
    /// Direct term on the road elevations [ζ1, ζ2].
    pub d0: [f64; NU],
    /// Direct term on the road rates [ζ̇1, ζ̇2].
    pub d1: [f64; NU],
}

impl Output {
    /// The output's value for state `x`, road `u` and road rate `u_dot`.
    pub fn value(&self, x: &SVector<f64, NX>, u: &[f64; NU], u_dot: &[f64; NU]) -> f64 {
        self.c.dot(x)
            + (0..NU)
                .map(|k| self.d0[k] * u[k] + self.d1[k] * u_dot[k])
                .sum::<f64>()
    }
}

fn is_angle(j: usize) -> bool {
    j == dof::PITCH
}

/// Displacement of coordinate `j` (m, θ in rad) — its frequency response is the transmissibility.
pub fn displacement(j: usize) -> Output {
    let mut c = SVector::<f64, NX>::zeros();
    c[j] = 1.0;
    Output {
        name: format!(
            "disp_{}_{}",
            dof::NAMES[j],
            if is_angle(j) { "rad" } else { "m" }
        ),
        frf_unit: if is_angle(j) { "rad/m" } else { "m/m" },
        c,
        d0: [0.0; NU],
        d1: [0.0; NU],
    }
}

/// Acceleration of coordinate `j` (m/s², θ̈ in rad/s²): row `6 + j` of `ẋ = A x + B0 u + B1 u̇`.
pub fn acceleration(model: &Model, j: usize) -> Output {
    let row = NQ + j;
    Output {
        name: format!(
            "acc_{}_{}",
            dof::NAMES[j],
            if is_angle(j) { "rad_s2" } else { "m_s2" }
        ),
        frf_unit: if is_angle(j) { "rad/(s2 m)" } else { "1/s2" },
        c: model.a.row(row).transpose(),
        d0: [model.b0[(row, 0)], model.b0[(row, 1)]],
        d1: [model.b1[(row, 0)], model.b1[(row, 1)]],
    }
}

/// Deflection of every link, m: `e·q` for a link inside the vehicle (extension positive), and
/// `ζ − e·q` for a tyre (compression positive), named `deflection_<link>_m`.
pub fn deflections(model: &Model) -> Vec<Output> {
    links(&model.params)
        .into_iter()
        .map(|l| {
            let mut c = SVector::<f64, NX>::zeros();
            let mut d0 = [0.0; NU];
            let sign = match l.ground {
                Some(k) => {
                    d0[k] = 1.0;
                    -1.0
                }
                None => 1.0,
            };
            c.fixed_rows_mut::<NQ>(0).copy_from(&(l.e * sign));
            Output {
                name: format!("deflection_{}_m", l.name),
                frf_unit: "m/m",
                c,
                d0,
                d1: [0.0; NU],
            }
        })
        .collect()
}

/// Dynamic tyre load of every link to the ground, N: `c_t (ζ − e·q) + b_t (ζ̇ − e·q̇)` (the
/// tyre damper's rate term included), named `load_<link>_n`. Front tyre first.
pub fn tyre_loads(model: &Model) -> Vec<Output> {
    links(&model.params)
        .into_iter()
        .filter_map(|l| {
            let k = l.ground?;
            let mut c = SVector::<f64, NX>::zeros();
            c.fixed_rows_mut::<NQ>(0).copy_from(&(-l.e * l.stiffness));
            c.fixed_rows_mut::<NQ>(NQ).copy_from(&(-l.e * l.damping));
            let (mut d0, mut d1) = ([0.0; NU], [0.0; NU]);
            d0[k] = l.stiffness;
            d1[k] = l.damping;
            Some(Output {
                name: format!("load_{}_n", l.name),
                frf_unit: "N/m",
                c,
                d0,
                d1,
            })
        })
        .collect()
}

/// Every output busdyn defines a frequency response for: the six displacements
/// (transmissibilities), the six accelerations, the deflection of every link and the dynamic
/// load of every tyre.
pub fn all_outputs(model: &Model) -> Vec<Output> {
    let mut v: Vec<Output> = (0..NQ).map(displacement).collect();
    v.extend((0..NQ).map(|j| acceleration(model, j)));
    v.extend(deflections(model));
    v.extend(tyre_loads(model));
    v
}
