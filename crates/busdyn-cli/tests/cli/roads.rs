//! `busdyn road info/generate/filter/psd`, ERD wherever a road file is read, `--tracks 2`,
//! `--tyre-contact-length` and `busdyn validate`, end to end through the binary: what they print
//! and write, checked against the core (the CLI only translates), closed forms (filter gains)
//! and the run itself (a record of a run differs from it by exactly zero); and every bad input
//! exits 2 with a message naming the value, the place and what is allowed.

use std::path::Path;

use busdyn_core::road::{ProfileFilter, RoadInfo, default_road};

use super::common::*;

/// JSON numbers agree to a relative 1e-12.
const TOL: Tol = Tol {
    rel: 1e-12,
    abs: 0.0,
};

#[test]
fn road_info_on_the_default_road_prints_its_iri_and_class() {
    let d = tempfile::tempdir().unwrap();
    let j = d.path().join("info.json");
    let out = ok(&["road", "info", "--segment", "50", "--json", s(&j)]);
    // docs/roads.md: IRI 2.29 m/km, class C by the fitted line (w = 3.9, the bump), B at w = 2.
    for needle in [
        "synthetic stand-in",
        "m/km: 2.29",
        "4.35",
        "-> class C",
        "w = 2: Gd(n0) = 3.407e-5 m^3 -> class B",
        "note: the fitted waviness w = 3.90 is far from",
    ] {
        assert!(out.contains(needle), "'{needle}' missing:\n{out}");
    }
    // The JSON is the core's summary, key for key (numbers to 1e-12: this test's copy of the
    // core is built with other optimisation settings than the binary's).
    let want = serde_json::to_value(RoadInfo::of(default_road(), Some(50.0)).unwrap()).unwrap();
    let got = json(&j);
    assert_close(&got, &want, "info", TOL);
    for key in [
        "length_m",
        "spacing_m",
        "tracks",
        "iri_m_km",
        "iri_left_m_km",
        "iri_right_m_km",
        "mri_m_km",
        "hri_m_km",
        "segments",
        "gd_n0_m3",
        "waviness",
        "iso8608_class",
    ] {
        assert!(got.get(key).is_some(), "{key} missing");
    }
    assert_eq!(got["iso8608_class"], "C");
    assert_eq!(got["segments"].as_array().unwrap().len(), 5);
    assert_eq!(got["segments"][1]["start_m"], 50.0);
    // The same figures for the road described by options instead of a file: a class-B road.
    let out = ok(&["road", "info", "--class", "B", "--length", "1000"]);
    assert!(out.contains("-> class B"), "{out}");
}

#[test]
fn two_track_erd_roads_read_back_exactly_everywhere() {
    let d = tempfile::tempdir().unwrap();
    let erd = d.path().join("b.erd");
    let out = ok(&[
        "road",
        "generate",
        "--class",
        "B",
        "--tracks",
        "2",
        "--out",
        s(&erd),
    ]);
    assert!(
        out.contains("5001 points (2 tracks, 250.00 m) as ERD"),
        "{out}"
    );
    let text = std::fs::read_to_string(&erd).unwrap();
    assert!(
        text.starts_with("ERDFILEV2.00\n      2,    5001,"),
        "{}",
        &text[..80]
    );
    assert!(text.contains("SHORTNAMLeft    Right"));
    // road info reads it: two tracks, IRI per track, MRI and HRI.
    let j = d.path().join("i.json");
    ok(&["road", "info", s(&erd), "--json", s(&j)]);
    let info = json(&j);
    assert_eq!(info["tracks"], 2);
    let (l, r) = (
        info["iri_left_m_km"].as_f64().unwrap(),
        info["iri_right_m_km"].as_f64().unwrap(),
    );
    assert_eq!(info["mri_m_km"].as_f64().unwrap(), 0.5 * (l + r));
    assert_eq!(info["hri_m_km"], info["iri_m_km"]);
    // The average of two partly coherent tracks is smoother than either (docs/roads.md).
    assert!(info["hri_m_km"].as_f64().unwrap() < l.min(r));
    // simulate on the ERD file equals simulate on the road it was generated from: ERD keeps
    // the shortest exact decimal, so the metrics agree to the last bit.
    let (a, b) = (d.path().join("a.json"), d.path().join("b.json"));
    ok(&["simulate", "--road", s(&erd), "--metrics-json", s(&a)]);
    ok(&[
        "simulate",
        "--class",
        "B",
        "--tracks",
        "2",
        "--metrics-json",
        s(&b),
    ]);
    let (ja, jb) = (json(&a), json(&b));
    assert_eq!(ja["metrics"], jb["metrics"]);
    assert!(ja["road"].as_str().unwrap().contains("b.erd"));
    assert!(
        jb["road"]
            .as_str()
            .unwrap()
            .contains("two tracks 2 m apart")
    );
    // sweep, road psd and road filter read it too.
    let out = ok(&["sweep", "--road", s(&erd), "--steps", "2", "--threads", "2"]);
    assert!(out.contains("b.erd"), "{out}");
    let out = ok(&["road", "psd", s(&erd)]);
    assert!(out.contains("-> class B"), "{out}");
    let f = d.path().join("f.erd");
    ok(&["road", "filter", s(&erd), s(&f), "--iri-filter"]);
    assert!(
        std::fs::read_to_string(&f)
            .unwrap()
            .starts_with("ERDFILEV2.00")
    );
    // Standard output gets CSV with both tracks.
    let out = ok(&["road", "generate", "--class", "B", "--tracks", "2"]);
    let mut lines = out.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("# busdyn road generate: ISO 8608")
    );
    assert_eq!(
        lines.next().unwrap(),
        "distance_m,elevation_m,elevation_right_m"
    );
}

/// A CSV profile of a sine of wavelength `lambda` and unit amplitude, 0.01 m apart, 200 m.
fn sine_csv(path: &Path, lambda: f64) {
    let mut t = String::from("distance_m,elevation_m\n");
    for i in 0..=20_000 {
        let x = i as f64 * 0.01;
        t.push_str(&format!(
            "{x},{}\n",
            (2.0 * std::f64::consts::PI * x / lambda).sin()
        ));
    }
    std::fs::write(path, t).unwrap();
}

/// Amplitude of the middle half of the filtered profile (away from the ends).
fn middle_amplitude(path: &Path) -> f64 {
    let (_, cols) = csv_numbers(path);
    let z = &cols[1];
    let mid = &z[z.len() / 4..3 * z.len() / 4];
    mid.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

#[test]
fn road_filter_applies_the_filter_asked_for_with_its_gain() {
    // Closed forms (docs/roads.md, Filters): a centred average of the N = 2⌊B/(2Δx)⌋ + 1
    // points within ±B/2 passes a sine of wavelength λ with the Dirichlet kernel
    // sin(πNΔx/λ)/(N sin(πΔx/λ)) (→ sin(πB/λ)/(πB/λ): 0.5 at λ = 1.657·B, 0 at λ = B);
    // high-pass 1 − that; a zero-phase Butterworth passes 0.5 at its cut-off.
    let d = tempfile::tempdir().unwrap();
    let (input, out) = (d.path().join("sine.csv"), d.path().join("out.csv"));
    let box_gain = |b: f64, l: f64| {
        let dx = 0.01;
        let n = 2.0 * (b / (2.0 * dx) + 1e-9).floor() + 1.0;
        let u = std::f64::consts::PI * dx / l;
        (n * u).sin() / (n * u.sin())
    };
    sine_csv(&input, 1.657);
    let printed = ok(&["road", "filter", s(&input), s(&out), "--lowpass", "1"]);
    assert!(printed.contains("moving-average low-pass 1 m"), "{printed}");
    assert!(printed.contains("as CSV to"), "{printed}");
    let g = middle_amplitude(&out);
    assert!((g - box_gain(1.0, 1.657)).abs() < 2e-3, "{g}");
    ok(&["road", "filter", s(&input), s(&out), "--highpass", "1"]);
    let g = middle_amplitude(&out);
    assert!((g - (1.0 - box_gain(1.0, 1.657))).abs() < 2e-3, "{g}");
    // 0.3 m averages 31 points, 0.31 m: a sine of that wavelength vanishes.
    sine_csv(&input, 0.31);
    ok(&[
        "road",
        "filter",
        s(&input),
        s(&out),
        "--tyre-contact-length",
        "0.3",
    ]);
    assert!(middle_amplitude(&out) < 1e-9, "{}", middle_amplitude(&out));
    sine_csv(&input, 2.0);
    let printed = ok(&["road", "filter", s(&input), s(&out), "--butterworth", "2,"]);
    assert!(
        printed.contains("Butterworth low-pass 2 m, order 2"),
        "{printed}"
    );
    assert!((middle_amplitude(&out) - 0.5).abs() < 0.01);
    sine_csv(&input, 20.0);
    ok(&[
        "road",
        "filter",
        s(&input),
        s(&out),
        "--butterworth",
        "0.5,20",
        "--order",
        "4",
    ]);
    // Band-pass far below the short cut-off: only the high-pass's 0.5 remains.
    assert!((middle_amplitude(&out) - 0.5).abs() < 0.01);
    sine_csv(&input, 5.0);
    ok(&["road", "filter", s(&input), s(&out), "--bandpass", "0.5,50"]);
    let want = box_gain(0.5, 5.0) * (1.0 - box_gain(50.0, 5.0));
    assert!((middle_amplitude(&out) - want).abs() < 2e-3);
    // The filtered file says what was done; ERD out by the extension.
    let erd = d.path().join("out.erd");
    ok(&["road", "filter", s(&input), s(&erd), "--iri-filter"]);
    let text = std::fs::read_to_string(&erd).unwrap();
    assert!(
        text.contains("IRI 250 mm moving average"),
        "{}",
        &text[..300]
    );
    assert_eq!(
        ProfileFilter::of_kind("iri", None, None, None, None).unwrap(),
        ProfileFilter::Iri250mm
    );
}

#[test]
fn road_psd_writes_the_spectrum_and_the_class_picture() {
    let d = tempfile::tempdir().unwrap();
    let (csv, svg, png) = (
        d.path().join("p.csv"),
        d.path().join("p.svg"),
        d.path().join("p.png"),
    );
    let out = ok(&[
        "road",
        "psd",
        "--class",
        "C",
        "--length",
        "1000",
        "--out",
        s(&csv),
        "--plot",
        s(&svg),
    ]);
    // A generated class-C road classifies as C (ISO 8608 class limits).
    assert!(out.contains("-> class C"), "{out}");
    assert!(out.contains("one-third-octave bands"), "{out}");
    let (header, cols) = csv_numbers(&csv);
    assert_eq!(header, ["n_cycles_m", "psd_m3", "fit_psd_m3"]);
    // Bins 1/segment apart from the first: 4096 points of 0.05 m → 1/204.8 cycles/m.
    let dn = cols[0][1] - cols[0][0];
    assert!((dn - 1.0 / 204.8).abs() < 1e-12, "{dn}");
    // Inside the band the PSD follows Gd(n0)·(n/n0)^-2 with Gd(n0) = 256e-6 m³ (class C).
    let k = cols[0].iter().position(|&n| n >= 0.1).unwrap();
    let ratio = cols[1][k..k + 40].iter().sum::<f64>()
        / cols[0][k..k + 40]
            .iter()
            .map(|&n| 256e-6 * (n / 0.1f64).powi(-2))
            .sum::<f64>();
    assert!((ratio - 1.0).abs() < 0.2, "{ratio}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"));
    for label in [">C<", ">B<", ">D<", "ISO 8608 fit", "spatial frequency n"] {
        assert!(text.contains(label), "{label}");
    }
    ok(&["road", "psd", "--plot", s(&png)]);
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
}

#[test]
fn tracks_and_tyre_options_reach_simulate_and_sweep() {
    let d = tempfile::tempdir().unwrap();
    let out = ok(&[
        "simulate",
        "--class",
        "B",
        "--tracks",
        "2",
        "--track-width",
        "1.8",
    ]);
    assert!(out.contains("two tracks 1.8 m apart"), "{out}");
    let aw = |text: &str| -> f64 {
        text.lines()
            .find(|l| l.contains("a_w (time domain)"))
            .unwrap()
            .split_whitespace()
            .nth(3)
            .unwrap()
            .parse()
            .unwrap()
    };
    let plain = ok(&["simulate", "--class", "B", "--seed", "2"]);
    let tyre = ok(&[
        "simulate",
        "--class",
        "B",
        "--seed",
        "2",
        "--tyre-contact-length",
        "0.25",
    ]);
    assert!(tyre.contains("tyre footprint 0.25 m"), "{tyre}");
    // The footprint averages away short waves: less vibration at the seat.
    assert!(aw(&tyre) < aw(&plain), "{} vs {}", aw(&tyre), aw(&plain));
    // A sweep over seeds rebuilds the filtered road per seed: its seed-2 case is the run above.
    let grid = d.path().join("g.csv");
    let m = d.path().join("m.json");
    ok(&[
        "sweep",
        "--class",
        "B",
        "--tyre-contact-length",
        "0.25",
        "--vary",
        "seed=1,2",
        "--threads",
        "2",
        "--out",
        s(&grid),
    ]);
    ok(&[
        "simulate",
        "--class",
        "B",
        "--seed",
        "2",
        "--tyre-contact-length",
        "0.25",
        "--metrics-json",
        s(&m),
    ]);
    let (header, cols) = csv_rows(&grid);
    let seed = header.iter().position(|h| h == "seed").unwrap();
    let aw_col = header.iter().position(|h| h == "aw_m_s2").unwrap();
    let row = cols
        .iter()
        .position(|r| r[seed].parse::<f64>() == Ok(2.0))
        .unwrap();
    let swept: f64 = cols[row][aw_col].parse().unwrap();
    assert_eq!(
        swept,
        json(&m)["metrics"]["comfort"]["aw"].as_f64().unwrap()
    );
}

#[test]
fn validate_on_a_record_of_the_same_run_reports_zero_difference() {
    let d = tempfile::tempdir().unwrap();
    let (rec, m) = (d.path().join("sim.csv"), d.path().join("m.json"));
    ok(&["simulate", "--out", s(&rec), "--metrics-json", s(&m)]);
    let (v, plots) = (d.path().join("v.json"), d.path().join("plots"));
    let out = ok(&[
        "validate",
        "--measured",
        s(&rec),
        "--quantity",
        "driver",
        "--measured",
        s(&rec),
        "--quantity",
        "front_axle",
        "--column",
        "acc_front_axle_m_s2",
        "--measured",
        s(&rec),
        "--fs",
        "1000",
        "--quantity",
        "rear_axle",
        "--json",
        s(&v),
        "--plot",
        s(&plots),
    ]);
    assert_eq!(out.matches("used sample for sample").count(), 3, "{out}");
    assert!(out.contains("synthetic stand-in"), "{out}");
    let j = json(&v);
    let records = j["records"].as_array().unwrap();
    assert_eq!(records.len(), 3);
    for r in records {
        for (k, d) in r["difference"].as_object().unwrap() {
            assert_eq!(d.as_f64(), Some(0.0), "{k} of {}", r["quantity"]);
        }
        assert_eq!(r["measured"], r["simulated"]);
        assert_eq!(r["samples"], 7001);
        assert!(r["resampling"].is_null());
    }
    // The driver's a_w is the run's own.
    let aw = json(&m)["metrics"]["comfort"]["aw"].clone();
    assert_eq!(records[0]["aw_measured_m_s2"], aw);
    assert_eq!(records[0]["aw_simulated_m_s2"], aw);
    assert!(records[1]["aw_measured_m_s2"].is_null());
    assert_eq!(j["run"]["duration_s"], 7.0);
    for k in 1..=3 {
        let q = ["driver", "front_axle", "rear_axle"][k - 1];
        for kind in ["psd", "time"] {
            for ext in ["svg", "png"] {
                let f = plots.join(format!("record{k}_{q}_{kind}.{ext}"));
                assert!(
                    std::fs::metadata(&f)
                        .map(|m| m.len() > 1000)
                        .unwrap_or(false),
                    "{}",
                    f.display()
                );
            }
        }
    }
    // A given rate that disagrees with the t_s column is refused (one rule for records).
    assert_fails(
        &[
            "validate",
            "--measured",
            s(&rec),
            "--quantity",
            "driver",
            "--fs",
            "2000",
            "--duration",
            "3",
        ],
        &["sim.csv", "2000 Hz", "disagrees", "1000 Hz"],
    );
    // The same record without its t_s column, declared at 2 kHz, covers 3.5 s: resampled onto
    // a 3 s run, and said how.
    let untimed = d.path().join("untimed.csv");
    let text = std::fs::read_to_string(&rec).unwrap();
    let body: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split_once(',').map_or(l, |(_, rest)| rest))
        .collect();
    std::fs::write(&untimed, body.join("\n")).unwrap();
    let out = ok(&[
        "validate",
        "--measured",
        s(&untimed),
        "--quantity",
        "driver",
        "--fs",
        "2000",
        "--duration",
        "3",
    ]);
    assert!(
        out.contains("resampled from 2000 Hz to 1000 Hz by band-limited interpolation"),
        "{out}"
    );
    // An ERD road drives the validation run too.
    let erd = d.path().join("r.erd");
    ok(&["road", "generate", "--class", "A", "--out", s(&erd)]);
    let rec2 = d.path().join("sim2.csv");
    ok(&["simulate", "--road", s(&erd), "--out", s(&rec2)]);
    let out = ok(&[
        "validate",
        "--road",
        s(&erd),
        "--measured",
        s(&rec2),
        "--quantity",
        "rear_axle",
    ]);
    assert!(out.contains("r.erd"), "{out}");
    assert!(out.contains("RMS") && out.contains("0.0000"), "{out}");
}

#[test]
fn bad_road_files_are_refused_with_file_and_line() {
    let d = tempfile::tempdir().unwrap();
    let ltpp = |npts: usize, rows: &str| {
        format!(
            "ERDFILEV2.00\n      3,   {npts},     -1,      1,      5,       0.0250,     -1,\n\
             TITLE   LTPP SPS Section 06B410SF: Run 1\nUNITSNAMmm      mm      mm\nXUNITS  m\n\
             DATE    11/Apr/1997\n\nEND\n{rows}"
        )
    };
    let rows = " 1 2 3\n 4 5 6\n";
    let cases = [
        (ltpp(3, rows), "p.erd:10:", "after 6 of 9 numbers"),
        (
            ltpp(2, rows).replace("      5,", "      4,"),
            "p.erd:2:",
            "Binary ERD",
        ),
        (
            ltpp(2, " 1 2 3\n 4 abc 6\n"),
            "p.erd:10:",
            "`abc` is not a number",
        ),
        (
            ltpp(2, rows).replace("0.0250", "0.0"),
            "p.erd:2:",
            "positive",
        ),
        (
            ltpp(2, rows).replace("0.0250", "-0.1"),
            "p.erd:2:",
            "positive",
        ),
        (
            "distance_m,elevation_m\n0,0\n1,1\n".into(),
            "p.erd:1:",
            "not an ERD file",
        ),
    ];
    let path = d.path().join("p.erd");
    let p = s(&path);
    for (text, place, what) in cases {
        std::fs::write(&path, &text).unwrap();
        for cmd in [
            vec!["road", "info", p],
            vec!["road", "psd", p],
            vec!["road", "filter", p, "/dev/null", "--iri-filter"],
            vec!["simulate", "--road", p],
            vec!["sweep", "--road", p, "--steps", "2"],
        ] {
            assert_fails(&cmd, &[place, what]);
        }
    }
    assert_fails(
        &["road", "info", "/no/such.erd"],
        &["cannot read", "/no/such.erd"],
    );
}

#[test]
fn bad_road_options_are_reported() {
    assert_fails(
        &["simulate", "--class", "A", "--tracks", "3"],
        &["road tracks = 3", "1 (one track) or 2"],
    );
    assert_fails(
        &["simulate", "--tracks", "2"],
        &["tracks", "only together with a synthetic road"],
    );
    assert_fails(
        &["road", "generate", "--class", "A", "--track-width", "1.5"],
        &["track width", "only together with two tracks"],
    );
    assert_fails(
        &[
            "road",
            "generate",
            "--class",
            "A",
            "--tracks",
            "2",
            "--track-width",
            "-1",
        ],
        &["track width", "(0, 10] m"],
    );
    assert_fails(
        &["simulate", "--tyre-contact-length", "0"],
        &["tyre contact length", "two point spacings (0.1 m)"],
    );
    assert_fails(
        &["sweep", "--tyre-contact-length", "1e4"],
        &["tyre contact length", "at most the profile length"],
    );
    assert_fails(
        &["road", "info", "--segment", "0"],
        &["IRI segment length", "0.05 m"],
    );
    assert_fails(
        &["road", "info", "x.csv", "--class", "A"],
        &["cannot be used with"],
    );
    assert_fails(
        &[
            "road",
            "generate",
            "--regenerate-default",
            "--bump-height",
            "0.01",
        ],
        &["--regenerate-default", "alone"],
    );
    // A coarse synthetic road has no IRI: noted, not an error; a short one has no PSD.
    let out = ok(&["road", "info", "--class", "A", "--spacing", "0.5"]);
    assert!(
        out.contains("note: no IRI: spacing 0.5 m is coarser than 0.3048 m"),
        "{out}"
    );
    assert_fails(
        &[
            "road",
            "psd",
            "--class",
            "A",
            "--length",
            "2",
            "--spacing",
            "0.05",
        ],
        &["road PSD profile", "at least 64 points"],
    );
    assert_fails(&["road"], &["Usage: busdyn road <COMMAND>"]);
}

#[test]
fn bad_filters_are_reported() {
    let d = tempfile::tempdir().unwrap();
    let input = d.path().join("in.csv");
    sine_csv(&input, 5.0);
    let i = s(&input);
    let o = d.path().join("o.erd");
    let out = s(&o);
    assert_fails(
        &["road", "filter", i, out],
        &["required arguments", "--lowpass"],
    );
    assert_fails(
        &["road", "filter", i, out, "--lowpass", "1", "--iri-filter"],
        &["cannot be used with"],
    );
    assert_fails(
        &["road", "filter", i, out, "--bandpass", "3"],
        &["--bandpass", "SHORT,LONG"],
    );
    assert_fails(
        &["road", "filter", i, out, "--bandpass", "5,1"],
        &["long cut-off", "longer than the short cut-off 5 m"],
    );
    assert_fails(
        &["road", "filter", i, out, "--butterworth", "a,b"],
        &["--butterworth = a,b", "one of them may be left empty"],
    );
    assert_fails(
        &["road", "filter", i, out, "--butterworth", ","],
        &["--butterworth = ,"],
    );
    assert_fails(
        &["road", "filter", i, out, "--lowpass", "1", "--order", "3"],
        &["lowpass filter setting order", "only short"],
    );
    assert_fails(
        &[
            "road",
            "filter",
            i,
            out,
            "--butterworth",
            "1,10",
            "--order",
            "11",
        ],
        &["--order", "from 1 to 10"],
    );
    assert_fails(
        &["road", "filter", i, out, "--lowpass", "0.01"],
        &[
            "moving-average short cut-off",
            "two point spacings (0.02 m)",
        ],
    );
    assert_fails(
        &["road", "filter", i, out, "--highpass", "1e6"],
        &["at most the profile length 200 m"],
    );
    assert_fails(
        &["road", "filter", i, out, "--tyre-contact-length", "-1"],
        &["tyre contact length (m) = -1"],
    );
    assert!(!o.exists());
    // ERD needs a uniform grid: an uneven CSV is refused for ERD output, nothing is written.
    let uneven = d.path().join("uneven.csv");
    let rows: String = (0..200)
        .map(|i| format!("{},0\n", if i == 7 { 7.5 } else { i as f64 }))
        .collect();
    std::fs::write(&uneven, format!("distance_m,elevation_m\n{rows}")).unwrap();
    assert_fails(
        &["road", "filter", s(&uneven), out, "--lowpass", "5"],
        &["non-uniform point spacing", "resample"],
    );
    assert!(!o.exists());
}

#[test]
fn bad_validation_inputs_are_reported() {
    let d = tempfile::tempdir().unwrap();
    let rec = d.path().join("sim.csv");
    ok(&["simulate", "--duration", "2", "--out", s(&rec)]);
    let r = s(&rec);
    let pairing = "--measured FILE --quantity Q";
    assert_fails(
        &["validate", "--quantity", "driver", "--measured", r],
        &[
            "--quantity driver comes before any --measured FILE",
            pairing,
        ],
    );
    assert_fails(
        &["validate", "--measured", r],
        &[
            "has no --quantity",
            "driver, front_axle, rear_axle",
            pairing,
        ],
    );
    assert_fails(
        &[
            "validate",
            "--measured",
            r,
            "--quantity",
            "driver",
            "--column",
            "a",
            "--column",
            "b",
        ],
        &["has a second --column (b)"],
    );
    assert_fails(
        &["validate", "--measured", r, "--quantity", "wheel"],
        &[
            "measured quantity = wheel",
            "driver, front_axle or rear_axle",
        ],
    );
    assert_fails(&["validate"], &["--measured <FILE>"]);
    assert_fails(
        &[
            "validate",
            "--measured",
            r,
            "--quantity",
            "driver",
            "--column",
            "acc",
        ],
        &["no column `acc`", "acc_driver_m_s2"],
    );
    // A 2 s record against the default 7 s run.
    assert_fails(
        &["validate", "--measured", r, "--quantity", "driver"],
        &[
            "shorter than the run",
            "2 s (2001 samples at",
            "7 s (7001 samples",
        ],
    );
    assert_fails(
        &[
            "validate",
            "--measured",
            r,
            "--quantity",
            "driver",
            "--fs",
            "-5",
            "--duration",
            "1",
        ],
        &["sample rate", "-5", "a positive rate"],
    );
    let bare = d.path().join("bare.csv");
    std::fs::write(&bare, "a\n1\n2\n").unwrap();
    assert_fails(
        &[
            "validate",
            "--measured",
            s(&bare),
            "--quantity",
            "driver",
            "--column",
            "a",
        ],
        &["bare.csv", "no sample rate", "--fs"],
    );
    assert_fails(
        &[
            "validate",
            "--measured",
            "/no/such.csv",
            "--quantity",
            "driver",
        ],
        &["cannot read", "/no/such.csv"],
    );
    // A JSON file where a figure goes would be lost: refused before anything is written.
    let clash = d.path().join("record1_driver_psd.svg");
    assert_fails(
        &[
            "validate",
            "--measured",
            r,
            "--quantity",
            "driver",
            "--duration",
            "1",
            "--json",
            s(&clash),
            "--plot",
            s(d.path()),
        ],
        &["--json and --plot", "different files"],
    );
    assert!(!clash.exists());
}

#[test]
fn a_measured_profile_on_an_absolute_datum_gives_the_figures_of_its_roughness() {
    // The newcomer's case: elevations near 583 m above datum, starting at 478 m, 0.25 m
    // spacing, a 1 % grade. With the default settings the figures must be those of the same
    // roughness on a level road from zero (the model's linearity: a datum and a steady grade
    // are a rigid lift and heave), and the output names the datum, start and grade.
    let dir = tempfile::tempdir().unwrap();
    let level = dir.path().join("level.csv");
    let p1 = dir.path().join("p1.csv");
    let d = default_road().resampled(0.25).unwrap();
    let mut a = String::from("distance_m,elevation_m\n");
    let mut b = a.clone();
    for (x, z) in d.distance_m.iter().zip(&d.elevation_m) {
        a.push_str(&format!("{x},{z}\n"));
        b.push_str(&format!("{},{}\n", x + 478.0, z + 583.0 + 0.01 * x));
    }
    std::fs::write(&level, a).unwrap();
    std::fs::write(&p1, b).unwrap();
    let run = |road: &Path, json_out: &Path| {
        let out = ok(&[
            "simulate",
            "--road",
            road.to_str().unwrap(),
            "--speed",
            "60",
            "--metrics-json",
            json_out.to_str().unwrap(),
        ]);
        (out, json(json_out))
    };
    let (out, m) = run(&p1, &dir.path().join("p1.json"));
    let (_, reference) = run(&level, &dir.path().join("level.json"));
    assert!(out.contains("road datum:") && out.contains("583.0") && out.contains("478.000"));
    assert!(out.contains("mean grade +1.0"), "{out}");
    let aw = |v: &serde_json::Value| v["metrics"]["comfort"]["aw"].as_f64().unwrap();
    let dlc = |v: &serde_json::Value, axle: &str| v["metrics"][axle]["dlc"].as_f64().unwrap();
    assert!(aw(&m) < 1.0, "a_w {}", aw(&m));
    assert!((aw(&m) / aw(&reference) - 1.0).abs() < 1e-6);
    for axle in ["front_axle_load", "rear_axle_load"] {
        assert!((dlc(&m, axle) / dlc(&reference, axle) - 1.0).abs() < 1e-6);
    }
    assert_eq!(m["warnings"], reference["warnings"]);
}

#[test]
fn a_profile_with_a_gap_is_refused_at_its_line_not_bridged() {
    // Issue 27: 1000 points at 0.05 m, a 100 m gap, 200 more: "spacing 0.0833 m" and a
    // straight line across.
    let d = tempfile::tempdir().unwrap();
    let path = d.path().join("gap.csv");
    let mut text = String::from("distance_m,elevation_m\n");
    for i in 0..1000 {
        text.push_str(&format!("{},0.001\n", i as f64 * 0.05));
    }
    for i in 0..200 {
        text.push_str(&format!("{},0.002\n", 149.95 + i as f64 * 0.05));
    }
    std::fs::write(&path, &text).unwrap();
    // Header line 1, point k on line k + 2: the first after the gap (k = 1000) on line 1002.
    for cmd in [
        vec!["road", "info", s(&path)],
        vec!["simulate", "--road", s(&path)],
    ] {
        assert_fails(
            &cmd,
            &[
                &format!("{}:1002:", s(&path)),
                "a gap of 100 m between distances 49.95 m and 149.95 m",
                "median spacing 0.05 m",
                "split the profile",
            ],
        );
    }
}

#[test]
fn echoed_headers_are_capped_and_erd_titles_may_be_latin_1() {
    let d = tempfile::tempdir().unwrap();
    // A 100 000-column header: the message quotes 200 characters and counts the rest.
    let wide = d.path().join("wide.csv");
    let header: Vec<String> = (0..100_000).map(|i| format!("c{i}")).collect();
    let header = header.join(",");
    std::fs::write(&wide, format!("{header}\n")).unwrap();
    let o = busdyn(&["road", "info", s(&wide)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    let more = header.chars().count() - 200;
    assert!(e.contains(&format!("… ({more} more characters)")), "{e}");
    assert!(e.len() < 1000, "{} bytes", e.len());
    // One Latin-1 byte (0xE9, é) in TITLE is text; the title reads back lossily.
    let erd = d.path().join("latin1.erd");
    let mut bytes = b"ERDFILEV2.00\n      1,   20,     -1,      1,      5,       0.0250,     -1,\n\
        TITLE   Route nationale, chauss"
        .to_vec();
    bytes.push(0xE9);
    bytes.extend_from_slice(b"e\nUNITSNAMmm\nXUNITS  m\nEND\n");
    for i in 0..20 {
        bytes.extend_from_slice(format!(" {}\n", i % 3).as_bytes());
    }
    std::fs::write(&erd, &bytes).unwrap();
    let out = ok(&["road", "info", s(&erd)]);
    assert!(out.contains("chauss\u{fffd}e"), "{out}");
    // Binary bytes in the header are still refused.
    let mut bin = bytes.clone();
    let at = bin.iter().position(|&b| b == 0xE9).unwrap();
    bin.splice(at..at, [0u8, 0x01]);
    std::fs::write(&erd, &bin).unwrap();
    assert_fails(&["road", "info", s(&erd)], &[":3:", "binary ERD data"]);
    // A non-physical sample interval is refused at line 2 with the allowed range.
    let tiny = String::from_utf8_lossy(&bytes).replace("0.0250", "1e-300");
    std::fs::write(&erd, tiny).unwrap();
    assert_fails(
        &["road", "info", s(&erd)],
        &[":2:", "sample interval 1e-300 m", "1e-6 m to 1e3 m"],
    );
}

#[test]
fn opencrg_roads_are_written_read_and_driven() {
    let d = tempfile::tempdir().unwrap();
    let crg = d.path().join("r.crg");
    let csv = d.path().join("r.csv");
    let c = crg.to_str().unwrap();
    let road = [
        "--class",
        "B",
        "--length",
        "100",
        "--spacing",
        "0.1",
        "--tracks",
        "2",
    ];
    let out = ok(&[&["road", "generate", "--out", c][..], &road].concat());
    assert!(out.contains("as OpenCRG KRBI"), "{out}");
    ok(&[
        &["road", "generate", "--out", csv.to_str().unwrap()][..],
        &road,
    ]
    .concat());
    // The CRG's tracks are the CSV's to float32 rounding: the same IRI to 3 decimals.
    let info = ok(&["road", "info", c]);
    assert!(info.contains("OpenCRG KRBI, tracks at v = ±1 m"), "{info}");
    let iri = |s: &str| {
        s.lines()
            .find(|l| l.starts_with("IRI"))
            .unwrap()
            .to_string()
    };
    let from_csv = ok(&["road", "info", csv.to_str().unwrap()]);
    assert_eq!(iri(&info), iri(&from_csv));
    ok(&["simulate", "--road", c, "--speed", "40", "--duration", "2"]);
    let o = busdyn(&["road", "info", c, "--track-width", "3"]);
    assert_ne!(o.status.code(), Some(0));
    assert!(
        stderr(&o).contains("outside the surface's long sections"),
        "{}",
        stderr(&o)
    );
}
