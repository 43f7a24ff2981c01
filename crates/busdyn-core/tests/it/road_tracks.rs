//! Two correlated ISO 8608 tracks: the coherence of generated left/right tracks, estimated
//! with Welch cross-spectra (written here, independent of the generator), against the
//! isotropic model γ = z·K₁(z); the in-plane average's exact PSD G·(1 + γ)/2; determinism.

use std::f64::consts::PI;

use busdyn_core::road::{
    DEFAULT_BUS_TRACK_WIDTH_M, Iso8608, RoadClass, RoadInfo, isotropic_coherence,
};
use realfft::RealFftPlanner;
use realfft::num_complex::Complex;

/// Welch auto- and cross-spectra (periodic Hann, 50 % overlap, mean removed) of x and y:
/// (frequencies, G_xx, G_yy, Re G_xy), unscaled (the coherence needs no scale).
fn welch_cross(
    x: &[f64],
    y: &[f64],
    seg: usize,
    dx: f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let w: Vec<f64> = (0..seg)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / seg as f64).cos())
        .collect();
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(seg);
    let nb = seg / 2 + 1;
    let (mut gxx, mut gyy, mut gxy) = (vec![0.0; nb], vec![0.0; nb], vec![0.0; nb]);
    let spec = |s: &[f64]| -> Vec<Complex<f64>> {
        let m = s.iter().sum::<f64>() / s.len() as f64;
        let mut buf: Vec<f64> = s.iter().zip(&w).map(|(v, w)| (v - m) * w).collect();
        let mut out = fft.make_output_vec();
        fft.process(&mut buf, &mut out).unwrap();
        out
    };
    let mut start = 0;
    while start + seg <= x.len() {
        let (a, b) = (spec(&x[start..start + seg]), spec(&y[start..start + seg]));
        for k in 0..nb {
            gxx[k] += a[k].norm_sqr();
            gyy[k] += b[k].norm_sqr();
            gxy[k] += (a[k] * b[k].conj()).re;
        }
        start += seg / 2;
    }
    let f = (0..nb).map(|k| k as f64 / (seg as f64 * dx)).collect();
    (f, gxx, gyy, gxy)
}

#[test]
fn generated_tracks_have_the_isotropic_coherence() {
    let dx = 0.05;
    let iso = Iso8608::class(RoadClass::C, 4000.0, dx, 11).two_tracks(DEFAULT_BUS_TRACK_WIDTH_M);
    let p = iso.generate().unwrap();
    let (l, r) = p.tracks_m.clone().unwrap();
    let (f, gll, grr, glr) = welch_cross(&l, &r, 4096, dx);
    // Average the spectra in bands of 8 bins, then compare γ̂ = Re G_LR / sqrt(G_LL G_RR).
    let mut checked = 0;
    for band in (4..f.len() - 8).step_by(8) {
        let fc = f[band + 4];
        if !(0.02..=1.0).contains(&fc) {
            continue;
        }
        let s = |g: &[f64]| g[band..band + 8].iter().sum::<f64>();
        let est = s(&glr) / (s(&gll) * s(&grr)).sqrt();
        let model = isotropic_coherence(fc, 2.0, 2.0);
        assert!(
            (est - model).abs() < 0.08,
            "n {fc:.3}: γ̂ {est:.3} vs {model:.3}"
        );
        checked += 1;
    }
    assert!(checked >= 20, "{checked}");
    // Long waves nearly coherent, short waves nearly independent.
    assert!(isotropic_coherence(0.02, 2.0, 2.0) > 0.9);
    assert!(isotropic_coherence(1.0, 2.0, 2.0) < 1e-4);
}

#[test]
fn in_plane_track_has_the_averaged_psd_exactly() {
    // Each bin: |X_L + X_R|²/4 = |X|²(1 + cos θ)/2 = G(1 + γ)/2, for a full-period record.
    let iso = Iso8608 {
        length_m: 819.1,
        ..Iso8608::class(RoadClass::B, 0.0, 0.1, 3).two_tracks(1.8)
    };
    let p = iso.generate().unwrap();
    let n = p.len();
    assert_eq!(n, 8192);
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let per = |z: &[f64]| {
        let mut buf = z.to_vec();
        let mut out = fft.make_output_vec();
        fft.process(&mut buf, &mut out).unwrap();
        out.iter()
            .map(|c| 2.0 * c.norm_sqr() * 0.1 / n as f64)
            .collect::<Vec<f64>>()
    };
    let (l, r) = p.tracks_m.clone().unwrap();
    let (gl, gr, gm) = (per(&l), per(&r), per(&p.elevation_m));
    let dn = 1.0 / (n as f64 * 0.1);
    let mut checked = 0;
    for k in 1..n / 2 {
        let nk = k as f64 * dn;
        if nk < iso.n_min || nk > iso.n_max {
            continue;
        }
        let g = iso.psd(nk);
        let gamma = isotropic_coherence(nk, 1.8, 2.0);
        assert!(
            (gl[k] - g).abs() < 1e-9 * g && (gr[k] - g).abs() < 1e-9 * g,
            "bin {k}"
        );
        let want = g * (1.0 + gamma) / 2.0;
        assert!(
            (gm[k] - want).abs() < 1e-8 * g,
            "bin {k}: {} vs {want}",
            gm[k]
        );
        checked += 1;
    }
    assert!(checked > 2000);
}

#[test]
fn two_tracks_are_deterministic_and_extend_the_one_track_road() {
    let one = Iso8608::class(RoadClass::A, 300.0, 0.05, 9);
    let p1 = one.generate().unwrap();
    let p2 = one.two_tracks(2.0).generate().unwrap();
    let (l, r) = p2.tracks_m.clone().unwrap();
    assert_eq!(l, p1.elevation_m);
    assert_ne!(r, l);
    assert_eq!(p2, one.two_tracks(2.0).generate().unwrap());
    assert!(p2.source.contains("two tracks 2 m apart"));
    // The summary reports both tracks, MRI ≥ HRI (averaging smooths) and a class per track.
    let info = RoadInfo::of(&p2, None).unwrap();
    assert_eq!(info.tracks, 2);
    let (mri, hri) = (info.mri_m_km.unwrap(), info.hri_m_km.unwrap());
    assert!(mri > hri && hri == info.iri_m_km.unwrap(), "{mri} {hri}");
    assert_eq!(info.iso8608_class_left, Some(RoadClass::A));
    assert_eq!(info.iso8608_class_right, Some(RoadClass::A));
    for bad in [
        Iso8608 { tracks: 3, ..one },
        one.two_tracks(0.0),
        one.two_tracks(f64::NAN),
        one.two_tracks(20.0),
        Iso8608 {
            waviness: 0.2,
            ..one.two_tracks(2.0)
        },
    ] {
        assert!(
            bad.generate().unwrap_err().to_string().contains("invalid"),
            "{bad:?}"
        );
    }
}
