//! `busdyn road filter IN OUT`: one wavelength filter on a profile file (core `ProfileFilter`).

use std::path::PathBuf;

use busdyn_core::road::{self, MAX_BUTTERWORTH_ORDER, Profile, ProfileFilter};
use busdyn_core::{BusdynError, Result, defaults};
use clap::{ArgGroup, Args};

use crate::out::Out;
use crate::parse::{Float, Int};

/// `busdyn road filter`.
#[derive(Args, Debug)]
#[command(group(ArgGroup::new("filter").required(true).multiple(false)
    .args(["lowpass", "highpass", "bandpass", "butterworth", "iri_filter", "tyre_contact_length"])))]
pub struct FilterArgs {
    /// Profile to filter, CSV or ERD (told apart by content).
    #[arg(value_name = "IN")]
    pub input: PathBuf,
    /// Filtered profile: ERD if it ends in .erd, else CSV.
    #[arg(value_name = "OUT")]
    pub output: PathBuf,
    /// Moving-average low-pass: remove wavelengths shorter than M (the average's base), m.
    #[arg(long, value_name = "M", value_parser = Float)]
    pub lowpass: Option<f64>,
    /// Moving-average high-pass: remove wavelengths longer than M (profile minus the average of
    /// base M), m.
    #[arg(long, value_name = "M", value_parser = Float)]
    pub highpass: Option<f64>,
    /// Moving-average band-pass: keep wavelengths from SHORT to LONG, m (the paper's:
    /// 0.74,44.44).
    #[arg(long, value_name = "SHORT,LONG", value_delimiter = ',', value_parser = Float)]
    pub bandpass: Vec<f64>,
    /// Zero-phase Butterworth band-pass from SHORT to LONG, m (gain 0.5 at each cut-off);
    /// leave one out for a low-pass (`0.74,`) or a high-pass (`,44.44`).
    #[arg(long, value_name = "SHORT,LONG")]
    pub butterworth: Option<String>,
    #[arg(long, value_name = "N", value_parser = Int::<u32>::new(1, MAX_BUTTERWORTH_ORDER.into()), help = format!("Order of each Butterworth pass [default: {}]", defaults::BUTTERWORTH_ORDER))]
    pub order: Option<u32>,
    /// The IRI pre-filter: a 250 mm moving average (ASTM E1926).
    #[arg(long)]
    pub iri_filter: bool,
    /// Tyre enveloping: a moving average over the tyre's contact length M, m.
    #[arg(long, value_name = "M", value_parser = Float)]
    pub tyre_contact_length: Option<f64>,
}

impl FilterArgs {
    /// The filter these flags ask for (the core checks what each kind takes, so `--order`
    /// with anything but `--butterworth` is refused there).
    fn filter(&self) -> Result<ProfileFilter> {
        let of = |kind, s, l, c| ProfileFilter::of_kind(kind, s, l, self.order, c);
        if let Some(m) = self.lowpass {
            return of("lowpass", Some(m), None, None);
        }
        if let Some(m) = self.highpass {
            return of("highpass", None, Some(m), None);
        }
        if !self.bandpass.is_empty() {
            return match self.bandpass.as_slice() {
                [s, l] => of("bandpass", Some(*s), Some(*l), None),
                other => Err(BusdynError::invalid(
                    "--bandpass",
                    format!("{} value(s)", other.len()),
                    "two wavelengths in m, SHORT,LONG, e.g. 0.74,44.44",
                )),
            };
        }
        if let Some(text) = &self.butterworth {
            let (s, l) = butterworth_cut_offs(text)?;
            return of("butterworth", s, l, None);
        }
        if self.iri_filter {
            return of("iri", None, None, None);
        }
        of("tyre_footprint", None, None, self.tyre_contact_length)
    }
}

/// `SHORT,LONG` with either side possibly empty.
fn butterworth_cut_offs(text: &str) -> Result<(Option<f64>, Option<f64>)> {
    let bad = || {
        BusdynError::invalid(
            "--butterworth",
            text,
            "SHORT,LONG cut-off wavelengths in m, one of them may be left empty (0.74,44.44; \
             0.74, for a low-pass; ,44.44 for a high-pass)",
        )
    };
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let [s, l] = parts.as_slice() else {
        return Err(bad());
    };
    let num = |v: &str| -> Result<Option<f64>> {
        if v.is_empty() {
            Ok(None)
        } else {
            v.parse::<f64>().map(Some).map_err(|_| bad())
        }
    };
    match (num(s)?, num(l)?) {
        (None, None) => Err(bad()),
        pair => Ok(pair),
    }
}

/// Run `busdyn road filter`.
pub fn run(a: &FilterArgs, out: &mut Out) -> Result<()> {
    let filter = a.filter()?;
    let p = Profile::from_path(&a.input)?;
    let q = filter.apply(&p)?;
    let format = road::write_profile(&a.output, &q, &format!("busdyn road filter: {}", q.label()))?;
    writeln!(out, "busdyn road filter: {}", filter.describe())?;
    writeln!(out, "in:  {}", p.describe())?;
    writeln!(out, "out: {}", q.describe())?;
    let [lo, hi] = filter.pass_band(q.mean_spacing());
    let long = if lo > 0.0 {
        format!("{:.4} m", 1.0 / lo)
    } else {
        "any length".to_string()
    };
    writeln!(
        out,
        "pass band (at least half the power): {lo:.4}-{hi:.4} cycles/m, wavelengths {:.4} m to {long}",
        1.0 / hi
    )?;
    writeln!(
        out,
        "wrote {} points as {} to {}",
        q.len(),
        format.name(),
        a.output.display()
    )
}
