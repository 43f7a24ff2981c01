//! Likely comfort reaction to vibration in public transport, ISO 2631-1 Annex C (C.2.3).
//!
//! | overall weighted acceleration | reaction |
//! |---|---|
//! | < 0.315 m/s² | not uncomfortable |
//! | 0.315 – 0.63 m/s² | a little uncomfortable |
//! | 0.5 – 1 m/s² | fairly uncomfortable |
//! | 0.8 – 1.6 m/s² | uncomfortable |
//! | 1.25 – 2.5 m/s² | very uncomfortable |
//! | > 2 m/s² | extremely uncomfortable |
//!
//! The ranges overlap on purpose (the standard sets no limits). [`comfort_labels`] returns every
//! range a value falls in; [`comfort_label`] picks one: the most severe matching range, which is
//! what the paper reports (Table 4: 0.502 m/s² "fairly uncomfortable", in both the "a little"
//! and the "fairly" ranges; 0.476 m/s² "a little uncomfortable", in the "a little" range only).
//! The common "lower-bound" classifier (< 0.315, < 0.63, < 1, …) would call 0.502 "a little".

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::error::{BusdynError, Result};

/// One reaction of ISO 2631-1 Annex C, ordered from mildest to most severe.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum ComfortLabel {
    /// Below 0.315 m/s².
    #[serde(rename = "not uncomfortable")]
    NotUncomfortable,
    /// 0.315 to 0.63 m/s².
    #[serde(rename = "a little uncomfortable")]
    ALittleUncomfortable,
    /// 0.5 to 1 m/s².
    #[serde(rename = "fairly uncomfortable")]
    FairlyUncomfortable,
    /// 0.8 to 1.6 m/s².
    #[serde(rename = "uncomfortable")]
    Uncomfortable,
    /// 1.25 to 2.5 m/s².
    #[serde(rename = "very uncomfortable")]
    VeryUncomfortable,
    /// Above 2 m/s².
    #[serde(rename = "extremely uncomfortable")]
    ExtremelyUncomfortable,
}

impl ComfortLabel {
    /// All labels, mildest first.
    pub const ALL: [ComfortLabel; 6] = [
        ComfortLabel::NotUncomfortable,
        ComfortLabel::ALittleUncomfortable,
        ComfortLabel::FairlyUncomfortable,
        ComfortLabel::Uncomfortable,
        ComfortLabel::VeryUncomfortable,
        ComfortLabel::ExtremelyUncomfortable,
    ];

    /// The reaction as ISO 2631-1 words it ("fairly uncomfortable").
    pub fn as_str(self) -> &'static str {
        match self {
            ComfortLabel::NotUncomfortable => "not uncomfortable",
            ComfortLabel::ALittleUncomfortable => "a little uncomfortable",
            ComfortLabel::FairlyUncomfortable => "fairly uncomfortable",
            ComfortLabel::Uncomfortable => "uncomfortable",
            ComfortLabel::VeryUncomfortable => "very uncomfortable",
            ComfortLabel::ExtremelyUncomfortable => "extremely uncomfortable",
        }
    }

    /// The range of the label, m/s²: (lower, upper). The first range is open below 0.315
    /// (lower = 0) and the last open above 2 (upper = ∞).
    pub fn range_m_s2(self) -> (f64, f64) {
        match self {
            ComfortLabel::NotUncomfortable => (0.0, 0.315),
            ComfortLabel::ALittleUncomfortable => (0.315, 0.63),
            ComfortLabel::FairlyUncomfortable => (0.5, 1.0),
            ComfortLabel::Uncomfortable => (0.8, 1.6),
            ComfortLabel::VeryUncomfortable => (1.25, 2.5),
            ComfortLabel::ExtremelyUncomfortable => (2.0, f64::INFINITY),
        }
    }

    /// Whether `a_m_s2` lies in this label's range. "Less than 0.315" and "greater than 2" are
    /// strict; the four "x to y" ranges include both ends, so 0.315 is "a little" (not "not")
    /// and 2.0 is "very" only.
    pub fn matches(self, a_m_s2: f64) -> bool {
        let (lo, hi) = self.range_m_s2();
        match self {
            ComfortLabel::NotUncomfortable => a_m_s2 < hi,
            ComfortLabel::ExtremelyUncomfortable => a_m_s2 > lo,
            _ => (lo..=hi).contains(&a_m_s2),
        }
    }
}

impl fmt::Display for ComfortLabel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

fn check(a_m_s2: f64) -> Result<()> {
    if !(a_m_s2.is_finite() && a_m_s2 >= 0.0) {
        return Err(BusdynError::invalid(
            "weighted acceleration for the comfort label",
            a_m_s2,
            "a finite value ≥ 0 m/s²",
        ));
    }
    Ok(())
}

/// Every Annex C label whose range contains `a_m_s2` (overall weighted r.m.s. acceleration
/// a_v or a_w, m/s²), mildest first; one or two labels. Errors for a negative or non-finite value.
pub fn comfort_labels(a_m_s2: f64) -> Result<Vec<ComfortLabel>> {
    check(a_m_s2)?;
    Ok(ComfortLabel::ALL
        .into_iter()
        .filter(|l| l.matches(a_m_s2))
        .collect())
}

/// The primary Annex C label of `a_m_s2` (m/s²): the most severe range that contains it, i.e.
/// the highest range whose lower bound is reached (> 2 extremely, ≥ 1.25 very, ≥ 0.8
/// uncomfortable, ≥ 0.5 fairly, ≥ 0.315 a little, else not uncomfortable). Errors for a
/// negative or non-finite value.
pub fn comfort_label(a_m_s2: f64) -> Result<ComfortLabel> {
    check(a_m_s2)?;
    Ok(ComfortLabel::ALL
        .into_iter()
        .rev()
        .find(|l| l.matches(a_m_s2))
        .unwrap_or(ComfortLabel::NotUncomfortable))
}
