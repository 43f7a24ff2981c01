//! Roads as users describe them (the options CLI and Python share): defaults from
//! `busdyn_core::defaults`, the rules for inapplicable options, and when an edited road can
//! still be rebuilt from its recipe (so sweeps can vary its seed or class).

use busdyn_core::road::{self, Bump, Road, RoadClass, RoadOptions, Roughness};
use busdyn_core::sweep::RoadSource;

#[test]
fn no_options_is_the_shipped_default_road() {
    let r = RoadOptions::default().build().unwrap();
    assert_eq!(*r.profile, *road::default_road());
    assert!(r.is_synthetic());
    assert!(r.describe().contains("synthetic stand-in"));
}

#[test]
fn class_road_takes_the_documented_defaults() {
    let opts = RoadOptions {
        class: Some(RoadClass::C),
        ..Default::default()
    };
    let iso = opts.iso8608(Roughness::Class(RoadClass::C));
    assert_eq!(iso.gd_n0, 256e-6); // ISO 8608 class C geometric mean
    assert_eq!((iso.length_m, iso.spacing_m, iso.seed), (250.0, 0.05, 1));
    assert_eq!((iso.waviness, iso.n_min, iso.n_max), (2.0, 0.011, 2.83));
    let r = opts.build().unwrap();
    assert_eq!(r.profile.distance_m.len(), 5001);
    assert_eq!(r.recipe.as_ref().unwrap().class, Some(RoadClass::C));
}

#[test]
fn coarse_spacing_clamps_the_band_to_nyquist() {
    let opts = RoadOptions {
        gd_n0_m3: Some(1e-5),
        spacing_m: Some(0.5),
        ..Default::default()
    };
    let iso = opts.iso8608(opts.roughness().unwrap().unwrap());
    assert_eq!(iso.n_max, 1.0); // 1/(2 * 0.5 m)
    opts.build().unwrap();
}

#[test]
fn inapplicable_options_are_errors_not_ignored() {
    for (opts, word) in [
        (
            RoadOptions {
                seed: Some(3),
                ..Default::default()
            },
            "seed",
        ),
        (
            RoadOptions {
                waviness: Some(2.5),
                ..Default::default()
            },
            "waviness",
        ),
        (
            RoadOptions {
                bump_at_m: Some(50.0),
                ..Default::default()
            },
            "bump position",
        ),
        (
            RoadOptions {
                class: Some(RoadClass::A),
                gd_n0_m3: Some(1e-5),
                ..Default::default()
            },
            "not both",
        ),
    ] {
        let e = opts.build().unwrap_err().to_string();
        assert!(e.contains(word), "{e}");
    }
}

#[test]
fn recipe_survives_one_bump_then_one_bandpass() {
    let opts = RoadOptions {
        class: Some(RoadClass::B),
        bump_height_m: Some(0.03),
        bandpass_m: Some((0.74, 44.44)),
        ..Default::default()
    };
    let r = opts.build().unwrap();
    let spec = r.recipe.clone().expect("still a recipe");
    assert_eq!(spec.bump.unwrap().length_m, 8.0);
    assert_eq!(spec.bump.unwrap().center_m, 80.0);
    // The recipe rebuilds exactly the profile it describes.
    assert_eq!(spec.build(None, None).unwrap(), *r.profile);
    assert!(matches!(r.sweep_source(), RoadSource::Synthetic(_)));
    // A second bump cannot be expressed by a recipe: the road becomes a fixed profile.
    let b = Bump {
        height_m: 0.01,
        length_m: 2.0,
        center_m: 120.0,
    };
    let twice = r.with_bump(b).unwrap();
    assert!(!twice.is_synthetic());
    assert!(matches!(twice.sweep_source(), RoadSource::Fixed(_)));
    // Any edit of the default road (already bumped, filtered, zero-started) makes it fixed.
    assert!(!Road::default_road().with_bump(b).unwrap().is_synthetic());
}

#[test]
fn two_track_options_make_correlated_tracks_whose_left_is_the_one_track_road() {
    let one = RoadOptions {
        class: Some(RoadClass::B),
        seed: Some(5),
        ..Default::default()
    };
    let two = RoadOptions {
        tracks: Some(2),
        track_width_m: Some(1.8),
        ..one.clone()
    };
    assert_eq!(two.iso8608(Roughness::Class(RoadClass::B)).tracks, 2);
    let (p1, p2) = (one.build().unwrap(), two.build().unwrap());
    let (l, r) = p2.profile.tracks_m.as_ref().expect("two tracks");
    // docs/roads.md, Two tracks: the left track is the one-track road of the same seed.
    assert_eq!(*l, p1.profile.elevation_m);
    for i in (0..l.len()).step_by(97) {
        assert_eq!(p2.profile.elevation_m[i], 0.5 * (l[i] + r[i]));
    }
    assert!(l != r);
    assert!(
        p2.describe().contains("two tracks 1.8 m apart"),
        "{}",
        p2.describe()
    );
    // The track width defaults to the bus's, 2.0 m.
    let default_width = RoadOptions {
        track_width_m: None,
        ..two.clone()
    };
    let iso = default_width.iso8608(Roughness::Class(RoadClass::B));
    assert_eq!(
        iso.track_width_m,
        busdyn_core::road::DEFAULT_BUS_TRACK_WIDTH_M
    );
    assert_eq!(busdyn_core::defaults::TRACK_WIDTH_M, 2.0);
    // Seed axes of a sweep rebuild both tracks.
    let rebuilt = p2.sweep_source().build(Some(5), None).unwrap();
    assert_eq!(rebuilt, *p2.profile);
}

#[test]
fn bad_track_options_are_refused() {
    let class = RoadOptions {
        class: Some(RoadClass::A),
        ..Default::default()
    };
    for (opts, words) in [
        (
            RoadOptions {
                tracks: Some(3),
                ..class.clone()
            },
            &["road tracks = 3", "1 (one track) or 2"][..],
        ),
        (
            RoadOptions {
                tracks: Some(2),
                ..Default::default()
            },
            &["tracks", "only together with a synthetic road"][..],
        ),
        (
            RoadOptions {
                track_width_m: Some(1.5),
                ..class.clone()
            },
            &["track width", "only together with two tracks"][..],
        ),
        (
            RoadOptions {
                tracks: Some(2),
                track_width_m: Some(0.0),
                ..class.clone()
            },
            &["track width", "(0, 10] m"][..],
        ),
    ] {
        let e = opts.build().unwrap_err().to_string();
        for w in words {
            assert!(e.contains(w), "'{w}' not in: {e}");
        }
    }
}

#[test]
fn tyre_contact_length_filters_every_build_of_a_synthetic_road() {
    use busdyn_core::road::ProfileFilter;
    let tyre = ProfileFilter::tyre_footprint(0.25);
    let plain = RoadOptions {
        class: Some(RoadClass::C),
        bump_height_m: Some(0.02),
        ..Default::default()
    };
    let opts = RoadOptions {
        tyre_contact_length_m: Some(0.25),
        ..plain.clone()
    };
    let r = opts.build().unwrap();
    // The filter comes last, after the bump: the same as filtering the unfiltered road.
    let want = tyre.apply(&plain.build().unwrap().profile).unwrap();
    assert_eq!(*r.profile, want);
    assert!(r.is_synthetic());
    assert_eq!(r.filters, vec![tyre]);
    assert!(
        r.describe().contains("tyre footprint 0.25 m"),
        "{}",
        r.describe()
    );
    // A sweep with another seed filters its rebuild the same way.
    let src = r.sweep_source();
    assert!(matches!(src, RoadSource::Filtered { .. }));
    let seed7 = src.build(Some(7), None).unwrap();
    let spec = r.recipe.as_ref().unwrap();
    assert_eq!(
        seed7,
        tyre.apply(&spec.build(Some(7), None).unwrap()).unwrap()
    );
    assert_eq!(src.build(None, None).unwrap(), *r.profile);
    // On the default road too (the shipped profile, then the filter).
    let d = RoadOptions {
        tyre_contact_length_m: Some(0.25),
        ..Default::default()
    }
    .build()
    .unwrap();
    assert_eq!(*d.profile, tyre.apply(road::default_road()).unwrap());
    assert_eq!(d.sweep_source().build(None, None).unwrap(), *d.profile);
    // A bump after a filter is beyond a recipe: the road becomes fixed.
    let b = Bump {
        height_m: 0.01,
        length_m: 2.0,
        center_m: 120.0,
    };
    assert!(!r.with_bump(b).unwrap().is_synthetic());
    assert!(
        r.with_bandpass(busdyn_core::road::MovingAverageBandPass::PAPER)
            .unwrap()
            .recipe
            .is_none()
    );
    // A fixed profile keeps its filters in itself.
    let fixed = Road::fixed((*plain.build().unwrap().profile).clone())
        .with_filter(tyre)
        .unwrap();
    assert!(fixed.filters.is_empty());
    assert!(matches!(fixed.sweep_source(), RoadSource::Fixed(ref p) if *p == want));
    // Impossible lengths are refused with the limits.
    for bad in [0.0, -0.2, 1e4, f64::NAN] {
        let e = RoadOptions {
            tyre_contact_length_m: Some(bad),
            ..Default::default()
        }
        .build()
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("tyre contact length") && e.contains("at most the profile length"),
            "{e}"
        );
    }
}

#[test]
fn an_erd_file_is_a_road_file_like_csv() {
    let d = tempfile::tempdir().unwrap();
    let r = RoadOptions {
        class: Some(RoadClass::B),
        tracks: Some(2),
        ..Default::default()
    }
    .build()
    .unwrap();
    // Content decides, not the name: the same ERD text under a .txt name reads the same.
    let erd = road::profile_to_erd_string(&r.profile, "two tracks").unwrap();
    for name in ["b.erd", "b.txt"] {
        let path = d.path().join(name);
        std::fs::write(&path, &erd).unwrap();
        let back = RoadOptions {
            file: Some(path),
            tyre_contact_length_m: Some(0.2),
            ..Default::default()
        }
        .build()
        .unwrap();
        assert!(!back.is_synthetic());
        let unfiltered = road::Profile::from_path(d.path().join(name)).unwrap();
        assert_eq!(unfiltered.tracks_m, r.profile.tracks_m);
        assert_eq!(unfiltered.elevation_m, r.profile.elevation_m);
        assert!(back.describe().contains("tyre footprint 0.2 m"));
    }
}
