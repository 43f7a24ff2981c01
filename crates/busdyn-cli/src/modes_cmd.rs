//! `busdyn modes`: the modal analysis of the bus (core `freq::modes`) as a table, with the EU
//! road-friendly criteria of Directive 96/53/EC Annex II on the body bounce mode.

use std::path::{Path, PathBuf};

use busdyn_core::freq::{ModalAnalysis, modes};
use busdyn_core::io;
use busdyn_core::{BusdynError, Result};
use clap::Args;
use serde::Serialize;

use crate::args::ParamsArgs;
use crate::out::Out;

/// `busdyn modes`.
#[derive(Args, Debug)]
pub struct ModesArgs {
    #[command(flatten)]
    pub params: ParamsArgs,
    /// Write the modes (key `modes`), `undamped_hz` and `road_friendly` as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub json: Option<PathBuf>,
}

/// Write `value` as pretty JSON to `path` (temporary file, then rename).
pub(crate) fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    io::write_file(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value).map_err(|e| BusdynError::Io {
            action: "write".into(),
            file: path.display().to_string(),
            message: e.to_string(),
            kind: std::io::ErrorKind::Other,
        })?;
        writeln!(w).map_err(|e| io::io_error("write", path, &e))
    })
}

/// Run `busdyn modes`.
pub fn run(a: &ModesArgs, out: &mut Out) -> Result<()> {
    let params = a.params.load()?;
    let m = modes(&params)?;
    if let Some(path) = &a.json {
        write_json(path, &m)?;
    }
    print(out, &m)?;
    if let Some(path) = &a.json {
        writeln!(out, "\nwrote {}", path.display())?;
    }
    Ok(())
}

/// The modes table and the road-friendly verdict.
pub(crate) fn print(out: &mut Out, m: &ModalAnalysis) -> Result<()> {
    writeln!(
        out,
        "busdyn modes: eigenvalues of the 12-state model, sorted by natural frequency"
    )?;
    writeln!(
        out,
        "{:>3}  {:<15} {:>10} {:>10} {:>8}  {:>10} {:>10}  shape (|phi|/phase deg, dominant = 1)",
        "#", "mode", "natural Hz", "damped Hz", "zeta %", "Re 1/s", "Im 1/s"
    )?;
    for (k, mode) in m.modes.iter().enumerate() {
        let shape: Vec<String> = mode
            .shape
            .iter()
            .filter(|c| c.magnitude >= 0.05)
            .map(|c| format!("{} {:.2}/{:.0}", c.dof, c.magnitude, c.phase_deg))
            .collect();
        writeln!(
            out,
            "{:>3}  {:<15} {:>10.3} {:>10.3} {:>8.1}  {:>10.3} {:>10.3}  {}",
            k + 1,
            mode.dominant_dof,
            mode.natural_hz,
            mode.damped_hz,
            100.0 * mode.damping_ratio,
            mode.eigenvalue_re,
            mode.eigenvalue_im,
            shape.join(", ")
        )?;
    }
    let und: Vec<String> = m.undamped_hz.iter().map(|f| format!("{f:.3}")).collect();
    writeln!(out, "undamped (K phi = w^2 M phi), Hz: {}", und.join(", "))?;
    let rf = &m.road_friendly;
    let yes = |ok: bool| if ok { "met" } else { "NOT met" };
    writeln!(out)?;
    writeln!(
        out,
        "EU road-friendly suspension (Directive 96/53/EC Annex II), body bounce mode:"
    )?;
    writeln!(
        out,
        "  frequency {:.3} Hz (damped; natural {:.3} Hz) <= {} Hz: {}",
        rf.body_bounce_hz,
        rf.body_bounce_natural_hz,
        rf.max_frequency_hz,
        yes(rf.frequency_ok)
    )?;
    writeln!(
        out,
        "  damping ratio {:.1} % >= {:.0} %: {}",
        100.0 * rf.body_bounce_damping_ratio,
        100.0 * rf.min_damping_ratio,
        yes(rf.damping_ok)
    )?;
    writeln!(
        out,
        "  road-friendly: {}",
        if rf.road_friendly { "yes" } else { "no" }
    )?;
    Ok(())
}
