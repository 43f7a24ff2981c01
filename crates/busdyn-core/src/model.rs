//! The 6-DoF in-plane bus model (see docs/model.md): M, C, K assembled from a list of
//! spring–damper links, the 12-state state-space form, static axle loads, modal figures and output
//! maps.
//!
//! Coordinates from static equilibrium: `q = [z_d, z_s, z, θ, z_fa, z_ra]` (driver, seat, body
//! CG, body pitch — positive when the front rises —, front axle, rear axle), state `x = [q, q̇]`,
//! inputs `u = [ζ1, ζ2]` (road under the front and rear wheels) and their rates `u̇`.
//! Equations: `M q̈ + C q̇ + K q = F_k u + F_c u̇`, which are the paper's eqs. (1)–(6) with its two
//! misprints corrected (in (2) `−b_c ż` is `−b_c ż_d`; in (3) `−c_s z_ra` is `−c_ra z_ra`).

use nalgebra::{Complex, SMatrix, SVector};

use crate::error::{BusdynError, Result};
use crate::params::{BusParams, G};

/// Number of degrees of freedom.
pub const NQ: usize = 6;
/// Number of states (displacements and velocities).
pub const NX: usize = 12;
/// Number of road inputs (front and rear wheel).
pub const NU: usize = 2;

/// 6×6 matrix over the coordinates q.
pub type Mat6 = SMatrix<f64, NQ, NQ>;
/// Vector over the coordinates q.
pub type Vec6 = SVector<f64, NQ>;
/// 12×12 state matrix.
pub type Mat12 = SMatrix<f64, NX, NX>;
/// State vector x = [q, q̇].
pub type State = SVector<f64, NX>;
/// 12×2 input matrix.
pub type Mat12x2 = SMatrix<f64, NX, NU>;
/// Road inputs [ζ1, ζ2], m (or their rates, m/s).
pub type Input = SVector<f64, NU>;

/// Index of each coordinate in q.
pub mod dof {
    /// Driver vertical displacement z_d, m.
    pub const DRIVER: usize = 0;
    /// Seat vertical displacement z_s, m.
    pub const SEAT: usize = 1;
    /// Body CG vertical displacement z, m.
    pub const BODY: usize = 2;
    /// Body pitch θ, rad (front up positive).
    pub const PITCH: usize = 3;
    /// Front axle vertical displacement z_fa, m.
    pub const FRONT_AXLE: usize = 4;
    /// Rear axle vertical displacement z_ra, m.
    pub const REAR_AXLE: usize = 5;
    /// Short names used in output headers.
    pub const NAMES: [&str; 6] = ["driver", "seat", "body", "pitch", "front_axle", "rear_axle"];
}

/// One spring–damper element between two points of the model (or a point and the road).
#[derive(Debug, Clone)]
pub struct Link {
    /// Name used in outputs (`front_suspension`).
    pub name: &'static str,
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Viscous damping, N s/m.
    pub damping: f64,
    /// Relative displacement of the link as a row over q (extension positive for body links;
    /// for tyre links `e·q` is the axle displacement and the deflection is `ζ − e·q`).
    pub e: Vec6,
    /// Road input index for a link to the ground (tyres), `None` for internal links.
    pub ground: Option<usize>,
}

/// The links of the in-plane bus (the table in docs/model.md, "Links").
pub fn links(p: &BusParams) -> Vec<Link> {
    let row = |v: [f64; 6]| Vec6::from_row_slice(&v);
    vec![
        Link {
            name: "cushion",
            stiffness: p.c_c,
            damping: p.b_c,
            e: row([1.0, -1.0, 0.0, 0.0, 0.0, 0.0]),
            ground: None,
        },
        Link {
            name: "seat_suspension",
            stiffness: p.c_s,
            damping: p.b_s,
            e: row([0.0, 1.0, -1.0, -p.d, 0.0, 0.0]),
            ground: None,
        },
        Link {
            name: "front_suspension",
            stiffness: p.c_fa,
            damping: p.b_fa,
            e: row([0.0, 0.0, 1.0, p.a, -1.0, 0.0]),
            ground: None,
        },
        Link {
            name: "rear_suspension",
            stiffness: p.c_ra,
            damping: p.b_ra,
            e: row([0.0, 0.0, 1.0, -p.b, 0.0, -1.0]),
            ground: None,
        },
        Link {
            name: "front_tyre",
            stiffness: p.c_ft,
            damping: p.b_ft,
            e: row([0.0, 0.0, 0.0, 0.0, 1.0, 0.0]),
            ground: Some(0),
        },
        Link {
            name: "rear_tyre",
            stiffness: p.c_rt,
            damping: p.b_rt,
            e: row([0.0, 0.0, 0.0, 0.0, 0.0, 1.0]),
            ground: Some(1),
        },
    ]
}

/// The assembled linear model of one parameter set.
#[derive(Debug, Clone)]
pub struct Model {
    /// The parameters it was built from.
    pub params: BusParams,
    /// Mass matrix diag(m_d, m_s, m, J_y, m_fa, m_ra).
    pub mass: Mat6,
    /// Damping matrix C = Σ b e eᵀ, N s/m.
    pub damping: Mat6,
    /// Stiffness matrix K = Σ c e eᵀ, N/m.
    pub stiffness: Mat6,
    /// Generalised force per unit road elevation, F_k (N/m), columns [ζ1, ζ2].
    pub input_stiffness: SMatrix<f64, NQ, NU>,
    /// Generalised force per unit road rate, F_c (N s/m), columns [ζ̇1, ζ̇2].
    pub input_damping: SMatrix<f64, NQ, NU>,
    /// State matrix A of ẋ = A x + B0 u + B1 u̇, 1/s.
    pub a: Mat12,
    /// Input matrix for road elevation, B0.
    pub b0: Mat12x2,
    /// Input matrix for road rate, B1.
    pub b1: Mat12x2,
    /// Inverse mass matrix (diagonal).
    pub mass_inv: Mat6,
    /// The lower halves of A, B0 and B1: q̈ = A_q x + B_q u + B1_q u̇.
    acc: AccelerationMap,
    /// Static tyre loads [front, rear], N.
    pub static_loads: [f64; 2],
}

/// q̈ = A_q x + B_q u + B1_q u̇ (the lower halves of A, B0, B1) as column-major arrays, 1/s² and
/// 1/s: the one home of q̈'s arithmetic ([`Model::accelerations`] and the sweep's per-sample
/// code call it), on plain arrays so the 6-row columns vectorise in registers. The products
/// are summed from the first column on, nalgebra's gemv order, so the figures equal the
/// former `SMatrix` products bit for bit.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AccelerationMap {
    state: [[f64; NQ]; NX],
    input: [[f64; NQ]; NU],
    rate: [[f64; NQ]; NU],
}

impl AccelerationMap {
    /// Σ_j col_j · v_j, summed from the first column on (nalgebra's gemv order).
    #[inline(always)]
    fn product<const C: usize>(cols: &[[f64; NQ]; C], v: &[f64; C]) -> [f64; NQ] {
        let mut y = cols[0].map(|c| c * v[0]);
        for j in 1..C {
            for i in 0..NQ {
                y[i] += cols[j][i] * v[j];
            }
        }
        y
    }

    /// q̈ at state `x`, road `u` (m) and road rate `u_dot` (m/s), in q order.
    #[inline(always)]
    pub(crate) fn accelerations(
        &self,
        x: &[f64; NX],
        u: &[f64; NU],
        u_dot: &[f64; NU],
    ) -> [f64; NQ] {
        let ax = Self::product(&self.state, x);
        let bu = Self::product(&self.input, u);
        let br = Self::product(&self.rate, u_dot);
        std::array::from_fn(|i| (ax[i] + bu[i]) + br[i])
    }

    /// The change of q̈ when the road rate changes by `dr` at a fixed state
    /// ([`Model::rate_accelerations`]).
    #[inline(always)]
    pub(crate) fn rate_accelerations(&self, dr: &[f64; NU]) -> [f64; NQ] {
        Self::product(&self.rate, dr)
    }
}

/// The tyre-load law `Z = Z_st + c_t (ζ − z_axle) + b_t (ζ̇ − ż_axle)` of both axles: its one
/// home ([`Model::tyre_loads`] and the sweep's per-sample code call it), a small value a loop
/// keeps at hand.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TyreLoadMap {
    /// Static loads Z_st [front, rear], N.
    static_n: [f64; 2],
    /// Tyre stiffness c_t, N/m.
    stiffness_n_m: [f64; 2],
    /// Tyre damping b_t, N s/m.
    damping_n_s_m: [f64; 2],
}

impl TyreLoadMap {
    /// Tyre loads [front, rear], N, at state `x`, road `u` (m) and road rate `u_dot` (m/s).
    #[inline(always)]
    pub(crate) fn loads<X, U>(&self, x: &X, u: &U, u_dot: &U) -> [f64; 2]
    where
        X: std::ops::Index<usize, Output = f64> + ?Sized,
        U: std::ops::Index<usize, Output = f64> + ?Sized,
    {
        let (z, c, b) = (&self.static_n, &self.stiffness_n_m, &self.damping_n_s_m);
        let (f, r) = (dof::FRONT_AXLE, dof::REAR_AXLE);
        [
            z[0] + c[0] * (u[0] - x[f]) + b[0] * (u_dot[0] - x[NQ + f]),
            z[1] + c[1] * (u[1] - x[r]) + b[1] * (u_dot[1] - x[NQ + r]),
        ]
    }
}

impl Model {
    /// Validate the parameters and assemble M, C, K and the state-space matrices.
    pub fn new(params: &BusParams) -> Result<Self> {
        params.validate()?;
        let p = *params;
        let mass = Mat6::from_diagonal(&Vec6::from_row_slice(&[
            p.m_d, p.m_s, p.m, p.j_y, p.m_fa, p.m_ra,
        ]));
        let mut damping = Mat6::zeros();
        let mut stiffness = Mat6::zeros();
        let mut input_stiffness = SMatrix::<f64, NQ, NU>::zeros();
        let mut input_damping = SMatrix::<f64, NQ, NU>::zeros();
        for l in links(&p) {
            let eet = l.e * l.e.transpose();
            stiffness += eet * l.stiffness;
            damping += eet * l.damping;
            if let Some(j) = l.ground {
                // Tyre force c(ζ − e·q) + b(ζ̇ − e·q̇) acts along e.
                input_stiffness.set_column(j, &(l.e * l.stiffness));
                input_damping.set_column(j, &(l.e * l.damping));
            }
        }
        check_conditioning(&p, &mass, &stiffness, &damping)?;
        let mass_inv = Mat6::from_diagonal(&mass.diagonal().map(|m| 1.0 / m));
        let mut a = Mat12::zeros();
        a.fixed_view_mut::<NQ, NQ>(0, NQ)
            .copy_from(&Mat6::identity());
        a.fixed_view_mut::<NQ, NQ>(NQ, 0)
            .copy_from(&(-mass_inv * stiffness));
        a.fixed_view_mut::<NQ, NQ>(NQ, NQ)
            .copy_from(&(-mass_inv * damping));
        let mut b0 = Mat12x2::zeros();
        b0.fixed_view_mut::<NQ, NU>(NQ, 0)
            .copy_from(&(mass_inv * input_stiffness));
        let mut b1 = Mat12x2::zeros();
        b1.fixed_view_mut::<NQ, NU>(NQ, 0)
            .copy_from(&(mass_inv * input_damping));
        if let Some(v) = a
            .iter()
            .chain(b0.iter())
            .chain(b1.iter())
            .find(|v| !v.is_finite())
        {
            return Err(BusdynError::invalid(
                "vehicle parameters",
                format!("a state-matrix entry of {v}"),
                "parameters whose ratios (stiffness or damping over mass) are finite numbers",
            ));
        }
        Ok(Self {
            params: p,
            mass,
            damping,
            stiffness,
            input_stiffness,
            input_damping,
            a,
            b0,
            b1,
            mass_inv,
            acc: AccelerationMap {
                state: std::array::from_fn(|j| std::array::from_fn(|i| a[(NQ + i, j)])),
                input: std::array::from_fn(|j| std::array::from_fn(|i| b0[(NQ + i, j)])),
                rate: std::array::from_fn(|j| std::array::from_fn(|i| b1[(NQ + i, j)])),
            },
            static_loads: static_loads(&p),
        })
    }

    /// Right-hand side ẋ = A x + B0 u + B1 u̇.
    #[inline]
    pub fn rhs(&self, x: &State, u: &Input, u_dot: &Input) -> State {
        self.a * x + self.b0 * u + self.b1 * u_dot
    }

    /// Accelerations q̈ = M⁻¹(F_k u + F_c u̇ − K q − C q̇), in q order.
    #[inline]
    pub fn accelerations(&self, x: &State, u: &Input, u_dot: &Input) -> Vec6 {
        Vec6::from(
            self.acc
                .accelerations(x.as_ref(), &(*u).into(), &(*u_dot).into()),
        )
    }

    /// q̈'s maps as plain arrays for a per-sample loop ([`AccelerationMap`]).
    pub(crate) fn acceleration_map(&self) -> &AccelerationMap {
        &self.acc
    }

    /// The change of q̈ when the road rate changes by `dr` (m/s) at a fixed state: the tyre
    /// damping's share, `M⁻¹ F_c dr`.
    #[inline]
    pub fn rate_accelerations(&self, dr: &Input) -> Vec6 {
        Vec6::from(self.acc.rate_accelerations(&(*dr).into()))
    }

    /// Total tyre loads [front, rear], N: `Z = Z_st + c_t (ζ − z_axle) + b_t (ζ̇ − ż_axle)`.
    #[inline(always)]
    pub fn tyre_loads<X, U>(&self, x: &X, u: &U, u_dot: &U) -> [f64; 2]
    where
        X: std::ops::Index<usize, Output = f64> + ?Sized,
        U: std::ops::Index<usize, Output = f64> + ?Sized,
    {
        self.tyre_load_map().loads(x, u, u_dot)
    }

    /// The tyre-load law's constants, by value, for a per-sample loop ([`TyreLoadMap`]).
    pub(crate) fn tyre_load_map(&self) -> TyreLoadMap {
        let p = &self.params;
        TyreLoadMap {
            static_n: self.static_loads,
            stiffness_n_m: [p.c_ft, p.c_rt],
            damping_n_s_m: [p.b_ft, p.b_rt],
        }
    }

    /// Driver vertical acceleration z̈_d, m/s² (depends on the state only).
    #[inline]
    pub fn driver_acceleration(&self, x: &State) -> f64 {
        let p = &self.params;
        let rel = x[dof::DRIVER] - x[dof::SEAT];
        let rel_v = x[NQ + dof::DRIVER] - x[NQ + dof::SEAT];
        -(p.c_c * rel + p.b_c * rel_v) / p.m_d
    }

    /// Static equilibrium for a constant road lift `u`: the q with K q = F_k u (velocities 0).
    pub fn static_deflection(&self, u: &Input) -> Result<Vec6> {
        if !u.iter().all(|v| v.is_finite()) {
            return Err(BusdynError::invalid(
                "road lift (m)",
                format!("{}, {}", u[0], u[1]),
                "finite elevations",
            ));
        }
        let rhs = self.input_stiffness * u;
        self.stiffness
            .cholesky()
            .map(|ch| ch.solve(&rhs))
            .ok_or_else(|| BusdynError::Numerical {
                what: "static equilibrium".into(),
                message: "the stiffness matrix is not positive definite".into(),
            })
    }

    /// Undamped natural frequencies from `K φ = ω² M φ`, ascending, Hz.
    pub fn natural_frequencies_hz(&self) -> [f64; NQ] {
        // M is diagonal, so M^{-1/2} K M^{-1/2} is symmetric with the same eigenvalues ω².
        let s = Mat6::from_diagonal(&self.mass.diagonal().map(|m| 1.0 / m.sqrt()));
        let sym = s * self.stiffness * s;
        let mut w2: Vec<f64> = sym.symmetric_eigenvalues().iter().copied().collect();
        w2.sort_by(f64::total_cmp);
        let mut f = [0.0; NQ];
        for (fi, w) in f.iter_mut().zip(w2) {
            *fi = w.max(0.0).sqrt() / (2.0 * std::f64::consts::PI);
        }
        f
    }

    /// Eigenvalues of the 12×12 state matrix A, 1/s, sorted by real part then imaginary part.
    pub fn eigenvalues(&self) -> Vec<Complex<f64>> {
        let mut ev: Vec<Complex<f64>> = self.a.complex_eigenvalues().iter().copied().collect();
        ev.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        ev
    }
}

/// Largest condition number (largest over smallest eigenvalue) the mass or the stiffness
/// matrix may have. Double precision carries 16 digits; a model whose masses or stiffnesses
/// span more than 10¹² leaves its slow modes to rounding (eigenvalues with positive real
/// parts, damping ratios of −100 %, every mode named after the heaviest body). The IK-301's
/// are about 5·10³ (M) and 10³ (K).
pub const MAX_CONDITION: f64 = 1e12;

/// Refuse parameters whose mass or stiffness matrix is too ill-conditioned for the model to
/// mean anything numerically ([`MAX_CONDITION`]), naming the parameters at the extremes.
fn check_conditioning(p: &BusParams, mass: &Mat6, stiffness: &Mat6, damping: &Mat6) -> Result<()> {
    let names = ["m_d", "m_s", "m", "j_y", "m_fa", "m_ra"];
    let m = mass.diagonal();
    let (lo, hi) = (m.argmin(), m.argmax());
    let cond_m = hi.1 / lo.1;
    // Validated masses are finite and positive: the ratio is finite or +inf, never NaN.
    if cond_m > MAX_CONDITION {
        return Err(BusdynError::invalid(
            format!(
                "vehicle parameters (masses from {} = {:e} to {} = {:e})",
                names[lo.0], lo.1, names[hi.0], hi.1
            ),
            format!("condition of M {cond_m:.1e}"),
            format!(
                "masses and inertia within a factor {MAX_CONDITION:e} of each other: beyond it \
                 the model is numerically meaningless (its slow modes are rounding, so modes, \
                 responses and runs would be noise)"
            ),
        ));
    }
    let ev = stiffness.symmetric_eigenvalues();
    let (k_lo, k_hi) = (ev.min(), ev.max());
    let cond_k = k_hi / k_lo;
    if k_lo <= 0.0 || cond_k.is_nan() || cond_k > MAX_CONDITION {
        let c = [
            ("c_c", p.c_c),
            ("c_s", p.c_s),
            ("c_fa", p.c_fa),
            ("c_ra", p.c_ra),
            ("c_ft", p.c_ft),
            ("c_rt", p.c_rt),
        ];
        let min = c.iter().min_by(|x, y| x.1.total_cmp(&y.1)).expect("six");
        let max = c.iter().max_by(|x, y| x.1.total_cmp(&y.1)).expect("six");
        return Err(BusdynError::invalid(
            format!(
                "vehicle parameters (stiffnesses from {} = {:e} to {} = {:e} N/m)",
                min.0, min.1, max.0, max.1
            ),
            format!("condition of K {cond_k:.1e}"),
            format!(
                "a stiffness matrix with condition at most {MAX_CONDITION:e}: beyond it the \
                 model is numerically meaningless (its static deflections and slow modes are \
                 rounding)"
            ),
        ));
    }
    // Time scales: the eigenvalues of A lie between about ω_min²/β_max (a mode overdamped by
    // the strongest damper) and max(ω_max, β_max), with ω² the eigenvalues of M^-½ K M^-½ and β
    // those of M^-½ C M^-½; their spread is about S², S = max(ω_max, β_max)/ω_min.
    let s_half = Mat6::from_diagonal(&m.map(|v| 1.0 / v.sqrt()));
    let w2 = (s_half * stiffness * s_half).symmetric_eigenvalues();
    let beta = (s_half * damping * s_half).symmetric_eigenvalues().max();
    let (w_min, w_max) = (w2.min().max(0.0).sqrt(), w2.max().sqrt());
    let spread = w_max.max(beta) / w_min;
    if w_min <= 0.0 || spread.is_nan() || spread > MAX_TIME_SCALE_SPREAD {
        return Err(BusdynError::invalid(
            format!(
                "vehicle parameters (undamped frequencies {w_min:.3e} to {w_max:.3e} rad/s, \
                 damping rates up to {beta:.3e} 1/s)"
            ),
            format!("time-scale spread {spread:.1e}"),
            format!(
                "a fastest rate at most {MAX_TIME_SCALE_SPREAD:e} times the slowest frequency: \
                 beyond it the model's eigenvalues span more than the 16 digits of a double and \
                 it is numerically meaningless (check the dampings against the stiffnesses and \
                 masses)"
            ),
        ));
    }
    Ok(())
}

/// Largest ratio of the model's fastest rate (undamped frequency or damping rate) to its
/// slowest undamped frequency (see [`Model::new`]); the IK-301's is about 25.
pub const MAX_TIME_SCALE_SPREAD: f64 = 1e6;

/// Static tyre loads [front, rear], N (docs/model.md, "Static tyre loads"): body weight at the CG,
/// driver and seat at distance d ahead of it, each axle's own weight on its axle.
pub fn static_loads(p: &BusParams) -> [f64; 2] {
    let l = p.wheelbase();
    let ds = (p.m_d + p.m_s) * G;
    [
        (p.m * G * p.b + ds * (p.b + p.d)) / l + p.m_fa * G,
        (p.m * G * p.a + ds * (p.a - p.d)) / l + p.m_ra * G,
    ]
}
