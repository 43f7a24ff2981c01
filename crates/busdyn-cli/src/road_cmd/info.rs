//! `busdyn road info`: what kind of road a profile is (core `RoadInfo`).

use std::path::PathBuf;

use busdyn_core::Result;
use busdyn_core::io::{self, write_err};
use busdyn_core::road::RoadInfo;
use clap::Args;

use super::opt;
use crate::args::RoadArgs;
use crate::out::Out;
use crate::parse::Float;

/// `busdyn road info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    /// Profile file, CSV, ERD or OpenCRG (told apart by content); default: the road the options below
    /// describe (the default road without any).
    #[arg(value_name = "FILE", conflicts_with_all = ["road", "class", "gd_n0"])]
    pub file: Option<PathBuf>,
    #[command(flatten)]
    pub road: RoadArgs,
    /// IRI per segment of this length, m (the Golden Car runs on across segment boundaries).
    #[arg(long, value_name = "M", value_parser = Float)]
    pub segment: Option<f64>,
    /// Write the summary as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub json: Option<PathBuf>,
}

/// Run `busdyn road info`.
pub fn run(a: &InfoArgs, out: &mut Out) -> Result<()> {
    let road = super::road_of(&a.file, &a.road)?;
    let info = RoadInfo::of(&road.profile, a.segment)?;
    if let Some(path) = &a.json {
        io::write_file(path, |w| {
            serde_json::to_writer_pretty(&mut *w, &info).map_err(|e| write_err(path)(e.into()))?;
            writeln!(w).map_err(write_err(path))
        })?;
    }
    print(out, &info)?;
    if let Some(path) = &a.json {
        writeln!(out, "wrote {}", path.display())?;
    }
    Ok(())
}

fn print(out: &mut Out, i: &RoadInfo) -> Result<()> {
    writeln!(out, "busdyn road info: {}", i.description)?;
    writeln!(
        out,
        "length {:.2} m, spacing {} m, {} points, {} track{}",
        i.length_m,
        i.spacing_m,
        i.points,
        i.tracks,
        if i.tracks == 1 {
            ""
        } else {
            "s (the model drives on their average)"
        }
    )?;
    let e = &i.elevation_m;
    writeln!(
        out,
        "elevation, mm: max {:.2}, min {:.2}, mean {:.2}, std {:.2}, r.m.s. {:.2}",
        1e3 * e.max,
        1e3 * e.min,
        1e3 * e.mean,
        1e3 * e.std,
        1e3 * e.rms
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "IRI (ASTM E1926, Golden Car at 80 km/h), m/km: {}",
        opt(i.iri_m_km, 2)
    )?;
    if i.tracks == 2 {
        writeln!(
            out,
            "  left {}, right {}, MRI {}, HRI {} (HRI: IRI of the averaged tracks)",
            opt(i.iri_left_m_km, 2),
            opt(i.iri_right_m_km, 2),
            opt(i.mri_m_km, 2),
            opt(i.hri_m_km, 2)
        )?;
    }
    if !i.segments.is_empty() {
        let two = i.tracks == 2;
        write!(out, "  {:>9} {:>9} {:>9}", "from m", "to m", "IRI m/km")?;
        if two {
            write!(out, " {:>9} {:>9} {:>9}", "left", "right", "MRI")?;
        }
        writeln!(out)?;
        for s in &i.segments {
            write!(
                out,
                "  {:>9.1} {:>9.1} {:>9.2}",
                s.start_m, s.end_m, s.iri_m_km
            )?;
            if two {
                write!(
                    out,
                    " {:>9} {:>9} {:>9}",
                    opt(s.iri_left_m_km, 2),
                    opt(s.iri_right_m_km, 2),
                    opt(s.mri_m_km, 2)
                )?;
            }
            writeln!(out)?;
        }
    }
    writeln!(out)?;
    match (i.gd_n0_m3, i.waviness, i.iso8608_class, i.fit_band_cycles_m) {
        (Some(gd), Some(w), Some(c), Some([lo, hi])) => {
            writeln!(
                out,
                "ISO 8608 (Welch PSD, fitted over {lo:.3}-{hi:.3} cycles/m in one-third-octave bands):"
            )?;
            writeln!(
                out,
                "  Gd(n0) = {gd:.3e} m^3, waviness w = {w:.2} -> class {c}"
            )?;
            if let (Some(g2), Some(c2)) = (i.gd_n0_w2_m3, i.iso8608_class_w2) {
                writeln!(
                    out,
                    "  at the class table's w = 2: Gd(n0) = {g2:.3e} m^3 -> class {c2}"
                )?;
            }
            if let (Some(l), Some(r)) = (i.iso8608_class_left, i.iso8608_class_right) {
                writeln!(out, "  left track class {l}, right track class {r}")?;
            }
        }
        _ => writeln!(out, "ISO 8608: no fit (see the notes)")?,
    }
    for n in &i.notes {
        writeln!(out, "note: {n}")?;
    }
    Ok(())
}
