//! Welch PSD: Parseval, a sine's power, white-noise level, exact agreement with a periodogram
//! computed here by a direct DFT, the MATLAB/SciPy default configurations and input checks.

use std::f64::consts::PI;

use busdyn_core::BusdynError;
use busdyn_core::metrics::psd::{Detrend, WelchConfig, Window, welch};
use busdyn_core::metrics::weighting::Weighting;

use crate::common::Rng;

fn noise(n: usize, sigma: f64, seed: u64) -> Vec<f64> {
    let mut rng = Rng(seed);
    (0..n).map(|_| sigma * rng.gauss()).collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

fn cfg(
    window: Window,
    segment_len: usize,
    overlap: usize,
    nfft: usize,
    detrend: Detrend,
) -> WelchConfig {
    WelchConfig {
        window,
        segment_len,
        overlap,
        nfft,
        detrend,
    }
}

#[test]
fn parseval_is_exact_for_rectangular_segments_that_tile_the_record() {
    // ∫G df = mean square of the record, exactly, with or without zero padding, for even and
    // odd segment and FFT lengths.
    let x: Vec<f64> = noise(4 * 250, 1.3, 5).iter().map(|v| v + 0.4).collect();
    let ms = x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
    for (l, nfft) in [(250, 250), (250, 256), (250, 999), (125, 125), (125, 1000)] {
        let psd = welch(
            &x,
            200.0,
            &cfg(Window::Rectangular, l, 0, nfft, Detrend::None),
        )
        .unwrap();
        assert!(
            rel(psd.total_power(), ms) < 1e-12,
            "L {l} nfft {nfft}: {} vs {ms}",
            psd.total_power()
        );
        assert_eq!(psd.freq_hz.len(), nfft / 2 + 1);
        assert!((psd.df_hz() - 200.0 / nfft as f64).abs() < 1e-12);
    }
    // Mean removal per segment: ∫G df = the mean of the segments' population variances.
    let psd = welch(
        &x,
        200.0,
        &cfg(Window::Rectangular, 250, 0, 250, Detrend::Constant),
    )
    .unwrap();
    let var_mean = x
        .chunks(250)
        .map(|s| {
            let m = s.iter().sum::<f64>() / 250.0;
            s.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / 250.0
        })
        .sum::<f64>()
        / 4.0;
    assert!(rel(psd.total_power(), var_mean) < 1e-12);
    assert!(
        psd.density[0].abs() < 1e-25,
        "no DC left after mean removal"
    );
}

#[test]
fn parseval_holds_statistically_for_tapered_overlapping_windows() {
    // Hann/Hamming with 50 % overlap: ∫G df estimates the variance. σ² = 4, 2·10⁵ samples,
    // segments of 1024: ~390 segments, relative standard error well under 1 %.
    let (sigma, fs) = (2.0, 500.0);
    let x = noise(200_000, sigma, 11);
    for c in [
        WelchConfig::scipy_like(1024),
        cfg(Window::HammingSymmetric, 1024, 512, 2048, Detrend::None),
    ] {
        let psd = welch(&x, fs, &c).unwrap();
        assert!(
            rel(psd.total_power(), sigma * sigma) < 0.02,
            "{c:?}: {}",
            psd.total_power()
        );
        // White noise: flat one-sided density 2σ²/fs (DC and Nyquist bins are one-sided halves).
        let level = 2.0 * sigma * sigma / fs;
        let inner = &psd.density[2..psd.density.len() - 2];
        let mean = inner.iter().sum::<f64>() / inner.len() as f64;
        assert!(
            rel(mean, level) < 0.02,
            "{c:?}: mean level {mean} vs {level}"
        );
        // And flat: averages over a tenth of the band each agree with the level too.
        for chunk in inner.chunks(inner.len() / 10) {
            let m = chunk.iter().sum::<f64>() / chunk.len() as f64;
            assert!(rel(m, level) < 0.05, "band level {m} vs {level}");
        }
    }
}

#[test]
fn sine_peak_sits_at_its_frequency_with_its_power() {
    // On-bin sine, periodic Hann: the windowed spectrum occupies exactly bins k0 − 1..k0 + 1,
    // whose integrated density is A²/2.
    let (fs, nfft, a) = (1000.0, 1000, 3.0);
    let f0 = 62.0; // bin 62
    let x: Vec<f64> = (0..20_000)
        .map(|i| a * (2.0 * PI * f0 * i as f64 / fs).sin())
        .collect();
    let psd = welch(&x, fs, &WelchConfig::scipy_like(nfft)).unwrap();
    let k_peak = (0..psd.density.len())
        .max_by(|&i, &j| psd.density[i].total_cmp(&psd.density[j]))
        .unwrap();
    assert_eq!(psd.freq_hz[k_peak], f0);
    assert!(rel(psd.band_power(f0 - 1.0, f0 + 1.0), a * a / 2.0) < 1e-10);
    assert!(psd.band_power(0.0, f0 - 2.0) < 1e-20 && psd.band_power(f0 + 2.0, 500.0) < 1e-20);
    // Off-bin sine, MATLAB defaults (Hamming, zero padding): the peak is within one bin of f0
    // and the lobe holds A²/2 up to the Hamming sidelobes' leakage.
    let f1 = 37.3;
    let x: Vec<f64> = (0..14_600)
        .map(|i| a * (2.0 * PI * f1 * i as f64 / fs).sin())
        .collect();
    let psd = welch(&x, fs, &WelchConfig::matlab_default(x.len())).unwrap();
    let k_peak = (0..psd.density.len())
        .max_by(|&i, &j| psd.density[i].total_cmp(&psd.density[j]))
        .unwrap();
    assert!((psd.freq_hz[k_peak] - f1).abs() <= psd.df_hz());
    assert!(rel(psd.band_power(f1 - 2.0, f1 + 2.0), a * a / 2.0) < 0.01);
}

/// One-sided Welch PSD written out directly from the definition, with an O(n²) DFT.
fn reference_welch(x: &[f64], fs: f64, c: &WelchConfig) -> Vec<f64> {
    let (l, nfft) = (c.segment_len, c.nfft);
    let hop = l - c.overlap;
    let k_seg = (x.len() - c.overlap) / hop;
    let w: Vec<f64> = (0..l)
        .map(|n| match c.window {
            Window::HannPeriodic => 0.5 - 0.5 * (2.0 * PI * n as f64 / l as f64).cos(),
            Window::HammingSymmetric => 0.54 - 0.46 * (2.0 * PI * n as f64 / (l - 1) as f64).cos(),
            Window::Rectangular => 1.0,
        })
        .collect();
    let s2: f64 = w.iter().map(|v| v * v).sum();
    let mut out = vec![0.0; nfft / 2 + 1];
    for s in 0..k_seg {
        let mut seg = x[s * hop..s * hop + l].to_vec();
        match c.detrend {
            Detrend::None => {}
            Detrend::Constant => {
                let m = seg.iter().sum::<f64>() / l as f64;
                seg.iter_mut().for_each(|v| *v -= m);
            }
            Detrend::Linear => {
                // Normal equations of v ≈ p + q·n.
                let (sn, sn2) = (
                    (0..l).map(|n| n as f64).sum::<f64>(),
                    (0..l).map(|n| (n * n) as f64).sum::<f64>(),
                );
                let (sv, snv) = (
                    seg.iter().sum::<f64>(),
                    seg.iter()
                        .enumerate()
                        .map(|(n, v)| n as f64 * v)
                        .sum::<f64>(),
                );
                let det = l as f64 * sn2 - sn * sn;
                let q = (l as f64 * snv - sn * sv) / det;
                let p = (sv - q * sn) / l as f64;
                seg.iter_mut()
                    .enumerate()
                    .for_each(|(n, v)| *v -= p + q * n as f64);
            }
        }
        for (k, o) in out.iter_mut().enumerate() {
            let (mut re, mut im) = (0.0, 0.0);
            for (n, v) in seg.iter().enumerate() {
                let ph = -2.0 * PI * (k * n) as f64 / nfft as f64;
                re += w[n] * v * ph.cos();
                im += w[n] * v * ph.sin();
            }
            *o += re * re + im * im;
        }
    }
    for (k, o) in out.iter_mut().enumerate() {
        let one_sided = if k == 0 || (nfft % 2 == 0 && k == nfft / 2) {
            1.0
        } else {
            2.0
        };
        *o *= one_sided / (k_seg as f64 * fs * s2);
    }
    out
}

#[test]
fn matches_a_hand_computed_periodogram() {
    let x: Vec<f64> = noise(23, 1.0, 3)
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.1 * i as f64 + 2.0)
        .collect();
    let cases = [
        cfg(Window::HammingSymmetric, 8, 4, 10, Detrend::Linear), // even nfft, padded, overlap
        cfg(Window::HannPeriodic, 8, 0, 9, Detrend::Constant),    // odd nfft
        cfg(Window::Rectangular, 7, 3, 7, Detrend::None),         // odd L, no padding
        cfg(Window::HammingSymmetric, 23, 0, 32, Detrend::None),  // one segment = the record
    ];
    for c in cases {
        let got = welch(&x, 50.0, &c).unwrap();
        let want = reference_welch(&x, 50.0, &c);
        assert_eq!(got.density.len(), want.len());
        for (k, (g, w)) in got.density.iter().zip(&want).enumerate() {
            assert!(
                (g - w).abs() <= 1e-12 * w.abs().max(1e-3),
                "{c:?} bin {k}: {g} vs {w}"
            );
            assert!((got.freq_hz[k] - k as f64 * 50.0 / c.nfft as f64).abs() < 1e-12);
        }
    }
}

#[test]
fn default_configurations() {
    // MathWorks' worked example (answer 434104): N = 14 600 → L = 3244, overlap 1622,
    // nfft 4096, 8 segments.
    let m = WelchConfig::matlab_default(14_600);
    assert_eq!((m.segment_len, m.overlap, m.nfft), (3244, 1622, 4096));
    assert_eq!(
        (m.window, m.detrend),
        (Window::HammingSymmetric, Detrend::None)
    );
    assert_eq!(m.n_segments(14_600), 8);
    assert_eq!(
        WelchConfig::matlab_default(900).nfft,
        256,
        "nfft is at least 256"
    );
    let s = WelchConfig::scipy_like(256);
    assert_eq!((s.segment_len, s.overlap, s.nfft), (256, 128, 256));
    assert_eq!(
        (s.window, s.detrend),
        (Window::HannPeriodic, Detrend::Constant)
    );
    // Window definitions.
    let hann = Window::HannPeriodic.coefficients(4);
    for (a, b) in hann.iter().zip([0.0, 0.5, 1.0, 0.5]) {
        assert!((a - b).abs() < 1e-15);
    }
    let hamming = Window::HammingSymmetric.coefficients(5);
    for (a, b) in hamming.iter().zip([0.08, 0.54, 1.0, 0.54, 0.08]) {
        assert!((a - b).abs() < 1e-15);
    }
    assert_eq!("Hann".parse::<Window>().unwrap(), Window::HannPeriodic);
    assert_eq!("boxcar".parse::<Window>().unwrap(), Window::Rectangular);
    assert_eq!("linear".parse::<Detrend>().unwrap(), Detrend::Linear);
    assert!("kaiser".parse::<Window>().is_err() && "quadratic".parse::<Detrend>().is_err());
}

#[test]
fn psd_route_weighted_rms_of_white_noise() {
    // The PSD route aw² = Σ|W|²·G·Δf on unit white noise at 1 kHz gives ≈ 0.2046 (from
    // ∫₀^∞|Wk|² df = 20.924 Hz; docs/metrics.md, "Frequency-domain a_w") when Δf = 0.06 Hz
    // resolves the 0.4 Hz band edge.
    let x = noise(1_000_000, 1.0, 99);
    let psd = welch(&x, 1000.0, &WelchConfig::scipy_like(16_384)).unwrap();
    let aw = psd.weighted_rms(Weighting::Wk);
    assert!(rel(aw, 0.2046) < 0.015, "{aw}");
}

#[test]
fn bad_configurations_and_inputs_are_errors() {
    let x = vec![1.0; 100];
    let bad = [
        cfg(Window::HannPeriodic, 1, 0, 8, Detrend::None), // segment_len < 2
        cfg(Window::HannPeriodic, 101, 0, 128, Detrend::None), // longer than the record
        cfg(Window::HannPeriodic, 10, 10, 16, Detrend::None), // overlap = segment_len
        cfg(Window::HannPeriodic, 10, 12, 16, Detrend::None), // overlap > segment_len
        cfg(Window::HannPeriodic, 10, 5, 8, Detrend::None), // nfft < segment_len
        WelchConfig::matlab_default(8),                    // L = ⌊8/4.5⌋ = 1
    ];
    for c in bad {
        let e = welch(&x, 100.0, &c).unwrap_err();
        assert!(
            matches!(e, BusdynError::InvalidValue { .. }),
            "{c:?}: {e:?}"
        );
    }
    let ok = WelchConfig::scipy_like(16);
    for fs in [0.0, -1.0, f64::NAN] {
        assert!(welch(&x, fs, &ok).is_err());
    }
    let mut y = x.clone();
    y[42] = f64::NAN;
    assert!(
        welch(&y, 100.0, &ok)
            .unwrap_err()
            .to_string()
            .contains("sample 42")
    );
    assert!(welch(&[], 100.0, &ok).is_err());
    assert!(welch(&[1.0], 100.0, &ok).is_err());
}
