//! Force laws of one link: spring (linear or tabulated) with bump and rebound stops, damper
//! (linear, asymmetric or tabulated, with optional blow-off), unilateral contact. Every law is
//! written in the link's compression `s` (m, from static equilibrium, positive when the link
//! shortens) and compression rate `ṡ` (m/s); forces push the link's ends apart (N).
//! See docs/nonlinear.md.

use serde::Serialize;

use super::table::Table;

/// Elastic part of a link.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum SpringLaw {
    /// `F = F_st + c s`, c in N/m.
    Linear {
        /// Stiffness, N/m.
        c: f64,
    },
    /// `F = T(s_st + s)` from a force–deflection table; `s_st` is the solved static deflection
    /// in the table's own coordinate, m.
    Table {
        /// Force (N) against compression in the table's coordinate (m).
        table: Table,
        /// Static deflection in the table's coordinate, m.
        s_static: f64,
    },
}

/// Viscous part of a link.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum DamperLaw {
    /// `F = b ṡ`, b in N s/m.
    Linear {
        /// Damping, N s/m.
        b: f64,
    },
    /// `F = b_c ṡ` in compression (ṡ > 0), `b_r ṡ` in rebound (ṡ < 0), N s/m.
    Asymmetric {
        /// Compression (bump) coefficient, N s/m.
        compression: f64,
        /// Rebound (extension) coefficient, N s/m.
        rebound: f64,
    },
    /// Force (N) against compression rate (m/s) from a dyno table.
    Table(Table),
}

/// A stop: a spring of stiffness `k` that engages once the compression (bump stop) or the
/// extension (rebound stop) from static exceeds `gap`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stop {
    /// Free travel from static equilibrium before the stop engages, m.
    pub gap_m: f64,
    /// Contact stiffness, N/m.
    pub stiffness_n_m: f64,
}

/// The whole characteristic of one link.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkLaw {
    /// Compression force the link carries at static equilibrium F_st, N.
    pub static_force_n: f64,
    /// Elastic part.
    pub spring: SpringLaw,
    /// Viscous part.
    pub damper: DamperLaw,
    /// Blow-off: beyond ±`velocity` (m/s) the damper force rises by `ratio` times its
    /// characteristic's increase.
    pub blowoff: Option<(f64, f64)>,
    /// Bump (compression) stop.
    pub bump_stop: Option<Stop>,
    /// Rebound (extension) stop.
    pub rebound_stop: Option<Stop>,
    /// The link can only push (tyre on the road, driver on the cushion): force `max(0, ·)`.
    pub unilateral: bool,
}

impl LinkLaw {
    /// The linear law `F_st + c s + b ṡ` of the paper's model.
    pub fn linear(static_force_n: f64, c: f64, b: f64) -> Self {
        Self {
            static_force_n,
            spring: SpringLaw::Linear { c },
            damper: DamperLaw::Linear { b },
            blowoff: None,
            bump_stop: None,
            rebound_stop: None,
            unilateral: false,
        }
    }

    /// True if the law is the linear `F_st + c s + b ṡ`.
    pub fn is_linear(&self) -> bool {
        matches!(self.spring, SpringLaw::Linear { .. })
            && matches!(self.damper, DamperLaw::Linear { .. })
            && self.blowoff.is_none()
            && self.bump_stop.is_none()
            && self.rebound_stop.is_none()
            && !self.unilateral
    }

    /// Elastic force of spring and stops at compression `s` (from static), N (includes F_st).
    #[inline]
    pub fn spring_force(&self, s: f64) -> f64 {
        let mut f = match &self.spring {
            SpringLaw::Linear { c } => self.static_force_n + c * s,
            SpringLaw::Table { table, s_static } => table.eval(s_static + s),
        };
        if let Some(st) = self.bump_stop {
            f += st.stiffness_n_m * (s - st.gap_m).max(0.0);
        }
        if let Some(st) = self.rebound_stop {
            f -= st.stiffness_n_m * (-s - st.gap_m).max(0.0);
        }
        f
    }

    /// Damper force at compression rate `v`, N.
    #[inline]
    pub fn damper_force(&self, v: f64) -> f64 {
        let base = |v: f64| match &self.damper {
            DamperLaw::Linear { b } => b * v,
            DamperLaw::Asymmetric {
                compression,
                rebound,
            } => {
                if v >= 0.0 {
                    compression * v
                } else {
                    rebound * v
                }
            }
            DamperLaw::Table(t) => t.eval(v),
        };
        match self.blowoff {
            Some((v_bo, ratio)) if v.abs() > v_bo => {
                let knee = base(v_bo.copysign(v));
                knee + ratio * (base(v) - knee)
            }
            _ => base(v),
        }
    }

    /// The affine piece of the damper characteristic that holds at rate `v`:
    /// `(piece, α, β)` with `F_d = α + β ṡ` on it (every damper law is piecewise affine).
    #[inline]
    pub fn damper_piece(&self, v: f64) -> (u64, f64, f64) {
        let base = |v: f64| match &self.damper {
            DamperLaw::Linear { b } => (0, 0.0, *b),
            DamperLaw::Asymmetric {
                compression,
                rebound,
            } => {
                if v >= 0.0 {
                    (1, 0.0, *compression)
                } else {
                    (0, 0.0, *rebound)
                }
            }
            DamperLaw::Table(t) => {
                let i = t.segment(v);
                let (a, b) = t.affine(i);
                (i as u64, a, b)
            }
        };
        match self.blowoff {
            Some((v_bo, ratio)) if v.abs() > v_bo => {
                let knee = self.damper_force(v_bo.copysign(v)) * (1.0 - ratio);
                let (id, a, b) = base(v);
                let region = if v > 0.0 { 1 } else { 2 };
                (id | region << 32, knee + ratio * a, ratio * b)
            }
            _ => base(v),
        }
    }

    /// Total compression force the link exerts at compression `s` and rate `v`, N.
    #[inline]
    pub fn force(&self, s: f64, v: f64) -> f64 {
        let f = self.spring_force(s) + self.damper_force(v);
        if self.unilateral { f.max(0.0) } else { f }
    }

    /// True while a unilateral link is separated (its force is clipped to zero).
    #[inline]
    pub fn separated(&self, s: f64, v: f64) -> bool {
        self.unilateral && self.spring_force(s) + self.damper_force(v) <= 0.0
    }

    /// Elastic energy stored in the link relative to static equilibrium, `∫₀ˢ F_el ds`, J;
    /// a unilateral link stores only the positive part of its spring force.
    pub fn stored_energy(&self, s: f64) -> f64 {
        let mut e = match &self.spring {
            SpringLaw::Linear { c } if self.unilateral => {
                // ∫₀ˢ max(0, F_st + c σ) dσ with the free position at σ = −F_st/c.
                let s0 = self.static_force_n / c;
                0.5 * c * ((s0 + s).max(0.0).powi(2) - s0.max(0.0).powi(2))
            }
            SpringLaw::Linear { c } => self.static_force_n * s + 0.5 * c * s * s,
            SpringLaw::Table { table, s_static } => table.integral(*s_static, s_static + s),
        };
        if let Some(st) = self.bump_stop {
            e += 0.5 * st.stiffness_n_m * (s - st.gap_m).max(0.0).powi(2);
        }
        if let Some(st) = self.rebound_stop {
            e += 0.5 * st.stiffness_n_m * (-s - st.gap_m).max(0.0).powi(2);
        }
        e
    }

    /// Power dissipated in the link at compression `s` and rate `v`, W: the force times the
    /// rate minus the rate of elastic storage. For a two-sided link this is the damper's
    /// `F_d ṡ`; for a unilateral one it also holds the elastic energy lost when the damper pulls
    /// the contact force to zero before the spring is unloaded.
    #[inline]
    pub fn dissipated_power(&self, s: f64, v: f64) -> f64 {
        if self.unilateral {
            let elastic = self.spring_force(s).max(0.0);
            (self.force(s, v) - elastic) * v
        } else {
            self.damper_force(v) * v
        }
    }

    /// A label of the smooth piece of the law at (s, ṡ): it changes where the force has a kink
    /// or a jump (contact, stops, damper zero crossing of an asymmetric damper, blow-off knee,
    /// table points). Linear laws have one piece (0).
    #[inline]
    pub fn regime(&self, s: f64, v: f64) -> u64 {
        let mut r = u64::from(self.separated(s, v));
        let (bump, rebound) = self.stops_engaged(s);
        r |= u64::from(bump) << 1 | u64::from(rebound) << 2;
        match &self.damper {
            DamperLaw::Asymmetric { .. } => r |= u64::from(v >= 0.0) << 3,
            DamperLaw::Table(t) => r |= (t.segment(v) as u64 & 0xff) << 4,
            DamperLaw::Linear { .. } => {}
        }
        if let Some((v_bo, _)) = self.blowoff {
            r |= u64::from(v > v_bo) << 12 | u64::from(v < -v_bo) << 13;
        }
        if let SpringLaw::Table { table, s_static } = &self.spring {
            r |= (table.segment(s_static + s) as u64 & 0xff) << 14;
        }
        r
    }

    /// Whether the bump and rebound stops touch at compression `s`.
    #[inline]
    pub fn stops_engaged(&self, s: f64) -> (bool, bool) {
        (
            self.bump_stop.is_some_and(|st| s > st.gap_m),
            self.rebound_stop.is_some_and(|st| -s > st.gap_m),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_law_is_the_papers() {
        let l = LinkLaw::linear(1000.0, 2e5, 3e3);
        assert_eq!(l.force(0.01, -0.2), 1000.0 + 2e5 * 0.01 + 3e3 * -0.2);
        assert!((l.stored_energy(0.01) - (1000.0 * 0.01 + 0.5 * 2e5 * 1e-4)).abs() < 1e-12);
        assert_eq!(l.dissipated_power(0.3, -0.2), 3e3 * 0.04);
    }

    #[test]
    fn asymmetric_damper_and_blowoff() {
        let mut l = LinkLaw::linear(0.0, 1.0, 0.0);
        l.damper = DamperLaw::Asymmetric {
            compression: 1000.0,
            rebound: 3000.0,
        };
        assert_eq!(l.damper_force(0.1), 100.0);
        assert_eq!(l.damper_force(-0.1), -300.0);
        l.blowoff = Some((0.2, 0.25));
        // Knee at 0.2 m/s: 200 N, then a quarter of the slope: 200 + 0.25·(300 − 200).
        assert_eq!(l.damper_force(0.3), 225.0);
        assert_eq!(l.damper_force(-0.3), -600.0 + 0.25 * -300.0);
    }

    #[test]
    fn stops_add_force_and_energy_beyond_the_gap() {
        let mut l = LinkLaw::linear(0.0, 100.0, 0.0);
        l.bump_stop = Some(Stop {
            gap_m: 0.05,
            stiffness_n_m: 1e4,
        });
        l.rebound_stop = Some(Stop {
            gap_m: 0.02,
            stiffness_n_m: 2e4,
        });
        assert!((l.spring_force(0.06) - (6.0 + 1e4 * 0.01)).abs() < 1e-9);
        assert!((l.spring_force(-0.03) - (-3.0 - 2e4 * 0.01)).abs() < 1e-12);
        let e = l.stored_energy(0.06);
        assert!((e - (0.5 * 100.0 * 0.0036 + 0.5 * 1e4 * 1e-4)).abs() < 1e-12);
        assert_eq!(l.stops_engaged(0.06), (true, false));
        assert_eq!(l.stops_engaged(-0.03), (false, true));
    }

    #[test]
    fn unilateral_contact_clips_and_keeps_dissipation_non_negative() {
        let mut l = LinkLaw::linear(1000.0, 1e5, 500.0);
        l.unilateral = true;
        // Free position at s = −0.01 m.
        assert_eq!(l.force(-0.02, 0.0), 0.0);
        assert!(l.separated(-0.02, 0.0));
        assert_eq!(l.stored_energy(-0.02), -0.5 * 1e5 * 1e-4);
        // Still compressed but the damper pulls the force to zero: the spring's energy is lost.
        let (s, v) = (-0.005, -2.0);
        assert_eq!(l.force(s, v), 0.0);
        assert!((l.dissipated_power(s, v) - (-(1000.0 + 1e5 * s) * v)).abs() < 1e-9);
        assert!(l.dissipated_power(s, v) > 0.0);
    }
}
