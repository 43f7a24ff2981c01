//! Road-profile files: UMTRI ERD text (the LTPP header layout, units, round trip, tolerance of
//! CRLF, trailing commas, blank lines and unknown keywords, and every malformed file refused
//! with its line), reading by content, and reading from the file system (regular files only).

use std::io::Write;

use busdyn_core::road::{Iso8608, Profile, RoadClass, profile_from_erd_str, profile_to_erd_string};
use busdyn_core::road::{ProfileFormat, erd_from_str, profile_from_reader};

/// The LTPP header of a public ERD export (SPS section 06B410SF, 0.025 m, three mm channels).
fn ltpp(npts: usize, rows: &str) -> String {
    format!(
        "ERDFILEV2.00\n      3,   {npts},     -1,      1,      5,       0.0250,     -1,\n\
         TITLE   LTPP SPS Section 06B410SF: Run 1\nUNITSNAMmm      mm      mm\nXUNITS  m\n\
         DATE    11/Apr/1997\n\nEND\n{rows}"
    )
}

fn erd_err(text: &str) -> String {
    profile_from_erd_str(text, "p.erd").unwrap_err().to_string()
}

#[test]
fn ltpp_header_reads_with_units_and_spacing() {
    let text = ltpp(
        4,
        " 0.0 1.0 9.0\n 1.5 -2.0 9.0\n 3.0 0.5 9.0\n -1.0 0.0 9.0\n",
    );
    let erd = erd_from_str(&text, "p.erd").unwrap();
    assert_eq!(
        erd.title.as_deref(),
        Some("LTPP SPS Section 06B410SF: Run 1")
    );
    assert_eq!(erd.spacing_m, 0.025);
    assert_eq!(erd.channels.len(), 3);
    assert_eq!(erd.channels[0].values_m, vec![0.0, 1.5e-3, 3e-3, -1e-3]);
    let x = erd.distances_m();
    assert_eq!(x.len(), 4);
    assert!(
        x.iter()
            .enumerate()
            .all(|(i, v)| (v - 0.025 * i as f64).abs() < 1e-15)
    );
    // Three channels, no names: the first two are the left and right tracks.
    let p = erd.to_profile("p.erd").unwrap();
    let (l, r) = p.tracks_m.clone().unwrap();
    assert_eq!(l, erd.channels[0].values_m);
    assert_eq!(r, erd.channels[1].values_m);
    assert_eq!(p.elevation_m[1], 0.5 * (1.5e-3 - 2e-3));
    assert!(p.source.contains("LTPP SPS"));
}

#[test]
fn units_convert_to_metres_and_names_choose_the_tracks() {
    // Inches and feet; SHORTNAM puts the right track first and a centre channel between.
    let text = "ERDFILEV2.00\n3,3,-1,1,5,0.5,-1,\nSHORTNAMRight   Centre  Left\n\
                UNITSNAMin      mm      ft\nXUNITS  ft\nEND\n1 5 1\n2 5 2\n3 5 3\n";
    let erd = erd_from_str(text, "u.erd").unwrap();
    assert_eq!(erd.spacing_m, 0.5 * 0.3048);
    assert_eq!(
        erd.channels[0].values_m,
        vec![0.0254, 2.0 * 0.0254, 3.0 * 0.0254]
    );
    assert_eq!(
        erd.channels[2].values_m,
        vec![0.3048, 2.0 * 0.3048, 3.0 * 0.3048]
    );
    let p = erd.to_profile("u.erd").unwrap();
    let (l, r) = p.tracks_m.unwrap();
    assert_eq!(l, erd.channels[2].values_m);
    assert_eq!(r, erd.channels[0].values_m);
    // One channel: a single track.
    let one = "ERDFILEV2.00\n1,2,-1,1,5,0.1,-1\nUNITSNAMm\nXUNITS  m\nEND\n0.1\n0.2\n";
    let p = profile_from_erd_str(one, "one.erd").unwrap();
    assert!(p.tracks_m.is_none());
    assert_eq!(p.elevation_m, vec![0.1, 0.2]);
}

#[test]
fn erd_round_trip_is_exact() {
    for two in [false, true] {
        let mut p = Iso8608::class(RoadClass::C, 50.0, 0.05, 4)
            .generate()
            .unwrap();
        if two {
            let r: Vec<f64> = p.elevation_m.iter().map(|v| -0.5 * v + 1e-4).collect();
            p = Profile::two_track(p.distance_m.clone(), p.elevation_m.clone(), r, "lr").unwrap();
        }
        let text = profile_to_erd_string(&p, "busdyn test").unwrap();
        let q = profile_from_erd_str(&text, "rt.erd").unwrap();
        assert_eq!(q.elevation_m, p.elevation_m);
        assert_eq!(q.tracks_m, p.tracks_m);
        for (a, b) in q.distance_m.iter().zip(&p.distance_m) {
            assert!((a - b).abs() < 1e-12);
        }
        assert_eq!(
            Profile::from_text(&text, "rt").unwrap().elevation_m,
            p.elevation_m
        );
    }
    // A profile that does not start at 0 keeps its start (XSTART).
    let p = Profile::new(vec![478.0, 478.25, 478.5], vec![1.0, 2.0, 3.0], "off").unwrap();
    let text = profile_to_erd_string(&p, "offset").unwrap();
    assert!(text.contains("XSTART  478\n"), "{text}");
    let q = profile_from_erd_str(&text, "off.erd").unwrap();
    assert_eq!(q.distance_m, p.distance_m);
    // Non-uniform spacing cannot be written (ERD stores only the interval).
    let uneven = Profile::new(vec![0.0, 1.0, 3.0], vec![0.0; 3], "uneven").unwrap();
    let e = profile_to_erd_string(&uneven, "x").unwrap_err().to_string();
    assert!(e.contains("uniformly spaced"), "{e}");
}

#[test]
fn erd_tolerates_crlf_trailing_commas_blank_lines_and_unknown_keywords() {
    let text = "ERDFILEV2.00\r\n   2,   3,  -1,   1,   5,  0.25,  -1,\r\nLONGNAMEleft wheel path\r\n\
                GENNAME whatever\r\nUNITSNAMmm      mm\r\nXUNITS  m\r\n\r\nEND\r\n\
                1.0, 2.0,\r\n\r\n3.0  4.0\r\n5.0\t6.0\r\n\r\n";
    let p = profile_from_erd_str(text, "crlf.erd").unwrap();
    let (l, r) = p.tracks_m.unwrap();
    assert_eq!(l, vec![1e-3, 3e-3, 5e-3]);
    assert_eq!(r, vec![2e-3, 4e-3, 6e-3]);
    assert_eq!(p.distance_m, vec![0.0, 0.25, 0.5]);
}

#[test]
fn malformed_erd_is_refused_with_file_line_and_expectation() {
    let ok_rows = " 1 2 3\n 4 5 6\n";
    let cases: Vec<(String, &str, &str)> = vec![
        ("ERDFILE\n".into(), "p.erd:1:", "ERDFILEV2.00"),
        ("ERDFILEV2.00\n".into(), "p.erd:2:", "layout line"),
        (
            "ERDFILEV2.00\n3, 2, -1, 1, 5, 0.025,\n".into(),
            "p.erd:2:",
            "7 comma-separated",
        ),
        (
            "ERDFILEV2.00\nx, 2, -1, 1, 5, 0.025, -1,\n".into(),
            "p.erd:2:",
            "not an integer",
        ),
        (
            ltpp(2, ok_rows).replace("0.0250", "0.0"),
            "p.erd:2:",
            "positive",
        ),
        (
            ltpp(2, ok_rows).replace("0.0250", "-0.1"),
            "p.erd:2:",
            "positive",
        ),
        // Storage fields other than the text layout: binary or unknown.
        (
            ltpp(2, ok_rows).replace("      5,", "      4,"),
            "p.erd:2:",
            "Binary ERD",
        ),
        (
            ltpp(2, ok_rows).replace("mm      mm      mm", "mm      mm      furlong"),
            "p.erd:4:",
            "unknown unit `furlong`",
        ),
        (
            ltpp(2, ok_rows).replace("UNITSNAMmm      mm      mm", "UNITSNAMmm      mm"),
            "p.erd:4:",
            "one per channel",
        ),
        (
            ltpp(2, ok_rows).replace("XUNITS  m", "XUNITS  parsec"),
            "p.erd:5:",
            "XUNITS",
        ),
        (
            ltpp(2, ok_rows).replace("XUNITS  m\n", ""),
            "p.erd:7:",
            "no XUNITS",
        ),
        (
            ltpp(2, ok_rows).replace("UNITSNAMmm      mm      mm\n", ""),
            "p.erd:7:",
            "no UNITSNAM",
        ),
        (
            ltpp(2, ok_rows).replace("END\n", "").replace(ok_rows, ""),
            "p.erd:",
            "no `END`",
        ),
        // Fewer numbers than promised (truncated), more than promised, text among numbers.
        (ltpp(3, ok_rows), "p.erd:10:", "after 6 of 9 numbers"),
        (
            ltpp(2, " 1 2 3\n 4 5\n"),
            "p.erd:10:",
            "sample 2 is incomplete",
        ),
        (ltpp(1, ok_rows), "p.erd:2:", "expected 2 to"),
        (ltpp(2, " 1 2 3\n 4 5 6\n 7\n"), "p.erd:11:", "more numbers"),
        (
            ltpp(2, " 1 2 3\n 4 abc 6\n"),
            "p.erd:10:",
            "`abc` is not a number",
        ),
        (ltpp(2, " 1 2 3\n 4 NaN 6\n"), "p.erd:10:", "finite"),
        // Physical limits apply to what the file holds.
        (ltpp(2, " 1 2 3\n 4e9 5 6\n"), "road profile", "1e3 m"),
        (
            ltpp(2, ok_rows).replace("0.0250", "1e300"),
            "p.erd:2:",
            "is 1e300 m; expected 1e-6 m to 1e3 m",
        ),
    ];
    for (text, place, what) in cases {
        let e = erd_err(&text);
        assert!(e.contains(place) && e.contains(what), "{text:?}\n=> {e}");
    }
}

#[test]
fn format_is_chosen_by_content() {
    let erd = "\u{feff}  ERDFILEV2.00\n1,2,-1,1,5,0.1,-1\nUNITSNAMm\nXUNITS  m\nEND\n0.1\n0.2\n";
    assert_eq!(Profile::detect_format(erd).unwrap(), ProfileFormat::Erd);
    assert_eq!(
        Profile::from_text(erd, "t").unwrap().elevation_m,
        vec![0.1, 0.2]
    );
    let csv = "distance_m,elevation_m\n0,0.1\n1,0.2\n";
    assert_eq!(Profile::detect_format(csv).unwrap(), ProfileFormat::Csv);
    assert_eq!(
        Profile::from_text(csv, "t").unwrap().elevation_m,
        vec![0.1, 0.2]
    );
    assert!(
        Profile::from_text("a\0b", "bin")
            .unwrap_err()
            .to_string()
            .contains("binary")
    );
    let p = profile_from_reader(erd.as_bytes(), "stream").unwrap();
    assert_eq!(p.elevation_m, vec![0.1, 0.2]);
}

#[test]
fn files_are_read_by_content_from_regular_files_and_pipes_only() {
    let dir = std::env::temp_dir().join(format!("busdyn-road-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::File::create(&path)
            .unwrap()
            .write_all(text.as_bytes())
            .unwrap();
        path
    };
    // An ERD file with a .csv name and a CSV file with a .txt name both read by content.
    let erd = "ERDFILEV2.00\n1,2,-1,1,5,0.1,-1\nUNITSNAMmm\nXUNITS  m\nEND\n1\n2\n";
    let p = Profile::from_path(write("erd_named.csv", erd)).unwrap();
    assert_eq!(p.elevation_m, vec![1e-3, 2e-3]);
    let p = Profile::from_path(write("plain.txt", "distance_m,elevation_m\n0,1\n1,2\n")).unwrap();
    assert_eq!(p.elevation_m, vec![1.0, 2.0]);
    // A .erd name whose content is not ERD says so; CSV errors keep file and line.
    let e = Profile::from_path(write("fake.erd", "distance_m,elevation_m\n0,1\n"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("fake.erd:1:") && e.contains("ERDFILEV2.00"),
        "{e}"
    );
    let e = Profile::from_path(write("bad.csv", "distance_m,elevation_m\n0,0\n1,x\n"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bad.csv:3:") && e.contains("not a number"),
        "{e}"
    );
    // A directory, a device and a missing file are refused without reading.
    let e = Profile::from_path(&dir).unwrap_err().to_string();
    assert!(e.contains("is a folder"), "{e}");
    let e = Profile::from_path("/dev/zero").unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
    let e = Profile::from_path(dir.join("missing.csv"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cannot read") && e.contains("missing.csv"),
        "{e}"
    );
    // A pipe (process substitution, `--road <(zcat road.csv.gz)`) is read to its end.
    let fifo = dir.join("pipe");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        let writer = {
            let fifo = fifo.clone();
            std::thread::spawn(move || {
                std::fs::write(fifo, "distance_m,elevation_m\n0,0\n1,0.01\n2,0\n").unwrap()
            })
        };
        let p = Profile::from_path(&fifo).unwrap();
        writer.join().unwrap();
        assert_eq!(p.len(), 3);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn latin_1_header_text_is_read_lossily_and_binary_bytes_are_still_refused() {
    let text = ltpp(2, " 1 2 3\n 4 5 6\n");
    let mut bytes = text.replace("Run 1", "Run 1, chauss\u{1}e").into_bytes();
    let at = bytes.iter().position(|&b| b == 1).unwrap();
    bytes[at] = 0xE9; // Latin-1 é: invalid UTF-8, but text
    let erd = busdyn_core::road::read_erd(&bytes[..], "latin1.erd").unwrap();
    assert!(erd.title.as_deref().unwrap().ends_with("chauss\u{fffd}e"));
    bytes[at + 1] = 0; // a NUL beside it: binary
    let e = busdyn_core::road::read_erd(&bytes[..], "bin.erd")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("bin.erd:3:") && e.contains("binary ERD"),
        "{e}"
    );
    // Invalid UTF-8 among the numbers stays refused.
    let mut bytes = text.into_bytes();
    let n = bytes.len();
    bytes[n - 2] = 0xE9;
    let e = busdyn_core::road::read_erd(&bytes[..], "v.erd")
        .unwrap_err()
        .to_string();
    assert!(e.contains("binary ERD"), "{e}");
}

#[test]
fn non_physical_spacings_are_refused_with_the_allowed_range() {
    for (dx, unit, shown) in [
        ("1e-300", "m", "1e-300 m"),
        ("5000", "m", "5000 m"),
        ("1e-5", "mm", "1e-8 m"),
    ] {
        let text = ltpp(2, " 1 2 3\n 4 5 6\n")
            .replace("0.0250", dx)
            .replace("XUNITS  m", &format!("XUNITS  {unit}"));
        let e = erd_from_str(&text, "dx.erd").unwrap_err().to_string();
        assert!(
            e.starts_with("dx.erd:2:") && e.contains(shown) && e.contains("1e-6 m to 1e3 m"),
            "{dx} {unit}: {e}"
        );
    }
    // The generic constructor: a step below 1 um between any two points.
    let e = Profile::new(vec![0.0, 1.0, 1.0 + 1e-9], vec![0.0; 3], "arrays")
        .unwrap_err()
        .to_string();
    assert!(e.contains("step to point 2") && e.contains("1e-6 m"), "{e}");
}
