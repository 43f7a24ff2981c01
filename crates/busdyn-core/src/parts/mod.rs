//! Any in-plane vehicle from a list of parts (docs/vehicles.md): rigid bodies, the vertical
//! spring–damper links between them or to the road (tyres), and the sensor points whose motion
//! is reported. [`VehicleParts`] is the checked description, read from a TOML parts file
//! ([`VehicleParts::from_toml_str`]) or put together in code ([`VehicleParts::builder`]);
//! [`Assembly`] is its linear model: M, C, K, the road-input matrices, the state space and
//! the static state.
//!
//! Conventions (x forward, z up, SI units): a point x of body B moves `z_B + (x − x_B)·θ_B`
//! (θ > 0 raises the front); a link's compression `s = z_bottom − z_top` at its point pushes
//! its top up by `k·s + c·ṡ` and its bottom down; a tyre's bottom is the road under its x.

mod assembly;
mod builder;
mod check;
mod file;
mod road_inputs;
mod shipped;
mod vary;

pub use assembly::{Assembly, Coordinate, StaticState, Tyre};
pub use builder::PartsBuilder;
pub use shipped::{SHIPPED, shipped, shipped_toml};

/// The bottom of a link that is a tyre: the road under the link's point.
pub const ROAD: &str = "road";

/// Which model of the vehicle the parts describe.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PartsModel {
    /// Bounce and pitch in the vertical plane through the axles, driving on the average of
    /// the tracks (`model = "in-plane"`).
    InPlane,
}

/// A rigid body.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name, unique among the bodies (letters, digits, `_`, `-`).
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Position of its centre of gravity, m forward of the vehicle's reference point.
    pub x_m: f64,
    /// Pitch moment of inertia about its centre of gravity, kg m²: present, the body pitches;
    /// absent, it moves in bounce only.
    pub pitch_inertia_kg_m2: Option<f64>,
}

impl Body {
    /// A body that moves in bounce only (an axle, a seat, a person).
    pub fn bounce(name: impl Into<String>, mass_kg: f64, x_m: f64) -> Self {
        Self {
            name: name.into(),
            mass_kg,
            x_m,
            pitch_inertia_kg_m2: None,
        }
    }

    /// A body that bounces and pitches (a vehicle body), pitch inertia in kg m².
    pub fn pitching(name: impl Into<String>, mass_kg: f64, x_m: f64, inertia_kg_m2: f64) -> Self {
        Self {
            pitch_inertia_kg_m2: Some(inertia_kg_m2),
            ..Self::bounce(name, mass_kg, x_m)
        }
    }
}

/// A vertical linear spring and viscous damper in parallel between two bodies, or between a
/// body and the road (a tyre).
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Name, unique among the links (letters, digits, `_`, `-`).
    pub name: String,
    /// The body above.
    pub top: String,
    /// The body below, or [`ROAD`]: then the link is a tyre.
    pub bottom: String,
    /// Position of the link, m forward of the reference point.
    pub x_m: f64,
    /// Stiffness, N/m (zero or positive).
    pub stiffness_n_m: f64,
    /// Viscous damping, N s/m (zero or positive).
    pub damping_n_s_m: f64,
}

impl Link {
    /// A link from `top` to `bottom` ([`ROAD`] for a tyre) at `x_m` (m), stiffness in N/m and
    /// damping in N s/m.
    pub fn new(
        name: impl Into<String>,
        top: impl Into<String>,
        bottom: impl Into<String>,
        x_m: f64,
        stiffness_n_m: f64,
        damping_n_s_m: f64,
    ) -> Self {
        Self {
            name: name.into(),
            top: top.into(),
            bottom: bottom.into(),
            x_m,
            stiffness_n_m,
            damping_n_s_m,
        }
    }

    /// Whether the link is a tyre (its bottom is the road).
    pub fn is_tyre(&self) -> bool {
        self.bottom == ROAD
    }
}

/// A point of a body whose motion is reported.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensor {
    /// Name, unique among the sensors (letters, digits, `_`, `-`).
    pub name: String,
    /// The body it sits on.
    pub body: String,
    /// Position, m forward of the reference point.
    pub x_m: f64,
    /// Height above the body's centre of gravity, m: the fore-aft acceleration is `−h·θ̈`.
    pub height_m: f64,
}

impl Sensor {
    /// A sensor on `body` at `x_m` (m), `height_m` (m) above the body's centre of gravity.
    pub fn new(name: impl Into<String>, body: impl Into<String>, x_m: f64, height_m: f64) -> Self {
        Self {
            name: name.into(),
            body: body.into(),
            x_m,
            height_m,
        }
    }
}

/// A checked in-plane vehicle: every name unique, every link between known bodies, every body
/// held, masses and inertias positive, stiffness and damping zero or positive, every number
/// finite, and no free mechanism (K positive definite and well conditioned).
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleParts {
    name: String,
    model: PartsModel,
    bodies: Vec<Body>,
    links: Vec<Link>,
    sensors: Vec<Sensor>,
}

impl VehicleParts {
    /// A builder for a vehicle described in code; [`PartsBuilder::build`] checks it as a file
    /// is checked.
    pub fn builder() -> PartsBuilder {
        PartsBuilder::default()
    }

    /// The vehicle's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The model the parts describe.
    pub fn model(&self) -> PartsModel {
        self.model
    }

    /// The bodies, in the order given (the order of the coordinates).
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The links, in the order given (tyres in this order are the road inputs).
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The sensors, in the order given.
    pub fn sensors(&self) -> &[Sensor] {
        &self.sensors
    }

    /// The body called `name`.
    pub fn body(&self, name: &str) -> Option<&Body> {
        self.bodies.iter().find(|b| b.name == name)
    }

    /// The link called `name`.
    pub fn link(&self, name: &str) -> Option<&Link> {
        self.links.iter().find(|l| l.name == name)
    }

    /// Total mass, kg.
    pub fn total_mass_kg(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass_kg).sum()
    }

    /// The linear model of these parts (M, C, K, inputs, state space, static state).
    pub fn assemble(&self) -> crate::error::Result<Assembly> {
        Assembly::new(self)
    }
}
