//! The frequency grid on which spectral integrals are evaluated: log-spaced, plus a refinement
//! around every resonance whose spacing is a fixed fraction of the peak's half-power half-width,
//! so the lightest-damped mode is resolved however light its damping.
//!
//! The point density (points per Hz) is
//! `ρ(f) = max(N_dec/(f ln 10), max_i (κ/γ_i) / (1 + ((f − f_i)/(K γ_i))²))`
//! with `f_i` a mode's damped frequency and `γ_i = |Re λ_i|/2π` its half-power half-width (Hz):
//! the spacing is `γ_i/κ` at the peak and blends smoothly into the log spacing `K` half-widths
//! away. Each peak adds at most `π κ K` points whatever its damping, so the grid size is bounded;
//! a heavily damped peak (γ_i/κ wider than the log spacing at f_i) is not refined at all.
//! Points are placed by marching `f ← f + 1/ρ(f + 1/(2ρ(f)))`. See docs/frequency-domain.md.

use serde::{Deserialize, Serialize};

use crate::error::{BusdynError, Result};

/// How dense the integration grid is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSettings {
    /// Base density N_dec, points per decade of frequency.
    pub points_per_decade: f64,
    /// Density κ at a resonance peak, points per half-power half-width.
    pub points_per_halfwidth: f64,
    /// Width K of each refinement, in half-widths.
    pub refinement_halfwidths: f64,
}

impl Default for GridSettings {
    /// 72 points per decade, 3 points per half-width, refinements 12 half-widths wide: about
    /// 175 points for the IK-301 over 0.24–63 Hz (80 km/h); r.m.s. values within 1e-5 of a
    /// brute-force integral for the IK-301 at ±50 % stiffness and damping and 20–120 km/h, and
    /// within 2e-4 with modes as lightly damped as ζ = 0.025 (see the tests).
    fn default() -> Self {
        Self {
            points_per_decade: 72.0,
            points_per_halfwidth: 3.0,
            refinement_halfwidths: 12.0,
        }
    }
}

impl GridSettings {
    /// Every density scaled by `factor` (for convergence checks).
    pub fn refined(&self, factor: f64) -> Self {
        Self {
            points_per_decade: self.points_per_decade * factor,
            points_per_halfwidth: self.points_per_halfwidth * factor,
            refinement_halfwidths: self.refinement_halfwidths,
        }
    }

    /// Check the settings: finite, positive, and at most 10⁶ points in all.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("grid points per decade", self.points_per_decade),
            ("grid points per half-width", self.points_per_halfwidth),
            (
                "grid refinement width (half-widths)",
                self.refinement_halfwidths,
            ),
        ] {
            if !(v.is_finite() && v > 0.0 && v <= 1e5) {
                return Err(BusdynError::invalid(name, v, "a positive number up to 1e5"));
            }
        }
        Ok(())
    }
}

/// A resonance to refine around.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Centre (damped frequency), Hz.
    pub f_hz: f64,
    /// Half-power half-width γ = |Re λ|/2π, Hz.
    pub halfwidth_hz: f64,
}

/// Most points a grid may have.
const MAX_POINTS: usize = 1_000_000;

/// The grid from `f_lo_hz` to `f_hi_hz` (both included), refined around `peaks`.
pub fn integration_grid(
    f_lo_hz: f64,
    f_hi_hz: f64,
    peaks: &[Peak],
    s: &GridSettings,
) -> Result<Vec<f64>> {
    s.validate()?;
    if !(f_lo_hz.is_finite() && f_lo_hz > 0.0 && f_hi_hz.is_finite() && f_hi_hz > f_lo_hz) {
        return Err(BusdynError::invalid(
            "spectral frequency band (Hz)",
            format!("{f_lo_hz}..{f_hi_hz}"),
            "0 < lower < upper, finite",
        ));
    }
    let base = s.points_per_decade / std::f64::consts::LN_10;
    // A heavily damped peak (spacing γ/κ at its centre wider than the log spacing there) needs
    // no refinement and is dropped; so the IK-301's grid is the plain log grid.
    let peaks: Vec<(f64, f64, f64)> = peaks
        .iter()
        .filter(|p| p.f_hz.is_finite() && p.halfwidth_hz.is_finite() && p.halfwidth_hz > 0.0)
        .filter(|p| s.points_per_halfwidth / p.halfwidth_hz > base / p.f_hz.max(f_lo_hz))
        .map(|p| {
            (
                p.f_hz,
                s.points_per_halfwidth / p.halfwidth_hz,
                1.0 / (s.refinement_halfwidths * p.halfwidth_hz),
            )
        })
        .collect();
    // The largest of the densities (not their sum), so that overlapping refinements of nearby
    // modes do not pile up points.
    let density = |f: f64| {
        let mut r = base / f;
        for &(fc, peak, inv_w) in &peaks {
            let x = (f - fc) * inv_w;
            r = r.max(peak / (1.0 + x * x));
        }
        r
    };
    let mut grid = Vec::with_capacity(512);
    let mut f = f_lo_hz;
    grid.push(f);
    loop {
        let h = 1.0 / density(f + 0.5 / density(f));
        // Close on the upper edge without leaving a sliver of an interval.
        if f + 1.5 * h >= f_hi_hz {
            if f + h < f_hi_hz {
                grid.push(0.5 * (f + f_hi_hz));
            }
            grid.push(f_hi_hz);
            break;
        }
        f += h;
        grid.push(f);
        if grid.len() > MAX_POINTS {
            return Err(BusdynError::invalid(
                "spectral grid size",
                grid.len(),
                format!("at most {MAX_POINTS} points (lower the grid densities)"),
            ));
        }
    }
    Ok(grid)
}

/// Quadrature weights on a grid: the trapezoidal rule in ln f (`∫F df = ∫F f d ln f`), which
/// is exact-to-O(h²/12) for the power laws of road spectra (the rule in f is 6× worse there)
/// and, on the refined spacing, spectrally accurate across resonance peaks. A second set on
/// every other point gives the error estimate `|I_h − I_2h|/3`.
#[derive(Debug, Clone, PartialEq)]
pub struct Quadrature {
    fine: Vec<f64>,
    coarse: Vec<f64>,
}

impl Quadrature {
    /// The weights for `grid` (increasing, positive frequencies).
    pub fn new(grid: &[f64]) -> Self {
        let n = grid.len();
        let mut fine = vec![0.0; n];
        let mut coarse = vec![0.0; n];
        let add = |w: &mut Vec<f64>, i: usize, j: usize| {
            let du = (grid[j] / grid[i]).ln();
            w[i] += 0.5 * du * grid[i];
            w[j] += 0.5 * du * grid[j];
        };
        for i in 0..n.saturating_sub(1) {
            add(&mut fine, i, i + 1);
        }
        let mut i = 0;
        while i + 2 < n {
            add(&mut coarse, i, i + 2);
            i += 2;
        }
        if i + 1 < n {
            add(&mut coarse, i, n - 1);
        }
        Self { fine, coarse }
    }

    /// `(∫ values df, error estimate)` with `values` sampled on the grid.
    pub fn integrate(&self, values: &[f64]) -> (f64, f64) {
        let dot = |w: &[f64]| w.iter().zip(values).map(|(w, v)| w * v).sum::<f64>();
        let (fine, coarse) = (dot(&self.fine), dot(&self.coarse));
        (fine, (fine - coarse).abs() / 3.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_spans_the_band_and_is_increasing() {
        let g = integration_grid(0.25, 60.0, &[], &GridSettings::default()).unwrap();
        assert_eq!(g[0], 0.25);
        assert_eq!(*g.last().unwrap(), 60.0);
        assert!(g.windows(2).all(|w| w[1] > w[0]));
        // 72 points per decade over log10(240) = 2.38 decades.
        let expected = 72.0 * (60.0f64 / 0.25).log10();
        assert!(
            (g.len() as f64 - expected).abs() < 3.0,
            "{} vs {expected}",
            g.len()
        );
    }

    #[test]
    fn lorentzian_peak_is_integrated_to_its_closed_form() {
        // ∫ γ²/((f − f0)² + γ²) df over [a, b] = γ (atan((b − f0)/γ) − atan((a − f0)/γ)).
        for gamma in [1e-3, 1e-2, 0.3] {
            let (f0, a, b) = (5.0, 0.25, 60.0);
            let peaks = [Peak {
                f_hz: f0,
                halfwidth_hz: gamma,
            }];
            let g = integration_grid(a, b, &peaks, &GridSettings::default()).unwrap();
            let v: Vec<f64> = g
                .iter()
                .map(|f| gamma * gamma / ((f - f0).powi(2) + gamma * gamma))
                .collect();
            let (i, err) = Quadrature::new(&g).integrate(&v);
            let exact = gamma * (((b - f0) / gamma).atan() - ((a - f0) / gamma).atan());
            // A bare peak is the worst case: the integral is all peak and tails (3e-4 to 8e-4;
            // in the spectral integrals the peak is one part among smooth ones).
            let actual = ((i - exact) / exact).abs();
            assert!(
                actual < 1e-3,
                "γ {gamma}: {i} vs {exact}, {} points",
                g.len()
            );
            // Here the error is O(h²) and the estimate tracks it.
            assert!(
                err / exact > 0.5 * actual && err / exact < 2.0 * actual,
                "estimate {err}"
            );
            // Bounded size whatever the damping: the log grid plus at most π κ K.
            let bound = 72.0 * (b / a).log10() + std::f64::consts::PI * 3.0 * 12.0 + 2.0;
            assert!(
                (g.len() as f64) < bound,
                "{} points, bound {bound}",
                g.len()
            );
        }
    }

    #[test]
    fn power_law_is_integrated_in_log_space_to_h2_over_12() {
        // ∫ f⁻² df over [0.25, 60] = 1/0.25 − 1/60; the log-space rule errs by ≈ h²/12.
        let g = integration_grid(0.25, 60.0, &[], &GridSettings::default()).unwrap();
        let v: Vec<f64> = g.iter().map(|f| f.powi(-2)).collect();
        let (i, _) = Quadrature::new(&g).integrate(&v);
        let exact = 1.0 / 0.25 - 1.0 / 60.0;
        let h = std::f64::consts::LN_10 / 72.0;
        assert!(
            ((i - exact) / exact).abs() < 1.2 * h * h / 12.0,
            "{i} vs {exact}"
        );
    }

    #[test]
    fn bad_bands_and_settings_are_refused() {
        let s = GridSettings::default();
        assert!(integration_grid(0.0, 1.0, &[], &s).is_err());
        assert!(integration_grid(2.0, 1.0, &[], &s).is_err());
        let bad = GridSettings {
            points_per_decade: f64::NAN,
            ..s
        };
        let e = integration_grid(1.0, 2.0, &[], &bad)
            .unwrap_err()
            .to_string();
        assert!(e.contains("points per decade"), "{e}");
    }
}
