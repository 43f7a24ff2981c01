//! The figure of `busdyn assess --plot`: IRI (top) and cumulative road-mediated ΔCO2 (bottom)
//! over the analysis years, one line per case with its bounds as a shaded band.

use busdyn_core::Result;
use busdyn_core::assess::{Assessment, Range};
use busdyn_plot::{Axis, Band, Figure, LineChart, Series};
use busdyn_report::plot_error;

/// One case's curves over x = 0 (the start) to the last year.
struct Curves {
    name: String,
    iri: [Vec<f64>; 3],
    co2_t: [Vec<f64>; 3],
}

/// [central, lower, upper] of a range.
fn parts(r: &Range) -> [f64; 3] {
    [r.central, r.lower, r.upper]
}

/// The curves of every case. Year 0 is the initial IRI and no ΔCO2; the cumulative ΔCO2 bounds
/// are the sums of the yearly bounds (each year's extremes may come from different
/// assumptions, so the band can be wider than the period's bounds, never narrower).
fn curves(a: &Assessment) -> Vec<Curves> {
    a.cases
        .iter()
        .map(|c| {
            let iri0 = c
                .years
                .first()
                .map(|y| y.figures.iri_m_km.central - y.figures.delta_iri_m_km.central)
                .unwrap_or(f64::NAN);
            let mut iri: [Vec<f64>; 3] = std::array::from_fn(|_| vec![iri0]);
            let mut co2_t: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0]);
            for y in &c.years {
                let (i, d) = (parts(&y.figures.iri_m_km), parts(&y.figures.delta_co2_t));
                for k in 0..3 {
                    iri[k].push(i[k]);
                    let last = *co2_t[k].last().expect("starts with 0");
                    co2_t[k].push(last + d[k]);
                }
            }
            Curves {
                name: c.name.clone(),
                iri,
                co2_t,
            }
        })
        .collect()
}

/// The two-panel figure of the assessment `a`.
pub fn figure(a: &Assessment) -> Result<Figure> {
    let years: Vec<f64> = (0..=a.years).map(f64::from).collect();
    let cs = curves(a);
    let title = format!(
        "IRI and road-mediated CO2 per {} km of lane, lines central, bands lower-upper",
        a.section_length_km
    );
    let mut chart = LineChart::new(
        title,
        Axis::linear("analysis year"),
        Axis::linear("IRI [m/km]"),
    );
    // Bands in the order of the series, so each band takes the tint of its line's colour.
    for c in &cs {
        chart = chart.band(Band::new("", &years, &c.iri[1], &c.iri[2]));
    }
    for c in &cs {
        chart = chart.series(Series::new(c.name.as_str(), &years, &c.iri[0]));
    }
    chart = chart.panel(Axis::linear("cumulative dCO2 [t]"));
    for c in &cs {
        chart = chart.band(Band::new("", &years, &c.co2_t[1], &c.co2_t[2]));
    }
    for c in &cs {
        chart = chart.series(Series::new(c.name.as_str(), &years, &c.co2_t[0]));
    }
    chart.draw().map_err(plot_error)
}

#[cfg(test)]
mod tests {
    use super::*;
    use busdyn_core::assess::{Scenario, assess};

    #[test]
    fn curves_start_at_the_initial_iri_and_end_at_the_period_figures() {
        let a = assess(&Scenario::example()).unwrap();
        for (c, case) in curves(&a).iter().zip(&a.cases) {
            assert_eq!(c.iri[0].len(), a.years as usize + 1);
            // The scenario's initial IRI, recovered from the first year.
            assert!((c.iri[0][0] - 2.3).abs() < 1e-12, "{}", c.iri[0][0]);
            // The last point is the period's IRI, and the summed central ΔCO2 its total.
            assert_eq!(c.iri[0][a.years as usize], case.total.iri_m_km.central);
            let total = case.total.delta_co2_t;
            let end = |k: usize| c.co2_t[k][a.years as usize];
            assert!((end(0) - total.central).abs() <= 1e-9 * total.central.abs().max(1.0));
            // Summed yearly bounds enclose the period's bounds.
            assert!(end(1) <= total.lower + 1e-9 && end(2) >= total.upper - 1e-9);
        }
        assert!(figure(&a).unwrap().svg().starts_with("<svg"));
    }
}
