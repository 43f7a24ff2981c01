//! What `busdyn assess` prints: the chain for every case and every difference from the
//! reference (axle loads and damage, the fuel routes side by side, the self-effect, the years),
//! every input with its source, the notes and the warnings. Every number comes from the core's
//! `Assessment`; this module only lays it out.

use busdyn_core::Result;
use busdyn_core::assess::report::{CaseResult, Figures, SelfEffect, Year};
use busdyn_core::assess::settings::REQUIRED;
use busdyn_core::assess::{Assessment, Range, Setting};

use crate::out::Out;

/// A number with four significant digits (scientific notation when very small or large).
fn sig(v: f64) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-4..1e9).contains(&a) {
        let magnitude = a.log10().floor() as i32;
        let decimals = (3 - magnitude).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.3e}")
    }
}

/// `central [lower, upper]`, or the central value alone when the bounds coincide with it.
fn ranged(r: &Range) -> String {
    if r.lower == r.central && r.upper == r.central {
        sig(r.central)
    } else {
        format!("{} [{}, {}]", sig(r.central), sig(r.lower), sig(r.upper))
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), sig)
}

/// A text table: the first column left-aligned, the others right-aligned, each as wide as its
/// widest cell.
struct Table {
    rows: Vec<Vec<String>>,
}

impl Table {
    fn new(head: &[&str]) -> Self {
        Self {
            rows: vec![head.iter().map(|s| s.to_string()).collect()],
        }
    }

    fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    fn print(&self, out: &mut Out) -> Result<()> {
        self.print_aligned(out, &[0])
    }

    /// Print with the columns `left` left-aligned (text), the others right-aligned (numbers).
    fn print_aligned(&self, out: &mut Out, left: &[usize]) -> Result<()> {
        let n = self.rows.iter().map(Vec::len).max().unwrap_or(0);
        let width: Vec<usize> = (0..n)
            .map(|j| {
                self.rows
                    .iter()
                    .filter_map(|r| r.get(j))
                    .map(|c| c.chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        for r in &self.rows {
            let mut line = String::new();
            for (j, c) in r.iter().enumerate() {
                let w = width[j];
                line.push_str("  ");
                if left.contains(&j) {
                    line.push_str(&format!("{c:<w$}"));
                } else {
                    line.push_str(&format!("{c:>w$}"));
                }
            }
            writeln!(out, "{}", line.trim_end())?;
        }
        Ok(())
    }
}

/// Print the whole assessment; `source` names the scenario, `secs` the time the chain took.
pub fn print(out: &mut Out, a: &Assessment, source: &str, secs: f64) -> Result<()> {
    let simulated = a.cases.iter().filter(|c| c.simulated).count();
    writeln!(
        out,
        "busdyn assess: {source}: {} case(s) ({simulated} simulated), {} years at {} km/h, per {} km of lane, in {secs:.3} s",
        a.cases.len(),
        a.years,
        a.speed_kmh,
        a.section_length_km
    )?;
    writeln!(out, "road: {}", a.road)?;
    writeln!(
        out,
        "reference case: {}; ESAL: {}",
        a.reference, a.front_axle
    )?;
    writeln!(
        out,
        "ranged figures: central [lower, upper] - central: dynamic loads random in space with the central fuel sensitivity; the bounds add spatially repeatable loads and the lowest/highest fuel sensitivity (see the notes)"
    )?;
    writeln!(out)?;
    print_axles(out, &a.cases)?;
    print_fuel_routes(out, a)?;
    print_self_effect(out, &a.cases, a)?;
    for c in &a.cases {
        print_years(out, &format!("case \"{}\"", c.name), &c.years, &c.total)?;
    }
    for d in &a.differences {
        print_years(
            out,
            &format!(
                "difference \"{}\" - \"{}\" (the suspension's effect)",
                d.candidate, d.reference
            ),
            &d.years,
            &d.total,
        )?;
    }
    for d in &a.differences {
        print_summary(out, a, &d.candidate, &d.reference, &d.total)?;
    }
    writeln!(out, "inputs (value, unit, source)")?;
    print_settings(out, &a.settings)?;
    writeln!(out)?;
    writeln!(out, "notes")?;
    for n in &a.notes {
        writeln!(out, "  - {n}")?;
    }
    if !a.warnings.is_empty() {
        writeln!(out)?;
        for w in &a.warnings {
            writeln!(out, "warning: {w}")?;
        }
    }
    Ok(())
}

fn print_axles(out: &mut Out, cases: &[CaseResult]) -> Result<()> {
    writeln!(out, "axle loads and damage of one pass (front / rear)")?;
    let names: Vec<&str> = cases.iter().map(|c| c.name.as_str()).collect();
    let mut head = vec![""];
    head.extend(&names);
    let mut t = Table::new(&head);
    let pair = |f: &dyn Fn(usize, &CaseResult) -> String| -> Vec<String> {
        cases
            .iter()
            .map(|c| format!("{} / {}", f(0, c), f(1, c)))
            .collect()
    };
    let mut row = |label: &str, cells: Vec<String>| {
        let mut r = vec![label.to_string()];
        r.extend(cells);
        t.row(r);
    };
    row(
        "load data",
        cases
            .iter()
            .map(|c| {
                if c.simulated {
                    "simulated".to_string()
                } else {
                    "given (Gaussian)".to_string()
                }
            })
            .collect(),
    );
    row(
        "static load, kN",
        pair(&|j, c| format!("{:.1}", c.axles[j].static_load_n / 1e3)),
    );
    row("DLC", pair(&|j, c| format!("{:.4}", c.axles[j].dlc)));
    row(
        "crest factor",
        pair(&|j, c| {
            c.axles[j]
                .crest_factor
                .map_or("-".into(), |v| format!("{v:.3}"))
        }),
    );
    row(
        "no-contact share of the run",
        pair(&|j, c| sig(c.axles[j].zero_load_fraction)),
    );
    for n in [2, 4, 6] {
        row(
            &format!("n = {n}: mean factor (Gaussian)"),
            pair(&|j, c| {
                c.axles[j].for_exponent(n).map_or("-".into(), |f| {
                    format!("{:.4} ({:.4})", f.mean, f.gaussian_mean)
                })
            }),
        );
        row(
            &format!("n = {n}: 95th-percentile factor"),
            pair(&|j, c| {
                c.axles[j]
                    .for_exponent(n)
                    .map_or("-".into(), |f| format!("{:.4}", f.repeatable))
            }),
        );
    }
    row(
        "both axles, 95th pct, n = 2/4/6",
        cases
            .iter()
            .map(|c| match &c.spatial_factors {
                Some(v) => v
                    .iter()
                    .map(|x| format!("{x:.3}"))
                    .collect::<Vec<_>>()
                    .join(" / "),
                None => "-".into(),
            })
            .collect(),
    );
    row(
        "ESAL/pass static",
        cases
            .iter()
            .map(|c| format!("{:.3}", c.esal_per_pass.static_loads))
            .collect(),
    );
    row(
        "ESAL/pass random in space",
        cases
            .iter()
            .map(|c| format!("{:.3}", c.esal_per_pass.random))
            .collect(),
    );
    row(
        "ESAL/pass repeatable",
        cases
            .iter()
            .map(|c| format!("{:.3}", c.esal_per_pass.repeatable))
            .collect(),
    );
    for n in [2, 4, 6] {
        row(
            &format!("dynamic/static ESAL, n = {n}"),
            cases
                .iter()
                .map(|c| {
                    c.relative_damage
                        .iter()
                        .find(|r| r.exponent == n)
                        .map_or("-".into(), |r| {
                            format!("x{:.3} / x{:.3}", r.random, r.repeatable)
                        })
                })
                .collect(),
        );
    }
    row(
        "driver a_w, m/s^2",
        cases
            .iter()
            .map(|c| c.aw_m_s2.map_or("-".into(), |v| format!("{v:.4}")))
            .collect(),
    );
    t.print(out)?;
    writeln!(
        out,
        "  (factors: mean of (P/P_st)^n random in space, with the Gaussian value from the DLC; dynamic/static ESAL: random / repeatable)"
    )?;
    writeln!(out)
}

fn print_fuel_routes(out: &mut Out, a: &Assessment) -> Result<()> {
    let r = &a.fuel_routes;
    writeln!(
        out,
        "fuel sensitivity to IRI, % fuel per m/km, at {} km/h (three routes and a low bound)",
        a.speed_kmh
    )?;
    let mut t = Table::new(&["route", "% per m/km", ""]);
    t.row(vec![
        "(a) empirical: Zaabar & Chatti, heavy vehicles".into(),
        format!("{:.3}", r.zaabar_chatti),
        String::new(),
    ]);
    t.row(vec![
        "(b) mechanistic: HDM-4 rolling resistance + cruise model".into(),
        format!("{:.3}", r.mechanistic),
        format!(
            "rolling resistance {:.0} N, +{:.1} N per m/km",
            r.rolling_resistance_n, r.rolling_resistance_per_iri_n
        ),
    ]);
    t.row(vec![
        "(c) the reference bus's own dissipation (IRI^2)".into(),
        r.dissipation.map_or("-".into(), |v| format!("{v:.3}")),
        if r.dissipation.is_some() {
            String::new()
        } else {
            "no simulated reference".into()
        },
    ]);
    t.row(vec![
        "low bound: MIRAVEC elasticity".into(),
        format!("{:.3}", r.miravec),
        String::new(),
    ]);
    t.row(vec![
        "used for the buses".into(),
        format!(
            "{:.3} [{:.3}, {:.3}]",
            r.bus.central, r.bus.lower, r.bus.upper
        ),
        String::new(),
    ]);
    t.row(vec![
        "used for the other traffic".into(),
        format!(
            "{:.3} [{:.3}, {:.3}]",
            r.other_traffic.central, r.other_traffic.lower, r.other_traffic.upper
        ),
        String::new(),
    ]);
    t.print(out)?;
    writeln!(
        out,
        "  the buses' fuel at the initial IRI: {:.2} L/100 km ({}); coach mass {:.0} kg",
        a.bus_fuel_l_per_100km, a.bus_fuel_source, a.bus_mass_kg
    )?;
    writeln!(out)
}

fn print_self_effect(out: &mut Out, cases: &[CaseResult], a: &Assessment) -> Result<()> {
    let with: Vec<&CaseResult> = cases.iter().filter(|c| c.self_effect.is_some()).collect();
    if with.is_empty() {
        return Ok(());
    }
    writeln!(
        out,
        "self-effect on the bus: power dissipated in its dampers and tyres (route c)"
    )?;
    let mut head = vec![""];
    head.extend(with.iter().map(|c| c.name.as_str()));
    let mut t = Table::new(&head);
    fn se(c: &CaseResult) -> &SelfEffect {
        c.self_effect.as_ref().expect("filtered on self_effect")
    }
    let elements: Vec<String> = se(with[0])
        .elements
        .iter()
        .map(|e| e.element.clone())
        .collect();
    for (k, name) in elements.iter().enumerate() {
        let mut r = vec![format!("{name}, W")];
        r.extend(with.iter().map(|c| {
            se(c)
                .elements
                .get(k)
                .map_or("-".into(), |e| format!("{:.1}", e.power_w))
        }));
        t.row(r);
    }
    type Get = fn(&SelfEffect) -> f64;
    let rows: [(&str, Get, usize); 5] = [
        ("total on the simulated road, W", |s| s.total_w, 1),
        ("energy, kJ/km", |s| s.energy_kj_per_km, 1),
        ("at the initial IRI, W", |s| s.at_initial_iri_w, 1),
        ("fuel for it, L/100 km", |s| s.fuel_l_per_100km, 3),
        ("share of the bus's fuel, %", |s| s.fuel_share_pct, 2),
    ];
    for (label, get, d) in rows {
        let mut r = vec![label.to_string()];
        r.extend(with.iter().map(|c| format!("{:.d$}", get(se(c)))));
        t.row(r);
    }
    let mut r = vec![format!("self-effect fuel over {} years, L", a.years)];
    r.extend(with.iter().map(|c| opt(c.total.self_effect_fuel_l)));
    t.row(r);
    t.print(out)?;
    writeln!(out)
}

fn print_years(out: &mut Out, title: &str, years: &[Year], total: &Figures) -> Result<()> {
    writeln!(out, "{title}: road (ESAL of the buses, IRI)")?;
    let mut t = Table::new(&[
        "year",
        "bus passes",
        "ESAL, MESAL",
        "IRI, m/km",
        "dIRI, m/km",
    ]);
    let road_row = |label: String, f: &Figures| {
        vec![
            label,
            format!("{:.0}", f.bus_passes),
            ranged(&f.esal_mesal),
            ranged(&f.iri_m_km),
            ranged(&f.delta_iri_m_km),
        ]
    };
    for y in years {
        t.row(road_row(y.year.to_string(), &y.figures));
    }
    t.row(road_row("total".into(), total));
    t.print(out)?;
    writeln!(
        out,
        "{title}: fuel and CO2 (road-mediated, all traffic; self-effect on the buses apart)"
    )?;
    let mut t = Table::new(&[
        "year",
        "dfuel, L",
        "dfuel, %",
        "dCO2, kg",
        "dCO2, t",
        "self-effect, L",
        "self CO2, kg",
    ]);
    let fuel_row = |label: String, f: &Figures| {
        vec![
            label,
            ranged(&f.delta_fuel_l),
            ranged(&f.delta_fuel_pct),
            ranged(&f.delta_co2_kg),
            ranged(&f.delta_co2_t),
            opt(f.self_effect_fuel_l),
            opt(f.self_effect_co2_kg),
        ]
    };
    for y in years {
        t.row(fuel_row(y.year.to_string(), &y.figures));
    }
    t.row(fuel_row("total".into(), total));
    t.print(out)?;
    writeln!(out)
}

fn print_summary(
    out: &mut Out,
    a: &Assessment,
    candidate: &str,
    reference: &str,
    f: &Figures,
) -> Result<()> {
    writeln!(
        out,
        "in total over {} years, \"{candidate}\" - \"{reference}\", per {} km of lane:",
        a.years, a.section_length_km
    )?;
    let mut t = Table::new(&["", "central", "lower", "upper", ""]);
    let mut row = |label: &str, r: &Range, unit: &str| {
        t.row(vec![
            label.to_string(),
            sig(r.central),
            sig(r.lower),
            sig(r.upper),
            unit.to_string(),
        ]);
    };
    row("ESAL of the buses", &f.esal_mesal, "MESAL");
    row("dIRI at the end", &f.delta_iri_m_km, "m/km");
    row("road-mediated dfuel", &f.delta_fuel_l, "L");
    row("road-mediated dfuel", &f.delta_fuel_pct, "%");
    row("road-mediated dCO2", &f.delta_co2_kg, "kg");
    row("road-mediated dCO2", &f.delta_co2_t, "t");
    t.print(out)?;
    match (f.self_effect_fuel_l, f.self_effect_co2_kg) {
        (Some(l), Some(kg)) => writeln!(
            out,
            "  self-effect on the buses (their own dampers and tyres): {} L, {} kg = {} t CO2",
            sig(l),
            sig(kg),
            sig(kg / 1e3)
        )?,
        _ => writeln!(
            out,
            "  self-effect on the buses: not known (a case with given loads has no simulated dissipation)"
        )?,
    }
    if f.delta_fuel_l.lower < 0.0 && f.delta_fuel_l.upper > 0.0 {
        writeln!(
            out,
            "  the road-mediated difference changes sign between its bounds: its sign is not known"
        )?;
    }
    writeln!(out)
}

fn print_settings(out: &mut Out, settings: &[Setting]) -> Result<()> {
    let mut t = Table::new(&["key", "value", "unit", "source"]);
    for s in settings {
        t.row(vec![
            s.key.clone(),
            s.value.clone(),
            s.unit.clone(),
            s.source.clone(),
        ]);
    }
    t.print_aligned(out, &[0, 2, 3])
}

/// `busdyn assess --defaults`: every key with a default, its value, unit and source.
pub fn print_defaults(out: &mut Out, defaults: &[Setting]) -> Result<()> {
    writeln!(
        out,
        "busdyn assess: the defaults of a scenario (required, with no default: {}, and at least one [[cases]])",
        REQUIRED.join(", ")
    )?;
    let mut t = Table::new(&["key", "default", "unit", "source"]);
    for s in defaults {
        t.row(vec![
            s.key.clone(),
            s.value.clone(),
            s.unit.clone(),
            s.source.clone(),
        ]);
    }
    t.print_aligned(out, &[0, 2, 3])
}
