//! The design points of a sweep for [`crate::recommend::recommend`]: each case's grid
//! coordinates, parameters and figures, from a time-domain or a spectral sweep.

use super::{Axis, SpectralSweepResult, SweepResult};
use crate::error::{BusdynError, Result};
use crate::recommend::{Coordinate, DesignPoint};

/// The numeric grid coordinates of a case; errors for a class axis (its coordinates are not
/// numbers; recommend per class instead).
fn coordinates(axes: &[Axis], coords: &[usize]) -> Result<Vec<Coordinate>> {
    axes.iter()
        .zip(coords)
        .map(|(a, &i)| {
            let value = a.numbers().map(|v| v[i]).ok_or_else(|| {
                BusdynError::invalid(
                    "recommend axis",
                    &a.name,
                    "numeric axes (run one recommendation per road class)",
                )
            })?;
            Ok(Coordinate {
                name: a.column_name(),
                value,
            })
        })
        .collect()
}

impl SweepResult {
    /// The design points of a time-domain sweep: each case's grid coordinates, parameters,
    /// a_w, DLC and crest factor per axle, and comfort label. Errors for a class axis and for
    /// cases without comfort metrics.
    pub fn design_points(&self) -> Result<Vec<DesignPoint>> {
        self.cases
            .iter()
            .map(|c| {
                let coords = coordinates(&self.axes, &c.coords)?;
                let comfort = c.metrics.comfort.as_ref().ok_or_else(|| {
                    BusdynError::invalid(
                        "recommend case",
                        c.index,
                        format!(
                            "a run with ISO 2631-1 comfort metrics ({})",
                            c.metrics.skipped.join("; ")
                        ),
                    )
                })?;
                Ok(DesignPoint {
                    coords,
                    params: c.params,
                    aw_m_s2: comfort.aw,
                    dlc_front: c.metrics.front_axle_load.dlc,
                    dlc_rear: c.metrics.rear_axle_load.dlc,
                    cf_front: Some(c.metrics.front_axle_load.crest_factor),
                    cf_rear: Some(c.metrics.rear_axle_load.crest_factor),
                    susp_travel_m: None,
                    comfort: Some(comfort.comfort_label),
                })
            })
            .collect()
    }
}

impl SpectralSweepResult {
    /// The design points of a spectral sweep: coordinates, parameters, a_w, DLC per axle, the
    /// larger axle's r.m.s. suspension travel; no CF (time domain only). Errors for a class
    /// axis.
    pub fn design_points(&self) -> Result<Vec<DesignPoint>> {
        self.cases
            .iter()
            .map(|c| {
                let coords = coordinates(&self.axes, &c.coords)?;
                let r = &c.result;
                Ok(DesignPoint {
                    coords,
                    params: c.params,
                    aw_m_s2: r.aw_m_s2,
                    dlc_front: r.dlc_front,
                    dlc_rear: r.dlc_rear,
                    cf_front: None,
                    cf_rear: None,
                    susp_travel_m: Some(r.susp_travel_rms_front_m.max(r.susp_travel_rms_rear_m)),
                    comfort: Some(r.comfort),
                })
            })
            .collect()
    }
}
