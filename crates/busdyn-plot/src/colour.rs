//! Colours: viridis for maps (perceptually uniform and readable in grey print, from the
//! `colorous` port of matplotlib's map), the Okabe–Ito palette for lines and points (Okabe &
//! Ito 2008, *Color Universal Design*: distinguishable with every common colour-vision
//! deficiency), and dash patterns so lines stay apart in grey print too. See docs/plots.md.

use std::fmt;

/// An opaque sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Colour {
    /// Red, 0–255.
    pub r: u8,
    /// Green, 0–255.
    pub g: u8,
    /// Blue, 0–255.
    pub b: u8,
}

impl Colour {
    /// A colour from its three 8-bit channels.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Self { r, g, b }
    }
    /// Black.
    pub const BLACK: Self = Self::rgb(0, 0, 0);
    /// White.
    pub const WHITE: Self = Self::rgb(255, 255, 255);
    /// Neutral grey for secondary marks (all designs of a scatter, reference lines).
    pub const GREY: Self = Self::rgb(0x99, 0x99, 0x99);
    /// Dark grey for axes text and frames that should not compete with the data.
    pub const DARK_GREY: Self = Self::rgb(0x44, 0x44, 0x44);
    /// Light grey for grid lines.
    pub const LIGHT_GREY: Self = Self::rgb(0xe3, 0xe3, 0xe3);
}

impl fmt::Display for Colour {
    /// `#rrggbb`, as SVG wants it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }
}

/// Viridis at `t` in [0, 1] (0 dark purple, 1 yellow); `t` outside is clamped.
pub fn viridis(t: f64) -> Colour {
    let c = colorous::VIRIDIS.eval_continuous(t.clamp(0.0, 1.0));
    Colour::rgb(c.r, c.g, c.b)
}

/// The Okabe–Ito palette in the order lines take it. Black is last but one and yellow last:
/// yellow is hard to see as a thin line on white.
pub const OKABE_ITO: [Colour; 8] = [
    Colour::rgb(0x00, 0x72, 0xb2), // blue
    Colour::rgb(0xd5, 0x5e, 0x00), // vermillion
    Colour::rgb(0x00, 0x9e, 0x73), // bluish green
    Colour::rgb(0xcc, 0x79, 0xa7), // reddish purple
    Colour::rgb(0xe6, 0x9f, 0x00), // orange
    Colour::rgb(0x56, 0xb4, 0xe9), // sky blue
    Colour::rgb(0x00, 0x00, 0x00), // black
    Colour::rgb(0xf0, 0xe4, 0x42), // yellow
];

/// Line colours cycle through the first seven Okabe–Ito colours.
const LINE_COLOURS: usize = 7;

/// Dash patterns for lines (px, on/off): solid, dashed, dotted, dash-dot, long dash. Five
/// patterns, so the paper's five levels of a one-at-a-time line (Figs. 6-11) each have their
/// own, against seven colours (coprime) give 35 distinct looks before one repeats.
pub const DASHES: [&[f64]; 5] = [
    &[],
    &[7.0, 4.0],
    &[1.5, 3.0],
    &[8.0, 3.0, 1.5, 3.0],
    &[14.0, 4.0],
];

/// Colour of the `k`-th line of a chart.
pub fn line_colour(k: usize) -> Colour {
    OKABE_ITO[k % LINE_COLOURS]
}

/// Dash pattern of the `k`-th line of a chart (`&[]` is solid).
pub fn line_dash(k: usize) -> &'static [f64] {
    DASHES[k % DASHES.len()]
}

/// `c` mixed with white: `amount` 0 keeps `c`, 1 gives white (light band fills).
pub fn tint(c: Colour, amount: f64) -> Colour {
    let a = amount.clamp(0.0, 1.0);
    let mix = |v: u8| (f64::from(v) + a * (255.0 - f64::from(v))).round() as u8;
    Colour::rgb(mix(c.r), mix(c.g), mix(c.b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_match_matplotlib() {
        // matplotlib's viridis: #440154 at 0, #fde725 at 1 (its _viridis_data ends; colorous
        // interpolates the published table, so allow one count of rounding).
        let close = |a: Colour, b: Colour| {
            (i16::from(a.r) - i16::from(b.r)).abs() <= 1
                && (i16::from(a.g) - i16::from(b.g)).abs() <= 1
                && (i16::from(a.b) - i16::from(b.b)).abs() <= 1
        };
        assert!(
            close(viridis(0.0), Colour::rgb(0x44, 0x01, 0x54)),
            "{}",
            viridis(0.0)
        );
        assert!(
            close(viridis(1.0), Colour::rgb(0xfd, 0xe7, 0x25)),
            "{}",
            viridis(1.0)
        );
        assert_eq!(viridis(-1.0), viridis(0.0));
    }

    #[test]
    fn line_styles_differ_for_neighbours_and_repeat_after_35() {
        for k in 0..34 {
            assert!(line_colour(k) != line_colour(k + 1) && line_dash(k) != line_dash(k + 1));
        }
        let looks: std::collections::HashSet<(Colour, usize)> = (0..35)
            .map(|k| (line_colour(k), k % DASHES.len()))
            .collect();
        assert_eq!(looks.len(), 35);
        // The five levels of a one-at-a-time line all differ in dash as well as colour.
        let dashes: std::collections::HashSet<String> =
            (0..5).map(|k| format!("{:?}", line_dash(k))).collect();
        assert_eq!(dashes.len(), 5);
        assert_eq!(Colour::rgb(0, 0x72, 0xb2).to_string(), "#0072b2");
        assert_eq!(tint(Colour::BLACK, 0.5), Colour::rgb(128, 128, 128));
    }
}
