//! The whole study in one self-contained HTML file (`busdyn report`, `busdyn.report`): the
//! nominal run, the sweep with the paper's tables beside busdyn's, every figure, the frequency
//! domain and the fuel/CO2 assessment of the example scenario. Inline SVG and CSS only: no
//! scripts, no external references, so it opens offline and prints on A4.

use std::fmt::Write;

use busdyn_core::assess::{Assessment, Range, Scenario, assess};
use busdyn_core::freq::modal::ModalAnalysis;
use busdyn_core::freq::spectral::SpectralResult;
use busdyn_core::freq::{SpectralRoad, evaluate, modes};
use busdyn_core::metrics::stats::SignalStats;
use busdyn_core::params::PARAMS;
use busdyn_core::road::{Road, RoadClass, RoadInfo};
use busdyn_core::run_metrics::RunMetrics;
use busdyn_core::sweep::{Axis, PaperGrid, Sweep, SweepControl, SweepResult, SweepSpec, heat_maps};
use busdyn_core::{BusParams, Result, RunConfig, Simulation, paper, simulate};

use crate::HeatMaps;
use crate::figures::NamedFigure;
use crate::html::{self, escape, table};

/// What the report studies: the sweep's options (vehicle, road, run, grid, threads).
#[derive(Debug, Clone)]
pub struct Study {
    /// The base vehicle (the nominal case).
    pub params: BusParams,
    /// The road.
    pub road: Road,
    /// The run of every case.
    pub run: RunConfig,
    /// The sweep's grid (the paper's study: `sweep::paper_axes(5)`).
    pub axes: Vec<Axis>,
    /// Worker threads of the sweep.
    pub threads: usize,
}

/// Where the report came from, printed at its top.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    /// The command line (or Python call) that made it.
    pub command_line: String,
    /// When, `YYYY-MM-DD HH:MM UTC`.
    pub date_utc: String,
}

impl Provenance {
    /// `command_line`, made now.
    pub fn now(command_line: impl Into<String>) -> Self {
        let secs = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        Self {
            command_line: command_line.into(),
            date_utc: html::utc_date(secs),
        }
    }
}

/// A built report: the page and what it holds (for the caller's summary and for tests).
#[derive(Debug, Clone)]
pub struct StudyReport {
    /// The HTML5 document.
    pub html: String,
    /// Stems of the embedded figures, in page order.
    pub figures: Vec<String>,
    /// Ids of the tables, in page order.
    pub tables: Vec<String>,
    /// Cases of the sweep.
    pub sweep_cases: usize,
    /// The nominal run's ISO 2631-1 and validity warnings, and the assessment's.
    pub warnings: Vec<String>,
}

/// The page being written.
struct Page {
    body: String,
    figures: Vec<String>,
    tables: Vec<String>,
    toc: Vec<(String, String)>,
}

impl Page {
    fn section(&mut self, id: &str, title: &str) {
        self.toc.push((id.to_string(), title.to_string()));
        let _ = writeln!(
            self.body,
            "<section id=\"{}\">\n<h2>{}</h2>",
            escape(id),
            escape(title)
        );
    }
    fn end(&mut self) {
        self.body.push_str("</section>\n");
    }
    fn p(&mut self, text: &str) {
        let _ = writeln!(self.body, "<p>{}</p>", escape(text));
    }
    fn note(&mut self, text: &str) {
        let _ = writeln!(self.body, "<p class=\"note\">{}</p>", escape(text));
    }
    fn h3(&mut self, text: &str) {
        let _ = writeln!(self.body, "<h3>{}</h3>", escape(text));
    }
    fn table(&mut self, id: &str, caption: &str, head: &[&str], rows: &[Vec<String>]) {
        self.tables.push(id.to_string());
        self.body.push_str(&table(id, caption, head, rows));
    }
    fn figure(&mut self, f: &NamedFigure) {
        self.figures.push(f.stem.clone());
        self.body.push_str(&html::figure(f));
    }
    fn warnings(&mut self, w: &[String]) {
        for x in w {
            let _ = writeln!(self.body, "<p class=\"warning\">warning: {}</p>", escape(x));
        }
    }
}

fn f(v: f64, d: usize) -> String {
    if v.is_finite() {
        format!("{v:.d$}").replace('-', "\u{2212}")
    } else {
        "n/a".into()
    }
}

fn range(r: &Range, d: usize) -> String {
    format!("{} [{}, {}]", f(r.central, d), f(r.lower, d), f(r.upper, d))
}

/// Build the report of `study`. The sweep honours `control` (progress, Ctrl-C); the overlays
/// stop on the same cancel flag.
///
/// Errors: whatever the core refuses (parameters, road, run, grid), named as the core names it.
pub fn build_report(
    study: &Study,
    prov: &Provenance,
    control: SweepControl,
) -> Result<StudyReport> {
    let road_label = study.road.describe();
    let profile = &*study.road.profile;
    let sim = simulate(&study.params.into(), profile, &study.run)?;
    let metrics = RunMetrics::of_response(&sim.model, &sim.run, &sim.response)?;
    let info = RoadInfo::of(profile, None)?;
    let spec = SweepSpec {
        vehicle: study.params.into(),
        road: study.road.sweep_source(),
        run: study.run,
        axes: study.axes.clone(),
    };
    let result = Sweep::new(&spec)
        .threads(study.threads)
        .control(control)
        .run()?;
    let run_figs = crate::run_figures(&sim, &road_label)?;
    let road_fig = crate::road_figure(profile)?;
    let maps = crate::heat_maps(&result, &road_label)?;
    let overlays = crate::sweep_overlays(&spec, &result, &road_label, control.cancel)?;
    let modal = modes(&study.params)?;
    let spectral = match study.road.recipe.as_ref() {
        Some(r) => Some(evaluate(
            &study.params,
            &SpectralRoad::from_spec(r),
            study.run.speed_kmh,
        )?),
        None => None,
    };
    let scenario = Scenario::example();
    let assessment = assess(&scenario)?;

    let mut page = Page {
        body: String::new(),
        figures: Vec::new(),
        tables: Vec::new(),
        toc: Vec::new(),
    };
    let version = env!("CARGO_PKG_VERSION");

    provenance_section(&mut page, study, prov, version, &road_label, &sim, &result);
    vehicle_section(&mut page, study, &sim);
    road_section(&mut page, &road_fig, &info);
    let run_warnings = nominal_run_section(&mut page, &metrics, &run_figs);
    study_section(&mut page, &result, &maps, &overlays);
    frequency_section(&mut page, &modal, spectral.as_ref(), &info, &metrics);
    assessment_section(&mut page, &scenario, &assessment);

    let mut warnings = run_warnings;
    warnings.extend(assessment.warnings.iter().cloned());
    let html = assemble(&page, version, &road_label, prov);
    Ok(StudyReport {
        html,
        figures: page.figures,
        tables: page.tables,
        sweep_cases: result.cases.len(),
        warnings,
    })
}

/// The provenance table: version, command, date, road, run and sweep settings.
fn provenance_section(
    page: &mut Page,
    study: &Study,
    prov: &Provenance,
    version: &str,
    road_label: &str,
    sim: &Simulation,
    result: &SweepResult,
) {
    page.section("provenance", "Run settings and provenance");
    let r = &study.run;
    let grid: Vec<String> = study
        .axes
        .iter()
        .map(|a| {
            let v: Vec<String> = (0..a.len()).map(|i| a.value_label(i)).collect();
            format!("{} = {}", a.column_name(), v.join(", "))
        })
        .collect();
    page.table(
        "provenance-table",
        "Provenance",
        &["item", "value"],
        &[
            vec!["busdyn version".into(), version.into()],
            vec!["command".into(), prov.command_line.clone()],
            vec!["date".into(), prov.date_utc.clone()],
            vec!["road".into(), road_label.to_string()],
            vec!["speed".into(), format!("{} km/h", r.speed_kmh)],
            vec![
                "duration, step".into(),
                format!(
                    "{} s, dt {} s ({} samples)",
                    r.duration_s,
                    r.dt_s,
                    r.n_samples()
                ),
            ],
            vec!["solver".into(), sim.solver_used().to_string()],
            vec!["initial state".into(), r.initial.name().into()],
            vec!["sweep grid".into(), grid.join("; ")],
            vec![
                "sweep".into(),
                format!(
                    "{} cases on {} thread(s)",
                    result.cases.len(),
                    study.threads.min(result.cases.len().max(1))
                ),
            ],
        ],
    );
    page.note(
        "Published values are those of Sekulić et al., Thermal Science 25(3A) 2021. The paper drove \
         the model over a measured road that is not published; busdyn's default road is a \
         synthetic stand-in, so the paper's columns are context, not targets.",
    );
    page.end();
}

/// The vehicle's parameters in the paper's Table 1 order and its static tyre loads.
fn vehicle_section(page: &mut Page, study: &Study, sim: &Simulation) {
    page.section("vehicle", "Vehicle parameters");
    let rows: Vec<Vec<String>> = PARAMS
        .iter()
        .map(|p| {
            vec![
                p.name.to_string(),
                study
                    .params
                    .get(p.name)
                    .map_or("n/a".into(), |v| format!("{v}")),
                p.unit.to_string(),
                p.description.to_string(),
            ]
        })
        .collect();
    page.table(
        "vehicle-parameters",
        "Vehicle parameters (the paper's Table 1 order)",
        &["parameter", "value", "unit", "meaning"],
        &rows,
    );
    let st = sim.model.static_loads;
    page.p(&format!(
        "Static tyre loads: front {} N, rear {} N.",
        f(st[0], 1),
        f(st[1], 1)
    ));
    page.end();
}

/// The road's figure and summary (IRI, ISO 8608 class).
fn road_section(page: &mut Page, road_fig: &NamedFigure, info: &RoadInfo) {
    page.section("road", "Road");
    page.figure(road_fig);
    let opt = |v: Option<f64>, d: usize| v.map_or("n/a".to_string(), |x| f(x, d));
    page.table(
        "road-info",
        "Road summary (IRI by the quarter-car of ASTM E1926; ISO 8608 class from the fitted Gd(n0))",
        &["figure", "value"],
        &[
            vec!["description".into(), info.description.clone()],
            vec!["length, m".into(), f(info.length_m, 2)],
            vec!["points, spacing m".into(), format!("{}, {}", info.points, f(info.spacing_m, 4))],
            vec!["tracks".into(), info.tracks.to_string()],
            vec!["IRI, m/km".into(), opt(info.iri_m_km, 3)],
            vec!["fitted Gd(n0), m³".into(), opt(info.gd_n0_m3.map(|g| g * 1e6), 3) + " ×10⁻⁶"],
            vec!["fitted waviness w".into(), opt(info.waviness, 2)],
            vec!["ISO 8608 class (fitted w)".into(), class_text(info.iso8608_class)],
            vec!["ISO 8608 class (w = 2)".into(), class_text(info.iso8608_class_w2)],
            vec!["elevation r.m.s., mm".into(), f(info.elevation_m.rms * 1e3, 3)],
        ],
    );
    for n in &info.notes {
        page.note(n);
    }
    page.end();
}

/// The nominal run: Table 3, comfort and road load, its warnings and figures; returns the
/// warnings.
fn nominal_run_section(
    page: &mut Page,
    metrics: &RunMetrics,
    run_figs: &[NamedFigure],
) -> Vec<String> {
    page.section("nominal-run", "Nominal run");
    let cols: [&SignalStats; 3] = [
        &metrics.driver_acceleration,
        &metrics.front_axle_acceleration,
        &metrics.rear_axle_acceleration,
    ];
    let rows: Vec<Vec<String>> = SignalStats::TABLE3_ROWS
        .iter()
        .map(|(n, g)| {
            let mut row = vec![n.to_string()];
            row.extend(cols.iter().map(|s| f(g(s), 4)));
            row
        })
        .collect();
    page.table(
        "table3",
        "Table 3 — statistics of the vertical accelerations, m/s² (dispersion in (m/s²)²)",
        &["statistic", "driver", "front axle", "rear axle"],
        &rows,
    );
    let mut rows = Vec::new();
    match &metrics.comfort {
        Some(c) => {
            rows.push(vec![
                format!("a_w ({}, time domain), m/s²", c.weighting),
                f(c.aw, 4),
            ]);
            rows.push(vec![
                "comfort (ISO 2631-1 Annex C)".into(),
                c.comfort_label.to_string(),
            ]);
            rows.push(vec!["a_w (frequency domain), m/s²".into(), f(c.aw_freq, 4)]);
            rows.push(vec!["VDV, m/s^1.75".into(), f(c.vdv, 4)]);
            rows.push(vec!["MTVV (1 s), m/s²".into(), f(c.mtvv, 4)]);
            rows.push(vec![
                "crest factor (weighted)".into(),
                c.crest_factor.map_or("n/a".into(), |v| f(v, 3)),
            ]);
        }
        None => rows.push(vec![
            "comfort".into(),
            "not computed for this run (see the warnings)".into(),
        ]),
    }
    let (lf, lr) = (&metrics.front_axle_load, &metrics.rear_axle_load);
    rows.push(vec![
        "DLC front / rear".into(),
        format!("{} / {}", f(lf.dlc, 4), f(lr.dlc, 4)),
    ]);
    rows.push(vec![
        "CF front / rear".into(),
        format!("{} / {}", f(lf.crest_factor, 4), f(lr.crest_factor, 4)),
    ]);
    rows.push(vec![
        "min tyre load front / rear, N".into(),
        format!("{} / {}", f(lf.min_n, 0), f(lr.min_n, 0)),
    ]);
    rows.push(vec![
        "min seat contact force, N".into(),
        f(metrics.seat_contact_min_n, 1),
    ]);
    page.table(
        "comfort",
        "Ride comfort of the driver (ISO 2631-1) and road load per axle",
        &["metric", "value"],
        &rows,
    );
    let run_warnings = metrics.warnings();
    page.h3("ISO 2631-1 and validity warnings");
    if run_warnings.is_empty() {
        page.p("None: the basic evaluation method of ISO 2631-1 suffices and every tyre and the driver stay in contact.");
    } else {
        page.warnings(&run_warnings);
    }
    for fig in run_figs {
        page.figure(fig);
    }
    page.end();
    run_warnings
}

/// The sweep: the paper's tables, the response surfaces and the overlays through nominal.
fn study_section(page: &mut Page, result: &SweepResult, maps: &HeatMaps, overlays: &[NamedFigure]) {
    page.section("study", "Stiffness and damping study");
    page.p(&format!(
        "{} cases; the paper's tables are the one-at-a-time lines through nominal of the grid.",
        result.cases.len()
    ));
    match PaperGrid::of(result) {
        Some(g) => paper_tables(page, &g),
        None => page.note("The grid is not the paper's stiffness × damping study: Tables 4, 6 and 7 are left out."),
    }
    page.h3("Response surfaces");
    match maps.skipped {
        Some(why) => page.note(why),
        None => {
            for m in &maps.figures {
                page.figure(m);
            }
        }
    }
    if !overlays.is_empty() {
        page.h3("One-at-a-time overlays");
        for o in overlays {
            page.figure(o);
        }
    }
    page.end();
}

/// Modes, the EU road-friendly criteria and the spectral route beside the nominal run.
fn frequency_section(
    page: &mut Page,
    modal: &ModalAnalysis,
    spectral: Option<&SpectralResult>,
    info: &RoadInfo,
    metrics: &RunMetrics,
) {
    let (lf, lr) = (&metrics.front_axle_load, &metrics.rear_axle_load);
    page.section("frequency-domain", "Frequency domain");
    let rows: Vec<Vec<String>> = modal
        .modes
        .iter()
        .map(|m| {
            vec![
                m.dominant_dof.clone(),
                f(m.natural_hz, 3),
                f(m.damped_hz, 3),
                f(m.damping_ratio, 3),
            ]
        })
        .collect();
    page.table(
        "modes",
        "Modes of the linear model (eigenvalues of the state matrix)",
        &[
            "dominant DoF",
            "natural f, Hz",
            "damped f, Hz",
            "damping ratio ζ",
        ],
        &rows,
    );
    let rf = &modal.road_friendly;
    let yes = |b: bool| if b { "yes" } else { "no" }.to_string();
    page.table(
        "road-friendly",
        "EU road-friendly suspension criteria (Directive 96/53/EC, Annex II)",
        &["criterion", "value", "limit", "met"],
        &[
            vec![
                "body bounce frequency, Hz".into(),
                f(rf.body_bounce_hz, 3),
                format!("≤ {}", f(rf.max_frequency_hz, 2)),
                yes(rf.frequency_ok),
            ],
            vec![
                "body bounce damping ratio".into(),
                f(rf.body_bounce_damping_ratio, 3),
                format!("≥ {}", f(rf.min_damping_ratio, 2)),
                yes(rf.damping_ok),
            ],
            vec![
                "road friendly".into(),
                String::new(),
                String::new(),
                yes(rf.road_friendly),
            ],
        ],
    );
    match spectral {
        Some(s) => page.table(
            "spectral",
            "Spectral route: the road's stationary ISO 8608 spectrum through the model's frequency responses",
            &["metric", "spectral", "time domain (nominal run)"],
            &[
                vec!["ISO 8608 class of Gd(n0)".into(), s.iso8608_class.to_string(), class_text(info.iso8608_class)],
                vec!["a_w, m/s²".into(), f(s.aw_m_s2, 4), metrics.comfort.as_ref().map_or("n/a".into(), |c| f(c.aw, 4))],
                vec!["comfort".into(), s.comfort.to_string(), metrics.comfort.as_ref().map_or("n/a".into(), |c| c.comfort_label.to_string())],
                vec!["DLC front".into(), f(s.dlc_front, 4), f(lf.dlc, 4)],
                vec!["DLC rear".into(), f(s.dlc_rear, 4), f(lr.dlc, 4)],
            ],
        ),
        None => page.note(
            "The spectral route needs a synthetic road's ISO 8608 spectrum; this road is a fixed profile, so it is left out.",
        ),
    }
    if spectral.is_some() {
        page.note(
            "The spectral values describe the stationary road spectrum only: a bump or other \
             transient in the time-domain road is not part of it.",
        );
    }
    page.end();
}

/// The fuel/CO2 assessment of the example scenario: its cases and their differences.
fn assessment_section(page: &mut Page, scenario: &Scenario, assessment: &Assessment) {
    page.section("assessment", "Fuel and CO2 assessment (example scenario)");
    page.p(&format!(
        "{}: {} case(s), {} years at {} km/h, per {} km of lane; road: {}; reference case: {}. Ranged figures are central [lower, upper].",
        scenario.source(),
        assessment.cases.len(),
        assessment.years,
        assessment.speed_kmh,
        assessment.section_length_km,
        assessment.road,
        assessment.reference
    ));
    let rows: Vec<Vec<String>> = assessment
        .cases
        .iter()
        .map(|c| {
            vec![
                c.name.clone(),
                c.aw_m_s2.map_or("n/a".into(), |v| f(v, 3)),
                range(&c.total.esal_mesal, 4),
                range(&c.total.iri_m_km, 3),
                range(&c.total.delta_fuel_l, 0),
                range(&c.total.delta_co2_t, 2),
            ]
        })
        .collect();
    page.table(
        "assessment-cases",
        "Cases over the whole period",
        &[
            "case",
            "a_w m/s²",
            "ESAL, million",
            "IRI at the end, m/km",
            "Δfuel, L",
            "ΔCO2, t",
        ],
        &rows,
    );
    let rows: Vec<Vec<String>> = assessment
        .differences
        .iter()
        .map(|d| {
            vec![
                format!("{} − {}", d.candidate, d.reference),
                range(&d.total.delta_iri_m_km, 4),
                range(&d.total.delta_fuel_l, 0),
                range(&d.total.delta_co2_t, 3),
            ]
        })
        .collect();
    page.table(
        "assessment-differences",
        "The suspension's effect: each case against the reference",
        &["difference", "ΔIRI, m/km", "Δfuel, L", "ΔCO2, t"],
        &rows,
    );
    page.warnings(&assessment.warnings);
    page.end();
}

/// An ISO 8608 class, or n/a.
fn class_text(c: Option<RoadClass>) -> String {
    c.map_or("n/a".to_string(), |c| c.to_string())
}
/// Tables 4, 6 and 7: busdyn's one-at-a-time lines, the paper's values beside them when the
/// grid is the paper's.
fn paper_tables(page: &mut Page, g: &PaperGrid) {
    let Some(sl) = g.slices() else {
        page.note("The grid has no nominal (0 %) point: Tables 4, 6 and 7 are left out.");
        return;
    };
    let is_paper = g.is_paper();
    let pv = |v: f64| if is_paper { f(v, 3) } else { "n/a".into() };
    let mut rows = Vec::new();
    let table4 = [paper::TABLE4_AW_STIFFNESS, paper::TABLE4_AW_DAMPING];
    for s in &sl {
        for (k, (v, m)) in s.values.iter().zip(&s.cases).enumerate() {
            let (aw, label) = m.comfort.as_ref().map_or((f64::NAN, "n/a".into()), |c| {
                (c.aw, c.comfort_label.to_string())
            });
            let p = if is_paper {
                table4[s.paper_index][k]
            } else {
                f64::NAN
            };
            rows.push(vec![
                s.name.to_string(),
                format!("{} %", f(*v, 1)),
                f(aw, 3),
                label,
                pv(p),
            ]);
        }
    }
    page.table(
        "table4",
        "Table 4 — weighted r.m.s. driver acceleration a_w (Wk) and ISO 2631-1 comfort",
        &[
            "varied",
            "change",
            "a_w m/s² (busdyn)",
            "comfort (busdyn)",
            "a_w m/s² (paper)",
        ],
        &rows,
    );
    type Pair = fn(&RunMetrics) -> [f64; 2];
    type Published = [[[f64; 5]; 2]; 2];
    let tables: [(&str, &str, Pair, Published); 2] = [
        (
            "table6",
            "Table 6 — dynamic load coefficient DLC = std(Z)/Z_st",
            |m| [m.front_axle_load.dlc, m.rear_axle_load.dlc],
            [paper::TABLE6_DLC_STIFFNESS, paper::TABLE6_DLC_DAMPING],
        ),
        (
            "table7",
            "Table 7 — crest factor CF = max(Z)/Z_st",
            |m| {
                [
                    m.front_axle_load.crest_factor,
                    m.rear_axle_load.crest_factor,
                ]
            },
            [paper::TABLE7_CF_STIFFNESS, paper::TABLE7_CF_DAMPING],
        ),
    ];
    for (id, title, get, published) in tables {
        let mut rows = Vec::new();
        for s in &sl {
            for (k, (v, m)) in s.values.iter().zip(&s.cases).enumerate() {
                let [front, rear] = get(m);
                let p = &published[s.paper_index];
                let (pf, pr) = if is_paper {
                    (p[0][k], p[1][k])
                } else {
                    (f64::NAN, f64::NAN)
                };
                rows.push(vec![
                    s.name.to_string(),
                    format!("{} %", f(*v, 1)),
                    f(front, 4),
                    f(rear, 4),
                    pv(pf),
                    pv(pr),
                ]);
            }
        }
        page.table(
            id,
            title,
            &[
                "varied",
                "change",
                "front (busdyn)",
                "rear (busdyn)",
                "front (paper)",
                "rear (paper)",
            ],
            &rows,
        );
    }
    // The full grids of the mapped metrics, when small enough to read.
    if g.stiffness.len() <= 11 && g.damping.len() <= 11 {
        for metric in heat_maps() {
            let z = g.surface(metric.get);
            let head_owned: Vec<String> = std::iter::once("stiffness \\ damping".to_string())
                .chain(g.damping.iter().map(|d| format!("{} %", f(*d, 1))))
                .collect();
            let head: Vec<&str> = head_owned.iter().map(String::as_str).collect();
            let rows: Vec<Vec<String>> = g
                .stiffness
                .iter()
                .zip(&z)
                .map(|(s, row)| {
                    std::iter::once(format!("{} %", f(*s, 1)))
                        .chain(row.iter().map(|v| f(*v, metric.decimals)))
                        .collect()
                })
                .collect();
            let fig = metric.paper_figure.unwrap_or("grid");
            page.table(
                &format!("grid-{}", metric.column),
                &format!("{fig} grid — {}", metric.axis_label),
                &head,
                &rows,
            );
        }
    }
}

fn assemble(page: &Page, version: &str, road: &str, prov: &Provenance) -> String {
    let mut s = String::new();
    s.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    s.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    let _ = writeln!(
        s,
        "<meta name=\"generator\" content=\"busdyn {}\">",
        escape(version)
    );
    let _ = writeln!(s, "<title>busdyn study report — {}</title>", escape(road));
    let _ = writeln!(s, "<style>{}</style>\n</head>\n<body>", html::STYLE);
    let _ = writeln!(
        s,
        "<header>\n<h1>busdyn study report</h1>\n<p>Bus suspension, ride comfort (ISO 2631-1) and dynamic road loads after Sekulić et al. (2021). busdyn {}, {}.</p>\n</header>",
        escape(version),
        escape(&prov.date_utc)
    );
    s.push_str("<nav>\n<ol>\n");
    for (id, title) in &page.toc {
        let _ = writeln!(
            s,
            "<li><a href=\"#{}\">{}</a></li>",
            escape(id),
            escape(title)
        );
    }
    s.push_str("</ol>\n</nav>\n<main>\n");
    s.push_str(&page.body);
    s.push_str("</main>\n<footer>\n<p class=\"note\">Made by busdyn ");
    s.push_str(&escape(version));
    s.push_str(": every number from busdyn-core; figures drawn by busdyn-plot. One file: inline SVG and CSS, no scripts, no external references.</p>\n</footer>\n</body>\n</html>\n");
    s
}
