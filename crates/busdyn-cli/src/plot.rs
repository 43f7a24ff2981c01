//! Heat maps with labelled contour lines for response surfaces (a_w, DLC, CF over
//! stiffness × damping), written as SVG and PNG with `plotters`.
//!
//! Text is drawn with DejaVu Sans embedded in the binary (see `assets/DejaVuSans-LICENSE.txt`),
//! so plots render on a headless machine without system fonts.

use std::collections::HashMap;
use std::fmt::Display;
use std::path::Path;
use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, ScaleFont, point};
use busdyn_core::{BusdynError, Result};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendColor, BackendCoord, BackendTextStyle, DrawingErrorKind};

/// A scalar field on a regular grid: z[i][j] at x[i] (columns), y[j] (rows).
pub struct Surface<'a> {
    /// Column coordinates, strictly monotonic (a decreasing axis is drawn ascending).
    pub x: &'a [f64],
    /// Row coordinates, strictly monotonic.
    pub y: &'a [f64],
    /// Values: `z[i][j]` at (`x[i]`, `y[j]`); NaN marks a missing value.
    pub z: &'a [Vec<f64>],
    /// Horizontal axis label, e.g. `stiffness c_fa, c_ra [% of nominal]`.
    pub x_label: &'a str,
    /// Vertical axis label.
    pub y_label: &'a str,
    /// Colour bar label with unit, e.g. `a_w [m/s²]`.
    pub z_label: &'a str,
    /// Title above the plot.
    pub title: &'a str,
}

/// Draw `s` as an SVG and a PNG (same drawing) at `svg_path` / `png_path`: colour map with a
/// colour bar, iso-lines (contours, marching squares on the grid, with a handful of levels
/// labelled), axes with ticks and the labels, the title.
///
/// Grids with fewer than 100 points along an axis are bilinearly interpolated onto 200 points
/// there, so a 5×5 study shows a smooth field; contours follow the interpolated field and a dot
/// marks each computed point (hollow where it is NaN). NaN cells are left blank; a constant field
/// gives a plot without contours. Errors: [`BusdynError::InvalidValue`] for a malformed surface,
/// [`BusdynError::Io`] naming the file that could not be written.
pub fn heatmap(s: &Surface, svg_path: &Path, png_path: &Path) -> Result<()> {
    validate(s)?;
    register_embedded_font()?;
    let (x, y, z) = ascending(s);
    let s = Surface {
        x: &x,
        y: &y,
        z: &z,
        ..*s
    };
    let fig = Figure::new(&s);
    check_png_name(png_path)?;
    probe_writable(svg_path)?;
    probe_writable(png_path)?;

    let svg = SVGBackend::new(svg_path, SIZE).into_drawing_area();
    fig.draw(&svg)
        .and_then(|()| svg.present())
        .map_err(|e| write_error(svg_path, e))?;
    drop(svg);

    let png = PngBackend(BitMapBackend::new(png_path, SIZE)).into_drawing_area();
    fig.draw(&png)
        .and_then(|()| png.present())
        .map_err(|e| write_error(png_path, e))
}

/// Canvas size in pixels (SVG user units).
const SIZE: (u32, u32) = (900, 700);
/// Family name the embedded font is registered under; also what the SVG asks its viewer for.
const FONT: &str = "sans-serif";
const FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// Axes with fewer points than this are interpolated onto [`FINE`] points.
const SMALL_AXIS: usize = 100;
const FINE: usize = 200;
/// Larger axes are resampled down to this: more cells than pixels only bloats the SVG.
const MAX_CELLS: usize = 250;
/// Grid points are marked with dots only up to this many per axis (beyond, they hide the field).
const MAX_DOTS_PER_AXIS: usize = 30;
/// Target number of contour intervals across the value range.
const CONTOUR_INTERVALS: f64 = 10.0;
/// Shortest contour (in pixels) that gets a label.
const MIN_LABELLED_PX: f64 = 80.0;

fn register_embedded_font() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(BusdynError::invalid(
            "embedded plot font",
            "assets/DejaVuSans.ttf",
            "a TrueType font ab_glyph can parse",
        ))
    }
}

/// The bitmap backend picks the format from the extension; this function promises a PNG.
fn check_png_name(path: &Path) -> Result<()> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    if ext.eq_ignore_ascii_case("png") {
        Ok(())
    } else {
        Err(BusdynError::invalid(
            "PNG path",
            path.display(),
            "a file name ending in .png",
        ))
    }
}

/// Creating the files first reports a bad path with the OS's own message (plotters wraps it in
/// backend jargon) and before anything is drawn.
fn probe_writable(path: &Path) -> Result<()> {
    std::fs::File::create(path)
        .map(drop)
        .map_err(|e| write_error(path, e))
}

fn write_error(path: &Path, e: impl Display) -> BusdynError {
    BusdynError::Io {
        action: "write".into(),
        file: path.display().to_string(),
        message: e.to_string(),
    }
}

// ---------------------------------------------------------------------------------------------
// Validation and the field to draw

fn validate(s: &Surface) -> Result<()> {
    let (nx, ny) = (s.x.len(), s.y.len());
    if nx < 2 || ny < 2 {
        return Err(BusdynError::invalid(
            "surface grid",
            format!("{nx}×{ny}"),
            "at least 2×2 points (x.len() × y.len())",
        ));
    }
    if s.z.len() != nx {
        return Err(BusdynError::invalid(
            "surface z",
            format!("{} columns", s.z.len()),
            format!("one column per x value ({nx})"),
        ));
    }
    if let Some((i, col)) = s.z.iter().enumerate().find(|(_, c)| c.len() != ny) {
        return Err(BusdynError::invalid(
            format!("surface z[{i}]"),
            format!("{} values", col.len()),
            format!("one value per y value ({ny})"),
        ));
    }
    check_axis("surface x", s.x)?;
    check_axis("surface y", s.y)
}

fn check_axis(name: &str, v: &[f64]) -> Result<()> {
    let finite = v.iter().all(|a| a.is_finite());
    let up = v.windows(2).all(|w| w[1] > w[0]);
    let down = v.windows(2).all(|w| w[1] < w[0]);
    if finite && (up || down) {
        Ok(())
    } else {
        Err(BusdynError::invalid(
            name,
            format!("{v:?}"),
            "finite, strictly increasing (or strictly decreasing) coordinates",
        ))
    }
}

/// The surface's data with both axes ascending (a sweep may list its values high to low), so
/// the rest of the module can assume increasing coordinates.
fn ascending(s: &Surface) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    let (mut x, mut y, mut z) = (s.x.to_vec(), s.y.to_vec(), s.z.to_vec());
    if x[0] > x[1] {
        x.reverse();
        z.reverse();
    }
    if y[0] > y[1] {
        y.reverse();
        z.iter_mut().for_each(|col| col.reverse());
    }
    (x, y, z)
}

/// Node values on a rectilinear grid, `z[i][j]` at (`x[i]`, `y[j]`).
#[derive(Debug, Clone, PartialEq)]
struct Grid {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<Vec<f64>>,
}

impl Grid {
    /// The grid that is drawn: small axes refined, huge axes coarsened, the rest as computed.
    fn for_display(s: &Surface) -> Self {
        let target = |v: &[f64]| match v.len() {
            n if n < SMALL_AXIS => linspace(v[0], v[n - 1], FINE),
            n if n > MAX_CELLS => linspace(v[0], v[n - 1], MAX_CELLS),
            _ => v.to_vec(),
        };
        let (x, y) = (target(s.x), target(s.y));
        if x == s.x && y == s.y {
            return Self {
                x,
                y,
                z: s.z.to_vec(),
            };
        }
        let z = x
            .iter()
            .map(|&xv| y.iter().map(|&yv| bilinear(s, xv, yv)).collect())
            .collect();
        Self { x, y, z }
    }

    /// (min, max) of the finite values, or `None` when there are none. A spread at rounding
    /// level (interpolating a constant field) is reported as constant, so it gets no contours.
    fn finite_range(&self) -> Option<(f64, f64)> {
        let finite = self.z.iter().flatten().copied().filter(|v| v.is_finite());
        let (lo, hi) = finite.fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((v.min(lo), v.max(hi))),
        })?;
        let rounding = 1e-12 * lo.abs().max(hi.abs());
        Some(if hi - lo <= rounding {
            (lo, lo)
        } else {
            (lo, hi)
        })
    }
}

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
        .collect()
}

/// Index `k` of the interval [v[k], v[k+1]] holding `t`, and the fraction of the way along it.
fn locate(v: &[f64], t: f64) -> (usize, f64) {
    let k = v
        .partition_point(|&a| a <= t)
        .saturating_sub(1)
        .min(v.len() - 2);
    let f = ((t - v[k]) / (v[k + 1] - v[k])).clamp(0.0, 1.0);
    (k, f)
}

/// Bilinear interpolation of the surface at (xv, yv); NaN when a corner that carries weight is
/// NaN, so cells touching a failed point are blank but points on a grid line stay exact.
fn bilinear(s: &Surface, xv: f64, yv: f64) -> f64 {
    let ((i, fx), (j, fy)) = (locate(s.x, xv), locate(s.y, yv));
    let z = |di: usize, dj: usize| s.z[i + di][j + dj];
    let bottom = lerp(z(0, 0), z(1, 0), fx);
    let top = lerp(z(0, 1), z(1, 1), fx);
    lerp(bottom, top, fy)
}

/// Linear interpolation that ignores the end with zero weight (NaN · 0 would be NaN).
fn lerp(a: f64, b: f64, t: f64) -> f64 {
    match t {
        0.0 => a,
        1.0 => b,
        _ => a + t * (b - a),
    }
}

// ---------------------------------------------------------------------------------------------
// Marching squares

/// A grid edge holding a contour crossing: horizontal from node (i, j) to (i+1, j), or vertical
/// from (i, j) to (i, j+1). Crossings are identified by edge so neighbouring cells share points
/// exactly, which is what lets segments be chained into polylines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Edge {
    H(usize, usize),
    V(usize, usize),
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
    fn contour_lines(&self, level: f64) -> Vec<Vec<(f64, f64)>> {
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

// ---------------------------------------------------------------------------------------------
// Levels, colours and number formatting

/// "Nice" contour levels strictly inside (lo, hi): multiples `m · step` of a step of 1, 2, 2.5
/// or 5 × 10^k, returned as (m, level) with the step.
fn contour_levels(lo: f64, hi: f64) -> (Vec<(i64, f64)>, f64) {
    // Also rejects NaN: NaN - x is not finite.
    if !(hi - lo).is_finite() || hi <= lo {
        return (Vec::new(), 1.0);
    }
    let step = nice_step((hi - lo) / CONTOUR_INTERVALS);
    let eps = step * 1e-9;
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let levels = (first..=last)
        .map(|m| (m, m as f64 * step))
        .filter(|&(_, v)| v > lo + eps && v < hi - eps)
        .collect();
    (levels, step)
}

fn nice_step(raw: f64) -> f64 {
    let mag = 10f64.powf(raw.log10().floor());
    let m = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .find(|&m| m * mag >= raw * (1.0 - 1e-12))
        .unwrap_or(10.0);
    m * mag
}

/// Decimal places that show multiples of `step` exactly (0.25 → 2, 5 → 0).
fn decimals_for(step: f64) -> usize {
    (0..=8)
        .find(|&d| {
            let scaled = step * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
        })
        .unwrap_or(8)
}

/// Tick label on an axis spanning `span`: plain with at most 6 decimals ("0.35", "25"),
/// scientific outside 1e-3..1e6 ("1.5e-7") so tiny or huge values do not all print as "0" or a
/// long row of digits; rounding noise around zero (5.6e-17 for 0) prints as "0".
fn fmt_tick(v: f64, span: f64) -> String {
    let trim = |s: &str| s.trim_end_matches('0').trim_end_matches('.').to_string();
    if v.abs() <= 1e-9 * span.abs() || v == 0.0 {
        "0".into()
    } else if (1e-3..1e6).contains(&v.abs()) {
        trim(&format!("{v:.6}"))
    } else {
        let s = format!("{v:.3e}");
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{exp}", trim(mantissa))
    }
}

/// The colour bar's value range: the data range, widened around a constant field.
fn colour_range(range: Option<(f64, f64)>) -> (f64, f64) {
    match range {
        None => (0.0, 1.0),
        Some((lo, hi)) if hi > lo => (lo, hi),
        Some((v, _)) => {
            let half = if v == 0.0 { 1.0 } else { 0.1 * v.abs() };
            (v - half, v + half)
        }
    }
}

/// Viridis at nine evenly spaced stops (perceptually uniform, readable in greyscale).
/// plotters' own `colormaps` feature does not build without `full_palette` in 0.3.7.
const VIRIDIS: [(u8, u8, u8); 9] = [
    (0x44, 0x01, 0x54),
    (0x47, 0x2d, 0x7b),
    (0x3b, 0x52, 0x8b),
    (0x2c, 0x72, 0x8e),
    (0x21, 0x90, 0x8c),
    (0x27, 0xad, 0x81),
    (0x5d, 0xc8, 0x63),
    (0xaa, 0xdc, 0x32),
    (0xfd, 0xe7, 0x25),
];

/// Distinct colours in the map and the bar: fewer than the eye can tell apart, and it lets
/// neighbouring cells merge into one rectangle (a 200×200 raster would be a 2 MB SVG otherwise).
const COLOUR_STEPS: usize = 128;

fn colour(v: f64, (lo, hi): (f64, f64)) -> RGBColor {
    // The nudge keeps rounding noise from splitting a value sitting on a step boundary.
    let q = ((v - lo) / (hi - lo) * COLOUR_STEPS as f64 + 1e-9).floor();
    let q = (q.clamp(0.0, (COLOUR_STEPS - 1) as f64) + 0.5) / COLOUR_STEPS as f64;
    let h = q * (VIRIDIS.len() - 1) as f64;
    let k = (h.floor() as usize).min(VIRIDIS.len() - 2);
    let t = h - k as f64;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    let mix = |p: u8, q: u8| (p as f64 + t * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

// ---------------------------------------------------------------------------------------------
// Drawing

/// One iso-line level: its value, whether it gets a label, and its polylines.
struct Contour {
    level: f64,
    labelled: bool,
    lines: Vec<Vec<(f64, f64)>>,
}

/// Everything computed once and drawn identically on both backends.
struct Figure<'a> {
    s: &'a Surface<'a>,
    grid: Grid,
    range: (f64, f64),
    contours: Vec<Contour>,
    decimals: usize,
}

/// The map's plotting area, in data coordinates.
type PlotArea<DB> = DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
type DrawResult<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

impl<'a> Figure<'a> {
    fn new(s: &'a Surface<'a>) -> Self {
        let grid = Grid::for_display(s);
        let data_range = grid.finite_range();
        let (levels, step) = match data_range {
            Some((lo, hi)) => contour_levels(lo, hi),
            None => (Vec::new(), 1.0),
        };
        // Label every level when there are few, else the even multiples of the step, so the
        // labels step by a round 2·step and need no more decimals than that.
        let stride = if levels.len() > 5 { 2 } else { 1 };
        let contours = levels
            .iter()
            .map(|&(m, level)| Contour {
                level,
                labelled: m % stride == 0,
                lines: grid.contour_lines(level),
            })
            .collect();
        Self {
            s,
            grid,
            range: colour_range(data_range),
            contours,
            decimals: decimals_for(stride as f64 * step),
        }
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let body = root.titled(self.s.title, (FONT, 24))?;
        let (main, bar) = body.split_horizontally(SIZE.0 as i32 - 140);
        self.draw_main(&main)?;
        self.draw_colour_bar(&bar)
    }

    fn draw_main<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (x, y) = (self.s.x, self.s.y);
        let mut chart = ChartBuilder::on(area)
            .margin_top(MARGIN_TOP)
            .margin_left(10)
            .margin_right(10)
            .margin_bottom(10)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(80)
            .build_cartesian_2d(x[0]..x[x.len() - 1], y[0]..y[y.len() - 1])?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(self.s.x_label)
            .y_desc(self.s.y_label)
            .x_labels(9)
            .y_labels(9)
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 18))
            .x_label_formatter(&|v| fmt_tick(*v, x[x.len() - 1] - x[0]))
            .y_label_formatter(&|v| fmt_tick(*v, y[y.len() - 1] - y[0]))
            .set_all_tick_mark_size(6)
            .draw()?;

        chart.draw_series(self.cells())?;
        let plot = chart.plotting_area();
        self.draw_contours(plot)?;
        self.draw_points(plot)?;
        let frame = [(x[0], y[0]), (x[x.len() - 1], y[y.len() - 1])];
        plot.draw(&Rectangle::new(frame, BLACK.stroke_width(1)))
    }

    /// One rectangle per node, spanning halfway to its neighbours; runs of equal colour along a
    /// column are merged (keeps the SVG small), NaN nodes are left out.
    fn cells(&self) -> Vec<Rectangle<(f64, f64)>> {
        let g = &self.grid;
        let (xb, yb) = (cell_bounds(&g.x), cell_bounds(&g.y));
        let mut rects = Vec::new();
        for (i, col) in g.z.iter().enumerate() {
            let mut run: Option<(usize, RGBColor)> = None;
            for j in 0..=col.len() {
                let c = col
                    .get(j)
                    .filter(|v| v.is_finite())
                    .map(|&v| colour(v, self.range));
                if let Some((j0, rc)) = run
                    && c != Some(rc)
                {
                    rects.push(Rectangle::new(
                        [(xb[i], yb[j0]), (xb[i + 1], yb[j])],
                        rc.filled(),
                    ));
                    run = None;
                }
                if run.is_none() {
                    run = c.map(|c| (j, c));
                }
            }
        }
        rects
    }

    fn draw_contours<DB: DrawingBackend>(&self, plot: &PlotArea<DB>) -> DrawResult<DB> {
        let line = BLACK.mix(0.75).stroke_width(1);
        for c in &self.contours {
            for l in &c.lines {
                plot.draw(&PathElement::new(l.clone(), line))?;
            }
        }
        // Labels after all lines so no line crosses a label box.
        self.draw_labels(plot)
    }

    /// One label per labelled level, on its longest line, at the first of a few places along it
    /// where the box stays inside the plot and clear of grid dots and earlier labels.
    fn draw_labels<DB: DrawingBackend>(&self, plot: &PlotArea<DB>) -> DrawResult<DB> {
        const PLACES: [f64; 7] = [0.5, 0.35, 0.65, 0.2, 0.8, 0.1, 0.9];
        let style = TextStyle::from((FONT, 15).into_font())
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        let (px_x, px_y) = plot.get_pixel_range();
        let inside = |b: &PxBox| {
            b[0] >= px_x.start && b[2] <= px_x.end && b[1] >= px_y.start && b[3] <= px_y.end
        };
        let mut taken: Vec<PxBox> = self
            .dot_positions()
            .map(|p| px_box(plot.map_coordinate(&p), 8, 8))
            .collect();
        for Contour { level, lines, .. } in self.contours.iter().filter(|c| c.labelled) {
            let Some(line) = lines
                .iter()
                .map(|l| to_px(plot, l))
                .max_by(|a, b| px_length(a).total_cmp(&px_length(b)))
                .filter(|l| px_length(l) >= MIN_LABELLED_PX)
            else {
                continue;
            };
            let text = if self.decimals <= 6 && level.abs() < 1e6 {
                format!("{level:.*}", self.decimals)
            } else {
                fmt_tick(*level, self.range.1 - self.range.0)
            };
            let (w, h) = plot.estimate_text_size(&text, &style)?;
            let (hw, hh) = (w as i32 / 2 + 3, h as i32 / 2 + 2);
            let spot = PLACES.iter().map(|&f| point_at(&line, f)).find(|&c| {
                let b = px_box(c, hw, hh);
                inside(&b) && !taken.iter().any(|t| overlap(t, &b))
            });
            let Some(centre) = spot else { continue };
            taken.push(px_box(centre, hw, hh));
            // Placed in pixels, so drawn on the plot's pixel-space twin (relative to its corner).
            let (bx, by) = plot.get_base_pixel();
            let label = EmptyElement::at((centre.0 - bx, centre.1 - by))
                + Rectangle::new([(-hw, -hh), (hw, hh)], WHITE.mix(0.85).filled())
                + Text::new(text, (0, 0), style.clone());
            plot.strip_coord_spec().draw(&label)?;
        }
        Ok(())
    }

    /// Where the grid-point dots go (none for large grids, where they would hide the field).
    fn dot_positions(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        let s = self.s;
        let show = s.x.len() <= MAX_DOTS_PER_AXIS && s.y.len() <= MAX_DOTS_PER_AXIS;
        let xs = if show { s.x } else { &[] };
        xs.iter()
            .flat_map(move |&xv| s.y.iter().map(move |&yv| (xv, yv)))
    }

    /// A dot at each computed grid point (hollow where it is NaN), for small grids only.
    fn draw_points<DB: DrawingBackend>(&self, plot: &PlotArea<DB>) -> DrawResult<DB> {
        let ny = self.s.y.len();
        for (k, p) in self.dot_positions().enumerate() {
            if self.s.z[k / ny][k % ny].is_finite() {
                plot.draw(&Circle::new(p, 4, WHITE.filled()))?;
                plot.draw(&Circle::new(p, 3, BLACK.filled()))?;
            } else {
                plot.draw(&Circle::new(p, 4, BLACK.stroke_width(1)))?;
            }
        }
        Ok(())
    }

    fn draw_colour_bar<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (lo, hi) = self.range;
        let mut chart = ChartBuilder::on(area)
            .margin_top(MARGIN_TOP)
            .margin_bottom(10)
            .margin_left(12)
            .margin_right(10)
            .x_label_area_size(X_LABEL_AREA)
            .right_y_label_area_size(80)
            .build_cartesian_2d(0f64..1f64, lo..hi)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(self.s.z_label)
            .y_labels(9)
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 18))
            .y_label_formatter(&|v| fmt_tick(*v, hi - lo))
            .set_all_tick_mark_size(6)
            .draw()?;
        let dz = (hi - lo) / COLOUR_STEPS as f64;
        chart.draw_series((0..COLOUR_STEPS).map(|k| {
            let z0 = lo + k as f64 * dz;
            let c = colour(z0 + dz / 2.0, self.range);
            Rectangle::new([(0.0, z0), (1.0, z0 + dz)], c.filled())
        }))?;
        // Mark the contour levels on the bar, as the key to the lines in the map.
        chart.draw_series(self.contours.iter().map(|Contour { level, .. }| {
            PathElement::new(vec![(0.0, *level), (1.0, *level)], BLACK.stroke_width(1))
        }))?;
        let plot = chart.plotting_area();
        plot.draw(&Rectangle::new(
            [(0.0, lo), (1.0, hi)],
            BLACK.stroke_width(1),
        ))
    }
}

/// Shared by the map and the colour bar so their plotting areas line up vertically.
const MARGIN_TOP: u32 = 10;
const X_LABEL_AREA: u32 = 58;

/// Cell edges around each node: midpoints between nodes, clipped to the grid's extent.
fn cell_bounds(v: &[f64]) -> Vec<f64> {
    let n = v.len();
    let mut b = Vec::with_capacity(n + 1);
    b.push(v[0]);
    b.extend(v.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    b.push(v[n - 1]);
    b
}

/// A label's box in backend pixels: [left, top, right, bottom].
type PxBox = [i32; 4];

fn px_box((x, y): (i32, i32), hw: i32, hh: i32) -> PxBox {
    [x - hw, y - hh, x + hw, y + hh]
}

fn overlap(a: &PxBox, b: &PxBox) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// A polyline in backend pixels: labels are placed by on-screen length, whatever the axes' units.
fn to_px<DB: DrawingBackend>(plot: &PlotArea<DB>, line: &[(f64, f64)]) -> Vec<(f64, f64)> {
    line.iter()
        .map(|p| {
            let (u, v) = plot.map_coordinate(p);
            (u as f64, v as f64)
        })
        .collect()
}

fn px_length(line: &[(f64, f64)]) -> f64 {
    line.windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum()
}

/// The pixel at fraction `f` of the way along `line`.
fn point_at(line: &[(f64, f64)], f: f64) -> (i32, i32) {
    let mut left = f * px_length(line);
    for w in line.windows(2) {
        let l = (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
        if l >= left && l > 0.0 {
            let t = left / l;
            let (x, y) = (
                w[0].0 + t * (w[1].0 - w[0].0),
                w[0].1 + t * (w[1].1 - w[0].1),
            );
            return (x.round() as i32, y.round() as i32);
        }
        left -= l;
    }
    (line[0].0 as i32, line[0].1 as i32)
}

// ---------------------------------------------------------------------------------------------
// PNG text

/// [`BitMapBackend`] with its own text rasteriser. plotters 0.3.7's ab_glyph path drops each
/// glyph's left side bearing (so "0.45" comes out as "0. 45") and puts the baseline at half the
/// font size; here glyphs sit at their pen positions with kerning, as an SVG viewer draws them.
/// Everything else is passed through to the bitmap backend.
struct PngBackend<'a>(BitMapBackend<'a>);

type PngResult<'a> =
    std::result::Result<(), DrawingErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>>;

impl<'a> DrawingBackend for PngBackend<'a> {
    type ErrorType = <BitMapBackend<'a> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }
    fn ensure_prepared(&mut self) -> PngResult<'a> {
        self.0.ensure_prepared()
    }
    fn present(&mut self) -> PngResult<'a> {
        self.0.present()
    }
    fn draw_pixel(&mut self, p: BackendCoord, c: BackendColor) -> PngResult<'a> {
        self.0.draw_pixel(p, c)
    }
    fn draw_line<S: plotters_backend::BackendStyle>(
        &mut self,
        a: BackendCoord,
        b: BackendCoord,
        s: &S,
    ) -> PngResult<'a> {
        self.0.draw_line(a, b, s)
    }
    fn draw_rect<S: plotters_backend::BackendStyle>(
        &mut self,
        a: BackendCoord,
        b: BackendCoord,
        s: &S,
        fill: bool,
    ) -> PngResult<'a> {
        self.0.draw_rect(a, b, s, fill)
    }
    fn draw_path<S: plotters_backend::BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        s: &S,
    ) -> PngResult<'a> {
        self.0.draw_path(path, s)
    }
    fn draw_circle<S: plotters_backend::BackendStyle>(
        &mut self,
        c: BackendCoord,
        r: u32,
        s: &S,
        fill: bool,
    ) -> PngResult<'a> {
        self.0.draw_circle(c, r, s, fill)
    }
    fn fill_polygon<S: plotters_backend::BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        s: &S,
    ) -> PngResult<'a> {
        self.0.fill_polygon(vert, s)
    }
    fn blit_bitmap(&mut self, pos: BackendCoord, size: (u32, u32), src: &[u8]) -> PngResult<'a> {
        self.0.blit_bitmap(pos, size, src)
    }

    /// Anchoring and rotation as plotters' default, over plotters' own layout box (so text
    /// fits where plotters reserved room for it); only the glyph placement differs.
    fn draw_text<T: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &T,
        pos: BackendCoord,
    ) -> PngResult<'a> {
        let colour = style.color();
        if colour.alpha == 0.0 {
            return Ok(());
        }
        let ((x0, y0), (x1, y1)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (w, h) = (x1 - x0, y1 - y0);
        let anchor = style.anchor();
        let dx = match anchor.h_pos {
            HPos::Left => 0,
            HPos::Center => -w / 2,
            HPos::Right => -w,
        };
        let dy = match anchor.v_pos {
            VPos::Top => 0,
            VPos::Center => -h / 2,
            VPos::Bottom => -h,
        };
        let turn = style.transform();
        for (x, y, coverage) in rasterise(text, style.size() as f32, h as f32) {
            let (x, y) = turn.transform(x + dx, y + dy);
            let c = BackendColor {
                alpha: colour.alpha * f64::from(coverage.min(1.0)),
                rgb: colour.rgb,
            };
            self.0.draw_pixel((pos.0 + x, pos.1 + y), c)?;
        }
        Ok(())
    }
}

fn embedded_font() -> Option<&'static FontRef<'static>> {
    static FONT_REF: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT_REF
        .get_or_init(|| FontRef::try_from_slice(FONT_BYTES).ok())
        .as_ref()
}

/// ab_glyph's scale for plotters' font `size`: plotters' SVG writes font-size = size / 1.24 (the
/// em), so the PNG glyphs get that em too, and both files show text at the same size.
fn text_scale(font: &FontRef, size: f32) -> f32 {
    let em = size / 1.24;
    em * font.height_unscaled() / font.units_per_em().unwrap_or(2048.0)
}

/// Glyph coverage of `text` at `size` px as (x, y, coverage), relative to the top-left of a box
/// `box_h` high, with the capital height centred in the box (so centred labels look centred).
fn rasterise(text: &str, size: f32, box_h: f32) -> Vec<(i32, i32, f32)> {
    let Some(font) = embedded_font() else {
        return Vec::new();
    };
    let sf = font.as_scaled(text_scale(font, size));
    let cap = font
        .outline_glyph(sf.scaled_glyph('H'))
        .map_or(0.7 * sf.ascent(), |g| -g.px_bounds().min.y);
    let baseline = (box_h + cap) / 2.0;
    let mut out = Vec::new();
    let (mut pen, mut prev) = (0.0, None);
    for c in text.chars() {
        let id = sf.glyph_id(c);
        if let Some(p) = prev {
            pen += sf.kern(p, id);
        }
        let glyph = id.with_scale_and_position(sf.scale(), point(pen, baseline));
        if let Some(g) = font.outline_glyph(glyph) {
            let b = g.px_bounds();
            g.draw(|x, y, v| out.push((b.min.x as i32 + x as i32, b.min.y as i32 + y as i32, v)));
        }
        pen += sf.h_advance(id);
        prev = Some(id);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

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
        // 11 nodes: the line passes through nodes; 8 nodes: it never does.
        for n in [8, 11] {
            straight_iso_line(n);
        }
    }

    fn straight_iso_line(n: usize) {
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
        let (first, last) = (lines[0][0], *lines[0].last().unwrap());
        let ends = [first, last];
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

    #[test]
    fn circle_gives_one_closed_loop() {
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
    fn constant_field_has_no_levels() {
        assert!(contour_levels(0.3, 0.3).0.is_empty());
        assert_eq!(colour_range(Some((0.3, 0.3))).0, 0.3 - 0.03);
        let (levels, step) = contour_levels(0.25, 1.05);
        assert_eq!(step, 0.1);
        assert_eq!(levels.len(), 8);
        assert_eq!(levels[0], (3, 0.30000000000000004));
        assert_eq!(decimals_for(step), 1);
        assert_eq!(decimals_for(0.025), 3);
        assert_eq!(fmt_tick(-0.0, 1.0), "0");
        assert_eq!(fmt_tick(5.6e-17, 1.0), "0");
        assert_eq!(fmt_tick(25.0, 100.0), "25");
        assert_eq!(fmt_tick(0.35, 1.0), "0.35");
        assert_eq!(fmt_tick(1.5e-7, 1e-6), "1.5e-7");
        assert_eq!(fmt_tick(-2.0e7, 1e8), "-2e7");
    }

    #[test]
    fn bilinear_refinement_keeps_nodes_and_blanks_nan() {
        let x = [0.0, 1.0, 2.0];
        let y = [0.0, 10.0];
        let z = vec![vec![0.0, 1.0], vec![2.0, 3.0], vec![4.0, f64::NAN]];
        let s = surface(&x, &y, &z);
        assert_eq!(bilinear(&s, 0.5, 5.0), 1.5);
        assert_eq!(bilinear(&s, 1.0, 10.0), 3.0);
        assert!(
            bilinear(&s, 1.5, 5.0).is_nan(),
            "a cell with a NaN corner is blank"
        );
        let g = Grid::for_display(&s);
        assert_eq!((g.x.len(), g.y.len()), (FINE, FINE));
        assert_eq!((g.z[0][0], g.z[0][FINE - 1]), (0.0, 1.0));
        assert_eq!(
            g.z[FINE - 1][0],
            4.0,
            "exact on the edge next to the NaN point"
        );
        assert!(g.z[FINE - 1][FINE - 1].is_nan() && g.z[FINE - 2][FINE / 2].is_nan());
        assert_eq!(g.finite_range(), Some((0.0, 4.0)));
    }

    fn surface<'a>(x: &'a [f64], y: &'a [f64], z: &'a [Vec<f64>]) -> Surface<'a> {
        Surface {
            x,
            y,
            z,
            x_label: "x",
            y_label: "y",
            z_label: "z",
            title: "t",
        }
    }

    fn shape_error(x: &[f64], y: &[f64], z: &[Vec<f64>]) -> String {
        let dir = std::env::temp_dir();
        let err = heatmap(
            &surface(x, y, z),
            &dir.join("never.svg"),
            &dir.join("never.png"),
        )
        .expect_err("malformed surface must be rejected");
        assert!(matches!(err, BusdynError::InvalidValue { .. }), "{err:?}");
        err.to_string()
    }

    #[test]
    fn decreasing_axes_are_flipped_with_their_values() {
        let (x, y) = ([2.0, 1.0, 0.0], [10.0, 0.0]);
        let z = vec![vec![21.0, 20.0], vec![11.0, 10.0], vec![1.0, 0.0]];
        let (xa, ya, za) = ascending(&surface(&x, &y, &z));
        assert_eq!((xa, ya), (vec![0.0, 1.0, 2.0], vec![0.0, 10.0]));
        assert_eq!(za, vec![vec![0.0, 1.0], vec![10.0, 11.0], vec![20.0, 21.0]]);
    }

    #[test]
    fn shape_errors_are_reported() {
        let z2 = vec![vec![0.0; 2]; 2];
        let msg = shape_error(&[0.0, 1.0, 2.0], &[0.0, 1.0], &z2);
        assert!(msg.contains("2 columns") && msg.contains("(3)"), "{msg}");
        let ragged = vec![vec![0.0; 2], vec![0.0; 3]];
        let msg = shape_error(&[0.0, 1.0], &[0.0, 1.0], &ragged);
        assert!(msg.contains("z[1]") && msg.contains("3 values"), "{msg}");
        let msg = shape_error(&[0.0], &[0.0, 1.0], &[vec![0.0; 2]]);
        assert!(msg.contains("at least 2×2"), "{msg}");
        let msg = shape_error(&[0.0, 2.0, 1.0], &[0.0, 1.0], &vec![vec![0.0; 2]; 3]);
        assert!(msg.contains("strictly increasing"), "{msg}");
        let msg = shape_error(&[0.0, f64::NAN], &[0.0, 1.0], &z2);
        assert!(msg.contains("surface x"), "{msg}");
    }

    #[test]
    fn unwritable_path_is_an_io_error_naming_the_file() {
        let x = [0.0, 1.0];
        let z = vec![vec![0.0, 1.0], vec![f64::NAN, 1.0]];
        let dir = std::env::temp_dir();
        let bad = Path::new("/nonexistent-dir/busdyn/plot");
        let cases = [
            (
                bad.with_extension("svg"),
                dir.join("busdyn-plot-test-a.png"),
            ),
            (
                dir.join("busdyn-plot-test-b.svg"),
                bad.with_extension("png"),
            ),
        ];
        for (svg, png) in &cases {
            let err = heatmap(&surface(&x, &x, &z), svg, png).unwrap_err();
            let BusdynError::Io { file, action, .. } = err else {
                panic!("expected Io, got {err:?}");
            };
            assert_eq!(action, "write");
            assert!(file.starts_with("/nonexistent-dir/"), "{file}");
        }
        let err = heatmap(&surface(&x, &x, &z), &cases[1].0, &dir.join("p.jpg")).unwrap_err();
        assert!(err.to_string().contains(".png"), "{err}");
    }

    #[test]
    fn draws_small_large_constant_and_blank_fields() {
        let small = linspace(-50.0, 50.0, 5);
        let large = linspace(-50.0, 50.0, 120);
        let dir = std::env::temp_dir();
        type Case<'a> = (&'a str, &'a [f64], Vec<Vec<f64>>);
        let fields: [Case; 4] = [
            ("small", &small, vec![vec![0.0, 1.0, 2.0, 3.0, f64::NAN]; 5]),
            ("large", &large, grid(120, |x, y| x * x - y * y).z),
            ("constant", &small, vec![vec![0.3; 5]; 5]),
            ("blank", &small, vec![vec![f64::NAN; 5]; 5]),
        ];
        for (name, axis, z) in &fields {
            let (svg, png) = (
                dir.join(format!("busdyn-plot-test-{name}.svg")),
                dir.join(format!("busdyn-plot-test-{name}.png")),
            );
            heatmap(&surface(axis, axis, z), &svg, &png).unwrap();
            let svg_text = std::fs::read_to_string(&svg).unwrap();
            assert!(
                svg_text.starts_with("<svg") && svg_text.contains("<text"),
                "{name}"
            );
            let png_bytes = std::fs::read(&png).unwrap();
            assert_eq!(&png_bytes[1..4], b"PNG", "{name}");
        }
    }

    #[test]
    fn png_text_keeps_glyph_bearings() {
        // plotters' own path starts each glyph's ink at the pen, dropping the side bearing.
        let size = 40.0;
        let px = rasterise("1.1", size, size / 1.24);
        let font = embedded_font().unwrap();
        let sf = font.as_scaled(text_scale(font, size));
        let (one, dot) = (sf.glyph_id('1'), sf.glyph_id('.'));
        let dot_ink = sf.h_advance(one) + sf.kern(one, dot) + sf.h_side_bearing(dot);
        let mut cols: Vec<i32> = px.iter().filter(|p| p.2 > 0.0).map(|p| p.0).collect();
        cols.sort_unstable();
        cols.dedup();
        let starts: Vec<i32> = cols
            .windows(2)
            .filter(|w| w[1] > w[0] + 1)
            .map(|w| w[1])
            .collect();
        assert_eq!(starts.len(), 2, "three separate glyphs: {cols:?}");
        assert!(
            (starts[0] as f32 - dot_ink).abs() <= 1.0,
            "{starts:?} vs {dot_ink}"
        );
    }
}
