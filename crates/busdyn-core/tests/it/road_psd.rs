//! Profile PSD, ISO 8608 fit and class: generated class-X roads classify as X (A–F, several
//! seeds), the fitted waviness and Gd(n0) come back, the class bands are the standard's limits,
//! and the road summary (`RoadInfo`) on the default road, two-track, coarse and short roads.

use busdyn_core::road::{
    Iso8608, N0, RoadClass, RoadInfo, RoadPsd, RoadSpec, class_limits, default_road,
};

#[test]
fn generated_roads_classify_as_their_class() {
    // ISO 8608 Table: class limits are the geometric means ×/÷ 2; a road generated at the mean
    // must come back in its class with the fitted Gd(n0) near the mean and w near 2.
    for class in [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
    ] {
        for seed in [1, 7, 2021] {
            let p = Iso8608::class(class, 1000.0, 0.05, seed)
                .generate()
                .unwrap();
            let psd = RoadPsd::of(&p.elevation_m, 0.05).unwrap();
            let fit = psd.fit.unwrap();
            assert_eq!(fit.class, class, "seed {seed}: {fit:?}");
            assert_eq!(fit.class_w2, class, "seed {seed}: {fit:?}");
            let ratio = fit.gd_n0_m3 / class.gd_n0();
            assert!(
                (0.8..1.25).contains(&ratio),
                "{class} seed {seed}: ratio {ratio}"
            );
            assert!(
                (fit.waviness - 2.0).abs() < 0.1,
                "{class} seed {seed}: w {}",
                fit.waviness
            );
        }
    }
}

#[test]
fn fit_recovers_other_waviness_and_the_psd_level() {
    // w = 2.5 and Gd(n0) = 1e-4: the fit returns both; Welch on a realisation whose periodogram
    // is the target must match Gd(n) band by band (Parseval: ∫G dn = variance).
    let iso = Iso8608 {
        gd_n0: 1e-4,
        waviness: 2.5,
        ..Iso8608::class(RoadClass::A, 2000.0, 0.05, 3)
    };
    let p = iso.generate().unwrap();
    let psd = RoadPsd::of(&p.elevation_m, 0.05).unwrap();
    let fit = psd.fit.unwrap();
    assert!((fit.waviness - 2.5).abs() < 0.1, "{fit:?}");
    assert!((fit.gd_n0_m3 / 1e-4 - 1.0).abs() < 0.2, "{fit:?}");
    for ((n, g), inside) in psd
        .band_n_cycles_m
        .iter()
        .zip(&psd.band_psd_m3)
        .zip(&psd.band_in_fit)
    {
        if *inside && *n > 0.05 {
            let r = g / iso.psd(*n);
            assert!((0.7..1.4).contains(&r), "band {n}: {r}");
        }
    }
    assert!(psd.fit_psd_m3.len() == psd.band_n_cycles_m.len());
    assert!(fit.band_cycles_m[0] >= 0.011 && fit.band_cycles_m[1] <= 2.83 * 1.0001);
    // The PSD integrates to the variance (Welch scaling, detrended segments).
    let df = psd.n_cycles_m[1] - psd.n_cycles_m[0];
    let power: f64 = psd.psd_m3.iter().sum::<f64>() * df;
    let z = &p.elevation_m;
    let mean = z.iter().sum::<f64>() / z.len() as f64;
    let var = z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / z.len() as f64;
    assert!((power / var - 1.0).abs() < 0.3, "{power} vs {var}");
}

#[test]
fn class_bands_are_the_standard_limits() {
    // ISO 8608: upper limits 32, 128, …, 131072·1e-6 m³; A has no lower, H no upper limit.
    let uppers = [32e-6, 128e-6, 512e-6, 2048e-6, 8192e-6, 32768e-6, 131072e-6];
    for (c, u) in RoadClass::ALL.iter().zip(uppers) {
        assert!((class_limits(*c).1.unwrap() - u).abs() < 1e-18);
    }
    assert_eq!(class_limits(RoadClass::A).0, None);
    assert_eq!(class_limits(RoadClass::H).1, None);
    let p = Iso8608::class(RoadClass::C, 500.0, 0.05, 1)
        .generate()
        .unwrap();
    let psd = RoadPsd::of(&p.elevation_m, 0.05).unwrap();
    let band = psd.class_bands[2];
    let [n1, _] = psd.plot_n_cycles_m;
    let low = band.lower_m3.unwrap()[0];
    assert!((low - 128e-6 * (n1 / N0).powi(-2)).abs() < 1e-12 * low);
}

#[test]
fn road_info_of_the_default_road() {
    let info = RoadInfo::of(default_road(), Some(50.0)).unwrap();
    eprintln!("{}", serde_json::to_string_pretty(&info).unwrap());
    // IRI: class A roughness (2.17 m/km by random-vibration theory) plus the bump, which sits
    // in the 50–100 m segment.
    let iri = info.iri_m_km.unwrap();
    assert!((2.0..2.6).contains(&iri), "{iri}");
    let bump_seg = info.segments[1].iri_m_km;
    assert!(
        info.segments
            .iter()
            .enumerate()
            .all(|(i, s)| i == 1 || s.iri_m_km < 0.6 * bump_seg)
    );
    // The fit keeps to the band-pass's −3 dB band (about 0.6 m⁻¹ at the short end).
    let [_, hi] = info.fit_band_cycles_m.unwrap();
    assert!(hi < 0.7, "{hi}");
    // The 4 cm × 8 m bump dominates the PSD near n0: a raised cosine of height h and length L
    // has |F(n)| = (hL/2)·|sinc(nL)|/|1 − (nL)²|, so over the 250 m record it adds
    // 2|F(n0)|²/250 m ≈ 8.7e-5 m³ at n0, five times class A's 16e-6: the road classes as C by
    // the fitted line (steep, w ≈ 3.9) and B at w = 2, while the same road without the bump is A.
    let (h, l, n) = (0.04f64, 8.0f64, N0);
    let u = n * l;
    let f = h * l / 2.0 * ((std::f64::consts::PI * u).sin() / (std::f64::consts::PI * u))
        / (1.0 - u * u);
    let bump_psd = 2.0 * f * f / 250.0;
    assert!(bump_psd > 4.0 * RoadClass::A.gd_n0(), "{bump_psd}");
    assert_eq!(info.iso8608_class, Some(RoadClass::C));
    assert_eq!(info.iso8608_class_w2, Some(RoadClass::B));
    let smooth = RoadSpec {
        bump: None,
        ..RoadSpec::default_road()
    }
    .build(None, None)
    .unwrap();
    let plain = RoadInfo::of(&smooth, None).unwrap();
    assert_eq!(plain.iso8608_class, Some(RoadClass::A), "{plain:?}");
    assert_eq!(plain.iso8608_class_w2, Some(RoadClass::A));
    assert!((plain.waviness.unwrap() - 2.0).abs() < 0.3, "{plain:?}");
    // The bent spectrum is noted (w = 3.9 against the table's 2), the straight one is not.
    assert!(
        info.notes
            .iter()
            .any(|n| n.contains("w = 3.90 is far from") && n.contains("at w = 2 the class is B")),
        "{:?}",
        info.notes
    );
    assert!(plain.notes.is_empty(), "{:?}", plain.notes);
    // Below the unfiltered class-A 2.17 m/km: the 0.74 m moving average takes part of the
    // Golden Car's band (its gain is 0.84 at the 2.3 m wheel-hop peak).
    let plain_iri = plain.iri_m_km.unwrap();
    assert!((1.2..2.17).contains(&plain_iri), "{plain_iri}");
    assert_eq!(info.tracks, 1);
    assert_eq!(info.points, 5001);
    assert!(info.iri_left_m_km.is_none() && info.mri_m_km.is_none());
    assert_eq!(info.segments.len(), 5);
    let json = serde_json::to_value(&info).unwrap();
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
        assert!(json.get(key).is_some(), "{key}");
    }
    assert!(json["iri_left_m_km"].is_null());
    assert!(json["segments"][0].get("start_m").is_some());
    assert!(json["segments"][0].get("end_m").is_some());
}

#[test]
fn classification_without_a_fit_says_why() {
    // 64 points at 0.1 m: Welch segments of 16 points (1.6 m) start the fit band at four bins,
    // 2.5 cycles/m, and it ends at 2.83 cycles/m: no whole one-third-octave band fits in
    // between, so the fit is refused with the reason, not guessed.
    let p = Iso8608::class(RoadClass::B, 6.3, 0.1, 1)
        .generate()
        .unwrap();
    assert_eq!(p.len(), 64);
    let psd = RoadPsd::of_profile(&p).unwrap();
    assert!(psd.fit.is_none());
    let e = psd.iso8608_fit().unwrap_err().to_string();
    assert!(
        e.contains("ISO 8608 classification") && e.contains("at least 3 needed"),
        "{e}"
    );
    let long = Iso8608::class(RoadClass::B, 1000.0, 0.1, 1)
        .generate()
        .unwrap();
    let fit = RoadPsd::of_profile(&long).unwrap().iso8608_fit().unwrap();
    assert_eq!(fit.class, RoadClass::B);
}
