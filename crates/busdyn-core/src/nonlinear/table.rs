//! Piecewise-linear characteristics from measured points (damper dyno force–velocity curves,
//! air-spring force–deflection curves), extrapolated linearly beyond the end points, with their
//! exact integral (the stored energy of a tabulated spring). See docs/nonlinear.md, "Tables".

use serde::Serialize;

use crate::error::{BusdynError, Result};

/// A piecewise-linear function y(x) through points with strictly increasing x, extended beyond
/// the first and last point along the end segments.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    /// Abscissae, strictly increasing (m/s for dampers, m for springs).
    pub x: Vec<f64>,
    /// Ordinates, N.
    pub y: Vec<f64>,
    /// `[x_i, y_i, slope_i]` of each segment in one place (the right-hand side evaluates
    /// tables millions of times).
    #[serde(skip)]
    seg: Vec<[f64; 3]>,
    /// `(x0, 1/Δx)` when the points are equally spaced, for a direct segment lookup.
    #[serde(skip)]
    uniform: Option<(f64, f64)>,
}

impl Table {
    /// Check the points: at least two, equal lengths, finite, strictly increasing `x`.
    /// `what` names the table in messages (`front_damper_table`), `x_name` its abscissa.
    pub fn new(x: Vec<f64>, y: Vec<f64>, what: &str, x_name: &str) -> Result<Self> {
        if x.len() != y.len() {
            return Err(BusdynError::invalid(
                format!("{what} lengths"),
                format!("{} {x_name} and {} force_n values", x.len(), y.len()),
                "as many forces as abscissae",
            ));
        }
        if x.len() < 2 {
            return Err(BusdynError::invalid(
                format!("{what} points"),
                x.len(),
                "at least two points",
            ));
        }
        for (i, (a, b)) in x.iter().zip(&y).enumerate() {
            if !a.is_finite() || !b.is_finite() {
                return Err(BusdynError::invalid(
                    format!("{what} point {}", i + 1),
                    format!("({a}, {b})"),
                    "finite numbers",
                ));
            }
        }
        if let Some(i) = x.windows(2).position(|w| w[1] <= w[0]) {
            return Err(BusdynError::invalid(
                format!("{what} {x_name}"),
                format!(
                    "{} then {} (points {} and {})",
                    x[i],
                    x[i + 1],
                    i + 1,
                    i + 2
                ),
                format!("strictly increasing {x_name}"),
            ));
        }
        let seg = x
            .windows(2)
            .zip(y.windows(2))
            .map(|(a, b)| [a[0], b[0], (b[1] - b[0]) / (a[1] - a[0])])
            .collect();
        let dx = (x[x.len() - 1] - x[0]) / (x.len() - 1) as f64;
        let uniform = x
            .iter()
            .enumerate()
            .all(|(i, v)| (v - (x[0] + i as f64 * dx)).abs() <= 1e-9 * dx)
            .then_some((x[0], 1.0 / dx));
        Ok(Self { x, y, seg, uniform })
    }

    /// Index of the segment used at `v`: the first or last segment outside the points.
    #[inline(always)]
    pub(crate) fn segment(&self, v: f64) -> usize {
        let last = self.seg.len() - 1;
        match self.uniform {
            Some((x0, inv_dx)) => {
                // Truncation is the floor for f ≥ 0 (and needs no libm call). Round-off at a
                // point may land one segment off; the value is continuous there.
                let f = (v - x0) * inv_dx;
                if f <= 0.0 { 0 } else { (f as usize).min(last) }
            }
            // First segment whose right end is at or beyond v.
            None => self.x[1..=last].partition_point(|&xi| xi < v),
        }
    }

    /// y(v), linear between points and along the end segments beyond them.
    #[inline(always)]
    pub fn eval(&self, v: f64) -> f64 {
        let [x0, y0, k] = self.seg[self.segment(v)];
        y0 + k * (v - x0)
    }

    /// Intercept and slope `(α, β)` of segment `i`: y = α + β x there.
    #[inline]
    pub(crate) fn affine(&self, i: usize) -> (f64, f64) {
        let [x0, y0, k] = self.seg[i];
        (y0 - k * x0, k)
    }

    /// ∫ y dx from `a` to `b` (exact for the piecewise-linear function).
    pub fn integral(&self, a: f64, b: f64) -> f64 {
        if b < a {
            return -self.integral(b, a);
        }
        // Break points strictly between a and b, then one trapezoid per piece (exact on lines).
        let (mut sum, mut lo, mut f_lo) = (0.0, a, self.eval(a));
        for (&k, &f_k) in self.x[1..self.x.len() - 1]
            .iter()
            .zip(&self.y[1..self.y.len() - 1])
        {
            if k > lo && k < b {
                sum += 0.5 * (f_lo + f_k) * (k - lo);
                (lo, f_lo) = (k, f_k);
            }
        }
        sum + 0.5 * (f_lo + self.eval(b)) * (b - lo)
    }

    /// The x where y(x) = `target`, for a table whose y strictly increases; `None` when the
    /// target lies outside the tabulated ys (it would need the extrapolation).
    pub fn inverse_within(&self, target: f64) -> Option<f64> {
        let n = self.x.len();
        if target < self.y[0] || target > self.y[n - 1] {
            return None;
        }
        let i = self.y.windows(2).position(|w| target <= w[1])?;
        let (x0, x1, y0, y1) = (self.x[i], self.x[i + 1], self.y[i], self.y[i + 1]);
        Some(x0 + (x1 - x0) * (target - y0) / (y1 - y0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t() -> Table {
        Table::new(vec![-1.0, 0.0, 2.0], vec![-3.0, 0.0, 2.0], "t", "x").unwrap()
    }

    #[test]
    fn interpolates_and_extrapolates_along_end_segments() {
        let t = t();
        assert_eq!(t.eval(-0.5), -1.5);
        assert_eq!(t.eval(1.0), 1.0);
        assert_eq!(t.eval(-2.0), -6.0); // slope 3 continued
        assert_eq!(t.eval(4.0), 4.0); // slope 1 continued
    }

    #[test]
    fn integral_is_exact_across_break_points() {
        // ∫_{-2}^{3} by hand: [-2,-1]: (-6-3)/2 = -4.5; [-1,0]: -1.5; [0,2]: 2; [2,3]: 2.5.
        let i = t().integral(-2.0, 3.0);
        assert!((i - (-4.5 - 1.5 + 2.0 + 2.5)).abs() < 1e-15, "{i}");
        assert!((t().integral(3.0, -2.0) + i).abs() < 1e-15);
    }

    #[test]
    fn inverse_stays_inside_the_table() {
        let t = t();
        assert_eq!(t.inverse_within(1.0), Some(1.0));
        assert_eq!(t.inverse_within(-1.5), Some(-0.5));
        assert_eq!(t.inverse_within(2.5), None);
    }

    #[test]
    fn uniform_and_general_lookups_agree() {
        let x: Vec<f64> = (0..9).map(|i| -0.08 + 0.02 * i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| v * v * v + 2.0 * v).collect();
        let u = Table::new(x.clone(), y.clone(), "u", "x").unwrap();
        assert!(u.uniform.is_some());
        let mut xg = x.clone();
        xg[4] += 1e-4; // no longer uniform
        let mut yg = y.clone();
        yg[4] = xg[4].powi(3) + 2.0 * xg[4];
        let g = Table::new(xg.clone(), yg, "g", "x").unwrap();
        assert!(g.uniform.is_none());
        for i in 0..400 {
            let v = -0.12 + 0.24 * i as f64 / 399.0;
            // Brute force: the segment whose span holds v (ends extended).
            let seg = |xs: &[f64]| {
                (0..xs.len() - 1)
                    .find(|&j| v <= xs[j + 1])
                    .unwrap_or(xs.len() - 2)
            };
            assert_eq!(g.segment(v), seg(&xg), "{v}");
            let (su, sb) = (u.segment(v), seg(&x));
            assert!(
                su == sb || (v - x[sb + 1]).abs() < 1e-12 || (v - x[sb]).abs() < 1e-12,
                "{v}"
            );
            let j = sb;
            let want = y[j] + (y[j + 1] - y[j]) * (v - x[j]) / (x[j + 1] - x[j]);
            assert!((u.eval(v) - want).abs() < 1e-12, "{v}");
        }
    }

    #[test]
    fn bad_tables_are_refused() {
        assert!(Table::new(vec![0.0], vec![0.0], "t", "x").is_err());
        assert!(Table::new(vec![0.0, 1.0], vec![0.0], "t", "x").is_err());
        assert!(Table::new(vec![0.0, 0.0], vec![0.0, 1.0], "t", "x").is_err());
        assert!(Table::new(vec![0.0, f64::NAN], vec![0.0, 1.0], "t", "x").is_err());
    }
}
