//! Step 5 of the assessment chain: tank-to-wheel fossil CO2 of diesel fuel (see
//! docs/assessment.md, "Step 5").
//!
//! EMEP/EEA Guidebook, Tier 3: CO2 = 44.011·FC/(12.011 + 1.008·r_H:C + 16.000·r_O:C) per mass
//! of fuel FC; for fossil diesel r_H:C = 1.86, r_O:C = 0, i.e. 3.169 kg CO2 per kg, rounded to
//! 3.17. Biofuel blends (B7 ≈ −5 % fossil CO2) and well-to-wheel factors are not included.

/// Fossil CO2 per kg of diesel, tank-to-wheel, kg/kg (EMEP/EEA, rounded).
pub const CO2_KG_PER_KG_DIESEL: f64 = 3.17;

/// Diesel density, kg/L (EN 590 allows 0.820–0.845 at 15 °C).
pub const DIESEL_DENSITY_KG_L: f64 = 0.835;

/// Hydrogen-to-carbon atomic ratio r_H:C of fossil diesel (EMEP/EEA).
pub const DIESEL_H_TO_C: f64 = 1.86;

/// CO2 per mass of fuel, kg/kg, for hydrogen-to-carbon ratio `h_to_c` and oxygen-to-carbon
/// ratio `o_to_c` (EMEP/EEA Tier 3).
pub fn co2_per_kg_fuel(h_to_c: f64, o_to_c: f64) -> f64 {
    44.011 / (12.011 + 1.008 * h_to_c + 16.000 * o_to_c)
}

/// CO2 in kg of `fuel_l` litres of fuel of density `density_kg_l` (kg/L) emitting
/// `co2_kg_per_kg` kg CO2 per kg.
pub fn co2_kg(fuel_l: f64, density_kg_l: f64, co2_kg_per_kg: f64) -> f64 {
    fuel_l * density_kg_l * co2_kg_per_kg
}
