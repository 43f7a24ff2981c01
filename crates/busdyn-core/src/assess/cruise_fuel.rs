//! Fuel of a coach cruising at constant speed on a level road (Willans-line engine), the
//! mechanistic model behind fuel routes (b) and (c) (see docs/assessment.md, "Step 4").
//!
//! ```text
//! F_road   = FR + ½·ρ·C_d·A·v²                 N       (FR: HDM-4 rolling resistance)
//! P_engine = F_road·v/η_dt + P_aux             kW
//! fuel     = BSFC_marg · (P_engine + P_0)      g/h     (Willans line; P_0 = friction/idle offset)
//! Δfuel    = BSFC_marg · ΔP_wheel / η_dt       g/h     for an extra wheel power ΔP_wheel
//! ```
//!
//! Steady cruise only: accelerations, grades and gear changes are not modelled (they add fuel but
//! hardly change the marginal effect of a small extra resistance).

use serde::Serialize;

/// The powertrain and body figures of the cruise model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cruise {
    /// Drag area C_d·A, m².
    pub drag_area_m2: f64,
    /// Air density ρ, kg/m³.
    pub air_density_kg_m3: f64,
    /// Drivetrain efficiency η_dt, wheel power / engine power (0 < η ≤ 1).
    pub drivetrain_efficiency: f64,
    /// Marginal (Willans-slope) brake-specific fuel consumption BSFC_marg, g/kWh.
    pub bsfc_marginal_g_kwh: f64,
    /// Willans offset P_0 (engine friction and idle, as power), kW.
    pub engine_offset_kw: f64,
    /// Auxiliary power P_aux (air conditioning, compressor, alternator), kW.
    pub auxiliary_kw: f64,
}

impl Cruise {
    /// Aerodynamic drag ½·ρ·C_d·A·v², N, at `speed_m_s`.
    pub fn drag_n(&self, speed_m_s: f64) -> f64 {
        0.5 * self.air_density_kg_m3 * self.drag_area_m2 * speed_m_s * speed_m_s
    }

    /// Fuel per km, g/km, at `speed_m_s` against the total road-load force `road_force_n` (N, ≥ 0
    /// on a level road at constant speed).
    pub fn fuel_g_per_km(&self, road_force_n: f64, speed_m_s: f64) -> f64 {
        let wheel_kw = road_force_n * speed_m_s / 1e3;
        let engine_kw = wheel_kw / self.drivetrain_efficiency + self.auxiliary_kw;
        let g_per_h = self.bsfc_marginal_g_kwh * (engine_kw + self.engine_offset_kw);
        g_per_h / (speed_m_s * 3.6)
    }

    /// Extra fuel per km, g/km, for an extra power `extra_wheel_power_w` (W) at the wheels at
    /// `speed_m_s`: BSFC_marg·ΔP/η_dt per distance.
    pub fn marginal_fuel_g_per_km(&self, extra_wheel_power_w: f64, speed_m_s: f64) -> f64 {
        let g_per_h =
            self.bsfc_marginal_g_kwh * extra_wheel_power_w / 1e3 / self.drivetrain_efficiency;
        g_per_h / (speed_m_s * 3.6)
    }
}

/// Convert g/km of fuel of density `density_kg_l` to L/100 km.
pub fn l_per_100km(g_per_km: f64, density_kg_l: f64) -> f64 {
    g_per_km / (density_kg_l * 1e3) * 100.0
}
