//! Draws the heat-map demos into the temp dir: a 5×5 a_w(stiffness, damping) study like the
//! paper's and a 100×100 saddle, plus a constant field and one with NaN holes.
//! Run: `cargo run -p busdyn-cli --example plot_demo`.

#[path = "../src/plot.rs"]
mod plot;

use std::path::PathBuf;

use plot::{Surface, heatmap};

fn grid(x: &[f64], y: &[f64], f: impl Fn(f64, f64) -> f64) -> Vec<Vec<f64>> {
    x.iter()
        .map(|&a| y.iter().map(|&b| f(a, b)).collect())
        .collect()
}

fn draw(name: &str, s: &Surface) -> busdyn_core::Result<()> {
    let dir = std::env::temp_dir();
    let (svg, png): (PathBuf, PathBuf) = (
        dir.join(format!("{name}.svg")),
        dir.join(format!("{name}.png")),
    );
    heatmap(s, &svg, &png)?;
    println!("wrote {} and {}", svg.display(), png.display());
    Ok(())
}

fn main() -> busdyn_core::Result<()> {
    let pct = [-50.0, -25.0, 0.0, 25.0, 50.0];
    let aw = grid(&pct, &pct, |s, d| {
        0.3 + 0.002 * s + 0.0005 * d + 1e-5 * s * d
    });
    let paper = |z: &'static str, title: &'static str, z_: &[Vec<f64>]| {
        draw(
            z,
            &Surface {
                x: &pct,
                y: &pct,
                z: z_,
                x_label: "stiffness c_fa, c_ra [% of nominal]",
                y_label: "damping b_fa, b_ra [% of nominal]",
                z_label: "a_w [m/s²]",
                title,
            },
        )
    };
    paper("plot_demo_aw_5x5", "Ride comfort a_w (5×5 grid)", &aw)?;

    let fine: Vec<f64> = (0..100).map(|k| -50.0 + 100.0 * k as f64 / 99.0).collect();
    let saddle = grid(&fine, &fine, |s, d| {
        1.0 + (s * s - d * d) / 2500.0 + 0.002 * s
    });
    draw(
        "plot_demo_saddle_100x100",
        &Surface {
            x: &fine,
            y: &fine,
            z: &saddle,
            x_label: "stiffness c_fa, c_ra [% of nominal]",
            y_label: "damping b_fa, b_ra [% of nominal]",
            z_label: "DLC [-]",
            title: "Saddle (100×100 grid)",
        },
    )?;

    let constant = grid(&pct, &pct, |_, _| 0.3);
    paper("plot_demo_constant", "Constant field", &constant)?;

    let mut holes = aw.clone();
    holes[1][3] = f64::NAN;
    holes[4][0] = f64::NAN;
    paper("plot_demo_nan", "Field with failed cases (NaN)", &holes)
}
