//! The one typeface of every figure: DejaVu Sans, embedded (see `assets/DejaVuSans-LICENSE.txt`),
//! so text looks the same on a headless machine and in any SVG viewer that has the font. Its
//! metrics let the layout reserve exactly the room a label needs.

use std::collections::HashMap;
use std::sync::OnceLock;

use skrifa::instance::{LocationRef, Size};
use skrifa::{FontRef, MetadataProvider};

/// The TrueType file, as shipped by the DejaVu project.
pub(crate) const FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// Family name written into the SVG and registered for PNG rendering.
pub(crate) const FAMILY: &str = "DejaVu Sans";

/// Em-relative metrics of the embedded font.
struct Metrics {
    /// Advance width of each character, in em.
    advance: HashMap<char, f64>,
    /// Advance of a character the font lacks, em.
    fallback: f64,
}

/// Height of capitals above the baseline, em: the top of "H" in DejaVu Sans (1493 of 2048
/// units; the font's OS/2 table is version 1, which has no cap-height field).
const CAP_HEIGHT_EM: f64 = 1493.0 / 2048.0;

fn metrics() -> &'static Metrics {
    static METRICS: OnceLock<Metrics> = OnceLock::new();
    METRICS.get_or_init(|| {
        // The bytes are compiled in, so a parse failure is a broken build, not bad input; fall
        // back to typical sans-serif proportions rather than panicking.
        let Ok(font) = FontRef::new(FONT_BYTES) else {
            return Metrics {
                advance: HashMap::new(),
                fallback: 0.6,
            };
        };
        let charmap = font.charmap();
        let glyphs = font.glyph_metrics(Size::unscaled(), LocationRef::default());
        let m = font.metrics(Size::unscaled(), LocationRef::default());
        let em = f64::from(m.units_per_em);
        let advance = charmap
            .mappings()
            .filter_map(|(code, gid)| {
                let c = char::from_u32(code)?;
                Some((c, f64::from(glyphs.advance_width(gid)?) / em))
            })
            .collect();
        Metrics {
            advance,
            fallback: 0.6,
        }
    })
}

/// Width of `text` set at `size` px, in px (advances only; kerning changes it by well under 1 %).
pub(crate) fn text_width(text: &str, size: f64) -> f64 {
    let m = metrics();
    size * text
        .chars()
        .map(|c| m.advance.get(&c).copied().unwrap_or(m.fallback))
        .sum::<f64>()
}

/// Height of capitals at `size` px, in px: what "centred" text is centred on.
pub(crate) fn cap_height(size: f64) -> f64 {
    size * CAP_HEIGHT_EM
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dejavu_sans_metrics() {
        // Read from the font file's head and hmtx tables with a separate table parser: 2048
        // units per em, every digit advances 1303 units, "W" 2025, "i" 569.
        assert!((text_width("0123456789", 2048.0) - 13030.0).abs() < 1e-9);
        assert!((text_width("Wi", 2048.0) - (2025.0 + 569.0)).abs() < 1e-9);
        // A character DejaVu Sans lacks (a CJK ideograph) takes the fallback advance.
        assert!((text_width("\u{4e00}", 10.0) - 6.0).abs() < 1e-9);
    }
}
