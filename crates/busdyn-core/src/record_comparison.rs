//! Measured records next to the model (see docs/validation.md): the paper's Table 3
//! statistics of measured and simulated vertical accelerations side by side with their
//! differences, the driver's ISO 2631-1 a_w (Wk) and both Welch PSDs for an overlay plot.
//!
//! A record sampled at another rate is resampled onto the simulation's time grid by
//! band-limited interpolation: a Blackman-windowed sinc kernel with its cut-off at 0.45 of the
//! lower of the two sample rates (so resampling down also removes what would alias) and a half
//! width of 16 samples of the lower rate; the kernel weights are normalised to sum to 1 (unit
//! gain at DC, also near the ends, where part of the kernel falls outside the record). A record at the simulation's own rate is used sample for sample.
//! Records longer than the run are cut to the run's duration from their start; a shorter
//! record is an error.

use std::f64::consts::PI;
use std::path::Path;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::{BusdynError, Result};
use crate::metrics::psd::{WelchConfig, welch};
use crate::metrics::stats::{SignalStats, rms};
use crate::metrics::weighting::{Weighting, weight};
use crate::run::{RunConfig, Simulation};

/// What a measured record holds: a vertical acceleration, m/s².
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MeasuredQuantity {
    /// The driver's vertical acceleration on the seat surface (`acc_driver_m_s2`).
    Driver,
    /// The front axle's vertical acceleration (`acc_front_axle_m_s2`).
    FrontAxle,
    /// The rear axle's vertical acceleration (`acc_rear_axle_m_s2`).
    RearAxle,
}

/// How a record at another sample rate is put onto the run's time grid, in words (printed by
/// the command line, written to the JSON): see the module docs.
pub const RESAMPLING: &str = "band-limited interpolation: Blackman-windowed sinc, cut-off 0.45 x \
     the lower of the two rates, half-width 16 samples of the lower rate, weights summing to 1";

impl MeasuredQuantity {
    /// Every quantity, in the order of [`MeasuredQuantity::NAMES`].
    pub const ALL: [Self; 3] = [Self::Driver, Self::FrontAxle, Self::RearAxle];

    /// The names accepted on the command line and in Python.
    pub const NAMES: [&'static str; 3] = ["driver", "front_axle", "rear_axle"];

    /// The simulation column the record is compared with.
    pub fn column(self) -> &'static str {
        match self {
            Self::Driver => "acc_driver_m_s2",
            Self::FrontAxle => "acc_front_axle_m_s2",
            Self::RearAxle => "acc_rear_axle_m_s2",
        }
    }

    /// The name as written in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Driver => "driver",
            Self::FrontAxle => "front_axle",
            Self::RearAxle => "rear_axle",
        }
    }
}

impl FromStr for MeasuredQuantity {
    type Err = BusdynError;
    /// "driver", "front_axle", "rear_axle" (case-insensitive; '-' for '_').
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().replace('-', "_").as_str() {
            "driver" => Ok(Self::Driver),
            "front_axle" => Ok(Self::FrontAxle),
            "rear_axle" => Ok(Self::RearAxle),
            _ => Err(BusdynError::invalid(
                "measured quantity",
                s,
                "driver, front_axle or rear_axle",
            )),
        }
    }
}

/// Lowest sample rate of a measured record, Hz (250): what the Wk weighting of the driver's
/// record needs ([`Weighting::min_sample_rate_hz`]), and the same for an axle record, whose
/// statistics and PSD are compared with the run's over the same band. A record sampled below it
/// is refused, not upsampled: interpolation does not add the content it did not record.
pub fn min_record_rate_hz() -> f64 {
    Weighting::Wk.min_sample_rate_hz()
}

/// One measured time history.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredRecord {
    /// What it holds.
    pub quantity: MeasuredQuantity,
    /// The samples, m/s², uniformly spaced from t = 0.
    pub values: Vec<f64>,
    /// Sample rate, Hz.
    pub fs_hz: f64,
    /// Where it came from (file name), for messages and output.
    pub source: String,
}

impl MeasuredRecord {
    /// Read column `column` of the CSV file `path` as a record of `quantity`: the sample rate
    /// by the one rule for records ([`crate::io::SignalColumn::sample_rate`]: `fs_hz` or a
    /// uniform `t_s` (or `time_s`, `t`) column, both agreeing when both are there, at least
    /// [`min_record_rate_hz`]). The file is streamed through [`crate::io::read_column_file`]
    /// (size-limited, regular files and pipes); errors name the file, line and column.
    pub fn from_csv(
        path: &Path,
        column: &str,
        fs_hz: Option<f64>,
        quantity: MeasuredQuantity,
    ) -> Result<Self> {
        let source = path.display().to_string();
        let col = crate::io::read_column_file(path, column)?;
        let fs_hz = col.sample_rate(fs_hz, min_record_rate_hz(), &source, column)?;
        Ok(Self {
            quantity,
            values: col.values,
            fs_hz,
            source,
        })
    }
}

/// Simulated minus measured value of each statistic.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StatsDifference {
    /// Δ maximum, m/s².
    pub max: f64,
    /// Δ minimum, m/s².
    pub min: f64,
    /// Δ mean, m/s².
    pub mean: f64,
    /// Δ dispersion (variance), m²/s⁴.
    pub dispersion: f64,
    /// Δ standard deviation, m/s².
    pub std: f64,
    /// Δ r.m.s., m/s².
    pub rms: f64,
}

impl StatsDifference {
    fn of(sim: &SignalStats, meas: &SignalStats) -> Self {
        Self {
            max: sim.max - meas.max,
            min: sim.min - meas.min,
            mean: sim.mean - meas.mean,
            dispersion: sim.dispersion - meas.dispersion,
            std: sim.std - meas.std,
            rms: sim.rms - meas.rms,
        }
    }
}

/// Both Welch PSDs on one frequency grid, for an overlay plot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PsdOverlay {
    /// Bin frequencies, Hz.
    pub freq_hz: Vec<f64>,
    /// PSD of the (resampled) measured record, (m/s²)²/Hz.
    pub measured: Vec<f64>,
    /// PSD of the simulated column, (m/s²)²/Hz.
    pub simulated: Vec<f64>,
}

/// One measured record next to the simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordComparison {
    /// The quantity.
    pub quantity: MeasuredQuantity,
    /// The record's source.
    pub source: String,
    /// The simulation column compared.
    pub column: String,
    /// The record's sample rate, Hz.
    pub fs_measured_hz: f64,
    /// The simulation's sample rate 1/dt, Hz.
    pub fs_hz: f64,
    /// Whether the record was resampled onto the simulation grid.
    pub resampled: bool,
    /// How it was resampled ([`RESAMPLING`]), or `None` when used sample for sample.
    pub resampling: Option<String>,
    /// Samples compared (the simulation's).
    pub samples: usize,
    /// Duration compared, s.
    pub duration_s: f64,
    /// Table 3 statistics of the record over the run, m/s².
    pub measured: SignalStats,
    /// Table 3 statistics of the simulated column, m/s².
    pub simulated: SignalStats,
    /// Simulated minus measured.
    pub difference: StatsDifference,
    /// ISO 2631-1 Wk-weighted r.m.s. of the measured driver record, m/s² (driver only).
    pub aw_measured_m_s2: Option<f64>,
    /// Wk-weighted r.m.s. of the simulated driver acceleration, m/s² (driver only).
    pub aw_simulated_m_s2: Option<f64>,
    /// Both PSDs (Welch with MATLAB `pwelch` defaults for the run's length).
    pub psd: PsdOverlay,
}

/// Every record compared with one simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Validation {
    /// Duration of the run, s.
    pub duration_s: f64,
    /// The run's sample rate, Hz.
    pub fs_hz: f64,
    /// One comparison per record, in the order given.
    pub records: Vec<RecordComparison>,
}

/// A validation with the road and run it was made on: what `busdyn validate --json` writes and
/// `busdyn.validate` returns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ValidationReport {
    /// The road's one-line description.
    pub road: String,
    /// The run's settings.
    pub run: RunConfig,
    /// Duration of the run, s.
    pub duration_s: f64,
    /// The run's sample rate, Hz.
    pub fs_hz: f64,
    /// One comparison per record, in the order given.
    pub records: Vec<RecordComparison>,
}

impl ValidationReport {
    /// Compare `records` with `sim`, a run on the road described by `road` (see [`compare`]).
    pub fn of(road: &str, sim: &Simulation, records: &[MeasuredRecord]) -> Result<Self> {
        let v = compare(sim, records)?;
        Ok(Self {
            road: road.to_string(),
            run: sim.run,
            duration_s: v.duration_s,
            fs_hz: v.fs_hz,
            records: v.records,
        })
    }
}

/// Compare measured records with a simulation (see the module docs for the resampling).
/// Errors: no record; a record with a bad sample rate, non-finite values, or shorter than the
/// run (the message names both lengths); a simulation without the compared column.
pub fn compare(sim: &Simulation, records: &[MeasuredRecord]) -> Result<Validation> {
    if records.is_empty() {
        return Err(BusdynError::invalid(
            "measured records",
            "none",
            "at least one record (driver, front_axle or rear_axle)",
        ));
    }
    let r = &sim.response;
    let fs = 1.0 / sim.run.dt_s;
    let n = r.len();
    let duration_s = (n - 1) as f64 * sim.run.dt_s;
    let cfg = WelchConfig::matlab_default(n);
    let out = records
        .iter()
        .map(|rec| {
            crate::cancel::check("validation")?;
            let simulated = r.column(rec.quantity.column()).ok_or_else(|| {
                BusdynError::invalid(
                    "simulation column",
                    rec.quantity.column(),
                    "a column of the response",
                )
            })?;
            let what = format!("measured record {} ({})", rec.source, rec.quantity.name());
            crate::io::check_record_rate(&what, rec.fs_hz, min_record_rate_hz(), "")?;
            let (measured, resampled) = onto_grid(&what, &rec.values, rec.fs_hz, fs, n)?;
            let (ms, ss) = (SignalStats::of(&measured)?, SignalStats::of(simulated)?);
            let (aw_m, aw_s) = if rec.quantity == MeasuredQuantity::Driver {
                (
                    Some(rms(&weight(&measured, fs, Weighting::Wk)?)?),
                    Some(rms(&weight(simulated, fs, Weighting::Wk)?)?),
                )
            } else {
                (None, None)
            };
            let pm = welch(&measured, fs, &cfg)?;
            let ps = welch(simulated, fs, &cfg)?;
            let difference = StatsDifference::of(&ss, &ms);
            check_finite(&what, &ms, &difference, aw_m, &pm.density)?;
            Ok(RecordComparison {
                quantity: rec.quantity,
                source: rec.source.clone(),
                column: rec.quantity.column().to_string(),
                fs_measured_hz: rec.fs_hz,
                fs_hz: fs,
                resampled,
                resampling: resampled.then(|| RESAMPLING.to_string()),
                samples: n,
                duration_s,
                measured: ms,
                simulated: ss,
                difference,
                aw_measured_m_s2: aw_m,
                aw_simulated_m_s2: aw_s,
                psd: PsdOverlay {
                    freq_hz: pm.freq_hz,
                    measured: pm.density,
                    simulated: ps.density,
                },
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Validation {
        duration_s,
        fs_hz: fs,
        records: out,
    })
}

/// Refuse a comparison whose figures overflowed (a record of values near the largest double:
/// its square and variance are infinite), naming the record and its largest value.
fn check_finite(
    what: &str,
    ms: &SignalStats,
    d: &StatsDifference,
    aw: Option<f64>,
    psd: &[f64],
) -> Result<()> {
    let figures = [
        ms.max,
        ms.min,
        ms.mean,
        ms.dispersion,
        ms.std,
        ms.rms,
        d.max,
        d.min,
        d.mean,
        d.dispersion,
        d.std,
        d.rms,
        aw.unwrap_or(0.0),
    ];
    if figures.iter().chain(psd).all(|v| v.is_finite()) {
        return Ok(());
    }
    Err(BusdynError::signal(
        what,
        format!(
            "its figures overflow (values from {:e} to {:e} m/s²: their squares exceed the \
             largest double); a vertical acceleration of a road vehicle is far smaller — check \
             the column and its unit",
            ms.min, ms.max
        ),
    ))
}

/// The first `n` samples of a record at `fs_hz` (the run's rate): copied when the rates agree
/// to 1e-9, else band-limited resampling. Returns the samples and whether they were resampled.
pub fn onto_grid(
    what: &str,
    x: &[f64],
    fs_record_hz: f64,
    fs_hz: f64,
    n: usize,
) -> Result<(Vec<f64>, bool)> {
    if !(fs_record_hz.is_finite() && fs_record_hz > 0.0) {
        return Err(BusdynError::invalid(
            format!("sample rate of {what} (Hz)"),
            fs_record_hz,
            "a positive rate",
        ));
    }
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(BusdynError::signal(
            what,
            format!("sample {i} is {} (every sample must be finite)", x[i]),
        ));
    }
    let need_s = (n - 1) as f64 / fs_hz;
    let have_s = x.len().saturating_sub(1) as f64 / fs_record_hz;
    if x.len() < 2 || have_s < need_s * (1.0 - 1e-9) {
        return Err(BusdynError::signal(
            what,
            format!(
                "{have_s} s ({} samples at {fs_record_hz} Hz) is shorter than the run, {need_s} s \
                 ({n} samples at {fs_hz} Hz); supply a record at least as long as the run or \
                 shorten the run",
                x.len()
            ),
        ));
    }
    if (fs_record_hz - fs_hz).abs() <= 1e-9 * fs_hz {
        return Ok((x[..n].to_vec(), false));
    }
    Ok((resample_band_limited(x, fs_record_hz, fs_hz, n), true))
}

/// Half width of the interpolation kernel, in samples of the lower of the two rates.
const HALF_WIDTH: f64 = 16.0;

/// `n` samples at `fs_out` from `x` at `fs_in` by windowed-sinc interpolation (module docs).
fn resample_band_limited(x: &[f64], fs_in: f64, fs_out: f64, n: usize) -> Vec<f64> {
    let fc = 0.45 * fs_in.min(fs_out);
    let half_s = HALF_WIDTH / fs_in.min(fs_out);
    let half_i = (half_s * fs_in).ceil() as isize;
    (0..n)
        .map(|k| {
            let t = k as f64 / fs_out;
            let centre = (t * fs_in).round() as isize;
            let (mut sum, mut wsum) = (0.0, 0.0);
            for j in (centre - half_i).max(0)..=(centre + half_i).min(x.len() as isize - 1) {
                let tau = t - j as f64 / fs_in;
                let u = tau / half_s;
                if u.abs() >= 1.0 {
                    continue;
                }
                let arg = 2.0 * fc * tau;
                let sinc = if arg == 0.0 {
                    1.0
                } else {
                    (PI * arg).sin() / (PI * arg)
                };
                let blackman = 0.42 + 0.5 * (PI * u).cos() + 0.08 * (2.0 * PI * u).cos();
                let w = sinc * blackman;
                sum += w * x[j as usize];
                wsum += w;
            }
            sum / wsum
        })
        .collect()
}
