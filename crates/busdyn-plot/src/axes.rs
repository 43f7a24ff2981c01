//! Axes: the public [`Axis`] description (label with unit, linear or log10, optional fixed
//! range), how a data range becomes an axis range, the data → pixel mapping, and drawing the
//! frame, ticks, tick labels, grid lines and axis labels shared by every figure kind.

use crate::colour::Colour;
use crate::error::{PlotError, Result};
use crate::font;
use crate::svg::{Anchor, Rect, Stroke, Svg, TextStyle, VAlign};
use crate::ticks::{self, Tick};

/// How values are spaced along an axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Equal steps for equal differences.
    Linear,
    /// Equal steps for equal ratios (decades); every value on it must be positive.
    Log10,
}

/// A value axis: its label (the quantity and its unit, e.g. `frequency f [Hz]`), its scale and,
/// optionally, a fixed range (else the range follows the data).
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub(crate) label: String,
    pub(crate) scale: Scale,
    pub(crate) range: Option<(f64, f64)>,
}

impl Axis {
    /// A linear axis labelled `label` (quantity and unit, e.g. `time t [s]`).
    pub fn linear(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            scale: Scale::Linear,
            range: None,
        }
    }

    /// A log10 axis labelled `label`, with ticks at decades.
    pub fn log10(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            scale: Scale::Log10,
            range: None,
        }
    }

    /// Fix the axis to [lo, hi] in the axis' unit instead of fitting it to the data (data outside
    /// is clipped). Checked when the figure is drawn: finite, lo < hi, positive on a log axis.
    pub fn range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some((lo, hi));
        self
    }

    /// The label as given.
    pub fn label(&self) -> &str {
        &self.label
    }

    /// Linear or log10.
    pub fn scale(&self) -> Scale {
        self.scale
    }

    /// Refuse an empty label: every axis names its quantity and unit.
    pub(crate) fn check_label(&self, which: &str) -> Result<()> {
        if self.label.trim().is_empty() {
            return Err(PlotError::invalid(
                format!("{which} axis label"),
                "\"\"",
                "the quantity and its unit, e.g. \"time t [s]\" or \"DLC [-]\"",
            ));
        }
        Ok(())
    }
}

/// How an axis fitted to data meets the data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Fit {
    /// The axis spans exactly the data (time and frequency axes).
    Exact,
    /// The axis is widened to round ticks (linear) or whole decades (log) enclosing the data.
    Round,
}

/// The range an axis shows: its fixed range if it has one (validated), else `data` (the finite
/// data range, `None` if there is none) fitted as `fit` says. A single value is widened so it
/// sits mid-axis.
pub(crate) fn resolve(
    axis: &Axis,
    which: &str,
    data: Option<(f64, f64)>,
    fit: Fit,
) -> Result<(f64, f64)> {
    let log = axis.scale == Scale::Log10;
    if let Some((lo, hi)) = axis.range {
        let ok = lo.is_finite() && hi.is_finite() && lo < hi && (!log || lo > 0.0);
        if !ok {
            return Err(PlotError::invalid(
                format!("{which} axis range"),
                format!("[{lo}, {hi}]"),
                if log {
                    "finite lo < hi with lo > 0 on a log10 axis"
                } else {
                    "finite lo < hi"
                },
            ));
        }
        return Ok((lo, hi));
    }
    let Some((lo, hi)) = data else {
        return Err(PlotError::invalid(
            format!("{which} axis data"),
            "no finite value",
            "at least one finite value to scale the axis by, or a fixed range (Axis::range)",
        ));
    };
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else if log {
        (lo / 2.0, lo * 2.0)
    } else {
        let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - half, lo + half)
    };
    Ok(match (fit, log) {
        (Fit::Exact, _) => (lo, hi),
        (Fit::Round, false) => ticks::expand_linear(lo, hi, 6),
        (Fit::Round, true) => ticks::expand_log(lo, hi),
    })
}

/// (min, max) of the finite values of `values`, or `None`.
pub(crate) fn finite_range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Union of two optional ranges.
pub(crate) fn union(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match (a, b) {
        (Some(a), Some(b)) => Some((a.0.min(b.0), a.1.max(b.1))),
        (a, None) => a,
        (None, b) => b,
    }
}

/// An axis range laid along a pixel interval: `px0` shows `lo`, `px1` shows `hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Mapped {
    pub lo: f64,
    pub hi: f64,
    pub scale: Scale,
    pub px0: f64,
    pub px1: f64,
}

impl Mapped {
    fn t(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => (v - self.lo) / (self.hi - self.lo),
            Scale::Log10 => (v / self.lo).log10() / (self.hi / self.lo).log10(),
        }
    }

    /// Pixel position of data value `v`.
    pub(crate) fn px(&self, v: f64) -> f64 {
        self.px0 + self.t(v) * (self.px1 - self.px0)
    }

    /// Length in pixels.
    pub(crate) fn len(&self) -> f64 {
        (self.px1 - self.px0).abs()
    }

    /// Ticks for this axis, at most one label per `min_gap` px and none wider than its room.
    pub(crate) fn ticks(&self, min_gap: f64, horizontal: bool) -> Vec<Tick> {
        match self.scale {
            Scale::Log10 => ticks::log_ticks(self.lo, self.hi),
            Scale::Linear => {
                let mut target = ((self.len() / min_gap).floor() as usize).clamp(2, 10);
                loop {
                    let t = ticks::linear_ticks(self.lo, self.hi, target);
                    let labels = t.iter().filter(|t| t.label.is_some()).count().max(1);
                    let room = self.len() / labels as f64;
                    let widest = t
                        .iter()
                        .filter_map(|t| t.label.as_deref())
                        .map(|l| font::text_width(l, TICK_SIZE))
                        .fold(0.0, f64::max);
                    let fits = if horizontal {
                        widest + 12.0 <= room
                    } else {
                        TICK_SIZE * 1.6 <= room
                    };
                    if fits || target <= 2 {
                        return t;
                    }
                    target -= 1;
                }
            }
        }
    }
}

/// Text sizes (px) and spacing shared by every figure.
pub(crate) const TITLE_SIZE: f64 = 18.0;
pub(crate) const LABEL_SIZE: f64 = 14.0;
pub(crate) const TICK_SIZE: f64 = 12.5;
pub(crate) const SMALL_SIZE: f64 = 12.0;
pub(crate) const TICK_LEN: f64 = 5.0;
/// Outer margin of the canvas, px.
pub(crate) const PAD: f64 = 12.0;

/// Height above the plots taken by the title.
pub(crate) fn title_band(title: &str) -> f64 {
    if title.is_empty() {
        PAD
    } else {
        PAD + TITLE_SIZE * 1.7
    }
}

pub(crate) fn draw_title(svg: &mut Svg, title: &str, width: f64) {
    if title.is_empty() {
        return;
    }
    let st = TextStyle::new(TITLE_SIZE, Anchor::Middle, VAlign::Top);
    svg.text((width / 2.0, PAD + 2.0), title, &st);
}

/// Room left of a frame for the y tick labels and the y axis label.
pub(crate) fn left_gutter(y_ticks: &[Tick], with_label: bool) -> f64 {
    let widest = y_ticks
        .iter()
        .filter_map(|t| t.label.as_deref())
        .map(|l| font::text_width(l, TICK_SIZE))
        .fold(0.0, f64::max);
    let label = if with_label {
        LABEL_SIZE * 1.2 + 8.0
    } else {
        0.0
    };
    PAD + label + widest + TICK_LEN + 5.0
}

/// Room below a frame for the x tick labels and the x axis label.
pub(crate) fn bottom_gutter(with_ticks: bool, with_label: bool) -> f64 {
    let ticks = if with_ticks {
        TICK_LEN + 5.0 + TICK_SIZE * 1.2
    } else {
        0.0
    };
    let label = if with_label {
        10.0 + LABEL_SIZE * 1.3
    } else {
        0.0
    };
    ticks + label + if with_label { PAD } else { 6.0 }
}

/// A frame with its two axes: where data is drawn.
pub(crate) struct Frame {
    pub rect: Rect,
    pub x: Mapped,
    pub y: Mapped,
}

impl Frame {
    /// A frame over `rect` showing x in `xr` and y in `yr` (y grows upwards).
    pub(crate) fn new(
        rect: Rect,
        (xs, xr): (Scale, (f64, f64)),
        (ys, yr): (Scale, (f64, f64)),
    ) -> Self {
        Self {
            rect,
            x: Mapped {
                lo: xr.0,
                hi: xr.1,
                scale: xs,
                px0: rect.x,
                px1: rect.right(),
            },
            y: Mapped {
                lo: yr.0,
                hi: yr.1,
                scale: ys,
                px0: rect.bottom(),
                px1: rect.y,
            },
        }
    }

    /// Pixel position of a data point.
    pub(crate) fn px(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (self.x.px(x), self.y.px(y))
    }

    /// Light grid lines at the ticks (lighter still at unlabelled log ticks), under the data.
    pub(crate) fn draw_grid(&self, svg: &mut Svg, xt: &[Tick], yt: &[Tick]) {
        let major = Stroke::solid(Colour::LIGHT_GREY, 1.0);
        let minor = Stroke::solid(Colour::rgb(0xf0, 0xf0, 0xf0), 1.0);
        let r = self.rect;
        for t in xt {
            let x = self.x.px(t.value);
            let s = if t.label.is_some() { &major } else { &minor };
            svg.line((x, r.y), (x, r.bottom()), s);
        }
        for t in yt {
            let y = self.y.px(t.value);
            let s = if t.label.is_some() { &major } else { &minor };
            svg.line((r.x, y), (r.right(), y), s);
        }
    }

    /// The frame, outward ticks and tick labels (x labels only with `x_labels`, y labels only
    /// with `y_labels`).
    pub(crate) fn draw_axes(
        &self,
        svg: &mut Svg,
        xt: &[Tick],
        yt: &[Tick],
        x_labels: bool,
        y_labels: bool,
    ) {
        let r = self.rect;
        let tick = Stroke::solid(Colour::DARK_GREY, 1.0);
        let xs = TextStyle::new(TICK_SIZE, Anchor::Middle, VAlign::Top);
        let ys = TextStyle::new(TICK_SIZE, Anchor::End, VAlign::Centre);
        for t in xt {
            let x = self.x.px(t.value);
            let len = if t.label.is_some() {
                TICK_LEN
            } else {
                TICK_LEN * 0.6
            };
            svg.line((x, r.bottom()), (x, r.bottom() + len), &tick);
            if let (true, Some(l)) = (x_labels, &t.label) {
                svg.text((x, r.bottom() + TICK_LEN + 4.0), l, &xs);
            }
        }
        for t in yt {
            let y = self.y.px(t.value);
            let len = if t.label.is_some() {
                TICK_LEN
            } else {
                TICK_LEN * 0.6
            };
            svg.line((r.x - len, y), (r.x, y), &tick);
            if let (true, Some(l)) = (y_labels, &t.label) {
                svg.text((r.x - TICK_LEN - 4.0, y), l, &ys);
            }
        }
        svg.rect(r, None, Some(&Stroke::solid(Colour::DARK_GREY, 1.0)));
    }

    /// The x axis label centred under the tick labels.
    pub(crate) fn draw_x_label(&self, svg: &mut Svg, label: &str) {
        let st = TextStyle::new(LABEL_SIZE, Anchor::Middle, VAlign::Top);
        let y = self.rect.bottom() + TICK_LEN + 5.0 + TICK_SIZE * 1.2 + 8.0;
        svg.text((self.rect.x + self.rect.w / 2.0, y), label, &st);
    }

    /// The y axis label, reading upwards, `gutter` px left of the frame (its outer edge).
    pub(crate) fn draw_y_label(&self, svg: &mut Svg, label: &str, gutter: f64) {
        let mut st = TextStyle::new(LABEL_SIZE, Anchor::Middle, VAlign::Top);
        st.vertical = true;
        let x = self.rect.x - gutter + PAD;
        svg.text((x, self.rect.y + self.rect.h / 2.0), label, &st);
    }

    /// Whether a data-space point lies within the frame's axis ranges.
    pub(crate) fn shows(&self, (x, y): (f64, f64)) -> bool {
        let inside = |m: &Mapped, v: f64| {
            let (a, b) = (m.lo.min(m.hi), m.lo.max(m.hi));
            v >= a && v <= b
        };
        inside(&self.x, x) && inside(&self.y, y)
    }
}

/// Panels stacked top to bottom under a title, sharing one x axis (tick labels and the x label
/// on the bottom panel only) and aligned on the left.
pub(crate) struct Stack {
    pub frames: Vec<Frame>,
    pub x_ticks: Vec<Tick>,
    pub y_ticks: Vec<Vec<Tick>>,
    /// Width of the left gutter, px (the same for every panel).
    pub left: f64,
}

/// Gap between stacked panels, px.
const PANEL_GAP: f64 = 26.0;

/// Lay out `ys.len()` panels on a `width` × `height` canvas with `title`, x showing `x` and
/// panel k's y showing `ys[k]`.
pub(crate) fn stack(
    (width, height): (f64, f64),
    title: &str,
    x: (Scale, (f64, f64)),
    ys: &[(Scale, (f64, f64))],
) -> Stack {
    let n = ys.len().max(1) as f64;
    let top = title_band(title);
    let bottom = bottom_gutter(true, true);
    let panel_h = ((height - top - bottom - PANEL_GAP * (n - 1.0)) / n).max(40.0);
    let y_maps: Vec<Mapped> = ys
        .iter()
        .enumerate()
        .map(|(k, &(scale, (lo, hi)))| {
            let y0 = top + k as f64 * (panel_h + PANEL_GAP);
            Mapped {
                lo,
                hi,
                scale,
                px0: y0 + panel_h,
                px1: y0,
            }
        })
        .collect();
    let y_ticks: Vec<Vec<Tick>> = y_maps.iter().map(|m| m.ticks(45.0, false)).collect();
    let left = y_ticks
        .iter()
        .map(|t| left_gutter(t, true))
        .fold(0.0, f64::max);
    // Room on the right for half of the last x tick label.
    let right = PAD + 14.0;
    let rect_w = (width - left - right).max(40.0);
    let frames: Vec<Frame> = y_maps
        .iter()
        .map(|m| {
            let rect = Rect {
                x: left,
                y: m.px1,
                w: rect_w,
                h: panel_h,
            };
            Frame::new(rect, x, (m.scale, (m.lo, m.hi)))
        })
        .collect();
    let x_ticks = frames[0].x.ticks(80.0, true);
    Stack {
        frames,
        x_ticks,
        y_ticks,
        left,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mapping_is_linear_or_logarithmic() {
        let lin = Mapped {
            lo: -4.0,
            hi: 8.0,
            scale: Scale::Linear,
            px0: 100.0,
            px1: 400.0,
        };
        assert_eq!(lin.px(2.0), 250.0);
        let log = Mapped {
            lo: 0.1,
            hi: 100.0,
            scale: Scale::Log10,
            px0: 0.0,
            px1: 300.0,
        };
        assert!((log.px(1.0) - 100.0).abs() < 1e-9 && (log.px(10.0) - 200.0).abs() < 1e-9);
    }

    #[test]
    fn ranges_fit_data_or_are_checked() {
        let a = Axis::linear("y [m]");
        assert_eq!(
            resolve(&a, "y", Some((-3.0, 7.0)), Fit::Round).unwrap(),
            (-4.0, 8.0)
        );
        assert_eq!(
            resolve(&a, "y", Some((0.3, 0.3)), Fit::Exact).unwrap().0,
            0.27
        );
        let l = Axis::log10("f [Hz]");
        assert_eq!(
            resolve(&l, "x", Some((0.5, 50.0)), Fit::Round).unwrap(),
            (0.1, 100.0)
        );
        let bad = Axis::log10("f [Hz]").range(0.0, 10.0);
        let e = resolve(&bad, "x", None, Fit::Exact)
            .unwrap_err()
            .to_string();
        assert!(e.contains("x axis range") && e.contains("lo > 0"), "{e}");
        let e = resolve(&a, "y", None, Fit::Exact).unwrap_err().to_string();
        assert!(e.contains("no finite value"), "{e}");
    }
}
