//! Step 2 of the assessment chain: equivalent standard axle loads (ESAL) per bus pass and per
//! year (see docs/assessment.md, "Step 2").
//!
//! One pass of an axle of static load P_st against the standard axle P_std counts
//! (P_st/P_std)^n standard axles (the generalised fourth-power law of the AASHO Road Test);
//! with dynamic loads it counts (P_st/P_std)^n·Φ, Φ the damage factor of step 1. For the HDM-4
//! roughness step the standard is 80 kN (18 kip), the axle HDM-4's YE4 is counted in.

use serde::{Deserialize, Serialize};

use crate::error::{BusdynError, Result};
use crate::metrics::road_load::spatial_damage_percentile;

use super::damage::REPEATABLE_PERCENTILE;

/// Standard axle load of AASHTO (1993) and of HDM-4's YE4, kN (80 kN = 18 kip).
pub const STANDARD_AXLE_KN: f64 = 80.0;

/// Austroads' standard load for a single axle on single tyres, kN: 53 kN on single tyres does
/// the damage of 80 kN on dual tyres (not checked against the Austroads guide itself).
pub const SINGLE_TYRE_STANDARD_KN: f64 = 53.0;

/// Days of traffic per year.
pub const DAYS_PER_YEAR: f64 = 365.0;

/// How the bus's front axle, which runs on single tyres, is counted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrontAxle {
    /// Against the same standard axle as the rear (HDM-4's YE4 counts every axle against 80 kN).
    #[default]
    Standard,
    /// Against the single-tyre standard (Austroads' 53 kN): single tyres damage more per kN.
    SingleTyre,
}

impl FrontAxle {
    /// One-line statement of the treatment for reports.
    pub fn describe(self, standard_kn: f64, single_tyre_kn: f64) -> String {
        match self {
            Self::Standard => format!(
                "front axle (single tyres) counted against the {standard_kn} kN standard axle like the rear (HDM-4 YE4)"
            ),
            Self::SingleTyre => format!(
                "front axle (single tyres) counted against {single_tyre_kn} kN, the single-tyre equivalent of the {standard_kn} kN dual-tyre standard (Austroads)"
            ),
        }
    }
}

/// Standard loads [front, rear] the axles are counted against, N.
pub fn standard_loads_n(front: FrontAxle, standard_kn: f64, single_tyre_kn: f64) -> [f64; 2] {
    let front_kn = match front {
        FrontAxle::Standard => standard_kn,
        FrontAxle::SingleTyre => single_tyre_kn,
    };
    [front_kn * 1e3, standard_kn * 1e3]
}

/// Load equivalency (P_st/P_std)^n of one static axle pass: standard axles per pass.
pub fn load_equivalency(static_load_n: f64, standard_load_n: f64, n: u32) -> f64 {
    (static_load_n / standard_load_n).powi(n as i32)
}

/// ESAL of one pass: Σ_j (P_st,j/P_std,j)^n · Φ_j over the axles [front, rear], with the
/// equivalencies `equivalency` = (P_st,j/P_std,j)^n and damage factors `factor` = Φ_j
/// (1 for static loads).
pub fn esal_per_pass(equivalency: [f64; 2], factor: [f64; 2]) -> f64 {
    equivalency[0] * factor[0] + equivalency[1] * factor[1]
}

/// Spatially repeatable ESAL of one pass from simulated axle-load histories (N, sampled at
/// `dt_s` from t = 0, the rear axle reaching the front axle's locations `delay_s` = l/V later):
/// the 95th percentile along the road of Σ_j (P_j(x)/P_std,j)^n, Cebon's aggregate-force
/// criterion counted in standard axles.
pub fn repeatable_esal_from_histories(
    load_n: [&[f64]; 2],
    standard_load_n: [f64; 2],
    dt_s: f64,
    delay_s: f64,
    n: u32,
) -> Result<f64> {
    let scaled =
        |i: usize| -> Vec<f64> { load_n[i].iter().map(|p| p / standard_load_n[i]).collect() };
    // With both "static" loads 1, the aggregate is normalised by 1^n + 1^n = 2.
    let aggregate = spatial_damage_percentile(
        &scaled(0),
        1.0,
        &scaled(1),
        1.0,
        dt_s,
        delay_s,
        f64::from(n),
        REPEATABLE_PERCENTILE,
    )?;
    Ok(2.0 * aggregate)
}

/// Bus passes in analysis year `year` (1 = the first): 365 · `passes_per_day` ·
/// (1 + `growth_pct`/100)^(year − 1).
pub fn passes_in_year(passes_per_day: f64, growth_pct: f64, year: u32) -> Result<f64> {
    if year == 0 {
        return Err(BusdynError::invalid(
            "analysis year",
            year,
            "1 or later (year 1 is the first year of the analysis)",
        ));
    }
    Ok(DAYS_PER_YEAR * passes_per_day * (1.0 + growth_pct / 100.0).powi(year as i32 - 1))
}

/// Yearly loading in millions of standard axles (HDM-4's YE4, MESAL) of `passes` passes of
/// `esal_per_pass` standard axles each.
pub fn mesal(esal_per_pass: f64, passes: f64) -> f64 {
    esal_per_pass * passes / 1e6
}
