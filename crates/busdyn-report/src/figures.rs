//! A figure file: the drawn [`Figure`], the stem its SVG and PNG are written under, a caption
//! and the paper's figure it reproduces, and the data range of each panel (what tests check
//! against the run).

use std::path::{Path, PathBuf};

use busdyn_core::{BusdynError, Result, io};
use busdyn_plot::{Figure, PlotError};

/// The range of the data drawn in one panel, in the panel's y unit.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelRange {
    /// The panel's y-axis label (quantity and unit).
    pub y_label: String,
    /// Smallest finite value drawn (series and horizontal reference lines).
    pub min: f64,
    /// Largest finite value drawn.
    pub max: f64,
}

/// One figure of busdyn's set.
#[derive(Debug, Clone)]
pub struct NamedFigure {
    /// File stem (`tyre_loads`, `fig6a_driver_acceleration_stiffness`): the figure is written
    /// as `stem.svg` and `stem.png`.
    pub stem: String,
    /// One-sentence caption for the report.
    pub caption: String,
    /// The figure of Sekulić et al. (2021) it reproduces (`Fig. 6a`), if any.
    pub paper_figure: Option<&'static str>,
    /// The data range of each panel, top to bottom.
    pub panels: Vec<PanelRange>,
    /// The drawing.
    pub figure: Figure,
}

/// The finite range of several slices together (`None` if nothing is finite).
pub(crate) fn range_of<'a>(values: impl IntoIterator<Item = &'a [f64]>) -> Option<(f64, f64)> {
    let mut r: Option<(f64, f64)> = None;
    for v in values {
        for &x in v.iter().filter(|x| x.is_finite()) {
            r = Some(r.map_or((x, x), |(lo, hi)| (lo.min(x), hi.max(x))));
        }
    }
    r
}

/// A panel's range from its slices and its horizontal reference values.
pub(crate) fn panel_range<'a>(
    y_label: &str,
    series: impl IntoIterator<Item = &'a [f64]>,
    refs: &'a [f64],
) -> PanelRange {
    let (lo, hi) = range_of(series.into_iter().chain([refs])).unwrap_or((f64::NAN, f64::NAN));
    PanelRange {
        y_label: y_label.to_string(),
        min: lo,
        max: hi,
    }
}

/// Write `fig` as `dir/stem.svg` and `dir/stem.png` (the PNG rendered from the SVG), each
/// through the core's safe write path (temporary file, then rename).
pub fn write_figure(fig: &Figure, dir: &Path, stem: &str) -> Result<(PathBuf, PathBuf)> {
    let svg = dir.join(format!("{stem}.svg"));
    let png = dir.join(format!("{stem}.png"));
    io::write_bytes(&svg, fig.svg().as_bytes())?;
    let png_bytes = fig.to_png().map_err(|e| BusdynError::Io {
        action: "render".into(),
        file: png.display().to_string(),
        message: e.to_string(),
        kind: std::io::ErrorKind::Other,
    })?;
    io::write_bytes(&png, &png_bytes)?;
    Ok((svg, png))
}

/// The file formats a figure is written in, by the extension of the path named.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureFormat {
    /// Scalable vector graphics (`.svg`).
    Svg,
    /// A PNG image rendered from the SVG (`.png`).
    Png,
}

/// The format of a figure file named `path`, by its extension (`.svg` or `.png`, any case);
/// any other name is refused with the allowed list, so a figure is written exactly where it
/// was asked for and as what its name says (never `NAME.svg` for `NAME`, nor SVG into `.jpg`).
pub fn figure_format(path: &Path) -> Result<FigureFormat> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("svg") => Ok(FigureFormat::Svg),
        Some(e) if e.eq_ignore_ascii_case("png") => Ok(FigureFormat::Png),
        _ => Err(BusdynError::invalid(
            "figure file",
            path.display(),
            "a file name ending in .svg or .png (the format it is written in)",
        )),
    }
}

/// Write `fig` into exactly the file `path`, as SVG or PNG by its extension
/// ([`figure_format`]), through the core's safe write path.
pub fn write_figure_file(fig: &Figure, path: &Path) -> Result<()> {
    match figure_format(path)? {
        FigureFormat::Svg => io::write_bytes(path, fig.svg().as_bytes()),
        FigureFormat::Png => {
            let bytes = fig.to_png().map_err(|e| BusdynError::Io {
                action: "render".into(),
                file: path.display().to_string(),
                message: e.to_string(),
                kind: std::io::ErrorKind::Other,
            })?;
            io::write_bytes(path, &bytes)
        }
    }
}

/// A figure the plot crate refused, as busdyn's error (same name, value and what is allowed).
pub fn plot_error(e: PlotError) -> BusdynError {
    match e {
        PlotError::Invalid {
            what,
            value,
            allowed,
        } => BusdynError::InvalidValue {
            name: what,
            value,
            allowed,
        },
        PlotError::Render(message) => BusdynError::invalid("figure", "drawing", message),
    }
}

/// A level of a one-at-a-time line as its legend entry: `−25 %`, `0 % (nominal)`.
pub(crate) fn level_label(pct: f64) -> String {
    if pct.abs() < 1e-9 {
        "0 % (nominal)".to_string()
    } else {
        let s = format!("{pct:+.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        format!("{} %", s.replace('-', "\u{2212}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_read_as_per_cent_of_nominal() {
        assert_eq!(level_label(-50.0), "\u{2212}50 %");
        assert_eq!(level_label(25.0), "+25 %");
        assert_eq!(level_label(12.5), "+12.5 %");
        assert_eq!(level_label(0.0), "0 % (nominal)");
        assert_eq!(
            range_of([&[1.0, f64::NAN, -2.0][..], &[5.0][..]]),
            Some((-2.0, 5.0))
        );
    }
}
