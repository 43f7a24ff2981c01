//! Fuel route (c): the energy the bus dissipates in its own dampers and tyres (see
//! docs/assessment.md, "Step 4, route (c)").
//!
//! At constant speed the power P_diss = Σ_i b_i·δ̇_i² turned into heat in the viscous elements
//! (δ̇_i the element's deflection rate) comes from the engine through the tyre–road contact
//! (Louhghalam, Tootkaboni & Ulm 2015), so it costs Δfuel = BSFC_marg·P_diss/η_dt. For a road of
//! one shape scaled in height, P_diss grows with the square of the roughness (the model is
//! linear and IRI is proportional to the profile's height): P_diss(IRI) = P_diss,0·(IRI/IRI_0)².
//!
//! The route takes a plain [`DissipationInput`]; [`dissipation_from_simulation`] reads it from a
//! run, which reports its dissipated power per link (docs/energy.md).

use serde::Serialize;

use crate::error::{BusdynError, Result};
use crate::run::Simulation;

/// Mean power dissipated in one viscous element, W.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElementPower {
    /// Element name as in the model's links (`front_suspension`, `rear_tyre`, …).
    pub element: String,
    /// Mean dissipated power, W.
    pub power_w: f64,
}

/// What route (c) needs: the mean dissipated power per element at the speed of the run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DissipationInput {
    /// Mean power per element, W.
    pub elements: Vec<ElementPower>,
    /// Forward speed, m/s.
    pub speed_m_s: f64,
}

impl DissipationInput {
    /// Total mean dissipated power, W.
    pub fn total_w(&self) -> f64 {
        self.elements.iter().map(|e| e.power_w).sum()
    }

    /// Dissipated energy per km travelled, J/km.
    pub fn energy_j_per_km(&self) -> f64 {
        self.total_w() / self.speed_m_s * 1e3
    }
}

/// The mean dissipated power per viscous element of a simulated run, as every run reports it
/// ([`crate::energy::Dissipation`], integrated exactly over each output interval).
pub fn dissipation_from_simulation(sim: &Simulation) -> Result<DissipationInput> {
    let p = &sim.response.dissipation.mean_power_w;
    let elements = [
        ("cushion", p.cushion),
        ("seat_suspension", p.seat_suspension),
        ("front_suspension", p.front_suspension),
        ("rear_suspension", p.rear_suspension),
        ("front_tyre", p.front_tyre),
        ("rear_tyre", p.rear_tyre),
    ]
    .into_iter()
    .map(|(element, power_w)| ElementPower {
        element: element.to_string(),
        power_w,
    })
    .collect::<Vec<_>>();
    if let Some(e) = elements.iter().find(|e| !e.power_w.is_finite()) {
        return Err(BusdynError::Numerical {
            what: "dissipated power".into(),
            message: format!("{} = {}", e.element, e.power_w),
        });
    }
    Ok(DissipationInput {
        elements,
        speed_m_s: sim.run.speed_m_s(),
    })
}

/// Dissipated power at roughness `iri_m_km` of a road whose shape gave `power_w` (W) at
/// `reference_iri_m_km`: P·(IRI/IRI_ref)².
pub fn scaled_to_iri(power_w: f64, reference_iri_m_km: f64, iri_m_km: f64) -> f64 {
    power_w * (iri_m_km / reference_iri_m_km).powi(2)
}
