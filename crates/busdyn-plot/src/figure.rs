//! A finished figure: the SVG document and its size, with the PNG made from that SVG.

use crate::error::Result;
use crate::render;

/// A drawn figure. Make one with a chart's `draw()` ([`crate::HeatMap::draw`],
/// [`crate::LineChart::draw`], [`crate::Scatter::draw`], [`crate::BarChart::draw`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    svg: String,
    width_px: u32,
    height_px: u32,
}

impl Figure {
    pub(crate) fn new(svg: String, width_px: u32, height_px: u32) -> Self {
        Self {
            svg,
            width_px,
            height_px,
        }
    }

    /// The figure as an SVG document (UTF-8 text; 1 user unit = 1 px).
    pub fn to_svg(&self) -> String {
        self.svg.clone()
    }

    /// The SVG document, borrowed.
    pub fn svg(&self) -> &str {
        &self.svg
    }

    /// Size of the figure, (width, height) in px.
    pub fn size_px(&self) -> (u32, u32) {
        (self.width_px, self.height_px)
    }

    /// The figure as a PNG of [`Figure::size_px`], rendered from [`Figure::to_svg`] (so both
    /// show the same picture). Errors: [`crate::PlotError::Render`] if rendering fails.
    pub fn to_png(&self) -> Result<Vec<u8>> {
        render::svg_to_png(&self.svg, 1.0)
    }

    /// The PNG at `scale` pixels per figure pixel (2 for print or high-density screens).
    /// Errors: [`crate::PlotError::Invalid`] for a scale that is not positive or gives more
    /// than 16 384 px a side.
    pub fn to_png_scaled(&self, scale: f32) -> Result<Vec<u8>> {
        render::svg_to_png(&self.svg, scale)
    }
}
