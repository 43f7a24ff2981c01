//! Heat maps of a 2-axis sweep: a_w, DLC and CF per axle over the grid, like the paper's
//! Figs. 9, 12, 13 (the metrics and their labels come from the core's sweep metric table); for
//! a sweep over road realisations, the mean beside the relative width of its 95 % confidence
//! interval.

use busdyn_core::Result;
use busdyn_core::sweep::{
    Axis, AxisValues, ReplicateResult, SPECTRAL_METRICS, SpectralSweepResult, SweepResult,
    SweptMetric, heat_maps as mapped_metrics, paper_axes_of,
};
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

impl HeatMaps {
    /// No maps, and why.
    fn skipped(why: &'static str) -> Self {
        Self {
            figures: Vec::new(),
            skipped: Some(why),
        }
    }
}

/// The two axes of a mapped grid: values and labels.
struct Grid {
    x: Vec<f64>,
    y: Vec<f64>,
    x_label: String,
    y_label: String,
}

impl Grid {
    /// The paper's stiffness × damping grid in % of nominal, or any grid of exactly two
    /// numeric axes; otherwise why it cannot be mapped.
    fn of(axes: &[Axis]) -> std::result::Result<Self, &'static str> {
        if let Some((stiffness, damping)) = paper_axes_of(axes) {
            return Ok(Self {
                x: stiffness.to_vec(),
                y: damping.to_vec(),
                x_label: "stiffness c_fa, c_ra [% of nominal]".to_string(),
                y_label: "damping b_fa, b_ra [% of nominal]".to_string(),
            });
        }
        match axes {
            [a, b] => match (&a.values, &b.values) {
                (AxisValues::Numbers(va), AxisValues::Numbers(vb)) => Ok(Self {
                    x: va.clone(),
                    y: vb.clone(),
                    x_label: a.column_name(),
                    y_label: b.column_name(),
                }),
                _ => Err("heat maps need two numeric axes (not class)"),
            },
            _ => Err("heat maps need a grid of exactly two numeric axes"),
        }
    }

    /// The values `z` (as [`Self::field`] orders them) over this grid.
    fn over<'a>(&'a self, z: &'a [f64]) -> Field<'a> {
        Field {
            x: &self.x,
            y: &self.y,
            z,
        }
    }

    /// `value(i, j)` at every (x[i], y[j]), row-major over x.
    fn field(&self, value: impl Fn(usize, usize) -> f64) -> Vec<f64> {
        (0..self.x.len())
            .flat_map(|i| (0..self.y.len()).map(move |j| (i, j)))
            .map(|(i, j)| value(i, j))
            .collect()
    }
}

/// The finite range of `z` as the report's panel record.
fn range(label: &str, z: &[f64]) -> PanelRange {
    let finite = z.iter().copied().filter(|v| v.is_finite());
    let (min, max) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    PanelRange {
        y_label: label.to_string(),
        min,
        max,
    }
}

fn title(metric: &SweptMetric) -> String {
    match metric.paper_figure {
        Some(f) => format!("{f} — {}", metric.title),
        None => metric.title.to_string(),
    }
}

fn road_subtitle(road_label: &str) -> String {
    format!("road: {}", crate::run_figures::road_title(road_label))
}

/// The heat maps of `result` on the road `road_label`: the paper's stiffness × damping grid in
/// % of nominal, or any grid of exactly two numeric axes.
pub fn heat_maps(result: &SweepResult, road_label: &str) -> Result<HeatMaps> {
    heat_maps_of(
        &result.axes,
        &|metric, coords| (metric.get)(&result.at(coords).expect("in grid").metrics),
        road_label,
    )
}

/// [`heat_maps`] of a sweep over `axes` whose mapped metrics are `value(metric, coords)` (a
/// chunked sweep's [`busdyn_core::sweep::SweepDigest`] keeps only these).
pub fn heat_maps_of(
    axes: &[Axis],
    value: &dyn Fn(&SweptMetric, &[usize]) -> f64,
    road_label: &str,
) -> Result<HeatMaps> {
    maps_of(axes, &|m, c| Some(value(m, c)), road_label, "", "")
}

/// The heat maps of a spectral sweep (`busdyn sweep --method spectral --plot`): a_w and the DLC
/// per axle, the metrics the spectral route has (no crest factor), stems `aw_spectral`, ….
pub fn spectral_heat_maps(result: &SpectralSweepResult, road_label: &str) -> Result<HeatMaps> {
    let value = |metric: &SweptMetric, coords: &[usize]| {
        let m = SPECTRAL_METRICS
            .iter()
            .find(|s| s.column == metric.column)?;
        Some((m.get)(&result.at(coords)?.result))
    };
    maps_of(&result.axes, &value, road_label, "_spectral", " (spectral)")
}

/// The maps of the metrics `value` has (`None` at the first grid point: not mapped), stems
/// with `stem_suffix`, titles with `title_suffix`.
fn maps_of(
    axes: &[Axis],
    value: &dyn Fn(&SweptMetric, &[usize]) -> Option<f64>,
    road_label: &str,
    stem_suffix: &str,
    title_suffix: &str,
) -> Result<HeatMaps> {
    let grid = match Grid::of(axes) {
        Ok(g) => g,
        Err(why) => return Ok(HeatMaps::skipped(why)),
    };
    let mut figures = Vec::new();
    for metric in mapped_metrics() {
        if value(metric, &[0, 0]).is_none() {
            continue;
        }
        let stem = metric
            .heat_map
            .expect("heat_maps() lists metrics with a map");
        let z = grid.field(|i, j| value(metric, &[i, j]).unwrap_or(f64::NAN));
        let fig = HeatMap::new(
            format!("{}{title_suffix}", title(metric)),
            grid.x_label.as_str(),
            grid.y_label.as_str(),
        )
        .panel(HeatPanel::new(grid.over(&z), metric.axis_label).subtitle(road_subtitle(road_label)))
        .draw()
        .map_err(plot_error)?;
        figures.push(NamedFigure {
            stem: format!("{stem}{stem_suffix}"),
            caption: format!(
                "{} over the grid ({}){}.",
                metric.title,
                metric.axis_label,
                if stem_suffix.is_empty() {
                    ""
                } else {
                    ", by the spectral route (the stationary response to the road's spectrum)"
                }
            ),
            paper_figure: metric.paper_figure,
            panels: vec![range(metric.axis_label, &z)],
            figure: fig,
        });
    }
    Ok(HeatMaps {
        figures,
        skipped: None,
    })
}

/// The heat maps of a sweep over road realisations: per mapped metric, the mean over the
/// realisations (left) and the width of its 95 % confidence interval relative to the mean, in %
/// (right), where the study is still too small to trust the surface.
pub fn replicate_heat_maps(result: &ReplicateResult, road_label: &str) -> Result<HeatMaps> {
    let grid = match Grid::of(&result.first.axes) {
        Ok(g) => g,
        Err(why) => return Ok(HeatMaps::skipped(why)),
    };
    let n = result.replicates;
    let mut figures = Vec::new();
    for metric in mapped_metrics() {
        let stem = metric
            .heat_map
            .expect("heat_maps() lists metrics with a map");
        let summary = |i: usize, j: usize| {
            *result
                .at(&[i, j])
                .and_then(|p| p.metric(metric.column))
                .expect("every grid point summarises every swept metric")
        };
        let mean = grid.field(|i, j| summary(i, j).mean);
        let width = grid.field(|i, j| summary(i, j).relative_ci_width_pct());
        let width_label = "95 % CI width / mean [%]";
        let fig = HeatMap::new(
            format!("{} — mean of {n} road realisations", title(metric)),
            grid.x_label.as_str(),
            grid.y_label.as_str(),
        )
        .panel(
            HeatPanel::new(grid.over(&mean), metric.axis_label).subtitle(road_subtitle(road_label)),
        )
        .panel(
            HeatPanel::new(grid.over(&width), width_label).subtitle(format!(
                "relative width of the 95 % confidence interval of the mean (Student t, {} dof)",
                n - 1
            )),
        )
        .draw()
        .map_err(plot_error)?;
        figures.push(NamedFigure {
            stem: format!("{stem}_replicates"),
            caption: format!(
                "{} over the grid, mean of {n} road realisations ({}), and the relative width \
                 of its 95 % confidence interval.",
                metric.title, metric.axis_label
            ),
            paper_figure: metric.paper_figure,
            panels: vec![range(metric.axis_label, &mean), range(width_label, &width)],
            figure: fig,
        });
    }
    Ok(HeatMaps {
        figures,
        skipped: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use busdyn_core::road::RoadSpec;
    use busdyn_core::sweep::{Axis, RoadSource, Sweep, SweepControl, SweepSpec};
    use busdyn_core::{BusParams, RunConfig};

    fn small_study(replicates: usize) -> ReplicateResult {
        let spec = SweepSpec {
            vehicle: BusParams::ik301().into(),
            road: RoadSource::Synthetic(RoadSpec::default_road()),
            run: RunConfig {
                duration_s: 2.0,
                ..RunConfig::default()
            },
            axes: vec![
                Axis::parse("stiffness=-20,0,20").unwrap(),
                Axis::parse("damping=-20,20").unwrap(),
            ],
        };
        Sweep::new(&spec).threads(2).replicates(replicates).unwrap()
    }

    // The spectral maps are the spectral sweep's own a_w and DLC over the grid, and there is no
    // crest-factor map (the spectral route has no peaks).
    #[test]
    fn spectral_maps_hold_the_spectral_sweeps_values() {
        let spec = SweepSpec {
            vehicle: BusParams::ik301().into(),
            road: RoadSource::Synthetic(RoadSpec::default_road()),
            run: RunConfig::default(),
            axes: vec![
                Axis::parse("stiffness=-50,0,50").unwrap(),
                Axis::parse("damping=-50,50").unwrap(),
            ],
        };
        let r = busdyn_core::sweep::run_spectral_sweep(&spec, 2, SweepControl::default()).unwrap();
        let maps = spectral_heat_maps(&r, "test road").unwrap();
        let stems: Vec<&str> = maps.figures.iter().map(|f| f.stem.as_str()).collect();
        assert_eq!(
            stems,
            ["aw_spectral", "dlc_front_spectral", "dlc_rear_spectral"]
        );
        let aw: Vec<f64> = r.cases.iter().map(|c| c.result.aw_m_s2).collect();
        let lo = aw.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = aw.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(
            (maps.figures[0].panels[0].min, maps.figures[0].panels[0].max),
            (lo, hi)
        );
        let dlc: Vec<f64> = r.cases.iter().map(|c| c.result.dlc_rear).collect();
        let top = dlc.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(maps.figures[2].panels[0].max, top);
    }

    // The panels hold the core's summaries: the mean panel is the replicate mean at each grid
    // point and the right panel (hi − lo)/|mean| from the same summary, so the figure and the
    // CSV columns (`_mean`, `_ci95_lo/_hi`) cannot disagree.
    #[test]
    fn replicate_maps_show_the_mean_and_the_relative_ci_width() {
        let r = small_study(4);
        let maps = replicate_heat_maps(&r, "ISO 8608 class A").unwrap();
        assert!(maps.skipped.is_none());
        assert_eq!(maps.figures.len(), mapped_metrics().count());
        let aw = maps
            .figures
            .iter()
            .find(|f| f.stem == "aw_replicates")
            .expect("the a_w map");
        assert_eq!(aw.panels.len(), 2);
        let means: Vec<f64> = r
            .points
            .iter()
            .map(|p| p.metric("aw_m_s2").unwrap().mean)
            .collect();
        let widths: Vec<f64> = r
            .points
            .iter()
            .map(|p| {
                let m = p.metric("aw_m_s2").unwrap();
                100.0 * (m.ci95_hi - m.ci95_lo) / m.mean
            })
            .collect();
        let lo = means.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = means.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!((aw.panels[0].min, aw.panels[0].max), (lo, hi));
        let wlo = widths.iter().copied().fold(f64::INFINITY, f64::min);
        let whi = widths.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!((aw.panels[1].min - wlo).abs() < 1e-12 && (aw.panels[1].max - whi).abs() < 1e-12);
        // Four realisations of one road class differ: the interval has a width.
        assert!(wlo > 0.0, "{wlo}");
        assert!(aw.figure.svg().contains("mean of 4 road realisations"));
    }
}
