//! `busdyn sweep --plot DIR`: the heat maps of a 2-axis sweep (a_w, DLC and CF per axle, the
//! paper's Figs. 9, 12, 13) and, on the paper's grid, the one-at-a-time overlays through
//! nominal (Figs. 6, 7, 8, 10, 11); drawn by busdyn-report, written through the core's safe
//! write path.

use std::path::Path;

use busdyn_core::Result;
use busdyn_core::sweep::{SweepResult, SweepSpec};
use busdyn_report::write_figure;

use crate::out::Out;

/// Write the figures of a sweep into `dir` (SVG and PNG each) and list them: its heat `maps`
/// and the overlays of the paper's lines through nominal, re-simulated from `result`'s cases.
pub fn write(
    spec: &SweepSpec,
    result: &SweepResult,
    maps: busdyn_report::HeatMaps,
    road_label: &str,
    dir: &Path,
    out: &mut Out,
) -> Result<()> {
    if let Some(why) = maps.skipped {
        writeln!(out, "--plot: {why}; none written")?;
    }
    let overlays =
        busdyn_report::sweep_overlays(spec, result, road_label, Some(crate::interrupt_flag()))?;
    for f in maps.figures.iter().chain(&overlays) {
        let (svg, png) = write_figure(&f.figure, dir, &f.stem)?;
        writeln!(out, "wrote {} and {}", svg.display(), png.display())?;
    }
    Ok(())
}
