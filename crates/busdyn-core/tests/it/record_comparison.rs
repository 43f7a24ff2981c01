//! Measured records next to the model: Table 3 statistics side by side, the exact zero
//! difference of a record written from the run itself, the driver's a_w, band-limited
//! resampling (against the sampled sine it must reproduce and the alias it must remove) and
//! the errors for short or bad records.

use std::f64::consts::PI;

use busdyn_core::io::read_column;
use busdyn_core::record_comparison::{MeasuredQuantity, MeasuredRecord, compare, onto_grid};
use busdyn_core::road::default_road;
use busdyn_core::{BusParams, RunConfig, simulate};

/// CSV text as `busdyn simulate --out` writes it: every column, values in `{:e}`.
fn response_csv(r: &busdyn_core::Response) -> String {
    let cols = r.columns();
    let mut s = cols
        .iter()
        .map(|c| c.name.clone())
        .collect::<Vec<_>>()
        .join(",");
    s.push('\n');
    for i in 0..r.len() {
        let row: Vec<String> = cols.iter().map(|c| format!("{:e}", c.values[i])).collect();
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

fn run() -> busdyn_core::Simulation {
    let cfg = RunConfig {
        duration_s: 3.0,
        ..RunConfig::default()
    };
    simulate(&BusParams::ik301().into(), default_road(), &cfg).unwrap()
}

#[test]
fn a_record_of_the_run_itself_differs_by_exactly_zero() {
    let sim = run();
    let csv = response_csv(&sim.response);
    let records: Vec<MeasuredRecord> = [
        MeasuredQuantity::Driver,
        MeasuredQuantity::FrontAxle,
        MeasuredQuantity::RearAxle,
    ]
    .iter()
    .map(|&q| {
        let col = read_column(&csv, "sim.csv", q.column()).unwrap();
        MeasuredRecord {
            quantity: q,
            values: col.values,
            fs_hz: col.fs_from_time_hz.unwrap(),
            source: "sim.csv".into(),
        }
    })
    .collect();
    let v = compare(&sim, &records).unwrap();
    assert_eq!(v.records.len(), 3);
    for c in &v.records {
        assert!(!c.resampled);
        assert_eq!(c.measured, c.simulated, "{}", c.column);
        let d = c.difference;
        assert_eq!([d.max, d.min, d.mean, d.dispersion, d.std, d.rms], [0.0; 6]);
        assert_eq!(c.psd.measured, c.psd.simulated);
    }
    let d = &v.records[0];
    assert_eq!(d.aw_measured_m_s2, d.aw_simulated_m_s2);
    assert!(d.aw_simulated_m_s2.unwrap() > 0.05);
    assert!(v.records[1].aw_measured_m_s2.is_none());
    // The statistics are the run's own (Table 3 quantities of the driver's acceleration).
    let a = sim.response.driver_acceleration();
    let max = a.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v));
    assert_eq!(d.simulated.max, max);
    assert_eq!(d.samples, 3001);
}

#[test]
fn records_differ_by_what_was_changed() {
    // A record = run × 1.1 + 0.2: every statistic moves as the algebra says.
    let sim = run();
    let a = sim.response.driver_acceleration();
    let rec = MeasuredRecord {
        quantity: MeasuredQuantity::Driver,
        values: a.iter().map(|v| 1.1 * v + 0.2).collect(),
        fs_hz: 1000.0,
        source: "scaled".into(),
    };
    let v = compare(&sim, &[rec]).unwrap();
    let c = &v.records[0];
    let s = c.simulated;
    assert!((c.difference.mean - (s.mean - (1.1 * s.mean + 0.2))).abs() < 1e-12);
    assert!((c.difference.std + 0.1 * s.std).abs() < 1e-12);
    assert!((c.difference.dispersion - (s.dispersion - 1.21 * s.dispersion)).abs() < 1e-12);
    assert!((c.difference.max - (s.max - (1.1 * s.max + 0.2))).abs() < 1e-12);
    // a_w: Wk removes the constant (its 0.4 Hz high-pass), so the weighted ratio is ~1.1.
    let ratio = c.aw_measured_m_s2.unwrap() / c.aw_simulated_m_s2.unwrap();
    assert!((ratio - 1.1).abs() < 0.02, "{ratio}");
}

#[test]
fn band_limited_resampling_keeps_the_band_and_removes_aliases() {
    // Up: a 37 Hz sine at 1200 Hz onto 1000 Hz reproduces the sine itself.
    let sine = |f: f64, fs: f64, n: usize| -> Vec<f64> {
        (0..n)
            .map(|i| (2.0 * PI * f * i as f64 / fs).sin())
            .collect()
    };
    let x = sine(37.0, 1200.0, 4000);
    let (y, res) = onto_grid("up", &x, 1200.0, 1000.0, 3000).unwrap();
    assert!(res);
    let want = sine(37.0, 1000.0, 3000);
    for k in 20..2980 {
        assert!(
            (y[k] - want[k]).abs() < 2e-3,
            "k {k}: {} vs {}",
            y[k],
            want[k]
        );
    }
    // Down: 30 Hz + 700 Hz at 5 kHz onto 1 kHz: the 700 Hz (above the new Nyquist, 500 Hz)
    // must not come back as a 300 Hz alias; linear interpolation would keep it at full size.
    let x: Vec<f64> = (0..15_000)
        .map(|i| {
            let t = i as f64 / 5000.0;
            (2.0 * PI * 30.0 * t).sin() + (2.0 * PI * 700.0 * t).sin()
        })
        .collect();
    let (y, _) = onto_grid("down", &x, 5000.0, 1000.0, 2900).unwrap();
    let want = sine(30.0, 1000.0, 2900);
    let resid = (20..2880)
        .map(|k| (y[k] - want[k]).abs())
        .fold(0.0, f64::max);
    assert!(resid < 5e-3, "alias residue {resid}");
    // Same rate: the first n samples, untouched.
    let (y, res) = onto_grid("same", &x, 5000.0, 5000.0, 100).unwrap();
    assert!(!res && y == x[..100]);
}

#[test]
fn short_and_bad_records_are_refused() {
    let sim = run();
    let short = MeasuredRecord {
        quantity: MeasuredQuantity::RearAxle,
        values: vec![0.0; 2000],
        fs_hz: 1000.0,
        source: "short.csv".into(),
    };
    let e = compare(&sim, std::slice::from_ref(&short))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("short.csv")
            && e.contains("1.999 s (2000 samples at 1000 Hz)")
            && e.contains("3 s (3001 samples"),
        "{e}"
    );
    let e = compare(&sim, &[]).unwrap_err().to_string();
    assert!(e.contains("at least one record"), "{e}");
    let bad_fs = MeasuredRecord {
        fs_hz: 0.0,
        values: vec![0.0; 4000],
        ..short.clone()
    };
    assert!(
        compare(&sim, &[bad_fs])
            .unwrap_err()
            .to_string()
            .contains("sample rate")
    );
    let mut nan = vec![0.0; 4000];
    nan[17] = f64::NAN;
    let e = compare(
        &sim,
        &[MeasuredRecord {
            values: nan,
            ..short
        }],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("sample 17"), "{e}");
    assert!("front-axle".parse::<MeasuredQuantity>().is_ok());
    assert!(
        "wheel"
            .parse::<MeasuredQuantity>()
            .unwrap_err()
            .to_string()
            .contains("rear_axle")
    );
}

#[test]
fn records_are_read_from_csv_with_their_sample_rate_and_reported_with_the_run() {
    use busdyn_core::record_comparison::{RESAMPLING, ValidationReport};
    let sim = run();
    let d = tempfile::tempdir().unwrap();
    let path = d.path().join("sim.csv");
    std::fs::write(&path, response_csv(&sim.response)).unwrap();
    let rec =
        MeasuredRecord::from_csv(&path, "acc_driver_m_s2", None, MeasuredQuantity::Driver).unwrap();
    // 1/dt from the t_s column, to the tolerance the comparison accepts as the same rate.
    assert!((rec.fs_hz - 1000.0).abs() < 1e-6, "{}", rec.fs_hz);
    assert_eq!(rec.values, sim.response.driver_acceleration());
    // A given rate must agree with the t_s column (one rule for records, issue 27: --fs 500
    // silently overrode a uniform 1 kHz column).
    let e = MeasuredRecord::from_csv(
        &path,
        "acc_driver_m_s2",
        Some(2000.0),
        MeasuredQuantity::Driver,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("sim.csv") && e.contains("2000 Hz") && e.contains("disagrees"),
        "{e}"
    );
    // Without a time column the given rate is the rate: here 2 kHz, so the record is resampled
    // (and at 2 kHz it covers only half its duration: 1.5 s, shorter than the 3 s run).
    let untimed = d.path().join("untimed.csv");
    let csv = response_csv(&sim.response);
    let body: Vec<&str> = csv
        .lines()
        .map(|l| l.split_once(',').map_or(l, |(_, rest)| rest))
        .collect();
    std::fs::write(&untimed, body.join("\n")).unwrap();
    let fast = MeasuredRecord::from_csv(
        &untimed,
        "acc_driver_m_s2",
        Some(2000.0),
        MeasuredQuantity::Driver,
    )
    .unwrap();
    assert_eq!(fast.fs_hz, 2000.0);
    let e = compare(&sim, &[fast]).unwrap_err().to_string();
    assert!(e.contains("shorter than the run"), "{e}");
    let slow = MeasuredRecord::from_csv(
        &untimed,
        "acc_front_axle_m_s2",
        Some(500.0),
        MeasuredQuantity::FrontAxle,
    )
    .unwrap();
    let report = ValidationReport::of("the road", &sim, &[rec, slow]).unwrap();
    assert_eq!(report.road, "the road");
    assert_eq!(report.run, sim.run);
    assert_eq!(
        (report.duration_s, report.fs_hz, report.records.len()),
        (3.0, 1000.0, 2)
    );
    assert_eq!(report.records[0].resampling, None);
    assert_eq!(report.records[1].resampling.as_deref(), Some(RESAMPLING));
    assert_eq!(report.records[0].difference.rms, 0.0);
    let json = serde_json::to_value(&report).unwrap();
    assert_eq!(json["records"][0]["quantity"], "driver");
    assert_eq!(json["run"]["speed_kmh"], 80.0);
    // No rate anywhere, a missing column: errors naming the file.
    let bare = d.path().join("bare.csv");
    std::fs::write(&bare, "a\n1\n2\n").unwrap();
    let e = MeasuredRecord::from_csv(&bare, "a", None, MeasuredQuantity::Driver)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bare.csv") && e.contains("no sample rate") && e.contains("--fs"),
        "{e}"
    );
    let e = MeasuredRecord::from_csv(&bare, "b", Some(100.0), MeasuredQuantity::Driver)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bare.csv:1") && e.contains("no column `b`"),
        "{e}"
    );
    assert_eq!(
        MeasuredQuantity::NAMES.map(|n| n.parse::<MeasuredQuantity>().unwrap()),
        MeasuredQuantity::ALL
    );
}

/// A driver record of a sine at `f_hz` with a `t_s` column: `n` rows every `1/fs` s, times
/// multiplied by `t_scale` (1000: a column in milliseconds), row `skip` left out.
fn sine_record(fs: f64, n: usize, t_scale: f64, skip: Option<usize>) -> String {
    let mut s = String::from("t_s,acc_driver_m_s2\n");
    for k in (0..n).filter(|k| Some(*k) != skip) {
        let t = k as f64 / fs;
        s.push_str(&format!("{},{}\n", t * t_scale, (2.0 * PI * 2.0 * t).sin()));
    }
    s
}

#[test]
fn one_rule_for_the_sample_rate_of_every_record() {
    use busdyn_core::metrics::weighting::Weighting;
    use busdyn_core::record_comparison::min_record_rate_hz;
    // 250 Hz = 2.5 × Wk's 100 Hz band-limiting frequency (the rule metrics applies).
    assert_eq!(min_record_rate_hz(), Weighting::Wk.min_sample_rate_hz());
    assert_eq!(min_record_rate_hz(), 250.0);
    let d = tempfile::tempdir().unwrap();
    let file = |name: &str, text: String| {
        let p = d.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let read = |p: &std::path::Path, fs: Option<f64>| {
        MeasuredRecord::from_csv(p, "acc_driver_m_s2", fs, MeasuredQuantity::Driver)
    };
    // The 1, 10 and 50 Hz records: refused, not upsampled.
    for fs in [1.0, 10.0, 50.0] {
        let p = file("low.csv", sine_record(fs, 400, 1.0, None));
        let e = read(&p, None).unwrap_err().to_string();
        assert!(
            e.contains(&format!("sample rate {fs} Hz is too low")) && e.contains("250 Hz"),
            "{e}"
        );
    }
    // 250 Hz itself is enough.
    let p = file("ok.csv", sine_record(250.0, 1000, 1.0, None));
    assert_eq!(read(&p, None).unwrap().fs_hz, 250.0);
    // A t_s column in milliseconds reads as 1 Hz: refused with the hint.
    let p = file("ms.csv", sine_record(1000.0, 1000, 1000.0, None));
    let e = read(&p, None).unwrap_err().to_string();
    assert!(
        e.contains("1 Hz is too low") && e.contains("milliseconds"),
        "{e}"
    );
    // One row missing: not uniform, at the line of the long step (row 500 is line 501, so
    // the step ends on line 502), with --fs or without.
    let p = file("gap.csv", sine_record(1000.0, 1000, 1.0, Some(500)));
    for fs in [None, Some(1000.0)] {
        let e = read(&p, fs).unwrap_err().to_string();
        assert!(
            e.contains("gap.csv:502") && e.contains("not uniform") && e.contains("2.0000e-3 s"),
            "{e}"
        );
    }
    // Records built in memory (Python arrays) meet the same minimum in the comparison.
    let sim = run();
    let e = compare(
        &sim,
        &[MeasuredRecord {
            quantity: MeasuredQuantity::FrontAxle,
            values: vec![0.0; 100],
            fs_hz: 10.0,
            source: "array".into(),
        }],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("array") && e.contains("too low"), "{e}");
}

#[test]
fn records_whose_figures_overflow_are_refused() {
    // The record of 1e300 values printed a_w inf and a difference of -inf.
    let sim = run();
    let e = compare(
        &sim,
        &[MeasuredRecord {
            quantity: MeasuredQuantity::Driver,
            values: vec![1e300; 4000],
            fs_hz: 1000.0,
            source: "huge.csv".into(),
        }],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("huge.csv") && e.contains("overflow"), "{e}");
    // busdyn metrics' route: the comfort figures refuse it too, instead of labelling inf.
    use busdyn_core::metrics::{ComfortMetrics, Weighting};
    let e = ComfortMetrics::compute(&vec![1e100; 4000], 1000.0, Weighting::Wk)
        .unwrap_err()
        .to_string();
    assert!(e.contains("overflow"), "{e}");
}
