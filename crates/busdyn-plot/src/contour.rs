//! Iso-lines of a field on a rectilinear grid by marching squares, and the round levels they are
//! drawn at. (The `contour` crate traces closed rings on a regular grid, padding the outside as
//! "below" and treating NaN as below too, so its lines would run along the frame and around
//! failed cases; here open lines end at the frame and cells with a NaN corner are skipped.)

use std::collections::HashMap;

use crate::field::Grid;
use crate::ticks::nice_step;

/// A grid edge holding a contour crossing: horizontal from node (i, j) to (i+1, j), or vertical
/// from (i, j) to (i, j+1). Crossings are identified by edge so neighbouring cells share points
/// exactly, which is what lets segments be chained into polylines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Edge {
    H(usize, usize),
    V(usize, usize),
}

/// Target number of contour intervals across the value range.
const CONTOUR_INTERVALS: f64 = 10.0;

/// Round contour levels strictly inside (lo, hi): multiples `m · step` of a step of 1, 2, 2.5
/// or 5 × 10^k, as (m, level), with the step. None for a constant or empty range.
pub(crate) fn levels(lo: f64, hi: f64) -> (Vec<(i64, f64)>, f64) {
    // Also rejects NaN: NaN - x is not finite.
    if !(hi - lo).is_finite() || hi <= lo {
        return (Vec::new(), 1.0);
    }
    let step = nice_step((hi - lo) / CONTOUR_INTERVALS, true);
    let eps = step * 1e-9;
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let levels = (first..=last)
        .map(|m| (m, m as f64 * step))
        .filter(|&(_, v)| v > lo + eps && v < hi - eps)
        .collect();
    (levels, step)
}

impl Grid {
    /// Where the `level` iso-line crosses `edge`, by linear interpolation between its nodes.
    fn crossing(&self, edge: Edge, level: f64) -> (f64, f64) {
        let ((i0, j0), (i1, j1)) = match edge {
            Edge::H(i, j) => ((i, j), (i + 1, j)),
            Edge::V(i, j) => ((i, j), (i, j + 1)),
        };
        let (z0, z1) = (self.z[i0][j0], self.z[i1][j1]);
        let t = (level - z0) / (z1 - z0);
        let lerp = |a: f64, b: f64| a + t * (b - a);
        (lerp(self.x[i0], self.x[i1]), lerp(self.y[j0], self.y[j1]))
    }

    /// Marching squares: the segments of the `level` iso-line, cell by cell, as edge pairs.
    /// A node counts as above when z >= level; cells with a NaN corner are skipped.
    fn segments(&self, level: f64) -> Vec<(Edge, Edge)> {
        let mut out = Vec::new();
        for i in 0..self.x.len() - 1 {
            for j in 0..self.y.len() - 1 {
                self.cell_segments(i, j, level, &mut out);
            }
        }
        out
    }

    fn cell_segments(&self, i: usize, j: usize, level: f64, out: &mut Vec<(Edge, Edge)>) {
        // Corners counter-clockwise from bottom-left; edge k joins corner k to corner k+1.
        let zs = [
            self.z[i][j],
            self.z[i + 1][j],
            self.z[i + 1][j + 1],
            self.z[i][j + 1],
        ];
        if zs.iter().any(|v| v.is_nan()) {
            return;
        }
        let above = zs.map(|v| v >= level);
        let edges = [
            Edge::H(i, j),
            Edge::V(i + 1, j),
            Edge::H(i, j + 1),
            Edge::V(i, j),
        ];
        let cut: Vec<Edge> = (0..4)
            .filter(|&k| above[k] != above[(k + 1) % 4])
            .map(|k| edges[k])
            .collect();
        match cut.len() {
            2 => out.push((cut[0], cut[1])),
            4 => {
                // Saddle: the cell centre (mean of the corners) decides which pair of opposite
                // corners is connected; the other two are cut off, each by the segment joining
                // its two edges (corner k lies between edges k-1 and k).
                let centre_above = zs.iter().sum::<f64>() / 4.0 >= level;
                for k in (0..4).filter(|&k| above[k] != centre_above) {
                    out.push((edges[(k + 3) % 4], edges[k]));
                }
            }
            _ => {}
        }
    }

    /// The `level` iso-line as polylines in data coordinates (closed loops repeat their start).
    pub(crate) fn contour_lines(&self, level: f64) -> Vec<Vec<(f64, f64)>> {
        chain(&self.segments(level))
            .into_iter()
            .map(|edges| edges.into_iter().map(|e| self.crossing(e, level)).collect())
            .collect()
    }
}

/// Join segments sharing an edge into polylines. Every edge borders at most two cells, so each
/// crossing has at most two segments: the pieces form simple paths and loops.
fn chain(segments: &[(Edge, Edge)]) -> Vec<Vec<Edge>> {
    let mut at: HashMap<Edge, Vec<usize>> = HashMap::new();
    for (k, &(a, b)) in segments.iter().enumerate() {
        at.entry(a).or_default().push(k);
        at.entry(b).or_default().push(k);
    }
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();
    // Open paths first, from an end, so each comes out whole; what is left are loops.
    let ends = segments
        .iter()
        .flat_map(|&(a, b)| [a, b])
        .filter(|e| at[e].len() == 1);
    let starts: Vec<Edge> = ends.chain(segments.iter().map(|s| s.0)).collect();
    for start in starts {
        if at[&start].iter().any(|&k| !used[k]) {
            lines.push(walk(start, segments, &at, &mut used));
        }
    }
    lines
}

fn walk(
    start: Edge,
    segments: &[(Edge, Edge)],
    at: &HashMap<Edge, Vec<usize>>,
    used: &mut [bool],
) -> Vec<Edge> {
    let mut line = vec![start];
    let mut here = start;
    while let Some(&k) = at[&here].iter().find(|&&k| !used[k]) {
        used[k] = true;
        let (a, b) = segments[k];
        here = if a == here { b } else { a };
        line.push(here);
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::linspace;

    fn grid(n: usize, f: impl Fn(f64, f64) -> f64) -> Grid {
        let x = linspace(0.0, 1.0, n);
        let y = linspace(0.0, 1.0, n);
        let z = x
            .iter()
            .map(|&a| y.iter().map(|&b| f(a, b)).collect())
            .collect();
        Grid { x, y, z }
    }

    #[test]
    fn straight_iso_line_lies_on_x_plus_y() {
        // 11 nodes: the line passes through nodes; 8 nodes: it never does. The iso-line of the
        // plane x + y at 0.5 is the segment from (0.5, 0) to (0, 0.5) exactly.
        for n in [8, 11] {
            let g = grid(n, |x, y| x + y);
            let segs = g.segments(0.5);
            assert!(!segs.is_empty());
            for &(a, b) in &segs {
                for p in [g.crossing(a, 0.5), g.crossing(b, 0.5)] {
                    assert!((p.0 + p.1 - 0.5).abs() < 1e-12, "{p:?} is off x + y = 0.5");
                }
            }
            let lines = g.contour_lines(0.5);
            assert_eq!(lines.len(), 1, "one connected iso-line");
            let ends = [lines[0][0], *lines[0].last().unwrap()];
            assert!(
                ends.iter()
                    .any(|p| (p.0 - 0.5).abs() < 1e-12 && p.1.abs() < 1e-12)
            );
            assert!(
                ends.iter()
                    .any(|p| p.0.abs() < 1e-12 && (p.1 - 0.5).abs() < 1e-12)
            );
            assert_eq!(lines[0].len(), segs.len() + 1);
        }
    }

    #[test]
    fn circle_gives_one_closed_loop() {
        // The 0.3 iso-line of the distance from (0.5, 0.5) is the circle of radius 0.3.
        let g = grid(41, |x, y| (x - 0.5).hypot(y - 0.5));
        let lines = g.contour_lines(0.3);
        assert_eq!(lines.len(), 1);
        assert_eq!(lines[0].first(), lines[0].last());
        for p in &lines[0] {
            assert!(((p.0 - 0.5).hypot(p.1 - 0.5) - 0.3).abs() < 2e-3);
        }
    }

    #[test]
    fn saddle_and_nan_cells_do_not_panic() {
        let mut g = grid(21, |x, y| (x - 0.5) * (y - 0.5));
        g.z[3][4] = f64::NAN;
        for level in [-0.1, 0.0, 0.1] {
            for l in g.contour_lines(level) {
                assert!(l.len() >= 2);
                assert!(l.iter().all(|p| p.0.is_finite() && p.1.is_finite()));
            }
        }
    }

    #[test]
    fn levels_are_round_and_inside() {
        assert!(levels(0.3, 0.3).0.is_empty());
        assert!(levels(f64::NAN, 1.0).0.is_empty());
        let (l, step) = levels(0.25, 1.05);
        assert_eq!(step, 0.1);
        assert_eq!(l.len(), 8, "0.3 … 1.0");
        assert_eq!(l[0].0, 3);
        assert!((l[0].1 - 0.3).abs() < 1e-12);
    }
}
