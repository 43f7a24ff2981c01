//! The parts files shipped in `data/vehicles/` (embedded, so the binary needs no files;
//! their values and sources are in docs/vehicles.md).

use super::VehicleParts;
use crate::error::{BusdynError, Result};

/// The shipped vehicles: (name, file as shipped, its text).
pub const SHIPPED: &[(&str, &str, &str)] = &[
    (
        "ik301",
        "data/vehicles/ik301.toml",
        include_str!("../../../../data/vehicles/ik301.toml"),
    ),
    (
        "coach3",
        "data/vehicles/coach3.toml",
        include_str!("../../../../data/vehicles/coach3.toml"),
    ),
    (
        "citybus",
        "data/vehicles/citybus.toml",
        include_str!("../../../../data/vehicles/citybus.toml"),
    ),
    (
        "quarter_car",
        "data/vehicles/quarter_car.toml",
        include_str!("../../../../data/vehicles/quarter_car.toml"),
    ),
    (
        "half_car",
        "data/vehicles/half_car.toml",
        include_str!("../../../../data/vehicles/half_car.toml"),
    ),
];

/// The text of the shipped parts file `name` (see [`SHIPPED`]).
pub fn shipped_toml(name: &str) -> Option<&'static str> {
    SHIPPED.iter().find(|s| s.0 == name).map(|s| s.2)
}

/// The shipped vehicle `name` (see [`SHIPPED`]).
pub fn shipped(name: &str) -> Result<VehicleParts> {
    let (_, source, text) = SHIPPED.iter().find(|s| s.0 == name).ok_or_else(|| {
        let names: Vec<&str> = SHIPPED.iter().map(|s| s.0).collect();
        BusdynError::invalid(
            "shipped vehicle",
            name,
            format!("one of {}", names.join(", ")),
        )
    })?;
    VehicleParts::from_toml_str(text, source)
}
