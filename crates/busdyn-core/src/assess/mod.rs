//! From suspension to fuel and CO2: the assessment chain of Sekulić et al. (2021), Fig. 1, made
//! computable (see docs/assessment.md).
//!
//! ```text
//! simulated axle loads P_j(t)                     (busdyn's engine, per suspension case)
//!  1 damage       Φ_mean = E[(P/P_st)^n], Φ_95     damage        (Eisenmann; Cebon)
//!  2 ESAL         Σ_j (P_st,j/P_std)^n·Φ_j per pass, × passes/year  esal  (80 kN, HDM-4 YE4)
//!  3 roughness    ΔRI = Kgp·134·e^(m·Kgm·AGE)(1+SNPK)^-5·YE4 + Kgm·m·RI   roughness (HDM-4)
//!  4 fuel         % per m/km: (a) Zaabar & Chatti, (b) HDM-4 rolling resistance + cruise model,
//!                 (c) the bus's own dissipation, MIRAVEC low bound   fuel_sensitivity,
//!                 rolling_resistance, cruise_fuel, dissipation
//!  5 CO2          3.17 kg per kg of diesel, tank-to-wheel            co2
//! ```
//!
//! Each step is a small pure function of documented inputs; [`assess`] runs them for a
//! [`Scenario`] and returns an [`Assessment`]: per case and per difference from the reference,
//! per year and in total, every figure with lower and upper bounds.

mod case_loads;
pub mod co2;
pub mod cruise_fuel;
pub mod damage;
pub mod dissipation;
pub mod esal;
mod evaluate;
pub mod fuel_sensitivity;
pub mod report;
pub mod rolling_resistance;
pub mod roughness;
pub mod scenario;
mod scenario_checks;
pub mod settings;

pub use evaluate::assess;
pub use report::{Assessment, CaseResult, Difference, Figures, Range, Year};
pub use scenario::{EXAMPLE_TOML, Scenario};
pub use settings::Setting;
