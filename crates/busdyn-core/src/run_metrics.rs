//! The metrics of one run (docs/metrics.md, "What a run reports"), computed the same way for
//! `simulate` and for every sweep case: the driver's ISO 2631-1 comfort figures, the paper's
//! Table 3 statistics, and the road-load figures of each axle.

use serde::Serialize;

use crate::energy::Dissipation;
use crate::error::{BusdynError, Result};
use crate::excitation::RoadReference;
use crate::metrics::comfort::ComfortMetrics;
use crate::metrics::road_load::{AxleLoadMetrics, spatial_damage_95};
use crate::metrics::stats::SignalStats;
use crate::metrics::weighting::Weighting;
use crate::model::Model;
use crate::nonlinear::NonlinearEvents;
use crate::params::G;
use crate::run::{InitialState, Response, RunConfig};

/// Damage exponent n of the generalised fourth-power law used by default.
pub const DAMAGE_EXPONENT: f64 = 4.0;

/// Largest dynamic load coefficient a run may report. A DLC of 1 already means tyre loads that
/// swing by their static value (lift-off at every second bump); 100 is no vehicle on a road but
/// an integration that grew without bound or a road in the wrong unit.
pub const MAX_PLAUSIBLE_DLC: f64 = 100.0;

/// Largest r.m.s. vertical acceleration (driver or axle) a run may report, m/s² (about 1 000 g).
pub const MAX_PLAUSIBLE_ACCELERATION_M_S2: f64 = 1e4;

/// Everything busdyn reports about one run.
#[derive(Debug, Clone, Serialize)]
pub struct RunMetrics {
    /// ISO 2631-1 comfort metrics of the driver's vertical acceleration (Wk, seat surface);
    /// `None` when the run cannot give them (sampled below what Wk needs, or shorter than the
    /// 1 s running-r.m.s. window) — `skipped` then says why.
    pub comfort: Option<ComfortMetrics>,
    /// Metrics that could not be computed for this run, each with the reason.
    pub skipped: Vec<String>,
    /// Table 3 statistics of the driver's vertical acceleration, m/s².
    pub driver_acceleration: SignalStats,
    /// Table 3 statistics of the front axle's vertical acceleration, m/s².
    pub front_axle_acceleration: SignalStats,
    /// Table 3 statistics of the rear axle's vertical acceleration, m/s².
    pub rear_axle_acceleration: SignalStats,
    /// Road-load figures of the front axle.
    pub front_axle_load: AxleLoadMetrics,
    /// Road-load figures of the rear axle.
    pub rear_axle_load: AxleLoadMetrics,
    /// 95th-percentile aggregate-force (spatial) damage factor of both axles, exponent n;
    /// `None` when the run is too short for the rear axle to reach where the front axle was.
    pub spatial_damage_95: Option<f64>,
    /// Smallest driver–seat contact force m_d (g + z̈_d), N.
    pub seat_contact_min_n: f64,
    /// Fraction of samples with no driver–seat contact (force ≤ 0).
    pub seat_contact_loss_fraction: f64,
    /// Mean dissipated power per damper and tyre, energy per km and the energy balance.
    pub dissipation: Dissipation,
    /// Lift-offs, separations and stop impacts of a nonlinear run; `None` for a linear run.
    pub events: Option<NonlinearEvents>,
    /// Datum, start and mean grade of the road under the wheels; `None` for metrics of
    /// histories that came without their sampled road.
    pub road: Option<RoadReference>,
    /// What the road's reference tells the user (see [`RoadReference::warnings`]).
    #[serde(skip)]
    road_warnings: Vec<String>,
    /// Notes on how the run was integrated that a user must see (an RK4 step near the stability
    /// limit of a nonlinear model); empty for most runs.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub solver_notes: Vec<String>,
}

/// What [`RunMetrics::compute`] reads besides the time histories it always needs.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunExtras<'a> {
    /// The driver–seat contact force, N, when the model clips it (seat separation); otherwise
    /// it is `m_d (g + z̈_d)`.
    pub seat_contact_force_n: Option<&'a [f64]>,
    /// The run's dissipation.
    pub dissipation: Dissipation,
    /// The run's nonlinear events.
    pub events: Option<NonlinearEvents>,
    /// The road's datum, start and grade under the wheels.
    pub road: Option<RoadReference>,
}

impl RunMetrics {
    /// Metrics from the time histories of a run: driver and axle accelerations (m/s²), tyre
    /// loads (N, as clipped by a nonlinear model), and the `extras` of the run.
    pub fn compute(
        model: &Model,
        run: &RunConfig,
        driver_acc: &[f64],
        axle_acc: [&[f64]; 2],
        tyre_load: [&[f64]; 2],
        extras: RunExtras<'_>,
    ) -> Result<Self> {
        let fs = 1.0 / run.dt_s;
        let mut skipped = Vec::new();
        // A record too short or too coarse for the weighting still has its road-load figures.
        let comfort = match ComfortMetrics::compute(driver_acc, fs, Weighting::Wk) {
            Ok(c) => Some(c),
            Err(e @ BusdynError::Signal { .. }) => {
                skipped.push(format!("ISO 2631-1 comfort metrics of the driver ({e})"));
                None
            }
            Err(e) => return Err(e),
        };
        let driver_stats = match comfort {
            // The comfort figures checked the record already.
            Some(_) => SignalStats::of_checked(driver_acc),
            None => SignalStats::of(driver_acc)?,
        };
        let st = model.static_loads;
        let n = DAMAGE_EXPONENT;
        let front_axle_load = AxleLoadMetrics::compute(tyre_load[0], st[0], n)?;
        let rear_axle_load = AxleLoadMetrics::compute(tyre_load[1], st[1], n)?;
        let delay = model.params.wheelbase() / run.speed_m_s();
        // The loads are validated above, so the only failure left is a record shorter than the
        // wheelbase delay, which leaves no road location both axles crossed.
        let spatial =
            spatial_damage_95(tyre_load[0], st[0], tyre_load[1], st[1], run.dt_s, delay, n).ok();
        let m_d = model.params.m_d;
        let mut min_contact = f64::INFINITY;
        let mut lost = 0usize;
        let mut count = |f: f64| {
            min_contact = min_contact.min(f);
            if f <= 0.0 {
                lost += 1;
            }
        };
        match extras.seat_contact_force_n {
            Some(forces) => forces.iter().for_each(|&f| count(f)),
            None => driver_acc.iter().for_each(|&a| count(m_d * (G + a))),
        }
        let mut solver_notes = Vec::new();
        if extras.events.is_some() && run.solver.kind == crate::solver::SolverKind::Rk4 {
            let step = run.dt_s / f64::from(run.solver.rk4_substeps.max(1));
            solver_notes.extend(crate::solver::stability::nonlinear_rk4_warning(model, step));
        }
        let m = Self {
            comfort,
            skipped,
            driver_acceleration: driver_stats,
            front_axle_acceleration: SignalStats::of(axle_acc[0])?,
            rear_axle_acceleration: SignalStats::of(axle_acc[1])?,
            front_axle_load,
            rear_axle_load,
            spatial_damage_95: spatial,
            seat_contact_min_n: min_contact,
            seat_contact_loss_fraction: lost as f64 / driver_acc.len() as f64,
            dissipation: extras.dissipation,
            events: extras.events,
            road: extras.road,
            road_warnings: extras.road.map_or_else(Vec::new, |r| {
                let mut w = r.warnings();
                if run.initial == InitialState::Zero {
                    w.extend(r.zero_start_warning());
                }
                w
            }),
            solver_notes,
        };
        m.check_plausible()?;
        Ok(m)
    }

    /// Refuse figures that cannot be a result: a non-finite one (a history that overflowed),
    /// a DLC above [`MAX_PLAUSIBLE_DLC`] or an r.m.s. acceleration above
    /// [`MAX_PLAUSIBLE_ACCELERATION_M_S2`]. The one check of every run's metrics, so such a
    /// figure is an error and never a table row.
    fn check_plausible(&self) -> Result<()> {
        let mut figures: Vec<(&str, f64)> = Vec::with_capacity(40);
        for (name, s) in [
            ("driver acceleration", &self.driver_acceleration),
            ("front axle acceleration", &self.front_axle_acceleration),
            ("rear axle acceleration", &self.rear_axle_acceleration),
        ] {
            figures.extend([
                (name, s.max),
                (name, s.min),
                (name, s.rms),
                (name, s.dispersion),
            ]);
        }
        for (name, a) in [
            ("front axle load", &self.front_axle_load),
            ("rear axle load", &self.rear_axle_load),
        ] {
            figures.extend([
                (name, a.std_n),
                (name, a.max_n),
                (name, a.dlc),
                (name, a.crest_factor),
                (name, a.eisenmann),
                (name, a.power_mean_factor),
            ]);
        }
        if let Some(c) = &self.comfort {
            let w = "ISO 2631-1 comfort";
            figures.extend([
                (w, c.aw),
                (w, c.aw_freq),
                (w, c.mtvv),
                (w, c.vdv),
                (w, c.evdv),
            ]);
        }
        figures.extend(self.spatial_damage_95.map(|d| ("spatial damage factor", d)));
        figures.push(("driver-seat contact force", self.seat_contact_min_n));
        let d = &self.dissipation;
        figures.extend([
            ("dissipated power", d.total_mean_power_w),
            ("dissipated energy per km", d.energy_per_km_j),
        ]);
        let why = "the integration grew without bound (an explicit step beyond its stability \
                   limit, parameters many orders of magnitude apart) or the road is not in metres";
        if let Some((name, v)) = figures.iter().find(|(_, v)| !v.is_finite()) {
            return Err(BusdynError::Numerical {
                what: "run metrics".into(),
                message: format!("a figure of the {name} is {v}: {why}"),
            });
        }
        for (axle, a) in [
            ("front", &self.front_axle_load),
            ("rear", &self.rear_axle_load),
        ] {
            if a.dlc > MAX_PLAUSIBLE_DLC {
                return Err(BusdynError::Numerical {
                    what: "run metrics".into(),
                    message: format!(
                        "the {axle} axle's DLC is {:e}, above {MAX_PLAUSIBLE_DLC} (tyre loads \
                         swinging by {MAX_PLAUSIBLE_DLC} times their static value cannot come from \
                         a vehicle on a road): {why}",
                        a.dlc
                    ),
                });
            }
        }
        for (name, s) in [
            ("driver", &self.driver_acceleration),
            ("front axle", &self.front_axle_acceleration),
            ("rear axle", &self.rear_axle_acceleration),
        ] {
            if s.rms > MAX_PLAUSIBLE_ACCELERATION_M_S2 {
                return Err(BusdynError::Numerical {
                    what: "run metrics".into(),
                    message: format!(
                        "the {name}'s r.m.s. acceleration is {:e} m/s², above \
                         {MAX_PLAUSIBLE_ACCELERATION_M_S2:e} m/s² (about 1 000 g): {why}",
                        s.rms
                    ),
                });
            }
        }
        Ok(())
    }

    /// Metrics of a full [`Response`].
    pub fn of_response(model: &Model, run: &RunConfig, r: &Response) -> Result<Self> {
        use crate::model::dof;
        Self::compute(
            model,
            run,
            r.driver_acceleration(),
            [
                &r.acceleration[dof::FRONT_AXLE],
                &r.acceleration[dof::REAR_AXLE],
            ],
            [&r.tyre_load_n[0], &r.tyre_load_n[1]],
            RunExtras {
                seat_contact_force_n: r.nonlinear.as_ref().map(|_| r.contact_force_n.as_slice()),
                dissipation: r.dissipation,
                events: r.nonlinear.as_ref().map(|n| n.events),
                road: Some(r.road_reference),
            },
        )
    }

    /// Warnings a user must see: loss of tyre or seat contact (the linear model is then no
    /// longer valid) and the ISO 2631-1 indicators that the basic method is not enough.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = self.road_warnings.clone();
        // A clipped load or contact force never goes below zero: then the model (nonlinear)
        // is still valid and the user only learns how often contact is lost.
        for (name, a) in [
            ("front", &self.front_axle_load),
            ("rear", &self.rear_axle_load),
        ] {
            if a.min_n >= 0.0 {
                if a.zero_load_fraction > 0.0 {
                    w.push(format!(
                        "{name} tyre is airborne in {:.2} % of samples (the nonlinear model clips its load at zero)",
                        100.0 * a.zero_load_fraction
                    ));
                }
            } else if a.zero_load_fraction > 0.0 {
                w.push(format!(
                    "{name} tyre load reaches zero in {:.2} % of samples (min {:.0} N): the wheel leaves the road and the linear model is no longer valid",
                    100.0 * a.zero_load_fraction,
                    a.min_n
                ));
            }
        }
        if self.spatial_damage_95.is_none() {
            w.push("spatial damage factor unavailable: the run ends before the rear axle reaches the road the front axle crossed (lengthen the run or raise the speed)".to_string());
        }
        if self.seat_contact_loss_fraction > 0.0 && self.seat_contact_min_n >= 0.0 {
            w.push(format!(
                "the driver leaves the cushion in {:.2} % of samples",
                100.0 * self.seat_contact_loss_fraction
            ));
        } else if self.seat_contact_loss_fraction > 0.0 {
            w.push(format!(
                "driver-seat contact is lost in {:.2} % of samples (min force {:.1} N): the model's equations assume permanent contact",
                100.0 * self.seat_contact_loss_fraction,
                self.seat_contact_min_n
            ));
        }
        for s in &self.skipped {
            w.push(format!("skipped: {s}"));
        }
        w.extend(self.solver_notes.iter().cloned());
        if let Some(c) = self.comfort.as_ref().filter(|c| !c.basic_method_sufficient) {
            w.push(format!(
                "ISO 2631-1 6.2/6.3: the basic (r.m.s.) method may underestimate this vibration (crest factor {:.2}, MTVV/a_w {:.2}, VDV/(a_w T^1/4) {:.2}); see MTVV and VDV",
                c.crest_factor.unwrap_or(f64::NAN),
                c.mtvv_ratio.unwrap_or(f64::NAN),
                c.vdv_ratio.unwrap_or(f64::NAN)
            ));
        }
        w
    }
}
