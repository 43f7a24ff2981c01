//! The leading columns of every sweep table, time-domain or spectral: the case index, each
//! axis's values and the varied parameters' absolute values.

use super::{Axis, AxisValues, CaseResult, SpectralCase, Target};
use crate::io::ColumnData;
use crate::params::BusParams;

/// A case of a sweep grid: its grid position and parameters.
pub(crate) trait GridCase {
    /// Position in grid order.
    fn index(&self) -> usize;
    /// Index along each axis.
    fn coords(&self) -> &[usize];
    /// The parameters of the case.
    fn params(&self) -> &BusParams;
}

/// Both kinds of case hold the same three fields.
macro_rules! grid_case {
    ($($case:ty),*) => {$(
        impl GridCase for $case {
            fn index(&self) -> usize {
                self.index
            }
            fn coords(&self) -> &[usize] {
                &self.coords
            }
            fn params(&self) -> &BusParams {
                &self.params
            }
        }
    )*};
}

grid_case!(CaseResult, SpectralCase);

/// `case`, one column per axis (classes as text), then the absolute value of every parameter
/// an axis varies (`c_fa_N/m`), unless an absolute axis on it already holds its values.
pub(crate) fn grid_columns<C: GridCase>(axes: &[Axis], cases: &[C]) -> Vec<(String, ColumnData)> {
    let num = |f: &dyn Fn(&C) -> f64| ColumnData::Number(cases.iter().map(f).collect());
    let mut cols = vec![("case".to_string(), num(&|c| c.index() as f64))];
    for (j, a) in axes.iter().enumerate() {
        let col = match &a.values {
            AxisValues::Classes(classes) => ColumnData::Text(
                cases
                    .iter()
                    .map(|c| classes[c.coords()[j]].to_string())
                    .collect(),
            ),
            AxisValues::Numbers(v) => num(&|c| v[c.coords()[j]]),
        };
        cols.push((a.column_name(), col));
    }
    let mut varied: Vec<&'static str> = Vec::new();
    for a in axes {
        if let Target::Params(names) = &a.target {
            for n in names {
                if !varied.contains(n) {
                    varied.push(n);
                }
            }
        }
    }
    for n in varied {
        let unit = crate::params::param_info(n).map_or(String::new(), |p| p.unit_tag());
        let name = format!("{n}_{unit}");
        if cols.iter().any(|(c, _)| *c == name) {
            continue; // an absolute axis on this parameter already holds its values
        }
        cols.push((name, num(&|c| c.params().get(n).expect("known"))));
    }
    cols
}
