//! Prints the frequency-domain figures quoted in docs/frequency-domain.md: the IK-301's modes
//! and road-friendly verdict, the spectral response on the default road's spectrum, the road
//! fitted to the paper's nominal figures, and the recommendation over the paper's 5 × 5 study
//! on the default road (time domain, so that CF is known).
//!
//! `cargo run -p busdyn-core --example frequency_domain`

use busdyn_core::freq::fit::{RoadFitConfig, fit_road, parse_targets};
use busdyn_core::freq::{SpectralRoad, evaluate, modes};
use busdyn_core::recommend::{DesignPoint, RecommendConfig, recommend};
use busdyn_core::sweep::{RoadSource, Sweep, SweepSpec, paper_axes};
use busdyn_core::{BusParams, RunConfig};

fn main() -> busdyn_core::Result<()> {
    let p = BusParams::ik301();
    let m = modes(&p)?;
    println!("modes of the IK-301 (eigenvalues of the 12-state A)");
    println!(
        "{:>9} {:>9} {:>8} {:>8} {:>6}  dominant",
        "Re 1/s", "Im 1/s", "fn Hz", "fd Hz", "zeta"
    );
    for md in &m.modes {
        println!(
            "{:>9.3} {:>9.3} {:>8.3} {:>8.3} {:>6.3}  {}",
            md.eigenvalue_re,
            md.eigenvalue_im,
            md.natural_hz,
            md.damped_hz,
            md.damping_ratio,
            md.dominant_dof
        );
    }
    let u: Vec<String> = m.undamped_hz.iter().map(|f| format!("{f:.3}")).collect();
    println!("undamped (K phi = w^2 M phi): {} Hz", u.join(", "));
    let rf = &m.road_friendly;
    println!(
        "road-friendly (96/53/EC Annex II): body bounce {:.2} Hz (natural {:.2} Hz), damping {:.0} % -> {}\n",
        rf.body_bounce_hz,
        rf.body_bounce_natural_hz,
        100.0 * rf.body_bounce_damping_ratio,
        if rf.road_friendly {
            "road-friendly"
        } else {
            "not road-friendly"
        }
    );

    let road = SpectralRoad::default_road();
    let s = evaluate(&p, &road, 80.0)?;
    println!(
        "spectral response, default road spectrum (class A, w 2, 0.011-2.83 c/m, band-pass 0.74-44.44 m, no bump), 80 km/h"
    );
    println!(
        "{}\n",
        serde_json::to_string_pretty(&s).expect("serialisable")
    );

    for (text, cfg) in [
        (
            "aw=0.418,dlc_front=0.074,dlc_rear=0.070",
            RoadFitConfig::default(),
        ),
        (
            "aw=0.418,dlc_front=0.074,dlc_rear=0.070,acc_driver_rms=0.93",
            RoadFitConfig::default(),
        ),
        (
            "aw=0.418,dlc_front=0.074,dlc_rear=0.070",
            RoadFitConfig {
                waviness_bounds: (0.0, 5.0),
                ..RoadFitConfig::default()
            },
        ),
        ("dlc_front=0.074,dlc_rear=0.070", RoadFitConfig::default()),
        ("aw=0.418", RoadFitConfig::default()),
    ] {
        let f = fit_road(&p, &parse_targets(text)?, &cfg)?;
        println!(
            "road fit {text} (w in {:?}): Gd(n0) {:.3e} m^3 (ISO 8608 class {}), w {:.3}{}{}, rms log residual {:.3}",
            cfg.waviness_bounds,
            f.gd_n0_m3,
            f.iso8608_class,
            f.waviness,
            if f.waviness_fixed { " (fixed)" } else { "" },
            if f.at_bound { ", at a bound" } else { "" },
            f.rms_log_residual
        );
        for r in &f.residuals {
            println!(
                "    {:<22} target {:<6} fitted {:.4} ({:+.1} %)",
                r.name,
                r.target,
                r.fitted,
                100.0 * r.rel_residual
            );
        }
    }

    let spec = SweepSpec {
        vehicle: p.into(),
        road: RoadSource::default_road(),
        run: RunConfig::default(),
        axes: paper_axes(5)?,
    };
    let sweep = Sweep::new(&spec).threads(2).run()?;
    let points: Vec<DesignPoint> = sweep.design_points()?;
    let r = recommend(&points, &RecommendConfig::default())?;
    println!(
        "\nrecommendation, paper's 5 x 5 study, default road, time domain:\n{}",
        r.summary
    );
    let spectral_points: Vec<DesignPoint> = points
        .iter()
        .map(|d| {
            let s = evaluate(&d.params, &road, 80.0).expect("valid design");
            DesignPoint {
                aw_m_s2: s.aw_m_s2,
                dlc_front: s.dlc_front,
                dlc_rear: s.dlc_rear,
                cf_front: None,
                cf_rear: None,
                comfort: None,
                ..d.clone()
            }
        })
        .collect();
    let r = recommend(&spectral_points, &RecommendConfig::default())?;
    println!(
        "\nrecommendation, paper's 5 x 5 study, default road spectrum, spectral:\n{}",
        r.summary
    );
    Ok(())
}
