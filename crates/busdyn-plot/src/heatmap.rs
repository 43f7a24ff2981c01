//! Heat maps of a field over a grid (a_w, DLC, CF over stiffness × damping): viridis raster with
//! a colour bar, labelled iso-lines, a dot at each computed point, and optionally a second panel
//! beside the first (e.g. the relative width of a confidence interval). See docs/plots.md.

use crate::axes::{self, Frame, LABEL_SIZE, PAD, SMALL_SIZE, Scale, TICK_LEN, TICK_SIZE};
use crate::colour::{self, Colour};
use crate::contour;
use crate::error::{PlotError, Result};
use crate::field::{Field, Grid};
use crate::figure::Figure;
use crate::font;
use crate::lines::check_size;
use crate::svg::{Anchor, Rect, Stroke, Svg, TextStyle, VAlign};
use crate::ticks::{self, Tick};

/// One map: a field, the label of its colour bar (quantity and unit, e.g. `a_w [m/s²]`) and an
/// optional title over the panel.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatPanel<'a> {
    field: Field<'a>,
    z_label: String,
    subtitle: String,
}

impl<'a> HeatPanel<'a> {
    /// A map of `field` with a colour bar labelled `z_label`.
    pub fn new(field: Field<'a>, z_label: impl Into<String>) -> Self {
        Self {
            field,
            z_label: z_label.into(),
            subtitle: String::new(),
        }
    }

    /// A title over this panel (useful with two panels).
    pub fn subtitle(mut self, s: impl Into<String>) -> Self {
        self.subtitle = s.into();
        self
    }
}

/// A heat-map figure of one or two panels side by side over the same axis labels.
///
/// Small grids (under 100 points along an axis) are shown as their bilinear interpolation, so a
/// 5 × 5 study gives a smooth field, with a dot at each computed point (hollow where the value is
/// NaN; dots are left out above 30 points an axis). Cells touching a NaN point are blank. A
/// handful of iso-lines at round levels are drawn and labelled; a constant field has none.
/// Decreasing axes are drawn ascending.
///
/// ```
/// use busdyn_plot::{Field, HeatMap, HeatPanel};
/// let pct = [-50.0, 0.0, 50.0];
/// let z = [0.20, 0.22, 0.25, 0.24, 0.26, 0.29, 0.28, 0.31, 0.34];
/// let field = Field { x: &pct, y: &pct, z: &z };
/// let fig = HeatMap::new("a_w", "stiffness [% of nominal]", "damping [% of nominal]")
///     .panel(HeatPanel::new(field, "a_w [m/s²]"))
///     .draw()
///     .unwrap();
/// assert!(fig.svg().contains("<image"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap<'a> {
    title: String,
    x_label: String,
    y_label: String,
    panels: Vec<HeatPanel<'a>>,
    size_px: Option<(u32, u32)>,
}

/// Dots mark the computed points only up to this many per axis (beyond, they hide the field).
const MAX_DOTS_PER_AXIS: usize = 30;
/// Raster resolution cap per axis: smooth fields need no more (the renderer smooths on scaling)
/// and it keeps the SVG at tens of kB.
const MAX_RASTER_PX: usize = 300;
/// Shortest contour (in pixels) that gets a label.
const MIN_LABELLED_PX: f64 = 80.0;
const BAR_W: f64 = 20.0;
const BAR_GAP: f64 = 16.0;

impl<'a> HeatMap<'a> {
    /// A heat map titled `title` with axis labels (quantity and unit); add one or two panels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            panels: Vec::new(),
            size_px: None,
        }
    }

    /// Add a panel (at most two, side by side).
    pub fn panel(mut self, p: HeatPanel<'a>) -> Self {
        self.panels.push(p);
        self
    }

    /// Canvas size in px (default 900 × 700 for one panel, 1500 × 660 for two).
    pub fn size(mut self, width_px: u32, height_px: u32) -> Self {
        self.size_px = Some((width_px, height_px));
        self
    }

    /// Check the fields and draw the figure.
    ///
    /// Errors ([`PlotError::Invalid`]): no panel or more than two, a grid under 2 × 2, z of the
    /// wrong length, axes not finite and strictly monotonic, an infinite z, an empty label, a
    /// canvas under 200 × 150 px.
    pub fn draw(&self) -> Result<Figure> {
        if !(1..=2).contains(&self.panels.len()) {
            return Err(PlotError::invalid(
                "heat map panels",
                self.panels.len(),
                "one or two panels (HeatMap::panel)",
            ));
        }
        let size = self.size_px.unwrap_or(if self.panels.len() == 1 {
            (900, 700)
        } else {
            (1500, 660)
        });
        check_size(size)?;
        for (what, l) in [
            ("x axis label", &self.x_label),
            ("y axis label", &self.y_label),
        ] {
            check_label(&format!("heat map {what}"), l)?;
        }
        let mut maps = Vec::new();
        for (p, panel) in self.panels.iter().enumerate() {
            let what = if self.panels.len() > 1 {
                format!("heat map panel {}", p + 1)
            } else {
                "heat map".into()
            };
            check_label(&format!("{what} colour bar label"), &panel.z_label)?;
            maps.push(Map::new(Grid::from_field(&panel.field, &what)?));
        }
        self.render(size, &maps)
    }

    fn render(&self, size: (u32, u32), maps: &[Map]) -> Result<Figure> {
        let (w, h) = (f64::from(size.0), f64::from(size.1));
        let mut svg = Svg::new(w, h);
        axes::draw_title(&mut svg, &self.title, w);
        let subtitles = self.panels.iter().any(|p| !p.subtitle.is_empty());
        let top = axes::title_band(&self.title) + if subtitles { SMALL_SIZE * 2.0 } else { 0.0 };
        let bottom = axes::bottom_gutter(true, true);
        let frame_h = (h - top - bottom).max(40.0);
        let region_w = w / maps.len() as f64;
        for (p, (panel, map)) in self.panels.iter().zip(maps).enumerate() {
            let region_x = p as f64 * region_w;
            // The y ticks depend only on the height, so the left gutter can be sized from them.
            let probe = Frame::new(
                Rect {
                    x: 0.0,
                    y: top,
                    w: 100.0,
                    h: frame_h,
                },
                (Scale::Linear, map.x_range()),
                (Scale::Linear, map.y_range()),
            );
            let yt = probe.y.ticks(45.0, false);
            let left = axes::left_gutter(&yt, p == 0);
            let bar_ticks = bar_ticks(map.range, frame_h);
            let bar_labels_w = bar_ticks
                .iter()
                .filter_map(|t| t.label.as_deref())
                .map(|l| font::text_width(l, TICK_SIZE))
                .fold(0.0, f64::max);
            let right =
                BAR_GAP + BAR_W + TICK_LEN + 5.0 + bar_labels_w + 10.0 + LABEL_SIZE * 1.2 + PAD;
            let rect = Rect {
                x: region_x + left,
                y: top,
                w: (region_w - left - right).max(40.0),
                h: frame_h,
            };
            let frame = Frame::new(
                rect,
                (Scale::Linear, map.x_range()),
                (Scale::Linear, map.y_range()),
            );
            let xt = frame.x.ticks(80.0, true);
            if !panel.subtitle.is_empty() {
                let st = TextStyle::new(LABEL_SIZE, Anchor::Middle, VAlign::Baseline);
                svg.text((rect.x + rect.w / 2.0, rect.y - 8.0), &panel.subtitle, &st);
            }
            map.draw_field(&mut svg, &frame)?;
            frame.draw_axes(&mut svg, &xt, &yt, true, true);
            frame.draw_x_label(&mut svg, &self.x_label);
            if p == 0 {
                frame.draw_y_label(&mut svg, &self.y_label, left);
            }
            let bar = Rect {
                x: rect.right() + BAR_GAP,
                y: rect.y,
                w: BAR_W,
                h: rect.h,
            };
            map.draw_bar(&mut svg, bar, &bar_ticks, bar_labels_w, &panel.z_label);
        }
        Ok(Figure::new(svg.finish(), size.0, size.1))
    }
}

fn check_label(what: &str, l: &str) -> Result<()> {
    if l.trim().is_empty() {
        return Err(PlotError::invalid(
            what,
            "\"\"",
            "the quantity and its unit, e.g. \"a_w [m/s²]\"",
        ));
    }
    Ok(())
}

/// Ticks of a colour bar `h` px tall over `range`.
fn bar_ticks((lo, hi): (f64, f64), h: f64) -> Vec<Tick> {
    let target = ((h / 50.0).floor() as usize).clamp(2, 10);
    ticks::linear_ticks(lo, hi, target)
}

/// One iso-line level: its value, whether it gets a label, and its polylines (data space).
struct Contour {
    level: f64,
    labelled: bool,
    lines: Vec<Vec<(f64, f64)>>,
}

/// A panel's field with everything derived from it.
struct Map {
    grid: Grid,
    /// Value range of the colours (the data range, widened around a constant field).
    range: (f64, f64),
    contours: Vec<Contour>,
    /// Decimals of the contour labels.
    decimals: usize,
}

impl Map {
    fn new(grid: Grid) -> Self {
        let fine = grid.for_contours();
        let data = fine.finite_range();
        let (levels, step) = match data {
            Some((lo, hi)) => contour::levels(lo, hi),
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
                lines: fine.contour_lines(level),
            })
            .collect();
        Self {
            grid,
            range: colour_range(data),
            contours,
            decimals: ticks::decimals_for(stride as f64 * step),
        }
    }

    fn x_range(&self) -> (f64, f64) {
        (self.grid.x[0], self.grid.x[self.grid.x.len() - 1])
    }

    fn y_range(&self) -> (f64, f64) {
        (self.grid.y[0], self.grid.y[self.grid.y.len() - 1])
    }

    /// Raster, iso-lines, labels and dots inside `frame`.
    fn draw_field(&self, svg: &mut Svg, frame: &Frame) -> Result<()> {
        let r = frame.rect;
        let (w, h) = (
            (r.w.round() as usize).clamp(2, MAX_RASTER_PX),
            (r.h.round() as usize).clamp(2, MAX_RASTER_PX),
        );
        svg.image(r, &self.grid.raster_png(w, h, self.range)?);
        svg.begin_clip(r);
        let line = Stroke {
            colour: Colour::BLACK,
            width: 0.9,
            dash: &[],
            opacity: 0.7,
        };
        let px_lines: Vec<Vec<Vec<(f64, f64)>>> = self
            .contours
            .iter()
            .map(|c| {
                c.lines
                    .iter()
                    .map(|l| l.iter().map(|&p| frame.px(p)).collect())
                    .collect()
            })
            .collect();
        for lines in &px_lines {
            for l in lines {
                svg.polyline(l, &line);
            }
        }
        svg.end_group();
        let dots = self.dots(frame);
        self.draw_labels(svg, frame, &px_lines, &dots);
        for (p, finite) in dots {
            if finite {
                svg.circle(
                    p,
                    2.6,
                    Some(Colour::BLACK),
                    Some(&Stroke::solid(Colour::WHITE, 1.2)),
                );
            } else {
                svg.circle(
                    p,
                    3.2,
                    Some(Colour::WHITE),
                    Some(&Stroke::solid(Colour::BLACK, 1.2)),
                );
            }
        }
        Ok(())
    }

    /// Computed points (px) and whether their value is finite; none for large grids.
    fn dots(&self, frame: &Frame) -> Vec<((f64, f64), bool)> {
        let g = &self.grid;
        if g.x.len() > MAX_DOTS_PER_AXIS || g.y.len() > MAX_DOTS_PER_AXIS {
            return Vec::new();
        }
        let mut out = Vec::new();
        for (i, &x) in g.x.iter().enumerate() {
            for (j, &y) in g.y.iter().enumerate() {
                out.push((frame.px((x, y)), g.z[i][j].is_finite()));
            }
        }
        out
    }

    /// One label per labelled level, on its longest line, at the first of a few places along it
    /// where the label stays inside the frame and clear of dots and earlier labels.
    fn draw_labels(
        &self,
        svg: &mut Svg,
        frame: &Frame,
        px_lines: &[Vec<Vec<(f64, f64)>>],
        dots: &[((f64, f64), bool)],
    ) {
        const PLACES: [f64; 7] = [0.5, 0.35, 0.65, 0.2, 0.8, 0.1, 0.9];
        let st = TextStyle::new(SMALL_SIZE, Anchor::Middle, VAlign::Centre);
        let inner = Rect {
            x: frame.rect.x + 2.0,
            y: frame.rect.y + 2.0,
            w: frame.rect.w - 4.0,
            h: frame.rect.h - 4.0,
        };
        let mut taken: Vec<Rect> = dots
            .iter()
            .map(|((x, y), _)| Rect {
                x: x - 4.0,
                y: y - 4.0,
                w: 8.0,
                h: 8.0,
            })
            .collect();
        for (c, lines) in self.contours.iter().zip(px_lines) {
            if !c.labelled {
                continue;
            }
            let Some(line) = lines
                .iter()
                .max_by(|a, b| px_length(a).total_cmp(&px_length(b)))
                .filter(|l| px_length(l) >= MIN_LABELLED_PX)
            else {
                continue;
            };
            let text = ticks::format_value(c.level, self.decimals);
            let spot = PLACES.iter().map(|&f| point_at(line, f)).find_map(|at| {
                let b = st.bounds(&text, at);
                let b = Rect {
                    x: b.x - 3.0,
                    y: b.y - 2.0,
                    w: b.w + 6.0,
                    h: b.h + 4.0,
                };
                (inner.contains_rect(&b) && !taken.iter().any(|t| t.overlaps(&b)))
                    .then_some((at, b))
            });
            let Some((at, b)) = spot else { continue };
            taken.push(b);
            svg.rect_alpha(b, Colour::WHITE, 0.85);
            svg.text(at, &text, &st);
        }
    }

    /// The colour bar in `bar` with its ticks, the contour levels marked across it, and its label.
    fn draw_bar(&self, svg: &mut Svg, bar: Rect, ticks: &[Tick], labels_w: f64, label: &str) {
        let stops: Vec<Colour> = (0..=32).map(|k| colour::viridis(k as f64 / 32.0)).collect();
        svg.gradient_rect(bar, &stops);
        let (lo, hi) = self.range;
        let y_of = |v: f64| bar.bottom() - (v - lo) / (hi - lo) * bar.h;
        let mark = Stroke::solid(Colour::BLACK, 1.0);
        for c in &self.contours {
            let y = y_of(c.level);
            svg.line((bar.x, y), (bar.right(), y), &mark);
        }
        let tick = Stroke::solid(Colour::DARK_GREY, 1.0);
        let st = TextStyle::new(TICK_SIZE, Anchor::Start, VAlign::Centre);
        for t in ticks {
            let y = y_of(t.value);
            svg.line((bar.right(), y), (bar.right() + TICK_LEN, y), &tick);
            if let Some(l) = &t.label {
                svg.text((bar.right() + TICK_LEN + 4.0, y), l, &st);
            }
        }
        svg.rect(bar, None, Some(&Stroke::solid(Colour::DARK_GREY, 1.0)));
        let mut ls = TextStyle::new(LABEL_SIZE, Anchor::Middle, VAlign::Top);
        ls.vertical = true;
        // Reads upwards, right of the tick labels, its top facing the bar.
        let x = bar.right() + TICK_LEN + 5.0 + labels_w + 10.0;
        svg.text((x, bar.y + bar.h / 2.0), label, &ls);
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

fn px_length(line: &[(f64, f64)]) -> f64 {
    line.windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum()
}

/// The point at fraction `f` of the way along `line`.
fn point_at(line: &[(f64, f64)], f: f64) -> (f64, f64) {
    let mut left = f * px_length(line);
    for w in line.windows(2) {
        let l = (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
        if l >= left && l > 0.0 {
            let t = left / l;
            return (
                w[0].0 + t * (w[1].0 - w[0].0),
                w[0].1 + t * (w[1].1 - w[0].1),
            );
        }
        left -= l;
    }
    line[0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_field_gets_a_widened_bar_and_no_levels() {
        assert_eq!(colour_range(Some((0.5, 0.5))), (0.45, 0.55));
        assert_eq!(colour_range(Some((0.0, 0.0))), (-1.0, 1.0));
        assert_eq!(colour_range(None), (0.0, 1.0));
        let g = Grid {
            x: vec![0.0, 1.0],
            y: vec![0.0, 1.0],
            z: vec![vec![0.3; 2]; 2],
        };
        assert!(Map::new(g).contours.is_empty());
    }

    #[test]
    fn point_along_a_polyline() {
        let l = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)];
        assert_eq!(point_at(&l, 0.25), (5.0, 0.0));
        assert_eq!(point_at(&l, 0.75), (10.0, 5.0));
        assert_eq!(px_length(&l), 20.0);
    }
}
