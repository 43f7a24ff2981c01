//! The paper's one-at-a-time overlays through nominal: for the stiffness line (damping at
//! nominal) and the damping line (stiffness at nominal) of the grid, one curve per level —
//! driver acceleration (Fig. 6a/b), seat contact force (Fig. 7), PSD of the driver's
//! acceleration (Fig. 8a/b), tyre forces (Fig. 10) and PSD of the dynamic axle load
//! (Fig. 11a/b). Only the cases on those two lines are simulated again, with histories, one at
//! a time; each keeps only the few signals drawn, so memory does not grow with the grid.

use std::sync::atomic::{AtomicBool, Ordering};

use busdyn_core::sweep::{CaseResult, PaperGrid, SweepResult, SweepSpec};
use busdyn_core::{BusdynError, Result, RunConfig, simulate};
use busdyn_plot::{Axis, LineChart, RefLine, Series};

use crate::figures::{NamedFigure, level_label, panel_range, plot_error};
use crate::run_figures::{ACC_PSD, FREQ, Spectra, TIME, titled};

/// Most levels drawn on one overlay: more curves than this cannot be told apart. Finer grids
/// show evenly spaced levels, always with both ends and nominal.
pub const MAX_LEVELS: usize = 7;

/// What is kept of one re-simulated case: the signals the overlays draw.
struct Level {
    label: String,
    t: Vec<f64>,
    driver: Vec<f64>,
    seat: Vec<f64>,
    tyre_kn: [Vec<f64>; 2],
    static_kn: [f64; 2],
    spectra: Spectra,
}

/// The indices drawn of a line of `n` levels with nominal at `nominal`.
fn chosen(n: usize, nominal: usize) -> Vec<usize> {
    if n <= MAX_LEVELS {
        return (0..n).collect();
    }
    let mut idx: Vec<usize> = (0..MAX_LEVELS - 1)
        .map(|k| (k * (n - 1) + (MAX_LEVELS - 2) / 2) / (MAX_LEVELS - 2))
        .map(|i| i.min(n - 1))
        .collect();
    idx.push(nominal);
    idx.sort_unstable();
    idx.dedup();
    idx
}

fn resimulate(spec: &SweepSpec, case: &CaseResult, pct: f64) -> Result<Level> {
    let road = spec.road.build(case.seed, case.class)?;
    let run = RunConfig {
        speed_kmh: case.speed_kmh,
        ..spec.run
    };
    let sim = simulate(&case.vehicle(), &road, &run)?;
    let r = &sim.response;
    let st = sim.model.static_loads;
    Ok(Level {
        label: level_label(pct),
        spectra: Spectra::of(r, st, run.dt_s)?,
        t: r.t_s.clone(),
        driver: r.driver_acceleration().to_vec(),
        seat: r.contact_force_n.clone(),
        tyre_kn: std::array::from_fn(|i| r.tyre_load_n[i].iter().map(|z| z / 1e3).collect()),
        static_kn: [st[0] / 1e3, st[1] / 1e3],
    })
}

/// The overlays of a sweep on the paper's grid (stiffness × damping in %, with a nominal
/// point); empty for any other grid. `cancel` (Ctrl-C) stops between cases with
/// [`BusdynError::Interrupted`].
pub fn sweep_overlays(
    spec: &SweepSpec,
    result: &SweepResult,
    road_label: &str,
    cancel: Option<&AtomicBool>,
) -> Result<Vec<NamedFigure>> {
    let Some(grid) = PaperGrid::of(result) else {
        return Ok(Vec::new());
    };
    let Some((i0, j0)) = grid.nominal() else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    let lines: [(&str, &str, &[f64], usize, bool); 2] = [
        ("a", "stiffness", grid.stiffness, i0, true),
        ("b", "damping", grid.damping, j0, false),
    ];
    for (letter, name, values, nominal, is_stiffness) in lines {
        let mut levels = Vec::new();
        for k in chosen(values.len(), nominal) {
            if cancel.is_some_and(|c| c.load(Ordering::SeqCst)) {
                return Err(BusdynError::Interrupted {
                    what: "the overlays of the sweep".into(),
                });
            }
            let coords = if is_stiffness { [k, j0] } else { [i0, k] };
            let case = result.at(&coords).expect("index within the grid");
            levels.push(resimulate(spec, case, values[k])?);
        }
        out.extend(line_figures(letter, name, &levels, road_label)?);
    }
    Ok(out)
}

/// One line of the overlays (`letter` a for stiffness, b for damping) and what its captions say.
struct Line<'a> {
    letter: &'a str,
    name: &'a str,
    what: &'static str,
    legend: String,
    levels: &'a [Level],
    road: &'a str,
}

impl Line<'_> {
    /// Every field, for the figures' format strings.
    fn parts(&self) -> (&str, &str, &str, &str, &[Level], &str) {
        (
            self.letter,
            self.name,
            self.what,
            &self.legend,
            self.levels,
            self.road,
        )
    }
}

/// The five overlays of one line (`letter` a for stiffness, b for damping).
fn line_figures(
    letter: &str,
    name: &str,
    levels: &[Level],
    road: &str,
) -> Result<Vec<NamedFigure>> {
    let what = if name == "stiffness" {
        "suspension stiffness c_fa, c_ra"
    } else {
        "suspension damping b_fa, b_ra"
    };
    let line = Line {
        letter,
        name,
        what,
        legend: format!("levels in % of nominal {what}"),
        levels,
        road,
    };
    Ok(vec![
        fig6_driver_acceleration(&line)?,
        fig7_seat_contact_force(&line)?,
        fig8_psd_driver(&line)?,
        fig10_tyre_forces(&line)?,
        fig11_psd_axle_load(&line)?,
    ])
}

/// Fig. 6: the driver acceleration, one curve per level.
fn fig6_driver_acceleration(line: &Line) -> Result<NamedFigure> {
    let (letter, name, what, legend, levels, road) = line.parts();
    let y = "driver acceleration z̈_d [m/s²]";
    let mut c = LineChart::new(
        titled(
            &format!("Fig. 6{letter} — driver acceleration by {name}"),
            road,
        ),
        Axis::linear(TIME),
        Axis::linear(y),
    );
    for l in levels {
        c = c.series(Series::new(&l.label, &l.t, &l.driver));
    }
    Ok(NamedFigure {
        stem: format!("fig6{letter}_driver_acceleration_{name}"),
        caption: format!("Driver vertical acceleration, one curve per level of {what} ({legend})."),
        paper_figure: Some(if letter == "a" { "Fig. 6a" } else { "Fig. 6b" }),
        panels: vec![panel_range(
            y,
            levels.iter().map(|l| l.driver.as_slice()),
            &[],
        )],
        figure: c.draw().map_err(plot_error)?,
    })
}

/// Fig. 7: the seat contact force per level, with zero.
fn fig7_seat_contact_force(line: &Line) -> Result<NamedFigure> {
    let (letter, name, what, legend, levels, road) = line.parts();
    let y = "seat contact force F [N]";
    let mut c = LineChart::new(
        titled(
            &format!("Fig. 7{letter} — seat contact force by {name}"),
            road,
        ),
        Axis::linear(TIME),
        Axis::linear(y),
    );
    for l in levels {
        c = c.series(Series::new(&l.label, &l.t, &l.seat));
    }
    c = c.reference(RefLine::horizontal(0.0, "zero: driver leaves the seat"));
    Ok(NamedFigure {
        stem: format!("fig7{letter}_seat_contact_force_{name}"),
        caption: format!("Driver–seat contact force per level of {what} ({legend})."),
        paper_figure: Some("Fig. 7"),
        panels: vec![panel_range(
            y,
            levels.iter().map(|l| l.seat.as_slice()),
            &[0.0],
        )],
        figure: c.draw().map_err(plot_error)?,
    })
}

/// Fig. 8: the PSD of the driver's acceleration per level.
fn fig8_psd_driver(line: &Line) -> Result<NamedFigure> {
    let (letter, name, what, legend, levels, road) = line.parts();
    let mut c = LineChart::new(
        titled(
            &format!("Fig. 8{letter} — PSD of driver acceleration by {name}"),
            road,
        ),
        Axis::log10(FREQ),
        Axis::log10(ACC_PSD),
    );
    for l in levels {
        c = c.series(Series::new(&l.label, &l.spectra.freq_hz, &l.spectra.driver));
    }
    Ok(NamedFigure {
        stem: format!("fig8{letter}_psd_driver_{name}"),
        caption: format!(
            "Welch PSD of the driver's vertical acceleration per level of {what} ({legend})."
        ),
        paper_figure: Some(if letter == "a" { "Fig. 8a" } else { "Fig. 8b" }),
        panels: vec![panel_range(
            ACC_PSD,
            levels.iter().map(|l| l.spectra.driver.as_slice()),
            &[],
        )],
        figure: c.draw().map_err(plot_error)?,
    })
}

/// Fig. 10: the tyre force of each axle per level, with the static load and zero.
fn fig10_tyre_forces(line: &Line) -> Result<NamedFigure> {
    let (letter, name, what, legend, levels, road) = line.parts();
    let ys = ["front tyre load Z_f [kN]", "rear tyre load Z_r [kN]"];
    let mut c = LineChart::new(
        titled(&format!("Fig. 10{letter} — tyre forces by {name}"), road),
        Axis::linear(TIME),
        Axis::linear(ys[0]),
    );
    let mut panels = Vec::new();
    for (i, y) in ys.iter().enumerate() {
        if i > 0 {
            c = c.panel(Axis::linear(*y));
        }
        for l in levels {
            c = c.series(Series::new(&l.label, &l.t, &l.tyre_kn[i]));
        }
        let s = levels[0].static_kn[i];
        c = c
            .reference(RefLine::horizontal(s, format!("static load {s:.1} kN")))
            .reference(RefLine::horizontal(0.0, "zero: loss of contact"));
        panels.push(panel_range(
            y,
            levels.iter().map(|l| l.tyre_kn[i].as_slice()),
            &[s, 0.0],
        ));
    }
    Ok(NamedFigure {
        stem: format!("fig10{letter}_tyre_forces_{name}"),
        caption: format!(
            "Tyre force of each axle per level of {what} ({legend}), with the static load and zero."
        ),
        paper_figure: Some("Fig. 10"),
        panels,
        figure: c.draw().map_err(plot_error)?,
    })
}

/// Fig. 11: the PSD of the dynamic load of each axle per level.
fn fig11_psd_axle_load(line: &Line) -> Result<NamedFigure> {
    let (letter, name, what, legend, levels, road) = line.parts();
    let ys = ["front: PSD of Z_dyn [N²/Hz]", "rear: PSD of Z_dyn [N²/Hz]"];
    let mut c = LineChart::new(
        titled(
            &format!("Fig. 11{letter} — PSD of dynamic axle load by {name}"),
            road,
        ),
        Axis::log10(FREQ),
        Axis::log10(ys[0]),
    );
    let mut panels = Vec::new();
    for (i, y) in ys.iter().enumerate() {
        if i > 0 {
            c = c.panel(Axis::log10(*y));
        }
        for l in levels {
            c = c.series(Series::new(
                &l.label,
                &l.spectra.freq_hz,
                &l.spectra.load[i],
            ));
        }
        panels.push(panel_range(
            y,
            levels.iter().map(|l| l.spectra.load[i].as_slice()),
            &[],
        ));
    }
    Ok(NamedFigure {
        stem: format!("fig11{letter}_psd_axle_load_{name}"),
        caption: format!(
            "Welch PSD of the dynamic load of each axle per level of {what} ({legend})."
        ),
        paper_figure: Some(if letter == "a" {
            "Fig. 11a"
        } else {
            "Fig. 11b"
        }),
        panels,
        figure: c.draw().map_err(plot_error)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fine_lines_show_ends_nominal_and_even_levels() {
        assert_eq!(chosen(5, 2), vec![0, 1, 2, 3, 4]);
        let c = chosen(21, 10);
        assert!(c.len() <= MAX_LEVELS, "{c:?}");
        assert_eq!((c[0], *c.last().unwrap()), (0, 20));
        assert!(c.contains(&10), "{c:?}");
        let c = chosen(1000, 500);
        assert!(
            c.len() <= MAX_LEVELS && c.contains(&500) && c.contains(&999),
            "{c:?}"
        );
    }
}
