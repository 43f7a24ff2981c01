//! The metrics a sweep reports, once: the CSV column name, the labels of printed tables and
//! plots, and how to read the value from a case's [`RunMetrics`]. The CSV writer, the printed
//! tables, the heat maps and Python's dict of columns all read this table.

use crate::metrics::comfort::ComfortMetrics;
use crate::run_metrics::RunMetrics;

/// One metric of a sweep row.
#[derive(Debug, Clone, Copy)]
pub struct SweptMetric {
    /// Column name with its unit (`aw_m_s2`, `dlc_front`).
    pub column: &'static str,
    /// Quantity and unit for axis and colour-bar labels (`a_w [m/s²]`).
    pub axis_label: &'static str,
    /// What it is, for plot titles.
    pub title: &'static str,
    /// File stem of its heat map (`aw`), for the metrics drawn as the paper's surfaces.
    pub heat_map: Option<&'static str>,
    /// The paper's figure that shows it as a surface over stiffness × damping.
    pub paper_figure: Option<&'static str>,
    /// Decimals when printed in a grid.
    pub decimals: usize,
    /// The value of one case (NaN where the run does not define it).
    pub get: fn(&RunMetrics) -> f64,
}

/// A comfort figure, NaN when the run has none.
fn comfort(r: &RunMetrics, f: fn(&ComfortMetrics) -> f64) -> f64 {
    r.comfort.as_ref().map_or(f64::NAN, f)
}

macro_rules! metric {
    ($col:literal, $axis:literal, $title:literal, $map:expr, $fig:expr, $dec:literal, $get:expr) => {
        SweptMetric {
            column: $col,
            axis_label: $axis,
            title: $title,
            heat_map: $map,
            paper_figure: $fig,
            decimals: $dec,
            get: $get,
        }
    };
}

/// Every numeric metric of a sweep row, in column order (the comfort label, a text column,
/// follows `aw_freq_m_s2`).
pub const METRICS: &[SweptMetric] = &[
    metric!(
        "aw_m_s2",
        "a_w [m/s²]",
        "Driver weighted r.m.s. acceleration (ISO 2631-1 Wk)",
        Some("aw"),
        Some("Fig. 9"),
        3,
        |r| comfort(r, |c| c.aw)
    ),
    metric!(
        "aw_freq_m_s2",
        "a_w (frequency domain) [m/s²]",
        "Driver weighted r.m.s. acceleration by Parseval",
        None,
        None,
        3,
        |r| comfort(r, |c| c.aw_freq)
    ),
    metric!(
        "vdv_m_s175",
        "VDV [m/s^1.75]",
        "Driver vibration dose value (ISO 2631-1)",
        None,
        None,
        3,
        |r| comfort(r, |c| c.vdv)
    ),
    metric!(
        "mtvv_m_s2",
        "MTVV [m/s²]",
        "Driver maximum transient vibration value (1 s)",
        None,
        None,
        3,
        |r| comfort(r, |c| c.mtvv)
    ),
    metric!(
        "crest_factor_aw",
        "crest factor of a_w [-]",
        "Crest factor of the weighted driver acceleration",
        None,
        None,
        3,
        |r| comfort(r, |c| c.crest_factor.unwrap_or(f64::NAN))
    ),
    metric!(
        "dlc_front",
        "DLC front [-]",
        "Dynamic load coefficient, front axle",
        Some("dlc_front"),
        Some("Fig. 12a"),
        4,
        |r| r.front_axle_load.dlc
    ),
    metric!(
        "dlc_rear",
        "DLC rear [-]",
        "Dynamic load coefficient, rear axle",
        Some("dlc_rear"),
        Some("Fig. 12b"),
        4,
        |r| r.rear_axle_load.dlc
    ),
    metric!(
        "cf_front",
        "CF front [-]",
        "Crest factor of the tyre load, front axle",
        Some("cf_front"),
        Some("Fig. 13a"),
        3,
        |r| r.front_axle_load.crest_factor
    ),
    metric!(
        "cf_rear",
        "CF rear [-]",
        "Crest factor of the tyre load, rear axle",
        Some("cf_rear"),
        Some("Fig. 13b"),
        3,
        |r| r.rear_axle_load.crest_factor
    ),
    metric!(
        "eisenmann_front",
        "Eisenmann factor front [-]",
        "Eisenmann's dynamic road stress factor, front axle",
        None,
        None,
        4,
        |r| r.front_axle_load.eisenmann
    ),
    metric!(
        "eisenmann_rear",
        "Eisenmann factor rear [-]",
        "Eisenmann's dynamic road stress factor, rear axle",
        None,
        None,
        4,
        |r| r.rear_axle_load.eisenmann
    ),
    metric!(
        "damage4_front",
        "mean (Z/Z_st)^4 front [-]",
        "Fourth-power damage factor, front axle",
        None,
        None,
        4,
        |r| r.front_axle_load.power_mean_factor
    ),
    metric!(
        "damage4_rear",
        "mean (Z/Z_st)^4 rear [-]",
        "Fourth-power damage factor, rear axle",
        None,
        None,
        4,
        |r| r.rear_axle_load.power_mean_factor
    ),
    metric!(
        "spatial_damage95",
        "95th-percentile damage factor [-]",
        "Spatial (aggregate-force) damage factor, 95th percentile",
        None,
        None,
        4,
        |r| r.spatial_damage_95.unwrap_or(f64::NAN)
    ),
    metric!(
        "zero_load_fraction_front",
        "lift-off fraction front [-]",
        "Fraction of samples with zero front tyre load",
        None,
        None,
        4,
        |r| r.front_axle_load.zero_load_fraction
    ),
    metric!(
        "zero_load_fraction_rear",
        "lift-off fraction rear [-]",
        "Fraction of samples with zero rear tyre load",
        None,
        None,
        4,
        |r| r.rear_axle_load.zero_load_fraction
    ),
    metric!(
        "seat_contact_min_n",
        "minimum seat contact force [N]",
        "Smallest driver-seat contact force",
        None,
        None,
        1,
        |r| r.seat_contact_min_n
    ),
    metric!(
        "driver_acc_rms_m_s2",
        "driver r.m.s. acceleration [m/s²]",
        "Unweighted r.m.s. driver acceleration",
        None,
        None,
        3,
        |r| r.driver_acceleration.rms
    ),
    metric!(
        "dissipated_power_w",
        "dissipated power [W]",
        "Mean power dissipated in the dampers and tyres",
        None,
        None,
        1,
        |r| r.dissipation.total_mean_power_w
    ),
    metric!(
        "dissipated_power_front_suspension_w",
        "front damper power [W]",
        "Mean power dissipated in the front suspension damper",
        None,
        None,
        1,
        |r| r.dissipation.mean_power_w.front_suspension
    ),
    metric!(
        "dissipated_power_rear_suspension_w",
        "rear damper power [W]",
        "Mean power dissipated in the rear suspension damper",
        None,
        None,
        1,
        |r| r.dissipation.mean_power_w.rear_suspension
    ),
    metric!(
        "dissipated_energy_per_km_j",
        "dissipated energy [J/km]",
        "Energy dissipated in the dampers and tyres per km driven",
        None,
        None,
        1,
        |r| r.dissipation.energy_per_km_j
    ),
];

/// The metric whose column is `column`.
pub fn metric(column: &str) -> Option<&'static SweptMetric> {
    METRICS.iter().find(|m| m.column == column)
}

/// The metrics drawn as the paper's surfaces (Figs. 9, 12, 13), in figure order.
pub fn heat_maps() -> impl Iterator<Item = &'static SweptMetric> {
    METRICS.iter().filter(|m| m.heat_map.is_some())
}
