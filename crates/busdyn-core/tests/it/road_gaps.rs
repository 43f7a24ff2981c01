//! Gaps in road profiles: a step over 10 times the median spacing is refused at its file line
//! or point, never bridged by a straight line, and no spacing shown is an average over a gap
//! (issue 27: a profile with a 100 m gap was reported as "spacing 0.0833 m").

use busdyn_core::Profile;
use busdyn_core::road::{RoadInfo, SpacingGap, median_step};

/// 0.05 m spacing from 0 to `before` m, then a jump of `gap` m and 0.05 m on for `after` m.
fn gapped(before: f64, gap: f64, after: f64) -> Vec<f64> {
    let n1 = (before / 0.05).round() as usize;
    let n2 = (after / 0.05).round() as usize;
    let mut x: Vec<f64> = (0..=n1).map(|i| i as f64 * 0.05).collect();
    let start = x[n1] + gap;
    x.extend((0..=n2).map(|i| start + i as f64 * 0.05));
    x
}

#[test]
fn a_gap_in_arrays_is_refused_naming_the_point_distances_and_median() {
    let x = gapped(50.0, 100.0, 10.0);
    let n = x.len();
    let e = Profile::new(x.clone(), vec![0.0; n], "arrays")
        .unwrap_err()
        .to_string();
    // Point 1001 (0-based) is the first after the gap: 1000 intervals of 0.05 m reach 50 m.
    for part in [
        "road profile arrays, distance of point 1001",
        "= 150",
        "a gap of 100 m between distances 50 m and 150 m",
        "median spacing 0.05 m",
        "split the profile",
        "resample",
    ] {
        assert!(e.contains(part), "`{part}` missing in: {e}");
    }
    let r = vec![0.0; n];
    assert!(Profile::two_track(x, r.clone(), r, "lr").is_err());
}

#[test]
fn a_gap_in_a_csv_file_names_its_line_past_comments_and_blank_lines() {
    let x = gapped(1.0, 5.0, 1.0);
    let mut text = String::from("# measured\ndistance_m,elevation_m\n");
    let mut gap_line = 0;
    for (i, v) in x.iter().enumerate() {
        if i == 7 {
            text.push_str("# a comment inside\n\n");
        }
        text.push_str(&format!("{v},0.001\n"));
        if (v - 6.0).abs() < 1e-9 {
            gap_line = text.lines().count();
        }
    }
    let e = Profile::from_text(&text, "gap.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!(
            "gap.csv:{gap_line}: a gap of 5 m between distances 1 m and 6 m"
        )),
        "line {gap_line}: {e}"
    );
    assert!(e.contains("median spacing 0.05 m"), "{e}");
    // The same on disk, through the streaming reader.
    let path = std::env::temp_dir().join(format!("busdyn_gap_{}.csv", std::process::id()));
    std::fs::write(&path, &text).unwrap();
    let e = Profile::from_path(&path).unwrap_err().to_string();
    std::fs::remove_file(&path).ok();
    assert!(e.contains(&format!(".csv:{gap_line}: a gap of 5 m")), "{e}");
}

#[test]
fn steps_within_ten_medians_and_keypoint_profiles_are_kept() {
    // 9.5 x the median: uneven sampling, not a gap.
    let mut x = gapped(2.0, 0.475, 2.0);
    let n = x.len();
    let p = Profile::new(x.clone(), vec![0.0; n], "uneven").unwrap();
    assert!((p.spacing() - 0.05).abs() < 1e-12, "{}", p.spacing());
    assert!(p.mean_spacing() > 0.055);
    // Just over 10 x is a gap.
    x = gapped(2.0, 0.51, 2.0);
    assert!(Profile::new(x, vec![0.0; n], "gap").is_err());
    // A ramp described by four keypoints keeps its long straight lines.
    assert!(Profile::new(vec![0.0, 50.0, 60.0, 1000.0], vec![0.0; 4], "ramp").is_ok());
}

#[test]
fn the_median_step_is_the_middle_interval() {
    // Intervals 1, 1, 3 -> 1; 1, 2, 4, 9 -> (2 + 4) / 2 = 3.
    assert_eq!(median_step(&[0.0, 1.0, 2.0, 5.0]), 1.0);
    assert_eq!(median_step(&[0.0, 1.0, 3.0, 7.0, 16.0]), 3.0);
    assert_eq!(median_step(&[0.0, 0.5]), 0.5);
    let g = SpacingGap::find(&gapped(1.0, 2.0, 1.0)).unwrap();
    assert_eq!(g.index, 21);
    assert!((g.from_m - 1.0).abs() < 1e-12 && (g.to_m - 3.0).abs() < 1e-12);
    assert!((g.median_spacing_m - 0.05).abs() < 1e-12);
}

#[test]
fn road_info_shows_the_median_spacing_of_a_non_uniform_profile() {
    // Alternating 0.04 and 0.06 m intervals plus a few 0.3 m ones: the median is 0.06 or
    // 0.04 per the counts, never the mean (which the 0.3 m steps pull up).
    let mut x: Vec<f64> = vec![0.0];
    for i in 0..3000 {
        let step = if i % 100 == 99 {
            0.3
        } else if i % 2 == 0 {
            0.04
        } else {
            0.06
        };
        x.push(x.last().unwrap() + step);
    }
    let n = x.len();
    let z: Vec<f64> = x.iter().map(|v| 0.001 * (v * 0.7).sin()).collect();
    let p = Profile::new(x, z, "logged").unwrap();
    // 1500 steps of 0.04, 1470 of 0.06, 30 of 0.3: the 1501st smallest of 3000 is 0.06 and
    // the 1500th 0.04 -> median 0.05.
    assert!((p.spacing() - 0.05).abs() < 1e-12, "{}", p.spacing());
    assert!((p.mean_spacing() - p.length() / (n - 1) as f64).abs() < 1e-15);
    let info = RoadInfo::of(&p, None).unwrap();
    assert!((info.spacing_m - 0.05).abs() < 1e-12, "{}", info.spacing_m);
    assert!(
        info.notes.iter().any(|s| s.contains("median spacing")),
        "{:?}",
        info.notes
    );
}
