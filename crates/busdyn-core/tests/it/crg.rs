//! OpenCRG surfaces: hand-written files in each of the four data formats (bytes made here from
//! the layout of the ASAM OpenCRG user guide, independently of busdyn's writer) give the
//! tracks worked out by hand — across-v interpolation, banking ±v·b, integrated slope — every
//! malformed file is refused with its place, and a KRBI file written from the WTP-46 test
//! profile gives its published IRI (World Bank Technical Paper 46, pp. 41–42).

use busdyn_core::road::{
    CrgFormat, CrgSurface, Profile, ProfileFormat, RoadInfo, RoadOptions, profile_from_crg_bytes,
    profile_to_crg,
};

/// The separator line: 72 `$`.
fn sep() -> String {
    format!("{}\n", "$".repeat(72))
}

/// An LDFI surface: three numbered sections at v = −1.5, 0, 1.5 m, u = 10.0 … 10.3 m.
fn ldfi() -> String {
    format!(
        "$CT\nhand-written LDFI test surface\n$\n$ROAD_CRG\nreference_line_start_u = 10.0\n\
         reference_line_end_u   = 10.3\nreference_line_increment = 0.1\n\
         long_section_v_right = -1.5\nlong_section_v_left = 1.5\nlong_section_v_increment = 1.5\n\
         $\n$KD_DEFINITION\n#:LDFI\nD:long section 1,m\nD:long section 2,m\nD:long section 3,m\n\
         $\n{}{}",
        sep(),
        " 3.0000000000000E-03 0.0000000000000E+00 6.0000000000000E-03
-3.0000000000000E-03 1.5000000000000E-03 3.0000000000000E-03
 4.5000000000000E-03-1.5000000000000E-03 0.0000000000000E+00
 0.0000000000000E+00 3.0000000000000E-03-6.0000000000000E-03
"
    )
}

/// The sections of [`ldfi`] (right v = −1.5, middle v = 0, left v = 1.5), m.
const LDFI_ROWS: [[f64; 3]; 4] = [
    [0.003, 0.0, 0.006],
    [-0.003, 0.0015, 0.003],
    [0.0045, -0.0015, 0.0],
    [0.0, 0.003, -0.006],
];

#[test]
fn ldfi_tracks_are_the_sections_interpolated_across_v() {
    let text = ldfi();
    // Width 3 m: the tracks are the outer sections exactly.
    let p = Profile::from_text(&text, "hand.crg").unwrap();
    assert_eq!(Profile::detect_format(&text).unwrap(), ProfileFormat::Crg);
    let outer = profile_from_crg_bytes(text.as_bytes(), "hand.crg", Some(3.0)).unwrap();
    let (l, r) = outer.tracks_m.clone().unwrap();
    for (i, row) in LDFI_ROWS.iter().enumerate() {
        assert_eq!((l[i], r[i]), (row[2], row[0]), "u index {i}");
        assert!((outer.distance_m[i] - (10.0 + 0.1 * i as f64)).abs() < 1e-12);
    }
    // The default width 2 m puts the tracks at v = ±1, 2/3 of the way from the middle to the
    // outer sections: z = z_mid/3 + 2·z_outer/3.
    let (l, r) = p.tracks_m.clone().unwrap();
    for (i, row) in LDFI_ROWS.iter().enumerate() {
        assert!((l[i] - (row[1] / 3.0 + 2.0 * row[2] / 3.0)).abs() < 1e-15);
        assert!((r[i] - (row[1] / 3.0 + 2.0 * row[0] / 3.0)).abs() < 1e-15);
        assert!((p.elevation_m[i] - 0.5 * (l[i] + r[i])).abs() < 1e-18);
    }
    assert!(p.source.contains("OpenCRG LDFI"), "{}", p.source);
}

/// An LRFI surface of nine channels (two lines a record): sections at v = −3 … 3 m given by
/// position, banking and heading; u from the `U:` channel; a NaN cell at u = 0, v = 3.
fn lrfi() -> String {
    let mut s =
        String::from("$ROAD_CRG\n$\n$KD_DEFINITION\n#:LRFI\nU:reference line u,m,0.0,0.5\n");
    for v in [-3, -2, -1, 0, 1, 2, 3] {
        s.push_str(&format!("D:long section at v = {v}.0,m\n"));
    }
    s.push_str("D:reference line banking,m/m\nD:reference line phi,rad\n$\n");
    s + &sep()
        + "   0.00100   0.00200   0.00300   0.00400   0.00500   0.00600**********   0.02000
   0.10000
  -0.00100  -0.00200  -0.00300  -0.00400  -0.00500  -0.00600  -0.00700  -0.01000
   0.10000
   0.00050   0.00100   0.00150   0.00200   0.00250   0.00300   0.00350   0.00000
   0.10000
"
}

#[test]
fn lrfi_banking_moves_the_tracks_by_v_times_the_banking() {
    let text = lrfi();
    let s = CrgSurface::from_bytes(text.as_bytes(), "bank.crg").unwrap();
    assert_eq!(s.format, CrgFormat::Lrfi);
    assert_eq!(s.v_m, vec![-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0]);
    assert!(s.z_m[6][0].is_nan());
    let p = s.to_profile(2.0, "bank.crg").unwrap();
    let (l, r) = p.tracks_m.clone().unwrap();
    // Sections at v = ±1 (0.005 / 0.003 …) plus and minus 1 m × banking.
    let want_l = [0.005 + 0.02, -0.005 - 0.01, 0.0025];
    let want_r = [0.003 - 0.02, -0.003 + 0.01, 0.0015];
    for i in 0..3 {
        assert_eq!(l[i], want_l[i], "left {i}");
        assert_eq!(r[i], want_r[i], "right {i}");
    }
    assert_eq!(p.distance_m, vec![0.0, 0.5, 1.0]);
    assert!(
        p.source.contains("ignored: reference-line heading"),
        "{}",
        p.source
    );
    // A 5 m track width puts the left track between v = 2 and 3: it crosses the NaN cell.
    let e = s.to_profile(5.0, "bank.crg").unwrap_err().to_string();
    assert!(
        e.contains("bank.crg") && e.contains("u = 0 m, v = 3 m"),
        "{e}"
    );
    let e = s.to_profile(7.0, "bank.crg").unwrap_err().to_string();
    assert!(e.contains("outside the surface's long sections"), "{e}");
}

/// A KRBI surface: sections 1 (v = −1) and 2 (v = 1) and a constant slope 0.01, u = 0 … 0.4 m;
/// 60 bytes of records padded with NaN to the 80-byte block.
fn krbi(records: &[[f32; 3]], end_u: f64) -> Vec<u8> {
    let mut b = format!(
        "$ROAD_CRG\nreference_line_start_u = 0.0\nreference_line_end_u = {end_u}\n\
         reference_line_increment = 0.1\nlong_section_v_right = -1.0\nlong_section_v_left = 1.0\n\
         $\n$KD_DEFINITION\n#:KRBI\nD:long section 1,m\nD:long section 2,m\n\
         D:reference line slope,m/m\n$\n{}",
        sep()
    )
    .into_bytes();
    let start = b.len();
    for r in records {
        for v in r {
            b.extend(v.to_be_bytes());
        }
    }
    while !(b.len() - start).is_multiple_of(80) {
        b.extend(f32::NAN.to_be_bytes());
    }
    b
}

const KRBI_ROWS: [[f32; 3]; 5] = [
    [0.001, 0.002, 0.01],
    [0.0015, -0.0025, 0.01],
    [-0.003, 0.004, 0.01],
    [0.0005, 0.0, 0.01],
    [0.002, -0.001, 0.01],
];

#[test]
fn krbi_slope_is_integrated_onto_the_tracks() {
    let b = krbi(&KRBI_ROWS, 0.4);
    let p = profile_from_crg_bytes(&b, "k.crg", None).unwrap();
    let (l, r) = p.tracks_m.unwrap();
    assert_eq!(l.len(), 5, "the NaN padding is not road");
    for (i, row) in KRBI_ROWS.iter().enumerate() {
        // Constant slope (0.01 stored as float32): the reference line rises linearly with u.
        let z_ref = f64::from(0.01f32) * 0.1 * i as f64;
        assert!(
            (l[i] - (f64::from(row[1]) + z_ref)).abs() < 1e-15,
            "left {i}"
        );
        assert!(
            (r[i] - (f64::from(row[0]) + z_ref)).abs() < 1e-15,
            "right {i}"
        );
    }
}

/// A KDBI surface whose sections are given by position, out of order (v = 1, −1, 0).
fn kdbi(records: &[[f64; 3]]) -> Vec<u8> {
    let mut b = format!(
        "$CT\nKDBI test\n$\n$ROAD_CRG\nreference_line_start_u = 5.0\n\
         reference_line_end_u = 5.5\nreference_line_increment = 0.25\n$\n$KD_DEFINITION\n#:KDBI\n\
         D:long section at v = 1.0,m\nD:long section at v = -1.0,m\nD:long section at v = 0,m\n$\n{}",
        sep()
    )
    .into_bytes();
    for r in records {
        for v in r {
            b.extend(v.to_be_bytes());
        }
    }
    b.extend(f64::NAN.to_be_bytes());
    b
}

const KDBI_ROWS: [[f64; 3]; 3] = [
    [0.004, -0.002, 0.001],
    [0.0, 0.002, -0.001],
    [0.003, 0.001, 0.002],
];

#[test]
fn kdbi_tracks_between_sections_are_interpolated_by_hand() {
    let b = kdbi(&KDBI_ROWS);
    // Width 1 m: v = ±0.5 lies half-way between the middle section and each outer one.
    let p = profile_from_crg_bytes(&b, "d.crg", Some(1.0)).unwrap();
    let (l, r) = p.tracks_m.unwrap();
    for (i, [left, right, mid]) in KDBI_ROWS.iter().enumerate() {
        assert!((l[i] - 0.5 * (mid + left)).abs() < 1e-18, "left {i}");
        assert!((r[i] - 0.5 * (mid + right)).abs() < 1e-18, "right {i}");
    }
    assert_eq!(p.distance_m, vec![5.0, 5.25, 5.5]);
    // Read from a file by content (any name), and through the road options' track width.
    let dir = std::env::temp_dir().join(format!("busdyn-crg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("surface.dat");
    std::fs::write(&path, &b).unwrap();
    let from_file = Profile::from_path(&path).unwrap();
    // The default 2 m width: the left track is the section at v = 1.
    let left_default: Vec<f64> = KDBI_ROWS.iter().map(|r| r[0]).collect();
    assert_eq!(from_file.tracks_m.unwrap().0, left_default);
    let opts = RoadOptions {
        file: Some(path.clone()),
        track_width_m: Some(1.0),
        ..RoadOptions::default()
    };
    let road = opts.build().unwrap();
    assert_eq!(road.profile.tracks_m.as_ref().unwrap().0, l);
    let csv = dir.join("road.csv");
    std::fs::write(&csv, "distance_m,elevation_m\n0,0\n1,0\n").unwrap();
    let e = RoadOptions {
        file: Some(csv),
        track_width_m: Some(1.0),
        ..RoadOptions::default()
    }
    .build()
    .unwrap_err()
    .to_string();
    assert!(e.contains("only with an OpenCRG surface"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn krbi_written_from_the_wtp46_profile_reads_back_and_gives_its_iri() {
    let z = crate::common::wtp46_bump();
    let x: Vec<f64> = (0..z.len()).map(|i| i as f64 * 0.25).collect();
    let right: Vec<f64> = z.iter().map(|v| 0.5 * v).collect();
    let p = Profile::two_track(x.clone(), z.clone(), right.clone(), "wtp46").unwrap();
    let bytes = profile_to_crg(&p, 2.0, "WTP-46 bump").unwrap();
    let back = profile_from_crg_bytes(&bytes, "wtp46.crg", None).unwrap();
    let (l, r) = back.tracks_m.clone().unwrap();
    let f32_of = |v: &[f64]| v.iter().map(|&a| f64::from(a as f32)).collect::<Vec<_>>();
    assert_eq!(l, f32_of(&z), "left bit-exact after f32 rounding");
    assert_eq!(r, f32_of(&right), "right bit-exact after f32 rounding");
    for (a, b) in back.distance_m.iter().zip(&x) {
        assert!((a - b).abs() < 1e-12);
    }
    // WTP-46: the bump's IRI over 0–30 m is 2.04955 m/km (half of it on the half-height right track).
    let info = RoadInfo::of(&back, None).unwrap();
    let il = info.iri_left_m_km.unwrap();
    let ir = info.iri_right_m_km.unwrap();
    assert!((il - 2.04955).abs() < 1e-5, "{il}");
    assert!((ir - 0.5 * 2.04955).abs() < 1e-5, "{ir}");
    // The 80-byte blocks are padded with NaN; the header fits 72 characters a line.
    let sep_at = bytes
        .windows(73)
        .position(|w| w == format!("{}\n", "$".repeat(72)).as_bytes());
    let data = bytes.len() - sep_at.unwrap() - 73;
    assert_eq!(data % 80, 0);
    assert_eq!(data, (121 * 8usize).div_ceil(80) * 80);
}

fn err_of(bytes: &[u8]) -> String {
    CrgSurface::from_bytes(bytes, "bad.crg")
        .unwrap_err()
        .to_string()
}

#[test]
fn malformed_crg_files_are_refused_with_their_place() {
    // Truncated inside a value (a cut binary file).
    let b = krbi(&KRBI_ROWS, 0.4);
    let e = err_of(&b[..b.len() - 80 + 6]);
    assert!(
        e.starts_with("bad.crg: truncated data") && e.contains("ends inside a value"),
        "{e}"
    );
    let e = err_of(&b[..b.len() - 80 + 28]);
    assert!(
        e.contains("truncated data: record 3 (byte offset") && e.contains("holds 1 of its 3"),
        "{e}"
    );
    // One whole record short of the u range: header line 3 holds the end u.
    let b4 = krbi(&KRBI_ROWS[..4], 0.4);
    let e = err_of(&b4[..b4.len() - 80 + 48]);
    assert!(
        e.starts_with("bad.crg:3: truncated data") && e.contains("needs 5"),
        "{e}"
    );
    // More records than the u range holds.
    let e = err_of(&krbi(&KRBI_ROWS, 0.3));
    assert!(
        e.starts_with("bad.crg:3: the header disagrees") && e.contains("hold 5"),
        "{e}"
    );
    // Text truncated in the middle of a two-line record.
    let t = lrfi();
    let t = &t[..t.len() - "   0.10000\n".len()];
    let e = err_of(t.as_bytes());
    assert!(
        e.contains("truncated data: record 3 holds 8 of its 9 values"),
        "{e}"
    );
    // v positions disagreeing with the number of sections (line 10: the v increment).
    let e = err_of(
        ldfi()
            .replace(
                "long_section_v_increment = 1.5",
                "long_section_v_increment = 1.0",
            )
            .as_bytes(),
    );
    assert!(
        e.starts_with("bad.crg:10: the header disagrees") && e.contains("defines 3"),
        "{e}"
    );
    // Missing mandatory keys.
    let e = err_of(
        ldfi()
            .replace("reference_line_increment = 0.1\n", "")
            .as_bytes(),
    );
    assert!(
        e.contains("missing mandatory key `reference_line_increment`"),
        "{e}"
    );
    let e = err_of(
        ldfi()
            .replace("long_section_v_right = -1.5\n", "")
            .as_bytes(),
    );
    assert!(
        e.contains("missing mandatory key `long_section_v_right`"),
        "{e}"
    );
    // Unknown data format, with its line.
    let e = err_of(ldfi().replace("#:LDFI", "#:LDXX").as_bytes());
    assert!(
        e.starts_with("bad.crg:13: unknown data format `LDXX`"),
        "{e}"
    );
    // A bad text field, a missing separator, a bad key value.
    let e = err_of(
        ldfi()
            .replace(" 4.5000000000000E-03", " 4.50000000000x0E-03")
            .as_bytes(),
    );
    assert!(
        e.starts_with("bad.crg:21: column 1: `4.50000000000x0E-03` is not a number"),
        "{e}"
    );
    let e = err_of(ldfi().replace(&sep(), "").as_bytes());
    assert!(e.contains("no separator"), "{e}");
    let e = err_of(ldfi().replace("= 10.3", "= ten").as_bytes());
    assert!(
        e.starts_with("bad.crg:6: `reference_line_end_u` = `ten` is not a number"),
        "{e}"
    );
}
