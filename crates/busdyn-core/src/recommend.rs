//! The design recommendation the paper set out to give: over a set of design points (from a
//! sweep, time-domain or spectral), the Pareto-optimal designs for driver comfort (a_w) and
//! road load (DLC and, when known, CF per axle; suspension travel on request), each flagged with
//! its ISO 2631-1 comfort label and the EU road-friendly criteria from a modal analysis, the
//! design recommended under a stated rule, and a plain-language summary with the numbers.
//! See docs/frequency-domain.md, "Recommendation".

use serde::{Deserialize, Serialize};

use crate::error::{BusdynError, Result};
use crate::freq::modal::{ROAD_FRIENDLY_MAX_HZ, ROAD_FRIENDLY_MIN_DAMPING, RoadFriendly, modes};
use crate::metrics::comfort_label::{ComfortLabel, comfort_label};
use crate::params::BusParams;

/// One coordinate of a design point (an axis value, e.g. `stiffness_pct = -25`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coordinate {
    /// Axis name with unit (`stiffness_pct`, `speed_kmh`).
    pub name: String,
    /// Value on that axis.
    pub value: f64,
}

/// One evaluated design: where it is, its parameters and what it gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignPoint {
    /// Grid coordinates, in axis order.
    pub coords: Vec<Coordinate>,
    /// The vehicle parameters of the design (for its modal analysis).
    pub params: BusParams,
    /// ISO 2631-1 weighted r.m.s. driver acceleration a_w, m/s².
    pub aw_m_s2: f64,
    /// Dynamic load coefficient, front axle.
    pub dlc_front: f64,
    /// Dynamic load coefficient, rear axle.
    pub dlc_rear: f64,
    /// Crest factor Z_max/Z_st, front axle (time domain only).
    pub cf_front: Option<f64>,
    /// Crest factor, rear axle (time domain only).
    pub cf_rear: Option<f64>,
    /// Suspension travel figure (e.g. the larger axle's r.m.s. travel), m.
    pub susp_travel_m: Option<f64>,
    /// Comfort label; computed from a_w (ISO 2631-1 Annex C) when absent.
    pub comfort: Option<ComfortLabel>,
}

/// The rule that picks one design: the lowest a_w among the designs whose DLC on each axle is
/// within `dlc_tolerance_pct` of that axle's lowest DLC over all designs (and, if
/// `require_road_friendly`, that meet the road-friendly criteria).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecommendRule {
    /// Allowed excess over each axle's lowest DLC, per cent (0: only the lowest-DLC designs;
    /// very large: simply the lowest a_w).
    pub dlc_tolerance_pct: f64,
    /// Consider only designs meeting the EU road-friendly criteria.
    pub require_road_friendly: bool,
}

impl Default for RecommendRule {
    /// Within 5 % of the lowest DLC on each axle, road-friendly designs only.
    fn default() -> Self {
        Self {
            dlc_tolerance_pct: 5.0,
            require_road_friendly: true,
        }
    }
}

impl RecommendRule {
    /// The rule in words.
    pub fn describe(&self) -> String {
        format!(
            "lowest a_w among {}designs whose DLC on each axle is within {} % of that axle's \
             lowest DLC",
            if self.require_road_friendly {
                "road-friendly "
            } else {
                ""
            },
            fmt_g(self.dlc_tolerance_pct)
        )
    }
}

/// Settings of [`recommend`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecommendConfig {
    /// How the recommended design is chosen.
    pub rule: RecommendRule,
    /// Add suspension travel to the Pareto objectives (every point must then carry it).
    pub include_travel: bool,
}

/// One design with its flags.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignAssessment {
    /// The design as given (with its comfort label filled in).
    #[serde(flatten)]
    pub point: DesignPoint,
    /// EU road-friendly criteria from the design's modal analysis.
    pub road_friendly: RoadFriendly,
    /// On the Pareto front of the objectives.
    pub pareto_optimal: bool,
    /// DLC on both axles within the rule's tolerance of the lowest.
    pub within_load_tolerance: bool,
}

/// Range of one quantity over the designs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Extreme {
    /// Quantity (`aw_m_s2`, `dlc_front`, `cf_rear`, …).
    pub quantity: String,
    /// Lowest value.
    pub min: f64,
    /// Highest value.
    pub max: f64,
    /// Index of the (first) design with the lowest value.
    pub argmin: usize,
}

/// What [`recommend`] returns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Recommendation {
    /// Every design with its flags, in the order given.
    pub designs: Vec<DesignAssessment>,
    /// The objectives minimised (`aw_m_s2`, `dlc_front`, `dlc_rear`, `cf_front`, `cf_rear`,
    /// `susp_travel_m`).
    pub objectives: Vec<String>,
    /// Indices of the Pareto-optimal designs, by ascending a_w.
    pub front: Vec<usize>,
    /// Index of the recommended design, `None` if no design meets the rule.
    pub choice: Option<usize>,
    /// The rule, in words.
    pub rule: String,
    /// Range and minimiser of each objective.
    pub extremes: Vec<Extreme>,
    /// Per axle [front, rear]: whether DLC and CF are lowest at the same design (`None` without
    /// CF).
    pub dlc_cf_same_minimiser: Option<[bool; 2]>,
    /// The trade-off and the choice in plain language, with the numbers.
    pub summary: String,
}

fn fmt_g(v: f64) -> String {
    if v == v.round() && v.abs() < 1e9 {
        format!("{v:.0}")
    } else {
        format!("{v}")
    }
}

fn coords_text(p: &DesignPoint) -> String {
    if p.coords.is_empty() {
        return "the base design".to_string();
    }
    p.coords
        .iter()
        .map(|c| format!("{} = {}", c.name, fmt_g(c.value)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn check_point(i: usize, p: &DesignPoint, cf: bool, travel: bool) -> Result<()> {
    let place = |what: &str| format!("design {i} ({}): {what}", coords_text(p));
    let positive = |name: &str, v: f64| {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(BusdynError::invalid(place(name), v, "a finite value >= 0"))
        }
    };
    positive("a_w (m/s^2)", p.aw_m_s2)?;
    positive("DLC front", p.dlc_front)?;
    positive("DLC rear", p.dlc_rear)?;
    if let Some(c) = p.coords.iter().find(|c| !c.value.is_finite()) {
        return Err(BusdynError::invalid(
            place(&format!("coordinate {}", c.name)),
            c.value,
            "a finite value",
        ));
    }
    let presence = |name: &str, v: Option<f64>, wanted: bool, why: &str| match (v, wanted) {
        (Some(x), true) => positive(name, x),
        (None, false) | (Some(_), false) => Ok(()),
        (None, true) => Err(BusdynError::invalid(
            place(name),
            "missing",
            why.to_string(),
        )),
    };
    presence(
        "CF front",
        p.cf_front,
        cf,
        "a value on every design or on none (the first design has CF)",
    )?;
    presence(
        "CF rear",
        p.cf_rear,
        cf,
        "a value on every design or on none (the first design has CF)",
    )?;
    if !cf && (p.cf_front.is_some() || p.cf_rear.is_some()) {
        return Err(BusdynError::invalid(
            place("CF"),
            "present",
            "a value on every design or on none (the first design has no CF)",
        ));
    }
    presence(
        "suspension travel (m)",
        p.susp_travel_m,
        travel,
        "a value on every design when travel is an objective",
    )
}

/// Does `a` dominate `b` (no worse in every objective, better in one)?
fn dominates(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
}

/// The Pareto set, the recommended design under `config.rule` and the summary, over `points`.
pub fn recommend(points: &[DesignPoint], config: &RecommendConfig) -> Result<Recommendation> {
    let first = points.first().ok_or_else(|| {
        BusdynError::invalid("design points", "none", "at least one design point")
    })?;
    let tol = config.rule.dlc_tolerance_pct;
    if !(tol.is_finite() && tol >= 0.0) {
        return Err(BusdynError::invalid(
            "DLC tolerance (%)",
            tol,
            "a finite percentage >= 0",
        ));
    }
    let has_cf = first.cf_front.is_some() || first.cf_rear.is_some();
    for (i, p) in points.iter().enumerate() {
        check_point(i, p, has_cf, config.include_travel)?;
    }
    let mut objectives = vec!["aw_m_s2", "dlc_front", "dlc_rear"];
    if has_cf {
        objectives.extend(["cf_front", "cf_rear"]);
    }
    if config.include_travel {
        objectives.push("susp_travel_m");
    }
    let value = |p: &DesignPoint, q: &str| -> f64 {
        match q {
            "aw_m_s2" => p.aw_m_s2,
            "dlc_front" => p.dlc_front,
            "dlc_rear" => p.dlc_rear,
            "cf_front" => p.cf_front.unwrap_or(f64::NAN),
            "cf_rear" => p.cf_rear.unwrap_or(f64::NAN),
            _ => p.susp_travel_m.unwrap_or(f64::NAN),
        }
    };
    let obj: Vec<Vec<f64>> = points
        .iter()
        .map(|p| objectives.iter().map(|q| value(p, q)).collect())
        .collect();
    let pareto: Vec<bool> = (0..points.len())
        .map(|i| !(0..points.len()).any(|j| j != i && dominates(&obj[j], &obj[i])))
        .collect();
    let extremes: Vec<Extreme> = objectives
        .iter()
        .enumerate()
        .map(|(k, q)| {
            let mut e = Extreme {
                quantity: q.to_string(),
                min: f64::INFINITY,
                max: f64::NEG_INFINITY,
                argmin: 0,
            };
            for (i, o) in obj.iter().enumerate() {
                if o[k] < e.min {
                    e.min = o[k];
                    e.argmin = i;
                }
                e.max = e.max.max(o[k]);
            }
            e
        })
        .collect();
    let min_dlc = [extremes[1].min, extremes[2].min];
    let within = |p: &DesignPoint| {
        let f = 1.0 + tol / 100.0;
        p.dlc_front <= min_dlc[0] * f && p.dlc_rear <= min_dlc[1] * f
    };
    let mut designs = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        let modal = modes(&p.params).map_err(|e| BusdynError::InCase {
            case: format!("design {i} ({})", coords_text(p)),
            error: Box::new(e),
        })?;
        let mut point = p.clone();
        if point.comfort.is_none() {
            point.comfort = Some(comfort_label(p.aw_m_s2)?);
        }
        designs.push(DesignAssessment {
            within_load_tolerance: within(p),
            point,
            road_friendly: modal.road_friendly,
            pareto_optimal: pareto[i],
        });
    }
    let mut front: Vec<usize> = (0..points.len()).filter(|&i| pareto[i]).collect();
    front.sort_by(|&a, &b| points[a].aw_m_s2.total_cmp(&points[b].aw_m_s2));
    let choice = designs
        .iter()
        .enumerate()
        .filter(|(_, d)| {
            d.within_load_tolerance
                && (!config.rule.require_road_friendly || d.road_friendly.road_friendly)
        })
        .min_by(|(_, a), (_, b)| a.point.aw_m_s2.total_cmp(&b.point.aw_m_s2))
        .map(|(i, _)| i);
    let dlc_cf_same_minimiser = has_cf.then(|| {
        [
            extremes[1].argmin == extremes[3].argmin
                || points[extremes[3].argmin].dlc_front == extremes[1].min,
            extremes[2].argmin == extremes[4].argmin
                || points[extremes[4].argmin].dlc_rear == extremes[2].min,
        ]
    });
    let mut rec = Recommendation {
        designs,
        objectives: objectives.iter().map(|s| s.to_string()).collect(),
        front,
        choice,
        rule: config.rule.describe(),
        extremes,
        dlc_cf_same_minimiser,
        summary: String::new(),
    };
    rec.summary = summary(&rec, config);
    Ok(rec)
}

fn summary(r: &Recommendation, config: &RecommendConfig) -> String {
    let d = &r.designs;
    let at = |i: usize| coords_text(&d[i].point);
    let n = d.len();
    let mut s = Vec::new();
    s.push(format!(
        "{n} design{} evaluated.",
        if n == 1 { "" } else { "s" }
    ));
    for e in &r.extremes {
        let (label, unit, prec) = match e.quantity.as_str() {
            "aw_m_s2" => ("a_w", " m/s^2", 3),
            "dlc_front" => ("DLC front", "", 4),
            "dlc_rear" => ("DLC rear", "", 4),
            "cf_front" => ("CF front", "", 3),
            "cf_rear" => ("CF rear", "", 3),
            _ => ("suspension travel", " mm", 2),
        };
        let k = if unit == " mm" { 1e3 } else { 1.0 };
        s.push(format!(
            "{label} ranges {:.prec$}-{:.prec$}{unit}, lowest at {}.",
            e.min * k,
            e.max * k,
            at(e.argmin)
        ));
    }
    let aw_min = r.extremes[0].argmin;
    let (dlc_f, dlc_r) = (r.extremes[1].argmin, r.extremes[2].argmin);
    if aw_min == dlc_f && aw_min == dlc_r {
        s.push("Comfort and road load agree: one design has the lowest a_w and the lowest DLC on both axles.".into());
    } else {
        s.push(format!(
            "Comfort and road load pull apart: the lowest-a_w design has DLC {:.4}/{:.4} \
             (front/rear) against the lowest {:.4}/{:.4}.",
            d[aw_min].point.dlc_front,
            d[aw_min].point.dlc_rear,
            r.extremes[1].min,
            r.extremes[2].min
        ));
    }
    match r.dlc_cf_same_minimiser {
        Some(same) => {
            let axle = |k: usize, name: &str| {
                let (dlc, cf) = (&r.extremes[1 + k], &r.extremes[3 + k]);
                if same[k] {
                    format!("on the {name} axle DLC and CF are lowest at the same design ({})", at(dlc.argmin))
                } else {
                    format!(
                        "on the {name} axle DLC is lowest at {} but CF at {}",
                        at(dlc.argmin),
                        at(cf.argmin)
                    )
                }
            };
            let verdict = if same[0] && same[1] {
                "DLC and CF are minimised by the same settings"
            } else if !same[0] && !same[1] {
                "DLC and CF are not minimised by the same settings (as the paper found)"
            } else {
                "DLC and CF are minimised by the same settings on one axle only"
            };
            s.push(format!("{verdict}: {}; {}.", axle(0, "front"), axle(1, "rear")));
        }
        None => s.push(
            "CF is not available (spectral results): whether DLC and CF share their best settings needs time-domain results."
                .into(),
        ),
    }
    s.push(format!(
        "{} of {n} designs {} Pareto-optimal for ({}).",
        r.front.len(),
        if r.front.len() == 1 { "is" } else { "are" },
        r.objectives.join(", ")
    ));
    let friendly = d.iter().filter(|x| x.road_friendly.road_friendly).count();
    let (fmin, fmax) = d
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (
                a.min(x.road_friendly.body_bounce_hz),
                b.max(x.road_friendly.body_bounce_hz),
            )
        });
    let (zmin, zmax) = d
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (
                a.min(x.road_friendly.body_bounce_damping_ratio),
                b.max(x.road_friendly.body_bounce_damping_ratio),
            )
        });
    s.push(format!(
        "{friendly} of {n} designs {} the EU road-friendly criteria (body bounce at most \
         {ROAD_FRIENDLY_MAX_HZ} Hz and damping ratio at least {:.0} %; here {fmin:.2}-{fmax:.2} Hz, \
         {:.0}-{:.0} %).",
        if friendly == 1 { "meets" } else { "meet" },
        100.0 * ROAD_FRIENDLY_MIN_DAMPING,
        100.0 * zmin,
        100.0 * zmax
    ));
    match r.choice {
        Some(i) => {
            let p = &d[i].point;
            let cf = match (p.cf_front, p.cf_rear) {
                (Some(f), Some(b)) => format!(", CF {f:.3}/{b:.3}"),
                _ => String::new(),
            };
            s.push(format!(
                "Recommended ({}): {}: a_w {:.3} m/s^2 ({}), DLC {:.4}/{:.4}{cf}, body bounce \
                 {:.2} Hz with {:.0} % damping{}.",
                r.rule,
                at(i),
                p.aw_m_s2,
                p.comfort.map_or("", |c| c.as_str()),
                p.dlc_front,
                p.dlc_rear,
                d[i].road_friendly.body_bounce_hz,
                100.0 * d[i].road_friendly.body_bounce_damping_ratio,
                if d[i].pareto_optimal {
                    ", Pareto-optimal"
                } else {
                    ""
                }
            ));
        }
        None => s.push(format!(
            "No design meets the rule ({}){}; widen the DLC tolerance{}.",
            r.rule,
            if config.rule.require_road_friendly && friendly == 0 {
                " because none is road-friendly"
            } else {
                ""
            },
            if config.rule.require_road_friendly {
                " or drop the road-friendly requirement"
            } else {
                ""
            }
        )),
    }
    s.join(" ")
}
