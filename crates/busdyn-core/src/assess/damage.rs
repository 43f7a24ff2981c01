//! Step 1 of the assessment chain: the damage one bus pass does through each axle, relative to
//! the same axle at its static load (see docs/assessment.md, "Step 1").
//!
//! For the damage-law exponent n, two bounds per axle j:
//! - Φ_mean = E[(P_j/P_st,j)^n] over the road: dynamic loads that fall at random places along the
//!   road (Eisenmann 1975). For a Gaussian load of dynamic load coefficient s and n = 4 it is
//!   1 + 6s² + 3s⁴;
//! - Φ_95 = the 95th percentile along the road of (P_j/P_st,j)^n: every pass of the fleet hits
//!   the same spots (spatially repeatable loading, Cebon 1989). For a Gaussian load it is
//!   (1 + z₉₅·s)^n, z₉₅ = 1.645.
//!
//! The exponents 2, 4 and 6 are always evaluated: the exponent is uncertain and depends on the
//! distress (Prozzi & Madanat 2003 re-estimate 4.2 for serviceability; rutting is nearer 1–2,
//! fatigue of stiff layers above 4).

use serde::Serialize;

use crate::error::{BusdynError, Result};
use crate::metrics::road_load::{AxleLoadMetrics, gaussian_eisenmann_n};
use crate::metrics::stats;

/// The damage-law exponents every assessment reports (sensitivity 2/4/6).
pub const SENSITIVITY_EXPONENTS: [u32; 3] = [2, 4, 6];

/// Percentile along the road that stands for spatially repeatable loading (Cebon 1989).
pub const REPEATABLE_PERCENTILE: f64 = 95.0;

/// One-sided 95 % quantile of the standard normal distribution, z₉₅ (for Gaussian loads).
pub const NORMAL_Z95: f64 = 1.644_853_626_951_472_2;

/// Damage factors of one axle for one exponent n (dimensionless, static load = 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxleFactors {
    /// Damage-law exponent n.
    pub exponent: u32,
    /// Φ_mean = mean of (P/P_st)^n along the road (random in space). For a load history it is
    /// the sample mean; for a given DLC, Eisenmann's Gaussian moment.
    pub mean: f64,
    /// E[(1 + s·ξ)^n], ξ ~ N(0, 1), from the DLC s: equal to `mean` when the load is Gaussian,
    /// so the two side by side show how Gaussian the simulated load is.
    pub gaussian_mean: f64,
    /// Φ_95 = 95th percentile of (P/P_st)^n along the road (spatially repeatable); for a given
    /// DLC, (1 + z₉₅·s)^n.
    pub repeatable: f64,
}

/// Load statistics and damage factors of one axle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxleDamage {
    /// Static axle load P_st, N.
    pub static_load_n: f64,
    /// Dynamic load coefficient DLC = σ(P)/P_st (Sweatman 1983).
    pub dlc: f64,
    /// Crest factor P_max/P_st; `None` when only the DLC was given.
    pub crest_factor: Option<f64>,
    /// Fraction of the record with no tyre contact (P ≤ 0); 0 when only the DLC was given.
    pub zero_load_fraction: f64,
    /// Factors for each exponent of [`SENSITIVITY_EXPONENTS`], in that order.
    pub factors: Vec<AxleFactors>,
}

impl AxleDamage {
    /// The factors for exponent `n`, if it is one of [`SENSITIVITY_EXPONENTS`].
    pub fn for_exponent(&self, n: u32) -> Option<&AxleFactors> {
        self.factors.iter().find(|f| f.exponent == n)
    }
}

/// Φ_95 of a Gaussian load of dynamic load coefficient `dlc`: (1 + z₉₅·s)^n. Errors for a
/// negative or non-finite `dlc`.
pub fn gaussian_repeatable_factor(dlc: f64, n: u32) -> Result<f64> {
    check_dlc(dlc)?;
    Ok((1.0 + NORMAL_Z95 * dlc).powi(n as i32))
}

fn check_dlc(dlc: f64) -> Result<()> {
    if !(dlc.is_finite() && dlc >= 0.0) {
        return Err(BusdynError::invalid(
            "dynamic load coefficient dlc",
            dlc,
            "a finite value ≥ 0",
        ));
    }
    Ok(())
}

/// Damage of an axle from its simulated load history `load_n` (N, uniform in time, so uniform
/// along the road at constant speed) and static load `static_load_n` (N). Negative loads count
/// as zero force (the wheel is off the road).
pub fn axle_damage_from_history(load_n: &[f64], static_load_n: f64) -> Result<AxleDamage> {
    let mut factors = Vec::with_capacity(SENSITIVITY_EXPONENTS.len());
    let mut first: Option<AxleLoadMetrics> = None;
    for n in SENSITIVITY_EXPONENTS {
        let m = AxleLoadMetrics::compute(load_n, static_load_n, f64::from(n))?;
        let relative: Vec<f64> = load_n
            .iter()
            .map(|&p| (p / static_load_n).max(0.0).powi(n as i32))
            .collect();
        factors.push(AxleFactors {
            exponent: n,
            mean: m.power_mean_factor,
            gaussian_mean: gaussian_eisenmann_n(m.dlc, n)?,
            repeatable: stats::percentile(&relative, REPEATABLE_PERCENTILE)?,
        });
        first.get_or_insert(m);
    }
    let m = first.expect("at least one exponent");
    Ok(AxleDamage {
        static_load_n,
        dlc: m.dlc,
        crest_factor: Some(m.crest_factor),
        zero_load_fraction: m.zero_load_fraction,
        factors,
    })
}

/// Damage of an axle from a given dynamic load coefficient `dlc` (e.g. measured by weigh-in-motion
/// or taken from the literature) and its static load `static_load_n` (N > 0), assuming a
/// Gaussian load: Φ_mean = Eisenmann's moment, Φ_95 = (1 + z₉₅·s)^n.
pub fn axle_damage_from_dlc(static_load_n: f64, dlc: f64) -> Result<AxleDamage> {
    if !(static_load_n.is_finite() && static_load_n > 0.0) {
        return Err(BusdynError::invalid(
            "static axle load (N)",
            static_load_n,
            "a finite value > 0 N",
        ));
    }
    check_dlc(dlc)?;
    let factors = SENSITIVITY_EXPONENTS
        .iter()
        .map(|&n| {
            let g = gaussian_eisenmann_n(dlc, n)?;
            Ok(AxleFactors {
                exponent: n,
                mean: g,
                gaussian_mean: g,
                repeatable: gaussian_repeatable_factor(dlc, n)?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(AxleDamage {
        static_load_n,
        dlc,
        crest_factor: None,
        zero_load_fraction: 0.0,
        factors,
    })
}
