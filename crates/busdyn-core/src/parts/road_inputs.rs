//! The road under each tyre of a vehicle from parts on a uniform time grid: the rear-most tyre
//! starts on the profile's first point, every other tyre its lead further on.

use super::Assembly;
use crate::error::{BusdynError, Result};
use crate::road::Profile;

impl Assembly {
    /// The road elevation (m) under every tyre at `t_k = k·step_s`, `n` samples at
    /// `speed_m_s`, sample-major (`[u_0 of every tyre, u_1 of every tyre, …]`, tyres in
    /// [`Assembly::tyres`] order), referred to the profile under the rear-most tyre at t = 0
    /// (as the paper model's inputs are). For the IK-301 the figures equal
    /// [`crate::excitation::WheelPath::sample`]'s bit for bit: the front-most tyre's distance
    /// is `s0 + V (k h)` and every other tyre's that less its distance behind it.
    pub fn road_inputs(
        &self,
        road: &Profile,
        speed_m_s: f64,
        step_s: f64,
        n: usize,
    ) -> Result<Vec<f64>> {
        if !(speed_m_s.is_finite() && speed_m_s > 0.0) {
            return Err(BusdynError::invalid(
                "speed (m/s)",
                speed_m_s,
                "a positive finite speed",
            ));
        }
        if !(step_s.is_finite() && step_s > 0.0) {
            return Err(BusdynError::invalid(
                "time step (s)",
                step_s,
                "a positive finite step",
            ));
        }
        let spread = self.tyres.iter().map(|t| t.lead_m).fold(0.0, f64::max);
        let (first, last) = road.span();
        let s0 = first + spread;
        let duration = n.saturating_sub(1) as f64 * step_s;
        let need_to = s0 + speed_m_s * duration;
        if need_to > last + 1e-9 * need_to.abs().max(1.0) {
            return Err(BusdynError::RoadTooShort {
                needed_from_m: first,
                needed_to_m: need_to,
                needed_length_m: need_to - first,
                profile_from_m: first,
                profile_to_m: last,
                speed_m_s,
                duration_s: duration,
                wheelbase_m: spread,
            });
        }
        let behind: Vec<f64> = self.tyres.iter().map(|t| spread - t.lead_m).collect();
        let mut cursors: Vec<_> = self.tyres.iter().map(|_| road.cursor()).collect();
        let datum = road.cursor().at(s0 - spread);
        let mut u = Vec::with_capacity(n * self.tyres.len());
        for k in 0..n {
            let front = s0 + speed_m_s * (k as f64 * step_s);
            for (c, b) in cursors.iter_mut().zip(&behind) {
                u.push(c.at(front - b) - datum);
            }
        }
        Ok(u)
    }
}
