//! Energy bookkeeping of a run (docs/energy.md): the energy each damper and tyre dissipates,
//! its mean power and the energy per km, and the run's energy balance
//! `W_road = ΔE_kin + ΔE_pot + E_diss`, for the linear and the nonlinear model alike.
//!
//! Between two output samples the state is interpolated by cubic Hermite polynomials through
//! the sampled states and their derivatives (the right-hand side at both ends, with the
//! interval's own road rate), which is fourth-order accurate in the output step. A link with
//! the linear law `F_st + c s + b ṡ` is integrated in closed form on that interpolant; any
//! other law by 4-point Gauss–Legendre quadrature of its power. The meter sees each sample
//! once, so sweeps need no stored histories.

use serde::Serialize;

use std::mem::MaybeUninit;

use crate::block::{BLOCK, SampleBlock};
use crate::excitation::SampledInput;
use crate::model::{Input, NQ, NU, NX, State, Vec6};
use crate::nonlinear::{LinkLaw, NL, SpringLaw, compressions, link};
use crate::params::BusParams;

/// One value per link: the dampers of the cushion, seat suspension, front and rear suspension,
/// and the front and rear tyres.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PerLink {
    /// Driver–seat cushion.
    pub cushion: f64,
    /// Seat suspension.
    pub seat_suspension: f64,
    /// Front axle suspension (its damper).
    pub front_suspension: f64,
    /// Rear axle suspension (its damper).
    pub rear_suspension: f64,
    /// Front tyres.
    pub front_tyre: f64,
    /// Rear tyres.
    pub rear_tyre: f64,
}

impl PerLink {
    /// From an array in link order.
    pub fn from_array(a: [f64; NL]) -> Self {
        Self {
            cushion: a[link::CUSHION],
            seat_suspension: a[link::SEAT],
            front_suspension: a[link::FRONT_SUSPENSION],
            rear_suspension: a[link::REAR_SUSPENSION],
            front_tyre: a[link::FRONT_TYRE],
            rear_tyre: a[link::REAR_TYRE],
        }
    }

    /// As an array in link order (see [`crate::nonlinear::link`]).
    pub fn to_array(&self) -> [f64; NL] {
        [
            self.cushion,
            self.seat_suspension,
            self.front_suspension,
            self.rear_suspension,
            self.front_tyre,
            self.rear_tyre,
        ]
    }

    /// Sum over the links.
    pub fn total(&self) -> f64 {
        self.to_array().iter().sum()
    }
}

/// The energy balance of a run, J: `road_work = kinetic_change + potential_change + dissipated
/// + residual`; the residual measures the time integration and quadrature error.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct EnergyBalance {
    /// Work done by the road on the tyres, `∫ Σ Z ζ̇ dt`, J.
    pub road_work_j: f64,
    /// Change of kinetic energy `½ q̇ᵀ M q̇`, J.
    pub kinetic_change_j: f64,
    /// Change of potential energy (gravity and elastic energy of springs, stops and tyres), J.
    pub potential_change_j: f64,
    /// Energy dissipated in all dampers and tyres, J.
    pub dissipated_j: f64,
    /// `road_work − kinetic_change − potential_change − dissipated`, J.
    pub residual_j: f64,
}

/// Dissipated energy and power of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Dissipation {
    /// Energy dissipated per link over the run, J.
    pub energy_j: PerLink,
    /// Mean dissipated power per link, W.
    pub mean_power_w: PerLink,
    /// Mean dissipated power of all links, W.
    pub total_mean_power_w: f64,
    /// Dissipated energy per km travelled, J/km.
    pub energy_per_km_j: f64,
    /// The energy balance the figures satisfy.
    pub balance: EnergyBalance,
}

/// Compression, its rate and its second derivative of each link at one end of an interval.
#[derive(Debug, Clone, Copy)]
struct LinkEnd {
    s: [f64; NL],
    v: [f64; NL],
    a: [f64; NL],
}

// 4-point Gauss–Legendre nodes and weights on [0, 1].
const GL_X: [f64; 4] = [
    0.069_431_844_202_973_71,
    0.330_009_478_207_571_9,
    0.669_990_521_792_428_1,
    0.930_568_155_797_026_3,
];
const GL_W: [f64; 4] = [
    0.173_927_422_568_726_9,
    0.326_072_577_431_273_1,
    0.326_072_577_431_273_1,
    0.173_927_422_568_726_9,
];

/// Cubic Hermite interpolant on τ ∈ [0, 1] through y0, y1 with scaled slopes d0 = h y0',
/// d1 = h y1'.
#[inline]
fn hermite(y0: f64, d0: f64, y1: f64, d1: f64, t: f64) -> f64 {
    let t2 = t * t;
    let t3 = t2 * t;
    (2.0 * t3 - 3.0 * t2 + 1.0) * y0
        + (t3 - 2.0 * t2 + t) * d0
        + (3.0 * t2 - 2.0 * t3) * y1
        + (t3 - t2) * d1
}

/// `420 ∫₀¹ p(τ)² dτ` of the cubic Hermite interpolant (the Hermite mass matrix's quadratic
/// form); sums of it are divided by 420 once, at the end.
#[inline(always)]
fn hermite_square_420(y0: f64, d0: f64, y1: f64, d1: f64) -> f64 {
    156.0 * (y0 * y0 + y1 * y1)
        + 4.0 * (d0 * d0 + d1 * d1)
        + 44.0 * (y0 * d0 - y1 * d1)
        + 108.0 * y0 * y1
        + 26.0 * (d0 * y1 - y0 * d1)
        - 6.0 * d0 * d1
}

/// `∫₀¹ p(τ)² dτ` of the cubic Hermite interpolant (the Hermite mass matrix / 420).
#[inline]
fn hermite_square_integral(y0: f64, d0: f64, y1: f64, d1: f64) -> f64 {
    hermite_square_420(y0, d0, y1, d1) / 420.0
}

/// The meter's per-link columns of one block ([`EnergyMeter::push_block`]): the link ends
/// (slot t + 1 is lane t) and each interval's increments. Left uninitialised, since zeroing
/// them for every block costs more than the block's arithmetic; only written slots are read.
struct LinkColumns {
    s: [[MaybeUninit<f64>; BLOCK + 1]; NL],
    v: [[MaybeUninit<f64>; BLOCK + 1]; NL],
    ha: [[MaybeUninit<f64>; BLOCK + 1]; NL],
    /// h·s̈ at the left limit of lane t (the accelerations with the rate before the sample).
    ha_left: [[MaybeUninit<f64>; BLOCK]; NL],
    /// [`hermite_square_420`] of each link's rate over the interval before lane t.
    square: [[MaybeUninit<f64>; BLOCK]; NL],
    /// The road's work on the front and rear tyres over the interval before lane t, J.
    work: [[MaybeUninit<f64>; BLOCK]; 2],
}

impl LinkColumns {
    #[inline(always)]
    fn new() -> Self {
        let u = MaybeUninit::uninit();
        Self {
            s: [[u; BLOCK + 1]; NL],
            v: [[u; BLOCK + 1]; NL],
            ha: [[u; BLOCK + 1]; NL],
            ha_left: [[u; BLOCK]; NL],
            square: [[u; BLOCK]; NL],
            work: [[u; BLOCK]; 2],
        }
    }

    #[inline(always)]
    fn set_end(&mut self, slot: usize, e: &LinkEnd) {
        for i in 0..NL {
            self.s[i][slot].write(e.s[i]);
            self.v[i][slot].write(e.v[i]);
            self.ha[i][slot].write(e.a[i]);
        }
    }

    /// # Safety
    /// `slot` must have been written by [`Self::set_end`].
    #[inline(always)]
    unsafe fn end(&self, slot: usize) -> LinkEnd {
        // SAFETY: the caller's promise.
        unsafe {
            LinkEnd {
                s: std::array::from_fn(|i| self.s[i][slot].assume_init()),
                v: std::array::from_fn(|i| self.v[i][slot].assume_init()),
                a: std::array::from_fn(|i| self.ha[i][slot].assume_init()),
            }
        }
    }
}

/// Streams the samples of a run and accumulates dissipation, road work and stored energy.
#[derive(Debug, Clone)]
pub struct EnergyMeter {
    params: BusParams,
    laws: [LinkLaw; NL],
    /// `(F_st, c, b, unilateral)` of links with a linear spring and damper and no stops or
    /// blow-off (all links of the linear model): their integrals are closed-form.
    simple: [Option<(f64, f64, f64, bool)>; NL],
    step_s: f64,
    /// h / 12, s (the Hermite integral of a compression).
    step_12_s: f64,
    /// The link state just after the previous sample (valid once `intervals` or `first_stored`
    /// says a sample was seen).
    prev: LinkEnd,
    dissipated: [f64; NL],
    /// Σ over the intervals of [`hermite_square_420`] of each link's compression rate, on the
    /// path of a model with only linear links: `E_i = b_i h Σ / 420` at the end.
    linear_sums: [f64; NL],
    road_work: f64,
    first_stored: Option<(f64, f64)>,
    last: Option<(State, Input)>,
    intervals: usize,
    /// A first sample was seen.
    seen_one: bool,
    /// The road rate of the interval before the next sample.
    prev_rate: Input,
    /// Damping of every link when all are linear and two-sided (the linear model): then a
    /// branch-free loop integrates them.
    all_linear: Option<[f64; NL]>,
    /// `(F_st, c)` of the front and rear tyre when they are linear (else zeros): the road work
    /// of the branch-free loop.
    tyre_spring: [(f64, f64); 2],
}

impl EnergyMeter {
    /// A meter for a model with these link laws, sampled at `step_s`.
    pub fn new(params: &BusParams, laws: &[LinkLaw; NL], step_s: f64) -> Self {
        let simple: [Option<(f64, f64, f64, bool)>; NL] = std::array::from_fn(|i| {
            let l = &laws[i];
            match (&l.spring, &l.damper, l.blowoff, l.bump_stop, l.rebound_stop) {
                (
                    SpringLaw::Linear { c },
                    crate::nonlinear::DamperLaw::Linear { b },
                    None,
                    None,
                    None,
                ) => Some((l.static_force_n, *c, *b, l.unilateral)),
                _ => None,
            }
        });
        Self {
            params: *params,
            laws: laws.clone(),
            simple,
            tyre_spring: [link::FRONT_TYRE, link::REAR_TYRE]
                .map(|t| simple[t].map_or((0.0, 0.0), |(f0, c, _, _)| (f0, c))),
            step_s,
            step_12_s: step_s / 12.0,
            prev: LinkEnd {
                s: [0.0; NL],
                v: [0.0; NL],
                a: [0.0; NL],
            },
            dissipated: [0.0; NL],
            linear_sums: [0.0; NL],
            road_work: 0.0,
            first_stored: None,
            last: None,
            intervals: 0,
            seen_one: false,
            prev_rate: Input::zeros(),
            all_linear: laws.iter().all(LinkLaw::is_linear).then(|| {
                std::array::from_fn(|i| match laws[i].damper {
                    crate::nonlinear::DamperLaw::Linear { b } => b,
                    _ => 0.0,
                })
            }),
        }
    }

    /// Add sample `k` of `input` with state `x` (samples in order, without gaps, from any
    /// first one). `acc_left` are the accelerations with the
    /// road rate of the interval before the sample, `acc_right` with the rate after it (they
    /// differ where the road rate jumps and the tyres are damped).
    pub fn push(
        &mut self,
        k: usize,
        x: &State,
        input: &SampledInput,
        acc_left: &Vec6,
        acc_right: &Vec6,
    ) {
        let u = input.samples[k];
        if self.first_stored.is_none() {
            self.first_stored = Some(self.stored(x, &u));
        }
        self.last = Some((*x, u));
        self.push_rate(x, &u, &input.rate(k), acc_left, acc_right);
    }

    /// [`Self::push`] of the next sample with its road elevation `u` and the rate after it
    /// `r_right` (`input.rate(k)`) already at hand, as a sweep's per-sample loop has them.
    #[inline]
    pub fn push_sample(
        &mut self,
        x: &State,
        u: &Input,
        r_right: &Input,
        acc_left: &Vec6,
        acc_right: &Vec6,
    ) {
        if self.first_stored.is_none() {
            self.first_stored = Some(self.stored(x, u));
        }
        self.last = Some((*x, *u));
        self.push_rate(x, u, r_right, acc_left, acc_right);
    }

    /// [`Self::push_sample`] with plain arrays (state `x`, road `u` in m, the rate after the
    /// sample `r_right` in m/s and both accelerations), for the per-sample loop of a sweep;
    /// `last` marks the run's last sample (whose stored energy closes the balance).
    #[inline(always)]
    pub(crate) fn push_sample_arrays(
        &mut self,
        last: bool,
        x: &[f64; NX],
        u: &[f64; NU],
        r_right: &[f64; NU],
        acc_left: &[f64; NQ],
        acc_right: &[f64; NQ],
    ) {
        match self.all_linear {
            Some(damping) if self.first_stored.is_some() => {
                if last {
                    self.last = Some((State::from(*x), Input::from(*u)));
                }
                self.push_linear(&damping, x, u, r_right, acc_left, acc_right);
            }
            _ => self.push_sample(
                &State::from(*x),
                &Input::from(*u),
                &Input::from(*r_right),
                &Vec6::from(*acc_left),
                &Vec6::from(*acc_right),
            ),
        }
    }

    /// The sample of a model whose links are all linear and two-sided: the closed forms of
    /// [`Self::interval`] on local arrays, so nothing round-trips through memory.
    #[inline(always)]
    fn push_linear(
        &mut self,
        damping: &[f64; NL],
        x: &[f64; NX],
        u: &[f64; NU],
        r_right: &[f64; NU],
        acc_left: &[f64; NQ],
        acc_right: &[f64; NQ],
    ) {
        let end = self.linear_end(x, u, r_right, acc_right);
        if self.seen_one {
            let r_left = [self.prev_rate[0], self.prev_rate[1]];
            let (sq, work) =
                self.linear_interval(damping, &self.prev, &r_left, &end, r_right, acc_left);
            for (sum, sq) in self.linear_sums.iter_mut().zip(sq) {
                *sum += sq;
            }
            self.road_work += work[0];
            self.road_work += work[1];
            self.intervals += 1;
        }
        self.seen_one = true;
        self.prev = end;
        self.prev_rate = Input::from(*r_right);
    }

    /// The link ends of a sample on the all-linear path: compressions s, their rates ṡ with the
    /// road rate after the sample, and h·s̈ with the accelerations after it.
    #[inline(always)]
    fn linear_end(
        &self,
        x: &[f64; NX],
        u: &[f64; NU],
        r_right: &[f64; NU],
        acc_right: &[f64; NQ],
    ) -> LinkEnd {
        let p = &self.params;
        let h = self.step_s;
        LinkEnd {
            s: compressions(p, &x[..NQ], u),
            v: compressions(p, &x[NQ..], r_right),
            // Within an interval the road is a straight line: ζ̈ = 0.
            a: compressions(p, acc_right, &[0.0; NU]).map(|a| h * a),
        }
    }

    /// The increments of the interval from the link ends `prev` to a sample with ends `end`
    /// (road rate `r_left` on the interval, `r_right` after the sample, accelerations
    /// `acc_left` at the sample's left limit), all links linear: each link's
    /// [`hermite_square_420`] of its compression rate, and the road's work on the two tyres, J.
    #[inline(always)]
    fn linear_interval(
        &self,
        damping: &[f64; NL],
        prev: &LinkEnd,
        r_left: &[f64; NU],
        end: &LinkEnd,
        r_right: &[f64; NU],
        acc_left: &[f64; NQ],
    ) -> ([f64; NL], [f64; 2]) {
        let (p, h) = (&self.params, self.step_s);
        let s = &end.s;
        // Only the tyres see the road rate in their compression rate.
        let mut v_left = end.v;
        v_left[link::FRONT_TYRE] += r_left[0] - r_right[0];
        v_left[link::REAR_TYRE] += r_left[1] - r_right[1];
        let a_left = compressions(p, acc_left, &[0.0; NU]);
        // `prev.a` holds h·a (scaled once, when it was the right end).
        let sq = std::array::from_fn(|i| {
            hermite_square_420(prev.v[i], prev.a[i], v_left[i], h * a_left[i])
        });
        let work = std::array::from_fn(|j| {
            let t = [link::FRONT_TYRE, link::REAR_TYRE][j];
            let (s0, v0) = (prev.s[t], prev.v[t]);
            self.tyre_work(j, damping[t], r_left[j], s0, v0, s[t], v_left[t])
        });
        (sq, work)
    }

    /// The road's work on tyre `j` (0 front, 1 rear; damping `b`) over an interval with road
    /// rate `r`, J: `r ∫ (F_st + c s + b ṡ) dt`, with ∫ s dt of the Hermite interpolant of s
    /// and ∫ ṡ dt = Δs exactly; `(s0, v0)` the compression and its rate at the start, `(s1, v1)`
    /// at the end's left limit.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn tyre_work(&self, j: usize, b: f64, r: f64, s0: f64, v0: f64, s1: f64, v1: f64) -> f64 {
        let (h, h_12) = (self.step_s, self.step_12_s);
        let (f0, c) = self.tyre_spring[j];
        let int_s = h * (0.5 * (s0 + s1) + h_12 * (v0 - v1));
        r * (f0 * h + c * int_s + b * (s1 - s0))
    }

    /// [`Self::push_sample_arrays`] of every sample of a block in order (`last`: the block
    /// ends the run). On the all-linear path each stage runs over the block's lanes — the link
    /// ends, then the intervals' increments, then the sums in sample order — so the compiler
    /// vectorises the first two across samples and the figures are the per-sample ones bit for
    /// bit.
    #[inline(always)]
    pub(crate) fn push_block(&mut self, b: &SampleBlock, last: bool) {
        let n = b.n.min(BLOCK);
        let lane = |t: usize| {
            let (x, u, r) = b.point(t);
            let acc = |c| SampleBlock::lane(c, t);
            (x, u, r, acc(&b.acc_left), acc(&b.acc_right))
        };
        let push_one = |me: &mut Self, t: usize| {
            let (x, u, r, left, right) = lane(t);
            me.push_sample_arrays(last && t + 1 == n, &x, &u, &r, &left, &right);
        };
        let Some(damping) = self.all_linear else {
            (0..n).for_each(|t| push_one(self, t));
            return;
        };
        let mut start = 0;
        if n > 0 && (!self.seen_one || self.first_stored.is_none()) {
            // A run's first sample: its stored energy and first link ends.
            push_one(self, 0);
            start = 1;
        }
        if start >= n {
            return;
        }
        // Link ends in columns: slot `start` holds the previous sample's, slot t + 1 lane t's.
        let m = &mut LinkColumns::new();
        m.set_end(start, &self.prev);
        for t in start..n {
            let (x, u, r, _, right) = lane(t);
            m.set_end(t + 1, &self.linear_end(&x, &u, &r, &right));
        }
        // The intervals' increments, link by link in straight loops over the lanes (a loop
        // over samples that did every link at once stayed scalar).
        let (p, h) = (&self.params, self.step_s);
        for t in start..n {
            let a = compressions(p, &SampleBlock::lane(&b.acc_left, t), &[0.0; NU]);
            for (col, a) in m.ha_left.iter_mut().zip(a) {
                col[t].write(h * a);
            }
        }
        // SAFETY (every read below): ends slots start..=n and lanes start..n of `ha_left`
        // were written above.
        let get = |c: &[MaybeUninit<f64>], t: usize| unsafe { c[t].assume_init() };
        for i in [
            link::CUSHION,
            link::SEAT,
            link::FRONT_SUSPENSION,
            link::REAR_SUSPENSION,
        ] {
            let (v, ha, hl) = (&m.v[i], &m.ha[i], &m.ha_left[i]);
            for t in start..n {
                let sq = hermite_square_420(get(v, t), get(ha, t), get(v, t + 1), get(hl, t));
                m.square[i][t].write(sq);
            }
        }
        for (j, i) in [link::FRONT_TYRE, link::REAR_TYRE].into_iter().enumerate() {
            let (s, v, ha, hl) = (&m.s[i], &m.v[i], &m.ha[i], &m.ha_left[i]);
            let (rate, before) = (&b.rate[j], &b.rate_before[j]);
            for t in start..n {
                // Only the tyres see the road rate in their compression rate.
                let v_left = get(v, t + 1) + (before[t] - rate[t]);
                let sq = hermite_square_420(get(v, t), get(ha, t), v_left, get(hl, t));
                m.square[i][t].write(sq);
                let (s0, v0, s1) = (get(s, t), get(v, t), get(s, t + 1));
                m.work[j][t].write(self.tyre_work(j, damping[i], before[t], s0, v0, s1, v_left));
            }
        }
        // The sums in sample order, as the per-sample path adds them.
        for t in start..n {
            // SAFETY: lanes start..n were written by the loop above.
            unsafe {
                for i in 0..NL {
                    self.linear_sums[i] += m.square[i][t].assume_init();
                }
                self.road_work += m.work[0][t].assume_init();
                self.road_work += m.work[1][t].assume_init();
            }
        }
        self.intervals += n - start;
        // SAFETY: slot n was written (n > start).
        self.prev = unsafe { m.end(n) };
        self.prev_rate = Input::new(b.rate[0][n - 1], b.rate[1][n - 1]);
        if last {
            let (x, u, ..) = lane(n - 1);
            self.last = Some((State::from(x), Input::from(u)));
        }
    }

    #[inline]
    fn push_rate(
        &mut self,
        x: &State,
        u: &Input,
        r_right: &Input,
        acc_left: &Vec6,
        acc_right: &Vec6,
    ) {
        if let Some(damping) = self.all_linear {
            let arr = |v: &[f64]| -> [f64; NQ] { std::array::from_fn(|i| v[i]) };
            self.push_linear(
                &damping,
                &std::array::from_fn(|i| x[i]),
                &[u[0], u[1]],
                &[r_right[0], r_right[1]],
                &arr(acc_left.as_slice()),
                &arr(acc_right.as_slice()),
            );
            return;
        }
        let seen = self.seen_one;
        self.seen_one = true;
        let p = &self.params;
        let q = x.as_slice();
        let r_right = *r_right;
        let u = *u;
        let s = compressions(p, &q[..NQ], &u);
        let v = compressions(p, &q[NQ..], &r_right);
        // Within an interval the road is a straight line: ζ̈ = 0.
        let zero = Input::zeros();
        let a_right = compressions(p, acc_right.as_slice(), &zero);
        if seen {
            let r_left = self.prev_rate;
            // Only the tyres see the road rate in their compression rate.
            let mut v_left = v;
            v_left[link::FRONT_TYRE] += r_left[0] - r_right[0];
            v_left[link::REAR_TYRE] += r_left[1] - r_right[1];
            let end = LinkEnd {
                s,
                v: v_left,
                a: compressions(p, acc_left.as_slice(), &zero),
            };
            self.interval(&end, &r_left);
            self.intervals += 1;
        }
        self.prev.s = s;
        self.prev.v = v;
        self.prev.a = a_right;
        self.prev_rate = r_right;
    }

    /// Kinetic and potential energy relative to static equilibrium at state `x`, road `u`, J.
    fn stored(&self, x: &State, u: &Input) -> (f64, f64) {
        let p = &self.params;
        let m = [p.m_d, p.m_s, p.m, p.j_y, p.m_fa, p.m_ra];
        let kin: f64 = (0..NQ).map(|j| 0.5 * m[j] * x[NQ + j] * x[NQ + j]).sum();
        let s = compressions(p, &x.as_slice()[..NQ], u);
        // Gravity's work equals the static link forces' work less that of the static tyre
        // loads on the road lift: V = Σ (U_i(s_i) − F_st,i s_i) + Σ Z_st ζ.
        let mut pot = 0.0;
        for (i, law) in self.laws.iter().enumerate() {
            pot += law.stored_energy(s[i]) - law.static_force_n * s[i];
        }
        pot += self.laws[link::FRONT_TYRE].static_force_n * u[0]
            + self.laws[link::REAR_TYRE].static_force_n * u[1];
        (kin, pot)
    }

    /// Integrate the interval from `self.prev` to `b` (road rate `r` on it); a model with only
    /// linear links takes [`Self::push_linear`] instead.
    fn interval(&mut self, b: &LinkEnd, r: &Input) {
        let h = self.step_s;
        let a = &self.prev;
        for i in 0..NL {
            let (v0, d0, v1, d1) = (a.v[i], h * a.a[i], b.v[i], h * b.a[i]);
            let tyre = match i {
                link::FRONT_TYRE => Some(0),
                link::REAR_TYRE => Some(1),
                _ => None,
            };
            let ds = b.s[i] - a.s[i];
            if let Some((f0, c, bd, unilateral)) = self.simple[i] {
                // A unilateral link in contact at both ends follows its linear law between.
                let contact = |e: &LinkEnd| f0 + c * e.s[i] + bd * e.v[i] > 0.0;
                if !unilateral || (contact(a) && contact(b)) {
                    self.dissipated[i] += bd * h * hermite_square_integral(v0, d0, v1, d1);
                    if let Some(j) = tyre {
                        // ∫ s dt of the Hermite interpolant of s; ∫ ṡ dt = Δs exactly.
                        let int_s = h * (0.5 * (a.s[i] + b.s[i]) + h * (a.v[i] - b.v[i]) / 12.0);
                        self.road_work += r[j] * (f0 * h + c * int_s + bd * ds);
                    }
                    continue;
                }
            } else if !self.laws[i].unilateral {
                // Every damper law is piecewise affine, F_d = α + β ṡ: with both ends on one
                // piece, ∫ (α + β ṡ) ṡ dt = α Δs + β ∫ ṡ² dt. (General links are never tyres.)
                let (pa, alpha, beta) = self.laws[i].damper_piece(v0);
                if pa == self.laws[i].damper_piece(v1).0 {
                    self.dissipated[i] +=
                        alpha * ds + beta * h * hermite_square_integral(v0, d0, v1, d1);
                    continue;
                }
            }
            // A kink inside the interval: 4-point Gauss–Legendre on the interpolants.
            let law = &self.laws[i];
            let (s0, e0, s1, e1) = (a.s[i], h * a.v[i], b.s[i], h * b.v[i]);
            let mut diss = 0.0;
            let mut force = 0.0;
            for (t, w) in GL_X.iter().zip(GL_W) {
                let s = hermite(s0, e0, s1, e1, *t);
                let v = hermite(v0, d0, v1, d1, *t);
                diss += w * law.dissipated_power(s, v);
                if tyre.is_some() {
                    force += w * law.force(s, v);
                }
            }
            self.dissipated[i] += h * diss;
            if let Some(j) = tyre {
                self.road_work += r[j] * h * force;
            }
        }
    }

    /// The figures of the samples seen so far, for a vehicle at `speed_m_s`.
    pub fn finish(&self, speed_m_s: f64) -> Dissipation {
        let duration = self.intervals as f64 * self.step_s;
        let dissipated: [f64; NL] = match self.all_linear {
            Some(b) => std::array::from_fn(|i| b[i] * self.step_s * self.linear_sums[i] / 420.0),
            None => self.dissipated,
        };
        let energy = PerLink::from_array(dissipated);
        let per_s = |e: f64| if duration > 0.0 { e / duration } else { 0.0 };
        let total = energy.total();
        let (k0, p0) = self.first_stored.unwrap_or((0.0, 0.0));
        let (k1, p1) = self.last.map_or((k0, p0), |(x, u)| self.stored(&x, &u));
        let balance = EnergyBalance {
            road_work_j: self.road_work,
            kinetic_change_j: k1 - k0,
            potential_change_j: p1 - p0,
            dissipated_j: total,
            residual_j: self.road_work - (k1 - k0) - (p1 - p0) - total,
        };
        let distance_km = speed_m_s * duration / 1000.0;
        Dissipation {
            energy_j: energy,
            mean_power_w: PerLink::from_array(dissipated.map(per_s)),
            total_mean_power_w: per_s(total),
            energy_per_km_j: if distance_km > 0.0 {
                total / distance_km
            } else {
                0.0
            },
            balance,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_square_integral_matches_gauss_legendre() {
        // GL4 is exact for the degree-6 square of a cubic: an independent route to the matrix.
        let (y0, d0, y1, d1) = (0.3, -1.2, 0.7, 0.4);
        let gl: f64 = GL_X
            .iter()
            .zip(GL_W)
            .map(|(t, w)| w * hermite(y0, d0, y1, d1, *t).powi(2))
            .sum();
        let cf = hermite_square_integral(y0, d0, y1, d1);
        assert!((gl - cf).abs() < 1e-15, "{gl} vs {cf}");
    }

    #[test]
    fn gauss_legendre_weights_integrate_degree_seven() {
        // ∫₀¹ τ⁷ dτ = 1/8.
        let s: f64 = GL_X.iter().zip(GL_W).map(|(t, w)| w * t.powi(7)).sum();
        assert!((s - 0.125).abs() < 1e-15);
    }
}
