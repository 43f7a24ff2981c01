//! A parts description put together in code, checked by the rules of a parts file.

use super::{Body, Link, PartsModel, Sensor, VehicleParts, check};
use crate::error::Result;

/// Collects bodies, links and sensors; [`PartsBuilder::build`] checks them
/// (`VehicleParts::builder().name("quarter car").body(..).link(..).build()?`).
#[derive(Debug, Clone, Default)]
pub struct PartsBuilder {
    name: String,
    bodies: Vec<Body>,
    links: Vec<Link>,
    sensors: Vec<Sensor>,
}

impl PartsBuilder {
    /// Name the vehicle.
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// Add a body (its coordinates follow those of the bodies before it).
    pub fn body(mut self, body: Body) -> Self {
        self.bodies.push(body);
        self
    }

    /// Add a link (a tyre when its bottom is [`super::ROAD`]).
    pub fn link(mut self, link: Link) -> Self {
        self.links.push(link);
        self
    }

    /// Add a sensor.
    pub fn sensor(mut self, sensor: Sensor) -> Self {
        self.sensors.push(sensor);
        self
    }

    /// Check the parts (the rules of a parts file, errors naming the part) and return the
    /// in-plane vehicle.
    pub fn build(self) -> Result<VehicleParts> {
        check::check(
            self.name,
            PartsModel::InPlane,
            self.bodies,
            self.links,
            self.sensors,
        )
        .map_err(check::Refusal::in_builder)
    }
}
