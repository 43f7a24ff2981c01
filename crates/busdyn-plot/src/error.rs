//! The crate's one error type. Messages name the offending value, where it is (which series,
//! which index) and what is allowed, so callers can show them as they are.

use thiserror::Error;

/// Something a figure cannot be made from, or a picture that could not be rendered.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlotError {
    /// Input data or an option that cannot be drawn.
    #[error("invalid {what} = {value}: {allowed}")]
    Invalid {
        /// What the value is, e.g. `series "front" y[3]` or `heat map z`.
        what: String,
        /// The value as given (or a summary of it, e.g. `0 points`).
        value: String,
        /// What would have been accepted.
        allowed: String,
    },
    /// The SVG could not be turned into a PNG (a defect of this crate, not of the input).
    #[error("cannot render the figure to PNG: {0}")]
    Render(String),
}

impl PlotError {
    /// An [`PlotError::Invalid`] from anything printable.
    pub fn invalid(
        what: impl Into<String>,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        Self::Invalid {
            what: what.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, PlotError>;
