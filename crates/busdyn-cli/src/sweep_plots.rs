//! Heat maps of a stiffness × damping sweep: a_w, DLC and CF per axle, like the paper's
//! Figs. 9, 12 and 13.

use std::path::Path;

use busdyn_core::Result;
use busdyn_core::assessment::RunMetrics;
use busdyn_core::sweep::SweepResult;

use crate::plot::{Surface, heatmap};
use crate::sweep_cmd::paper_grid;

/// Write the heat maps of a 2-axis sweep into `dir` (SVG and PNG each) and list them.
pub fn write(result: &SweepResult, dir: &Path) -> Result<()> {
    let (x, y, x_label, y_label) = match paper_grid(result) {
        Some(g) => (
            g.stiffness.to_vec(),
            g.damping.to_vec(),
            "stiffness c_fa, c_ra [% of nominal]".to_string(),
            "damping b_fa, b_ra [% of nominal]".to_string(),
        ),
        None => match result.axes.as_slice() {
            [a, b]
                if a.target != busdyn_core::sweep::Target::Class
                    && b.target != busdyn_core::sweep::Target::Class =>
            {
                (
                    a.values.clone(),
                    b.values.clone(),
                    a.column_name(),
                    b.column_name(),
                )
            }
            _ => {
                println!("--plot: heat maps need a grid of exactly two numeric axes; none written");
                return Ok(());
            }
        },
    };
    type F = fn(&RunMetrics) -> f64;
    let maps: [(&str, &str, &str, F); 5] = [
        (
            "aw",
            "Driver weighted r.m.s. acceleration (ISO 2631-1 Wk)",
            "a_w [m/s²]",
            |m| m.comfort.aw,
        ),
        (
            "dlc_front",
            "Dynamic load coefficient, front axle",
            "DLC front [-]",
            |m| m.front_axle_load.dlc,
        ),
        (
            "dlc_rear",
            "Dynamic load coefficient, rear axle",
            "DLC rear [-]",
            |m| m.rear_axle_load.dlc,
        ),
        (
            "cf_front",
            "Crest factor of the tyre load, front axle",
            "CF front [-]",
            |m| m.front_axle_load.crest_factor,
        ),
        (
            "cf_rear",
            "Crest factor of the tyre load, rear axle",
            "CF rear [-]",
            |m| m.rear_axle_load.crest_factor,
        ),
    ];
    for (stem, title, z_label, f) in maps {
        let z: Vec<Vec<f64>> = (0..x.len())
            .map(|i| {
                (0..y.len())
                    .map(|j| f(&result.at(&[i, j]).expect("in grid").metrics))
                    .collect()
            })
            .collect();
        let svg = dir.join(format!("{stem}.svg"));
        let png = dir.join(format!("{stem}.png"));
        heatmap(
            &Surface {
                x: &x,
                y: &y,
                z: &z,
                x_label: &x_label,
                y_label: &y_label,
                z_label,
                title,
            },
            &svg,
            &png,
        )?;
        println!("wrote {} and {}", svg.display(), png.display());
    }
    Ok(())
}
