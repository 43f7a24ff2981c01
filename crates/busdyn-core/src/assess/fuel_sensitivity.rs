//! Step 4 of the assessment chain: how much more fuel a vehicle uses per m/km of extra IRI, by
//! several routes side by side, and the bounds they span (see docs/assessment.md, "Step 4").
//!
//! - (a) empirical: Zaabar & Chatti's calibration of HDM-4 for U.S. vehicles (NCHRP Report 720;
//!   TRR 2155, 2010): heavy trucks +1 % per m/km at 96 km/h and +2 % at 56 km/h, passenger cars
//!   +2 % at any speed. Buses were not a vehicle class there; the heavy-truck values stand in;
//! - (b) mechanistic: HDM-4's rolling resistance grows by dFR/dIRI, which the cruise model turns
//!   into fuel;
//! - (c) dissipation: the bus's own dampers and tyres dissipate more on a rougher road;
//! - a low bound from the European MIRAVEC project (Carlson, Hammarström & Eriksson 2013): a fuel
//!   elasticity to IRI of 0.002–0.003, quoted by a secondary source only.

use serde::Serialize;

/// Speeds of the heavy-truck results of Zaabar & Chatti, km/h (56 km/h = 35 mph to
/// 113 km/h = 70 mph); outside them route (a) is extrapolated.
pub const ZAABAR_CHATTI_SPEED_RANGE_KMH: (f64, f64) = (56.0, 113.0);

/// Zaabar & Chatti: passenger cars use 2 % more fuel per m/km of IRI at any speed.
pub const PASSENGER_CAR_PCT_PER_IRI: f64 = 2.0;

/// Uncertainty band on the empirical values, ± per cent of the value.
pub const UNCERTAINTY_BAND_PCT: f64 = 50.0;

/// Low end of MIRAVEC's fuel elasticity to IRI, (ΔF/F)/(ΔIRI/IRI).
pub const MIRAVEC_ELASTICITY_LOW: f64 = 0.002;

/// Route (a) for a coach at `speed_kmh`, % fuel per m/km of IRI: 2.0 up to 60 km/h, 1.5 from 70
/// to 80 km/h, 1.0 from 90 km/h, linear in between (Zaabar & Chatti's heavy-truck results,
/// 2 % at 56 km/h and 1 % at 96 km/h, read as speed bands).
pub fn zaabar_chatti_heavy_pct_per_iri(speed_kmh: f64) -> f64 {
    const KNOTS: [(f64, f64); 4] = [(60.0, 2.0), (70.0, 1.5), (80.0, 1.5), (90.0, 1.0)];
    if speed_kmh <= KNOTS[0].0 {
        return KNOTS[0].1;
    }
    for w in KNOTS.windows(2) {
        let ((v0, s0), (v1, s1)) = (w[0], w[1]);
        if speed_kmh <= v1 {
            return s0 + (s1 - s0) * (speed_kmh - v0) / (v1 - v0);
        }
    }
    KNOTS[3].1
}

/// A fuel elasticity to IRI as % fuel per m/km at roughness `iri_m_km`: 100·e/IRI.
pub fn elasticity_pct_per_iri(elasticity: f64, iri_m_km: f64) -> f64 {
    100.0 * elasticity / iri_m_km
}

/// A marginal fuel rate `marginal_g_per_km_per_iri` (g/km per m/km) as % of the base
/// consumption `base_g_per_km` (g/km).
pub fn marginal_pct_per_iri(marginal_g_per_km_per_iri: f64, base_g_per_km: f64) -> f64 {
    100.0 * marginal_g_per_km_per_iri / base_g_per_km
}

/// A fuel sensitivity to IRI with its bounds, % fuel per m/km.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sensitivity {
    /// The value the central estimate uses.
    pub central: f64,
    /// Smallest value: the least of the routes and of the band's lower end.
    pub lower: f64,
    /// Largest value: the greatest of the routes and of the band's upper end.
    pub upper: f64,
}

/// The sensitivity `central` with bounds spanning the ±`band_pct` band around it and every
/// value in `routes`.
pub fn span(central: f64, band_pct: f64, routes: &[f64]) -> Sensitivity {
    let band = band_pct / 100.0;
    let candidates = routes
        .iter()
        .copied()
        .chain([central * (1.0 - band), central * (1.0 + band)]);
    let (lower, upper) = candidates.fold((central, central), |(lo, hi), v| (lo.min(v), hi.max(v)));
    Sensitivity {
        central,
        lower,
        upper,
    }
}
