//! Stationary response to a random road: output PSDs `S_y(f) = |H_y(f)|² G(f)` (with `|Wk(f)|²`
//! for the weighted driver acceleration) and their r.m.s. values `σ_y² = ∫ S_y df` over the
//! road's band, on the grid of [`super::grid`]. Both wheels run on one track, the rear one
//! `l/V` later, so `H_y = H_f + H_r e^{−jωl/V}` multiplies the one road input exactly (the
//! front/rear correlation is the delay, nothing is assumed independent).
//!
//! The r.m.s. values are those of a stationary Gaussian response: a_w, r.m.s. accelerations,
//! DLC, suspension travel. Crest factors, MTVV and VDV depend on peaks and transients and need
//! the time domain. See docs/frequency-domain.md, "Spectral response".

use serde::Serialize;

use super::eigen::state_eigen;
use super::frf::FrequencyResponse;
use super::grid::{GridSettings, Peak, Quadrature, integration_grid};
use super::outputs::{Output, acceleration, deflections, tyre_loads};
use super::road_spectrum::SpectralRoad;
use crate::error::{BusdynError, Result};
use crate::metrics::comfort_label::{ComfortLabel, comfort_label};
use crate::metrics::weighting::Weighting;
use crate::model::{Model, NX, dof};
use crate::params::BusParams;
use crate::road::RoadClass;
use crate::run::validate_speed_kmh;

/// Lowest damping ratio a mode may have for a stationary response to exist.
pub const MIN_DAMPING_RATIO: f64 = 1e-6;

/// Probability of a dynamic tyre load beyond the static one above which the spectral route
/// warns: the wheel then leaves the road often enough that the linear model (a tyre that
/// pulls on the road) no longer holds.
pub const LIFT_OFF_WARN_PROBABILITY: f64 = 1e-3;

/// Probability that a Gaussian dynamic tyre load of dynamic load coefficient `dlc` (σ/Z_st)
/// exceeds the static load downwards — that the total load Z_st + Z_dyn falls below zero and
/// the tyre lifts off: `P = Φ(−1/DLC) = erfc(1/(√2·DLC))/2` (0 for DLC = 0).
pub fn lift_off_probability(dlc: f64) -> f64 {
    if dlc > 0.0 {
        0.5 * libm::erfc(1.0 / (std::f64::consts::SQRT_2 * dlc))
    } else {
        0.0
    }
}

/// What the spectral route cannot give, and why (for sweep outputs and messages).
pub const TIME_DOMAIN_ONLY_NOTE: &str = "crest factors (CF), MTVV, VDV, spatial damage and \
    contact-loss figures depend on peaks and transients and need the time domain; the spectral \
    route gives the r.m.s. values of the stationary response (a_w, r.m.s. accelerations, DLC, \
    suspension travel)";

/// Sweep columns the time domain has and the spectral route does not.
pub const TIME_DOMAIN_ONLY_COLUMNS: &[&str] = &[
    "cf_front",
    "cf_rear",
    "crest_factor_aw",
    "mtvv_m_s2",
    "vdv_m_s175",
    "spatial_damage95",
    "zero_load_fraction_front",
    "zero_load_fraction_rear",
    "seat_contact_min_n",
];

// Indices of the outputs the spectral route evaluates.
const DRIVER: usize = 0;
const FRONT_AXLE: usize = 1;
const REAR_AXLE: usize = 2;
const LOAD_FRONT: usize = 3;
const LOAD_REAR: usize = 4;
const SUSP_FRONT: usize = 5;
const SUSP_REAR: usize = 6;
const N_OUT: usize = 7;

fn spectral_outputs(model: &Model) -> Result<Vec<Output>> {
    let mut links: Vec<Output> = tyre_loads(model);
    links.extend(deflections(model));
    let mut take = |name: &str| {
        links
            .iter()
            .position(|o| o.name == name)
            .map(|i| links.swap_remove(i))
            .ok_or_else(|| BusdynError::Numerical {
                what: "spectral outputs".into(),
                message: format!("the model has no output {name}"),
            })
    };
    let loads = [take("load_front_tyre_n")?, take("load_rear_tyre_n")?];
    let susp = [
        take("deflection_front_suspension_m")?,
        take("deflection_rear_suspension_m")?,
    ];
    let [lf, lr] = loads;
    let [sf, sr] = susp;
    Ok(vec![
        acceleration(model, dof::DRIVER),
        acceleration(model, dof::FRONT_AXLE),
        acceleration(model, dof::REAR_AXLE),
        lf,
        lr,
        sf,
        sr,
    ])
}

/// The spectral figures of one vehicle at one speed on one stationary road.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpectralResult {
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// The road spectrum (Gd(n0), waviness, band, band-pass).
    #[serde(flatten)]
    pub road: SpectralRoad,
    /// ISO 8608 class of the road's Gd(n0) (the class table assumes w = 2).
    pub iso8608_class: RoadClass,
    /// Temporal band of the road at this speed, [V n_min, V n_max], Hz.
    pub band_hz: [f64; 2],
    /// ISO 2631-1 Wk-weighted r.m.s. driver acceleration a_w, m/s².
    pub aw_m_s2: f64,
    /// ISO 2631-1 Annex C comfort reaction of a_w.
    pub comfort: ComfortLabel,
    /// Unweighted r.m.s. driver acceleration, m/s².
    pub acc_driver_rms_m_s2: f64,
    /// r.m.s. front axle acceleration, m/s².
    pub acc_front_axle_rms_m_s2: f64,
    /// r.m.s. rear axle acceleration, m/s².
    pub acc_rear_axle_rms_m_s2: f64,
    /// r.m.s. dynamic tyre load, front axle, N.
    pub tyre_load_rms_front_n: f64,
    /// r.m.s. dynamic tyre load, rear axle, N.
    pub tyre_load_rms_rear_n: f64,
    /// Dynamic load coefficient σ(Z)/Z_st, front axle.
    pub dlc_front: f64,
    /// Dynamic load coefficient σ(Z)/Z_st, rear axle.
    pub dlc_rear: f64,
    /// Eisenmann's road stress factor 1 + 6 DLC² + 3 DLC⁴ (exact for a Gaussian load), front.
    pub eisenmann_front: f64,
    /// Eisenmann's road stress factor, rear.
    pub eisenmann_rear: f64,
    /// r.m.s. suspension travel (body point minus axle), front, m.
    pub susp_travel_rms_front_m: f64,
    /// r.m.s. suspension travel, rear, m.
    pub susp_travel_rms_rear_m: f64,
    /// r.m.s. road elevation under a wheel over the band, m.
    pub road_rms_m: f64,
    /// Number of grid frequencies integrated over.
    pub grid_points: usize,
    /// Estimated relative integration error of the variances (largest over the outputs), from
    /// the same integrand on every second grid point.
    pub rel_error_estimate: f64,
    /// True when the FRFs came from the modal route (false: direct-solve fallback).
    pub modal: bool,
    /// Gaussian probability that the dynamic tyre load exceeds the static one (the tyre lifts
    /// off), [front, rear] ([`lift_off_probability`] of each axle's DLC).
    pub lift_off_probability: [f64; 2],
    /// What a user must know about these figures: the axles whose lift-off probability is
    /// above [`LIFT_OFF_WARN_PROBABILITY`], where the linear model no longer holds.
    pub warnings: Vec<String>,
}

/// The quantities a [`SpectralResult`] can be asked for by name (road fit targets): the JSON
/// key and a short alias.
pub const QUANTITIES: &[(&str, &str)] = &[
    ("aw_m_s2", "aw"),
    ("acc_driver_rms_m_s2", "acc_driver_rms"),
    ("acc_front_axle_rms_m_s2", "acc_front_axle_rms"),
    ("acc_rear_axle_rms_m_s2", "acc_rear_axle_rms"),
    ("dlc_front", "dlc_front"),
    ("dlc_rear", "dlc_rear"),
    ("tyre_load_rms_front_n", "tyre_load_rms_front"),
    ("tyre_load_rms_rear_n", "tyre_load_rms_rear"),
    ("susp_travel_rms_front_m", "susp_travel_rms_front"),
    ("susp_travel_rms_rear_m", "susp_travel_rms_rear"),
];

/// The JSON key of quantity `name` (a key or its alias of [`QUANTITIES`]), or `None`.
pub fn quantity_key(name: &str) -> Option<&'static str> {
    let n = name.trim();
    QUANTITIES
        .iter()
        .find(|(k, a)| *k == n || *a == n)
        .map(|(k, _)| *k)
}

impl SpectralResult {
    /// The value of quantity `name` (a key or alias of [`QUANTITIES`]), or `None`.
    pub fn quantity(&self, name: &str) -> Option<f64> {
        Some(match quantity_key(name)? {
            "aw_m_s2" => self.aw_m_s2,
            "acc_driver_rms_m_s2" => self.acc_driver_rms_m_s2,
            "acc_front_axle_rms_m_s2" => self.acc_front_axle_rms_m_s2,
            "acc_rear_axle_rms_m_s2" => self.acc_rear_axle_rms_m_s2,
            "dlc_front" => self.dlc_front,
            "dlc_rear" => self.dlc_rear,
            "tyre_load_rms_front_n" => self.tyre_load_rms_front_n,
            "tyre_load_rms_rear_n" => self.tyre_load_rms_rear_n,
            "susp_travel_rms_front_m" => self.susp_travel_rms_front_m,
            "susp_travel_rms_rear_m" => self.susp_travel_rms_rear_m,
            _ => return None,
        })
    }

    /// The figures as sweep columns (unit-bearing names, the same as the time-domain sweep's
    /// where both routes define them).
    pub fn columns(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("aw_m_s2", self.aw_m_s2),
            ("driver_acc_rms_m_s2", self.acc_driver_rms_m_s2),
            ("front_axle_acc_rms_m_s2", self.acc_front_axle_rms_m_s2),
            ("rear_axle_acc_rms_m_s2", self.acc_rear_axle_rms_m_s2),
            ("dlc_front", self.dlc_front),
            ("dlc_rear", self.dlc_rear),
            ("eisenmann_front", self.eisenmann_front),
            ("eisenmann_rear", self.eisenmann_rear),
            ("tyre_load_rms_front_n", self.tyre_load_rms_front_n),
            ("tyre_load_rms_rear_n", self.tyre_load_rms_rear_n),
            ("susp_travel_rms_front_m", self.susp_travel_rms_front_m),
            ("susp_travel_rms_rear_m", self.susp_travel_rms_rear_m),
            ("road_rms_m", self.road_rms_m),
            ("spectral_rel_error", self.rel_error_estimate),
        ]
    }
}

/// One PSD column of [`SpectralPsd`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PsdColumn {
    /// CSV header with unit, e.g. `psd_acc_driver_wk_m2_s4_hz`.
    pub name: String,
    /// One-sided PSD at each grid frequency.
    pub values: Vec<f64>,
}

/// Output PSDs on the integration grid (what `--psd` writes).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpectralPsd {
    /// Grid frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// Road elevation, then weighted and unweighted driver acceleration, axle accelerations,
    /// dynamic tyre loads and suspension travel.
    pub columns: Vec<PsdColumn>,
}

/// |W(j2πf)|² of a weighting in real arithmetic: each analog stage `(n2 s² + n1 s + n0)/(d2 s² +
/// d1 s + d0)` at s = jω has `|·|² = ((n0 − n2ω²)² + n1²ω²)/((d0 − d2ω²)² + d1²ω²)` (the same
/// stages as [`Weighting::response`], without complex divisions).
struct SquaredMagnitude {
    stages: Vec<([f64; 3], [f64; 3])>,
}

impl SquaredMagnitude {
    fn of(w: Weighting) -> Self {
        Self {
            stages: w.stages().map(|s| (s.num, s.den)).collect(),
        }
    }

    fn squared(&self, f_hz: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * f_hz;
        let w2 = w * w;
        let poly = |[c2, c1, c0]: [f64; 3]| (c0 - c2 * w2).powi(2) + c1 * c1 * w2;
        self.stages
            .iter()
            .map(|&(n, d)| poly(n) / poly(d))
            .product()
    }
}

/// The |H|² table of one vehicle at one speed over one road band, reusable for any road level
/// and waviness on that band (what the road fit iterates on).
#[derive(Debug, Clone)]
pub struct SpectralModel {
    speed_kmh: f64,
    speed_m_s: f64,
    static_loads: [f64; 2],
    road_band: (f64, f64),
    bandpass: Option<crate::road::MovingAverageBandPass>,
    grid: Vec<f64>,
    quadrature: Quadrature,
    h2: Vec<[f64; N_OUT]>,
    wk2: Vec<f64>,
    modal: bool,
}

impl SpectralModel {
    /// Evaluate the FRFs of `params` at `speed_kmh` on the grid for `road`'s band (the grid
    /// depends on the band and the modes, not on Gd(n0) or w).
    pub fn new(
        params: &BusParams,
        road: &SpectralRoad,
        speed_kmh: f64,
        grid: &GridSettings,
    ) -> Result<Self> {
        validate_speed_kmh(speed_kmh)?;
        road.validate()?;
        let model = Model::new(params)?;
        let eig = state_eigen(&model)?;
        let mut peaks = Vec::with_capacity(NX);
        for lambda in eig.values.iter() {
            let zeta = -lambda.re / lambda.norm();
            if zeta.is_nan() || zeta < MIN_DAMPING_RATIO {
                return Err(BusdynError::invalid(
                    "damping of a mode (spectral response)",
                    format!(
                        "damping ratio {zeta:.3e} at {:.3} Hz",
                        lambda.norm() / (2.0 * std::f64::consts::PI)
                    ),
                    format!(
                        "at least {MIN_DAMPING_RATIO} in every mode: an undamped mode has an \
                         unbounded response to a random road (give its dampers some damping)"
                    ),
                ));
            }
            if lambda.im > 0.0 {
                peaks.push(Peak {
                    f_hz: lambda.im / (2.0 * std::f64::consts::PI),
                    halfwidth_hz: -lambda.re / (2.0 * std::f64::consts::PI),
                });
            }
        }
        let speed_m_s = speed_kmh / 3.6;
        let (f_lo, f_hi) = road.band_hz(speed_m_s);
        let grid = integration_grid(f_lo, f_hi, &peaks, grid)?;
        let fr = FrequencyResponse::from_decomposition(&model, &eig, spectral_outputs(&model)?);
        let delay = params.wheelbase() / speed_m_s;
        let mut h = Vec::with_capacity(N_OUT);
        let mut h2 = Vec::with_capacity(grid.len());
        let wk = SquaredMagnitude::of(Weighting::Wk);
        let mut wk2 = Vec::with_capacity(grid.len());
        for &f in &grid {
            fr.track(f, delay, &mut h);
            h2.push(std::array::from_fn(|y| h[y].norm_sqr()));
            wk2.push(wk.squared(f));
        }
        Ok(Self {
            speed_kmh,
            speed_m_s,
            static_loads: model.static_loads,
            road_band: (road.n_min_cycles_m, road.n_max_cycles_m),
            bandpass: road.bandpass,
            quadrature: Quadrature::new(&grid),
            grid,
            h2,
            wk2,
            modal: fr.is_modal(),
        })
    }

    /// The grid frequencies, Hz.
    pub fn frequencies_hz(&self) -> &[f64] {
        &self.grid
    }

    fn check_road(&self, road: &SpectralRoad) -> Result<()> {
        road.validate()?;
        if (road.n_min_cycles_m, road.n_max_cycles_m) != self.road_band
            || road.bandpass != self.bandpass
        {
            return Err(BusdynError::invalid(
                "road band for this spectral model",
                format!(
                    "{}..{} cycles/m, band-pass {:?}",
                    road.n_min_cycles_m, road.n_max_cycles_m, road.bandpass
                ),
                format!(
                    "the band it was built for, {}..{} cycles/m, band-pass {:?}",
                    self.road_band.0, self.road_band.1, self.bandpass
                ),
            ));
        }
        Ok(())
    }

    fn road_psd(&self, road: &SpectralRoad) -> Vec<f64> {
        self.grid
            .iter()
            .map(|&f| road.temporal_psd(f, self.speed_m_s))
            .collect()
    }

    /// The spectral figures on `road` (which must have the band this model was built for).
    pub fn response(&self, road: &SpectralRoad) -> Result<SpectralResult> {
        self.check_road(road)?;
        let g = self.road_psd(road);
        let mut rel_err: f64 = 0.0;
        let mut values = vec![0.0; self.grid.len()];
        let mut rms_of = |f: &dyn Fn(usize) -> f64| {
            for (k, v) in values.iter_mut().enumerate() {
                *v = f(k);
            }
            let (i, e) = self.quadrature.integrate(&values);
            if i > 0.0 {
                rel_err = rel_err.max(e / i);
            }
            i.max(0.0).sqrt()
        };
        let h2 = &self.h2;
        let aw = rms_of(&|k| h2[k][DRIVER] * self.wk2[k] * g[k]);
        let acc_driver = rms_of(&|k| h2[k][DRIVER] * g[k]);
        let acc_front = rms_of(&|k| h2[k][FRONT_AXLE] * g[k]);
        let acc_rear = rms_of(&|k| h2[k][REAR_AXLE] * g[k]);
        let load_front = rms_of(&|k| h2[k][LOAD_FRONT] * g[k]);
        let load_rear = rms_of(&|k| h2[k][LOAD_REAR] * g[k]);
        let susp_front = rms_of(&|k| h2[k][SUSP_FRONT] * g[k]);
        let susp_rear = rms_of(&|k| h2[k][SUSP_REAR] * g[k]);
        let road_rms = rms_of(&|k| g[k]);
        let dlc_front = load_front / self.static_loads[0];
        let dlc_rear = load_rear / self.static_loads[1];
        let eisenmann = |s: f64| 1.0 + 6.0 * s * s + 3.0 * s.powi(4);
        let (f_lo, f_hi) = road.band_hz(self.speed_m_s);
        let lift_off = [dlc_front, dlc_rear].map(lift_off_probability);
        let warnings = ["front", "rear"]
            .iter()
            .zip([dlc_front, dlc_rear])
            .zip(lift_off)
            .filter(|(_, p)| *p > LIFT_OFF_WARN_PROBABILITY)
            .map(|((axle, dlc), p)| {
                format!(
                    "{axle} tyre: DLC {dlc:.3} gives a Gaussian probability {p:.2e} that the \
                     dynamic load exceeds the static one (the tyre lifts off), above \
                     {LIFT_OFF_WARN_PROBABILITY:e}: the linear model no longer holds on this road \
                     and these figures are not the vehicle's (simulate with tyre lift-off in a \
                     [nonlinear] table)"
                )
            })
            .collect();
        Ok(SpectralResult {
            speed_kmh: self.speed_kmh,
            road: *road,
            iso8608_class: RoadClass::classify(road.gd_n0_m3),
            band_hz: [f_lo, f_hi],
            aw_m_s2: aw,
            comfort: comfort_label(aw)?,
            acc_driver_rms_m_s2: acc_driver,
            acc_front_axle_rms_m_s2: acc_front,
            acc_rear_axle_rms_m_s2: acc_rear,
            tyre_load_rms_front_n: load_front,
            tyre_load_rms_rear_n: load_rear,
            dlc_front,
            dlc_rear,
            eisenmann_front: eisenmann(dlc_front),
            eisenmann_rear: eisenmann(dlc_rear),
            susp_travel_rms_front_m: susp_front,
            susp_travel_rms_rear_m: susp_rear,
            road_rms_m: road_rms,
            grid_points: self.grid.len(),
            rel_error_estimate: rel_err,
            modal: self.modal,
            lift_off_probability: lift_off,
            warnings,
        })
    }

    /// Output PSDs on `road` at the grid frequencies.
    pub fn psd(&self, road: &SpectralRoad) -> Result<SpectralPsd> {
        self.check_road(road)?;
        let g = self.road_psd(road);
        let col = |name: &str, f: &dyn Fn(usize) -> f64| PsdColumn {
            name: name.to_string(),
            values: (0..self.grid.len()).map(f).collect(),
        };
        let g = &g;
        let out = |y: usize| move |k: usize| self.h2[k][y] * g[k];
        Ok(SpectralPsd {
            frequency_hz: self.grid.clone(),
            columns: vec![
                col("psd_road_m2_hz", &|k| g[k]),
                col("psd_acc_driver_wk_m2_s4_hz", &|k| {
                    self.h2[k][DRIVER] * self.wk2[k] * g[k]
                }),
                col("psd_acc_driver_m2_s4_hz", &out(DRIVER)),
                col("psd_acc_front_axle_m2_s4_hz", &out(FRONT_AXLE)),
                col("psd_acc_rear_axle_m2_s4_hz", &out(REAR_AXLE)),
                col("psd_tyre_load_front_n2_hz", &out(LOAD_FRONT)),
                col("psd_tyre_load_rear_n2_hz", &out(LOAD_REAR)),
                col("psd_susp_travel_front_m2_hz", &out(SUSP_FRONT)),
                col("psd_susp_travel_rear_m2_hz", &out(SUSP_REAR)),
            ],
        })
    }
}

/// The spectral figures of `params` at `speed_kmh` on `road`, on the default grid: one
/// eigen-decomposition and a few hundred frequencies (the fast route for sweeps).
pub fn evaluate(params: &BusParams, road: &SpectralRoad, speed_kmh: f64) -> Result<SpectralResult> {
    SpectralModel::new(params, road, speed_kmh, &GridSettings::default())?.response(road)
}

/// Output PSDs of `params` at `speed_kmh` on `road`, on the default grid.
pub fn psd(params: &BusParams, road: &SpectralRoad, speed_kmh: f64) -> Result<SpectralPsd> {
    SpectralModel::new(params, road, speed_kmh, &GridSettings::default())?.psd(road)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn squared_magnitude_equals_the_weighting_response() {
        for w in Weighting::ALL {
            let sq = SquaredMagnitude::of(w);
            for f in [0.05, 0.4, 1.0, 2.37, 5.0, 12.5, 80.0, 300.0] {
                let want = w.response(f).norm_sqr();
                assert!((sq.squared(f) / want - 1.0).abs() < 1e-12, "{w} at {f} Hz");
            }
        }
    }
}
