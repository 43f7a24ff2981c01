//! Shared helpers of the metrics tests.

#![allow(dead_code)]

use std::f64::consts::PI;

/// xorshift64* with Box–Muller: a small deterministic Gaussian source for the tests.
pub struct Rng(pub u64);

impl Rng {
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        ((r >> 11) as f64 + 0.5) / (1u64 << 53) as f64 // in (0, 1)
    }
    pub fn gauss(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }
}

use busdyn_core::IK301_NONLINEAR_TOML;
use busdyn_core::road::{Bump, Iso8608, Profile, RoadClass};
use busdyn_core::{RunConfig, Vehicle};

/// The pothole case: an ISO 8608 class D road (seed 7, 0.02 m spacing, 240 m) with a
/// cosine pothole 6 cm deep and 0.5 m long at 100 m.
pub fn pothole_road() -> Profile {
    let p = Iso8608::class(RoadClass::D, 240.0, 0.02, 7)
        .generate()
        .unwrap();
    Bump {
        height_m: -0.06,
        length_m: 0.5,
        center_m: 100.0,
    }
    .apply(&p)
    .unwrap()
}

/// 7 s at 100 km/h, 1 kHz output, the given solver.
pub fn pothole_run(solver: busdyn_core::SolverConfig) -> RunConfig {
    RunConfig {
        speed_kmh: 100.0,
        solver,
        ..RunConfig::default()
    }
}

/// The shipped nonlinear example vehicle.
pub fn example_vehicle() -> Vehicle {
    Vehicle::from_toml_str(IK301_NONLINEAR_TOML, "data/ik301_nonlinear.toml").unwrap()
}

/// The WTP-46 test profile: a 20 mm triangular bump from 1 to 5 m, dx = 0.25 m, 0–30 m (m).
pub fn wtp46_bump() -> Vec<f64> {
    (0..=120)
        .map(|i| {
            let x = i as f64 * 0.25;
            let mm = if (1.0..=3.0).contains(&x) {
                10.0 * (x - 1.0)
            } else if (3.0..=5.0).contains(&x) {
                10.0 * (5.0 - x)
            } else {
                0.0
            };
            mm / 1000.0
        })
        .collect()
}
