//! Roads: CSV parsing and its errors, ISO 8608 synthesis against the standard's PSD and the
//! closed-form variance, the bump, the moving-average filter's analytic response, the shipped
//! default road and the wheel-path coverage check.

use busdyn_core::BusdynError;
use busdyn_core::excitation::WheelPath;
use busdyn_core::road::{
    Bump, DEFAULT_ROAD_CSV, Iso8608, MovingAverageBandPass, Profile, RoadClass, default_road,
    generate_default_road, moving_average, profile_from_csv_str,
};
use realfft::RealFftPlanner;

fn csv_err(text: &str) -> String {
    profile_from_csv_str(text, "road.csv")
        .unwrap_err()
        .to_string()
}

#[test]
fn csv_single_and_two_tracks() {
    let p = profile_from_csv_str(
        "distance_m,elevation_m\n0,0.001\n0.5,0.002\n1.0,0.0\n",
        "r.csv",
    )
    .unwrap();
    assert_eq!(p.distance_m, vec![0.0, 0.5, 1.0]);
    assert!(p.tracks_m.is_none());
    let p = profile_from_csv_str(
        "# comment\ndistance_m,elevation_m,elevation_right_m\n0,0.002,0.004\n1,0.0,-0.002\n",
        "r.csv",
    )
    .unwrap();
    assert_eq!(p.elevation_m, vec![0.003, -0.001]);
    assert!(p.tracks_m.is_some());
}

#[test]
fn csv_errors_name_file_and_line() {
    let cases: [(&str, &str, &str); 9] = [
        ("", "road.csv:", "empty"),
        ("0,0.0\n1,0.0\n", "road.csv:1:", "missing header"),
        ("dist,elev\n0,0\n1,0\n", "road.csv:1:", "bad header"),
        ("distance_m\n0\n1\n", "road.csv:1:", "bad header"),
        (
            "distance_m,elevation_m\n0,0\n1,abc\n",
            "road.csv:3:",
            "not a number",
        ),
        (
            "distance_m,elevation_m\n0,0\n1,NaN\n",
            "road.csv:3:",
            "finite",
        ),
        (
            "distance_m,elevation_m\n0,0\n1,inf\n",
            "road.csv:3:",
            "finite",
        ),
        (
            "distance_m,elevation_m\n0,0\n2,0\n1,0\n",
            "road.csv:4:",
            "strictly increasing",
        ),
        ("distance_m,elevation_m\n0,0\n", "road.csv:", "at least two"),
    ];
    for (text, place, what) in cases {
        let e = csv_err(text);
        assert!(e.starts_with(place) && e.contains(what), "{text:?}: {e}");
    }
    let e = csv_err("distance_m,elevation_m\n0,0\n1,0,3\n");
    assert!(e.starts_with("road.csv:3:") && e.contains("cells"), "{e}");
    let e = csv_err("distance_m,elevation_m\n0,0\n0,1\n");
    assert!(e.starts_with("road.csv:3:"), "{e}");
}

#[test]
fn profile_rejects_bad_arrays() {
    assert!(Profile::new(vec![0.0], vec![0.0], "x").is_err());
    assert!(Profile::new(vec![0.0, 1.0], vec![0.0], "x").is_err());
    assert!(Profile::new(vec![0.0, f64::NAN], vec![0.0, 0.0], "x").is_err());
    assert!(Profile::new(vec![1.0, 1.0], vec![0.0, 0.0], "x").is_err());
}

#[test]
fn iso8608_periodogram_equals_target_psd_in_band() {
    // One-sided periodogram G_k = 2|X_k|²·dx/N of the realisation is Gd(n_k) at every bin.
    // 8192 points = one full period (an even count), so the FFT bins are the synthesis bins.
    let iso = Iso8608 {
        length_m: 819.1,
        ..Iso8608::class(RoadClass::C, 0.0, 0.1, 7)
    };
    let p = iso.generate().unwrap();
    assert_eq!(p.elevation_m.len(), 8192);
    let n = 8192;
    let dx = 0.1;
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut x = p.elevation_m.clone();
    let mut spec = fft.make_output_vec();
    fft.process(&mut x, &mut spec).unwrap();
    let dn = 1.0 / (n as f64 * dx);
    let mut checked = 0;
    for (k, c) in spec.iter().enumerate().skip(1).take(n / 2 - 1) {
        let nk = k as f64 * dn;
        let g = 2.0 * c.norm_sqr() * dx / n as f64;
        if nk >= iso.n_min && nk <= iso.n_max {
            let want = iso.psd(nk);
            assert!(
                (g - want).abs() <= 1e-9 * want,
                "bin {k}: {g:e} vs {want:e}"
            );
            checked += 1;
        } else {
            assert!(g < 1e-20, "out-of-band bin {k} has power {g:e}");
        }
    }
    assert!(checked > 2000);
}

#[test]
fn iso8608_class_rms_matches_closed_form_and_table() {
    // ∫ Gd dn for w = 2 (docs/excitation.md, "ISO 8608 synthesis"): σ² = Gd(n0)·n0²·(1/n1 − 1/n2);
    // class A over 0.011–2.83 c/m: 3.81 mm,
    // doubling per class. Long profile so the 1/L bin grid resolves the band.
    for (class, table_mm) in [(RoadClass::A, 3.81), (RoadClass::C, 15.23)] {
        let p = Iso8608::class(class, 8000.0, 0.1, 3).generate().unwrap();
        let z = &p.elevation_m;
        let mean = z.iter().sum::<f64>() / z.len() as f64;
        let rms = (z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / z.len() as f64).sqrt();
        let closed = (class.gd_n0() * 0.01 * (1.0 / 0.011 - 1.0 / 2.83)).sqrt();
        assert!((closed * 1000.0 - table_mm).abs() < 0.01);
        assert!(
            (rms - closed).abs() < 0.02 * closed,
            "{class}: rms {rms} vs {closed}"
        );
    }
}

#[test]
fn iso8608_is_reproducible_and_seed_dependent() {
    let a = Iso8608::class(RoadClass::B, 100.0, 0.05, 11)
        .generate()
        .unwrap();
    let b = Iso8608::class(RoadClass::B, 100.0, 0.05, 11)
        .generate()
        .unwrap();
    let c = Iso8608::class(RoadClass::B, 100.0, 0.05, 12)
        .generate()
        .unwrap();
    assert_eq!(a, b);
    assert_ne!(a.elevation_m, c.elevation_m);
}

#[test]
fn iso8608_bad_settings_are_rejected() {
    let ok = Iso8608::class(RoadClass::A, 100.0, 0.05, 1);
    assert!(
        Iso8608 {
            spacing_m: 0.0,
            ..ok
        }
        .generate()
        .is_err()
    );
    assert!(
        Iso8608 {
            length_m: -1.0,
            ..ok
        }
        .generate()
        .is_err()
    );
    assert!(
        Iso8608 {
            gd_n0: f64::NAN,
            ..ok
        }
        .generate()
        .is_err()
    );
    let e = Iso8608 { n_max: 20.0, ..ok }
        .generate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("Nyquist"), "{e}");
    assert!(
        "Z".parse::<RoadClass>()
            .unwrap_err()
            .to_string()
            .contains("A, B, C")
    );
    assert_eq!(RoadClass::classify(16e-6), RoadClass::A);
    assert_eq!(RoadClass::classify(40e-6), RoadClass::B);
    assert_eq!(RoadClass::classify(1e-2), RoadClass::F);
    assert_eq!(RoadClass::classify(0.5), RoadClass::H);
}

#[test]
fn cosine_bump_shape() {
    let b = Bump {
        height_m: 0.04,
        length_m: 8.0,
        center_m: 80.0,
    };
    assert!((b.at(80.0) - 0.04).abs() < 1e-15);
    assert!((b.at(78.0) - 0.02).abs() < 1e-12);
    assert_eq!(b.at(75.9), 0.0);
    assert_eq!(b.at(84.1), 0.0);
    let p = Profile::new(
        (0..=200).map(|i| i as f64).collect(),
        vec![0.0; 201],
        "flat",
    )
    .unwrap();
    let bumped = b.apply(&p).unwrap();
    assert!((bumped.elevation_at(80.0).unwrap() - 0.04).abs() < 1e-15);
    assert!(
        Bump {
            center_m: 199.0,
            ..b
        }
        .apply(&p)
        .is_err()
    );
    assert!(Bump { length_m: 0.0, ..b }.apply(&p).is_err());
}

#[test]
fn moving_average_has_sinc_response_on_sinusoids() {
    // A centred box of base B gives H(λ) = sin(πB/λ)/(πB/λ) (docs/excitation.md, "Moving-average
    // band-pass").
    let dx = 0.01;
    let x: Vec<f64> = (0..20_000).map(|i| i as f64 * dx).collect();
    for (lambda, base) in [(5.0, 1.0), (2.0, 1.0), (10.0, 3.0)] {
        let z: Vec<f64> = x
            .iter()
            .map(|v| (2.0 * std::f64::consts::PI * v / lambda).sin())
            .collect();
        let y = moving_average(&x, &z, base);
        // Interior points only (the window shrinks at the ends). The discrete box holds
        // N = B/dx + 1 points (all within ±B/2), whose exact response is the Dirichlet kernel
        // sin(πN·dx/λ)/(N sin(π·dx/λ)); it tends to the continuous sinc(πB/λ) as dx → 0.
        let npts = (base / dx).round() + 1.0;
        let h = (std::f64::consts::PI * npts * dx / lambda).sin()
            / (npts * (std::f64::consts::PI * dx / lambda).sin());
        let arg = std::f64::consts::PI * base / lambda;
        // The box spans N·dx = B + dx, so it differs from the continuous sinc by O(dx/λ).
        assert!((h - arg.sin() / arg).abs() < 1e-2);
        for i in (5000..15_000).step_by(997) {
            assert!(
                (y[i] - h * z[i]).abs() < 1e-9,
                "λ {lambda}, B {base}: {} vs {}",
                y[i],
                h * z[i]
            );
        }
    }
}

#[test]
fn band_pass_keeps_the_band_and_removes_the_rest() {
    let dx = 0.05;
    let x: Vec<f64> = (0..8000).map(|i| i as f64 * dx).collect();
    let sine = |lambda: f64| {
        x.iter()
            .map(|v| (2.0 * std::f64::consts::PI * v / lambda).sin())
            .collect::<Vec<f64>>()
    };
    let p = |z: Vec<f64>| Profile::new(x.clone(), z, "s").unwrap();
    let bp = MovingAverageBandPass::PAPER;
    let amp = |pr: &Profile| {
        pr.elevation_m[2000..6000]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
    };
    assert!(amp(&bp.apply(&p(sine(10.0))).unwrap()) > 0.9);
    assert!(amp(&bp.apply(&p(sine(0.3))).unwrap()) < 0.25);
    assert!(amp(&bp.apply(&p(sine(200.0))).unwrap()) < 0.15);
    assert!(
        MovingAverageBandPass {
            short_m: 5.0,
            long_m: 1.0
        }
        .apply(&p(sine(10.0)))
        .is_err()
    );
    assert!(
        MovingAverageBandPass {
            short_m: 0.01,
            long_m: 40.0
        }
        .apply(&p(sine(10.0)))
        .is_err()
    );
}

#[test]
fn shipped_default_road_is_what_its_specification_generates() {
    let shipped = default_road();
    let fresh = generate_default_road().unwrap();
    assert_eq!(shipped.distance_m.len(), fresh.distance_m.len());
    for (a, b) in shipped.elevation_m.iter().zip(&fresh.elevation_m) {
        assert!((a - b).abs() < 1e-12);
    }
    assert!(DEFAULT_ROAD_CSV.contains("synthetic stand-in"));
    // Starts at zero, has the ~4 cm bump near 80 m, long enough for 7 s at 80 km/h + l.
    assert_eq!(shipped.elevation_m[0], 0.0);
    assert!(shipped.length() >= 7.0 * 80.0 / 3.6 + 5.65);
    let peak = (0..shipped.distance_m.len())
        .max_by(|&i, &j| shipped.elevation_m[i].total_cmp(&shipped.elevation_m[j]))
        .unwrap();
    assert!(
        (shipped.distance_m[peak] - 80.0).abs() < 3.0,
        "peak at {} m",
        shipped.distance_m[peak]
    );
    assert!(
        (0.025..0.05).contains(&shipped.elevation_m[peak]),
        "peak {}",
        shipped.elevation_m[peak]
    );
}

#[test]
fn wheel_path_samples_each_wheel_at_its_position_and_checks_coverage() {
    let x: Vec<f64> = (0..=100).map(|i| i as f64).collect();
    let z: Vec<f64> = x.iter().map(|v| 0.001 * v).collect();
    let p = Profile::new(x, z, "ramp").unwrap();
    let path = WheelPath {
        speed_m_s: 10.0,
        wheelbase_m: 5.65,
        front_start_m: None,
    };
    let u = path.sample(&p, 0.01, 101).unwrap();
    // Front at 5.65 + 10 t, rear at 10 t: on a ramp ζ = 0.001·x exactly, delay exact.
    for (k, s) in u.samples.iter().enumerate() {
        let t = k as f64 * 0.01;
        assert!((s[0] - 0.001 * (5.65 + 10.0 * t)).abs() < 1e-15);
        assert!((s[1] - 0.001 * (10.0 * t)).abs() < 1e-15);
    }
    let e = path.sample(&p, 0.01, 1001).unwrap_err();
    match &e {
        BusdynError::RoadTooShort {
            needed_length_m, ..
        } => assert!((needed_length_m - 105.65).abs() < 1e-9),
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("105.650 m long"), "{e}");
    let e = WheelPath {
        front_start_m: Some(3.0),
        ..path
    }
    .sample(&p, 0.01, 11)
    .unwrap_err()
    .to_string();
    // The start is the problem, not the length: say where the rear wheel would be.
    assert!(
        e.contains("at least 5.650 m") && e.contains("-2.650 m"),
        "{e}"
    );
}

#[test]
fn cursor_reads_the_same_elevations_as_interpolation() {
    let p = default_road();
    let mut c = p.cursor();
    let (a, b) = p.span();
    // Forward walk with sub-spacing steps, then a jump back (binary-search fallback).
    let xs: Vec<f64> = (0..20_000)
        .map(|i| a + (b - a) * i as f64 / 19_999.0)
        .chain([10.0, 10.001, 249.99])
        .collect();
    for x in xs {
        let want = p.elevation_at(x).unwrap();
        assert!((c.at(x) - want).abs() < 1e-15, "x = {x}");
    }
}

#[test]
fn descriptions_flag_the_synthetic_default_road() {
    assert!(default_road().describe().contains("synthetic stand-in"));
    let p = Iso8608::class(RoadClass::B, 100.0, 0.05, 3)
        .generate()
        .unwrap();
    assert_eq!(
        p.describe(),
        format!("{} (2001 points, 100.00 m)", p.source)
    );
    let path = WheelPath {
        speed_m_s: 10.0,
        wheelbase_m: 5.65,
        front_start_m: None,
    };
    assert!(
        path.sample(default_road(), 0.01, 1)
            .unwrap_err()
            .to_string()
            .contains("at least 2")
    );
}

#[test]
fn classes_have_the_iso_8608_limits_and_names() {
    // ISO 8608 class table: class k spans [2^(2k-1), 2^(2k+1)) x 16e-6 m^3 around its
    // geometric mean 4^k x 16e-6 (A: below 32e-6; H: 131072e-6 and above).
    let upper = [32e-6, 128e-6, 512e-6, 2048e-6, 8192e-6, 32768e-6, 131072e-6];
    for (k, &u) in upper.iter().enumerate() {
        assert_eq!(RoadClass::classify(u * (1.0 - 1e-9)), RoadClass::ALL[k]);
        assert_eq!(RoadClass::classify(u), RoadClass::ALL[k + 1]);
        assert!((RoadClass::ALL[k].gd_n0() - 16e-6 * 4f64.powi(k as i32)).abs() < 1e-18);
    }
    assert_eq!(RoadClass::classify(1e-9), RoadClass::A);
    // The names the command line lists parse to the classes, in order, in either case.
    for (name, class) in RoadClass::NAMES.iter().zip(RoadClass::ALL) {
        assert_eq!(name.parse::<RoadClass>().unwrap(), class);
        assert_eq!(name.to_lowercase().parse::<RoadClass>().unwrap(), class);
    }
}

#[test]
fn band_for_frequencies_is_wavelength_speed_over_frequency() {
    // lambda = V / f: at 80 km/h (22.22 m/s), 1-30 Hz keeps 0.741-22.2 m.
    let v = 80.0 / 3.6;
    let b = busdyn_core::road::MovingAverageBandPass::for_frequencies(v, 1.0, 30.0);
    assert!((b.short_m - v / 30.0).abs() < 1e-12 && (b.short_m - 0.7407).abs() < 1e-4);
    assert!((b.long_m - v).abs() < 1e-12);
    // The paper's 44.44 m long cut-off is 0.5 Hz at 80 km/h, not 1 Hz.
    let paper = busdyn_core::road::MovingAverageBandPass::PAPER;
    assert!((v / paper.long_m - 0.5).abs() < 1e-3);
    assert!((v / paper.short_m - 30.03).abs() < 1e-2);
}
