//! `busdyn spectral`: the stationary response of the bus to an ISO 8608 road spectrum (core
//! `freq::spectral`): a_w, r.m.s. accelerations, DLC, suspension travel, without a time
//! history; `--psd` writes the output PSDs on the integration grid.

use std::path::PathBuf;

use busdyn_core::freq::spectral::{SpectralResult, TIME_DOMAIN_ONLY_NOTE};
use busdyn_core::freq::{GridSettings, SpectralModel, SpectralRoad, SpectralRoadOptions};
use busdyn_core::io::{self, csv_out};
use busdyn_core::road::{MovingAverageBandPass, RoadClass};
use busdyn_core::{BusdynError, Result, defaults};
use clap::Args;

use crate::args::ParamsArgs;
use crate::out::Out;
use crate::parse::{Choice, Float};

/// The road spectrum options shared by `spectral` (and `recommend --method spectral`).
#[derive(Args, Debug, Clone, Default)]
pub struct SpectrumArgs {
    /// ISO 8608 class (its geometric-mean Gd(n0)); default: the default road's spectrum (class
    /// A, band-passed 0.74-44.44 m; its bump is a transient and is left out).
    #[arg(long, value_parser = Choice::<RoadClass>::new(&RoadClass::NAMES), ignore_case = true)]
    pub class: Option<RoadClass>,
    /// Gd(n0) at n0 = 0.1 cycles/m, m^3 (instead of --class).
    #[arg(long, value_name = "M3", conflicts_with = "class", value_parser = Float)]
    pub gd_n0: Option<f64>,
    /// Waviness w [default: 2, the class table's].
    #[arg(long, value_name = "W", value_parser = Float)]
    pub waviness: Option<f64>,
    /// Lowest spatial frequency, cycles/m [default: 0.011, the ISO 8608 band].
    #[arg(long, value_name = "CYCLES_M", value_parser = Float)]
    pub n_min: Option<f64>,
    /// Highest spatial frequency, cycles/m [default: 2.83].
    #[arg(long, value_name = "CYCLES_M", value_parser = Float)]
    pub n_max: Option<f64>,
    /// The paper's moving-average band-pass, SHORT,LONG wavelengths in m (e.g. 0.74,44.44);
    /// `none` for no band-pass. Default: none with --class/--gd-n0, the paper's on the
    /// default road.
    #[arg(long, value_name = "SHORT,LONG|none")]
    pub bandpass: Option<String>,
}

impl SpectrumArgs {
    /// The road spectrum these options describe (validated; defaults from the core).
    pub fn road(&self) -> Result<SpectralRoad> {
        SpectralRoadOptions {
            class: self.class,
            gd_n0_m3: self.gd_n0,
            waviness: self.waviness,
            n_min_cycles_m: self.n_min,
            n_max_cycles_m: self.n_max,
            bandpass: self.bandpass.as_deref().map(parse_bandpass).transpose()?,
        }
        .build()
    }
}

fn parse_bandpass(text: &str) -> Result<Option<MovingAverageBandPass>> {
    let t = text.trim();
    if t.eq_ignore_ascii_case("none") {
        return Ok(None);
    }
    let bad = || {
        BusdynError::invalid(
            "--bandpass",
            t,
            "two wavelengths in m, SHORT,LONG (e.g. 0.74,44.44), or none",
        )
    };
    let v: Vec<f64> = t
        .split(',')
        .map(|s| s.trim().parse::<f64>().map_err(|_| bad()))
        .collect::<Result<_>>()?;
    match v.as_slice() {
        [s, l] => Ok(Some(MovingAverageBandPass {
            short_m: *s,
            long_m: *l,
        })),
        _ => Err(bad()),
    }
}

/// `busdyn spectral`.
#[derive(Args, Debug)]
pub struct SpectralArgs {
    #[command(flatten)]
    pub params: ParamsArgs,
    #[command(flatten)]
    pub spectrum: SpectrumArgs,
    /// Forward speed, km/h.
    #[arg(long, value_name = "KMH", default_value_t = defaults::SPEED_KMH, value_parser = Float)]
    pub speed: f64,
    /// Write the result (a_w, DLC, r.m.s. values and the inputs) as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub json: Option<PathBuf>,
    /// Write the output PSDs on the integration grid as CSV.
    #[arg(long, value_name = "FILE.csv")]
    pub psd: Option<PathBuf>,
}

/// Run `busdyn spectral`.
pub fn run(a: &SpectralArgs, out: &mut Out) -> Result<()> {
    let outputs: Vec<(&str, &std::path::Path)> = [("--json", &a.json), ("--psd", &a.psd)]
        .into_iter()
        .filter_map(|(f, p)| p.as_deref().map(|p| (f, p)))
        .collect();
    io::check_distinct_outputs(&outputs)?;
    let params = a.params.load()?;
    let road = a.spectrum.road()?;
    let model = SpectralModel::new(&params, &road, a.speed, &GridSettings::default())?;
    let r = model.response(&road)?;
    if let Some(path) = &a.json {
        crate::modes_cmd::write_json(path, &r)?;
    }
    if let Some(path) = &a.psd {
        let p = model.psd(&road)?;
        let mut names = vec!["frequency_hz"];
        let mut cols: Vec<&[f64]> = vec![&p.frequency_hz];
        for c in &p.columns {
            names.push(&c.name);
            cols.push(&c.values);
        }
        let comment = format!(
            "busdyn spectral: {} km/h, Gd(n0) {:e} m^3, w {}; one-sided PSDs",
            r.speed_kmh, road.gd_n0_m3, road.waviness
        );
        io::write_file(path, |w| csv_out::write_columns(w, &comment, &names, &cols))?;
    }
    print(out, &r)?;
    for (flag, path) in outputs {
        writeln!(out, "wrote {} ({flag})", path.display())?;
    }
    Ok(())
}

fn print(out: &mut Out, r: &SpectralResult) -> Result<()> {
    writeln!(out, "busdyn spectral: {}", r.road.describe())?;
    writeln!(
        out,
        "at {} km/h: {:.3}-{:.2} Hz, road r.m.s. {:.2} mm; {} grid frequencies, integration error ~{:.1e} ({} route)",
        r.speed_kmh,
        r.band_hz[0],
        r.band_hz[1],
        1e3 * r.road_rms_m,
        r.grid_points,
        r.rel_error_estimate,
        if r.modal { "modal" } else { "direct-solve" }
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "a_w (Wk-weighted r.m.s. driver acceleration)  {:>9.4} m/s^2  {}",
        r.aw_m_s2, r.comfort
    )?;
    let rows: [(&str, f64, usize, &str); 11] = [
        (
            "unweighted r.m.s. driver acceleration",
            r.acc_driver_rms_m_s2,
            4,
            "m/s^2",
        ),
        (
            "r.m.s. front axle acceleration",
            r.acc_front_axle_rms_m_s2,
            4,
            "m/s^2",
        ),
        (
            "r.m.s. rear axle acceleration",
            r.acc_rear_axle_rms_m_s2,
            4,
            "m/s^2",
        ),
        ("DLC front", r.dlc_front, 4, ""),
        ("DLC rear", r.dlc_rear, 4, ""),
        (
            "r.m.s. dynamic tyre load front",
            r.tyre_load_rms_front_n,
            1,
            "N",
        ),
        (
            "r.m.s. dynamic tyre load rear",
            r.tyre_load_rms_rear_n,
            1,
            "N",
        ),
        (
            "Eisenmann road stress factor front",
            r.eisenmann_front,
            4,
            "",
        ),
        ("Eisenmann road stress factor rear", r.eisenmann_rear, 4, ""),
        (
            "r.m.s. suspension travel front",
            1e3 * r.susp_travel_rms_front_m,
            2,
            "mm",
        ),
        (
            "r.m.s. suspension travel rear",
            1e3 * r.susp_travel_rms_rear_m,
            2,
            "mm",
        ),
    ];
    for (name, v, d, unit) in rows {
        let line = format!("{name:<45} {v:>9.d$} {unit}");
        writeln!(out, "{}", line.trim_end())?;
    }
    writeln!(out)?;
    writeln!(out, "not given here: {TIME_DOMAIN_ONLY_NOTE}")?;
    for w in &r.warnings {
        writeln!(out, "warning: {w}")?;
    }
    Ok(())
}
