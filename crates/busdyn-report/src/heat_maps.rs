//! Heat maps of a 2-axis sweep: a_w, DLC and CF per axle over the grid, like the paper's
//! Figs. 9, 12, 13 (the metrics and their labels come from the core's sweep metric table).

use busdyn_core::Result;
use busdyn_core::sweep::{AxisValues, PaperGrid, SweepResult, heat_maps as mapped_metrics};
use busdyn_plot::{Field, HeatMap, HeatPanel};

use crate::figures::{NamedFigure, PanelRange, plot_error};

/// The heat maps of a sweep, or why there are none.
#[derive(Debug, Clone)]
pub struct HeatMaps {
    /// One figure per mapped metric (empty when `skipped`).
    pub figures: Vec<NamedFigure>,
    /// Why no map was drawn (the grid is not two numeric axes).
    pub skipped: Option<&'static str>,
}

/// The heat maps of `result` on the road `road_label`: the paper's stiffness × damping grid in
/// % of nominal, or any grid of exactly two numeric axes.
pub fn heat_maps(result: &SweepResult, road_label: &str) -> Result<HeatMaps> {
    let (x, y, x_label, y_label) = match PaperGrid::of(result) {
        Some(g) => (
            g.stiffness.to_vec(),
            g.damping.to_vec(),
            "stiffness c_fa, c_ra [% of nominal]".to_string(),
            "damping b_fa, b_ra [% of nominal]".to_string(),
        ),
        None => match result.axes.as_slice() {
            [a, b] => match (&a.values, &b.values) {
                (AxisValues::Numbers(va), AxisValues::Numbers(vb)) => {
                    (va.clone(), vb.clone(), a.column_name(), b.column_name())
                }
                _ => {
                    return Ok(HeatMaps {
                        figures: Vec::new(),
                        skipped: Some("heat maps need two numeric axes (not class)"),
                    });
                }
            },
            _ => {
                return Ok(HeatMaps {
                    figures: Vec::new(),
                    skipped: Some("heat maps need a grid of exactly two numeric axes"),
                });
            }
        },
    };
    let mut figures = Vec::new();
    for metric in mapped_metrics() {
        let stem = metric
            .heat_map
            .expect("heat_maps() lists metrics with a map");
        // Row-major over x: z[i * ny + j] at (x[i], y[j]).
        let z: Vec<f64> = (0..x.len())
            .flat_map(|i| (0..y.len()).map(move |j| (i, j)))
            .map(|(i, j)| (metric.get)(&result.at(&[i, j]).expect("in grid").metrics))
            .collect();
        let field = Field {
            x: &x,
            y: &y,
            z: &z,
        };
        let title = match metric.paper_figure {
            Some(f) => format!("{f} — {}", metric.title),
            None => metric.title.to_string(),
        };
        let fig = HeatMap::new(title, x_label.as_str(), y_label.as_str())
            .panel(HeatPanel::new(field, metric.axis_label).subtitle(format!(
                "road: {}",
                crate::run_figures::road_title(road_label)
            )))
            .draw()
            .map_err(plot_error)?;
        let finite = z.iter().copied().filter(|v| v.is_finite());
        let (min, max) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        figures.push(NamedFigure {
            stem: stem.to_string(),
            caption: format!("{} over the grid ({}).", metric.title, metric.axis_label),
            paper_figure: metric.paper_figure,
            panels: vec![PanelRange {
                y_label: metric.axis_label.to_string(),
                min,
                max,
            }],
            figure: fig,
        });
    }
    Ok(HeatMaps {
        figures,
        skipped: None,
    })
}
