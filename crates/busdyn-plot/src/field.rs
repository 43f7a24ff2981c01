//! A scalar field on a rectilinear grid, as the heat map takes it: checked, turned ascending,
//! bilinearly interpolated, refined for contouring and sampled into the raster that is drawn.

use base64::Engine;

use crate::colour;
use crate::error::{PlotError, Result};

/// Values z on the grid x × y: `z[i * y.len() + j]` is the value at (`x[i]`, `y[j]`) (row-major
/// over x, i.e. a numpy array of shape (len(x), len(y))). NaN marks a missing value (a failed
/// case), drawn blank.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field<'a> {
    /// Coordinates along the horizontal axis, strictly increasing or strictly decreasing.
    pub x: &'a [f64],
    /// Coordinates along the vertical axis, strictly increasing or strictly decreasing.
    pub y: &'a [f64],
    /// The values, `x.len() * y.len()` of them, `z[i * y.len() + j]` at (`x[i]`, `y[j]`).
    pub z: &'a [f64],
}

/// Node values on a rectilinear grid with ascending axes, `z[i][j]` at (`x[i]`, `y[j]`).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Grid {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<Vec<f64>>,
}

/// Axes with fewer points than this are refined onto [`FINE`] points for contouring, so iso-lines
/// follow the bilinear surface rather than cutting straight across coarse cells.
const SMALL_AXIS: usize = 100;
const FINE: usize = 200;
/// Larger axes are resampled down to this for contouring: more nodes than pixels add nothing.
const MAX_NODES: usize = 250;

impl Grid {
    /// Check `f` (`what` names it in errors) and return it with both axes ascending (a sweep may
    /// list its values high to low; the picture is the same).
    pub(crate) fn from_field(f: &Field, what: &str) -> Result<Self> {
        let (nx, ny) = (f.x.len(), f.y.len());
        if nx < 2 || ny < 2 {
            return Err(PlotError::invalid(
                format!("{what} grid"),
                format!("{nx} × {ny} points"),
                "at least 2 × 2 points (x.len() × y.len())",
            ));
        }
        if f.z.len() != nx * ny {
            return Err(PlotError::invalid(
                format!("{what} z"),
                format!("{} values", f.z.len()),
                format!("x.len() × y.len() = {nx} × {ny} = {} values", nx * ny),
            ));
        }
        check_axis(&format!("{what} x"), f.x)?;
        check_axis(&format!("{what} y"), f.y)?;
        if let Some(k) = f.z.iter().position(|v| v.is_infinite()) {
            return Err(PlotError::invalid(
                format!("{what} z[{k}] (x = {}, y = {})", f.x[k / ny], f.y[k % ny]),
                f.z[k],
                "a finite value, or NaN for a missing one",
            ));
        }
        let mut g = Grid {
            x: f.x.to_vec(),
            y: f.y.to_vec(),
            z: f.z.chunks(ny).map(<[f64]>::to_vec).collect(),
        };
        if g.x[0] > g.x[1] {
            g.x.reverse();
            g.z.reverse();
        }
        if g.y[0] > g.y[1] {
            g.y.reverse();
            g.z.iter_mut().for_each(|col| col.reverse());
        }
        Ok(g)
    }

    /// The grid contours are traced on: small axes refined, huge axes coarsened, the rest as
    /// computed; values by bilinear interpolation.
    pub(crate) fn for_contours(&self) -> Self {
        let target = |v: &[f64]| match v.len() {
            n if n < SMALL_AXIS => linspace(v[0], v[n - 1], FINE),
            n if n > MAX_NODES => linspace(v[0], v[n - 1], MAX_NODES),
            _ => v.to_vec(),
        };
        let (x, y) = (target(&self.x), target(&self.y));
        if x == self.x && y == self.y {
            return self.clone();
        }
        let z = x
            .iter()
            .map(|&xv| y.iter().map(|&yv| self.bilinear(xv, yv)).collect())
            .collect();
        Self { x, y, z }
    }

    /// (min, max) of the finite values, or `None` when there are none. A spread at rounding
    /// level (interpolating a constant field) is reported as constant, so it gets no contours.
    pub(crate) fn finite_range(&self) -> Option<(f64, f64)> {
        let (lo, hi) = crate::axes::finite_range(self.z.iter().flatten().copied())?;
        let rounding = 1e-12 * lo.abs().max(hi.abs());
        Some(if hi - lo <= rounding {
            (lo, lo)
        } else {
            (lo, hi)
        })
    }

    /// Bilinear interpolation at (xv, yv); NaN when a corner that carries weight is NaN, so cells
    /// touching a failed point are blank but points on a grid line stay exact.
    pub(crate) fn bilinear(&self, xv: f64, yv: f64) -> f64 {
        let ((i, fx), (j, fy)) = (locate(&self.x, xv), locate(&self.y, yv));
        let z = |di: usize, dj: usize| self.z[i + di][j + dj];
        let bottom = lerp(z(0, 0), z(1, 0), fx);
        let top = lerp(z(0, 1), z(1, 1), fx);
        lerp(bottom, top, fy)
    }

    /// The field sampled at the centres of a `w` × `h` pixel raster over the grid's extent (row
    /// 0 at the top, highest y), coloured by viridis over `range` in 255 steps, NaN transparent,
    /// as a PNG `data:` URI for an SVG `<image>`.
    pub(crate) fn raster_png(&self, w: usize, h: usize, range: (f64, f64)) -> Result<String> {
        let (x0, x1) = (self.x[0], self.x[self.x.len() - 1]);
        let (y0, y1) = (self.y[0], self.y[self.y.len() - 1]);
        let mut index = Vec::with_capacity(w * h);
        for r in 0..h {
            let yv = y1 - (r as f64 + 0.5) / h as f64 * (y1 - y0);
            for c in 0..w {
                let xv = x0 + (c as f64 + 0.5) / w as f64 * (x1 - x0);
                index.push(colour_index(self.bilinear(xv, yv), range));
            }
        }
        let png = indexed_png(w as u32, h as u32, &index)?;
        Ok(format!(
            "data:image/png;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(png)
        ))
    }
}

/// Colours of the raster: indices 0…254 are viridis steps, 255 is transparent (NaN).
pub(crate) const STEPS: usize = 255;
const TRANSPARENT: u8 = 255;

/// Palette index of `v` on `range` (lo < hi).
pub(crate) fn colour_index(v: f64, (lo, hi): (f64, f64)) -> u8 {
    if v.is_nan() {
        return TRANSPARENT;
    }
    let q = ((v - lo) / (hi - lo) * STEPS as f64).floor();
    q.clamp(0.0, (STEPS - 1) as f64) as u8
}

/// The colour of palette index `k` (the middle of its step).
pub(crate) fn step_colour(k: usize) -> colour::Colour {
    colour::viridis((k as f64 + 0.5) / STEPS as f64)
}

/// An 8-bit indexed PNG with the viridis palette and a transparent last entry: a smooth field
/// compresses to a few kB.
fn indexed_png(w: u32, h: u32, index: &[u8]) -> Result<Vec<u8>> {
    let mut palette = Vec::with_capacity(3 * 256);
    for k in 0..STEPS {
        let c = step_colour(k);
        palette.extend([c.r, c.g, c.b]);
    }
    palette.extend([255, 255, 255]);
    let mut alpha = vec![255u8; STEPS];
    alpha.push(0);
    let mut out = Vec::new();
    let err = |e: png::EncodingError| PlotError::Render(format!("heat-map raster: {e}"));
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Indexed);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_palette(palette);
        enc.set_trns(alpha);
        enc.set_compression(png::Compression::High);
        let mut writer = enc.write_header().map_err(err)?;
        writer.write_image_data(index).map_err(err)?;
        writer.finish().map_err(err)?;
    }
    Ok(out)
}

fn check_axis(what: &str, v: &[f64]) -> Result<()> {
    let finite = v.iter().all(|a| a.is_finite());
    let up = v.windows(2).all(|w| w[1] > w[0]);
    let down = v.windows(2).all(|w| w[1] < w[0]);
    if finite && (up || down) {
        Ok(())
    } else {
        Err(PlotError::invalid(
            what,
            format!("{v:?}"),
            "finite, strictly increasing (or strictly decreasing) coordinates",
        ))
    }
}

pub(crate) fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
        .collect()
}

/// Index `k` of the interval [v[k], v[k+1]] holding `t`, and the fraction of the way along it.
fn locate(v: &[f64], t: f64) -> (usize, f64) {
    let k = v
        .partition_point(|&a| a <= t)
        .saturating_sub(1)
        .min(v.len() - 2);
    let f = ((t - v[k]) / (v[k + 1] - v[k])).clamp(0.0, 1.0);
    (k, f)
}

/// Linear interpolation that ignores the end with zero weight (NaN · 0 would be NaN).
fn lerp(a: f64, b: f64, t: f64) -> f64 {
    match t {
        0.0 => a,
        1.0 => b,
        _ => a + t * (b - a),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field<'a>(x: &'a [f64], y: &'a [f64], z: &'a [f64]) -> Result<Grid> {
        Grid::from_field(&Field { x, y, z }, "heat map")
    }

    #[test]
    fn bilinear_refinement_keeps_nodes_and_blanks_nan() {
        // z = 2x + y/10 is bilinear, so interpolation must reproduce it exactly.
        let g = field(
            &[0.0, 1.0, 2.0],
            &[0.0, 10.0],
            &[0.0, 1.0, 2.0, 3.0, 4.0, f64::NAN],
        )
        .unwrap();
        assert_eq!(g.bilinear(0.5, 5.0), 1.5);
        assert_eq!(g.bilinear(1.0, 10.0), 3.0);
        assert!(
            g.bilinear(1.5, 5.0).is_nan(),
            "a cell with a NaN corner is blank"
        );
        let f = g.for_contours();
        assert_eq!((f.x.len(), f.y.len()), (FINE, FINE));
        assert_eq!((f.z[0][0], f.z[0][FINE - 1]), (0.0, 1.0));
        assert_eq!(
            f.z[FINE - 1][0],
            4.0,
            "exact on the edge next to the NaN point"
        );
        assert!(f.z[FINE - 1][FINE - 1].is_nan() && f.z[FINE - 2][FINE / 2].is_nan());
        assert_eq!(f.finite_range(), Some((0.0, 4.0)));
    }

    #[test]
    fn decreasing_axes_are_flipped_with_their_values() {
        let z = [21.0, 20.0, 11.0, 10.0, 1.0, 0.0];
        let g = field(&[2.0, 1.0, 0.0], &[10.0, 0.0], &z).unwrap();
        assert_eq!(
            (g.x.clone(), g.y.clone()),
            (vec![0.0, 1.0, 2.0], vec![0.0, 10.0])
        );
        assert_eq!(
            g.z,
            vec![vec![0.0, 1.0], vec![10.0, 11.0], vec![20.0, 21.0]]
        );
    }

    #[test]
    fn shape_errors_are_reported() {
        let msg = |r: Result<Grid>| r.unwrap_err().to_string();
        let m = msg(field(&[0.0, 1.0, 2.0], &[0.0, 1.0], &[0.0; 4]));
        assert!(m.contains("4 values") && m.contains("3 × 2 = 6"), "{m}");
        let m = msg(field(&[0.0], &[0.0, 1.0], &[0.0; 2]));
        assert!(m.contains("at least 2 × 2"), "{m}");
        let m = msg(field(&[0.0, 2.0, 1.0], &[0.0, 1.0], &[0.0; 6]));
        assert!(
            m.contains("heat map x") && m.contains("strictly increasing"),
            "{m}"
        );
        let m = msg(field(&[0.0, f64::NAN], &[0.0, 1.0], &[0.0; 4]));
        assert!(m.contains("heat map x"), "{m}");
        let m = msg(field(
            &[0.0, 1.0],
            &[5.0, 6.0],
            &[0.0, 0.0, f64::INFINITY, 0.0],
        ));
        assert!(
            m.contains("z[2] (x = 1, y = 5)") && m.contains("inf"),
            "{m}"
        );
    }

    #[test]
    fn colour_steps_cover_the_range() {
        assert_eq!(colour_index(0.0, (0.0, 1.0)), 0);
        assert_eq!(colour_index(1.0, (0.0, 1.0)), 254);
        assert_eq!(colour_index(0.5, (0.0, 1.0)), 127);
        assert_eq!(colour_index(f64::NAN, (0.0, 1.0)), TRANSPARENT);
    }
}
