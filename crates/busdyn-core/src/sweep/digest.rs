//! What a sweep run in chunks ([`super::Sweep::chunked`]) keeps for its printed tables and
//! figures, so that its memory stays bounded whatever the grid's size: the first rows of the
//! table, the paper's one-at-a-time lines through nominal, and the heat-map metrics of every
//! case (8 bytes each).

use super::paper_grid::{nominal_index, paper_axes_of};
use super::{
    Axis, AxisValues, CaseResult, SweepResult, SweptMetric, grid_index, heat_maps as mapped_metrics,
};

/// Rows a printed sweep table shows; the others are in the CSV.
pub const ROWS_SHOWN: usize = 200;

/// The part of a chunked sweep's rows that its tables and figures need.
#[derive(Debug, Clone)]
pub struct SweepDigest {
    axes: Vec<Axis>,
    events: bool,
    total: usize,
    /// Grid coordinates of the paper grid's nominal point, if the grid is the paper's study.
    nominal: Option<(usize, usize)>,
    kept: Vec<CaseResult>,
    /// The mapped metrics of every case, `[case][metric]` flattened, for a grid of two numeric
    /// axes when heat maps were asked for.
    mapped: Option<Vec<f64>>,
    /// Number of mapped metrics (a row of `mapped`).
    n_mapped: usize,
}

impl SweepDigest {
    /// An empty digest of a sweep over `axes`; `maps`: keep the heat-map metrics of every case.
    pub fn new(axes: &[Axis], maps: bool) -> Self {
        let nominal =
            paper_axes_of(axes).and_then(|(s, d)| Some((nominal_index(s)?, nominal_index(d)?)));
        let numeric_pair = matches!(
            axes,
            [a, b] if matches!((&a.values, &b.values), (AxisValues::Numbers(_), AxisValues::Numbers(_)))
        );
        Self {
            axes: axes.to_vec(),
            events: false,
            total: 0,
            nominal,
            kept: Vec::new(),
            mapped: (maps && numeric_pair).then(Vec::new),
            n_mapped: mapped_metrics().count(),
        }
    }

    /// Take the next chunk (grid order): keep what the tables and figures need, drop the rest.
    pub fn take(&mut self, chunk: SweepResult) {
        self.events |= chunk.events;
        self.total += chunk.cases.len();
        for case in chunk.cases {
            if let Some(m) = &mut self.mapped {
                m.extend(mapped_metrics().map(|metric| (metric.get)(&case.metrics)));
            }
            let on_line = self
                .nominal
                .is_some_and(|(i0, j0)| case.coords[0] == i0 || case.coords[1] == j0);
            if case.index < ROWS_SHOWN || on_line {
                self.kept.push(case);
            }
        }
    }

    /// Number of cases taken.
    pub fn total(&self) -> usize {
        self.total
    }

    /// The kept cases as a (sparse) sweep result: its first [`ROWS_SHOWN`] rows are the
    /// sweep's, and [`SweepResult::at`] finds every case on the paper's lines through nominal.
    pub fn kept(&self) -> SweepResult {
        SweepResult {
            axes: self.axes.clone(),
            cases: self.kept.clone(),
            events: self.events,
        }
    }

    /// The value of the mapped `metric` at grid coordinates `coords`, if the digest kept the
    /// heat-map metrics and holds that case.
    pub fn mapped_value(&self, metric: &SweptMetric, coords: &[usize]) -> Option<f64> {
        let mapped = self.mapped.as_ref()?;
        let k = mapped_metrics().position(|m| m.column == metric.column)?;
        let idx = grid_index(&self.axes, coords)?;
        mapped.get(idx * self.n_mapped + k).copied()
    }
}
