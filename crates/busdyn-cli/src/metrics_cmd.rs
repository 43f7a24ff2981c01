//! `busdyn metrics`: ISO 2631-1 comfort metrics of any recorded signal.

use std::path::PathBuf;

use busdyn_core::metrics::comfort::ComfortMetrics;
use busdyn_core::metrics::weighting::Weighting;
use busdyn_core::signal_csv::read_column;
use busdyn_core::{BusdynError, Result};
use clap::Args;

use crate::output::write_atomically;

/// `busdyn metrics`.
#[derive(Args, Debug)]
pub struct MetricsArgs {
    /// CSV file with a header line (e.g. the output of `busdyn simulate --out`).
    pub file: PathBuf,
    /// Column holding the acceleration, m/s^2.
    #[arg(long, default_value = "acc_driver_m_s2")]
    pub column: String,
    /// Sample rate, Hz (default: from a uniform `t_s` column).
    #[arg(long, value_name = "HZ")]
    pub fs: Option<f64>,
    /// Frequency weighting: Wk, Wd, Wc, We, Wf, Wj or Wb.
    #[arg(long, default_value = "Wk")]
    pub weighting: String,
    /// Write the metrics as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub metrics_json: Option<PathBuf>,
}

/// Run `busdyn metrics`.
pub fn run(a: &MetricsArgs) -> Result<()> {
    let source = a.file.display().to_string();
    let text = std::fs::read_to_string(&a.file).map_err(|e| BusdynError::Io {
        action: "read".into(),
        file: source.clone(),
        message: e.to_string(),
    })?;
    let w: Weighting = a.weighting.parse()?;
    let col = read_column(&text, &source, &a.column)?;
    let fs = match (a.fs, col.fs_from_time_hz) {
        (Some(f), _) => f,
        (None, Some(f)) => f,
        (None, None) => {
            return Err(BusdynError::invalid(
                "--fs",
                "missing",
                "the sample rate in Hz (the file has no uniform t_s column to infer it from)",
            ));
        }
    };
    let m = ComfortMetrics::compute(&col.values, fs, w)?;
    let opt = |v: Option<f64>| v.map_or("n/a".to_string(), |x| format!("{x:.4}"));
    println!(
        "busdyn metrics: {} column `{}`, {} samples at {} Hz ({:.3} s), weighting {}",
        source, a.column, m.n_samples, fs, m.duration_s, m.weighting
    );
    println!("  unweighted r.m.s.        {:.4} m/s^2", m.rms_unweighted);
    println!(
        "  a_w (time domain)        {:.4} m/s^2  -> {}",
        m.aw, m.comfort_label
    );
    println!("  a_w (frequency domain)   {:.4} m/s^2", m.aw_freq);
    println!(
        "  VDV                      {:.4} m/s^1.75 (estimated 1.4 a_w T^1/4: {:.4})",
        m.vdv, m.evdv
    );
    println!(
        "  MTVV (1 s, linear/exp)   {:.4} / {:.4} m/s^2",
        m.mtvv, m.mtvv_exp
    );
    println!("  crest factor (weighted)  {}", opt(m.crest_factor));
    println!(
        "  basic method sufficient  {}",
        if m.basic_method_sufficient {
            "yes"
        } else {
            "no (see MTVV and VDV)"
        }
    );
    if let Some(path) = &a.metrics_json {
        write_atomically(
            path,
            serde_json::to_string_pretty(&m)
                .expect("serialisable")
                .as_bytes(),
        )?;
        println!("wrote metrics to {}", path.display());
    }
    Ok(())
}
