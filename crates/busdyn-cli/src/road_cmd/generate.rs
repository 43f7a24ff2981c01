//! `busdyn road generate`: build a road and write it as CSV, ERD or OpenCRG.

use std::path::PathBuf;

use busdyn_core::road::ProfileFormat;
use busdyn_core::{BusdynError, Result, road};
use clap::Args;

use crate::args::RoadArgs;
use crate::out::Out;

/// `busdyn road generate`.
#[derive(Args, Debug)]
pub struct GenerateArgs {
    #[command(flatten)]
    pub road: RoadArgs,
    /// Regenerate the default road from its specification (what data/default_road.csv holds).
    #[arg(long, conflicts_with_all = ["road", "class", "gd_n0"])]
    pub regenerate_default: bool,
    /// Output file: ERD if it ends in .erd, OpenCRG KRBI if .crg, else CSV; default: CSV on
    /// standard output.
    #[arg(long, short, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Run `busdyn road generate`.
pub fn run(a: &GenerateArgs, out: &mut Out) -> Result<()> {
    let (p, label) = if a.regenerate_default {
        if !a.road.options()?.is_default() {
            return Err(BusdynError::invalid(
                "--regenerate-default",
                "given with other road options",
                "alone: it rebuilds the default road from its specification",
            ));
        }
        (
            road::generate_default_road()?,
            road::DEFAULT_ROAD_LABEL.to_string(),
        )
    } else {
        let r = a.road.build()?;
        let label = r.profile.label();
        ((*r.profile).clone(), label)
    };
    let comment = format!("busdyn road generate: {label}");
    match &a.out {
        Some(path) => {
            let format = if ProfileFormat::for_output(path) == ProfileFormat::Crg {
                // The synthetic road's track width also places the CRG's two long sections.
                road::write_crg(path, &p, &comment, a.road.track_width)?;
                ProfileFormat::Crg
            } else {
                road::write_profile(path, &p, &comment)?
            };
            writeln!(
                out,
                "wrote {} points ({} track{}, {:.2} m) as {} to {}",
                p.len(),
                p.n_tracks(),
                if p.n_tracks() == 1 { "" } else { "s" },
                p.length(),
                format.name(),
                path.display()
            )
        }
        None => out.write_all(ProfileFormat::Csv.to_text(&p, &comment)?.as_bytes()),
    }
}
