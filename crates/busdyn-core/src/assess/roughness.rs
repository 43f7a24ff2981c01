//! Step 3 of the assessment chain: roughness progression of a bituminous pavement by the HDM-4
//! road-deterioration model, structural and environmental terms (see docs/assessment.md,
//! "Step 3").
//!
//! Per year, with RI the IRI at the start of the year (m/km) and AGE3 the years since the last
//! overlay or reconstruction at the start of the year:
//!
//! ```text
//! ΔRI  = Kgp·ΔRIs + ΔRIe
//! ΔRIs = 134 · exp(m·Kgm·AGE3) · (1 + SNPK)^-5 · YE4      (structural; YE4 in MESAL/lane/year)
//! ΔRIe = Kgm · m · RI                                     (environmental, compounding)
//! ```
//!
//! Sources: Odoki & Kerali (2000) HDM-4 Vol. 4; Morosiuk, Riley & Odoki (2004) HDM-4 Vol. 6;
//! Paterson (1987). The coefficient 134 and the (1 + SNPK)^-5 form are widely reproduced but were
//! not checked against Vol. 6 for busdyn. HDM-4's cracking, rutting and potholing terms, which
//! also grow with YE4, are left out: the load-driven ΔIRI is therefore an underestimate.

use serde::{Deserialize, Serialize};

/// Coefficient a0 of HDM-4's structural roughness term, m/km per MESAL.
pub const STRUCTURAL_A0: f64 = 134.0;

/// HDM-III default environmental coefficient m, 1/year (Paterson 1987).
pub const HDM3_ENVIRONMENT_M: f64 = 0.023;

/// Lowest adjusted structural number HDM-4 uses (SNPKb is bounded below at 1.5).
pub const SNPK_MIN: f64 = 1.5;

/// The HDM-4 description of a pavement section's roughness progression.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Hdm4Pavement {
    /// Adjusted structural number SNPK (SNPKb); values below 1.5 count as 1.5, as in HDM-4.
    pub snpk: f64,
    /// Environmental coefficient m, 1/year (0.023 HDM-III default; 0.005–0.1 in HDM-4's table).
    pub environment_m: f64,
    /// Calibration factor Kgm of the environmental term (HDM-4 default 1).
    pub kgm: f64,
    /// Calibration factor Kgp of the load-related term (HDM-4 default 1).
    pub kgp: f64,
    /// Pavement age AGE3 at the start of the analysis, years since the last overlay.
    pub initial_age_years: f64,
}

/// Structural roughness increment ΔRIs = 134·exp(m·Kgm·AGE3)·(1 + SNPK)^-5·YE4, m/km per year,
/// for a yearly loading `ye4_mesal` (MESAL per lane), structural number `snpk` (bounded below
/// at 1.5), environmental coefficient `environment_m`, calibration `kgm`, age `age_years`.
pub fn structural_increment(
    ye4_mesal: f64,
    snpk: f64,
    environment_m: f64,
    kgm: f64,
    age_years: f64,
) -> f64 {
    let snpk = snpk.max(SNPK_MIN);
    STRUCTURAL_A0 * (environment_m * kgm * age_years).exp() * (1.0 + snpk).powi(-5) * ye4_mesal
}

/// Environmental roughness increment ΔRIe = Kgm·m·RI, m/km per year, for IRI `iri_m_km`.
pub fn environmental_increment(iri_m_km: f64, environment_m: f64, kgm: f64) -> f64 {
    kgm * environment_m * iri_m_km
}

/// IRI at the end of each analysis year (m/km), from `initial_iri_m_km` and the yearly loading
/// `ye4_mesal_by_year` (MESAL per lane, one value per year, the first year first).
pub fn iri_trajectory(
    initial_iri_m_km: f64,
    ye4_mesal_by_year: &[f64],
    p: &Hdm4Pavement,
) -> Vec<f64> {
    let mut ri = initial_iri_m_km;
    ye4_mesal_by_year
        .iter()
        .enumerate()
        .map(|(k, &ye4)| {
            let age = p.initial_age_years + k as f64;
            let structural = structural_increment(ye4, p.snpk, p.environment_m, p.kgm, age);
            ri += p.kgp * structural + environmental_increment(ri, p.environment_m, p.kgm);
            ri
        })
        .collect()
}
