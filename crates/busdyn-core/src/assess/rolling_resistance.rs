//! HDM-4's rolling resistance of a heavy vehicle on a bituminous surface, the roughness-sensitive
//! force of fuel route (b) (see docs/assessment.md, "Step 4, route (b)").
//!
//! ```text
//! FR    = CR2 · FCLIM · [ b11·Nw + CR1·( b12·M + b13·v² ) ]          N   (M in kg, v in m/s)
//! CR2   = Kcr2 · ( 0.57 + 0.04·Tdsp + 0.04·IRI + 1.34·DEF )               (heavy, bituminous)
//! b11   = 37·Dw,  b12 = 0.064/Dw,  b13 = 0.012·Nw/Dw²
//! FCLIM = 1 + 0.003·PCTDS + 0.002·PCTDW
//! ```
//!
//! Source: Bennett & Greenwood (2003) HDM-4 Vol. 7, as summarised in NCHRP Report 720 App. A;
//! the coefficients were not checked against Vol. 7 for busdyn. So dFR/dIRI = 0.04·Kcr2·FCLIM·[…].

use serde::Serialize;

/// Coefficients a0–a3 of CR2 for heavy vehicles (> 2 500 kg: trucks, buses, coaches) on a
/// bituminous surface: constant, texture depth Tdsp (per mm), IRI (per m/km), Benkelman
/// deflection DEF (per mm).
pub const CR2_HEAVY_BITUMINOUS: [f64; 4] = [0.57, 0.04, 0.04, 1.34];

/// HDM-4's heavy-vehicle coefficients are for vehicles over this mass, kg.
pub const HEAVY_VEHICLE_MIN_KG: f64 = 2_500.0;

/// Everything HDM-4's rolling resistance needs besides mass, speed and IRI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RollingResistance {
    /// Number of wheels Nw (6 for a two-axle coach with a dual-tyre rear axle).
    pub wheels: f64,
    /// Wheel diameter Dw, m (1.04 for 295/80R22.5).
    pub wheel_diameter_m: f64,
    /// Tyre factor CR1 (1.0 radial, 1.3 bias-ply).
    pub cr1: f64,
    /// Calibration factor Kcr2 (HDM-4 default 1).
    pub kcr2: f64,
    /// Sand-patch texture depth Tdsp, mm.
    pub texture_depth_mm: f64,
    /// Benkelman beam rebound deflection DEF, mm.
    pub deflection_mm: f64,
    /// Share of driving on snow PCTDS, %.
    pub snow_pct: f64,
    /// Share of driving on wet roads PCTDW, %.
    pub wet_pct: f64,
}

impl RollingResistance {
    /// The climate factor FCLIM = 1 + 0.003·PCTDS + 0.002·PCTDW.
    pub fn fclim(&self) -> f64 {
        1.0 + 0.003 * self.snow_pct + 0.002 * self.wet_pct
    }

    /// CR2 at roughness `iri_m_km`.
    pub fn cr2(&self, iri_m_km: f64) -> f64 {
        let [a0, a1, a2, a3] = CR2_HEAVY_BITUMINOUS;
        self.kcr2 * (a0 + a1 * self.texture_depth_mm + a2 * iri_m_km + a3 * self.deflection_mm)
    }

    /// The bracket b11·Nw + CR1·(b12·M + b13·v²), N, for mass `mass_kg` at `speed_m_s`.
    fn bracket(&self, mass_kg: f64, speed_m_s: f64) -> f64 {
        let (nw, dw) = (self.wheels, self.wheel_diameter_m);
        let b11 = 37.0 * dw;
        let b12 = 0.064 / dw;
        let b13 = 0.012 * nw / (dw * dw);
        b11 * nw + self.cr1 * (b12 * mass_kg + b13 * speed_m_s * speed_m_s)
    }

    /// Rolling resistance FR, N, of a vehicle of `mass_kg` at `speed_m_s` on IRI `iri_m_km`.
    pub fn force_n(&self, mass_kg: f64, speed_m_s: f64, iri_m_km: f64) -> f64 {
        self.cr2(iri_m_km) * self.fclim() * self.bracket(mass_kg, speed_m_s)
    }

    /// dFR/dIRI, N per m/km (FR is linear in IRI).
    pub fn force_per_iri_n(&self, mass_kg: f64, speed_m_s: f64) -> f64 {
        self.kcr2 * CR2_HEAVY_BITUMINOUS[2] * self.fclim() * self.bracket(mass_kg, speed_m_s)
    }
}
