//! Monte Carlo over road realisations (docs/sweeps.md, "Replicates"): every grid point of a
//! sweep runs on N synthetic roads that differ only in their seed, and each metric is reported
//! as the mean, the sample standard deviation and a Student-t 95 % confidence interval of the
//! mean over the N realisations.
//!
//! Seeds: replicate 0 uses the road's own seed `s`, so its row equals the plain sweep's;
//! replicate r ≥ 1 uses `splitmix64(s + r · 0x9E37_79B9_7F4A_7C15) mod 2^53` (Steele, Lea and
//! Flood 2014: the finaliser of SplitMix64, whose outputs for consecutive inputs are
//! statistically independent), kept below 2^53 so a seed survives a trip through a float.
//! The seeds depend only on the base seed and r, never on the thread count; each grid point
//! summarises its N cases in replicate order on one worker, so the numbers are the same on
//! any number of threads.

use std::sync::atomic::Ordering;

use rayon::prelude::*;
use serde::Serialize;

use super::{
    Axis, CaseResult, METRICS, Plan, SweepControl, SweepResult, SweepSpec, Target, ValueMode,
};
use crate::error::{BusdynError, Result};

/// Most road realisations per grid point.
pub const MAX_REPLICATES: usize = 10_000;

/// The SplitMix64 increment (2^64 / φ, odd).
const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// The road seed of replicate `r` of a study whose road has seed `base` (see the module
/// documentation): `base` itself for r = 0, a SplitMix64 hash below 2^53 otherwise.
pub fn replicate_seed(base: u64, r: usize) -> u64 {
    if r == 0 {
        return base;
    }
    let mut z = base.wrapping_add((r as u64).wrapping_mul(GOLDEN_GAMMA));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    z & crate::defaults::MAX_SEED
}

/// Mean, spread and 95 % confidence interval of one metric over a grid point's replicates, in
/// the metric's unit (NaN when a replicate does not define the metric).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MetricSummary {
    /// Column name of the metric (`aw_m_s2`).
    pub metric: &'static str,
    /// Mean over the replicates.
    pub mean: f64,
    /// Sample standard deviation (divisor N − 1).
    pub std: f64,
    /// Lower end of the 95 % confidence interval of the mean, `mean − t·std/√N`.
    pub ci95_lo: f64,
    /// Upper end, `mean + t·std/√N`.
    pub ci95_hi: f64,
}

impl MetricSummary {
    /// Half-width of the confidence interval, `t·std/√N`.
    pub fn half_width(&self) -> f64 {
        0.5 * (self.ci95_hi - self.ci95_lo)
    }

    /// Width of the confidence interval relative to the mean, (hi − lo)/|mean|, in % (NaN for
    /// a zero mean): how far one more study could move the figure.
    pub fn relative_ci_width_pct(&self) -> f64 {
        if self.mean == 0.0 {
            return f64::NAN;
        }
        100.0 * (self.ci95_hi - self.ci95_lo) / self.mean.abs()
    }

    /// Summary of `values` with the two-sided 95 % Student quantile `t` for N − 1 degrees of
    /// freedom.
    fn of(metric: &'static str, values: &[f64], t: f64) -> Self {
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0);
        let std = var.sqrt();
        let half = t * std / n.sqrt();
        Self {
            metric,
            mean,
            std,
            ci95_lo: mean - half,
            ci95_hi: mean + half,
        }
    }
}

/// One grid point of a replicated sweep.
#[derive(Debug, Clone, Serialize)]
pub struct ReplicatePoint {
    /// Position in grid order.
    pub index: usize,
    /// Index along each axis.
    pub coords: Vec<usize>,
    /// One summary per metric, in [`METRICS`] order.
    pub metrics: Vec<MetricSummary>,
}

impl ReplicatePoint {
    /// The summary of the metric with column name `column` (`aw_m_s2`), if any.
    pub fn metric(&self, column: &str) -> Option<&MetricSummary> {
        self.metrics.iter().find(|m| m.metric == column)
    }
}

/// A sweep run on N road realisations per grid point.
#[derive(Debug, Clone, Serialize)]
pub struct ReplicateResult {
    /// Realisations per grid point.
    pub replicates: usize,
    /// The road seed of each replicate ([`replicate_seed`] of the road's seed).
    pub seeds: Vec<u64>,
    /// The two-sided 95 % Student quantile t(0.975, N − 1) behind the intervals.
    pub t_975: f64,
    /// Replicate 0 of every grid point (the road's own seed): the plain sweep's rows, which
    /// carry the grid's parameters, speeds and classes.
    pub first: SweepResult,
    /// The summaries, one per grid point in grid order.
    pub points: Vec<ReplicatePoint>,
}

impl ReplicateResult {
    /// The grid point at `coords`, if any.
    pub fn at(&self, coords: &[usize]) -> Option<&ReplicatePoint> {
        let case = self.first.at(coords)?;
        self.points.get(case.index - self.points.first()?.index)
    }

    /// Every column in table order: the plain sweep's leading columns (case, axis values,
    /// varied parameters), then `<metric>_mean`, `_std`, `_ci95_lo`, `_ci95_hi` per metric.
    pub fn columns(&self) -> Vec<(String, super::ColumnData)> {
        let first_metric = METRICS[0].column;
        let mut cols: Vec<_> = self
            .first
            .columns()
            .into_iter()
            .take_while(|(n, _)| n != first_metric)
            .collect();
        for (k, m) in METRICS.iter().enumerate() {
            let col = |f: fn(&MetricSummary) -> f64| {
                super::ColumnData::Number(self.points.iter().map(|p| f(&p.metrics[k])).collect())
            };
            cols.push((format!("{}_mean", m.column), col(|s| s.mean)));
            cols.push((format!("{}_std", m.column), col(|s| s.std)));
            cols.push((format!("{}_ci95_lo", m.column), col(|s| s.ci95_lo)));
            cols.push((format!("{}_ci95_hi", m.column), col(|s| s.ci95_hi)));
        }
        cols
    }
}

/// [`super::Sweep::replicates`]: `spec` on `replicates` realisations of its synthetic road per
/// grid point, restricted to the grid points `points` (grid order, `None`: all), with the same
/// rows as the whole study (chunks concatenated in order equal it).
pub(super) fn run_replicate_points(
    spec: &SweepSpec,
    replicates: usize,
    points: Option<std::ops::Range<usize>>,
    threads: usize,
    control: SweepControl<'_>,
) -> Result<ReplicateResult> {
    if !(2..=MAX_REPLICATES).contains(&replicates) {
        return Err(BusdynError::invalid(
            "replicates",
            replicates,
            format!(
                "2 to {MAX_REPLICATES} road realisations per grid point (a confidence interval \
                 needs two at least)"
            ),
        ));
    }
    let Some(recipe) = spec.road.recipe() else {
        return Err(BusdynError::invalid(
            "road for replicates",
            "a measured (file) road",
            "a synthetic road (the default road, or --class/--gd-n0): replicates regenerate the \
             road with new seeds, and a measured profile has only one realisation",
        ));
    };
    if let Some(a) = spec.axes.iter().find(|a| a.target == Target::Seed) {
        return Err(BusdynError::invalid(
            "sweep axis with replicates",
            &a.name,
            "no seed axis: the replicates choose the seeds (drop the seed axis, or drop \
             --replicates and average the seed axis yourself)",
        ));
    }
    let base = recipe.iso.seed;
    let seeds: Vec<u64> = (0..replicates).map(|r| replicate_seed(base, r)).collect();
    // The replicates are a last, fastest seed axis: a grid point's cases are adjacent.
    let mut expanded = spec.clone();
    expanded.axes.push(Axis::numeric(
        "seed",
        ValueMode::Absolute,
        seeds.iter().map(|&s| s as f64).collect(),
    )?);
    let points = super::case_range(
        points,
        super::grid_size(&spec.axes),
        "sweep grid points",
        "grid points",
    )?;
    let p0 = points.start;
    let plan = Plan::new(
        &expanded,
        threads,
        Some(p0 * replicates..points.end * replicates),
    )?;
    let points_n = points.len();
    let t = student_t_975(replicates - 1);
    let cancelled = || control.cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let results: Vec<Result<(CaseResult, ReplicatePoint)>> = plan.pool.install(|| {
        (0..points_n)
            .into_par_iter()
            .map(|p| {
                let mut cases = Vec::with_capacity(replicates);
                for r in 0..replicates {
                    if cancelled() {
                        return Err(BusdynError::Interrupted {
                            what: "sweep".into(),
                        });
                    }
                    cases.push(plan.run_case(&expanded, p * replicates + r)?);
                }
                if let Some(f) = control.progress {
                    f();
                }
                let metrics = METRICS
                    .iter()
                    .map(|m| {
                        let v: Vec<f64> = cases.iter().map(|c| (m.get)(&c.metrics)).collect();
                        MetricSummary::of(m.column, &v, t)
                    })
                    .collect();
                let mut first = cases.swap_remove(0);
                first.index = p0 + p;
                first.coords.pop();
                let point = ReplicatePoint {
                    index: p0 + p,
                    coords: first.coords.clone(),
                    metrics,
                };
                Ok((first, point))
            })
            .collect()
    });
    if cancelled() {
        let done = results.iter().filter(|r| r.is_ok()).count();
        return Err(BusdynError::Interrupted {
            what: format!("sweep after {done} of {points_n} grid points"),
        });
    }
    let (cases, points) = results
        .into_iter()
        .collect::<Result<Vec<_>>>()?
        .into_iter()
        .unzip();
    Ok(ReplicateResult {
        replicates,
        seeds,
        t_975: t,
        first: SweepResult {
            axes: spec.axes.clone(),
            cases,
            events: super::grid_has_nonlinear_cases(spec),
        },
        points,
    })
}

/// The two-sided 95 % quantile of Student's t distribution with `dof` ≥ 1 degrees of
/// freedom, t(0.975, ν): the root of `F(t) = 0.975` by bisection on the distribution function
/// written with the regularised incomplete beta function, `1 − F(t) = ½ I_{ν/(ν+t²)}(ν/2, ½)`
/// (Abramowitz and Stegun 26.7.1, 26.5.27), to about 1e-12.
pub fn student_t_975(dof: usize) -> f64 {
    let nu = dof.max(1) as f64;
    let upper_tail = |t: f64| 0.5 * inc_beta(0.5 * nu, 0.5, nu / (nu + t * t));
    // The quantile lies between the normal's 1.96 and the Cauchy's (ν = 1) 12.71.
    let (mut lo, mut hi) = (1.9, 13.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if upper_tail(mid) > 0.025 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, 9 terms; about 1e-15 relative).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1 − x) = π / sin(πx).
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The regularised incomplete beta function I_x(a, b) by its continued fraction (modified
/// Lentz), using the symmetry I_x(a, b) = 1 − I_{1−x}(b, a) where that converges faster.
fn inc_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front =
        (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    if x > (a + 1.0) / (a + b + 2.0) {
        return 1.0 - inc_beta(b, a, 1.0 - x);
    }
    const TINY: f64 = 1e-300;
    let mut c = 1.0;
    let mut d = 1.0 - (a + b) * x / (a + 1.0);
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut f = d;
    for m in 1..300 {
        let m = m as f64;
        let num = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
        for step in [
            num,
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
        ] {
            d = 1.0 + step * d;
            if d.abs() < TINY {
                d = TINY;
            }
            c = 1.0 + step / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            f *= c * d;
        }
        if (c * d - 1.0).abs() < 1e-16 {
            break;
        }
    }
    front * f / a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn student_quantiles_match_the_published_table() {
        // Two-sided 95 % values of t (e.g. NIST/SEMATECH e-Handbook, Table 1.3.6.7.2, 0.975).
        for (dof, t) in [
            (1, 12.706),
            (2, 4.303),
            (4, 2.776),
            (9, 2.262),
            (19, 2.093),
            (29, 2.045),
            (100, 1.984),
        ] {
            let got = student_t_975(dof);
            assert!((got - t).abs() < 5e-4, "dof {dof}: {got} vs {t}");
        }
        // Large ν: the normal quantile 1.959964.
        assert!((student_t_975(1_000_000) - 1.959_964).abs() < 1e-5);
    }

    #[test]
    fn the_cauchy_quantile_is_closed_form() {
        // ν = 1 is the Cauchy distribution: t(0.975) = tan(π (0.975 − ½)).
        let exact = (std::f64::consts::PI * 0.475).tan();
        assert!((student_t_975(1) - exact).abs() < 1e-9);
    }

    #[test]
    fn seeds_are_distinct_below_2_53_and_start_at_the_base() {
        let s: Vec<u64> = (0..1000).map(|r| replicate_seed(2, r)).collect();
        assert_eq!(s[0], 2);
        assert!(s.iter().all(|&x| x <= crate::defaults::MAX_SEED));
        let mut sorted = s.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), s.len());
    }

    #[test]
    fn summary_of_known_values() {
        // 1, 2, 3, 4: mean 2.5, sample std √(5/3); t(0.975, 3) = 3.182.
        let s = MetricSummary::of("x", &[1.0, 2.0, 3.0, 4.0], 3.182);
        assert_eq!(s.mean, 2.5);
        assert!((s.std - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!((s.half_width() - 3.182 * s.std / 2.0).abs() < 1e-12);
    }
}
