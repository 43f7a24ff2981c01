//! The ISO 8608 road that best explains measured or published responses: Gd(n0) and waviness w
//! fitted to targets of spectral outputs (a_w, DLC per axle, r.m.s. accelerations, …) by least
//! squares on the logarithms, within bounds. See docs/frequency-domain.md, "Road fit".
//!
//! Every spectral r.m.s. value is proportional to √Gd(n0), so for a given w the best
//! `ln Gd(n0)` is closed-form (twice the mean log ratio of target to prediction, clamped to its
//! bounds); what is left is a one-dimensional search over w (a scan, then golden section).

use serde::Serialize;

use super::grid::GridSettings;
use super::road_spectrum::SpectralRoad;
use super::spectral::{QUANTITIES, SpectralModel, SpectralResult, quantity_key};
use crate::error::{BusdynError, Result};
use crate::params::BusParams;
use crate::road::RoadClass;

/// One target: a spectral quantity and the value it should take.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitTarget {
    /// The quantity's JSON key (`aw_m_s2`, `dlc_front`, …).
    pub name: String,
    /// Target value, in the quantity's unit.
    pub value: f64,
}

/// Parse targets written `name=value,name=value` (names or aliases of
/// [`super::spectral::QUANTITIES`], e.g. `aw=0.418,dlc_front=0.074,dlc_rear=0.070`).
pub fn parse_targets(text: &str) -> Result<Vec<FitTarget>> {
    let allowed = || {
        QUANTITIES
            .iter()
            .map(|(k, a)| {
                if k == a {
                    k.to_string()
                } else {
                    format!("{a} ({k})")
                }
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out: Vec<FitTarget> = Vec::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (name, value) = item
            .split_once('=')
            .ok_or_else(|| BusdynError::invalid("fit target", item, "name=value, e.g. aw=0.418"))?;
        let key = quantity_key(name).ok_or_else(|| {
            BusdynError::invalid(
                "fit target name",
                name.trim(),
                format!("one of {}", allowed()),
            )
        })?;
        let v: f64 = value.trim().parse().map_err(|_| {
            BusdynError::invalid(
                format!("fit target {key}"),
                value.trim(),
                "a positive number",
            )
        })?;
        out.push(FitTarget {
            name: key.to_string(),
            value: v,
        });
    }
    check_targets(&out)?;
    Ok(out)
}

fn check_targets(targets: &[FitTarget]) -> Result<()> {
    if targets.is_empty() {
        return Err(BusdynError::invalid(
            "fit targets",
            "none",
            "at least one target, e.g. aw=0.418",
        ));
    }
    for (i, t) in targets.iter().enumerate() {
        if quantity_key(&t.name) != Some(t.name.as_str()) {
            return Err(BusdynError::invalid(
                "fit target name",
                &t.name,
                format!(
                    "one of {}",
                    QUANTITIES
                        .iter()
                        .map(|(k, _)| *k)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
        if !(t.value.is_finite() && t.value > 0.0) {
            return Err(BusdynError::invalid(
                format!("fit target {}", t.name),
                t.value,
                "a positive finite number",
            ));
        }
        if targets[..i].iter().any(|u| u.name == t.name) {
            return Err(BusdynError::invalid(
                "fit targets",
                format!("{} given twice", t.name),
                "each quantity at most once",
            ));
        }
    }
    Ok(())
}

/// Settings of a road fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RoadFitConfig {
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Band and band-pass of the road (its Gd(n0) and w are what is fitted and are ignored).
    pub road: SpectralRoad,
    /// Bounds on Gd(n0), m³.
    pub gd_n0_bounds_m3: (f64, f64),
    /// Bounds on the waviness w.
    pub waviness_bounds: (f64, f64),
    /// Fit Gd(n0) only, at this w. With a single target and no fixed w, w = 2 is used (one
    /// target cannot decide two unknowns).
    pub fixed_waviness: Option<f64>,
    /// Integration grid.
    pub grid: GridSettings,
}

/// w used when one target leaves the waviness undetermined (the ISO 8608 class table's).
pub const DEFAULT_WAVINESS: f64 = 2.0;

impl Default for RoadFitConfig {
    /// 80 km/h on the default road's band (0.011–2.83 cycles/m, band-pass 0.74–44.44 m);
    /// Gd(n0) within 10⁻⁸…1 m³ (far beyond classes A–H), w within 1…3.5 (measured roads
    /// 1.8–2.2).
    fn default() -> Self {
        Self {
            speed_kmh: 80.0,
            road: SpectralRoad::default_road(),
            gd_n0_bounds_m3: (1e-8, 1.0),
            waviness_bounds: (1.0, 3.5),
            fixed_waviness: None,
            grid: GridSettings::default(),
        }
    }
}

/// How one target is met.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TargetResidual {
    /// Quantity (JSON key).
    pub name: String,
    /// Target value.
    pub target: f64,
    /// Value on the fitted road.
    pub fitted: f64,
    /// fitted/target − 1.
    pub rel_residual: f64,
    /// ln(fitted/target), the fitted residual.
    pub log_residual: f64,
}

/// The fitted road and how well it explains the targets.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RoadFitResult {
    /// Fitted Gd(n0), m³.
    pub gd_n0_m3: f64,
    /// Fitted (or fixed) waviness.
    pub waviness: f64,
    /// ISO 8608 class of the fitted Gd(n0) (class limits are defined for w = 2).
    pub iso8608_class: RoadClass,
    /// Whether w was fixed rather than fitted.
    pub waviness_fixed: bool,
    /// Whether a fitted value ended on a bound (the targets want a road outside the bounds).
    pub at_bound: bool,
    /// Residual of each target.
    pub residuals: Vec<TargetResidual>,
    /// r.m.s. of the log residuals (0 = exact match).
    pub rms_log_residual: f64,
    /// Every spectral figure on the fitted road.
    pub response: SpectralResult,
    /// The fitted road's warnings (the spectral response's: an axle whose tyre lifts off so
    /// often that the linear model, and so the fit, no longer holds).
    pub warnings: Vec<String>,
    /// Settings used.
    pub config: RoadFitConfig,
}

fn check_bounds(name: &str, (lo, hi): (f64, f64), positive: bool) -> Result<()> {
    let ok = lo.is_finite() && hi.is_finite() && hi >= lo && (!positive || lo > 0.0);
    if ok {
        Ok(())
    } else {
        Err(BusdynError::invalid(
            name,
            format!("{lo}..{hi}"),
            if positive {
                "finite bounds 0 < lower <= upper"
            } else {
                "finite bounds lower <= upper"
            },
        ))
    }
}

/// Fit Gd(n0) and w so that the spectral response of `params` matches `targets`.
pub fn fit_road(
    params: &BusParams,
    targets: &[FitTarget],
    config: &RoadFitConfig,
) -> Result<RoadFitResult> {
    check_targets(targets)?;
    check_bounds("Gd(n0) bounds (m^3)", config.gd_n0_bounds_m3, true)?;
    check_bounds("waviness bounds", config.waviness_bounds, false)?;
    let fixed = match config.fixed_waviness {
        Some(w) => Some(w),
        None if targets.len() == 1 => Some(DEFAULT_WAVINESS),
        None => None,
    };
    let (w_lo, w_hi) = match fixed {
        Some(w) => (w, w),
        None => config.waviness_bounds,
    };
    let gd_ref = 1e-4;
    let reference = config.road.with_level(gd_ref, w_lo);
    let model = SpectralModel::new(params, &reference, config.speed_kmh, &config.grid)?;
    let (ln_lo, ln_hi) = (config.gd_n0_bounds_m3.0.ln(), config.gd_n0_bounds_m3.1.ln());
    let ln_targets: Vec<f64> = targets.iter().map(|t| t.value.ln()).collect();
    // For one w: the best ln Gd(n0) (closed form, clamped) and the sum of squared log residuals.
    let solve = |w: f64| -> Result<(f64, f64)> {
        let r = model.response(&config.road.with_level(gd_ref, w))?;
        let mut d = Vec::with_capacity(targets.len());
        for (t, lt) in targets.iter().zip(&ln_targets) {
            let y = r.quantity(&t.name).unwrap_or(f64::NAN);
            if !(y.is_finite() && y > 0.0) {
                return Err(BusdynError::Numerical {
                    what: "road fit".into(),
                    message: format!(
                        "{} is {y} on the reference road; it cannot be fitted",
                        t.name
                    ),
                });
            }
            d.push(lt - y.ln());
        }
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        let ln_gd = (gd_ref.ln() + 2.0 * mean).clamp(ln_lo, ln_hi);
        let shift = 0.5 * (ln_gd - gd_ref.ln());
        let j = d.iter().map(|di| (shift - di).powi(2)).sum::<f64>();
        Ok((ln_gd, j))
    };
    let w = if w_hi > w_lo {
        minimise_1d(w_lo, w_hi, |w| solve(w).map(|(_, j)| j))?
    } else {
        w_lo
    };
    let (ln_gd, _) = solve(w)?;
    let gd = ln_gd.exp();
    let road = config.road.with_level(gd, w);
    let response = model.response(&road)?;
    let residuals: Vec<TargetResidual> = targets
        .iter()
        .map(|t| {
            let fitted = response.quantity(&t.name).unwrap_or(f64::NAN);
            TargetResidual {
                name: t.name.clone(),
                target: t.value,
                fitted,
                rel_residual: fitted / t.value - 1.0,
                log_residual: (fitted / t.value).ln(),
            }
        })
        .collect();
    let rms_log_residual = (residuals
        .iter()
        .map(|r| r.log_residual.powi(2))
        .sum::<f64>()
        / residuals.len() as f64)
        .sqrt();
    let near = |x: f64, b: f64| (x - b).abs() <= 1e-6 * b.abs().max(1.0);
    let at_bound = near(ln_gd, ln_lo)
        || near(ln_gd, ln_hi)
        || (fixed.is_none() && (near(w, w_lo) || near(w, w_hi)));
    Ok(RoadFitResult {
        gd_n0_m3: gd,
        waviness: w,
        iso8608_class: RoadClass::classify(gd),
        waviness_fixed: fixed.is_some(),
        at_bound,
        residuals,
        rms_log_residual,
        warnings: response.warnings.clone(),
        response,
        config: *config,
    })
}

/// Minimum of `f` on [lo, hi]: a 33-point scan, then golden section around the best point.
fn minimise_1d(lo: f64, hi: f64, f: impl Fn(f64) -> Result<f64>) -> Result<f64> {
    const SCAN: usize = 33;
    let step = (hi - lo) / (SCAN - 1) as f64;
    let mut best = (lo, f64::INFINITY);
    for i in 0..SCAN {
        let x = lo + step * i as f64;
        let v = f(x)?;
        if v < best.1 {
            best = (x, v);
        }
    }
    let (mut a, mut b) = ((best.0 - step).max(lo), (best.0 + step).min(hi));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    while b - a > 1e-7 * (1.0 + best.0.abs()) {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d)?;
        }
    }
    let x = 0.5 * (a + b);
    // The scan's best point wins if the bracket's interior is worse (a minimum on the bound).
    Ok(if f(x)? <= best.1 { x } else { best.0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_interior_and_boundary_minima() {
        let x = minimise_1d(1.0, 3.5, |w| Ok((w - 2.3f64).powi(2))).unwrap();
        assert!((x - 2.3).abs() < 1e-6, "{x}");
        let x = minimise_1d(1.0, 3.5, Ok).unwrap();
        assert!((x - 1.0).abs() < 1e-6, "{x}");
    }
}
