//! SVG → PNG: the figure's own SVG rasterised by resvg, with a font database holding only the
//! embedded DejaVu Sans, so the PNG is the same picture as the SVG on any machine.

use std::sync::{Arc, OnceLock};

use resvg::{tiny_skia, usvg};

use crate::error::{PlotError, Result};
use crate::font::{FAMILY, FONT_BYTES};

/// The font database: the embedded face, answering for `sans-serif` too.
fn fonts() -> Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_data(FONT_BYTES.to_vec());
        db.set_sans_serif_family(FAMILY);
        Arc::new(db)
    })
    .clone()
}

/// Largest PNG side, px: bounds memory (4 bytes a pixel) whatever scale is asked for.
const MAX_SIDE_PX: f32 = 16_384.0;

/// Rasterise `svg` at `scale` PNG pixels per SVG pixel, on white.
pub(crate) fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(PlotError::invalid(
            "PNG scale",
            scale,
            "a positive number of PNG pixels per SVG pixel (1 = same size, 2 = high resolution)",
        ));
    }
    let opt = usvg::Options {
        fontdb: fonts(),
        font_family: FAMILY.to_string(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &opt).map_err(|e| PlotError::Render(e.to_string()))?;
    let size = tree.size();
    let (w, h) = (size.width() * scale, size.height() * scale);
    if w.max(h) > MAX_SIDE_PX {
        return Err(PlotError::invalid(
            "PNG scale",
            scale,
            format!(
                "a scale that keeps the PNG within {MAX_SIDE_PX} px a side (this one: {w:.0} × {h:.0} px)"
            ),
        ));
    }
    let (w, h) = (w.round().max(1.0) as u32, h.round().max(1.0) as u32);
    let mut pixmap = tiny_skia::Pixmap::new(w, h)
        .ok_or_else(|| PlotError::Render(format!("cannot allocate {w} × {h} px")))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| PlotError::Render(e.to_string()))
}
