//! The one error type of busdyn. Every variant names the offending value, where it came from and
//! what is allowed, so the CLI can print it as-is and Python can raise it as `BusdynError`.

use thiserror::Error;

/// Result alias used throughout the core.
pub type Result<T> = std::result::Result<T, BusdynError>;

/// Everything that can go wrong in busdyn, as a user-facing message. Non-exhaustive: a later
/// version may add a kind of error, so a `match` outside the crate ends with a wildcard.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum BusdynError {
    /// A numeric or named argument outside its allowed range or set.
    #[error("invalid {name} = {value}: {allowed}")]
    InvalidValue {
        /// What the value is (e.g. `speed_kmh`, `parameter c_fa`).
        name: String,
        /// The value as given.
        value: String,
        /// What would have been accepted.
        allowed: String,
    },
    /// A problem at a place in an input file (`line` is 1-based; 0 means the file as a whole).
    #[error("{}", fmt_file(file, *line, message))]
    File {
        /// Path of the file as given by the user.
        file: String,
        /// 1-based line number, or 0 when the problem is not tied to one line.
        line: usize,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A file could not be opened, read or written.
    #[error("cannot {action} {file}: {message}")]
    Io {
        /// `read` or `write`.
        action: String,
        /// Path of the file.
        file: String,
        /// The operating system's message, or why busdyn refused the file.
        message: String,
        /// The kind of failure (`NotFound`, `PermissionDenied`, …), for callers that react to it
        /// (Python raises `FileNotFoundError` for `NotFound`).
        kind: std::io::ErrorKind,
    },
    /// The road profile does not cover the distance the wheels travel.
    #[error(
        "road profile too short: the wheels need {needed_from_m:.3} m to {needed_to_m:.3} m \
         (speed {speed_m_s:.3} m/s for {duration_s} s, wheelbase {wheelbase_m} m) but the profile \
         covers {profile_from_m:.3} m to {profile_to_m:.3} m; supply a profile at least \
         {needed_length_m:.3} m long or shorten the run"
    )]
    RoadTooShort {
        /// First distance a wheel needs (rear wheel at t = 0), m.
        needed_from_m: f64,
        /// Last distance a wheel needs (front wheel at t = T), m.
        needed_to_m: f64,
        /// Length the profile must have, m.
        needed_length_m: f64,
        /// First distance in the profile, m.
        profile_from_m: f64,
        /// Last distance in the profile, m.
        profile_to_m: f64,
        /// Vehicle speed, m/s.
        speed_m_s: f64,
        /// Run duration, s.
        duration_s: f64,
        /// Wheelbase l = a + b, m.
        wheelbase_m: f64,
    },
    /// A signal is too short, too coarsely sampled or otherwise unfit for a metric.
    #[error("{what}: {message}")]
    Signal {
        /// Which computation refused the signal (e.g. `Wk weighting`, `Welch PSD`).
        what: String,
        /// Why, with the value and what is allowed.
        message: String,
    },
    /// An error in one case of a sweep, with the case's grid coordinates.
    #[error("sweep case {case}: {error}")]
    InCase {
        /// The case's axis values, e.g. `stiffness_pct = -50, damping_pct = 25`.
        case: String,
        /// What went wrong in it.
        error: Box<BusdynError>,
    },
    /// The user asked to stop (Ctrl-C) before the work was done; nothing partial is returned.
    #[error("interrupted: {what} stopped before it finished")]
    Interrupted {
        /// What was stopped (e.g. `sweep after 1200 of 10000 cases`).
        what: String,
    },
    /// A numerical method failed (e.g. a step size underflow in dopri5).
    #[error("numerical failure in {what}: {message}")]
    Numerical {
        /// The method.
        what: String,
        /// What happened.
        message: String,
    },
}

/// A value as it may appear in a message: numbers with more than 15 characters in scientific
/// notation (`1e300`, not 301 digits; `1.8446744073709552e19`, not 18446744073709551615), other
/// text cut to its first 40 characters.
pub fn short_value(text: &str) -> String {
    let t = text.trim();
    if t.chars().count() <= 15 {
        return t.to_string();
    }
    if let Ok(x) = t.parse::<f64>() {
        return format!("{x:e}");
    }
    if t.chars().count() <= 40 {
        return t.to_string();
    }
    let head: String = t.chars().take(40).collect();
    format!("{head}... ({} characters)", t.chars().count())
}

fn fmt_file(file: &str, line: usize, message: &str) -> String {
    if line == 0 {
        format!("{file}: {message}")
    } else {
        format!("{file}:{line}: {message}")
    }
}

impl BusdynError {
    /// Shorthand for [`BusdynError::InvalidValue`].
    pub fn invalid(
        name: impl Into<String>,
        value: impl ToString,
        allowed: impl Into<String>,
    ) -> Self {
        Self::InvalidValue {
            name: name.into(),
            value: short_value(&value.to_string()),
            allowed: allowed.into(),
        }
    }

    /// Shorthand for [`BusdynError::File`].
    pub fn file(file: impl Into<String>, line: usize, message: impl Into<String>) -> Self {
        Self::File {
            file: file.into(),
            line,
            message: message.into(),
        }
    }

    /// Shorthand for [`BusdynError::Signal`].
    pub fn signal(what: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Signal {
            what: what.into(),
            message: message.into(),
        }
    }
}
