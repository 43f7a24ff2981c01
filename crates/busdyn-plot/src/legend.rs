//! Legends: a key per entry (line sample, marker or swatch) and its name, in a box placed in the
//! frame corner that hides the fewest data points.

use crate::axes::SMALL_SIZE;
use crate::colour::Colour;
use crate::font;
use crate::svg::{Anchor, Rect, Stroke, Svg, TextStyle, VAlign};

/// What an entry's key looks like.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Key {
    /// A short line in the series' colour and dash.
    Line(Stroke),
    /// A filled dot (radius px), optionally with a ring in a second colour.
    Marker {
        fill: Colour,
        radius: f64,
        ring: Option<Colour>,
    },
    /// A line through a dot (a joined set of points).
    LineMarker(Stroke, Colour),
}

/// One legend row.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Entry {
    pub key: Key,
    pub name: String,
}

const KEY_W: f64 = 30.0;
const ROW_H: f64 = SMALL_SIZE * 1.55;
const INSET: f64 = 8.0;

/// Draw `entries` inside `frame`, in the corner (upper right, upper left, lower right, lower
/// left, in that order of preference) covering the fewest of `points` (px), on a translucent
/// white box so lines underneath stay visible but do not cross the text.
pub(crate) fn draw(svg: &mut Svg, frame: Rect, entries: &[Entry], points: &[(f64, f64)]) {
    if entries.is_empty() {
        return;
    }
    let text_w = entries
        .iter()
        .map(|e| font::text_width(&e.name, SMALL_SIZE))
        .fold(0.0, f64::max);
    let w = 8.0 + KEY_W + 6.0 + text_w + 8.0;
    let h = 6.0 + ROW_H * entries.len() as f64 + 2.0;
    let corners = [
        (frame.right() - INSET - w, frame.y + INSET),
        (frame.x + INSET, frame.y + INSET),
        (frame.right() - INSET - w, frame.bottom() - INSET - h),
        (frame.x + INSET, frame.bottom() - INSET - h),
    ];
    let boxes = corners.map(|(x, y)| Rect { x, y, w, h });
    let hidden = |b: &Rect| points.iter().filter(|p| b.contains(**p)).count();
    let best = boxes
        .iter()
        .min_by_key(|b| hidden(b))
        .copied()
        .unwrap_or(boxes[0]);
    svg.rect_alpha(best, Colour::WHITE, 0.88);
    svg.rect(best, None, Some(&Stroke::solid(Colour::LIGHT_GREY, 1.0)));
    let st = TextStyle::new(SMALL_SIZE, Anchor::Start, VAlign::Centre);
    for (k, e) in entries.iter().enumerate() {
        let y = best.y + 6.0 + ROW_H * (k as f64 + 0.5);
        let (x0, x1) = (best.x + 8.0, best.x + 8.0 + KEY_W);
        match &e.key {
            Key::Line(s) => svg.line((x0, y), (x1, y), s),
            Key::Marker { fill, radius, ring } => {
                let ring = ring.map(|c| Stroke::solid(c, 1.5));
                svg.circle(((x0 + x1) / 2.0, y), *radius, Some(*fill), ring.as_ref());
            }
            Key::LineMarker(s, c) => {
                svg.line((x0, y), (x1, y), s);
                svg.circle(((x0 + x1) / 2.0, y), 3.5, Some(*c), None);
            }
        }
        svg.text((x1 + 6.0, y), &e.name, &st);
    }
}
