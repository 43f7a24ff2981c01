//! Input checks shared by the metric functions, so every entry point reports bad input the same
//! way: which computation refused it, the offending value or index, and what is allowed.

use crate::error::{BusdynError, Result};

/// Rejects a signal with a non-finite sample, naming the first bad index.
pub(crate) fn finite(what: &str, x: &[f64]) -> Result<()> {
    if super::reduce::all_finite(x) {
        return Ok(());
    }
    match x.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(BusdynError::signal(
            what,
            format!("sample {i} is {} (every sample must be finite)", x[i]),
        )),
        None => Ok(()),
    }
}

/// Rejects a signal shorter than `min` samples; `why` says what the samples are needed for.
pub(crate) fn min_len(what: &str, x: &[f64], min: usize, why: &str) -> Result<()> {
    if x.len() < min {
        return Err(BusdynError::signal(
            what,
            format!("needs at least {min} samples ({why}), got {}", x.len()),
        ));
    }
    Ok(())
}

/// Both checks at once: long enough, then finite.
pub(crate) fn signal(what: &str, x: &[f64], min: usize, why: &str) -> Result<()> {
    min_len(what, x, min, why)?;
    finite(what, x)
}

/// Rejects a sample rate that is not a finite number of hertz in
/// (0, [`MAX_SAMPLE_RATE_HZ`](crate::limits::MAX_SAMPLE_RATE_HZ)] (the rule's home is `limits`,
/// below the readers that apply it too).
pub(crate) fn sample_rate(what: &str, fs_hz: f64) -> Result<()> {
    crate::limits::check_sample_rate(what, fs_hz)
}

/// Rejects a parameter that is not a finite positive number.
pub(crate) fn positive(name: &str, value: f64, unit: &str) -> Result<()> {
    if !(value.is_finite() && value > 0.0) {
        return Err(BusdynError::invalid(
            name,
            value,
            format!("a finite value > 0{unit}"),
        ));
    }
    Ok(())
}
