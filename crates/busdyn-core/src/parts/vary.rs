//! One number of a vehicle changed by its key (`tag_suspension.damping_n_s_m`), the vehicle
//! checked again: what a sweep over any part needs.

use super::{VehicleParts, check};
use crate::error::{BusdynError, Result};

/// The keys of each kind of part that hold a number.
const BODY_KEYS: [&str; 3] = ["mass_kg", "x_m", "pitch_inertia_kg_m2"];
const LINK_KEYS: [&str; 3] = ["x_m", "stiffness_n_m", "damping_n_s_m"];
const SENSOR_KEYS: [&str; 2] = ["x_m", "height_m"];

impl VehicleParts {
    /// The vehicle with the number at `key` = `<part name>.<field>` set to `value`
    /// (`front_suspension.stiffness_n_m`, `body.pitch_inertia_kg_m2`, `rear_passenger.x_m`),
    /// checked by the rules of a parts file. A name shared by a body, a link or a sensor is
    /// looked up among the bodies, then the links, then the sensors.
    pub fn with_value(&self, key: &str, value: f64) -> Result<Self> {
        let unknown = |allowed: String| BusdynError::invalid("vehicle parts key", key, allowed);
        let (part, field) = key.split_once('.').ok_or_else(|| {
            unknown("<part name>.<field>, e.g. front_suspension.damping_n_s_m".into())
        })?;
        let mut p = self.clone();
        if let Some(b) = p.bodies.iter_mut().find(|b| b.name == part) {
            match field {
                "mass_kg" => b.mass_kg = value,
                "x_m" => b.x_m = value,
                "pitch_inertia_kg_m2" => b.pitch_inertia_kg_m2 = Some(value),
                _ => return Err(unknown(format!("a body's {}", BODY_KEYS.join(", ")))),
            }
        } else if let Some(l) = p.links.iter_mut().find(|l| l.name == part) {
            match field {
                "x_m" => l.x_m = value,
                "stiffness_n_m" => l.stiffness_n_m = value,
                "damping_n_s_m" => l.damping_n_s_m = value,
                _ => return Err(unknown(format!("a link's {}", LINK_KEYS.join(", ")))),
            }
        } else if let Some(s) = p.sensors.iter_mut().find(|s| s.name == part) {
            match field {
                "x_m" => s.x_m = value,
                "height_m" => s.height_m = value,
                _ => return Err(unknown(format!("a sensor's {}", SENSOR_KEYS.join(", ")))),
            }
        } else {
            let names: Vec<&str> = (self.bodies.iter().map(|b| b.name.as_str()))
                .chain(self.links.iter().map(|l| l.name.as_str()))
                .chain(self.sensors.iter().map(|s| s.name.as_str()))
                .collect();
            return Err(unknown(format!(
                "a part of \"{}\": {}",
                self.name,
                names.join(", ")
            )));
        }
        check::check(p.name, p.model, p.bodies, p.links, p.sensors)
            .map_err(check::Refusal::in_builder)
    }
}
