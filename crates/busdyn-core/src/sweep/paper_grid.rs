//! The paper's study as a grid: stiffness (c_fa, c_ra together) by damping (b_fa, b_ra
//! together) in per cent of nominal, and its one-at-a-time lines through nominal (the paper's
//! Tables 4, 6, 7), with the published values beside them when the grid is the paper's.

use super::{Axis, SweepResult, ValueMode};
use crate::paper;
use crate::run_metrics::RunMetrics;

/// A sweep whose axes are stiffness then damping in per cent (the paper's study, any
/// resolution).
#[derive(Debug, Clone, Copy)]
pub struct PaperGrid<'a> {
    /// The result.
    pub result: &'a SweepResult,
    /// Stiffness changes, % of nominal.
    pub stiffness: &'a [f64],
    /// Damping changes, % of nominal.
    pub damping: &'a [f64],
}

/// The stiffness and damping changes (% of nominal) of `axes` if they are the paper's study:
/// exactly stiffness then damping, both in per cent.
pub fn paper_axes_of(axes: &[Axis]) -> Option<(&[f64], &[f64])> {
    match axes {
        [s, d]
            if s.name == "stiffness"
                && d.name == "damping"
                && s.mode == ValueMode::Percent
                && d.mode == ValueMode::Percent =>
        {
            Some((s.numbers()?, d.numbers()?))
        }
        _ => None,
    }
}

/// Index of the nominal (0 %) value among per-cent changes, if there is one.
pub fn nominal_index(changes_pct: &[f64]) -> Option<usize> {
    changes_pct.iter().position(|x| x.abs() < 1e-9)
}

/// One axis of the paper's grid varied with the other at nominal (a one-at-a-time table).
#[derive(Debug, Clone)]
pub struct PaperSlice<'a> {
    /// `stiffness` or `damping`.
    pub name: &'static str,
    /// The changes along it, % of nominal.
    pub values: &'a [f64],
    /// The case at each change.
    pub cases: Vec<&'a RunMetrics>,
    /// Index of this slice in the paper's tables: 0 stiffness, 1 damping.
    pub paper_index: usize,
}

impl<'a> PaperGrid<'a> {
    /// The result as the paper's grid, if its axes are stiffness then damping in per cent.
    pub fn of(result: &'a SweepResult) -> Option<Self> {
        let (stiffness, damping) = paper_axes_of(&result.axes)?;
        Some(Self {
            result,
            stiffness,
            damping,
        })
    }

    /// The metrics at stiffness index `i` and damping index `j`.
    pub fn at(&self, i: usize, j: usize) -> &'a RunMetrics {
        &self
            .result
            .at(&[i, j])
            .expect("indices within the grid")
            .metrics
    }

    /// True when the grid is exactly the paper's −50, −25, 0, +25, +50 % on both axes, so the
    /// published values can stand beside busdyn's.
    pub fn is_paper(&self) -> bool {
        self.stiffness == paper::STEPS_PCT && self.damping == paper::STEPS_PCT
    }

    /// Indices of the nominal (0 %) values of both axes, if the grid has them.
    pub fn nominal(&self) -> Option<(usize, usize)> {
        Some((nominal_index(self.stiffness)?, nominal_index(self.damping)?))
    }

    /// The one-at-a-time lines through nominal: stiffness at nominal damping, then damping at
    /// nominal stiffness (`None` without a nominal point).
    pub fn slices(&self) -> Option<[PaperSlice<'a>; 2]> {
        let (i0, j0) = self.nominal()?;
        Some([
            PaperSlice {
                name: "stiffness",
                values: self.stiffness,
                cases: (0..self.stiffness.len()).map(|i| self.at(i, j0)).collect(),
                paper_index: 0,
            },
            PaperSlice {
                name: "damping",
                values: self.damping,
                cases: (0..self.damping.len()).map(|j| self.at(i0, j)).collect(),
                paper_index: 1,
            },
        ])
    }

    /// The surface of `get` over the grid: `z[i][j]` at stiffness i, damping j.
    pub fn surface(&self, get: fn(&RunMetrics) -> f64) -> Vec<Vec<f64>> {
        (0..self.stiffness.len())
            .map(|i| {
                (0..self.damping.len())
                    .map(|j| get(self.at(i, j)))
                    .collect()
            })
            .collect()
    }
}
