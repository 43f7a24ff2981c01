//! Scatter plots of designs: every point in grey, a highlighted subset (the Pareto front) in
//! colour and joined in order of x, one point marked as the recommendation, labels on chosen
//! points. See docs/plots.md.

use crate::axes::{self, Axis, Fit, Scale};
use crate::colour::{Colour, OKABE_ITO};
use crate::error::{PlotError, Result};
use crate::figure::Figure;
use crate::legend::{self, Entry, Key};
use crate::lines::{backed_text, check_size, check_values};
use crate::svg::{Anchor, Rect, Stroke, Svg, TextStyle, VAlign};

/// A scatter of points (x\[k\], y\[k\]) with an optional highlighted front, recommendation and
/// point labels. NaN points (failed designs) are left out.
///
/// ```
/// use busdyn_plot::{Axis, Scatter};
/// let aw = [0.30, 0.25, 0.28, 0.22, 0.35];
/// let dlc = [0.10, 0.12, 0.09, 0.15, 0.08];
/// let fig = Scatter::new("Designs", Axis::linear("a_w [m/s²]"), Axis::linear("DLC [-]"), &aw, &dlc)
///     .front(&[4, 2, 1, 3], "Pareto front")
///     .recommend(1, "recommended")
///     .label(3, "soft")
///     .draw()
///     .unwrap();
/// assert!(fig.svg().contains("Pareto front"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Scatter<'a> {
    title: String,
    x_axis: Axis,
    y_axis: Axis,
    x: &'a [f64],
    y: &'a [f64],
    points_name: String,
    front: Vec<usize>,
    front_name: String,
    recommended: Option<(usize, String)>,
    labels: Vec<(usize, String)>,
    size_px: (u32, u32),
}

impl<'a> Scatter<'a> {
    /// A scatter titled `title` of the points (x\[k\], y\[k\]).
    pub fn new(
        title: impl Into<String>,
        x_axis: Axis,
        y_axis: Axis,
        x: &'a [f64],
        y: &'a [f64],
    ) -> Self {
        Self {
            title: title.into(),
            x_axis,
            y_axis,
            x,
            y,
            points_name: "all designs".into(),
            front: Vec::new(),
            front_name: String::new(),
            recommended: None,
            labels: Vec::new(),
            size_px: (900, 640),
        }
    }

    /// Legend name of the grey points (default "all designs").
    pub fn points_name(mut self, name: impl Into<String>) -> Self {
        self.points_name = name.into();
        self
    }

    /// Highlight the points at `indices` (into x and y), drawn in colour and joined in order of
    /// increasing x, named `name` in the legend.
    pub fn front(mut self, indices: &[usize], name: impl Into<String>) -> Self {
        self.front = indices.to_vec();
        self.front_name = name.into();
        self
    }

    /// Mark the point at `index` as the recommendation, labelled `label` next to it and in the
    /// legend.
    pub fn recommend(mut self, index: usize, label: impl Into<String>) -> Self {
        self.recommended = Some((index, label.into()));
        self
    }

    /// Write `text` next to the point at `index` (placed clear of other labels).
    pub fn label(mut self, index: usize, text: impl Into<String>) -> Self {
        self.labels.push((index, text.into()));
        self
    }

    /// Canvas size in px (default 900 × 640).
    pub fn size(mut self, width_px: u32, height_px: u32) -> Self {
        self.size_px = (width_px, height_px);
        self
    }

    /// Check the data and draw the plot.
    ///
    /// Errors ([`PlotError::Invalid`]): no points, x and y of different lengths, an infinite
    /// value, a value ≤ 0 on a log10 axis, an index out of range or at a NaN point, an empty axis
    /// label, a bad fixed range, a canvas under 200 × 150 px.
    pub fn draw(&self) -> Result<Figure> {
        check_size(self.size_px)?;
        self.x_axis.check_label("x")?;
        self.y_axis.check_label("y")?;
        let n = self.x.len();
        if n == 0 {
            return Err(PlotError::invalid(
                "scatter points",
                "0 points",
                "at least one point",
            ));
        }
        if self.y.len() != n {
            return Err(PlotError::invalid(
                "scatter y",
                format!("{} values", self.y.len()),
                format!("one value per x value ({n})"),
            ));
        }
        check_values("scatter x", self.x, self.x_axis.scale == Scale::Log10)?;
        check_values("scatter y", self.y, self.y_axis.scale == Scale::Log10)?;
        let finite = |k: usize| self.x[k].is_finite() && self.y[k].is_finite();
        let mut indexed: Vec<(String, usize)> = self
            .front
            .iter()
            .map(|&k| ("front index".to_string(), k))
            .collect();
        indexed.extend(
            self.recommended
                .iter()
                .map(|(k, _)| ("recommended index".into(), *k)),
        );
        indexed.extend(self.labels.iter().map(|(k, _)| ("label index".into(), *k)));
        for (what, k) in indexed {
            if k >= n || !finite(k) {
                return Err(PlotError::invalid(
                    format!("scatter {what}"),
                    k,
                    format!("the index of a point with finite x and y (0 … {})", n - 1),
                ));
            }
        }
        let xr = axes::finite_range((0..n).filter(|&k| finite(k)).map(|k| self.x[k]));
        let yr = axes::finite_range((0..n).filter(|&k| finite(k)).map(|k| self.y[k]));
        let xr = axes::resolve(&self.x_axis, "x", xr, Fit::Round)?;
        let yr = axes::resolve(&self.y_axis, "y", yr, Fit::Round)?;
        Ok(self.render(xr, yr))
    }

    fn render(&self, xr: (f64, f64), yr: (f64, f64)) -> Figure {
        let (w, h) = (f64::from(self.size_px.0), f64::from(self.size_px.1));
        let mut svg = Svg::new(w, h);
        axes::draw_title(&mut svg, &self.title, w);
        let stack = axes::stack(
            (w, h),
            &self.title,
            (self.x_axis.scale, xr),
            &[(self.y_axis.scale, yr)],
        );
        let frame = &stack.frames[0];
        frame.draw_grid(&mut svg, &stack.x_ticks, &stack.y_ticks[0]);
        let shown: Vec<usize> = (0..self.x.len())
            .filter(|&k| self.x[k].is_finite() && self.y[k].is_finite())
            .filter(|&k| frame.shows((self.x[k], self.y[k])))
            .collect();
        let px = |k: usize| frame.px((self.x[k], self.y[k]));
        let front_colour = OKABE_ITO[0];
        let rec_colour = OKABE_ITO[1];
        svg.begin_clip(frame.rect);
        for &k in &shown {
            svg.circle(px(k), 2.8, Some(Colour::GREY), None);
        }
        let mut front = self.front.clone();
        front.sort_by(|&a, &b| {
            self.x[a]
                .total_cmp(&self.x[b])
                .then(self.y[a].total_cmp(&self.y[b]))
        });
        front.dedup();
        let line: Vec<(f64, f64)> = front.iter().map(|&k| px(k)).collect();
        svg.polyline(&line, &Stroke::solid(front_colour, 1.8));
        for &p in &line {
            svg.circle(
                p,
                4.0,
                Some(front_colour),
                Some(&Stroke::solid(Colour::WHITE, 1.0)),
            );
        }
        if let Some((k, _)) = &self.recommended {
            svg.circle(px(*k), 8.5, None, Some(&Stroke::solid(rec_colour, 2.4)));
            svg.circle(px(*k), 4.0, Some(rec_colour), None);
        }
        svg.end_group();
        frame.draw_axes(&mut svg, &stack.x_ticks, &stack.y_ticks[0], true, true);
        frame.draw_y_label(&mut svg, &self.y_axis.label, stack.left);
        frame.draw_x_label(&mut svg, &self.x_axis.label);

        let mut entries = vec![Entry {
            key: Key::Marker {
                fill: Colour::GREY,
                radius: 3.0,
                ring: None,
            },
            name: self.points_name.clone(),
        }];
        if !front.is_empty() {
            entries.push(Entry {
                key: Key::LineMarker(Stroke::solid(front_colour, 1.8), front_colour),
                name: self.front_name.clone(),
            });
        }
        if let Some((_, label)) = &self.recommended {
            entries.push(Entry {
                key: Key::Marker {
                    fill: rec_colour,
                    radius: 4.0,
                    ring: Some(rec_colour),
                },
                name: label.clone(),
            });
        }
        let points: Vec<(f64, f64)> = shown.iter().map(|&k| px(k)).collect();
        legend::draw(&mut svg, frame.rect, &entries, &points);

        // Labels: the recommendation first (it matters most), each at the first free spot
        // around its point.
        let mut taken: Vec<Rect> = Vec::new();
        let mut labels: Vec<(usize, &str, bool)> = self
            .recommended
            .iter()
            .map(|(k, l)| (*k, l.as_str(), true))
            .collect();
        labels.extend(self.labels.iter().map(|(k, l)| (*k, l.as_str(), false)));
        for (k, text, recommended) in labels {
            let (x, y) = px(k);
            let mut st = TextStyle::new(12.0, Anchor::Start, VAlign::Baseline);
            let gap = if recommended { 10.0 } else { 6.0 };
            let spots = [
                ((x + gap, y - gap), Anchor::Start, VAlign::Baseline),
                ((x + gap, y + gap), Anchor::Start, VAlign::Top),
                ((x - gap, y - gap), Anchor::End, VAlign::Baseline),
                ((x - gap, y + gap), Anchor::End, VAlign::Top),
            ];
            let choice = spots.iter().find(|(at, a, v)| {
                st.anchor = *a;
                st.valign = *v;
                let b = st.bounds(text, *at);
                frame.rect.contains_rect(&b) && !taken.iter().any(|t| t.overlaps(&b))
            });
            let (at, a, v) = *choice.unwrap_or(&spots[0]);
            st.anchor = a;
            st.valign = v;
            taken.push(st.bounds(text, at));
            backed_text(&mut svg, at, text, &st);
        }
        Figure::new(svg.finish(), self.size_px.0, self.size_px.1)
    }
}
