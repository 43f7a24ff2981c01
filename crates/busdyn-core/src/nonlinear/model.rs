//! The nonlinear bus model: the same six links as the linear model, each with its own force law
//! ([`LinkLaw`]), assembled into `M q̈ = Σ e_i (F_i(s_i, ṡ_i) − F_st,i)`. Coordinates are measured
//! from static equilibrium as in the linear model, so gravity and the static link forces cancel.
//! See docs/nonlinear.md.

use serde::Serialize;

use super::events::ContactFlags;
use super::law::{DamperLaw, LinkLaw, SpringLaw, Stop};
use super::spec::{Nonlinear, SuspensionNonlinear, spring_law_table};
use crate::error::{BusdynError, Result};
use crate::model::{Input, Model, NQ, State, Vec6, dof};
use crate::params::{BusParams, G};

/// Index of each link in link-ordered arrays (the order of [`crate::model::links`]).
pub mod link {
    /// Driver on the seat cushion.
    pub const CUSHION: usize = 0;
    /// Seat suspension (seat on the body).
    pub const SEAT: usize = 1;
    /// Front axle suspension.
    pub const FRONT_SUSPENSION: usize = 2;
    /// Rear axle suspension.
    pub const REAR_SUSPENSION: usize = 3;
    /// Front tyres.
    pub const FRONT_TYRE: usize = 4;
    /// Rear tyres.
    pub const REAR_TYRE: usize = 5;
    /// Names used in outputs.
    pub const NAMES: [&str; 6] = [
        "cushion",
        "seat_suspension",
        "front_suspension",
        "rear_suspension",
        "front_tyre",
        "rear_tyre",
    ];
}

/// Number of links.
pub const NL: usize = 6;

/// Compression of each link from static equilibrium, m (positive when the link shortens; for a
/// tyre `ζ − z_axle`).
#[inline]
pub fn compressions<U: std::ops::Index<usize, Output = f64> + ?Sized>(
    p: &BusParams,
    q: &[f64],
    u: &U,
) -> [f64; NL] {
    let body = |arm: f64| q[dof::BODY] + arm * q[dof::PITCH];
    [
        q[dof::SEAT] - q[dof::DRIVER],
        body(p.d) - q[dof::SEAT],
        q[dof::FRONT_AXLE] - body(p.a),
        q[dof::REAR_AXLE] - body(-p.b),
        u[0] - q[dof::FRONT_AXLE],
        u[1] - q[dof::REAR_AXLE],
    ]
}

/// Static compression force of every link, N: the driver's weight on the cushion, driver and
/// seat on the seat suspension, the sprung weight shared by the lever rule, the axle loads on
/// the tyres. The structure is a tree, so these follow from statics alone.
pub fn static_link_forces(p: &BusParams) -> [f64; NL] {
    let l = p.wheelbase();
    let ds = (p.m_d + p.m_s) * G;
    let front = (p.m * G * p.b + ds * (p.b + p.d)) / l;
    let rear = (p.m * G * p.a + ds * (p.a - p.d)) / l;
    [
        p.m_d * G,
        ds,
        front,
        rear,
        front + p.m_fa * G,
        rear + p.m_ra * G,
    ]
}

/// The linear laws of the paper's model, link by link.
pub fn linear_laws(p: &BusParams) -> [LinkLaw; NL] {
    let f = static_link_forces(p);
    let cb = [
        (p.c_c, p.b_c),
        (p.c_s, p.b_s),
        (p.c_fa, p.b_fa),
        (p.c_ra, p.b_ra),
        (p.c_ft, p.b_ft),
        (p.c_rt, p.b_rt),
    ];
    std::array::from_fn(|i| LinkLaw::linear(f[i], cb[i].0, cb[i].1))
}

/// The per-sample quantities of [`NonlinearModel::sample`].
#[derive(Debug, Clone, Copy)]
pub struct LinkSample {
    /// Link compressions from static, m.
    pub s: [f64; NL],
    /// Link compression rates (road rate after the sample), m/s.
    pub v: [f64; NL],
    /// Link compression forces, N.
    pub f: [f64; NL],
    /// Accelerations with the road rate after the sample.
    pub acc: Vec6,
    /// Accelerations with the road rate before the sample.
    pub acc_left: Vec6,
    /// Contact and stop flags.
    pub flags: ContactFlags,
}

/// The nonlinear model of one parameter set.
#[derive(Debug, Clone, Serialize)]
pub struct NonlinearModel {
    /// The linear parameters (geometry, masses, and the c, b the nonlinear settings leave).
    pub params: BusParams,
    /// The nonlinear settings it was built from.
    pub nonlinear: Nonlinear,
    /// The force law of each link, in [`link`] order.
    pub laws: [LinkLaw; NL],
    /// Static tyre loads [front, rear], N.
    pub static_loads: [f64; 2],
    /// 1/m_d, 1/m_s, 1/m, 1/J_y, 1/m_fa, 1/m_ra: the right-hand side multiplies, never divides.
    #[serde(skip)]
    inv_mass: [f64; NQ],
    /// `(F_st, c, b, unilateral)` of each link whose spring and damper are linear without stops
    /// or blow-off: the right-hand side's fast path.
    #[serde(skip)]
    simple: [Option<(f64, f64, f64, bool)>; NL],
}

/// The fast-path coefficients of a law with linear spring and damper and no stops or blow-off.
fn simple_law(l: &LinkLaw) -> Option<(f64, f64, f64, bool)> {
    match (&l.spring, &l.damper, l.blowoff, l.bump_stop, l.rebound_stop) {
        (SpringLaw::Linear { c }, DamperLaw::Linear { b }, None, None, None) => {
            Some((l.static_force_n, *c, *b, l.unilateral))
        }
        _ => None,
    }
}

impl NonlinearModel {
    /// Validate, solve the static deflection of every tabulated spring and build the laws.
    pub fn new(params: &BusParams, nonlinear: &Nonlinear) -> Result<Self> {
        params.validate()?;
        Self::new_keyed(params, nonlinear).map_err(|(_, _, e)| e)
    }

    /// [`NonlinearModel::new`] for validated `params`, with errors that name the suspension
    /// and key at fault (for file:line messages).
    pub(crate) fn new_keyed(
        params: &BusParams,
        nonlinear: &Nonlinear,
    ) -> std::result::Result<Self, (&'static str, &'static str, BusdynError)> {
        nonlinear.validate_keyed()?;
        let mut laws = linear_laws(params);
        laws[link::CUSHION].unilateral = nonlinear.seat_separation;
        laws[link::FRONT_TYRE].unilateral = nonlinear.tyre_lift_off;
        laws[link::REAR_TYRE].unilateral = nonlinear.tyre_lift_off;
        for (i, name, s, b) in [
            (
                link::FRONT_SUSPENSION,
                "front",
                &nonlinear.front,
                params.b_fa,
            ),
            (link::REAR_SUSPENSION, "rear", &nonlinear.rear, params.b_ra),
            (link::SEAT, "seat", &nonlinear.seat, params.b_s),
        ] {
            apply_suspension(&mut laws[i], s, name, b).map_err(|e| (name, "spring_table", e))?;
        }
        let f = static_link_forces(params);
        let p = params;
        Ok(Self {
            params: *params,
            nonlinear: nonlinear.clone(),
            simple: std::array::from_fn(|i| simple_law(&laws[i])),
            laws,
            static_loads: [f[link::FRONT_TYRE], f[link::REAR_TYRE]],
            inv_mass: [p.m_d, p.m_s, p.m, p.j_y, p.m_fa, p.m_ra].map(|m| 1.0 / m),
        })
    }

    /// Compression force of every link, N (tyre loads at indices 4 and 5).
    #[inline]
    pub fn link_forces(&self, x: &State, u: &Input, u_dot: &Input) -> [f64; NL] {
        let q = x.as_slice();
        let s = compressions(&self.params, &q[..NQ], u);
        let v = compressions(&self.params, &q[NQ..], u_dot);
        self.forces_at(&s, &v)
    }

    /// Forces of every link at compressions `s` and rates `v`, N. (Written out: the
    /// optimiser does not inline `array::from_fn` here, and this is the hottest loop.)
    #[inline]
    fn forces_at(&self, s: &[f64; NL], v: &[f64; NL]) -> [f64; NL] {
        [
            self.force(0, s[0], v[0]),
            self.force(1, s[1], v[1]),
            self.force(2, s[2], v[2]),
            self.force(3, s[3], v[3]),
            self.force(4, s[4], v[4]),
            self.force(5, s[5], v[5]),
        ]
    }

    /// Force of link `i` at compression `s` and rate `v`, N.
    #[inline]
    fn force(&self, i: usize, s: f64, v: f64) -> f64 {
        match self.simple[i] {
            Some((f0, c, b, unilateral)) => {
                let f = f0 + c * s + b * v;
                if unilateral { f.max(0.0) } else { f }
            }
            None => self.laws[i].force(s, v),
        }
    }

    /// Everything the outputs need at one sample, computed once: link compressions, rates and
    /// forces with the road rate after the sample (`r_right`), the accelerations on both sides
    /// of it (they differ where the road rate jumps and the tyres are damped) and the flags.
    #[inline]
    pub fn sample(&self, x: &State, u: &Input, r_left: &Input, r_right: &Input) -> LinkSample {
        let q = x.as_slice();
        let s = compressions(&self.params, &q[..NQ], u);
        let v = compressions(&self.params, &q[NQ..], r_right);
        let f = self.forces_at(&s, &v);
        let acc = self.accelerations_from_link_forces(&f);
        let acc_left = if r_left == r_right {
            acc
        } else {
            let mut fl = f;
            for (j, t) in [link::FRONT_TYRE, link::REAR_TYRE].into_iter().enumerate() {
                fl[t] = self.force(t, s[t], v[t] + r_left[j] - r_right[j]);
            }
            self.accelerations_from_link_forces(&fl)
        };
        LinkSample {
            flags: self.contact_flags_at(&s, &v),
            s,
            v,
            f,
            acc,
            acc_left,
        }
    }

    /// Accelerations q̈, in q order.
    #[inline]
    pub fn accelerations(&self, x: &State, u: &Input, u_dot: &Input) -> Vec6 {
        self.accelerations_from_link_forces(&self.link_forces(x, u, u_dot))
    }

    /// Accelerations q̈ from the links' compression forces `f` (N).
    #[inline]
    pub fn accelerations_from_link_forces(&self, f: &[f64; NL]) -> Vec6 {
        let st = |i: usize| f[i] - self.laws[i].static_force_n;
        let (p, m) = (&self.params, &self.inv_mass);
        let (c, s, fr, r, ft, rt) = (st(0), st(1), st(2), st(3), st(4), st(5));
        Vec6::from([
            c * m[0],
            (s - c) * m[1],
            (fr + r - s) * m[2],
            (p.a * fr - p.b * r - p.d * s) * m[3],
            (ft - fr) * m[4],
            (rt - r) * m[5],
        ])
    }

    /// Right-hand side ẋ = [q̇, q̈].
    #[inline]
    pub fn rhs(&self, x: &State, u: &Input, u_dot: &Input) -> State {
        let a = self.accelerations(x, u, u_dot);
        let mut d = State::zeros();
        d.fixed_rows_mut::<NQ>(0).copy_from(&x.fixed_rows::<NQ>(NQ));
        d.fixed_rows_mut::<NQ>(NQ).copy_from(&a);
        d
    }

    /// Tyre loads [front, rear], N (never negative with tyre lift-off).
    #[inline]
    pub fn tyre_loads(&self, x: &State, u: &Input, u_dot: &Input) -> [f64; 2] {
        let f = self.link_forces(x, u, u_dot);
        [f[link::FRONT_TYRE], f[link::REAR_TYRE]]
    }

    /// The regime label of the whole model (see [`LinkLaw::regime`]), one value per smooth piece
    /// of the right-hand side.
    #[inline]
    pub fn regime(&self, x: &State, u: &Input, u_dot: &Input) -> u64 {
        let q = x.as_slice();
        let s = compressions(&self.params, &q[..NQ], u);
        let v = compressions(&self.params, &q[NQ..], u_dot);
        self.regime_at(&s, &v)
    }

    /// The regime label at link compressions `s` and rates `v`.
    #[inline]
    fn regime_at(&self, s: &[f64; NL], v: &[f64; NL]) -> u64 {
        let one = |i: usize| match self.simple[i] {
            Some((f0, c, b, true)) => u64::from(f0 + c * s[i] + b * v[i] <= 0.0),
            Some(_) => 0,
            None => self.laws[i].regime(s[i], v[i]),
        };
        // Each law's label fits in 22 bits; mix them so any change shows (written out, as in
        // `forces_at`).
        let mix = |h: u64, r: u64| h.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ r;
        let h = mix(mix(mix(one(0), one(1)), one(2)), one(3));
        mix(mix(h, one(4)), one(5))
    }

    /// [`NonlinearModel::rhs`] and [`NonlinearModel::regime`] from one pass over the links.
    #[inline]
    pub fn rhs_regime(&self, x: &State, u: &Input, u_dot: &Input) -> (State, u64) {
        let q = x.as_slice();
        let s = compressions(&self.params, &q[..NQ], u);
        let v = compressions(&self.params, &q[NQ..], u_dot);
        let a = self.accelerations_from_link_forces(&self.forces_at(&s, &v));
        let mut d = State::zeros();
        d.fixed_rows_mut::<NQ>(0).copy_from(&x.fixed_rows::<NQ>(NQ));
        d.fixed_rows_mut::<NQ>(NQ).copy_from(&a);
        (d, self.regime_at(&s, &v))
    }

    /// Contact and stop state at state `x`, road `u` and rate `u_dot`.
    #[inline]
    pub fn contact_flags(&self, x: &State, u: &Input, u_dot: &Input) -> ContactFlags {
        let q = x.as_slice();
        let s = compressions(&self.params, &q[..NQ], u);
        let v = compressions(&self.params, &q[NQ..], u_dot);
        self.contact_flags_at(&s, &v)
    }

    /// Contact and stop state at link compressions `s` (m) and rates `v` (m/s).
    #[inline]
    pub fn contact_flags_at(&self, s: &[f64; NL], v: &[f64; NL]) -> ContactFlags {
        let on = |i: usize| !self.laws[i].separated(s[i], v[i]);
        let stops = [link::FRONT_SUSPENSION, link::REAR_SUSPENSION, link::SEAT]
            .map(|i| self.laws[i].stops_engaged(s[i]));
        ContactFlags {
            tyre_contact: [on(link::FRONT_TYRE), on(link::REAR_TYRE)],
            seat_contact: on(link::CUSHION),
            bump_stop: stops.map(|s| s.0),
            rebound_stop: stops.map(|s| s.1),
        }
    }

    /// The linear model with the same parameters (for static equilibrium on a sloped start).
    pub fn linear_model(&self) -> Result<Model> {
        Model::new(&self.params)
    }
}

/// Put one suspension's nonlinear settings into its law (`c`, `b` from the linear parameters).
fn apply_suspension(law: &mut LinkLaw, s: &SuspensionNonlinear, name: &str, b: f64) -> Result<()> {
    if let Some(t) = &s.damper_table {
        law.damper = DamperLaw::Table(s.damper_law_table(t, name)?);
    } else if s.rebound_ratio != 1.0 {
        let r = s.rebound_ratio;
        law.damper = DamperLaw::Asymmetric {
            compression: 2.0 * b / (1.0 + r),
            rebound: 2.0 * r * b / (1.0 + r),
        };
    }
    if let Some(v) = s.blowoff_velocity_m_s
        && s.blowoff_ratio != 1.0
    {
        law.blowoff = Some((v, s.blowoff_ratio));
    }
    if let Some(t) = &s.spring_table {
        let table = spring_law_table(t, name)?;
        let f_st = law.static_force_n;
        let s_static = table.inverse_within(f_st).ok_or_else(|| {
            BusdynError::invalid(
                format!("nonlinear {name}.spring_table force_n"),
                format!("{} to {} N", table.y[0], table.y[table.y.len() - 1]),
                format!(
                    "a range that holds the static load {f_st:.1} N of the {name} suspension \
                     (no static equilibrium inside the table: too soft or too stiff for the load)"
                ),
            )
        })?;
        law.spring = SpringLaw::Table { table, s_static };
    }
    if let (Some(g), Some(k)) = (s.bump_stop_gap_m, s.bump_stop_stiffness_n_m) {
        law.bump_stop = Some(Stop {
            gap_m: g,
            stiffness_n_m: k,
        });
    }
    if let (Some(g), Some(k)) = (s.rebound_stop_gap_m, s.rebound_stop_stiffness_n_m) {
        law.rebound_stop = Some(Stop {
            gap_m: g,
            stiffness_n_m: k,
        });
    }
    Ok(())
}
