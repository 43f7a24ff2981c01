//! Profile filters against their analytic responses (gain at each cut-off on long sinusoids),
//! the bump's resolution check, the physical limits on profiles and the feature list in the
//! description.

use std::f64::consts::PI;

use busdyn_core::road::{
    Bump, MovingAverageBandPass, Profile, ProfileFilter, default_road, moving_average_points,
};

fn sine(lambda: f64, dx: f64, len: f64) -> Profile {
    let n = (len / dx).round() as usize + 1;
    let x: Vec<f64> = (0..n).map(|i| i as f64 * dx).collect();
    let z = x.iter().map(|v| (2.0 * PI * v / lambda).sin()).collect();
    Profile::new(x, z, "sine").unwrap()
}

/// Amplitude of the filtered sine in the middle half (least squares on sin and cos).
fn amplitude(p: &Profile, lambda: f64) -> f64 {
    let n = p.len();
    let (mut s, mut c, mut ss, mut cc) = (0.0, 0.0, 0.0, 0.0);
    for i in n / 4..3 * n / 4 {
        let w = 2.0 * PI * p.distance_m[i] / lambda;
        s += p.elevation_m[i] * w.sin();
        c += p.elevation_m[i] * w.cos();
        ss += w.sin().powi(2);
        cc += w.cos().powi(2);
    }
    ((s / ss).powi(2) + (c / cc).powi(2)).sqrt()
}

/// Continuous box response sin(πB/λ)/(πB/λ).
fn sinc(b: f64, lambda: f64) -> f64 {
    let a = PI * b / lambda;
    a.sin() / a
}

#[test]
fn moving_average_gains_at_the_cut_offs() {
    // The base length is the cut-off: the low-pass has its first null there, the high-pass
    // passes it fully; the 50 % points lie at λ = 1.657·B (road-profile filter literature).
    // Expected gains: the continuous sinc for a window of N·dx (N points actually averaged).
    let dx = 0.01;
    let b = 1.0;
    let n_pts = moving_average_points(b, dx) as f64;
    assert_eq!(n_pts, 101.0);
    let lp = ProfileFilter::MovingAverage {
        short_m: Some(b),
        long_m: None,
    };
    let hp = ProfileFilter::MovingAverage {
        short_m: None,
        long_m: Some(b),
    };
    for lambda in [b, 1.657 * b, 4.0 * b] {
        let p = sine(lambda, dx, 100.0);
        let want = sinc(n_pts * dx, lambda);
        let g_lp = amplitude(&lp.apply(&p).unwrap(), lambda);
        let g_hp = amplitude(&hp.apply(&p).unwrap(), lambda);
        // Dirichlet vs continuous sinc differ by O((dx/λ)²).
        assert!(
            (g_lp - want.abs()).abs() < 2e-4,
            "LP λ {lambda}: {g_lp} vs {want}"
        );
        assert!(
            (g_hp - (1.0 - want).abs()).abs() < 2e-4,
            "HP λ {lambda}: {g_hp}"
        );
        assert!((lp.gain(lambda, dx) - want).abs() < 2e-4);
        assert!((hp.gain(lambda, dx) - (1.0 - want)).abs() < 2e-4);
    }
    // 50 % at 1.657·B (to the 3 digits of the literature's factor).
    assert!((sinc(1.0, 1.657) - 0.5).abs() < 1e-3);
    // The band-pass is the product; the paper's 0.74–44.44 m band at 0.05 m.
    let bp = ProfileFilter::MovingAverage {
        short_m: Some(0.74),
        long_m: Some(44.44),
    };
    let dx = 0.05;
    for lambda in [1.2, 10.0, 40.0] {
        let p = sine(lambda, dx, 2000.0);
        let g = amplitude(&bp.apply(&p).unwrap(), lambda);
        assert!(
            (g - bp.gain(lambda, dx).abs()).abs() < 1e-3,
            "BP λ {lambda}: {g}"
        );
        let cont = sinc(0.75, lambda) * (1.0 - sinc(44.45, lambda));
        assert!(
            (g - cont.abs()).abs() < 5e-3,
            "BP λ {lambda}: {g} vs {cont}"
        );
    }
    // The old band-pass type and the enum agree.
    let p = sine(10.0, dx, 500.0);
    let a = MovingAverageBandPass::PAPER.apply(&p).unwrap();
    let b = bp.apply(&p).unwrap();
    assert_eq!(a.elevation_m, b.elevation_m);
}

#[test]
fn butterworth_zero_phase_gain_is_one_half_at_each_cut_off() {
    // Forward–backward Butterworth: |H|² per pass, so 0.5 at a lone cut-off; a band-pass is the
    // product of |H_LP|²|H_HP|² with |H_LP(n)|² = 1/(1 + (tan(πnΔx)/tan(πn_cΔx))^{2m})
    // (bilinear transform pre-warped at the cut-off), and the phase is zero.
    let dx = 0.05;
    for order in [1u32, 2, 3, 4] {
        let lp = ProfileFilter::Butterworth {
            short_m: Some(2.0),
            long_m: None,
            order,
        };
        let p = sine(2.0, dx, 400.0);
        let y = lp.apply(&p).unwrap();
        let g = amplitude(&y, 2.0);
        assert!((g - 0.5).abs() < 1e-3, "order {order}: LP gain {g}");
        // Zero phase: the filtered sine is in phase with the input (no cosine component).
        let mid = p.len() / 2;
        let peak = (mid..mid + 40).max_by(|&i, &j| y.elevation_m[i].total_cmp(&y.elevation_m[j]));
        let peak_x = p.distance_m[peak.unwrap()];
        assert!(((peak_x - 0.5) / 2.0 - ((peak_x - 0.5) / 2.0).round()).abs() < 0.03);
        let hp = ProfileFilter::Butterworth {
            short_m: None,
            long_m: Some(20.0),
            order,
        };
        let p = sine(20.0, dx, 2000.0);
        let g = amplitude(&hp.apply(&p).unwrap(), 20.0);
        assert!((g - 0.5).abs() < 2e-3, "order {order}: HP gain {g}");
        assert!((lp.gain(2.0, dx) - 0.5).abs() < 1e-12);
        assert!((hp.gain(20.0, dx) - 0.5).abs() < 1e-12);
    }
    // Band-pass 0.74–44.44 m, order 2: gain at each edge from the closed form.
    let bp = ProfileFilter::Butterworth {
        short_m: Some(0.74),
        long_m: Some(44.44),
        order: 2,
    };
    let lp2 = |n: f64, nc: f64| 1.0 / (1.0 + ((PI * n * dx).tan() / (PI * nc * dx).tan()).powi(4));
    let hp2 = |n: f64, nc: f64| 1.0 / (1.0 + ((PI * nc * dx).tan() / (PI * n * dx).tan()).powi(4));
    for lambda in [0.74, 44.44, 5.0] {
        let n = 1.0 / lambda;
        let want = lp2(n, 1.0 / 0.74) * hp2(n, 1.0 / 44.44);
        let p = sine(lambda, dx, 3000.0);
        let g = amplitude(&bp.apply(&p).unwrap(), lambda);
        assert!((g - want).abs() < 2e-3, "BP λ {lambda}: {g} vs {want}");
        assert!((bp.gain(lambda, dx) - want).abs() < 1e-12);
    }
}

#[test]
fn iri_and_tyre_filters_follow_the_box_response() {
    // 250 mm IRI moving average and a 0.3 m tyre footprint: a box of N·Δx, null at λ = base.
    let dx = 0.01;
    for (f, base) in [
        (ProfileFilter::Iri250mm, 0.25),
        (ProfileFilter::tyre_footprint(0.3), 0.3),
    ] {
        let n = moving_average_points(base, dx) as f64;
        for lambda in [base, 1.657 * base, 2.0] {
            let p = sine(lambda, dx, 50.0);
            let g = amplitude(&f.apply(&p).unwrap(), lambda);
            let want = sinc(n * dx, lambda).abs();
            assert!(
                (g - want).abs() < 1e-3,
                "{} λ {lambda}: {g} vs {want}",
                f.describe()
            );
        }
    }
}

#[test]
fn filters_refuse_impossible_cut_offs() {
    let p = sine(10.0, 0.05, 100.0);
    let bad = [
        ProfileFilter::MovingAverage {
            short_m: None,
            long_m: None,
        },
        ProfileFilter::MovingAverage {
            short_m: Some(0.05),
            long_m: None,
        },
        ProfileFilter::MovingAverage {
            short_m: Some(5.0),
            long_m: Some(2.0),
        },
        ProfileFilter::MovingAverage {
            short_m: None,
            long_m: Some(500.0),
        },
        ProfileFilter::Butterworth {
            short_m: Some(0.08),
            long_m: None,
            order: 2,
        },
        ProfileFilter::Butterworth {
            short_m: Some(1.0),
            long_m: None,
            order: 0,
        },
        ProfileFilter::Butterworth {
            short_m: Some(f64::NAN),
            long_m: None,
            order: 2,
        },
        ProfileFilter::tyre_footprint(-0.2),
    ];
    for f in bad {
        let e = f.apply(&p).unwrap_err().to_string();
        assert!(e.contains("invalid"), "{f:?}: {e}");
    }
    let coarse = sine(10.0, 0.2, 100.0);
    let e = ProfileFilter::Iri250mm
        .apply(&coarse)
        .unwrap_err()
        .to_string();
    assert!(e.contains("0.125"), "{e}");
    let uneven = Profile::new(vec![0.0, 1.0, 3.0, 4.0, 7.0], vec![0.0; 5], "uneven").unwrap();
    let e = ProfileFilter::Butterworth {
        short_m: Some(3.0),
        long_m: None,
        order: 2,
    }
    .apply(&uneven)
    .unwrap_err()
    .to_string();
    assert!(e.contains("resample"), "{e}");
}

#[test]
fn bump_on_a_coarse_profile_is_refused_not_lost() {
    // Points 50 m apart and an 8 m bump between them: linear interpolation would never see it.
    let coarse = Profile::new(vec![0.0, 50.0, 100.0, 150.0], vec![0.0; 4], "coarse").unwrap();
    let bump = Bump {
        height_m: 0.04,
        length_m: 8.0,
        center_m: 80.0,
    };
    let e = bump.apply(&coarse).unwrap_err().to_string();
    assert!(
        e.contains("50 m apart") && e.contains("1 m") && e.contains("resample"),
        "{e}"
    );
    // Resampled to 1 m (1/8 of the length) it is accepted and keeps its height to 3.9 %.
    let fine = coarse.resampled(1.0).unwrap();
    let b = bump.apply(&fine).unwrap();
    let peak = b.elevation_m.iter().fold(0.0f64, |m, v| m.max(*v));
    assert!((peak - 0.04).abs() <= 0.04 * 0.039, "{peak}");
    assert!(bump.apply(&coarse.resampled(1.2).unwrap()).is_err());
    // The description names every feature, in order.
    let d = b.describe();
    assert!(
        d.starts_with("coarse + resampled to 1 m")
            && d.contains("+ bump 0.04 m x 8 m at 80 m")
            && d.ends_with("(151 points, 150.00 m)"),
        "{d}"
    );
    let f = ProfileFilter::Butterworth {
        short_m: Some(5.0),
        long_m: None,
        order: 2,
    }
    .apply(&b)
    .unwrap();
    assert!(
        f.describe()
            .contains("bump 0.04 m x 8 m at 80 m + Butterworth low-pass 5 m")
    );
    // The default road keeps its label (which says it is synthetic) with features appended.
    let pothole = Bump {
        height_m: -0.02,
        length_m: 2.0,
        center_m: 50.0,
    };
    let d = pothole.apply(default_road()).unwrap().describe();
    assert!(
        d.contains("synthetic stand-in") && d.contains("+ pothole 0.02 m x 2 m at 50 m"),
        "{d}"
    );
}

#[test]
fn absurd_magnitudes_are_rejected_at_input() {
    let e = Profile::new(vec![0.0, 1.0], vec![0.0, 1e300], "big")
        .unwrap_err()
        .to_string();
    assert!(e.contains("1e300") && e.contains("1e3 m"), "{e}");
    let e = Profile::two_track(vec![0.0, 1.0], vec![1e308; 2], vec![1e308; 2], "two")
        .unwrap_err()
        .to_string();
    assert!(e.contains("1e3 m"), "{e}");
    let e = Profile::new(vec![0.0, 1e308], vec![0.0, 0.0], "long")
        .unwrap_err()
        .to_string();
    assert!(e.contains("1e7 m"), "{e}");
    // The limits themselves are accepted.
    assert!(Profile::new(vec![-1e7, 1e7], vec![-1e3, 1e3], "edge").is_ok());
    // Resampling refuses spacings that make no grid.
    let p = sine(10.0, 0.5, 10.0);
    assert!(p.resampled(0.0).is_err());
    assert!(p.resampled(20.0).is_err());
    assert!(p.resampled(1e-9).is_err());
    assert_eq!(p.uniform_spacing(), Some(0.5));
}

#[test]
fn sweep_roads_carry_the_tyre_footprint() {
    use busdyn_core::road::RoadSpec;
    use busdyn_core::sweep::RoadSource;
    let tyre = ProfileFilter::tyre_footprint(0.2);
    let src = RoadSource::default_road().with_filters(vec![tyre]).unwrap();
    assert!(src.recipe().is_some());
    let built = src.build(Some(3), None).unwrap();
    let want = tyre
        .apply(&RoadSpec::default_road().build(Some(3), None).unwrap())
        .unwrap();
    assert_eq!(built.elevation_m, want.elevation_m);
    assert!(
        built.describe().contains("tyre footprint 0.2 m"),
        "{}",
        built.describe()
    );
    let fixed = RoadSource::Fixed(default_road().clone())
        .with_filters(vec![tyre])
        .unwrap();
    let p = fixed.build(None, None).unwrap();
    assert!(p.describe().contains("synthetic stand-in") && p.describe().contains("tyre footprint"));
    assert!(
        RoadSource::Fixed(default_road().clone())
            .with_filters(vec![ProfileFilter::tyre_footprint(1e4)])
            .is_err()
    );
}

#[test]
fn filters_by_kind_take_exactly_their_settings() {
    let ma = |s, l| ProfileFilter::MovingAverage {
        short_m: s,
        long_m: l,
    };
    let of = ProfileFilter::of_kind;
    assert_eq!(
        of("lowpass", Some(0.74), None, None, None).unwrap(),
        ma(Some(0.74), None)
    );
    assert_eq!(
        of("highpass", None, Some(44.44), None, None).unwrap(),
        ma(None, Some(44.44))
    );
    assert_eq!(
        of("bandpass", Some(0.74), Some(44.44), None, None).unwrap(),
        ma(Some(0.74), Some(44.44))
    );
    assert_eq!(
        of("butterworth", None, Some(30.0), None, None).unwrap(),
        ProfileFilter::Butterworth {
            short_m: None,
            long_m: Some(30.0),
            order: busdyn_core::defaults::BUTTERWORTH_ORDER,
        }
    );
    assert_eq!(
        of("Butterworth", Some(1.0), Some(30.0), Some(4), None).unwrap(),
        ProfileFilter::Butterworth {
            short_m: Some(1.0),
            long_m: Some(30.0),
            order: 4,
        }
    );
    assert_eq!(
        of("iri", None, None, None, None).unwrap(),
        ProfileFilter::Iri250mm
    );
    assert_eq!(
        of("tyre-footprint", None, None, None, Some(0.3)).unwrap(),
        ProfileFilter::tyre_footprint(0.3)
    );
    for (args, words) in [
        (
            ("median", None, None, None, None),
            &["median", "lowpass, highpass, bandpass"][..],
        ),
        (
            ("lowpass", None, None, None, None),
            &["lowpass filter setting short = missing"][..],
        ),
        (
            ("lowpass", Some(1.0), Some(9.0), None, None),
            &["setting long = given", "only short"][..],
        ),
        (
            ("bandpass", Some(1.0), None, None, None),
            &["setting long = missing"][..],
        ),
        (
            ("highpass", None, Some(9.0), Some(2), None),
            &["setting order", "only long"][..],
        ),
        (
            ("iri", Some(1.0), None, None, None),
            &["no settings for this filter"][..],
        ),
        (
            ("butterworth", None, None, Some(2), None),
            &["cut-offs = none"][..],
        ),
        (
            ("tyre_footprint", None, None, None, None),
            &["contact length = missing"][..],
        ),
    ] {
        let e = of(args.0, args.1, args.2, args.3, args.4)
            .unwrap_err()
            .to_string();
        for w in words {
            assert!(e.contains(w), "{args:?}: '{w}' not in {e}");
        }
    }
}

#[test]
fn profiles_are_put_on_a_uniform_grid_with_a_note() {
    let p = sine(10.0, 0.5, 10.0);
    let (same, note) = p.on_uniform_grid().unwrap();
    assert!(note.is_none() && *same == p);
    let x = vec![0.0, 0.1, 0.3, 0.4, 0.8, 1.0];
    let z: Vec<f64> = x.iter().map(|v| 2.0 * v).collect();
    let q = Profile::new(x, z, "uneven").unwrap();
    let (u, note) = q.on_uniform_grid().unwrap();
    assert_eq!(u.uniform_spacing(), Some(0.2));
    // Linear interpolation of a straight line is the line (elevation = 2 x).
    for (xi, zi) in u.distance_m.iter().zip(&u.elevation_m) {
        assert!((zi - 2.0 * xi).abs() < 1e-12);
    }
    assert!(
        note.unwrap()
            .contains("resampled at the median spacing 0.2 m")
    );
}

#[test]
fn a_label_is_the_description_without_points_and_length() {
    let p = sine(10.0, 0.5, 10.0);
    assert_eq!(p.label(), "sine");
    assert_eq!(p.describe(), "sine (21 points, 10.00 m)");
    let f = ProfileFilter::Iri250mm
        .apply(&sine(10.0, 0.05, 10.0))
        .unwrap();
    assert_eq!(f.label(), "sine + IRI 250 mm moving average");
    let d = default_road();
    assert_eq!(d.label(), d.describe());
    assert!(d.label().contains("synthetic stand-in"));
}
