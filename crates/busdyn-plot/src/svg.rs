//! A small SVG writer: the elements the figures use, with coordinates rounded to 0.01 px so
//! files stay small, and text escaped. Coordinates are pixels from the top-left corner.

use std::fmt::{self, Display, Write};

use crate::colour::Colour;
use crate::font::{self, FAMILY};

/// A number in SVG: at most two decimals, no trailing zeros ("12", "3.5", "-0.25").
pub(crate) struct N(pub f64);

impl Display for N {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = (self.0 * 100.0).round() / 100.0;
        let v = if v == 0.0 { 0.0 } else { v }; // no "-0"
        if v == v.trunc() {
            write!(f, "{}", v as i64)
        } else {
            let s = format!("{v:.2}");
            f.write_str(s.trim_end_matches('0'))
        }
    }
}

/// An axis-aligned rectangle in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rect {
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
}

impl Rect {
    pub(crate) fn right(&self) -> f64 {
        self.x + self.w
    }
    pub(crate) fn bottom(&self) -> f64 {
        self.y + self.h
    }
    pub(crate) fn overlaps(&self, o: &Rect) -> bool {
        self.x < o.right() && o.x < self.right() && self.y < o.bottom() && o.y < self.bottom()
    }
    pub(crate) fn contains_rect(&self, o: &Rect) -> bool {
        o.x >= self.x && o.right() <= self.right() && o.y >= self.y && o.bottom() <= self.bottom()
    }
    pub(crate) fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x && x <= self.right() && y >= self.y && y <= self.bottom()
    }
}

/// How a line is stroked.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Stroke {
    pub colour: Colour,
    pub width: f64,
    /// `stroke-dasharray` in px, empty for a solid line.
    pub dash: &'static [f64],
    pub opacity: f64,
}

impl Stroke {
    pub(crate) fn solid(colour: Colour, width: f64) -> Self {
        Self {
            colour,
            width,
            dash: &[],
            opacity: 1.0,
        }
    }
}

impl Display for Stroke {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            r#"fill="none" stroke="{}" stroke-width="{}""#,
            self.colour,
            N(self.width)
        )?;
        if !self.dash.is_empty() {
            let d: Vec<String> = self.dash.iter().map(|v| N(*v).to_string()).collect();
            write!(f, r#" stroke-dasharray="{}""#, d.join(" "))?;
        }
        if self.opacity < 1.0 {
            write!(f, r#" stroke-opacity="{}""#, N(self.opacity))?;
        }
        Ok(())
    }
}

/// Horizontal placement of text relative to its anchor point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Anchor {
    Start,
    Middle,
    End,
}

/// Vertical placement of text relative to its anchor point (on capital height, so digits and
/// capitals look centred).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum VAlign {
    Top,
    Centre,
    Baseline,
}

/// How a piece of text is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TextStyle {
    pub size: f64,
    pub anchor: Anchor,
    pub valign: VAlign,
    pub colour: Colour,
    /// Rotated 90° counter-clockwise (reads bottom to top), as a vertical axis label.
    pub vertical: bool,
}

impl TextStyle {
    pub(crate) fn new(size: f64, anchor: Anchor, valign: VAlign) -> Self {
        Self {
            size,
            anchor,
            valign,
            colour: Colour::BLACK,
            vertical: false,
        }
    }

    /// The box `text` occupies when drawn at (x, y) (for horizontal text), for layout and
    /// collision checks. Descenders are included below the baseline.
    pub(crate) fn bounds(&self, text: &str, (x, y): (f64, f64)) -> Rect {
        let w = font::text_width(text, self.size);
        let cap = font::cap_height(self.size);
        let descent = 0.24 * self.size;
        let x0 = match self.anchor {
            Anchor::Start => x,
            Anchor::Middle => x - w / 2.0,
            Anchor::End => x - w,
        };
        let top = match self.valign {
            VAlign::Top => y,
            VAlign::Centre => y - cap / 2.0,
            VAlign::Baseline => y - cap,
        };
        Rect {
            x: x0,
            y: top - 0.04 * self.size,
            w,
            h: cap + descent + 0.04 * self.size,
        }
    }
}

/// An SVG document being written.
pub(crate) struct Svg {
    width: f64,
    height: f64,
    defs: String,
    body: String,
    next_id: usize,
}

impl Svg {
    pub(crate) fn new(width: f64, height: f64) -> Self {
        let mut s = Self {
            width,
            height,
            defs: String::new(),
            body: String::new(),
            next_id: 0,
        };
        s.rect(
            Rect {
                x: 0.0,
                y: 0.0,
                w: width,
                h: height,
            },
            Some(Colour::WHITE),
            None,
        );
        s
    }

    /// A document-unique id for a definition.
    fn id(&mut self, prefix: &str) -> String {
        self.next_id += 1;
        format!("{prefix}{}", self.next_id)
    }

    pub(crate) fn rect(&mut self, r: Rect, fill: Option<Colour>, stroke: Option<&Stroke>) {
        let _ = write!(
            self.body,
            r#"<rect x="{}" y="{}" width="{}" height="{}""#,
            N(r.x),
            N(r.y),
            N(r.w),
            N(r.h)
        );
        self.paint(fill, 1.0, stroke);
    }

    /// A filled rectangle with opacity (label backgrounds, bands).
    pub(crate) fn rect_alpha(&mut self, r: Rect, fill: Colour, opacity: f64) {
        let _ = write!(
            self.body,
            r#"<rect x="{}" y="{}" width="{}" height="{}""#,
            N(r.x),
            N(r.y),
            N(r.w),
            N(r.h)
        );
        self.paint(Some(fill), opacity, None);
    }

    fn paint(&mut self, fill: Option<Colour>, opacity: f64, stroke: Option<&Stroke>) {
        match (fill, stroke) {
            (Some(c), None) => {
                let _ = write!(self.body, r#" fill="{c}""#);
            }
            (Some(c), Some(s)) => {
                let st = s.to_string().replacen(r#"fill="none" "#, "", 1);
                let _ = write!(self.body, r#" fill="{c}" {st}"#);
            }
            (None, Some(s)) => {
                let _ = write!(self.body, " {s}");
            }
            (None, None) => self.body.push_str(r#" fill="none""#),
        }
        if opacity < 1.0 {
            let _ = write!(self.body, r#" fill-opacity="{}""#, N(opacity));
        }
        self.body.push_str("/>\n");
    }

    /// A polyline through `points` (at least two).
    pub(crate) fn polyline(&mut self, points: &[(f64, f64)], stroke: &Stroke) {
        if points.len() < 2 {
            return;
        }
        let _ = write!(
            self.body,
            r#"<path d="{}" {stroke}"#,
            path_data(points, false)
        );
        self.body.push_str(r#" stroke-linejoin="round"/>"#);
        self.body.push('\n');
    }

    /// A closed, filled polygon.
    pub(crate) fn polygon(&mut self, points: &[(f64, f64)], fill: Colour, opacity: f64) {
        if points.len() < 3 {
            return;
        }
        let _ = write!(self.body, r#"<path d="{}""#, path_data(points, true));
        self.paint(Some(fill), opacity, None);
    }

    pub(crate) fn line(&mut self, a: (f64, f64), b: (f64, f64), stroke: &Stroke) {
        self.polyline(&[a, b], stroke);
    }

    pub(crate) fn circle(
        &mut self,
        (x, y): (f64, f64),
        r: f64,
        fill: Option<Colour>,
        stroke: Option<&Stroke>,
    ) {
        let _ = write!(
            self.body,
            r#"<circle cx="{}" cy="{}" r="{}""#,
            N(x),
            N(y),
            N(r)
        );
        self.paint(fill, 1.0, stroke);
    }

    pub(crate) fn text(&mut self, (x, y): (f64, f64), text: &str, st: &TextStyle) {
        let cap = font::cap_height(st.size);
        // The shift from the anchor to the baseline, across the text line (before rotation).
        let shift = match st.valign {
            VAlign::Top => cap,
            VAlign::Centre => cap / 2.0,
            VAlign::Baseline => 0.0,
        };
        let (bx, by) = if st.vertical {
            (x + shift, y)
        } else {
            (x, y + shift)
        };
        let _ = write!(
            self.body,
            r#"<text x="{}" y="{}" font-size="{}""#,
            N(bx),
            N(by),
            N(st.size)
        );
        match st.anchor {
            Anchor::Start => {}
            Anchor::Middle => self.body.push_str(r#" text-anchor="middle""#),
            Anchor::End => self.body.push_str(r#" text-anchor="end""#),
        }
        if st.colour != Colour::BLACK {
            let _ = write!(self.body, r#" fill="{}""#, st.colour);
        }
        if st.vertical {
            let _ = write!(self.body, r#" transform="rotate(-90 {} {})""#, N(bx), N(by));
        }
        let _ = writeln!(self.body, ">{}</text>", escape(text));
    }

    /// Start a group whose content is clipped to `r`; close it with [`Svg::end_group`].
    pub(crate) fn begin_clip(&mut self, r: Rect) {
        let id = self.id("clip");
        let _ = writeln!(
            self.defs,
            r#"<clipPath id="{id}"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath>"#,
            N(r.x),
            N(r.y),
            N(r.w),
            N(r.h)
        );
        let _ = writeln!(self.body, r#"<g clip-path="url(#{id})">"#);
    }

    pub(crate) fn end_group(&mut self) {
        self.body.push_str("</g>\n");
    }

    /// A vertical colour gradient from `stops[0]` at the bottom of `r` to the last at the top.
    pub(crate) fn gradient_rect(&mut self, r: Rect, stops: &[Colour]) {
        let id = self.id("grad");
        let _ = write!(
            self.defs,
            r#"<linearGradient id="{id}" x1="0" y1="1" x2="0" y2="0">"#
        );
        let last = (stops.len().max(2) - 1) as f64;
        for (k, c) in stops.iter().enumerate() {
            let _ = write!(
                self.defs,
                r#"<stop offset="{}" stop-color="{c}"/>"#,
                N(k as f64 / last)
            );
        }
        self.defs.push_str("</linearGradient>\n");
        let _ = writeln!(
            self.body,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="url(#{id})"/>"#,
            N(r.x),
            N(r.y),
            N(r.w),
            N(r.h)
        );
    }

    /// A raster image (a `data:` URI) stretched over `r`, smoothed when scaled.
    pub(crate) fn image(&mut self, r: Rect, data_uri: &str) {
        let _ = writeln!(
            self.body,
            r#"<image x="{}" y="{}" width="{}" height="{}" preserveAspectRatio="none" href="{data_uri}"/>"#,
            N(r.x),
            N(r.y),
            N(r.w),
            N(r.h)
        );
    }

    /// The finished document.
    pub(crate) fn finish(self) -> String {
        let mut out = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="{FAMILY}, sans-serif">"#,
            w = N(self.width),
            h = N(self.height),
        );
        out.push('\n');
        if !self.defs.is_empty() {
            out.push_str("<defs>\n");
            out.push_str(&self.defs);
            out.push_str("</defs>\n");
        }
        out.push_str(&self.body);
        out.push_str("</svg>\n");
        out
    }
}

fn path_data(points: &[(f64, f64)], close: bool) -> String {
    let mut d = String::with_capacity(points.len() * 14);
    for (k, (x, y)) in points.iter().enumerate() {
        let _ = write!(d, "{}{} {}", if k == 0 { "M" } else { "L" }, N(*x), N(*y));
    }
    if close {
        d.push('Z');
    }
    d
}

/// Text with the five XML special characters escaped.
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        let s = |v: f64| N(v).to_string();
        assert_eq!(s(12.0), "12");
        assert_eq!(s(3.5), "3.5");
        assert_eq!(s(-0.251), "-0.25");
        assert_eq!(s(-0.001), "0");
        assert_eq!(s(1.005e3), "1005");
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(
            escape(r#"a<b & "c">'"#),
            "a&lt;b &amp; &quot;c&quot;&gt;&apos;"
        );
    }
}
