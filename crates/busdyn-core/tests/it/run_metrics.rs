//! Run metrics on simulated responses, against independent evaluations: the time-domain ISO
//! 2631-1 filter against the exact frequency-domain |W|² (Parseval) on the simulated driver
//! acceleration, DLC/CF recomputed by hand from the tyre loads, and the paper's label rule.

use busdyn_core::metrics::psd::{WelchConfig, welch};
use busdyn_core::metrics::weighting::Weighting;
use busdyn_core::run_metrics::RunMetrics;
use busdyn_core::{BusParams, RunConfig, road, simulate};

fn nominal() -> (busdyn_core::Simulation, RunMetrics) {
    let sim = simulate(
        &BusParams::ik301().into(),
        road::default_road(),
        &RunConfig::default(),
    )
    .unwrap();
    let m = RunMetrics::of_response(&sim.model, &sim.run, &sim.response).unwrap();
    (sim, m)
}

#[test]
fn time_and_frequency_domain_aw_agree_on_the_simulated_driver_acceleration() {
    // The filter (pre-warped bilinear and pole-matched biquads) and the exact analog |W|² on the
    // record's FFT grid are independent routes; the run starts from rest, so no start-up
    // transient separates them. Agreement to 0.5 % (observed ~0.06 %).
    let (_, m) = nominal();
    let (t, f) = (
        m.comfort.as_ref().unwrap().aw,
        m.comfort.as_ref().unwrap().aw_freq,
    );
    eprintln!(
        "nominal a_w: time domain {t:.5}, frequency domain {f:.5}, rel diff {:.2e}",
        (t - f).abs() / f
    );
    assert!((t - f).abs() <= 5e-3 * f);
    for (stiff, damp) in [(0.5, 0.5), (1.5, 1.5), (1.5, 0.5)] {
        let mut p = BusParams::ik301();
        p.c_fa *= stiff;
        p.c_ra *= stiff;
        p.b_fa *= damp;
        p.b_ra *= damp;
        let sim = simulate(&p.into(), road::default_road(), &RunConfig::default()).unwrap();
        let m = RunMetrics::of_response(&sim.model, &sim.run, &sim.response).unwrap();
        assert!(
            (m.comfort.as_ref().unwrap().aw - m.comfort.as_ref().unwrap().aw_freq).abs()
                <= 5e-3 * m.comfort.as_ref().unwrap().aw_freq,
            "{stiff} {damp}"
        );
    }
}

#[test]
fn welch_weighted_aw_approaches_the_exact_value() {
    // The paper's route: pwelch PSD, then Σ|W|²G Δf. With MATLAB's default 8 segments the
    // resolution (0.49 Hz) is coarse against the Wk band edge, so only 10 % agreement is expected.
    let (sim, m) = nominal();
    let psd = welch(
        sim.response.driver_acceleration(),
        1000.0,
        &WelchConfig::matlab_default(sim.response.len()),
    )
    .unwrap();
    let aw_welch = psd.weighted_rms(Weighting::Wk);
    eprintln!(
        "a_w via Welch (MATLAB defaults): {aw_welch:.4} vs exact {:.4}",
        m.comfort.as_ref().unwrap().aw_freq
    );
    assert!(
        (aw_welch - m.comfort.as_ref().unwrap().aw_freq).abs()
            <= 0.1 * m.comfort.as_ref().unwrap().aw_freq
    );
}

#[test]
fn road_load_figures_match_a_direct_evaluation_of_the_tyre_loads() {
    let (sim, m) = nominal();
    for (i, a) in [&m.front_axle_load, &m.rear_axle_load]
        .into_iter()
        .enumerate()
    {
        let z = &sim.response.tyre_load_n[i];
        let st = sim.model.static_loads[i];
        let n = z.len() as f64;
        let mean = z.iter().sum::<f64>() / n;
        let std = (z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
        let max = z.iter().cloned().fold(f64::MIN, f64::max);
        assert!((a.dlc - std / st).abs() < 1e-12);
        assert!((a.crest_factor - max / st).abs() < 1e-12);
        assert!((a.eisenmann - (1.0 + 6.0 * a.dlc.powi(2) + 3.0 * a.dlc.powi(4))).abs() < 1e-12);
        // Mean tyre load over a road with zero mean elevation stays at the static load.
        assert!((mean - st).abs() < 0.01 * st);
    }
    assert!(
        m.seat_contact_min_n > 0.0,
        "the paper's Fig. 7: contact is never lost at nominal"
    );
    assert!(
        m.warnings()
            .iter()
            .all(|w| !w.contains("tyre load reaches zero"))
    );
}

#[test]
fn loss_of_contact_is_reported() {
    // A 15 cm, 1 m bump at 80 km/h throws the axles off the road.
    let bump = busdyn_core::road::Bump {
        height_m: 0.15,
        length_m: 1.0,
        center_m: 60.0,
    };
    let road = bump.apply(road::default_road()).unwrap();
    let sim = simulate(&BusParams::ik301().into(), &road, &RunConfig::default()).unwrap();
    let m = RunMetrics::of_response(&sim.model, &sim.run, &sim.response).unwrap();
    assert!(m.front_axle_load.zero_load_fraction > 0.0);
    assert!(
        m.warnings()
            .iter()
            .any(|w| w.contains("front tyre load reaches zero")),
        "{:?}",
        m.warnings()
    );
}
