//! Bar charts of one value per category (IRI per road segment), with optional reference lines
//! (e.g. a roughness limit). See docs/plots.md.

use crate::axes::{
    self, Axis, Fit, Frame, LABEL_SIZE, PAD, SMALL_SIZE, Scale, TICK_LEN, TICK_SIZE,
};
use crate::colour::{Colour, OKABE_ITO};
use crate::error::{PlotError, Result};
use crate::figure::Figure;
use crate::font;
use crate::lines::{RefLine, backed_text, check_size, check_values};
use crate::svg::{Anchor, Rect, Stroke, Svg, TextStyle, VAlign};
use crate::ticks;

/// Bars from zero to `values[k]` over category `categories[k]`. A NaN value shows as "n/a".
///
/// ```
/// use busdyn_plot::{Axis, BarChart, RefLine};
/// let iri = [1.2, 2.8, 1.9];
/// let fig = BarChart::new("IRI per segment", "segment", Axis::linear("IRI [m/km]"),
///         ["0–100 m", "100–200 m", "200–300 m"], &iri)
///     .reference(RefLine::horizontal(2.5, "limit"))
///     .draw()
///     .unwrap();
/// assert!(fig.svg().contains("100–200 m"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BarChart<'a> {
    title: String,
    x_label: String,
    y_axis: Axis,
    categories: Vec<String>,
    values: &'a [f64],
    refs: Vec<RefLine>,
    size_px: (u32, u32),
}

impl<'a> BarChart<'a> {
    /// A bar chart titled `title`: one bar per category, category axis labelled `x_label`,
    /// values on `y_axis` (linear: bars start at zero).
    pub fn new<S: Into<String>>(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_axis: Axis,
        categories: impl IntoIterator<Item = S>,
        values: &'a [f64],
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_axis,
            categories: categories.into_iter().map(Into::into).collect(),
            values,
            refs: Vec::new(),
            size_px: (900, 560),
        }
    }

    /// Add a horizontal reference line (vertical ones are refused: the x axis has categories).
    pub fn reference(mut self, r: RefLine) -> Self {
        self.refs.push(r);
        self
    }

    /// Canvas size in px (default 900 × 560).
    pub fn size(mut self, width_px: u32, height_px: u32) -> Self {
        self.size_px = (width_px, height_px);
        self
    }

    /// Check the data and draw the chart.
    ///
    /// Errors ([`PlotError::Invalid`]): no bars, categories and values of different lengths, an
    /// infinite value, a log10 value axis, a vertical or non-finite reference line, an empty
    /// value-axis label, a canvas under 200 × 150 px.
    pub fn draw(&self) -> Result<Figure> {
        check_size(self.size_px)?;
        self.y_axis.check_label("y")?;
        if self.values.is_empty() {
            return Err(PlotError::invalid(
                "bar chart values",
                "0 bars",
                "at least one bar",
            ));
        }
        if self.categories.len() != self.values.len() {
            return Err(PlotError::invalid(
                "bar chart categories",
                format!("{} names", self.categories.len()),
                format!("one name per value ({})", self.values.len()),
            ));
        }
        if self.y_axis.scale == Scale::Log10 {
            return Err(PlotError::invalid(
                "bar chart value axis",
                "log10",
                "a linear axis (bar lengths from zero mean nothing on a log axis)",
            ));
        }
        check_values("bar chart values", self.values, false)?;
        let mut range = axes::finite_range(self.values.iter().copied().chain([0.0]));
        for r in &self.refs {
            if r.is_vertical() || !r.value().is_finite() {
                return Err(PlotError::invalid(
                    format!("bar chart reference line \"{}\"", r.label()),
                    r.value(),
                    "a horizontal line at a finite value",
                ));
            }
            range = axes::union(range, Some((r.value(), r.value())));
        }
        let yr = axes::resolve(&self.y_axis, "y", range, Fit::Round)?;
        Ok(self.render(yr))
    }

    fn render(&self, yr: (f64, f64)) -> Figure {
        let (w, h) = (f64::from(self.size_px.0), f64::from(self.size_px.1));
        let mut svg = Svg::new(w, h);
        axes::draw_title(&mut svg, &self.title, w);
        let n = self.values.len();
        let top = axes::title_band(&self.title);
        let widest = self
            .categories
            .iter()
            .map(|c| font::text_width(c, TICK_SIZE))
            .fold(0.0, f64::max);
        // Category names run upwards when they do not fit side by side.
        let probe_w = w - 120.0;
        let upright = widest + 8.0 > probe_w / n as f64;
        let names_h = if upright { widest } else { TICK_SIZE * 1.2 };
        let bottom = TICK_LEN + 5.0 + names_h + 10.0 + LABEL_SIZE * 1.3 + PAD;
        let frame_h = (h - top - bottom).max(40.0);
        let y_probe = Frame::new(
            Rect {
                x: 0.0,
                y: top,
                w: 100.0,
                h: frame_h,
            },
            (Scale::Linear, (0.0, 1.0)),
            (Scale::Linear, yr),
        );
        let yt = y_probe.y.ticks(45.0, false);
        let left = axes::left_gutter(&yt, true);
        let rect = Rect {
            x: left,
            y: top,
            w: (w - left - PAD - 8.0).max(40.0),
            h: frame_h,
        };
        let frame = Frame::new(rect, (Scale::Linear, (0.0, n as f64)), (Scale::Linear, yr));
        frame.draw_grid(&mut svg, &[], &yt);
        let slot = rect.w / n as f64;
        let fill = OKABE_ITO[0];
        let y0 = frame.y.px(0.0);
        let decimals = ticks::decimals_for(ticks::linear_step(yr.0, yr.1, 6)) + 1;
        let value_style = TextStyle::new(SMALL_SIZE, Anchor::Middle, VAlign::Baseline);
        let name_style = if upright {
            let mut s = TextStyle::new(TICK_SIZE, Anchor::End, VAlign::Centre);
            s.vertical = true;
            s
        } else {
            TextStyle::new(TICK_SIZE, Anchor::Middle, VAlign::Top)
        };
        svg.begin_clip(rect);
        for (k, &v) in self.values.iter().enumerate() {
            let cx = rect.x + (k as f64 + 0.5) * slot;
            if v.is_finite() {
                let y1 = frame.y.px(v);
                let bar = Rect {
                    x: cx - 0.35 * slot,
                    y: y0.min(y1),
                    w: 0.7 * slot,
                    h: (y1 - y0).abs(),
                };
                svg.rect(bar, Some(fill), None);
            }
        }
        for r in &self.refs {
            let y = frame.y.px(r.value());
            let st = Stroke {
                colour: Colour::DARK_GREY,
                width: 1.2,
                dash: &[6.0, 3.0],
                opacity: 1.0,
            };
            svg.line((rect.x, y), (rect.right(), y), &st);
        }
        svg.end_group();
        if yr.0 < 0.0 {
            svg.line(
                (rect.x, y0),
                (rect.right(), y0),
                &Stroke::solid(Colour::DARK_GREY, 1.0),
            );
        }
        for (k, &v) in self.values.iter().enumerate() {
            let cx = rect.x + (k as f64 + 0.5) * slot;
            let text = if v.is_finite() {
                ticks::format_value(v, decimals)
            } else {
                "n/a".into()
            };
            let fits = font::text_width(&text, SMALL_SIZE) + 4.0 <= slot;
            if fits {
                let y = if v.is_finite() && v < 0.0 {
                    frame.y.px(v) + 4.0 + SMALL_SIZE
                } else {
                    frame.y.px(if v.is_finite() { v } else { 0.0 }) - 4.0
                };
                svg.text((cx, y), &text, &value_style);
            }
            svg.line(
                (cx, rect.bottom()),
                (cx, rect.bottom() + TICK_LEN),
                &Stroke::solid(Colour::DARK_GREY, 1.0),
            );
            svg.text(
                (cx, rect.bottom() + TICK_LEN + 4.0),
                &self.categories[k],
                &name_style,
            );
        }
        for r in &self.refs {
            let y = frame.y.px(r.value());
            let mut st = TextStyle::new(SMALL_SIZE, Anchor::End, VAlign::Baseline);
            st.colour = Colour::DARK_GREY;
            backed_text(&mut svg, (rect.right() - 6.0, y - 4.0), r.label(), &st);
        }
        frame.draw_axes(&mut svg, &[], &yt, false, true);
        frame.draw_y_label(&mut svg, &self.y_axis.label, left);
        if !self.x_label.is_empty() {
            let st = TextStyle::new(LABEL_SIZE, Anchor::Middle, VAlign::Top);
            let y = rect.bottom() + TICK_LEN + 5.0 + names_h + 10.0;
            svg.text((rect.x + rect.w / 2.0, y), &self.x_label, &st);
        }
        Figure::new(svg.finish(), self.size_px.0, self.size_px.1)
    }
}
