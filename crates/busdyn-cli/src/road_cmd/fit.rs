//! `busdyn road fit`: the ISO 8608 road (Gd(n0), w) whose spectral response best matches target
//! figures (core `freq::fit_road`: least squares in log space, bounded), with the residual per
//! target and the class — how closely one stationary ISO 8608 road can stand in for a measured
//! one.

use std::path::PathBuf;

use busdyn_core::freq::{RoadFitConfig, RoadFitResult, fit_road, parse_targets};
use busdyn_core::{Result, defaults};
use clap::Args;

use crate::args::ParamsArgs;
use crate::out::Out;
use crate::parse::Float;
use crate::spectral_cmd::SpectrumArgs;

/// `busdyn road fit`.
#[derive(Args, Debug)]
pub struct FitArgs {
    #[command(flatten)]
    pub params: ParamsArgs,
    /// Targets NAME=VALUE,... from the spectral outputs: aw, acc_driver_rms, acc_front_axle_rms,
    /// acc_rear_axle_rms, dlc_front, dlc_rear, tyre_load_rms_front, tyre_load_rms_rear,
    /// susp_travel_rms_front, susp_travel_rms_rear (SI units), e.g.
    /// aw=0.418,dlc_front=0.074,dlc_rear=0.070 (the paper's nominal figures).
    #[arg(long, value_name = "NAME=VALUE,...")]
    pub target: String,
    /// Forward speed, km/h.
    #[arg(long, value_name = "KMH", default_value_t = defaults::SPEED_KMH, value_parser = Float)]
    pub speed: f64,
    /// Fit Gd(n0) only, at this waviness (default: fit w too when there are two or more
    /// targets).
    #[arg(long, value_name = "W", value_parser = Float)]
    pub fix_waviness: Option<f64>,
    /// Band and band-pass of the road (its level and w are what is fitted).
    #[command(flatten)]
    pub band: BandArgs,
    /// Write the fit (road, residuals, every spectral figure on it) as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub json: Option<PathBuf>,
}

/// The road band options of a fit (the level is fitted).
#[derive(Args, Debug, Clone, Default)]
pub struct BandArgs {
    /// Lowest spatial frequency, cycles/m [default: 0.011].
    #[arg(long, value_name = "CYCLES_M", value_parser = Float)]
    pub n_min: Option<f64>,
    /// Highest spatial frequency, cycles/m [default: 2.83].
    #[arg(long, value_name = "CYCLES_M", value_parser = Float)]
    pub n_max: Option<f64>,
    /// Moving-average band-pass SHORT,LONG in m, or none [default: the paper's 0.74,44.44, as on
    /// the default road].
    #[arg(long, value_name = "SHORT,LONG|none")]
    pub bandpass: Option<String>,
}

/// Run `busdyn road fit`.
pub fn run(a: &FitArgs, out: &mut Out) -> Result<()> {
    let params = a.params.load()?;
    let targets = parse_targets(&a.target)?;
    let road = SpectrumArgs {
        n_min: a.band.n_min,
        n_max: a.band.n_max,
        bandpass: a.band.bandpass.clone(),
        ..SpectrumArgs::default()
    }
    .road()?;
    let config = RoadFitConfig {
        speed_kmh: a.speed,
        road,
        fixed_waviness: a.fix_waviness,
        ..RoadFitConfig::default()
    };
    let r = fit_road(&params, &targets, &config)?;
    if let Some(path) = &a.json {
        crate::modes_cmd::write_json(path, &r)?;
    }
    print(out, &r)?;
    if let Some(path) = &a.json {
        writeln!(out, "\nwrote {}", path.display())?;
    }
    Ok(())
}

fn print(out: &mut Out, r: &RoadFitResult) -> Result<()> {
    let c = &r.config;
    let bp = c.road.bandpass.map_or("no band-pass".to_string(), |b| {
        format!("band-pass {}-{} m", b.short_m, b.long_m)
    });
    writeln!(
        out,
        "busdyn road fit: ISO 8608 road matching {} target(s) at {} km/h ({}-{} cycles/m, {bp})",
        r.residuals.len(),
        c.speed_kmh,
        c.road.n_min_cycles_m,
        c.road.n_max_cycles_m
    )?;
    writeln!(
        out,
        "Gd(n0) = {:.3e} m^3 (ISO 8608 class {}), w = {:.3}{}",
        r.gd_n0_m3,
        r.iso8608_class,
        r.waviness,
        if r.waviness_fixed { " (fixed)" } else { "" }
    )?;
    if r.at_bound {
        writeln!(
            out,
            "note: the fit ended on a bound (Gd(n0) {:e}..{:e} m^3, w {}..{}): no road inside them explains the targets",
            c.gd_n0_bounds_m3.0, c.gd_n0_bounds_m3.1, c.waviness_bounds.0, c.waviness_bounds.1
        )?;
    }
    writeln!(out)?;
    writeln!(
        out,
        "{:<26} {:>11} {:>11} {:>9}",
        "target", "wanted", "fitted", "residual"
    )?;
    for t in &r.residuals {
        writeln!(
            out,
            "{:<26} {:>11.4} {:>11.4} {:>+8.1}%",
            t.name,
            t.target,
            t.fitted,
            100.0 * t.rel_residual
        )?;
    }
    writeln!(
        out,
        "r.m.s. log residual {:.4} ({:.1} %)",
        r.rms_log_residual,
        100.0 * (r.rms_log_residual.exp() - 1.0)
    )?;
    let s = &r.response;
    writeln!(
        out,
        "on this road: a_w {:.3} m/s^2 ({}), DLC {:.4}/{:.4}, road r.m.s. {:.2} mm",
        s.aw_m_s2,
        s.comfort,
        s.dlc_front,
        s.dlc_rear,
        1e3 * s.road_rms_m
    )?;
    for w in &r.warnings {
        writeln!(out, "warning: {w}")?;
    }
    Ok(())
}
