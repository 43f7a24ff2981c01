//! Frequency weightings: the analog cascade against the published tables, and the digital filter
//! against the analog cascade.
//!
//! Table data (docs/metrics.md, "Tables the weightings are checked against"):
//! transcription A = ISO 2631-1:1997 Tables 3/4 (factor ×1000, nominal band centres), as given by
//! several independent public transcriptions that agree with each other,
//! transcription B = ISO 2631-1 dB values (Tom Irvine's `weight_factors.m`, 2012),
//! transcription C = ISO 8041-1:2017 Annex B (4 s.f., exact centres 10^(n/10) Hz).

use std::f64::consts::PI;

use busdyn_core::BusdynError;
use busdyn_core::metrics::SosFilter;
use busdyn_core::metrics::weighting::{Weighting, weight};

/// (band number n, nominal centre Hz, transcription A ×1000, transcription B dB, transcription C).
struct Row(i32, f64, &'static str, &'static str, &'static str);

// Wk: n, nominal f (Hz), ISO 2631-1 table ×1000 (transcr. A), ISO 2631-1 dB (transcr. B),
// ISO 8041-1 Annex B factor (transcr. C); "-" = not given.
const WK: &[Row] = &[
    Row(-10, 0.1, "31.2", "-30.11", "0.03121"),
    Row(-9, 0.125, "48.6", "-26.26", "0.04931"),
    Row(-8, 0.16, "79", "-22.05", "0.07756"),
    Row(-7, 0.2, "121", "-18.33", "0.1207"),
    Row(-6, 0.25, "182", "-14.81", "0.1832"),
    Row(-5, 0.315, "263", "-11.60", "0.2644"),
    Row(-4, 0.4, "352", "-9.07", "0.3504"),
    Row(-3, 0.5, "418", "-7.57", "0.4188"),
    Row(-2, 0.63, "459", "-6.77", "0.4588"),
    Row(-1, 0.8, "477", "-6.43", "0.4767"),
    Row(0, 1.0, "482", "-6.33", "0.4825"),
    Row(1, 1.25, "484", "-6.29", "0.4846"),
    Row(2, 1.6, "494", "-6.12", "0.4935"),
    Row(3, 2.0, "531", "-5.49", "0.5308"),
    Row(4, 2.5, "631", "-4.01", "0.6335"),
    Row(5, 3.15, "804", "-1.90", "0.8071"),
    Row(6, 4.0, "967", "-0.29", "0.9648"),
    Row(7, 5.0, "1039", "0.33", "1.039"),
    Row(8, 6.3, "1054", "0.46", "1.054"),
    Row(9, 8.0, "1036", "0.31", "1.037"),
    Row(10, 10.0, "988", "-0.10", "0.9884"),
    Row(11, 12.5, "902", "-0.89", "0.8989"),
    Row(12, 16.0, "768", "-2.28", "0.7743"),
    Row(13, 20.0, "636", "-3.93", "0.6373"),
    Row(14, 25.0, "513", "-5.80", "0.5103"),
    Row(15, 31.5, "405", "-7.86", "0.4031"),
    Row(16, 40.0, "314", "-10.05", "0.316"),
    Row(17, 50.0, "246", "-12.19", "0.2451"),
    Row(18, 63.0, "186", "-14.61", "0.1857"),
    Row(19, 80.0, "132", "-17.56", "0.1339"),
    Row(20, 100.0, "88.7", "-21.04", "0.08873"),
    Row(21, 125.0, "54", "-25.35", "0.05311"),
    Row(22, 160.0, "28.5", "-30.91", "0.02922"),
    Row(23, 200.0, "15.2", "-36.38", "0.01528"),
    Row(24, 250.0, "7.9", "-42.00", "0.007795"),
    Row(25, 315.0, "3.98", "-48.00", "0.003935"),
    Row(26, 400.0, "1.95", "-54.20", "0.001978"),
];

// Wd: n, nominal f (Hz), ISO 2631-1 table ×1000 (transcr. A), ISO 2631-1 dB (transcr. B),
// ISO 8041-1 Annex B factor (transcr. C); "-" = not given.
const WD: &[Row] = &[
    Row(-10, 0.1, "62.4", "-24.09", "0.06242"),
    Row(-9, 0.125, "97.3", "-20.24", "0.09867"),
    Row(-8, 0.16, "158", "-16.01", "0.1553"),
    Row(-7, 0.2, "243", "-12.28", "0.242"),
    Row(-6, 0.25, "365", "-8.75", "0.3682"),
    Row(-5, 0.315, "530", "-5.52", "0.533"),
    Row(-4, 0.4, "713", "-2.94", "0.7097"),
    Row(-3, 0.5, "853", "-1.38", "0.854"),
    Row(-2, 0.63, "944", "-0.50", "0.9443"),
    Row(-1, 0.8, "992", "-0.07", "0.9914"),
    Row(0, 1.0, "1011", "0.10", "1.011"),
    Row(1, 1.25, "1008", "0.07", "1.007"),
    Row(2, 1.6, "968", "-0.28", "0.9707"),
    Row(3, 2.0, "890", "-1.01", "0.8913"),
    Row(4, 2.5, "776", "-2.20", "0.7733"),
    Row(5, 3.15, "642", "-3.85", "0.6398"),
    Row(6, 4.0, "512", "-5.82", "0.5143"),
    Row(7, 5.0, "409", "-7.76", "0.4081"),
    Row(8, 6.3, "323", "-9.81", "0.3226"),
    Row(9, 8.0, "253", "-11.93", "0.255"),
    Row(10, 10.0, "212", "-13.91", "0.2017"),
    Row(11, 12.5, "161", "-15.87", "0.1597"),
    Row(12, 16.0, "125", "-18.03", "0.1266"),
    Row(13, 20.0, "100", "-19.99", "0.1004"),
    Row(14, 25.0, "80", "-21.94", "0.07958"),
    Row(15, 31.5, "63.2", "-23.98", "0.06299"),
    Row(16, 40.0, "49.4", "-26.13", "0.04965"),
    Row(17, 50.0, "38.8", "-28.22", "0.03872"),
    Row(18, 63.0, "29.5", "-30.60", "0.02946"),
    Row(19, 80.0, "21.1", "-33.53", "0.0213"),
    Row(20, 100.0, "14.1", "-36.99", "0.01414"),
    Row(21, 125.0, "8.63", "-41.28", "0.008478"),
    Row(22, 160.0, "4.55", "-46.84", "0.004668"),
    Row(23, 200.0, "2.43", "-52.30", "0.002442"),
    Row(24, 250.0, "1.26", "-57.97", "0.001246"),
    Row(25, 315.0, "0.64", "-63.92", "0.0006293"),
    Row(26, 400.0, "0.31", "-70.12", "0.0003164"),
];

// Wc: n, nominal f (Hz), ISO 2631-1 table ×1000 (transcr. A), ISO 2631-1 dB (transcr. B),
// ISO 8041-1 Annex B factor (transcr. C); "-" = not given.
const WC: &[Row] = &[
    Row(-10, 0.1, "62.4", "-24.11", "0.06238"),
    Row(-9, 0.125, "97.2", "-20.25", "0.09858"),
    Row(-8, 0.16, "158", "-16.03", "0.1551"),
    Row(-7, 0.2, "243", "-12.03", "0.2415"),
    Row(-6, 0.25, "364", "-8.78", "0.3669"),
    Row(-5, 0.315, "527", "-5.56", "0.5302"),
    Row(-4, 0.4, "708", "-3.01", "0.7042"),
    Row(-3, 0.5, "843", "-1.48", "0.8442"),
    Row(-2, 0.63, "929", "-0.64", "0.9292"),
    Row(-1, 0.8, "972", "-0.24", "0.9716"),
    Row(0, 1.0, "991", "-0.08", "0.991"),
    Row(1, 1.25, "1000", "0.00", "1"),
    Row(2, 1.6, "1007", "0.06", "1.006"),
    Row(3, 2.0, "1012", "0.10", "1.012"),
    Row(4, 2.5, "1017", "0.15", "1.017"),
    Row(5, 3.15, "1022", "0.19", "1.023"),
    Row(6, 4.0, "1024", "0.20", "1.024"),
    Row(7, 5.0, "1013", "0.11", "1.013"),
    Row(8, 6.3, "974", "-0.23", "0.9739"),
    Row(9, 8.0, "891", "-1.00", "0.8941"),
    Row(10, 10.0, "776", "-2.20", "0.7762"),
    Row(11, 12.5, "647", "-3.79", "0.6425"),
    Row(12, 16.0, "512", "-5.82", "0.5166"),
    Row(13, 20.0, "409", "-7.77", "0.4098"),
    Row(14, 25.0, "325", "-9.76", "0.3236"),
    Row(15, 31.5, "256", "-11.84", "0.2549"),
    Row(16, 40.0, "199", "-14.02", "0.2002"),
    Row(17, 50.0, "156", "-16.13", "0.1557"),
    Row(18, 63.0, "118", "-18.53", "0.1182"),
    Row(19, 80.0, "84.4", "-21.47", "0.08538"),
    Row(20, 100.0, "-", "-24.94", "0.05665"),
    Row(21, 125.0, "-", "-29.24", "0.03394"),
    Row(22, 160.0, "-", "-34.80", "0.01868"),
    Row(23, 200.0, "-", "-40.26", "0.009772"),
    Row(24, 250.0, "-", "-45.92", "0.004987"),
    Row(25, 315.0, "-", "-51.88", "0.002518"),
    Row(26, 400.0, "-", "-58.08", "0.001266"),
];

// We: n, nominal f (Hz), ISO 2631-1 table ×1000 (transcr. A), ISO 2631-1 dB (transcr. B),
// ISO 8041-1 Annex B factor (transcr. C); "-" = not given.
const WE: &[Row] = &[
    Row(-10, 0.1, "62.5", "-24.08", "0.06252"),
    Row(-9, 0.125, "97.5", "-20.22", "0.09893"),
    Row(-8, 0.16, "159", "-15.98", "0.156"),
    Row(-7, 0.2, "245", "-12.23", "0.2435"),
    Row(-6, 0.25, "368", "-8.67", "0.3715"),
    Row(-5, 0.315, "536", "-5.41", "0.5394"),
    Row(-4, 0.4, "723", "-3.01", "0.7198"),
    Row(-3, 0.5, "862", "-1.29", "0.8635"),
    Row(-2, 0.63, "939", "-0.55", "0.9389"),
    Row(-1, 0.8, "941", "-0.53", "0.9423"),
    Row(0, 1.0, "880", "-1.11", "0.8798"),
    Row(1, 1.25, "772", "-2.25", "0.7683"),
    Row(2, 1.6, "632", "-3.99", "0.6372"),
    Row(3, 2.0, "512", "-5.82", "0.5127"),
    Row(4, 2.5, "409", "-7.77", "0.407"),
    Row(5, 3.15, "323", "-9.81", "0.3218"),
    Row(6, 4.0, "253", "-11.93", "0.2543"),
    Row(7, 5.0, "202", "-13.91", "0.2012"),
    Row(8, 6.3, "160", "-15.94", "0.1594"),
    Row(9, 8.0, "125", "-18.03", "0.1263"),
    Row(10, 10.0, "100", "-19.98", "0.1002"),
    Row(11, 12.5, "80.1", "-21.93", "0.07954"),
    Row(12, 16.0, "62.5", "-24.08", "0.06314"),
    Row(13, 20.0, "50", "-26.02", "0.05011"),
    Row(14, 25.0, "39.9", "-27.97", "0.03975"),
    Row(15, 31.5, "31.6", "-30.01", "0.03147"),
    Row(16, 40.0, "24.7", "-32.15", "0.02481"),
    Row(17, 50.0, "19.4", "-34.24", "0.01935"),
    Row(18, 63.0, "14.8", "-36.62", "0.01473"),
    Row(19, 80.0, "10.5", "-39.55", "0.01065"),
    Row(20, 100.0, "-", "-43.01", "0.007071"),
    Row(21, 125.0, "-", "-47.31", "0.004239"),
    Row(22, 160.0, "-", "-52.86", "0.002334"),
    Row(23, 200.0, "-", "-58.33", "0.001221"),
    Row(24, 250.0, "-", "-63.99", "0.0006232"),
    Row(25, 315.0, "-", "-69.94", "0.0003147"),
    Row(26, 400.0, "-", "-76.14", "0.0001582"),
];

// Wf: n, nominal f (Hz), ISO 2631-1 table ×1000 (transcr. A), ISO 2631-1 dB (transcr. B),
// ISO 8041-1 Annex B factor (transcr. C); "-" = not given.
const WF: &[Row] = &[
    Row(-17, 0.02, "24.2", "-32.33", "0.02407"),
    Row(-16, 0.025, "37.7", "-28.48", "0.03803"),
    Row(-15, 0.0315, "59.7", "-24.47", "0.06021"),
    Row(-14, 0.04, "97.1", "-20.25", "0.09619"),
    Row(-13, 0.05, "157", "-16.10", "0.1575"),
    Row(-12, 0.063, "267", "-11.49", "0.2675"),
    Row(-11, 0.08, "461", "-6.73", "0.4537"),
    Row(-10, 0.1, "695", "-3.16", "0.6951"),
    Row(-9, 0.125, "895", "-0.96", "0.9"),
    Row(-8, 0.16, "1006", "0.05", "1.004"),
    Row(-7, 0.2, "992", "-0.07", "0.9928"),
    Row(-6, 0.25, "854", "-1.37", "0.8501"),
    Row(-5, 0.315, "619", "-4.17", "0.6149"),
    Row(-4, 0.4, "384", "-8.31", "0.3884"),
    Row(-3, 0.5, "224", "-13.00", "0.2225"),
    Row(-2, 0.63, "116", "-18.69", "0.1157"),
    Row(-1, 0.8, "53", "-25.51", "0.05434"),
    Row(0, 1.0, "23.5", "-32.57", "0.02352"),
    Row(1, 1.25, "9.98", "-40.02", "0.009705"),
    Row(2, 1.6, "3.77", "-48.47", "0.003916"),
    Row(3, 2.0, "1.55", "-56.19", "0.001566"),
    Row(4, 2.5, "0.64", "-63.93", "-"),
    Row(5, 3.15, "0.25", "-71.96", "-"),
    Row(6, 4.0, "0.097", "-80.26", "-"),
];

// Wj: n, nominal f (Hz), ISO 2631-1 table ×1000 (transcr. A), ISO 2631-1 dB (transcr. B),
// ISO 8041-1 Annex B factor (transcr. C); "-" = not given.
const WJ: &[Row] = &[
    Row(-10, 0.1, "31", "-30.18", "0.03099"),
    Row(-9, 0.125, "48.3", "-26.32", "0.04897"),
    Row(-8, 0.16, "78.5", "-22.11", "0.07703"),
    Row(-7, 0.2, "120", "-18.38", "0.1199"),
    Row(-6, 0.25, "181", "-14.86", "0.1821"),
    Row(-5, 0.315, "262", "-11.65", "0.263"),
    Row(-4, 0.4, "351", "-9.10", "0.3489"),
    Row(-3, 0.5, "417", "-7.60", "0.4176"),
    Row(-2, 0.63, "458", "-6.78", "0.4585"),
    Row(-1, 0.8, "478", "-6.42", "0.4776"),
    Row(0, 1.0, "484", "-6.30", "0.4844"),
    Row(1, 1.25, "485", "-6.28", "0.4851"),
    Row(2, 1.6, "483", "-6.32", "0.4832"),
    Row(3, 2.0, "482", "-6.34", "0.4819"),
    Row(4, 2.5, "489", "-6.22", "0.4889"),
    Row(5, 3.15, "524", "-5.62", "0.5246"),
    Row(6, 4.0, "528", "-4.04", "0.6251"),
    Row(7, 5.0, "793", "-2.01", "0.7948"),
    Row(8, 6.3, "946", "-0.48", "0.947"),
    Row(9, 8.0, "1017", "0.15", "1.016"),
    Row(10, 10.0, "1030", "0.26", "1.03"),
    Row(11, 12.5, "1026", "0.22", "1.026"),
    Row(12, 16.0, "1018", "0.16", "1.019"),
    Row(13, 20.0, "1012", "0.10", "1.012"),
    Row(14, 25.0, "1007", "0.06", "1.006"),
    Row(15, 31.5, "1001", "0.00", "1"),
    Row(16, 40.0, "991", "-0.08", "0.9911"),
    Row(17, 50.0, "972", "-0.24", "0.972"),
    Row(18, 63.0, "931", "-0.62", "0.9304"),
    Row(19, 80.0, "843", "-1.48", "0.8465"),
    Row(20, 100.0, "-", "-3.01", "0.7075"),
    Row(21, 125.0, "-", "-5.36", "0.5338"),
    Row(22, 160.0, "-", "-8.78", "0.37"),
    Row(23, 200.0, "-", "-12.30", "0.2437"),
    Row(24, 250.0, "-", "-16.03", "0.1565"),
    Row(25, 315.0, "-", "-19.98", "0.09951"),
    Row(26, 400.0, "-", "-24.10", "0.06297"),
];

// Wb: n, nominal f (Hz), ISO 2631-1 table ×1000 (transcr. A), ISO 2631-1 dB (transcr. B),
// ISO 8041-1 Annex B factor (transcr. C); "-" = not given.
const WB: &[Row] = &[
    Row(-10, 0.1, "-", "-32.04", "0.02494"),
    Row(-9, 0.125, "-", "-28.20", "0.03941"),
    Row(-8, 0.16, "-", "-23.98", "0.06198"),
    Row(-7, 0.2, "-", "-20.23", "0.09645"),
    Row(-6, 0.25, "-", "-16.71", "0.1464"),
    Row(-5, 0.315, "-", "-13.51", "0.2113"),
    Row(-4, 0.4, "-", "-10.98", "0.28"),
    Row(-3, 0.5, "-", "-9.53", "0.3347"),
    Row(-2, 0.63, "-", "-8.71", "0.3666"),
    Row(-1, 0.8, "-", "-8.38", "0.3808"),
    Row(0, 1.0, "-", "-8.29", "0.3853"),
    Row(1, 1.25, "-", "-8.27", "0.3864"),
    Row(2, 1.6, "-", "-8.07", "0.3916"),
    Row(3, 2.0, "-", "-7.60", "0.4168"),
    Row(4, 2.5, "-", "-6.13", "0.496"),
    Row(5, 3.15, "-", "-3.58", "0.6653"),
    Row(6, 4.0, "-", "-1.02", "0.885"),
    Row(7, 5.0, "-", "0.21", "1.026"),
    Row(8, 6.3, "-", "0.46", "1.054"),
    Row(9, 8.0, "-", "0.21", "1.026"),
    Row(10, 10.0, "-", "-0.23", "0.9745"),
    Row(11, 12.5, "-", "-0.85", "0.9042"),
    Row(12, 16.0, "-", "-1.83", "0.8144"),
    Row(13, 20.0, "-", "-3.00", "0.7088"),
    Row(14, 25.0, "-", "-4.44", "0.5973"),
    Row(15, 31.5, "-", "-6.16", "0.4906"),
    Row(16, 40.0, "-", "-8.11", "0.395"),
    Row(17, 50.0, "-", "-10.09", "0.3118"),
    Row(18, 63.0, "-", "-12.43", "0.2389"),
    Row(19, 80.0, "-", "-15.34", "0.1734"),
    Row(20, 100.0, "-", "-18.72", "0.1154"),
    Row(21, 125.0, "-", "-23.00", "0.06929"),
    Row(22, 160.0, "-", "-28.56", "0.03818"),
    Row(23, 200.0, "-", "-34.03", "0.01999"),
    Row(24, 250.0, "-", "-39.69", "0.0102"),
    Row(25, 315.0, "-", "-46.65", "0.005154"),
    Row(26, 400.0, "-", "-51.84", "0.002591"),
];

fn table(w: Weighting) -> &'static [Row] {
    match w {
        Weighting::Wk => WK,
        Weighting::Wd => WD,
        Weighting::Wc => WC,
        Weighting::We => WE,
        Weighting::Wf => WF,
        Weighting::Wj => WJ,
        Weighting::Wb => WB,
    }
}

/// Half a unit in the last printed digit of `s`, relative to its value: the rounding error a
/// value printed to that precision can carry.
fn half_ulp_rel(s: &str) -> f64 {
    let v: f64 = s.parse().unwrap();
    let decimals = s.split('.').nth(1).map_or(0, str::len) as i32;
    // Trailing zeros of an integer ("100", "80") are not significant beyond the units digit.
    0.5 * 10f64.powi(-decimals) / v.abs()
}

/// Known errors in transcription A, excluded with the reason (docs/metrics.md, "Tables the
/// weightings are checked against").
fn skip_a(w: Weighting, f_nominal: f64) -> bool {
    // ISO 2631-1 Table 3 Wd at 10 Hz reads 212 in four transcriptions, but its own dB column
    // (−13.91 dB), ISO 8041-1 Annex B (0.2017) and the 1/f law of the neighbours give 202:
    // a misprint. Wj at 4 Hz reads 528 where the dB column (−4.04 dB) and formula give 628.
    matches!((w, f_nominal), (Weighting::Wd, 10.0) | (Weighting::Wj, 4.0))
}

/// Known errors in transcription B (docs/metrics.md, "Tables the weightings are checked against").
fn skip_b(w: Weighting, f_nominal: f64) -> bool {
    matches!(
        (w, f_nominal),
        // Wk 250 Hz printed −42.00 for −42.04; Wc 0.2 Hz and We 0.4 Hz are typos (rows copied
        // from elsewhere); Wb 1.6 Hz and 315 Hz disagree with the ISO 8041 definition.
        (Weighting::Wk, 250.0)
            | (Weighting::Wc, 0.2)
            | (Weighting::We, 0.4)
            | (Weighting::Wb, 1.6)
            | (Weighting::Wb, 315.0)
    )
}

#[test]
fn analog_matches_iso8041_annex_b_at_exact_centres() {
    let mut checked = 0;
    for w in Weighting::ALL {
        let mut worst = 0.0f64;
        for Row(n, _, _, _, c) in table(w) {
            if *c == "-" {
                continue;
            }
            let f = 10f64.powf(*n as f64 / 10.0);
            let want: f64 = c.parse().unwrap();
            let rel = (w.magnitude(f) / want - 1.0).abs();
            worst = worst.max(rel);
            assert!(
                rel < 1e-3,
                "{w} at {f} Hz: |H| = {} vs Annex B {want}",
                w.magnitude(f)
            );
            checked += 1;
        }
        eprintln!("{w}: worst relative deviation from ISO 8041-1 Annex B {worst:.2e}");
    }
    assert_eq!(checked, 6 * 37 + 21, "every Annex B entry was compared");
}

#[test]
fn analog_matches_iso2631_tables_at_nominal_centres() {
    let mut checked = 0;
    for w in Weighting::ALL {
        for Row(_, f, a, _, _) in table(w) {
            if *a == "-" || skip_a(w, *f) {
                continue;
            }
            let want = a.parse::<f64>().unwrap() / 1000.0;
            let tol = 3e-3f64.max(1.01 * half_ulp_rel(a));
            let rel = (w.magnitude(*f) / want - 1.0).abs();
            assert!(
                rel < tol,
                "{w} at {f} Hz: |H| = {} vs table {want} (rel {rel:.2e})",
                w.magnitude(*f)
            );
            checked += 1;
        }
    }
    // Wk, Wd 37 rows each (−2 skipped: Wd 10 Hz); Wc, We, Wj 30 each (−1: Wj 4 Hz); Wf 24.
    assert_eq!(checked, 37 + 36 + 30 + 30 + 24 + 29);
}

#[test]
fn analog_matches_iso2631_db_values_at_nominal_centres() {
    // Transcription B carries 0.01 dB, but only agrees with the other transcriptions and the
    // formula to about ±0.011 dB (e.g. Wc 0.1 Hz: formula −24.099, printed −24.11), hence
    // 0.015 dB. Its Wb column (the only ISO-family Wb table at nominal centres) departs from the
    // ISO 8041-1 definition by up to 0.05 dB across the range — a different source convention,
    // not rounding — so Wb is held to 0.06 dB here and to 1e-3 by the Annex B test above.
    let mut checked = 0;
    for w in Weighting::ALL {
        let tol = if w == Weighting::Wb { 0.06 } else { 0.015 };
        for Row(_, f, _, b, _) in table(w) {
            if skip_b(w, *f) {
                continue;
            }
            let want: f64 = b.parse().unwrap();
            let got = 20.0 * w.magnitude(*f).log10();
            assert!(
                (got - want).abs() < tol,
                "{w} at {f} Hz: {got:.3} dB vs table {want} dB"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 6 * 37 + 24 - 5);
}

#[test]
fn analog_reference_frequency_values() {
    // ISO 8041-1:2017 Table 1: 100 rad/s for all but Wf (2.5 rad/s).
    let cases = [
        (Weighting::Wk, 100.0, 0.7718),
        (Weighting::Wd, 100.0, 0.1261),
        (Weighting::Wc, 100.0, 0.5145),
        (Weighting::We, 100.0, 0.06287),
        (Weighting::Wj, 100.0, 1.019),
        (Weighting::Wb, 100.0, 0.8126),
        (Weighting::Wf, 2.5, 0.3888),
    ];
    for (w, omega, want) in cases {
        let got = w.magnitude(omega / (2.0 * PI));
        assert!(
            (got / want - 1.0).abs() < 1e-3,
            "{w} at {omega} rad/s: {got} vs {want}"
        );
    }
}

#[test]
fn analog_invariants() {
    // Invariants of the formula, computed outside busdyn (docs/metrics.md, "Tables the weightings
    // are checked against"): the upward step's DC gain, the Wk maximum, the bus-relevant
    // shifted-table regression (0.5 Hz must be 0.418, not the 1 Hz value 0.482), H(0) = 0.
    let (f5, f6) = (2.37f64, 3.35f64);
    let step_dc = (f5 / f6).powi(2);
    assert!((step_dc - 0.50050).abs() < 1e-5);
    let (mut f_max, mut h_max) = (0.0, 0.0);
    let mut f = 5.0;
    while f < 7.5 {
        let h = Weighting::Wk.magnitude(f);
        if h > h_max {
            (f_max, h_max) = (f, h);
        }
        f += 1e-3;
    }
    assert!(
        (h_max - 1.0545).abs() < 1e-4 && (f_max - 6.17f64).abs() < 0.01,
        "max {h_max} at {f_max}"
    );
    assert!((Weighting::Wk.magnitude(0.5) - 0.418).abs() < 1e-3);
    assert!((Weighting::Wk.magnitude(1.0) - 0.482).abs() < 1e-3);
    for w in Weighting::ALL {
        assert_eq!(w.response(0.0).norm(), 0.0, "{w} passes DC");
        // A real filter: H(−f) = conj H(f).
        let (p, m) = (w.response(3.3), w.response(-3.3));
        assert!((p - m.conj()).norm() < 1e-15);
    }
}

/// ∫ |W(f)|² df from 0 to `f_top` by Simpson's rule in ln f (the integrand vanishes as f⁴ at 0).
fn power_integral(w: Weighting, f_top: f64) -> f64 {
    let (u0, u1) = ((1e-5f64).ln(), f_top.ln());
    let n = 200_000;
    let h = (u1 - u0) / n as f64;
    let g = |u: f64| {
        let f = u.exp();
        w.magnitude(f).powi(2) * f
    };
    let mut s = g(u0) + g(u1);
    for i in 1..n {
        s += g(u0 + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

#[test]
fn analog_power_integrals() {
    // Computed outside busdyn from the formula (docs/metrics.md, "Tables the weightings are
    // checked against"): ∫₀^∞|Wk|² = 20.924 Hz (to 100 Hz 20.715, to 80 Hz 20.474);
    // ∫₀^∞|Wd|² = 3.4657 Hz (to 100 Hz 3.4604). ∞ is approximated by 1 MHz (tail ~ f⁻³).
    let cases = [
        (Weighting::Wk, 1e6, 20.924),
        (Weighting::Wk, 100.0, 20.715),
        (Weighting::Wk, 80.0, 20.474),
        (Weighting::Wd, 1e6, 3.4657),
        (Weighting::Wd, 100.0, 3.4604),
    ];
    for (w, top, want) in cases {
        let got = power_integral(w, top);
        assert!(
            (got / want - 1.0).abs() < 5e-5,
            "{w} to {top} Hz: {got} vs {want}"
        );
    }
}

#[test]
fn names_parse_and_print() {
    for w in Weighting::ALL {
        assert_eq!(w.to_string().parse::<Weighting>().unwrap(), w);
        assert_eq!(w.name().to_lowercase().parse::<Weighting>().unwrap(), w);
        assert_eq!(w.name().to_uppercase().parse::<Weighting>().unwrap(), w);
    }
    let err = "Wz".parse::<Weighting>().unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, BusdynError::InvalidValue { .. }));
    assert!(
        msg.contains("Wz") && msg.contains("Wk, Wd, Wc, We, Wf, Wj, Wb"),
        "{msg}"
    );
    assert_eq!(Weighting::names(), "Wk, Wd, Wc, We, Wf, Wj, Wb");
}

// ---------------------------------------------------------------------------------------------
// Digital filter

fn db_error(filter: &SosFilter, w: Weighting, f: f64) -> f64 {
    20.0 * (filter.magnitude(f) / w.magnitude(f)).log10()
}

/// Largest |dB error| of the digital filter over the weighting's ISO 2631-1 band (400
/// log-spaced frequencies, capped just below Nyquist).
fn worst_in_band(w: Weighting, fs: f64) -> f64 {
    let filter = w.design(fs).unwrap();
    let (lo, hi) = w.band_hz();
    let hi = hi.min(0.99 * fs / 2.0);
    (0..=400)
        .map(|i| lo * (hi / lo).powf(i as f64 / 400.0))
        .map(|f| db_error(&filter, w, f))
        .fold(0.0f64, |m, e| if e.abs() > m.abs() { e } else { m })
}

#[test]
fn digital_magnitude_follows_analog_at_common_rates() {
    // Project tolerances (Weighting::design docs): 0.03 dB at fs ≥ 1 kHz, 0.05 dB at 500 Hz,
    // 0.15 dB at the 250 Hz minimum. The ISO 8041-1 design goal is what the analog code above
    // reproduces to 1e-3, so these are errors against the standard's curve.
    for (fs, tol) in [
        (1000.0, 0.03),
        (1024.0, 0.03),
        (2000.0, 0.03),
        (5000.0, 0.03),
        (500.0, 0.05),
        (512.0, 0.05),
        (250.0, 0.15),
    ] {
        let mut line = format!("fs {fs:6} Hz worst dB error:");
        for w in Weighting::ALL {
            let e = worst_in_band(w, fs);
            line += &format!(" {w} {e:+.4}");
            assert!(e.abs() <= tol, "{w} at fs {fs}: {e} dB > {tol} dB");
        }
        eprintln!("{line}");
    }
}

/// ISO 8041-1:2017 Table 5 tolerance on |H_d/H_a| at band centre `f`.
fn table5_limits(w: Weighting, f: f64) -> (f64, f64) {
    let (ft1, ft2, ft3, ft4) = match w {
        Weighting::Wf => (10f64.powf(-1.3), 10f64.powf(-0.9), 10f64.powf(-0.4), 1.0),
        _ => (
            10f64.powf(-0.6),
            10f64.powf(-0.2),
            10f64.powf(1.8),
            10f64.powf(2.2),
        ),
    };
    let eps = 1e-9;
    if f >= ft2 * (1.0 - eps) && f <= ft3 * (1.0 + eps) {
        (0.89, 1.12)
    } else if (f >= ft1 * (1.0 - eps) && f < ft2) || (f > ft3 && f <= ft4 * (1.0 + eps)) {
        (0.79, 1.26)
    } else {
        (0.0, 1.26)
    }
}

#[test]
fn digital_meets_iso8041_table5_and_band_tolerance_at_every_rate() {
    // A dense sweep from the minimum rate to 100 kHz (plus the rates people use): the design
    // must succeed, be stable (SosFilter::new checks), meet Table 5 in every one-third-octave
    // band up to the 125 Hz band (Wf: the Annex B range up to 2 Hz) whose centre lies below
    // 0.9 × Nyquist, and stay within 0.15 dB over the ISO band. (Within a few per cent of
    // Nyquist a biquad per analog stage cannot follow a response that is still falling: e.g. the
    // 125 Hz band at fs = 256 Hz reads 1.35 × the design goal. Such a band is far above the ISO
    // 2631-1 range, which at the minimum rate ends at 0.64 × Nyquist.)
    let mut rates: Vec<f64> = (0..=80)
        .map(|i| 250.0 * 400f64.powf(i as f64 / 80.0))
        .collect();
    rates.extend([
        256.0, 300.0, 400.0, 441.0, 480.0, 600.0, 800.0, 1200.0, 2048.0, 4096.0, 8192.0, 44100.0,
        48000.0,
    ]);
    for w in Weighting::ALL {
        let scale = w.min_sample_rate_hz() / 250.0; // Wf: same ratios to its own f2
        let top_band = if w == Weighting::Wf { 3 } else { 21 };
        let mut worst_band = 0.0f64;
        for &fs0 in &rates {
            let fs = fs0 * scale;
            let filter = w.design(fs).unwrap_or_else(|e| panic!("{w} at {fs}: {e}"));
            for n in -17..=top_band {
                let f = 10f64.powf(n as f64 / 10.0);
                if f >= 0.9 * fs / 2.0 {
                    break;
                }
                let r = filter.magnitude(f) / w.magnitude(f);
                let (lo, hi) = table5_limits(w, f);
                assert!(
                    r >= lo && r <= hi,
                    "{w} fs {fs}: band {f} Hz ratio {r} outside Table 5 [{lo}, {hi}]"
                );
            }
            worst_band = worst_band.max(worst_in_band(w, fs).abs());
        }
        eprintln!("{w}: worst in-band error over the sweep {worst_band:.4} dB");
        assert!(worst_band <= 0.15, "{w}: {worst_band} dB");
    }
}

#[test]
fn digital_phase_is_analog_phase_plus_a_small_time_advance() {
    // The minimum-phase design leads the analog cascade by about one sample; after removing that
    // pure time shift (least-squares slope of the phase difference), what remains is tiny.
    for fs in [1000.0, 2000.0] {
        for w in Weighting::ALL {
            let filter = w.design(fs).unwrap();
            let (lo, hi) = w.band_hz();
            let pts: Vec<(f64, f64)> = (0..=200)
                .map(|i| lo * (hi / lo).powf(i as f64 / 200.0))
                .map(|f| (2.0 * PI * f, (filter.response(f) / w.response(f)).arg()))
                .collect();
            let tau = pts.iter().map(|(om, p)| om * p).sum::<f64>()
                / pts.iter().map(|(om, _)| om * om).sum::<f64>();
            let resid = pts
                .iter()
                .map(|(om, p)| (p - om * tau).abs())
                .fold(0.0, f64::max)
                .to_degrees();
            let advance_samples = tau * fs;
            assert!(
                (0.3..2.0).contains(&advance_samples),
                "{w} fs {fs}: advance {advance_samples} samples"
            );
            assert!(resid < 0.2, "{w} fs {fs}: residual phase {resid}°");
        }
    }
}

/// Steady-state r.m.s. gain of `filter` for a unit sine at `f0`: run `settle_s` to let the
/// start-up transient die, then average over an integer number of cycles.
fn sine_gain(filter: &SosFilter, f0: f64, settle_s: f64, cycles: usize) -> f64 {
    let fs = filter.fs_hz();
    let n_settle = (settle_s * fs).round() as usize;
    // Choose fs/f0 integral in the tests so `cycles` periods are exactly n_avg samples.
    let n_avg = (cycles as f64 * fs / f0).round() as usize;
    let x: Vec<f64> = (0..n_settle + n_avg)
        .map(|i| (2.0 * PI * f0 * i as f64 / fs).sin())
        .collect();
    let y = filter.apply(&x);
    let ms_in = x[n_settle..].iter().map(|v| v * v).sum::<f64>() / n_avg as f64;
    let ms_out = y[n_settle..].iter().map(|v| v * v).sum::<f64>() / n_avg as f64;
    (ms_out / ms_in).sqrt()
}

#[test]
fn sine_through_apply_has_the_designed_gain() {
    // `apply` (the time-domain recursion) against `response` (evaluated on the unit circle) —
    // two independent code paths — and against the analog cascade. Settling: the 0.4 Hz
    // high-pass decays with a 0.56 s time constant (Wf's 0.08 Hz one with 2.8 s).
    let cases = [
        (Weighting::Wk, 1000.0, 1.0, 15.0),
        (Weighting::Wk, 1000.0, 6.25, 15.0),
        (Weighting::Wk, 1000.0, 20.0, 15.0),
        (Weighting::Wk, 1000.0, 62.5, 15.0),
        (Weighting::Wk, 500.0, 50.0, 15.0),
        (Weighting::Wk, 2000.0, 80.0, 15.0),
        (Weighting::Wd, 1000.0, 2.0, 15.0),
        (Weighting::Wb, 1000.0, 10.0, 15.0),
        (Weighting::Wj, 1000.0, 40.0, 15.0),
        (Weighting::Wc, 500.0, 8.0, 15.0),
        (Weighting::We, 1000.0, 0.5, 15.0),
        (Weighting::Wf, 100.0, 0.2, 80.0),
    ];
    for (w, fs, f0, settle) in cases {
        let filter = w.design(fs).unwrap();
        let g = sine_gain(&filter, f0, settle, 20);
        let designed = filter.magnitude(f0);
        assert!(
            (g / designed - 1.0).abs() < 2e-4,
            "{w} fs {fs} f0 {f0}: gain {g} vs |H_d| {designed}"
        );
        let db = 20.0 * (g / w.magnitude(f0)).log10();
        assert!(db.abs() < 0.05, "{w} fs {fs} f0 {f0}: {db} dB from analog");
    }
}

#[test]
fn weight_convenience_equals_design_then_apply() {
    let fs = 1000.0;
    let x: Vec<f64> = (0..3000)
        .map(|i| (i as f64 * 0.37).sin() + 0.2 * (i as f64 * 0.011).cos())
        .collect();
    let a = weight(&x, fs, Weighting::Wk).unwrap();
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let b = Weighting::Wk
        .design(fs)
        .unwrap()
        .apply_with_history(&x, mean);
    assert_eq!(a, b);
    // And the filter is causal from rest: an impulse at sample 10 leaves samples 0..10 at zero.
    let mut imp = vec![0.0; 100];
    imp[10] = 1.0;
    let h = Weighting::Wd.design(fs).unwrap().apply(&imp);
    assert!(h[..10].iter().all(|&v| v == 0.0) && h[10] != 0.0);
}

#[test]
fn too_low_or_invalid_sample_rates_are_rejected() {
    for fs in [249.9, 200.0, 100.0, 1.0] {
        let err = Weighting::Wk.design(fs).unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, BusdynError::Signal { .. }), "{err:?}");
        assert!(msg.contains("250") && msg.contains("too low"), "{msg}");
    }
    assert!(Weighting::Wk.design(250.0).is_ok());
    assert!(Weighting::Wf.design(1.5).is_err());
    assert!(Weighting::Wf.design(1.6).is_ok());
    for fs in [0.0, -1000.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(
                Weighting::Wd.design(fs),
                Err(BusdynError::InvalidValue { .. })
            ),
            "fs {fs}"
        );
    }
    assert_eq!(Weighting::Wk.min_sample_rate_hz(), 250.0);
}

#[test]
fn weight_rejects_bad_signals() {
    let e = weight(&[], 1000.0, Weighting::Wk).unwrap_err();
    assert!(e.to_string().contains("at least 1"), "{e}");
    let e = weight(&[0.0, 1.0, 2.0, f64::NAN, 4.0], 1000.0, Weighting::Wk).unwrap_err();
    assert!(e.to_string().contains("sample 3"), "{e}");
    let e = weight(&[0.0, f64::NEG_INFINITY], 1000.0, Weighting::Wk).unwrap_err();
    assert!(e.to_string().contains("sample 1"), "{e}");
}

#[test]
fn sos_filter_rejects_unstable_sections() {
    use busdyn_core::metrics::Biquad;
    let unstable = Biquad {
        b: [1.0, 0.0, 0.0],
        a: [0.0, 1.0],
    }; // poles on the unit circle
    assert!(SosFilter::new(1000.0, vec![unstable]).is_err());
    let nan = Biquad {
        b: [f64::NAN, 0.0, 0.0],
        a: [0.0, 0.0],
    };
    assert!(SosFilter::new(1000.0, vec![nan]).is_err());
    assert!(SosFilter::new(0.0, vec![]).is_err());
    // A pure delay z⁻¹: response e^{−jωT}, and apply shifts by one sample.
    let delay = SosFilter::new(
        100.0,
        vec![Biquad {
            b: [0.0, 1.0, 0.0],
            a: [0.0, 0.0],
        }],
    )
    .unwrap();
    assert_eq!(delay.apply(&[1.0, 2.0, 3.0]), vec![0.0, 1.0, 2.0]);
    let r = delay.response(25.0);
    assert!((r - realfft::num_complex::Complex::new(0.0, -1.0)).norm() < 1e-15);
}
