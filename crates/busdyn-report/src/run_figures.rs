//! The figures of one run (`busdyn simulate --plot DIR`): accelerations of the driver and the
//! axles, tyre loads against the static load and zero, the driver–seat contact force, Welch
//! PSDs of the driver's acceleration (with the ISO 2631-1 Wk weighting) and of the dynamic axle
//! loads, and the road under each wheel; and the road profile itself (the paper's Fig. 3).

use busdyn_core::metrics::Weighting;
use busdyn_core::metrics::psd::{WelchConfig, welch};
use busdyn_core::model::dof;
use busdyn_core::params::G;
use busdyn_core::road::Profile;
use busdyn_core::{Response, Result, Simulation};
use busdyn_plot::{Axis, LineChart, RefLine, Series};

use crate::figures::{NamedFigure, panel_range, plot_error};

/// Highest frequency shown on the PSD figures, Hz: above it the driver's Wk weighting and the
/// tyre loads carry almost no power (the paper's PSDs stop well below).
pub const PSD_MAX_HZ: f64 = 100.0;

/// Label of the time axis.
pub(crate) const TIME: &str = "time t [s]";
/// Label of the frequency axis.
pub(crate) const FREQ: &str = "frequency f [Hz]";
/// Label of acceleration PSDs.
pub(crate) const ACC_PSD: &str = "PSD of z̈_d [(m/s²)²/Hz]";
/// Label of dynamic-load PSDs.
pub(crate) const LOAD_PSD: &str = "PSD of Z_dyn [N²/Hz]";

/// Welch PSDs of one run (MATLAB `pwelch` defaults, as `busdyn simulate --psd` writes them),
/// cut to 0 < f ≤ [`PSD_MAX_HZ`]; values ≤ 0 become gaps (log axes).
#[derive(Debug, Clone)]
pub(crate) struct Spectra {
    /// Bin frequencies, Hz.
    pub freq_hz: Vec<f64>,
    /// Driver acceleration, (m/s²)²/Hz.
    pub driver: Vec<f64>,
    /// Dynamic tyre load Z − Z_st [front, rear], N²/Hz.
    pub load: [Vec<f64>; 2],
}

impl Spectra {
    pub(crate) fn of(r: &Response, static_loads: [f64; 2], dt_s: f64) -> Result<Self> {
        let fs = 1.0 / dt_s;
        let cfg = WelchConfig::matlab_default(r.len());
        let dynamic = |i: usize| -> Vec<f64> {
            r.tyre_load_n[i]
                .iter()
                .map(|z| z - static_loads[i])
                .collect()
        };
        let driver = welch(r.driver_acceleration(), fs, &cfg)?;
        let front = welch(&dynamic(0), fs, &cfg)?;
        let rear = welch(&dynamic(1), fs, &cfg)?;
        let keep: Vec<usize> = (0..driver.freq_hz.len())
            .filter(|&k| driver.freq_hz[k] > 0.0 && driver.freq_hz[k] <= PSD_MAX_HZ)
            .collect();
        let pick = |v: &[f64]| -> Vec<f64> {
            keep.iter()
                .map(|&k| if v[k] > 0.0 { v[k] } else { f64::NAN })
                .collect()
        };
        let s = Self {
            freq_hz: keep.iter().map(|&k| driver.freq_hz[k]).collect(),
            driver: pick(&driver.density),
            load: [pick(&front.density), pick(&rear.density)],
        };
        let empty = [
            ("driver's acceleration", &s.driver),
            ("front axle's dynamic load", &s.load[0]),
            ("rear axle's dynamic load", &s.load[1]),
        ]
        .into_iter()
        .find(|(_, v)| v.iter().all(|x| x.is_nan()));
        if let Some((what, _)) = empty {
            return Err(busdyn_core::BusdynError::signal(
                "run figures",
                format!(
                    "the {what} has no power at any frequency up to {PSD_MAX_HZ} Hz (the road \
                     under the wheels is a straight line, so nothing excites the bus) and its \
                     PSD cannot be drawn on log axes; give a road with roughness (a measured \
                     profile, --class, or the default road) or a bump on it (--bump-height)"
                ),
            ));
        }
        Ok(s)
    }
}

/// Most characters of the road's name in a title: a longer one would run off a 900 px figure
/// (the full description is in the report and on standard output).
const ROAD_TITLE_CHARS: usize = 40;

/// The road's name as a title shows it: the default road says it is the synthetic stand-in;
/// another road's description is cut to [`ROAD_TITLE_CHARS`] with an ellipsis.
pub(crate) fn road_title(road: &str) -> String {
    let default = busdyn_core::road::DEFAULT_ROAD_LABEL;
    if let Some(rest) = road.strip_prefix(default) {
        // Features added to the default road (a bump, a filter) are flagged, not spelled out.
        let more = if rest.starts_with(" + ") {
            " + …"
        } else {
            ""
        };
        return format!("default road (synthetic stand-in){more}");
    }
    if road.chars().count() > ROAD_TITLE_CHARS {
        let cut: String = road.chars().take(ROAD_TITLE_CHARS - 1).collect();
        format!("{}…", cut.trim_end())
    } else {
        road.to_string()
    }
}

/// `name — road: ROAD`, the title of a figure of a run on `road`.
pub(crate) fn titled(name: &str, road: &str) -> String {
    format!("{name} — road: {}", road_title(road))
}

/// Every figure of one run on the road described by `road_label` (the road's
/// [`Profile::describe`], which names the synthetic stand-in as such).
///
/// Errors: the PSD of a run too short for Welch's segments, or a figure the plot crate
/// refuses (named value and what is allowed).
pub fn run_figures(sim: &Simulation, road_label: &str) -> Result<Vec<NamedFigure>> {
    let accelerations = accelerations_figure(sim, road_label)?;
    let tyre_loads = tyre_loads_figure(sim, road_label)?;
    let seat = seat_contact_force_figure(sim, road_label)?;
    let sp = Spectra::of(&sim.response, sim.model.static_loads, sim.run.dt_s)?;
    Ok(vec![
        accelerations,
        tyre_loads,
        seat,
        psd_driver_figure(&sp, road_label)?,
        psd_axle_loads_figure(&sp, road_label)?,
        road_under_wheels_figure(sim, road_label)?,
    ])
}

/// The vertical accelerations of the driver and the axles (Fig. 5, simulated).
fn accelerations_figure(sim: &Simulation, road_label: &str) -> Result<NamedFigure> {
    let r = &sim.response;
    let t = &r.t_s;
    // Vertical accelerations: driver, front axle, rear axle (Table 3's signals; Fig. 5 simulated).
    let acc = [
        ("driver z̈_d [m/s²]", "driver", &r.acceleration[dof::DRIVER]),
        (
            "front axle z̈_fa [m/s²]",
            "front axle",
            &r.acceleration[dof::FRONT_AXLE],
        ),
        (
            "rear axle z̈_ra [m/s²]",
            "rear axle",
            &r.acceleration[dof::REAR_AXLE],
        ),
    ];
    let mut chart = LineChart::new(
        titled("Vertical accelerations", road_label),
        Axis::linear(TIME),
        Axis::linear(acc[0].0),
    );
    for (k, (label, name, v)) in acc.iter().enumerate() {
        if k > 0 {
            chart = chart.panel(Axis::linear(*label));
        }
        chart = chart.series(Series::new(*name, t, v));
    }
    Ok(NamedFigure {
        stem: "accelerations".into(),
        caption: "Vertical accelerations of the driver, the front axle and the rear axle (the \
                  signals of Table 3; the simulated half of Fig. 5)."
            .into(),
        paper_figure: Some("Fig. 5 (simulated)"),
        panels: acc
            .iter()
            .map(|(l, _, v)| panel_range(l, [v.as_slice()], &[]))
            .collect(),
        figure: chart.draw().map_err(plot_error)?,
    })
}

/// The tyre loads per axle against the static load and zero (Fig. 10, nominal case).
fn tyre_loads_figure(sim: &Simulation, road_label: &str) -> Result<NamedFigure> {
    let r = &sim.response;
    let t = &r.t_s;
    let st = sim.model.static_loads;
    // Tyre loads in kN against the static load and zero (loss of contact).
    let kn: [Vec<f64>; 2] =
        std::array::from_fn(|i| r.tyre_load_n[i].iter().map(|z| z / 1e3).collect());
    let labels = ["front tyre load Z_f [kN]", "rear tyre load Z_r [kN]"];
    let mut chart = LineChart::new(
        titled("Tyre loads", road_label),
        Axis::linear(TIME),
        Axis::linear(labels[0]),
    );
    let mut panels = Vec::new();
    for i in 0..2 {
        if i > 0 {
            chart = chart.panel(Axis::linear(labels[i]));
        }
        let s = st[i] / 1e3;
        chart = chart
            .series(Series::new(["front", "rear"][i], t, &kn[i]))
            .reference(RefLine::horizontal(s, format!("static load {s:.1} kN")))
            .reference(RefLine::horizontal(0.0, "zero: loss of contact"));
        panels.push(panel_range(labels[i], [kn[i].as_slice()], &[s, 0.0]));
    }
    Ok(NamedFigure {
        stem: "tyre_loads".into(),
        caption: "Total tyre load per axle, Z = Z_st + Z_dyn, with the static load and the zero \
                  line (a load at zero means the tyre leaves the road)."
            .into(),
        paper_figure: Some("Fig. 10 (nominal case)"),
        panels,
        figure: chart.draw().map_err(plot_error)?,
    })
}

/// The driver–seat contact force against its static value and zero (Fig. 7, nominal case).
fn seat_contact_force_figure(sim: &Simulation, road_label: &str) -> Result<NamedFigure> {
    let r = &sim.response;
    let t = &r.t_s;
    // Driver–seat contact force F = m_d (g + z̈_d): positive while in contact.
    let f_label = "seat contact force F [N]";
    let static_f = sim.model.params.m_d * G;
    let chart = LineChart::new(
        titled("Driver–seat contact force", road_label),
        Axis::linear(TIME),
        Axis::linear(f_label),
    )
    .series(Series::new("driver–seat", t, &r.contact_force_n))
    .reference(RefLine::horizontal(
        static_f,
        format!("static m_d g = {static_f:.0} N"),
    ))
    .reference(RefLine::horizontal(0.0, "zero: driver leaves the seat"));
    Ok(NamedFigure {
        stem: "seat_contact_force".into(),
        caption: "Contact force between driver and seat, F = m_d (g + z̈_d), with its static \
                  value and zero (below zero the driver would leave the seat)."
            .into(),
        paper_figure: Some("Fig. 7 (nominal case)"),
        panels: vec![panel_range(
            f_label,
            [r.contact_force_n.as_slice()],
            &[static_f, 0.0],
        )],
        figure: chart.draw().map_err(plot_error)?,
    })
}

/// The PSD of the driver's acceleration, Wk-weighted, and Wk itself (Fig. 8, nominal case).
fn psd_driver_figure(sp: &Spectra, road_label: &str) -> Result<NamedFigure> {
    // PSDs: the driver's acceleration with its Wk-weighted spectrum and Wk itself.
    let wk: Vec<f64> = sp
        .freq_hz
        .iter()
        .map(|&f| Weighting::Wk.magnitude(f))
        .collect();
    let weighted: Vec<f64> = sp.driver.iter().zip(&wk).map(|(g, w)| g * w * w).collect();
    let wk_label = "Wk weighting |W_k| [-]";
    let chart = LineChart::new(
        titled("PSD of the driver's vertical acceleration", road_label),
        Axis::log10(FREQ),
        Axis::log10(ACC_PSD),
    )
    .series(Series::new("unweighted", &sp.freq_hz, &sp.driver))
    .series(Series::new("Wk-weighted |W_k|² G", &sp.freq_hz, &weighted))
    .panel(Axis::log10(wk_label))
    .series(Series::new("ISO 2631-1 Wk", &sp.freq_hz, &wk));
    Ok(NamedFigure {
        stem: "psd_driver".into(),
        caption: format!(
            "Welch PSD of the driver's vertical acceleration (MATLAB pwelch defaults, up to {PSD_MAX_HZ} Hz), \
             unweighted and weighted by ISO 2631-1 Wk; the lower panel is |W_k| itself."
        ),
        paper_figure: Some("Fig. 8 (nominal case)"),
        panels: vec![
            panel_range(ACC_PSD, [sp.driver.as_slice(), weighted.as_slice()], &[]),
            panel_range(wk_label, [wk.as_slice()], &[]),
        ],
        figure: chart.draw().map_err(plot_error)?,
    })
}

/// The PSDs of the dynamic axle loads (Fig. 11, nominal case).
fn psd_axle_loads_figure(sp: &Spectra, road_label: &str) -> Result<NamedFigure> {
    // PSDs of the dynamic axle loads.
    let chart = LineChart::new(
        titled("PSD of the dynamic axle loads", road_label),
        Axis::log10(FREQ),
        Axis::log10(LOAD_PSD),
    )
    .series(Series::new("front axle", &sp.freq_hz, &sp.load[0]))
    .series(Series::new("rear axle", &sp.freq_hz, &sp.load[1]));
    Ok(NamedFigure {
        stem: "psd_axle_loads".into(),
        caption: "Welch PSD of the dynamic tyre load Z − Z_st of each axle.".into(),
        paper_figure: Some("Fig. 11 (nominal case)"),
        panels: vec![panel_range(
            LOAD_PSD,
            [sp.load[0].as_slice(), sp.load[1].as_slice()],
            &[],
        )],
        figure: chart.draw().map_err(plot_error)?,
    })
}

/// The road under the front and rear wheels.
fn road_under_wheels_figure(sim: &Simulation, road_label: &str) -> Result<NamedFigure> {
    let r = &sim.response;
    let t = &r.t_s;
    // The road under each wheel, mm.
    let mm: [Vec<f64>; 2] = std::array::from_fn(|i| r.road_m[i].iter().map(|z| z * 1e3).collect());
    let road_y = "road elevation ζ [mm]";
    let chart = LineChart::new(
        titled("Road under the wheels", road_label),
        Axis::linear(TIME),
        Axis::linear(road_y),
    )
    .series(Series::new("under the front wheel ζ_1", t, &mm[0]))
    .series(Series::new("under the rear wheel ζ_2", t, &mm[1]));
    Ok(NamedFigure {
        stem: "road_under_wheels".into(),
        caption: format!(
            "Road elevation under the front and rear wheels at {} km/h: the rear wheel sees the \
             front wheel's road one wheelbase later.",
            sim.run.speed_kmh
        ),
        paper_figure: None,
        panels: vec![panel_range(
            road_y,
            [mm[0].as_slice(), mm[1].as_slice()],
            &[],
        )],
        figure: chart.draw().map_err(plot_error)?,
    })
}

/// The road profile: elevation against distance, both tracks when it has two (the paper's
/// Fig. 3).
pub fn road_figure(profile: &Profile) -> Result<NamedFigure> {
    let x = &profile.distance_m;
    let mm = |v: &[f64]| -> Vec<f64> { v.iter().map(|z| z * 1e3).collect() };
    let y_label = "elevation [mm]";
    let inplane = mm(&profile.elevation_m);
    let tracks = profile.tracks_m.as_ref().map(|(l, r)| (mm(l), mm(r)));
    let mut chart = LineChart::new(
        format!("Road profile — {}", road_title(&profile.label())),
        Axis::linear("distance x [m]"),
        Axis::linear(y_label),
    );
    let mut drawn: Vec<&[f64]> = Vec::new();
    if let Some((l, r)) = &tracks {
        chart = chart
            .series(Series::new("left track", x, l))
            .series(Series::new("right track", x, r))
            .series(Series::new("in-plane (average)", x, &inplane));
        drawn.extend([l.as_slice(), r.as_slice()]);
    } else {
        chart = chart.series(Series::new("in-plane track", x, &inplane));
    }
    drawn.push(&inplane);
    Ok(NamedFigure {
        stem: "road_profile".into(),
        caption: format!(
            "Longitudinal road profile: {} ({} points).",
            profile.label(),
            profile.len()
        ),
        paper_figure: Some("Fig. 3"),
        panels: vec![panel_range(y_label, drawn, &[])],
        figure: chart.draw().map_err(plot_error)?,
    })
}
