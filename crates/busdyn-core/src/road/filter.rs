//! Wavelength filters for road profiles (see docs/roads.md, Filters), as ProVAL and the paper
//! apply them: centred moving averages (low-, high- and band-pass; a box of base length B has
//! the real, zero-phase response `sin(πB/λ)/(πB/λ)` and the base length is set equal to the
//! cut-off wavelength), zero-phase Butterworth filters, the IRI 250 mm moving average and a
//! tyre-footprint (enveloping) filter.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::Profile;
use super::butterworth::{self, Pass};
use crate::error::{BusdynError, Result};
use crate::metrics::SosFilter;

/// Base length of the IRI pre-filter (ASTM E1926), m.
pub const IRI_MOVING_AVERAGE_M: f64 = 0.25;

/// Centred moving average of base length `base_m` over uniformly or non-uniformly spaced points.
/// The window is the points within ±B/2 of each point; near the ends it shrinks symmetrically so
/// that it stays centred (zero phase) — the ends are therefore smoothed less.
pub fn moving_average(x: &[f64], z: &[f64], base_m: f64) -> Vec<f64> {
    let n = z.len();
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0);
    for &v in z {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + v);
    }
    // A relative slack keeps points exactly B/2 away inside the window despite round-off.
    let half = 0.5 * base_m * (1.0 + 1e-9);
    let (mut lo, mut hi) = (0usize, 0usize);
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        while x[i] - x[lo] > half {
            lo += 1;
        }
        hi = hi.max(i);
        while hi + 1 < n && x[hi + 1] - x[i] <= half {
            hi += 1;
        }
        // Symmetric in index count so the window stays centred at the ends.
        let k = (i - lo).min(hi - i);
        let (a, b) = (i - k, i + k);
        out.push((prefix[b + 1] - prefix[a]) / (b - a + 1) as f64);
    }
    out
}

/// The moving-average band-pass: keep wavelengths between `short_m` and `long_m`.
/// Low-pass with base `short_m`, then subtract a moving average of base `long_m` of that.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MovingAverageBandPass {
    /// Short-wavelength cut-off (base length of the smoothing average), m.
    pub short_m: f64,
    /// Long-wavelength cut-off (base length of the trend average), m.
    pub long_m: f64,
}

impl MovingAverageBandPass {
    /// The paper's band: 0.74–44.44 m. At 80 km/h (λ = V/f) that is 30 Hz down to 0.5 Hz; the
    /// paper states 1–30 Hz (1 Hz would be 22.2 m); see docs/excitation.md, "Moving-average
    /// band-pass".
    pub const PAPER: Self = Self {
        short_m: 0.74,
        long_m: 44.44,
    };

    /// The band that passes `f_lo_hz..f_hi_hz` at `speed_m_s`.
    pub fn for_frequencies(speed_m_s: f64, f_lo_hz: f64, f_hi_hz: f64) -> Self {
        Self {
            short_m: speed_m_s / f_hi_hz,
            long_m: speed_m_s / f_lo_hz,
        }
    }

    /// Check the cut-offs against each other and against the profile spacing and length.
    pub fn validate(&self, p: &Profile) -> Result<()> {
        let dx = p.mean_spacing();
        if !(self.short_m.is_finite() && self.short_m > 0.0) {
            return Err(BusdynError::invalid(
                "band-pass short wavelength (m)",
                self.short_m,
                "a positive length",
            ));
        }
        if !(self.long_m.is_finite() && self.long_m > self.short_m) {
            return Err(BusdynError::invalid(
                "band-pass long wavelength (m)",
                self.long_m,
                format!("longer than the short cut-off {} m", self.short_m),
            ));
        }
        if self.short_m < 2.0 * dx {
            return Err(BusdynError::invalid(
                "band-pass short wavelength (m)",
                self.short_m,
                format!("at least two point spacings, {} m", 2.0 * dx),
            ));
        }
        if self.long_m > p.length() {
            return Err(BusdynError::invalid(
                "band-pass long wavelength (m)",
                self.long_m,
                format!("at most the profile length, {} m", p.length()),
            ));
        }
        Ok(())
    }

    /// Filter every track of the profile (as [`ProfileFilter::MovingAverage`] with both
    /// cut-offs); the filter is recorded in [`Profile::features`].
    pub fn apply(&self, p: &Profile) -> Result<Profile> {
        self.validate(p)?;
        self.as_filter().apply(p)
    }

    /// The same filter as a [`ProfileFilter`].
    pub fn as_filter(&self) -> ProfileFilter {
        ProfileFilter::MovingAverage {
            short_m: Some(self.short_m),
            long_m: Some(self.long_m),
        }
    }

    /// The filter in words, e.g. `moving-average band-pass 0.74-44.44 m`.
    pub fn describe(&self) -> String {
        self.as_filter().describe()
    }
}

/// Number of points of the centred window of base `base_m` at spacing `spacing_m`: the points
/// within ±B/2, i.e. 2·⌊B/(2Δx)⌋ + 1 (as [`moving_average`] uses them).
pub fn moving_average_points(base_m: f64, spacing_m: f64) -> usize {
    2 * (0.5 * base_m * (1.0 + 1e-9) / spacing_m).floor() as usize + 1
}

/// Gain of the discrete centred moving average of `points` samples at spacing `spacing_m` on a
/// sinusoid of wavelength `lambda_m`: the Dirichlet kernel sin(πNΔx/λ)/(N·sin(πΔx/λ)), which
/// tends to sin(πB/λ)/(πB/λ) for B = NΔx as Δx → 0.
pub fn moving_average_gain(points: usize, spacing_m: f64, lambda_m: f64) -> f64 {
    let n = points as f64;
    let a = PI * spacing_m / lambda_m;
    if a.sin().abs() < 1e-300 {
        return 1.0;
    }
    (n * a).sin() / (n * a.sin())
}

/// A wavelength filter applied to every track of a profile. Cut-offs are wavelengths in m;
/// `short_m` removes shorter wavelengths (low-pass in spatial frequency), `long_m` removes
/// longer ones (high-pass). See [`ProfileFilter::gain`] for each filter's exact response.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ProfileFilter {
    /// Centred moving averages (ProVAL "Moving Average" filters): low-pass = the average of
    /// base `short_m`; high-pass = the profile minus the average of base `long_m`; band-pass =
    /// both (low-pass first). At least one cut-off must be given.
    MovingAverage {
        /// Short-wavelength cut-off = base length of the smoothing average, m.
        short_m: Option<f64>,
        /// Long-wavelength cut-off = base length of the trend average, m.
        long_m: Option<f64>,
    },
    /// Zero-phase Butterworth of the given order per pass (forward and backward, so the
    /// effective order is 2·order and the gain at each cut-off is 0.5).
    Butterworth {
        /// Short-wavelength cut-off (low-pass), m.
        short_m: Option<f64>,
        /// Long-wavelength cut-off (high-pass), m.
        long_m: Option<f64>,
        /// Order of each pass, 1–10.
        order: u32,
    },
    /// The IRI pre-filter: a centred moving average of base 250 mm (ASTM E1926).
    Iri250mm,
    /// Tyre enveloping as a centred moving average over the contact length (the "fixed
    /// footprint" model: uniform contact pressure over a rigid patch), see docs/roads.md.
    TyreFootprint {
        /// Length of the tyre's contact patch, m.
        contact_length_m: f64,
    },
}

impl ProfileFilter {
    /// The kinds of filter by the names the command line (`busdyn road filter --lowpass`, …)
    /// and Python (`Road.filter("lowpass", …)`) use: moving-average low-, high- and band-pass,
    /// zero-phase Butterworth, the IRI 250 mm moving average and the tyre footprint.
    pub const KINDS: [&'static str; 6] = [
        "lowpass",
        "highpass",
        "bandpass",
        "butterworth",
        "iri",
        "tyre_footprint",
    ];

    /// A tyre-footprint filter with contact length `contact_length_m`.
    pub fn tyre_footprint(contact_length_m: f64) -> Self {
        Self::TyreFootprint { contact_length_m }
    }

    /// The filter of kind `kind` (one of [`Self::KINDS`]) with its settings: `short_m` and
    /// `long_m` are cut-off wavelengths in m (lowpass takes `short_m`, highpass `long_m`,
    /// bandpass both, butterworth either or both with `order`, default
    /// [`defaults::BUTTERWORTH_ORDER`](crate::defaults::BUTTERWORTH_ORDER)), `contact_length_m`
    /// the tyre's contact length in m (tyre_footprint); iri takes nothing. A setting the kind
    /// needs and lacks, or one it does not take, is an error (never silently ignored). The
    /// values themselves are checked against the profile by [`Self::validate`].
    pub fn of_kind(
        kind: &str,
        short_m: Option<f64>,
        long_m: Option<f64>,
        order: Option<u32>,
        contact_length_m: Option<f64>,
    ) -> Result<Self> {
        let kind_l = kind.trim().to_ascii_lowercase().replace('-', "_");
        let given = [
            ("short", short_m.is_some()),
            ("long", long_m.is_some()),
            ("order", order.is_some()),
            ("contact length", contact_length_m.is_some()),
        ];
        let takes: &[&str] = match kind_l.as_str() {
            "lowpass" => &["short"],
            "highpass" => &["long"],
            "bandpass" => &["short", "long"],
            "butterworth" => &["short", "long", "order"],
            "iri" => &[],
            "tyre_footprint" => &["contact length"],
            _ => {
                return Err(BusdynError::invalid(
                    "profile filter",
                    kind,
                    format!("one of {}", Self::KINDS.join(", ")),
                ));
            }
        };
        if let Some((name, _)) = given.iter().find(|(n, g)| *g && !takes.contains(n)) {
            return Err(BusdynError::invalid(
                format!("{kind_l} filter setting {name}"),
                "given",
                if takes.is_empty() {
                    "no settings for this filter".to_string()
                } else {
                    format!("only {}", takes.join(", "))
                },
            ));
        }
        let need = |name: &str, v: Option<f64>| {
            v.ok_or_else(|| {
                BusdynError::invalid(
                    format!("{kind_l} filter setting {name}"),
                    "missing",
                    match name {
                        "contact length" => "the tyre's contact length in m",
                        _ => "a cut-off wavelength in m",
                    },
                )
            })
        };
        Ok(match kind_l.as_str() {
            "lowpass" => Self::MovingAverage {
                short_m: Some(need("short", short_m)?),
                long_m: None,
            },
            "highpass" => Self::MovingAverage {
                short_m: None,
                long_m: Some(need("long", long_m)?),
            },
            "bandpass" => Self::MovingAverage {
                short_m: Some(need("short", short_m)?),
                long_m: Some(need("long", long_m)?),
            },
            "butterworth" => {
                if short_m.is_none() && long_m.is_none() {
                    return Err(BusdynError::invalid(
                        "butterworth filter cut-offs",
                        "none",
                        "a short and/or a long cut-off wavelength in m",
                    ));
                }
                Self::Butterworth {
                    short_m,
                    long_m,
                    order: order.unwrap_or(crate::defaults::BUTTERWORTH_ORDER),
                }
            }
            "iri" => Self::Iri250mm,
            _ => Self::TyreFootprint {
                contact_length_m: need("contact length", contact_length_m)?,
            },
        })
    }

    /// The filter in words, e.g. `Butterworth band-pass 0.74-44.44 m, order 2 zero-phase`.
    pub fn describe(&self) -> String {
        let band = |s: Option<f64>, l: Option<f64>| match (s, l) {
            (Some(s), Some(l)) => format!("band-pass {s}-{l} m"),
            (Some(s), None) => format!("low-pass {s} m"),
            (None, Some(l)) => format!("high-pass {l} m"),
            (None, None) => "without cut-offs".to_string(),
        };
        match *self {
            Self::MovingAverage { short_m, long_m } => {
                format!("moving-average {}", band(short_m, long_m))
            }
            Self::Butterworth {
                short_m,
                long_m,
                order,
            } => format!(
                "Butterworth {}, order {order} zero-phase",
                band(short_m, long_m)
            ),
            Self::Iri250mm => "IRI 250 mm moving average".to_string(),
            Self::TyreFootprint { contact_length_m } => {
                format!("tyre footprint {contact_length_m} m (moving average)")
            }
        }
    }

    /// Checks the filter against the profile's spacing and length.
    pub fn validate(&self, p: &Profile) -> Result<()> {
        let dx = p.mean_spacing();
        let len = p.length();
        let length = |name: &str, v: f64, min: f64, min_what: &str| {
            if v.is_finite() && v >= min && v <= len {
                Ok(())
            } else {
                Err(BusdynError::invalid(
                    name,
                    v,
                    format!("at least {min_what} ({min} m) and at most the profile length {len} m"),
                ))
            }
        };
        let none_given = |s: Option<f64>, l: Option<f64>| {
            if s.is_none() && l.is_none() {
                Err(BusdynError::invalid(
                    format!("{} cut-offs", self.describe()),
                    "none",
                    "a short and/or a long cut-off wavelength",
                ))
            } else {
                Ok(())
            }
        };
        let ordered = |s: Option<f64>, l: Option<f64>| match (s, l) {
            (Some(s), Some(l)) if l <= s => Err(BusdynError::invalid(
                "long cut-off wavelength (m)",
                l,
                format!("longer than the short cut-off {s} m"),
            )),
            _ => Ok(()),
        };
        match *self {
            Self::MovingAverage { short_m, long_m } => {
                none_given(short_m, long_m)?;
                if let Some(s) = short_m {
                    length(
                        "moving-average short cut-off (m)",
                        s,
                        2.0 * dx,
                        "two point spacings",
                    )?;
                }
                if let Some(l) = long_m {
                    length(
                        "moving-average long cut-off (m)",
                        l,
                        2.0 * dx,
                        "two point spacings",
                    )?;
                }
                ordered(short_m, long_m)
            }
            Self::Butterworth {
                short_m,
                long_m,
                order,
            } => {
                none_given(short_m, long_m)?;
                uniform(p, "Butterworth filter")?;
                let cut: Vec<f64> = short_m.into_iter().chain(long_m).collect();
                butterworth::validate(order, &cut, dx, len)?;
                ordered(short_m, long_m)
            }
            Self::Iri250mm => length(
                "IRI moving-average base (m)",
                IRI_MOVING_AVERAGE_M,
                2.0 * dx,
                "two point spacings",
            )
            .map_err(|_| {
                BusdynError::invalid(
                    "IRI 250 mm moving average",
                    format!("spacing {dx} m"),
                    "a profile with spacing ≤ 0.125 m (two points in 250 mm) at least 0.25 m long",
                )
            }),
            Self::TyreFootprint { contact_length_m } => length(
                "tyre contact length (m)",
                contact_length_m,
                2.0 * dx,
                "two point spacings",
            ),
        }
    }

    /// The filtered profile (every track; the in-plane track is the average of the filtered
    /// tracks), with the filter recorded in [`Profile::features`].
    pub fn apply(&self, p: &Profile) -> Result<Profile> {
        self.validate(p)?;
        let out = match *self {
            Self::MovingAverage { short_m, long_m } => p.map_tracks(|x, z| {
                let smooth = match short_m {
                    Some(s) => moving_average(x, z, s),
                    None => z.to_vec(),
                };
                match long_m {
                    Some(l) => {
                        let trend = moving_average(x, &smooth, l);
                        smooth.iter().zip(&trend).map(|(s, t)| s - t).collect()
                    }
                    None => smooth,
                }
            }),
            Self::Butterworth {
                short_m,
                long_m,
                order,
            } => {
                let dx = p.mean_spacing();
                let mut secs = Vec::new();
                if let Some(s) = short_m {
                    secs.extend(butterworth::sections(Pass::Low, order, s, dx));
                }
                if let Some(l) = long_m {
                    secs.extend(butterworth::sections(Pass::High, order, l, dx));
                }
                // Transients decay within a few of the longest cut-off wavelengths.
                let longest = long_m.or(short_m).unwrap_or(0.0);
                let pad = (3.0 * longest / dx).ceil() as usize;
                let f = SosFilter::new(1.0 / dx, secs)?;
                p.map_tracks(|_, z| f.apply_zero_phase(z, pad))
            }
            Self::Iri250mm => p.map_tracks(|x, z| moving_average(x, z, IRI_MOVING_AVERAGE_M)),
            Self::TyreFootprint { contact_length_m } => {
                p.map_tracks(|x, z| moving_average(x, z, contact_length_m))
            }
        };
        let band = self.pass_band(p.mean_spacing());
        Ok(out.with_feature(self.describe()).with_pass_band(band))
    }

    /// The spatial-frequency band [n_lo, n_hi] (cycles/m) around the filter's peak where its
    /// power gain is at least 1/2 (amplitude ≥ 1/√2), at spacing `spacing_m`: found on a
    /// logarithmic grid of 4000 frequencies up to the Nyquist frequency (0.25 % resolution).
    pub fn pass_band(&self, spacing_m: f64) -> [f64; 2] {
        let nyq = 0.5 / spacing_m;
        let (lo_n, steps) = (1e-6_f64, 4000);
        let ratio = (nyq / lo_n).powf(1.0 / steps as f64);
        let grid: Vec<f64> = (0..=steps).map(|i| lo_n * ratio.powi(i)).collect();
        let g: Vec<f64> = grid
            .iter()
            .map(|&n| self.gain(1.0 / n, spacing_m).abs())
            .collect();
        let peak = (0..g.len())
            .max_by(|&a, &b| g[a].total_cmp(&g[b]))
            .unwrap_or(0);
        let half = std::f64::consts::FRAC_1_SQRT_2;
        let mut a = peak;
        while a > 0 && g[a - 1] >= half {
            a -= 1;
        }
        let mut b = peak;
        while b + 1 < g.len() && g[b + 1] >= half {
            b += 1;
        }
        let lo = if a == 0 { 0.0 } else { grid[a] };
        [lo, grid[b]]
    }

    /// Exact gain of the filter, as applied at point spacing `spacing_m`, on a long sinusoid of
    /// wavelength `lambda_m` (away from the profile's ends):
    /// - moving averages: the Dirichlet kernel D of the window actually used
    ///   ([`moving_average_gain`]); high-pass 1 − D_long, band-pass D_short·(1 − D_long);
    /// - Butterworth: the product of the closed-form one-pass |H|² of each pass (forward and
    ///   backward = |H|²), so exactly 0.5 at a lone cut-off.
    pub fn gain(&self, lambda_m: f64, spacing_m: f64) -> f64 {
        let ma = |base: f64| {
            moving_average_gain(moving_average_points(base, spacing_m), spacing_m, lambda_m)
        };
        match *self {
            Self::MovingAverage { short_m, long_m } => {
                short_m.map_or(1.0, ma) * long_m.map_or(1.0, |l| 1.0 - ma(l))
            }
            Self::Butterworth {
                short_m,
                long_m,
                order,
            } => {
                let g = |pass, c| butterworth::power_gain(pass, order, c, spacing_m, lambda_m);
                short_m.map_or(1.0, |s| g(Pass::Low, s)) * long_m.map_or(1.0, |l| g(Pass::High, l))
            }
            Self::Iri250mm => ma(IRI_MOVING_AVERAGE_M),
            Self::TyreFootprint { contact_length_m } => ma(contact_length_m),
        }
    }
}

fn uniform(p: &Profile, what: &str) -> Result<f64> {
    p.uniform_spacing().ok_or_else(|| {
        BusdynError::invalid(
            format!("{what} on road profile {}", p.source),
            "non-uniform point spacing",
            "a uniformly spaced profile (resample it first)",
        )
    })
}
