//! Table 3 statistics and the numpy-compatible percentile.

use busdyn_core::metrics::stats::{SignalStats, percentile, rms};

#[test]
fn table3_statistics_by_hand() {
    // [1, 2, 3, 4]: mean 2.5, population variance ((1.5² + 0.5²)·2)/4 = 1.25, Σx²/N = 7.5.
    let s = SignalStats::of(&[3.0, 1.0, 4.0, 2.0]).unwrap();
    assert_eq!((s.max, s.min, s.mean, s.dispersion), (4.0, 1.0, 2.5, 1.25));
    assert!((s.std - 1.25f64.sqrt()).abs() < 1e-15);
    assert!((s.rms - 7.5f64.sqrt()).abs() < 1e-15);
    assert_eq!(rms(&[3.0, -4.0]).unwrap(), 12.5f64.sqrt());
    let one = SignalStats::of(&[-2.0]).unwrap();
    assert_eq!((one.dispersion, one.rms, one.mean), (0.0, 2.0, -2.0));
}

#[test]
fn table3_rows_are_the_papers_in_its_order() {
    // Sekulić et al. (2021), Table 3: maximum, minimum, mean, dispersion, standard deviation,
    // RMS; on [1, 2, 3, 4] by hand as above.
    let s = SignalStats::of(&[3.0, 1.0, 4.0, 2.0]).unwrap();
    let rows: Vec<(&str, f64)> = SignalStats::TABLE3_ROWS
        .iter()
        .map(|(name, get)| (*name, get(&s)))
        .collect();
    let want = [
        ("maximum", 4.0),
        ("minimum", 1.0),
        ("mean", 2.5),
        ("dispersion", 1.25),
        ("standard deviation", 1.25f64.sqrt()),
        ("RMS", 7.5f64.sqrt()),
    ];
    assert_eq!(rows.len(), want.len());
    for ((name, v), (want_name, w)) in rows.iter().zip(want) {
        assert_eq!(*name, want_name);
        assert!((v - w).abs() < 1e-15, "{name}: {v} vs {w}");
    }
}

#[test]
fn dispersion_survives_a_large_mean() {
    // A tyre load: 1e9 N ± 1 N. One-pass Σx² − N·mean² would lose every digit here.
    let x: Vec<f64> = (0..1000)
        .map(|i| 1e9 + if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let s = SignalStats::of(&x).unwrap();
    assert!((s.dispersion - 1.0).abs() < 1e-6, "{}", s.dispersion);
    assert_eq!(s.mean, 1e9);
}

#[test]
fn percentile_matches_numpy_linear() {
    // numpy.percentile([1, 2, 3, 4, 5], q): 95 → 4.8, 50 → 3, 10 → 1.4, 0 → 1, 100 → 5.
    let x = [5.0, 1.0, 4.0, 2.0, 3.0];
    for (q, want) in [
        (95.0, 4.8),
        (50.0, 3.0),
        (10.0, 1.4),
        (0.0, 1.0),
        (100.0, 5.0),
        (62.5, 3.5),
    ] {
        assert!((percentile(&x, q).unwrap() - want).abs() < 1e-12, "q {q}");
    }
    // Ties and a single value.
    assert_eq!(percentile(&[2.0, 2.0, 2.0, 7.0], 50.0).unwrap(), 2.0);
    assert_eq!(percentile(&[4.2], 95.0).unwrap(), 4.2);
    // numpy.percentile([0, 10], 95) = 9.5.
    assert!((percentile(&[10.0, 0.0], 95.0).unwrap() - 9.5).abs() < 1e-12);
}

#[test]
fn bad_inputs_are_errors() {
    assert!(SignalStats::of(&[]).is_err());
    let e = SignalStats::of(&[1.0, 2.0, f64::NAN]).unwrap_err();
    assert!(e.to_string().contains("sample 2"), "{e}");
    assert!(rms(&[]).is_err());
    assert!(percentile(&[], 50.0).is_err());
    assert!(percentile(&[1.0], -1.0).is_err() && percentile(&[1.0], 100.5).is_err());
    assert!(percentile(&[1.0], f64::NAN).is_err());
    assert!(percentile(&[1.0, f64::INFINITY], 50.0).is_err());
}
