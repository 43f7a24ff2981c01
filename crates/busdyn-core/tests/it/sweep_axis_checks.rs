//! Sweep axes that cannot change the model, or whose values a parameter file would refuse, are
//! refused before any case runs (issue 27: `--vary blowoff_ratio=0.2,0.5,5` on the linear
//! vehicle printed three identical linear rows, 5 being outside [0, 1]).

use busdyn_core::Nonlinear;
use busdyn_core::sweep::{Axis, RoadSource, Sweep, SweepSpec};
use busdyn_core::{BusParams, RunConfig, Vehicle};

fn spec(axes: &[&str]) -> SweepSpec {
    SweepSpec {
        vehicle: Vehicle::linear(BusParams::ik301()),
        road: RoadSource::default_road(),
        run: RunConfig {
            duration_s: 1.0,
            ..RunConfig::default()
        },
        axes: axes.iter().map(|a| Axis::parse(a).unwrap()).collect(),
    }
}

/// The sweep's error (it must fail before running any case).
fn refused(axes: &[&str], base: &Nonlinear, parts: &[&str]) {
    let mut s = spec(axes);
    s.vehicle.nonlinear = base.clone();
    refused_spec(&s, parts);
}

/// The error of the sweep `s`, which must name every one of `parts`.
fn refused_spec(s: &SweepSpec, parts: &[&str]) {
    let e = Sweep::new(s)
        .threads(1)
        .run()
        .map(|r| r.cases.len())
        .unwrap_err()
        .to_string();
    for p in parts {
        assert!(e.contains(p), "{:?}: `{p}` missing in: {e}", s.axes);
    }
}

/// The checks alone (no case is run) accept the axes.
fn accepted(axes: &[&str], base: &Nonlinear) {
    let s = spec(axes);
    for a in &s.axes {
        a.check_against(&s.vehicle.params, base, &s.axes)
            .unwrap_or_else(|e| panic!("{axes:?}: {e}"));
    }
}

/// A vehicle with a blow-off velocity but the neutral ratio, as a file setting only
/// `blowoff_velocity_m_s` gives.
fn with_blowoff_velocity() -> Nonlinear {
    let mut nl = Nonlinear::default();
    nl.front.blowoff_velocity_m_s = Some(0.3);
    nl.rear.blowoff_velocity_m_s = Some(0.3);
    nl
}

#[test]
fn settings_the_model_does_not_read_are_refused_naming_what_they_need() {
    let linear = Nonlinear::default();
    refused(
        &["blowoff_ratio=0.2,0.5,5"],
        &linear,
        &[
            "sweep axis blowoff_ratio",
            "0.2,0.5,5",
            "front_blowoff_ratio changes nothing",
            "blowoff_velocity_m_s",
            "[nonlinear]",
        ],
    );
    refused(
        &["blowoff_velocity_m_s=0.1,0.5"],
        &linear,
        &[
            "front_blowoff_velocity_m_s changes nothing",
            "blowoff_ratio other than 1",
        ],
    );
    refused(
        &["rear_bump_stop_stiffness_n_m=1e5,2e5"],
        &linear,
        &[
            "rear_bump_stop_stiffness_n_m changes nothing",
            "bump_stop_gap_m",
        ],
    );
    refused(
        &["seat_rebound_stop_stiffness_n_m=1e5"],
        &linear,
        &["rebound_stop_gap_m"],
    );
    // The other axes count: varied together, velocity and ratio are both read.
    accepted(
        &["blowoff_velocity_m_s=0.1,0.5", "blowoff_ratio=0.3,0.6"],
        &linear,
    );
    accepted(
        &[
            "front_bump_stop_gap_m=0.02,0.04",
            "front_bump_stop_stiffness_n_m=1e5,2e5",
        ],
        &linear,
    );
    // With a blow-off velocity in the file the ratio is read; the asymmetry always is.
    accepted(&["blowoff_ratio=0.2,0.5"], &with_blowoff_velocity());
    accepted(&["rebound_ratio=1,3"], &linear);
    // A damper table replaces the rebound ratio.
    let tabled = busdyn_core::Vehicle::from_toml_str(
        "preset = \"ik301\"\n[nonlinear.front.damper_table]\n\
         velocity_m_s = [-1.0, 0.0, 1.0]\nforce_n = [-9000.0, 0.0, 3000.0]\n",
        "t.toml",
    )
    .unwrap()
    .nonlinear;
    refused(
        &["front_rebound_ratio=1,2"],
        &tabled,
        &["front_rebound_ratio changes nothing", "damper_table"],
    );
}

#[test]
fn every_value_meets_the_parameter_file_range_naming_axis_value_and_range() {
    let base = with_blowoff_velocity();
    refused(
        &["blowoff_ratio=0.2,0.5,5"],
        &base,
        &[
            "sweep axis blowoff_ratio value = 5",
            "nonlinear front.blowoff_ratio",
            "[0, 1]",
            "parameter file",
        ],
    );
    refused(
        &[
            "front_bump_stop_gap_m=0.02,-0.01",
            "front_bump_stop_stiffness_n_m=1e5",
        ],
        &Nonlinear::default(),
        &[
            "front_bump_stop_gap_m value = -0.01",
            "positive finite travel",
        ],
    );
    refused(
        &["rebound_ratio=-1"],
        &Nonlinear::default(),
        &["rebound_ratio value = -1", "positive finite ratio"],
    );
    // A relative change says what it gives: 0.5 x 3 = 1.5 > 1.
    let mut half = base.clone();
    half.front.blowoff_ratio = 0.5;
    refused(
        &["front_blowoff_ratio=scale:0.5,3"],
        &half,
        &["value = 3", "it gives front_blowoff_ratio = 1.5", "[0, 1]"],
    );
    // Linear parameters: the same rule as the file's.
    refused(
        &["c_fa=abs:300000,-1"],
        &Nonlinear::default(),
        &[
            "sweep axis c_fa value = -1",
            "parameter c_fa",
            "a positive number",
        ],
    );
    refused(
        &["b_s=abs:-5,100"],
        &Nonlinear::default(),
        &["b_s value = -5", "zero or a positive number"],
    );
}

#[test]
fn relative_changes_of_unset_or_zero_settings_are_refused() {
    let linear = Nonlinear::default();
    // A file without [nonlinear] leaves the ratio unset (neutral 1): pct: has no base.
    refused(
        &["rebound_ratio=pct:-50,0,50"],
        &linear,
        &[
            "sweep axis rebound_ratio = pct:-50,0,50",
            "the base vehicle leaves front_rebound_ratio unset",
            "abs:",
        ],
    );
    refused(
        &["blowoff_ratio=scale:0.5,1"],
        &with_blowoff_velocity(),
        &["leaves front_blowoff_ratio unset", "abs:"],
    );
    refused(
        &[
            "rear_bump_stop_gap_m=pct:-10,10",
            "rear_bump_stop_stiffness_n_m=1e5",
        ],
        &linear,
        &["the base vehicle leaves rear_bump_stop_gap_m unset"],
    );
    // A set ratio is a base: 3 - 50 % = 1.5.
    let mut asym = linear.clone();
    asym.front.rebound_ratio = 3.0;
    asym.rear.rebound_ratio = 3.0;
    accepted(&["rebound_ratio=pct:-50,0,50"], &asym);
    // Per cent of zero damping is zero whatever the per cent.
    let mut s = spec(&["damping=-50,0,50"]);
    s.vehicle.params.b_fa = 0.0;
    s.vehicle.params.b_ra = 0.0;
    s.vehicle.nonlinear = linear.clone();
    refused_spec(
        &s,
        &[
            "sweep axis damping = pct:-50,0,50",
            "every value gives b_fa = 0",
            "abs:",
        ],
    );
}
