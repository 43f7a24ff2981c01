//! `busdyn metrics`: ISO 2631-1 comfort metrics of any recorded signal.

use std::path::PathBuf;

use busdyn_core::Result;
use busdyn_core::io::{self, write_err};
use busdyn_core::metrics::comfort::ComfortMetrics;
use busdyn_core::metrics::weighting::Weighting;
use clap::Args;

use crate::out::Out;
use crate::parse::{Choice, Float};

/// `busdyn metrics`.
#[derive(Args, Debug)]
pub struct MetricsArgs {
    /// CSV file with a header line (e.g. the output of `busdyn simulate --out`).
    pub file: PathBuf,
    /// Column holding the acceleration, m/s^2.
    #[arg(long, default_value = "acc_driver_m_s2")]
    pub column: String,
    /// Sample rate, Hz (default: from a uniform `t_s` column).
    #[arg(long, value_name = "HZ", value_parser = Float)]
    pub fs: Option<f64>,
    /// Frequency weighting.
    #[arg(long, default_value = "Wk", value_parser = Choice::<Weighting>::new(&Weighting::NAMES), ignore_case = true)]
    pub weighting: Weighting,
    /// Write the metrics as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub metrics_json: Option<PathBuf>,
}

/// Run `busdyn metrics`.
pub fn run(a: &MetricsArgs, out: &mut Out) -> Result<()> {
    let source = a.file.display().to_string();
    let col = io::read_column_file(&a.file, &a.column)?;
    let fs = col.sample_rate(a.fs, a.weighting.min_sample_rate_hz(), &source, &a.column)?;
    let m = ComfortMetrics::compute(&col.values, fs, a.weighting)?;
    if let Some(path) = &a.metrics_json {
        io::write_file(path, |w| {
            serde_json::to_writer_pretty(&mut *w, &m).map_err(|e| write_err(path)(e.into()))?;
            writeln!(w).map_err(write_err(path))
        })?;
    }
    let opt = |v: Option<f64>| v.map_or("n/a".to_string(), |x| format!("{x:.4}"));
    writeln!(
        out,
        "busdyn metrics: {} column `{}`, {} samples at {} Hz ({:.3} s), weighting {}",
        source, a.column, m.n_samples, fs, m.duration_s, m.weighting
    )?;
    writeln!(
        out,
        "  unweighted r.m.s.        {:.4} m/s^2",
        m.rms_unweighted
    )?;
    writeln!(
        out,
        "  a_w (time domain)        {:.4} m/s^2  -> {}",
        m.aw, m.comfort_label
    )?;
    writeln!(out, "  a_w (frequency domain)   {:.4} m/s^2", m.aw_freq)?;
    writeln!(
        out,
        "  VDV                      {:.4} m/s^1.75 (estimated 1.4 a_w T^1/4: {:.4})",
        m.vdv, m.evdv
    )?;
    writeln!(
        out,
        "  MTVV (1 s, linear/exp)   {:.4} / {:.4} m/s^2",
        m.mtvv, m.mtvv_exp
    )?;
    writeln!(out, "  crest factor (weighted)  {}", opt(m.crest_factor))?;
    writeln!(
        out,
        "  basic method sufficient  {}",
        if m.basic_method_sufficient {
            "yes"
        } else {
            "no (see MTVV and VDV)"
        }
    )?;
    if let Some(w) = m.offset_warning() {
        writeln!(out, "warning: {w}")?;
    }
    if let Some(path) = &a.metrics_json {
        writeln!(out, "wrote metrics to {}", path.display())?;
    }
    Ok(())
}
