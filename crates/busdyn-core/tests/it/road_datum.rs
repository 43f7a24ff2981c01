//! Datum, start and grade of a measured profile (docs/excitation.md, "Datum, start and grade"):
//! an absolute datum, a start distance and a steady grade change nothing but their physical
//! effect. The check is the model's linearity: a road lifted by a + g·x adds the rigid heave
//! a + g·V·t to every translational coordinate (K⁻¹ F_k [1, 1] is a rigid lift and a rigid heave
//! at constant rate strains no spring or damper), so every figure of the run is unchanged.

use busdyn_core::road::{self, Profile};
use busdyn_core::run_metrics::RunMetrics;
use busdyn_core::solver::{SolverConfig, SolverKind};
use busdyn_core::{BusParams, InitialState, RunConfig, simulate};

/// The default road moved to start at `start_m` on a datum `datum_m` with a steady `grade`.
fn moved(start_m: f64, datum_m: f64, grade: f64) -> Profile {
    let d = road::default_road();
    Profile::new(
        d.distance_m.iter().map(|x| x + start_m).collect(),
        d.distance_m
            .iter()
            .zip(&d.elevation_m)
            .map(|(x, z)| z + datum_m + grade * x)
            .collect(),
        "moved default road",
    )
    .unwrap()
}

fn metrics(road: &Profile, run: &RunConfig) -> RunMetrics {
    let sim = simulate(&BusParams::ik301().into(), road, run).unwrap();
    RunMetrics::of_response(&sim.model, &sim.run, &sim.response).unwrap()
}

fn close(a: f64, b: f64, rel: f64, what: &str) {
    assert!(
        (a - b).abs() <= rel * b.abs().max(1e-12),
        "{what}: {a} vs {b} (rel {:e})",
        (a - b).abs() / b.abs()
    );
}

/// Every figure a user reads, side by side.
fn same_figures(a: &RunMetrics, b: &RunMetrics, rel: f64) {
    let (ca, cb) = (a.comfort.as_ref().unwrap(), b.comfort.as_ref().unwrap());
    close(ca.aw, cb.aw, rel, "a_w");
    close(ca.vdv, cb.vdv, rel, "VDV");
    close(ca.mtvv, cb.mtvv, rel, "MTVV");
    for (la, lb, axle) in [
        (&a.front_axle_load, &b.front_axle_load, "front"),
        (&a.rear_axle_load, &b.rear_axle_load, "rear"),
    ] {
        close(la.dlc, lb.dlc, rel, &format!("DLC {axle}"));
        close(la.crest_factor, lb.crest_factor, rel, &format!("CF {axle}"));
        close(la.min_n, lb.min_n, rel, &format!("min load {axle}"));
    }
    close(
        a.driver_acceleration.rms,
        b.driver_acceleration.rms,
        rel,
        "driver r.m.s.",
    );
}

#[test]
fn an_absolute_datum_a_start_and_a_steady_grade_change_no_figure() {
    // The measured profile: near 583 m above datum, starting at 478 m; a 4 % grade.
    let base = metrics(road::default_road(), &RunConfig::default());
    for kind in [SolverKind::Exact, SolverKind::Rk4, SolverKind::Dopri5] {
        let run = RunConfig {
            solver: SolverConfig::of(kind),
            ..RunConfig::default()
        };
        let reference = metrics(road::default_road(), &run);
        let m = metrics(&moved(478.0, 583.0, 0.04), &run);
        // Round-off of a 583 m datum plus the grade's 6 m climb on millimetre roughness.
        same_figures(&m, &reference, 1e-7);
        let r = m.road.unwrap();
        assert_eq!(r.rear_start_m, 478.0);
        close(
            r.front_start_m,
            478.0 + BusParams::ik301().wheelbase(),
            1e-15,
            "front start",
        );
        close(
            r.datum_m,
            583.0 + road::default_road().elevation_m[0],
            1e-12,
            "datum",
        );
        // The road's own mean slope over the run is tiny (band-passed): the grade is 4 %.
        close(r.mean_grade, 0.04, 1e-3, "mean grade");
        assert!(m.warnings().iter().all(|w| !w.contains("initial state")));
        // The solvers agree with each other as they do on the default road.
        same_figures(&reference, &base, 1e-4);
    }
}

#[test]
fn the_zero_initial_state_on_a_grade_is_warned_and_its_transient_is_real() {
    let graded = moved(0.0, 583.0, 0.04);
    let zero = RunConfig {
        initial: InitialState::Zero,
        ..RunConfig::default()
    };
    let m = metrics(&graded, &zero);
    let w = m.warnings();
    let warning = w
        .iter()
        .find(|w| w.contains("zero initial state"))
        .unwrap_or_else(|| panic!("no start warning in {w:?}"));
    // The front wheel starts l·g = 5.65 m × 4 % = 0.226 m above the rear.
    assert!(warning.contains("0.226"), "{warning}");
    // From rest on a 4 % grade the bus is jolted: a_w far above the equilibrium start's.
    let eq = metrics(&graded, &RunConfig::default());
    assert!(m.comfort.unwrap().aw > 2.0 * eq.comfort.unwrap().aw);
}

#[test]
fn on_the_default_road_both_initial_states_give_the_papers_figures_to_four_digits() {
    // The paper's tables start from zero; the default start (equilibrium) must not change them.
    let eq = metrics(road::default_road(), &RunConfig::default());
    let zero = metrics(
        road::default_road(),
        &RunConfig {
            initial: InitialState::Zero,
            ..RunConfig::default()
        },
    );
    same_figures(&eq, &zero, 5e-4);
    assert!(zero.warnings().iter().all(|w| !w.contains("initial state")));
}

/// The default road as CSV text with its elevations multiplied by `scale`.
fn csv_scaled(scale: f64) -> String {
    let d = road::default_road();
    let mut s = String::from("distance_m,elevation_m\n");
    for (x, z) in d.distance_m.iter().zip(&d.elevation_m) {
        s.push_str(&format!("{x},{}\n", z * scale));
    }
    s
}

#[test]
fn elevations_in_the_wrong_unit_are_warned_with_both_readings() {
    // The default road's IRI, computed by the same ASTM E1926 code, is a plausible 1-3 m/km;
    // the same numbers in millimetres are a thousand times rougher, in kilometres a thousand
    // times smoother (World Bank scale: real roads 0.5-25 m/km).
    let iri = road::iri_m_km(&road::default_road().elevation_m, 0.05).unwrap();
    assert!((0.5..25.0).contains(&iri), "{iri}");
    let ok = Profile::from_text(&csv_scaled(1.0), "m.csv").unwrap();
    assert_eq!(ok.suspect_units, None);
    let mm = Profile::from_text(&csv_scaled(1e3), "mm.csv").unwrap();
    let s = mm.suspect_units.expect("millimetres read as metres");
    assert_eq!(s.factor, 1e-3);
    assert!((s.iri_as_read_m_km / iri - 1e3).abs() < 1e-6 * 1e3);
    assert!(s.message().contains("millimetres read as metres"));
    let km = Profile::from_text(&csv_scaled(1e-3), "small.csv").unwrap();
    assert_eq!(km.suspect_units.map(|s| s.factor), Some(1e3));
    // A run on it says so, and so does the road summary.
    let w = metrics(&mm, &RunConfig::default()).warnings();
    assert!(
        w.iter().any(|w| w.contains("millimetres read as metres")),
        "{w:?}"
    );
    let info = road::RoadInfo::of(&mm, None).unwrap();
    assert!(
        info.notes
            .iter()
            .any(|n| n.contains("millimetres read as metres"))
    );
}

#[test]
fn a_profile_logged_by_time_is_interpolated_at_the_wheels_and_says_so() {
    // Points every 5 cm with a ±40 % jitter (a profiler logging by time at a varying speed):
    // the wheel inputs are the same linear interpolation of the same points, so a run on the
    // jittered grid equals one on the jittered profile resampled finely enough (1 mm), and the
    // reference reports the spacing range.
    let d = road::default_road();
    let x: Vec<f64> = (0..d.len())
        .map(|i| {
            let j = if i == 0 || i + 1 == d.len() {
                0.0
            } else {
                0.4 * ((i as f64) * 1.7).sin()
            };
            (i as f64 + j) * 0.05
        })
        .collect();
    let z: Vec<f64> = x.iter().map(|&xi| d.elevation_at(xi).unwrap()).collect();
    let jittered = Profile::new(x, z, "jittered").unwrap();
    let sim = simulate(&BusParams::ik301().into(), &jittered, &RunConfig::default()).unwrap();
    let r = sim.response.road_reference;
    let [lo, hi] = r.nonuniform_spacing_m.expect("non-uniform");
    assert!(lo < 0.035 && hi > 0.065, "{lo} {hi}");
    assert!(r.describe().contains("non-uniform spacing"));
    let fine = jittered.resampled(1e-3).unwrap();
    let a = metrics(&jittered, &RunConfig::default());
    let b = metrics(&fine, &RunConfig::default());
    same_figures(&a, &b, 2e-3);
}
