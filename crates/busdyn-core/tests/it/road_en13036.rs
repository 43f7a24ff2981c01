//! EN 13036-5 reference profiles ("low", "medium", "high", 1000 m at 0.05 m, elevation in mm)
//! against the standard's IRI per 20 m. The profiles are not shipped (their licence is not
//! cleared): set BUSDYN_EN13036_DIR to a folder holding `low_dx_50mm.txt`,
//! `medium_dx_50mm.txt` and/or `high_dx_50mm.txt` (tab-separated `x_m y_mm`, x = 0.05 …) and
//! run `cargo test -p busdyn-core --test it en13036 -- --ignored`. Every 20 m segment the files
//! cover is checked (a partial file checks fewer).

use busdyn_core::road::{IriInit, IriSteps};

/// IRI per 20 m, m/km, segments 1 and 2 (EN 13036-5 reference results): (profile,
/// [dx = 0.1 m: seg 1, seg 2], [dx = 0.05 m: seg 1, seg 2]).
const REFERENCE: [(&str, [f64; 2], [f64; 2]); 3] = [
    ("low", [0.514533, 0.774403], [0.518182, 0.780275]),
    ("medium", [1.413630, 1.627856], [1.428122, 1.637828]),
    ("high", [2.563911, 4.834366], [2.617854, 4.851770]),
];
/// Whole-profile continuous IRI at dx = 0.05 m for the complete files, m/km.
const WHOLE: [f64; 3] = [0.802448, 2.274295, 4.404095];

#[test]
#[ignore = "needs the EN 13036-5 profiles (BUSDYN_EN13036_DIR)"]
fn en13036_reference_profiles() {
    let dir = std::env::var("BUSDYN_EN13036_DIR").expect("set BUSDYN_EN13036_DIR");
    let mut checked = 0;
    for (k, (name, ref10, ref05)) in REFERENCE.iter().enumerate() {
        let Ok(text) = std::fs::read_to_string(format!("{dir}/{name}_dx_50mm.txt")) else {
            continue;
        };
        let y: Vec<f64> = text
            .lines()
            .filter_map(|l| l.split_whitespace().nth(1))
            .map(|v| v.parse::<f64>().unwrap() / 1000.0)
            .collect();
        let every_other: Vec<f64> = y.iter().skip(1).step_by(2).copied().collect();
        for (z, dx, want) in [(&y, 0.05, ref05), (&every_other, 0.1, ref10)] {
            let steps = IriSteps::compute(z, dx, IriInit::En13036).unwrap();
            let segs = steps.segments(0.0, 20.0).unwrap();
            let full = ((z.len() as f64 * dx) / 20.0).floor() as usize;
            for (s, w) in segs.iter().zip(want.iter()).take(full) {
                assert!(
                    (s.iri_m_km - w).abs() < 1e-5,
                    "{name} dx {dx}: {} vs {w}",
                    s.iri_m_km
                );
                checked += 1;
            }
            if dx == 0.05 && z.len() == 20_000 {
                assert!((steps.iri_m_km() - WHOLE[k]).abs() < 1e-5);
            }
        }
    }
    assert!(checked > 0, "no EN 13036-5 profile found in {dir}");
}
