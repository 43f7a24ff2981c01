//! ISO 2631-1 clause 6 metrics, Annex C labels and the frequency-domain a_w, against analytic
//! oracles (derived from the definitions of ISO 2631-1 clause 6; docs/metrics.md, "Analytic
//! oracles") and against each other.

use std::f64::consts::{PI, SQRT_2};

use busdyn_core::BusdynError;
use busdyn_core::metrics::comfort::{
    self, ComfortMetrics, crest_factor, evdv, mtvv, mtvv_exponential, running_rms_exponential,
    running_rms_linear, vdv, weighted_rms,
};
use busdyn_core::metrics::comfort_label::{ComfortLabel, comfort_label, comfort_labels};
use busdyn_core::metrics::freq_domain::{weight_freq, weighted_rms_freq};
use busdyn_core::metrics::weighting::{Weighting, weight};

use crate::common::Rng;

fn sine(a: f64, f0: f64, fs: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a * (2.0 * PI * f0 * i as f64 / fs).sin())
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn sine_oracle() {
    // Oracle: A·sin(2πf0 t) with integer cycles in T and in τ: aw = A/√2, CF = √2,
    // VDV = A·(3T/8)^¼, MTVV = A/√2. Sampled at 200 points per cycle these hold exactly
    // (Σ sin² and Σ sin⁴ over whole periods are N/2 and 3N/8).
    let (a, f0, fs, t) = (2.0, 5.0, 1000.0, 10.0);
    let x = sine(a, f0, fs, (t * fs) as usize);
    assert!(rel(weighted_rms(&x).unwrap(), a / SQRT_2) < 1e-12);
    assert!(rel(crest_factor(&x).unwrap(), SQRT_2) < 1e-12);
    assert!(rel(vdv(&x, fs).unwrap(), a * (3.0 * t / 8.0).powf(0.25)) < 1e-12);
    assert!(rel(mtvv(&x, fs, 1.0).unwrap(), a / SQRT_2) < 1e-12);
    // VDV/(aw·T^¼) = √2·(3/8)^¼ = 1.107 for a sine, below the 1.75 limit; eVDV uses 1.4 instead.
    let ratio = vdv(&x, fs).unwrap() / (a / SQRT_2 * t.powf(0.25));
    assert!((ratio - 1.1067).abs() < 1e-4);
    assert!(rel(evdv(a / SQRT_2, t), 1.4 * a / SQRT_2 * t.powf(0.25)) < 1e-15);
}

#[test]
fn rectangular_pulse_oracle() {
    // Oracle: one pulse of height P and width w ≪ τ in a record of length T:
    // aw = P√(w/T), CF = √(T/w), VDV = P·w^¼, MTVV = P√(w/τ).
    let (p, fs, t, w, tau): (f64, f64, f64, f64, f64) = (3.0, 1000.0, 10.0, 0.1, 1.0);
    let mut x = vec![0.0; (t * fs) as usize];
    let start = (5.0 * fs) as usize;
    x[start..start + (w * fs) as usize].fill(p);
    assert!(rel(weighted_rms(&x).unwrap(), p * (w / t).sqrt()) < 1e-12);
    assert!(rel(crest_factor(&x).unwrap(), (t / w).sqrt()) < 1e-12);
    assert!(rel(vdv(&x, fs).unwrap(), p * w.powf(0.25)) < 1e-12);
    assert!(rel(mtvv(&x, fs, tau).unwrap(), p * (w / tau).sqrt()) < 1e-12);
}

#[test]
fn gaussian_oracle() {
    // Oracle: stationary Gaussian, std σ: aw ≈ σ, VDV ≈ 3^¼·σ·T^¼ (E[ξ⁴] = 3), CF ≈ √(2 ln N).
    // N = 10⁶ independent samples: relative standard error of aw ≈ 1/√(2N) = 0.07 %, of VDV⁴
    // ≈ √(96/9/N) = 0.33 %, i.e. 0.08 % on VDV.
    let (sigma, fs, n) = (0.7, 1000.0, 1_000_000);
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let x: Vec<f64> = (0..n).map(|_| sigma * rng.gauss()).collect();
    let t = n as f64 / fs;
    assert!(rel(weighted_rms(&x).unwrap(), sigma) < 0.004);
    assert!(rel(vdv(&x, fs).unwrap(), 3f64.powf(0.25) * sigma * t.powf(0.25)) < 0.004);
    let cf = crest_factor(&x).unwrap();
    assert!(
        (4.0..6.0).contains(&cf),
        "crest factor {cf} (√(2 ln N) = 5.26)"
    );
    let m = mtvv(&x, fs, 1.0).unwrap();
    // 1 s windows hold 1000 samples: each running value is σ(1 ± 2 %); the max of ~10⁶ of them
    // stays within a few of those.
    assert!(m > sigma && m < 1.15 * sigma, "MTVV {m}");
}

#[test]
fn running_rms_start_up_and_exponential_ripple() {
    // Linear window, zero-padded start: for a constant c, y_k = c·√((k+1)/n) for k < n, then c.
    let (fs, tau, c) = (100.0, 1.0, 2.0);
    let y = running_rms_linear(&vec![c; 300], fs, tau).unwrap();
    for (k, v) in y.iter().enumerate() {
        let want = if k < 100 {
            c * ((k + 1) as f64 / 100.0).sqrt()
        } else {
            c
        };
        assert!((v - want).abs() < 1e-12, "k {k}: {v} vs {want}");
    }
    // Exponential: a constant input approaches c as c·√(1 − e^{−t/τ}) (α-recursion is exact).
    let ye = running_rms_exponential(&vec![c; 300], fs, tau).unwrap();
    for (k, v) in ye.iter().enumerate() {
        let want = c * (1.0 - (-((k + 1) as f64) / (tau * fs)).exp()).sqrt();
        assert!((v - want).abs() < 1e-12);
    }
    // Steady sine through the exponential running r.m.s. (derived from Eq. 3): a_w² =
    // A²/2·(1 − cos 2ωt) passes a one-pole low-pass 1/(1 + sτ), so the running mean square
    // peaks at A²/2·(1 + 1/√(1 + (2ωτ)²)). At 1 Hz that is 3.9 % above aw — MTVV_exp > aw for a
    // pure tone, unlike the linear MTVV.
    let (a, f0, fs) = (1.5, 1.0, 1000.0);
    let x = sine(a, f0, fs, 30_000);
    let want = a / SQRT_2 * (1.0 + 1.0 / (1.0 + (4.0 * PI * f0 * tau).powi(2)).sqrt()).sqrt();
    let got = mtvv_exponential(&x, fs, tau).unwrap();
    assert!(rel(got, want) < 1e-4, "{got} vs {want}");
    assert!(rel(mtvv(&x, fs, tau).unwrap(), a / SQRT_2) < 1e-9);
}

#[test]
fn white_noise_wk_weighted_rms() {
    // From ∫₀^∞|Wk|² df = 20.924 Hz (docs/metrics.md, "Frequency-domain a_w"): unit-variance
    // white noise sampled at 1 kHz has Wk-weighted r.m.s.
    // √(2/fs·∫₀^{fs/2}|Wk|²df) = 0.2046. With 10⁶ samples the estimate's standard error is about
    // 0.3 % (≈ 2·T·25 Hz independent values), so 1.5 % is a 5σ bound.
    let fs = 1000.0;
    let mut rng = Rng(12345);
    let x: Vec<f64> = (0..1_000_000).map(|_| rng.gauss()).collect();
    let m = ComfortMetrics::compute(&x, fs, Weighting::Wk).unwrap();
    eprintln!(
        "white noise: aw {:.5} (time), {:.5} (frequency), expected 0.2046",
        m.aw, m.aw_freq
    );
    assert!(rel(m.aw, 0.2046) < 0.015, "aw {}", m.aw);
    assert!(rel(m.aw_freq, 0.2046) < 0.015, "aw_freq {}", m.aw_freq);
    // Same realisation, two routes: they differ only by the filter's design error above the
    // band and its start-up transient.
    assert!(
        rel(m.aw, m.aw_freq) < 0.003,
        "time {} vs frequency {}",
        m.aw,
        m.aw_freq
    );
    assert!(rel(m.rms_unweighted, 1.0) < 0.005);
}

/// A band-limited random signal: random-phase, random-amplitude sines on the record's own
/// frequency grid (so the DFT sees no leakage) between `f_lo` and `f_hi`. It does not start at
/// rest, so the filter's start-up transient is part of the difference the test bounds.
fn multisine(fs: f64, t: f64, f_lo: f64, f_hi: f64, seed: u64) -> Vec<f64> {
    let n = (t * fs) as usize;
    let mut rng = Rng(seed);
    let df = 1.0 / t;
    let mut x = vec![0.0; n];
    let mut k = (f_lo / df).ceil() as usize;
    while k as f64 * df <= f_hi {
        let (amp, ph) = (rng.gauss(), 2.0 * PI * rng.uniform());
        let w = 2.0 * PI * k as f64 * df;
        for (i, v) in x.iter_mut().enumerate() {
            *v += amp * (w * i as f64 / fs + ph).sin();
        }
        k += 7; // every seventh bin: enough lines, cheap to build
    }
    x
}

#[test]
fn time_domain_and_frequency_domain_aw_agree_on_band_limited_signals() {
    // A 60 s, 1 kHz record with content in 0.5–40 Hz (a bus response's range). The time-domain
    // route is the causal digital filter, starting in the steady state of the record's mean; the
    // frequency-domain route the exact analog |W|² on the FFT grid. Measured: ≤ 0.06 % at 1 kHz,
    // 0.22 % at 250 Hz; 0.5 % is asserted.
    for (w, seed) in [
        (Weighting::Wk, 1u64),
        (Weighting::Wd, 2),
        (Weighting::Wb, 3),
        (Weighting::Wc, 4),
    ] {
        let fs = 1000.0;
        let x = multisine(fs, 60.0, 0.5, 40.0, seed);
        let td = weighted_rms(&weight(&x, fs, w).unwrap()).unwrap();
        let fd = weighted_rms_freq(&x, fs, w).unwrap();
        eprintln!(
            "{w}: a_w time {td:.6}, frequency {fd:.6}, rel {:.2e}",
            rel(td, fd)
        );
        assert!(rel(td, fd) < 0.005, "{w}: {td} vs {fd}");
    }
    // Same at the minimum rate, 250 Hz, content to 40 Hz (the filter is within 0.12 dB to 80 Hz).
    let x = multisine(250.0, 60.0, 0.5, 40.0, 9);
    let td = weighted_rms(&weight(&x, 250.0, Weighting::Wk).unwrap()).unwrap();
    let fd = weighted_rms_freq(&x, 250.0, Weighting::Wk).unwrap();
    eprintln!("Wk at 250 Hz: rel {:.2e}", rel(td, fd));
    assert!(rel(td, fd) < 0.005);
}

#[test]
fn frequency_domain_weighting_is_exact_on_grid() {
    // One sine on the FFT grid: weight_freq must return |H|·A·sin(ωt + arg H) (magnitude and
    // phase of the analog cascade), and its r.m.s. must equal weighted_rms_freq.
    let (fs, n) = (200.0, 4000);
    let f0 = 6.25; // 125 cycles in 20 s
    let x = sine(1.0, f0, fs, n);
    let h = Weighting::Wk.response(f0);
    let y = weight_freq(&x, fs, Weighting::Wk).unwrap();
    for (i, v) in y.iter().enumerate() {
        let want = h.norm() * (2.0 * PI * f0 * i as f64 / fs + h.arg()).sin();
        assert!((v - want).abs() < 1e-12, "sample {i}: {v} vs {want}");
    }
    assert!(
        rel(
            weighted_rms_freq(&x, fs, Weighting::Wk).unwrap(),
            h.norm() / SQRT_2
        ) < 1e-12
    );
    // Parseval consistency on a random record with a mean, of a fast length (1024) and of one
    // (1001) that weighted_rms_freq pads to 1024: both routes see the mean-removed record
    // zero-padded to 1024 points, and a_w is the weighted energy over the N real samples.
    let mut rng = Rng(77);
    for len in [1001usize, 1024] {
        let r: Vec<f64> = (0..len).map(|_| 3.0 + rng.gauss()).collect();
        let mean = r.iter().sum::<f64>() / len as f64;
        let mut padded: Vec<f64> = r.iter().map(|v| v - mean).collect();
        padded.resize(1024, 0.0);
        let y = weight_freq(&padded, 500.0, Weighting::Wd).unwrap();
        let rms_y = (y.iter().map(|v| v * v).sum::<f64>() / len as f64).sqrt();
        assert!(rel(rms_y, weighted_rms_freq(&r, 500.0, Weighting::Wd).unwrap()) < 1e-12);
        assert!(
            y.iter().sum::<f64>().abs() < 1e-9,
            "weighted record keeps no mean"
        );
    }
}

#[test]
fn comfort_metrics_of_a_steady_sine() {
    // Unweighted 4 Hz sine, amplitude 1 m/s², 30 s at 1 kHz: after the filter's start-up the
    // weighted signal is |Wk(4 Hz)|·sin, so aw ≈ 0.9648/√2 (ISO 8041-1 Annex B at 3.981 Hz
    // is 0.9648; the formula at 4 Hz gives 0.9672), CF ≈ √2, MTVV ≈ aw, VDV ratio ≈ 1.107.
    let fs = 1000.0;
    let x = sine(1.0, 4.0, fs, 30_000);
    let m = ComfortMetrics::compute(&x, fs, Weighting::Wk).unwrap();
    let aw = Weighting::Wk.magnitude(4.0) / SQRT_2;
    assert!(rel(m.aw, aw) < 2e-3, "{} vs {aw}", m.aw);
    assert!(rel(m.aw_freq, aw) < 1e-3, "{} vs {aw}", m.aw_freq);
    // The filter starts in the steady state of the record's mean (0 for these whole periods, so
    // at rest), and the sine starts abruptly, so the weighted signal overshoots in its first
    // second (the 0.4 Hz high-pass rings): the record's crest factor is a little above √2 (1.45
    // here), and exactly √2 once the start is dropped.
    let cf = m.crest_factor.unwrap();
    assert!(cf > SQRT_2 && cf < 1.05 * SQRT_2, "CF {cf}");
    assert!(rel(m.mtvv_ratio.unwrap(), 1.0) < 0.01);
    assert!(rel(m.vdv_ratio.unwrap(), 1.1067) < 0.01);
    assert!(!m.crest_factor_over_9 && !m.mtvv_ratio_over_1_5 && !m.vdv_ratio_over_1_75);
    assert!(m.basic_method_sufficient);
    // 0.684 m/s² lies in "fairly uncomfortable" (0.5–1) only.
    assert_eq!(m.comfort_label, ComfortLabel::FairlyUncomfortable);
    assert_eq!(m.comfort_labels, vec![ComfortLabel::FairlyUncomfortable]);
    assert_eq!(m.n_samples, 30_000);
    assert_eq!(m.duration_s, 30.0);
    assert_eq!(m.tau_s, comfort::DEFAULT_TAU_S);
    // The bundle agrees with the stand-alone functions on the same weighted signal.
    let aw_t = weight(&x, fs, Weighting::Wk).unwrap();
    assert_eq!(m.vdv, vdv(&aw_t, fs).unwrap());
    assert_eq!(m.mtvv, mtvv(&aw_t, fs, 1.0).unwrap());
    assert_eq!(m.mtvv_exp, mtvv_exponential(&aw_t, fs, 1.0).unwrap());
    assert_eq!(m.crest_factor.unwrap(), crest_factor(&aw_t).unwrap());
    assert!(rel(crest_factor(&aw_t[5000..]).unwrap(), SQRT_2) < 1e-3);
    assert!(rel(m.evdv, 1.4 * m.aw * 30f64.powf(0.25)) < 1e-15);
    assert!(rel(m.rms_unweighted, 1.0 / SQRT_2) < 1e-12);
}

#[test]
fn comfort_metrics_flag_shocks() {
    // Low-level 5 Hz vibration (0.05 m/s²) for 20 s with one 40 m/s² half-sine shock at 10 Hz:
    // every 6.2/6.3 indicator trips and the basic method is no longer sufficient.
    let fs = 1000.0;
    let mut x = sine(0.05, 5.0, fs, 20_000);
    for i in 0..50 {
        x[10_000 + i] += 40.0 * (PI * i as f64 / 50.0).sin();
    }
    let m = ComfortMetrics::compute(&x, fs, Weighting::Wk).unwrap();
    eprintln!(
        "shock: CF {:?}, MTVV/aw {:?}, VDV ratio {:?}",
        m.crest_factor, m.mtvv_ratio, m.vdv_ratio
    );
    assert!(m.crest_factor.unwrap() > 9.0 && m.crest_factor_over_9);
    assert!(m.mtvv_ratio.unwrap() > 1.5 && m.mtvv_ratio_over_1_5);
    assert!(m.vdv_ratio.unwrap() > 1.75 && m.vdv_ratio_over_1_75);
    assert!(!m.basic_method_sufficient);
}

#[test]
fn comfort_metrics_of_a_silent_record() {
    // A flat road: zero response. No ratio is defined; nothing is flagged; "not uncomfortable".
    let m = ComfortMetrics::compute(&vec![0.0; 2000], 1000.0, Weighting::Wk).unwrap();
    assert_eq!((m.aw, m.aw_freq, m.vdv, m.mtvv), (0.0, 0.0, 0.0, 0.0));
    assert_eq!(
        (m.crest_factor, m.mtvv_ratio, m.vdv_ratio),
        (None, None, None)
    );
    assert!(m.basic_method_sufficient);
    assert_eq!(m.comfort_label, ComfortLabel::NotUncomfortable);
    let json = serde_json::to_value(&m).unwrap();
    assert_eq!(json["weighting"], "Wk");
    assert_eq!(json["comfort_label"], "not uncomfortable");
    assert!(json["crest_factor"].is_null());
}

#[test]
fn annex_c_labels_follow_the_paper() {
    use ComfortLabel::*;
    // The paper's Table 4: 0.502 m/s² "fairly uncomfortable", 0.476 "a little uncomfortable".
    assert_eq!(comfort_label(0.502).unwrap(), FairlyUncomfortable);
    assert_eq!(
        comfort_labels(0.502).unwrap(),
        vec![ALittleUncomfortable, FairlyUncomfortable]
    );
    assert_eq!(comfort_label(0.476).unwrap(), ALittleUncomfortable);
    assert_eq!(comfort_labels(0.476).unwrap(), vec![ALittleUncomfortable]);
    // Boundaries: "less than 0.315" and "greater than 2" are strict, "x to y" inclusive.
    let cases: &[(f64, ComfortLabel, &[ComfortLabel])] = &[
        (0.0, NotUncomfortable, &[NotUncomfortable]),
        (0.3149, NotUncomfortable, &[NotUncomfortable]),
        (0.315, ALittleUncomfortable, &[ALittleUncomfortable]),
        (0.4999, ALittleUncomfortable, &[ALittleUncomfortable]),
        (
            0.5,
            FairlyUncomfortable,
            &[ALittleUncomfortable, FairlyUncomfortable],
        ),
        (
            0.63,
            FairlyUncomfortable,
            &[ALittleUncomfortable, FairlyUncomfortable],
        ),
        (0.6301, FairlyUncomfortable, &[FairlyUncomfortable]),
        (0.8, Uncomfortable, &[FairlyUncomfortable, Uncomfortable]),
        (1.0, Uncomfortable, &[FairlyUncomfortable, Uncomfortable]),
        (1.0001, Uncomfortable, &[Uncomfortable]),
        (1.25, VeryUncomfortable, &[Uncomfortable, VeryUncomfortable]),
        (1.6, VeryUncomfortable, &[Uncomfortable, VeryUncomfortable]),
        (1.6001, VeryUncomfortable, &[VeryUncomfortable]),
        (2.0, VeryUncomfortable, &[VeryUncomfortable]),
        (
            2.0001,
            ExtremelyUncomfortable,
            &[VeryUncomfortable, ExtremelyUncomfortable],
        ),
        (
            2.5,
            ExtremelyUncomfortable,
            &[VeryUncomfortable, ExtremelyUncomfortable],
        ),
        (2.5001, ExtremelyUncomfortable, &[ExtremelyUncomfortable]),
        (30.0, ExtremelyUncomfortable, &[ExtremelyUncomfortable]),
    ];
    for &(a, primary, all) in cases {
        assert_eq!(comfort_label(a).unwrap(), primary, "{a}");
        assert_eq!(comfort_labels(a).unwrap(), all, "{a}");
    }
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        assert!(comfort_label(bad).is_err() && comfort_labels(bad).is_err());
    }
    assert_eq!(FairlyUncomfortable.to_string(), "fairly uncomfortable");
    assert_eq!(
        serde_json::to_string(&ALittleUncomfortable).unwrap(),
        "\"a little uncomfortable\""
    );
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let fs = 1000.0;
    // Too few samples for one 1 s window: the message says how many are needed.
    let e = ComfortMetrics::compute(&vec![0.1; 999], fs, Weighting::Wk).unwrap_err();
    assert!(e.to_string().contains("at least 1000 samples"), "{e}");
    assert!(ComfortMetrics::compute(&[], fs, Weighting::Wk).is_err());
    let mut x = vec![0.0; 2000];
    x[7] = f64::NAN;
    let e = ComfortMetrics::compute(&x, fs, Weighting::Wk).unwrap_err();
    assert!(e.to_string().contains("sample 7"), "{e}");
    for bad_fs in [0.0, -5.0, f64::NAN] {
        let e = ComfortMetrics::compute(&[0.0; 10], bad_fs, Weighting::Wk).unwrap_err();
        assert!(matches!(e, BusdynError::InvalidValue { .. }), "{e:?}");
    }
    // 200 Hz is below Wk's 250 Hz minimum.
    let e = ComfortMetrics::compute(&vec![0.0; 400], 200.0, Weighting::Wk).unwrap_err();
    assert!(e.to_string().contains("too low"), "{e}");

    assert!(weighted_rms(&[]).is_err());
    assert!(vdv(&[], fs).is_err() && vdv(&[1.0], 0.0).is_err());
    assert!(
        vdv(&[1.0, f64::INFINITY], fs)
            .unwrap_err()
            .to_string()
            .contains("sample 1")
    );
    assert!(crest_factor(&[0.0; 5]).is_err());
    assert!(running_rms_linear(&[1.0], fs, 0.0).is_err());
    assert!(
        running_rms_linear(&[1.0], fs, 1e-6).is_err(),
        "window shorter than a sample"
    );
    assert!(running_rms_exponential(&[1.0], fs, -1.0).is_err());
    let e = mtvv(&[1.0; 10], fs, 1.0).unwrap_err();
    assert!(e.to_string().contains("1000"), "{e}");
    assert!(mtvv_exponential(&[1.0; 10], fs, 1.0).is_err());
    assert!(weighted_rms_freq(&[1.0], fs, Weighting::Wk).is_err());
    assert!(weight_freq(&[1.0, f64::NAN], fs, Weighting::Wk).is_err());
    assert!(weighted_rms_freq(&[1.0, 2.0], -1.0, Weighting::Wk).is_err());
}

#[test]
fn gravity_in_the_record_adds_nothing_and_is_reported() {
    // A still accelerometer that records 1 g: the weighting removes DC (every ISO 2631-1
    // weighting has a high-pass), so a_w is zero, as the frequency-domain route says.
    let fs = 1000.0;
    let still = vec![9.81; 10_000];
    let m = ComfortMetrics::compute(&still, fs, Weighting::Wk).unwrap();
    assert!(m.aw < 1e-9, "a_w of a constant 1 g: {}", m.aw);
    assert!(m.aw_freq < 1e-12);
    assert_eq!(m.comfort_label, ComfortLabel::NotUncomfortable);
    assert!(m.offset_warning().unwrap().contains("9.810"));
    // A 4 Hz vibration riding on 1 g gives the a_w of the vibration alone: the filter starts
    // at the record's mean, so the two records differ only by the constant.
    let vib = sine(0.5, 4.0, fs, 10_000);
    let on_g: Vec<f64> = vib.iter().map(|v| v + 9.81).collect();
    let a = ComfortMetrics::compute(&vib, fs, Weighting::Wk).unwrap();
    let b = ComfortMetrics::compute(&on_g, fs, Weighting::Wk).unwrap();
    assert!(rel(a.aw, b.aw) < 1e-9, "{} vs {}", a.aw, b.aw);
    assert!(a.offset_warning().is_none());
    // The filtered signal itself: a constant record gives the DC gain (zero) throughout,
    // whatever the weighting.
    for w in Weighting::ALL {
        let y = weight(&vec![1.0; 2000], fs, w).unwrap();
        assert!(y.iter().all(|v| v.abs() < 1e-9), "{w}");
    }
}

#[test]
fn the_pipelined_cascade_equals_section_after_section_on_records_of_any_length() {
    // apply_with_history runs the sections as a pipeline (section i on sample k − i); apply
    // runs them one after another over the whole record. Same arithmetic, so the same bits,
    // also for records shorter than the pipeline (its start and end overlap).
    for w in Weighting::ALL {
        let f = w.design(1000.0).unwrap();
        for n in [0, 1, 2, 3, 4, 5, 7, 64] {
            let x: Vec<f64> = (0..n).map(|k| (0.37 * k as f64).sin() + 0.1).collect();
            assert_eq!(
                f.apply_with_history(&x, 0.0),
                f.apply(&x),
                "{w}, {n} samples"
            );
        }
    }
}

#[test]
fn history_at_the_mean_is_mean_removal_from_rest() {
    // Every weighting blocks DC, so starting in the steady state of the mean equals removing
    // the mean and filtering from rest (linearity), and a zero history is rest itself.
    let x: Vec<f64> = sine(1.0, 3.0, 1000.0, 4000)
        .iter()
        .map(|v| v + 2.5)
        .collect();
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let centred: Vec<f64> = x.iter().map(|v| v - mean).collect();
    for w in Weighting::ALL {
        let f = w.design(1000.0).unwrap();
        let a = f.apply_with_history(&x, mean);
        let b = f.apply(&centred);
        let err = a
            .iter()
            .zip(&b)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-9, "{w}: {err}");
        assert_eq!(f.apply_with_history(&x, 0.0), f.apply(&x));
    }
}
