//! Line charts: named series, each with its own x (time histories, PSDs, FRFs), on linear or
//! log10 axes, with a legend, horizontal or vertical reference lines, shaded bands between two
//! curves (ISO 8608 road classes on a PSD) and optional further panels sharing x (FRF magnitude
//! over phase). See docs/plots.md.

use std::collections::HashMap;

use crate::axes::{self, Axis, Fit, Frame, SMALL_SIZE, Scale};
use crate::colour::{self, Colour};
use crate::error::{PlotError, Result};
use crate::figure::Figure;
use crate::font;
use crate::legend::{self, Entry, Key};
use crate::svg::{Anchor, Rect, Stroke, Svg, TextStyle, VAlign};

/// One named curve: y\[k\] at x\[k\]. NaN in either breaks the line there (a gap); infinities
/// are refused.
#[derive(Debug, Clone, PartialEq)]
pub struct Series<'a> {
    name: String,
    x: &'a [f64],
    y: &'a [f64],
}

impl<'a> Series<'a> {
    /// A series named `name` (shown in the legend) through the points (x\[k\], y\[k\]), in the
    /// units of the chart's axes.
    pub fn new(name: impl Into<String>, x: &'a [f64], y: &'a [f64]) -> Self {
        Self {
            name: name.into(),
            x,
            y,
        }
    }
}

/// A shaded region between two curves over a common x (e.g. one ISO 8608 roughness class
/// between its lower and upper PSD bound), labelled inside the band.
#[derive(Debug, Clone, PartialEq)]
pub struct Band<'a> {
    label: String,
    x: &'a [f64],
    lower: &'a [f64],
    upper: &'a [f64],
}

impl<'a> Band<'a> {
    /// The region between `lower[k]` and `upper[k]` at `x[k]`, labelled `label` (e.g. `"B"`).
    pub fn new(label: impl Into<String>, x: &'a [f64], lower: &'a [f64], upper: &'a [f64]) -> Self {
        Self {
            label: label.into(),
            x,
            lower,
            upper,
        }
    }
}

/// A straight reference line across a panel (static load, zero line, a natural frequency) with
/// a label, drawn dashed in grey.
#[derive(Debug, Clone, PartialEq)]
pub struct RefLine {
    label: String,
    value: f64,
    vertical: bool,
}

impl RefLine {
    /// A horizontal line at y = `value` (in the panel's y unit).
    pub fn horizontal(value: f64, label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            value,
            vertical: false,
        }
    }

    /// A vertical line at x = `value` (in the chart's x unit).
    pub fn vertical(value: f64, label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            value,
            vertical: true,
        }
    }

    pub(crate) fn is_vertical(&self) -> bool {
        self.vertical
    }

    pub(crate) fn value(&self) -> f64 {
        self.value
    }

    pub(crate) fn label(&self) -> &str {
        &self.label
    }
}

/// One panel of a line chart: its y axis and what is drawn in it.
#[derive(Debug, Clone, PartialEq)]
struct Panel<'a> {
    y_axis: Axis,
    series: Vec<Series<'a>>,
    bands: Vec<Band<'a>>,
    refs: Vec<RefLine>,
}

/// A line chart with one or more panels stacked over a shared x axis.
///
/// ```
/// use busdyn_plot::{Axis, LineChart, RefLine, Series};
/// let t = [0.0, 0.5, 1.0, 1.5];
/// let f = [41.0, 44.5, 39.0, 42.0];
/// let fig = LineChart::new("Front tyre load", Axis::linear("time t [s]"), Axis::linear("F [kN]"))
///     .series(Series::new("front", &t, &f))
///     .reference(RefLine::horizontal(41.7, "static load"))
///     .draw()
///     .unwrap();
/// assert!(fig.to_svg().starts_with("<svg"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart<'a> {
    title: String,
    x_axis: Axis,
    panels: Vec<Panel<'a>>,
    size_px: (u32, u32),
}

/// Most points kept per pixel column of a long series (first, lowest, highest, last): the
/// drawn envelope is the same and the SVG stays small.
const POINTS_PER_COLUMN: usize = 4;

impl<'a> LineChart<'a> {
    /// A chart titled `title` (may be empty) with one panel whose y axis is `y_axis`.
    pub fn new(title: impl Into<String>, x_axis: Axis, y_axis: Axis) -> Self {
        Self {
            title: title.into(),
            x_axis,
            panels: vec![Panel {
                y_axis,
                series: Vec::new(),
                bands: Vec::new(),
                refs: Vec::new(),
            }],
            size_px: (900, 560),
        }
    }

    /// Start a further panel below the last, sharing x, with its own y axis. Series, bands and
    /// reference lines added next go into it. The default height grows by 240 px a panel.
    pub fn panel(mut self, y_axis: Axis) -> Self {
        self.panels.push(Panel {
            y_axis,
            series: Vec::new(),
            bands: Vec::new(),
            refs: Vec::new(),
        });
        self.size_px.1 += 240;
        self
    }

    /// Add a series to the last panel. A series of the same name in another panel gets the same
    /// colour and dash.
    pub fn series(mut self, s: Series<'a>) -> Self {
        self.last().series.push(s);
        self
    }

    /// Add a shaded band to the last panel (drawn under the series).
    pub fn band(mut self, b: Band<'a>) -> Self {
        self.last().bands.push(b);
        self
    }

    /// Add a reference line to the last panel.
    pub fn reference(mut self, r: RefLine) -> Self {
        self.last().refs.push(r);
        self
    }

    /// Canvas size in px (default 900 × 560, plus 240 in height for each further panel).
    pub fn size(mut self, width_px: u32, height_px: u32) -> Self {
        self.size_px = (width_px, height_px);
        self
    }

    fn last(&mut self) -> &mut Panel<'a> {
        self.panels
            .last_mut()
            .expect("a chart has at least one panel")
    }

    /// Check the data and draw the chart.
    ///
    /// Errors ([`PlotError::Invalid`], naming the series, band or line and the index): an empty
    /// panel or series, x and y of different lengths, an infinite value, a value ≤ 0 on a log10
    /// axis, a non-finite reference value, an empty axis label, a bad fixed range, a canvas
    /// smaller than 200 × 150 px.
    pub fn draw(&self) -> Result<Figure> {
        check_size(self.size_px)?;
        self.x_axis.check_label("x")?;
        let x_log = self.x_axis.scale == Scale::Log10;
        let mut x_range = None;
        let mut y_ranges = Vec::new();
        for (p, panel) in self.panels.iter().enumerate() {
            let which = panel_name(p, self.panels.len());
            panel.y_axis.check_label(&format!("{which}y"))?;
            if panel.series.is_empty() && panel.bands.is_empty() {
                return Err(PlotError::invalid(
                    format!("{which}content"),
                    "no series and no band",
                    "at least one series or band in every panel",
                ));
            }
            let y_log = panel.y_axis.scale == Scale::Log10;
            let mut y_range = None;
            for s in &panel.series {
                let what = format!("{which}series \"{}\"", s.name);
                check_xy(&what, s.x, &[("y", s.y)], x_log, y_log)?;
                x_range = axes::union(x_range, axes::finite_range(s.x.iter().copied()));
                y_range = axes::union(y_range, axes::finite_range(s.y.iter().copied()));
            }
            for b in &panel.bands {
                let what = format!("{which}band \"{}\"", b.label);
                check_xy(
                    &what,
                    b.x,
                    &[("lower", b.lower), ("upper", b.upper)],
                    x_log,
                    y_log,
                )?;
                x_range = axes::union(x_range, axes::finite_range(b.x.iter().copied()));
                let both = b.lower.iter().chain(b.upper).copied();
                y_range = axes::union(y_range, axes::finite_range(both));
            }
            for r in &panel.refs {
                let log = if r.vertical { x_log } else { y_log };
                check_ref(&which, r, log)?;
                if !r.vertical {
                    y_range = axes::union(y_range, Some((r.value, r.value)));
                }
            }
            y_ranges.push((panel.y_axis.scale, y_range));
        }
        let xr = axes::resolve(&self.x_axis, "x", x_range, Fit::Exact)?;
        let ys = self
            .panels
            .iter()
            .zip(&y_ranges)
            .enumerate()
            .map(|(p, (panel, &(scale, r)))| {
                let which = format!("{}y", panel_name(p, self.panels.len()));
                Ok((scale, axes::resolve(&panel.y_axis, &which, r, Fit::Round)?))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(self.render(xr, &ys))
    }

    fn render(&self, xr: (f64, f64), ys: &[(Scale, (f64, f64))]) -> Figure {
        let (w, h) = (f64::from(self.size_px.0), f64::from(self.size_px.1));
        let mut svg = Svg::new(w, h);
        let stack = axes::stack((w, h), &self.title, (self.x_axis.scale, xr), ys);
        axes::draw_title(&mut svg, &self.title, w);
        let styles = self.styles();
        let mut named_before: Vec<&str> = Vec::new();
        let n = self.panels.len();
        for (p, (panel, frame)) in self.panels.iter().zip(&stack.frames).enumerate() {
            let bottom = p + 1 == n;
            frame.draw_grid(&mut svg, &stack.x_ticks, &stack.y_ticks[p]);
            svg.begin_clip(frame.rect);
            for (k, b) in panel.bands.iter().enumerate() {
                draw_band(
                    &mut svg,
                    frame,
                    b,
                    colour::tint(colour::line_colour(k), 0.8),
                );
            }
            let mut drawn = Vec::new();
            for s in &panel.series {
                let (c, dash) = styles[s.name.as_str()];
                let stroke = Stroke {
                    colour: c,
                    width: 1.6,
                    dash,
                    opacity: 1.0,
                };
                for run in finite_runs(s.x, s.y) {
                    let px: Vec<(f64, f64)> = run.iter().map(|&p| frame.px(p)).collect();
                    let px = thin(&px, frame.rect);
                    if px.len() == 1 {
                        svg.circle(px[0], 2.0, Some(c), None);
                    }
                    svg.polyline(&px, &stroke);
                    drawn.extend(px.iter().step_by(4).copied());
                }
            }
            for r in &panel.refs {
                draw_ref(&mut svg, frame, r);
            }
            svg.end_group();
            for b in &panel.bands {
                label_band(&mut svg, frame, b);
            }
            frame.draw_axes(&mut svg, &stack.x_ticks, &stack.y_ticks[p], bottom, true);
            frame.draw_y_label(&mut svg, &panel.y_axis.label, stack.left);
            if bottom {
                frame.draw_x_label(&mut svg, &self.x_axis.label);
            }
            // A legend when the chart has several series; names shown in an earlier panel with
            // the same look are not repeated.
            let entries: Vec<Entry> = panel
                .series
                .iter()
                .filter(|s| !named_before.contains(&s.name.as_str()))
                .map(|s| {
                    let (colour, dash) = styles[s.name.as_str()];
                    Entry {
                        key: Key::Line(Stroke {
                            colour,
                            width: 2.0,
                            dash,
                            opacity: 1.0,
                        }),
                        name: s.name.clone(),
                    }
                })
                .collect();
            if styles.len() > 1 {
                legend::draw(&mut svg, frame.rect, &entries, &drawn);
            }
            named_before.extend(panel.series.iter().map(|s| s.name.as_str()));
        }
        Figure::new(svg.finish(), self.size_px.0, self.size_px.1)
    }

    /// Colour and dash of each series name, in order of first appearance.
    fn styles(&self) -> HashMap<&str, (Colour, &'static [f64])> {
        let mut out = HashMap::new();
        for s in self.panels.iter().flat_map(|p| &p.series) {
            let k = out.len();
            out.entry(s.name.as_str())
                .or_insert((colour::line_colour(k), colour::line_dash(k)));
        }
        out
    }
}

fn panel_name(p: usize, n: usize) -> String {
    if n > 1 {
        format!("panel {} ", p + 1)
    } else {
        String::new()
    }
}

/// Refuse a canvas too small to hold axes and labels.
pub(crate) fn check_size((w, h): (u32, u32)) -> Result<()> {
    if w < 200 || h < 150 || w > 10_000 || h > 10_000 {
        return Err(PlotError::invalid(
            "figure size",
            format!("{w} × {h} px"),
            "between 200 × 150 and 10000 × 10000 px",
        ));
    }
    Ok(())
}

/// Lengths equal and non-zero, no infinities, positive values on log axes; at least one point
/// where x and every column are finite.
pub(crate) fn check_xy(
    what: &str,
    x: &[f64],
    columns: &[(&str, &[f64])],
    x_log: bool,
    y_log: bool,
) -> Result<()> {
    if x.is_empty() {
        return Err(PlotError::invalid(what, "0 points", "at least one point"));
    }
    check_values(&format!("{what} x"), x, x_log)?;
    for (name, col) in columns {
        if col.len() != x.len() {
            return Err(PlotError::invalid(
                format!("{what} {name}"),
                format!("{} values", col.len()),
                format!("one value per x value ({})", x.len()),
            ));
        }
        check_values(&format!("{what} {name}"), col, y_log)?;
    }
    let drawable =
        (0..x.len()).any(|k| x[k].is_finite() && columns.iter().all(|c| c.1[k].is_finite()));
    if !drawable {
        return Err(PlotError::invalid(
            what,
            "no point with every coordinate finite (all NaN)",
            "at least one finite point",
        ));
    }
    Ok(())
}

/// No infinities; on a log axis nothing ≤ 0 (NaN is a gap and allowed).
pub(crate) fn check_values(what: &str, v: &[f64], log: bool) -> Result<()> {
    if let Some(k) = v.iter().position(|a| a.is_infinite()) {
        return Err(PlotError::invalid(
            format!("{what}[{k}]"),
            v[k],
            "a finite number (NaN leaves a gap)",
        ));
    }
    if log && let Some(k) = v.iter().position(|a| *a <= 0.0) {
        return Err(PlotError::invalid(
            format!("{what}[{k}]"),
            v[k],
            "a positive number on a log10 axis (use a linear axis for data with zeros or negatives)",
        ));
    }
    Ok(())
}

fn check_ref(which: &str, r: &RefLine, log: bool) -> Result<()> {
    let ok = r.value.is_finite() && (!log || r.value > 0.0);
    if !ok {
        return Err(PlotError::invalid(
            format!("{which}reference line \"{}\"", r.label),
            r.value,
            if log {
                "a positive finite value on a log10 axis"
            } else {
                "a finite value"
            },
        ));
    }
    Ok(())
}

/// The runs of consecutive points with both coordinates finite.
fn finite_runs(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for (&a, &b) in x.iter().zip(y) {
        if a.is_finite() && b.is_finite() {
            run.push((a, b));
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

/// A long polyline (px) reduced to at most [`POINTS_PER_COLUMN`] points per pixel column of
/// `frame` while x increases: the first, lowest, highest and last of each column, in order, so
/// the drawn envelope is unchanged. Lines that turn back in x are kept as they are.
fn thin(px: &[(f64, f64)], frame: Rect) -> Vec<(f64, f64)> {
    let monotone = px.windows(2).all(|w| w[1].0 >= w[0].0);
    if px.len() <= POINTS_PER_COLUMN * frame.w as usize || !monotone {
        return px.to_vec();
    }
    let mut out = Vec::new();
    let mut k = 0;
    while k < px.len() {
        let col = px[k].0.floor();
        let mut end = k;
        while end < px.len() && px[end].0.floor() == col {
            end += 1;
        }
        let bucket = &px[k..end];
        let lowest = (0..bucket.len()).max_by(|&a, &b| bucket[a].1.total_cmp(&bucket[b].1));
        let highest = (0..bucket.len()).min_by(|&a, &b| bucket[a].1.total_cmp(&bucket[b].1));
        let mut keep = vec![0, bucket.len() - 1];
        keep.extend(lowest);
        keep.extend(highest);
        keep.sort_unstable();
        keep.dedup();
        out.extend(keep.into_iter().map(|i| bucket[i]));
        k = end;
    }
    out
}

fn draw_band(svg: &mut Svg, frame: &Frame, b: &Band, fill: Colour) {
    // Each finite stretch is its own polygon: upper bound forward, lower bound back.
    let mut stretch: Vec<usize> = Vec::new();
    let flush = |svg: &mut Svg, idx: &mut Vec<usize>| {
        if idx.len() >= 2 {
            let mut poly: Vec<(f64, f64)> = idx
                .iter()
                .map(|&k| frame.px((b.x[k], b.upper[k])))
                .collect();
            poly.extend(idx.iter().rev().map(|&k| frame.px((b.x[k], b.lower[k]))));
            svg.polygon(&poly, fill, 0.9);
        }
        idx.clear();
    };
    for k in 0..b.x.len() {
        if b.x[k].is_finite() && b.lower[k].is_finite() && b.upper[k].is_finite() {
            stretch.push(k);
        } else {
            flush(svg, &mut stretch);
        }
    }
    flush(svg, &mut stretch);
}

/// The band's label, right-aligned near the right end of the band's visible part, centred
/// between its bounds; left out where the band is too thin for it.
fn label_band(svg: &mut Svg, frame: &Frame, b: &Band) {
    if b.label.is_empty() {
        return;
    }
    let st = TextStyle::new(SMALL_SIZE, Anchor::End, VAlign::Centre);
    let w = font::text_width(&b.label, SMALL_SIZE);
    let r = frame.rect;
    // Candidate points from the right end inwards; the first where the label fits wins.
    let mut idx: Vec<usize> = (0..b.x.len())
        .filter(|&k| b.x[k].is_finite() && b.lower[k].is_finite() && b.upper[k].is_finite())
        .collect();
    idx.sort_by(|&a, &c| b.x[c].total_cmp(&b.x[a]));
    for k in idx {
        let (x, yu) = frame.px((b.x[k], b.upper[k]));
        let (_, yl) = frame.px((b.x[k], b.lower[k]));
        let (top, bottom) = (yu.min(yl).max(r.y), yu.max(yl).min(r.bottom()));
        let right = x.min(r.right() - 6.0);
        if bottom - top >= SMALL_SIZE * 1.1 && right - w - 4.0 > r.x {
            svg.text((right - 4.0, (top + bottom) / 2.0), &b.label, &st);
            return;
        }
    }
}

fn draw_ref(svg: &mut Svg, frame: &Frame, r: &RefLine) {
    let stroke = Stroke {
        colour: Colour::DARK_GREY,
        width: 1.2,
        dash: &[6.0, 3.0],
        opacity: 1.0,
    };
    let rect = frame.rect;
    let mut st = TextStyle::new(SMALL_SIZE, Anchor::End, VAlign::Baseline);
    st.colour = Colour::DARK_GREY;
    if r.vertical {
        let x = frame.x.px(r.value);
        svg.line((x, rect.y), (x, rect.bottom()), &stroke);
        st.anchor = Anchor::Start;
        st.valign = VAlign::Top;
        let at = (x + 4.0, rect.y + 5.0);
        backed_text(svg, at, &r.label, &st);
    } else {
        let y = frame.y.px(r.value);
        svg.line((rect.x, y), (rect.right(), y), &stroke);
        // Above the line, unless that would leave the frame.
        let (yl, valign) = if y - SMALL_SIZE * 1.3 > rect.y {
            (y - 4.0, VAlign::Baseline)
        } else {
            (y + 4.0, VAlign::Top)
        };
        st.valign = valign;
        backed_text(svg, (rect.right() - 6.0, yl), &r.label, &st);
    }
}

/// Text on a translucent white box, readable over lines.
pub(crate) fn backed_text(svg: &mut Svg, at: (f64, f64), text: &str, st: &TextStyle) {
    if text.is_empty() {
        return;
    }
    let b = st.bounds(text, at);
    let pad = Rect {
        x: b.x - 2.0,
        y: b.y - 1.0,
        w: b.w + 4.0,
        h: b.h + 2.0,
    };
    svg.rect_alpha(pad, Colour::WHITE, 0.8);
    svg.text(at, text, st);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_split_at_nan() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = [1.0, f64::NAN, 2.0, 3.0, f64::NAN];
        assert_eq!(
            finite_runs(&x, &y),
            vec![vec![(0.0, 1.0)], vec![(2.0, 2.0), (3.0, 3.0)]]
        );
    }

    #[test]
    fn thinning_keeps_each_columns_envelope() {
        let frame = Rect {
            x: 0.0,
            y: 0.0,
            w: 10.0,
            h: 100.0,
        };
        // 1000 points over 10 px columns, a sawtooth: each column keeps its first, last,
        // lowest and highest point.
        let px: Vec<(f64, f64)> = (0..1000)
            .map(|k| (k as f64 / 100.0, (k % 7) as f64))
            .collect();
        let t = thin(&px, frame);
        assert!(t.len() <= 40, "{}", t.len());
        for col in 0..10 {
            let orig: Vec<f64> = px
                .iter()
                .filter(|p| p.0.floor() == col as f64)
                .map(|p| p.1)
                .collect();
            let kept: Vec<f64> = t
                .iter()
                .filter(|p| p.0.floor() == col as f64)
                .map(|p| p.1)
                .collect();
            let lo = |v: &[f64]| v.iter().copied().fold(f64::MAX, f64::min);
            let hi = |v: &[f64]| v.iter().copied().fold(f64::MIN, f64::max);
            assert_eq!(
                (lo(&kept), hi(&kept)),
                (lo(&orig), hi(&orig)),
                "column {col}"
            );
            assert_eq!(kept.first(), orig.first());
            assert_eq!(kept.last(), orig.last());
        }
    }
}
