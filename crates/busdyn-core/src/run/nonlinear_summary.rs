//! What a user reads off a nonlinear run besides the usual metrics: the features in use, the
//! contact and stop events, and the damper force and suspension travel of each axle
//! (docs/nonlinear.md, "Outputs"). The CLI prints it and writes it in `--metrics-json`; Python
//! returns the same struct.

use serde::Serialize;

use super::Simulation;
use crate::nonlinear::NonlinearEvents;

/// Extremes and r.m.s. of one axle's damper force and suspension travel over a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct AxleDamperSummary {
    /// Largest damper force in rebound (tension positive), N.
    pub damper_force_max_n: f64,
    /// Largest damper force in compression (most negative), N.
    pub damper_force_min_n: f64,
    /// R.m.s. damper force, N.
    pub damper_force_rms_n: f64,
    /// Largest extension from static (towards the rebound stop), m.
    pub travel_extension_max_m: f64,
    /// Largest compression from static (towards the bump stop), m, positive.
    pub travel_compression_max_m: f64,
}

/// The nonlinear outputs of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NonlinearSummary {
    /// The nonlinear features of the vehicle, in words (`tyre lift-off`, `front bump stop`).
    pub features: Vec<String>,
    /// Lift-offs, separations and stop impacts, counted on the output samples.
    pub events: NonlinearEvents,
    /// Damper force and travel of the front axle's suspension.
    pub front: AxleDamperSummary,
    /// Damper force and travel of the rear axle's suspension.
    pub rear: AxleDamperSummary,
}

impl NonlinearSummary {
    /// The summary of `sim`; `None` for a run of the linear model.
    pub fn of(sim: &Simulation) -> Option<Self> {
        let model = sim.nonlinear.as_ref()?;
        let nl = sim.response.nonlinear.as_ref()?;
        let axle = |i: usize| {
            let f = &nl.damper_force_n[i];
            let d = &sim.response.suspension_deflection_m[i];
            let max = |x: &[f64]| x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let min = |x: &[f64]| x.iter().copied().fold(f64::INFINITY, f64::min);
            let rms = if f.is_empty() {
                0.0
            } else {
                (f.iter().map(|v| v * v).sum::<f64>() / f.len() as f64).sqrt()
            };
            AxleDamperSummary {
                damper_force_max_n: max(f),
                damper_force_min_n: min(f),
                damper_force_rms_n: rms,
                travel_extension_max_m: max(d).max(0.0),
                travel_compression_max_m: (-min(d)).max(0.0),
            }
        };
        Some(Self {
            features: model.nonlinear.features(),
            events: nl.events,
            front: axle(0),
            rear: axle(1),
        })
    }
}
