//! Draws one of each figure kind into a folder, as SVG and PNG: heat maps (a 5 × 5 a_w study
//! with a failed case, the same with a second panel, a 200 × 200 saddle), a tyre-load time
//! history, a road PSD over ISO 8608 class bands, an FRF with a phase panel, a Pareto scatter
//! and an IRI bar chart. The data are made up for the pictures; no number is the engine's.
//!
//! Run: `cargo run -p busdyn-plot --example plot_demo -- DIR`.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use busdyn_plot::{
    Axis, Band, BarChart, Field, Figure, HeatMap, HeatPanel, LineChart, RefLine, Scatter, Series,
};

fn save(dir: &Path, name: &str, fig: &Figure) -> Result<(), Box<dyn std::error::Error>> {
    let svg = dir.join(format!("{name}.svg"));
    let png = dir.join(format!("{name}.png"));
    std::fs::write(&svg, fig.to_svg())?;
    std::fs::write(&png, fig.to_png()?)?;
    println!("wrote {} and {}", svg.display(), png.display());
    Ok(())
}

fn grid(x: &[f64], y: &[f64], f: impl Fn(f64, f64) -> f64) -> Vec<f64> {
    let f = &f;
    x.iter()
        .flat_map(|&a| y.iter().map(move |&b| f(a, b)))
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let Some(dir) = std::env::args().nth(1).map(PathBuf::from) else {
        eprintln!("usage: plot_demo DIR");
        std::process::exit(2);
    };
    std::fs::create_dir_all(&dir)?;

    // Heat maps.
    let pct = [-50.0, -25.0, 0.0, 25.0, 50.0];
    let mut aw = grid(&pct, &pct, |s, d| {
        0.3 + 0.0012 * s + 0.0006 * d + 4e-6 * s * d - 1e-5 * d * d
    });
    aw[8] = f64::NAN; // a failed case: stiffness -25 %, damping +25 % (row-major, 5 per row)
    let field = Field {
        x: &pct,
        y: &pct,
        z: &aw,
    };
    let (sx, sy) = (
        "stiffness c_fa, c_ra [% of nominal]",
        "damping b_fa, b_ra [% of nominal]",
    );
    let fig = HeatMap::new(
        "Driver weighted r.m.s. acceleration (ISO 2631-1 Wk)",
        sx,
        sy,
    )
    .panel(HeatPanel::new(field, "a_w [m/s²]"))
    .draw()?;
    save(&dir, "heatmap_aw_5x5", &fig)?;
    let ci = grid(&pct, &pct, |s, d| {
        4.0 + 0.02 * s - 0.03 * d + 0.0004 * s * s
    });
    let fig = HeatMap::new("a_w over 8 road realisations", sx, sy)
        .panel(HeatPanel::new(field, "mean a_w [m/s²]").subtitle("mean"))
        .panel(
            HeatPanel::new(
                Field {
                    x: &pct,
                    y: &pct,
                    z: &ci,
                },
                "95 % CI width / mean [%]",
            )
            .subtitle("relative width of the 95 % confidence interval"),
        )
        .draw()?;
    save(&dir, "heatmap_two_panels", &fig)?;
    let fine: Vec<f64> = (0..200).map(|k| -50.0 + 100.0 * k as f64 / 199.0).collect();
    let saddle = grid(&fine, &fine, |s, d| {
        1.0 + (s * s - d * d) / 2500.0 + 0.002 * s
    });
    let fig = HeatMap::new("Saddle (200 × 200 grid)", sx, sy)
        .panel(HeatPanel::new(
            Field {
                x: &fine,
                y: &fine,
                z: &saddle,
            },
            "DLC [-]",
        ))
        .draw()?;
    save(&dir, "heatmap_saddle_200x200", &fig)?;

    // A time history with the static load as reference.
    let t: Vec<f64> = (0..4000).map(|k| k as f64 * 0.0025).collect();
    let front: Vec<f64> = t
        .iter()
        .map(|&t| {
            41.7 + 3.0 * (2.0 * PI * 1.3 * t).sin()
                + 1.2 * (2.0 * PI * 11.0 * t).sin() * (-0.2 * t).exp()
        })
        .collect();
    let rear: Vec<f64> = t
        .iter()
        .map(|&t| 62.4 + 4.0 * (2.0 * PI * 1.1 * t + 0.7).sin() + 1.5 * (2.0 * PI * 10.0 * t).sin())
        .collect();
    let fig = LineChart::new(
        "Dynamic tyre load",
        Axis::linear("time t [s]"),
        Axis::linear("tyre load F [kN]"),
    )
    .series(Series::new("front axle", &t, &front))
    .series(Series::new("rear axle", &t, &rear))
    .reference(RefLine::horizontal(41.7, "static load, front"))
    .reference(RefLine::horizontal(62.4, "static load, rear"))
    .draw()?;
    save(&dir, "lines_time_history", &fig)?;

    // A road PSD over ISO 8608 classes: Gd(n) = Gd(n0) (n / n0)^-2, n0 = 0.1 cycle/m, class
    // bounds 8, 32, 128, 512, 2048 × 10^-6 m³ at n0.
    let n: Vec<f64> = (0..=60)
        .map(|k| 10f64.powf(-2.0 + 3.0 * k as f64 / 60.0))
        .collect();
    let bound =
        |g0: f64| -> Vec<f64> { n.iter().map(|&v| g0 * 1e-6 * (v / 0.1).powi(-2)).collect() };
    let bounds: Vec<Vec<f64>> = [8.0, 32.0, 128.0, 512.0, 2048.0]
        .iter()
        .map(|&g| bound(g))
        .collect();
    let road: Vec<f64> = n
        .iter()
        .enumerate()
        .map(|(k, &v)| 20e-6 * (v / 0.1).powi(-2) * (1.0 + 0.5 * ((k as f64) * 1.7).sin()))
        .collect();
    let mut chart = LineChart::new(
        "Road displacement PSD against ISO 8608 classes",
        Axis::log10("spatial frequency n [cycle/m]"),
        Axis::log10("displacement PSD Gd(n) [m³]"),
    );
    for (k, name) in ["A", "B", "C", "D"].iter().enumerate() {
        chart = chart.band(Band::new(
            format!("class {name}"),
            &n,
            &bounds[k],
            &bounds[k + 1],
        ));
    }
    let fig = chart
        .series(Series::new("measured road", &n, &road))
        .draw()?;
    save(&dir, "lines_psd_iso8608", &fig)?;

    // An FRF of two damped oscillators: magnitude over phase.
    let f: Vec<f64> = (0..=300)
        .map(|k| 10f64.powf(-1.0 + 2.5 * k as f64 / 300.0))
        .collect();
    let frf = |fn_: f64, zeta: f64| -> (Vec<f64>, Vec<f64>) {
        f.iter()
            .map(|&v| {
                let r = v / fn_;
                let (re, im) = (1.0 - r * r, 2.0 * zeta * r);
                let mag = (1.0 + im * im).sqrt() / (re * re + im * im).sqrt();
                let ph = (im.atan2(1.0) - im.atan2(re)).to_degrees();
                (mag, ph)
            })
            .unzip()
    };
    let (m1, p1) = frf(1.2, 0.25);
    let (m2, p2) = frf(1.2, 0.45);
    let fig = LineChart::new(
        "Body bounce transmissibility",
        Axis::log10("frequency f [Hz]"),
        Axis::log10("|H| [-]"),
    )
    .series(Series::new("nominal damping", &f, &m1))
    .series(Series::new("damping +80 %", &f, &m2))
    .reference(RefLine::vertical(1.2, "f_n = 1.2 Hz"))
    .panel(Axis::linear("phase [°]").range(-180.0, 0.0))
    .series(Series::new("nominal damping", &f, &p1))
    .series(Series::new("damping +80 %", &f, &p2))
    .draw()?;
    save(&dir, "lines_frf", &fig)?;

    // A Pareto scatter.
    let mut ax = Vec::new();
    let mut dl = Vec::new();
    for i in 0..9 {
        for j in 0..9 {
            let (s, d) = (-50.0 + 12.5 * i as f64, -50.0 + 12.5 * j as f64);
            ax.push(0.30 + 0.0012 * s + 0.0006 * d + 4e-6 * s * d);
            dl.push(0.12 - 0.0004 * s + 0.0005 * d + 3e-6 * d * d + 2e-6 * s * s);
        }
    }
    let pareto: Vec<usize> = (0..ax.len())
        .filter(|&k| {
            !(0..ax.len())
                .any(|m| ax[m] <= ax[k] && dl[m] <= dl[k] && (ax[m] < ax[k] || dl[m] < dl[k]))
        })
        .collect();
    let best = pareto[pareto.len() / 2];
    let mut sc = Scatter::new(
        "Comfort against road load of 81 suspension designs",
        Axis::linear("driver a_w [m/s²]"),
        Axis::linear("DLC rear [-]"),
        &ax,
        &dl,
    )
    .front(&pareto, "Pareto front")
    .recommend(best, "recommended");
    for &k in pareto.iter().step_by(3) {
        sc = sc.label(
            k,
            format!(
                "c {:+.0} %, b {:+.0} %",
                -50.0 + 12.5 * (k / 9) as f64,
                -50.0 + 12.5 * (k % 9) as f64
            ),
        );
    }
    save(&dir, "scatter_pareto", &sc.draw()?)?;

    // IRI per segment.
    let iri = [1.4, 2.1, 3.2, 1.8, f64::NAN, 2.6, 4.1, 1.2];
    let names: Vec<String> = (0..iri.len())
        .map(|k| format!("{}–{} m", 100 * k, 100 * (k + 1)))
        .collect();
    let fig = BarChart::new(
        "Roughness per 100 m segment",
        "road segment",
        Axis::linear("IRI [m/km]"),
        names,
        &iri,
    )
    .reference(RefLine::horizontal(3.0, "maintenance threshold"))
    .draw()?;
    save(&dir, "bars_iri", &fig)?;
    Ok(())
}
