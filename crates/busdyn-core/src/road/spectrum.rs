//! Displacement PSD of a road profile in spatial frequency and its ISO 8608 classification
//! (see docs/roads.md, PSD and ISO 8608 class).
//!
//! The PSD is Welch's estimate over the profile (sample rate 1/Δx samples/m, so frequencies in
//! cycles/m and densities in m³): periodic Hann segments of 2^k points, the largest with
//! 2^k ≤ N/4 (at least seven half-overlapping segments), 50 % overlap, linear detrend per
//! segment (road grades). The estimate is averaged in one-third-octave bands centred on
//! n0·2^(k/3), as ISO 8608 reports PSDs, and `log10 G = log10 Gd(n0) − w·log10(n/n0)` is fitted by
//! least squares over the bands inside the fit band: the ISO 8608 class-table band
//! 0.011–2.83 cycles/m (wavelengths 0.35–90 m, the band the class limits refer to), narrowed to
//! what the record resolves — from 4 bins above zero (lower bins carry the detrend and the
//! window's leakage) to 0.8 of the Nyquist frequency 1/(2Δx), and to the −3 dB pass band of
//! any wavelength filter applied to the profile (its stop band is not road roughness). Bands weigh equally, so the fit
//! is not dominated by the many short-wavelength bins. The class is the one whose Gd(n0)
//! limits contain the fitted Gd(n0); the class at the table's fixed w = 2 uses
//! Gd(n0) = geometric mean of G_b·(n_b/n0)² over the bands.

use serde::Serialize;

use super::Profile;
use super::iso8608::{N0, RoadClass};
use crate::error::{BusdynError, Result};
use crate::metrics::psd::{Detrend, WelchConfig, Window, welch};

/// The ISO 8608 class-table band, cycles/m.
pub const ISO8608_FIT_BAND: [f64; 2] = [0.011, 2.83];
/// Fewest one-third-octave bands a fit needs.
pub const MIN_FIT_BANDS: usize = 3;

/// The ISO 8608 fit of a displacement PSD.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Iso8608Fit {
    /// Fitted Gd(n0) at n0 = 0.1 cycles/m, m³.
    pub gd_n0_m3: f64,
    /// Fitted waviness w.
    pub waviness: f64,
    /// Class of the fitted Gd(n0).
    pub class: RoadClass,
    /// Gd(n0) of the fit with w fixed at 2 (the class table's waviness), m³.
    pub gd_n0_w2_m3: f64,
    /// Class of `gd_n0_w2_m3`.
    pub class_w2: RoadClass,
    /// Band actually fitted [n_lo, n_hi], cycles/m.
    pub band_cycles_m: [f64; 2],
    /// Number of one-third-octave bands in the fit.
    pub n_bands: usize,
}

impl Iso8608Fit {
    /// Fitted PSD Gd(n0)·(n/n0)^(−w) at `n` cycles/m, m³.
    pub fn psd(&self, n: f64) -> f64 {
        self.gd_n0_m3 * (n / N0).powf(-self.waviness)
    }
}

/// One ISO 8608 class as a band between two lines Gd·(n/n0)^(−2), for plots.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ClassBand {
    /// The class.
    pub class: RoadClass,
    /// Lower limit of Gd(n0), m³ (`None` for A).
    pub lower_gd_n0_m3: Option<f64>,
    /// Upper limit of Gd(n0), m³ (`None` for H).
    pub upper_gd_n0_m3: Option<f64>,
    /// The lower line at the two ends of the plotted range (`RoadPsd::plot_n_cycles_m`), m³.
    pub lower_m3: Option<[f64; 2]>,
    /// The upper line at the two ends of the plotted range, m³.
    pub upper_m3: Option<[f64; 2]>,
}

/// Lower and upper Gd(n0) limits of a class, m³ (geometric mean ÷2 and ×2; A has no lower and
/// H no upper limit).
pub fn class_limits(c: RoadClass) -> (Option<f64>, Option<f64>) {
    let mean = c.gd_n0();
    (
        (c != RoadClass::A).then_some(mean / 2.0),
        (c != RoadClass::H).then_some(mean * 2.0),
    )
}

/// A road profile's displacement PSD with its ISO 8608 fit and the class bands, for output
/// and plots.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RoadPsd {
    /// Spatial frequencies of the Welch bins (DC dropped), cycles/m.
    pub n_cycles_m: Vec<f64>,
    /// One-sided displacement PSD at each bin, m³ (m²/(cycle/m)).
    pub psd_m3: Vec<f64>,
    /// Centres of the one-third-octave bands averaged, cycles/m.
    pub band_n_cycles_m: Vec<f64>,
    /// Mean PSD in each band, m³.
    pub band_psd_m3: Vec<f64>,
    /// Whether each band lies in the fit band.
    pub band_in_fit: Vec<bool>,
    /// Welch segment length, m.
    pub segment_m: f64,
    /// Number of Welch segments averaged.
    pub segments: usize,
    /// The ISO 8608 fit, `None` when the record resolves too few bands (see `note`).
    pub fit: Option<Iso8608Fit>,
    /// The fitted line at the band centres, m³ (empty without a fit).
    pub fit_psd_m3: Vec<f64>,
    /// Range [n_first, n_last] of `n_cycles_m`, where `class_bands` are evaluated, cycles/m.
    pub plot_n_cycles_m: [f64; 2],
    /// The eight ISO 8608 classes as bands between w = 2 lines.
    pub class_bands: Vec<ClassBand>,
    /// Why there is no fit, if there is none.
    pub note: Option<String>,
}

impl RoadPsd {
    /// PSD and ISO 8608 fit of elevations `elevation_m` (m) sampled every `spacing_m` (m).
    /// Errors for a spacing that is not positive, fewer than 64 points or a non-finite value.
    pub fn of(elevation_m: &[f64], spacing_m: f64) -> Result<Self> {
        Self::of_in_band(elevation_m, spacing_m, None)
    }

    /// PSD and ISO 8608 fit of a profile's in-plane track, the fit kept within the pass band of
    /// the filters applied to it ([`Profile::pass_band_cycles_m`]). Errors as [`RoadPsd::of`]
    /// and for a non-uniform spacing.
    pub fn of_profile(p: &Profile) -> Result<Self> {
        let dx = p.uniform_spacing().ok_or_else(|| {
            BusdynError::invalid(
                format!("PSD of road profile {}", p.source),
                "non-uniform point spacing",
                "a uniformly spaced profile (resample it first)",
            )
        })?;
        Self::of_in_band(&p.elevation_m, dx, p.pass_band_cycles_m)
    }

    /// As [`RoadPsd::of`], with the fit band further narrowed to `pass_band` (cycles/m).
    pub fn of_in_band(
        elevation_m: &[f64],
        spacing_m: f64,
        pass_band: Option<[f64; 2]>,
    ) -> Result<Self> {
        if !(spacing_m.is_finite() && spacing_m > 0.0) {
            return Err(BusdynError::invalid(
                "road PSD point spacing (m)",
                spacing_m,
                "a positive length",
            ));
        }
        let n = elevation_m.len();
        if n < 64 {
            return Err(BusdynError::invalid(
                "road PSD profile",
                format!("{n} points"),
                "at least 64 points (Welch segments of at least 16)",
            ));
        }
        let seg = prev_power_of_two(n / 4).max(16);
        let cfg = WelchConfig {
            window: Window::HannPeriodic,
            segment_len: seg,
            overlap: seg / 2,
            nfft: seg,
            detrend: Detrend::Linear,
        };
        let psd = welch(elevation_m, 1.0 / spacing_m, &cfg)?;
        let segments = cfg.n_segments(n);
        let segment_m = seg as f64 * spacing_m;
        let dn = 1.0 / segment_m;
        let n_bins: Vec<f64> = psd.freq_hz[1..].to_vec();
        let g: Vec<f64> = psd.density[1..].to_vec();

        let [pb_lo, pb_hi] = pass_band.unwrap_or([0.0, f64::INFINITY]);
        let lo = ISO8608_FIT_BAND[0].max(4.0 * dn).max(pb_lo);
        let hi = ISO8608_FIT_BAND[1].min(0.8 * 0.5 / spacing_m).min(pb_hi);
        // Third-octave bands from the first bin to the last.
        let (first, last) = (n_bins[0], *n_bins.last().expect("bins"));
        let k_lo = ((first / N0).log2() * 3.0).round() as i64;
        let k_hi = ((last / N0).log2() * 3.0).round() as i64;
        let (mut bc, mut bg, mut inside) = (Vec::new(), Vec::new(), Vec::new());
        for k in k_lo..=k_hi {
            let centre = N0 * 2f64.powf(k as f64 / 3.0);
            let (e_lo, e_hi) = (
                centre * 2f64.powf(-1.0 / 6.0),
                centre * 2f64.powf(1.0 / 6.0),
            );
            let (sum, cnt) = n_bins
                .iter()
                .zip(&g)
                .filter(|(f, _)| **f >= e_lo && **f < e_hi)
                .fold((0.0, 0usize), |(s, c), (_, v)| (s + v, c + 1));
            if cnt == 0 {
                continue;
            }
            bc.push(centre);
            bg.push(sum / cnt as f64);
            inside.push(e_lo >= lo * (1.0 - 1e-9) && e_hi <= hi * (1.0 + 1e-9));
        }
        let fit_pts: Vec<(f64, f64)> = bc
            .iter()
            .zip(&bg)
            .zip(&inside)
            .filter(|(_, ok)| **ok)
            .map(|((c, v), _)| (*c, *v))
            .collect();
        let (fit, note) = fit_iso8608(&fit_pts);
        let fit_psd_m3 = fit.map_or_else(Vec::new, |f| bc.iter().map(|&c| f.psd(c)).collect());
        let ends = [first, last];
        let line = |gd: Option<f64>| gd.map(|gd| ends.map(|n| gd * (n / N0).powi(-2)));
        let class_bands = RoadClass::ALL
            .iter()
            .map(|&c| {
                let (l, u) = class_limits(c);
                ClassBand {
                    class: c,
                    lower_gd_n0_m3: l,
                    upper_gd_n0_m3: u,
                    lower_m3: line(l),
                    upper_m3: line(u),
                }
            })
            .collect();
        Ok(Self {
            n_cycles_m: n_bins,
            psd_m3: g,
            band_n_cycles_m: bc,
            band_psd_m3: bg,
            band_in_fit: inside,
            segment_m,
            segments,
            fit,
            fit_psd_m3,
            plot_n_cycles_m: ends,
            class_bands,
            note: note.map(|n| {
                format!(
                    "{n} (fit band {lo:.4}-{hi:.3} cycles/m for Welch segments of {segment_m} m)"
                )
            }),
        })
    }
}

/// Least-squares fit over (band centre, mean PSD) points; `None` with the reason when there
/// are too few bands or they span less than a factor 4 in frequency.
impl RoadPsd {
    /// The ISO 8608 fit, or why there is none (too few one-third-octave bands in the fit band,
    /// a zero PSD) as an error.
    pub fn iso8608_fit(&self) -> Result<Iso8608Fit> {
        self.fit.ok_or_else(|| {
            BusdynError::signal(
                "ISO 8608 classification",
                self.note
                    .clone()
                    .unwrap_or_else(|| "no ISO 8608 fit".to_string()),
            )
        })
    }
}

fn fit_iso8608(pts: &[(f64, f64)]) -> (Option<Iso8608Fit>, Option<String>) {
    if pts.len() < MIN_FIT_BANDS {
        return (
            None,
            Some(format!(
                "no ISO 8608 fit: {} one-third-octave band(s) in the fit band, at least \
                 {MIN_FIT_BANDS} needed (a longer profile resolves lower frequencies)",
                pts.len()
            )),
        );
    }
    if pts
        .iter()
        .any(|(_, g)| g.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater))
    {
        return (
            None,
            Some("no ISO 8608 fit: the PSD is zero in a band of the fit band".into()),
        );
    }
    let (n_lo, n_hi) = (pts[0].0, pts[pts.len() - 1].0);
    let xs: Vec<f64> = pts.iter().map(|(n, _)| (n / N0).log10()).collect();
    let ys: Vec<f64> = pts.iter().map(|(_, g)| g.log10()).collect();
    let m = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / m, ys.iter().sum::<f64>() / m);
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let slope = sxy / sxx;
    let gd = 10f64.powf(my - slope * mx);
    // Fixed w = 2: log10 Gd = mean(log10 G + 2·log10(n/n0)).
    let gd2 = 10f64.powf(ys.iter().zip(&xs).map(|(y, x)| y + 2.0 * x).sum::<f64>() / m);
    (
        Some(Iso8608Fit {
            gd_n0_m3: gd,
            waviness: -slope,
            class: RoadClass::classify(gd),
            gd_n0_w2_m3: gd2,
            class_w2: RoadClass::classify(gd2),
            band_cycles_m: [n_lo * 2f64.powf(-1.0 / 6.0), n_hi * 2f64.powf(1.0 / 6.0)],
            n_bands: pts.len(),
        }),
        None,
    )
}

fn prev_power_of_two(n: usize) -> usize {
    if n == 0 {
        0
    } else {
        1 << (usize::BITS - 1 - n.leading_zeros())
    }
}
