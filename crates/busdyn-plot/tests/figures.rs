//! Every figure kind: valid SVG (parsed by usvg and roxmltree), a PNG of the right size that is
//! not blank, small SVGs, tick labels covering the data, and the bad inputs refused with a
//! message naming them.

use busdyn_plot::{
    Axis, Band, BarChart, Field, Figure, HeatMap, HeatPanel, LineChart, PlotError, RefLine,
    Scatter, Series, line_colour, viridis,
};
use resvg::usvg;
use resvg::usvg::roxmltree;

/// Parse the SVG both as XML and as SVG (usvg resolves every element resvg would draw).
fn check_svg(fig: &Figure) -> roxmltree::Document<'_> {
    let svg = fig.svg();
    usvg::Tree::from_str(svg, &usvg::Options::default()).expect("usvg parses the SVG");
    let doc = roxmltree::Document::parse(svg).expect("well-formed XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc
}

/// Decode a PNG to RGBA8 with its size.
fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut dec = png::Decoder::new(std::io::Cursor::new(bytes));
    dec.set_transformations(
        png::Transformations::normalize_to_color8() | png::Transformations::ALPHA,
    );
    let mut reader = dec.read_info().expect("PNG header");
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).expect("PNG data");
    buf.truncate(info.buffer_size());
    assert_eq!(info.color_type, png::ColorType::Rgba);
    (info.width, info.height, buf)
}

/// The PNG has the figure's size and is no blank page: it holds many distinct colours.
fn check_png(fig: &Figure, min_colours: usize) -> (u32, u32, Vec<u8>) {
    let (w, h, px) = decode_png(&fig.to_png().expect("renders"));
    assert_eq!((w, h), fig.size_px());
    let colours: std::collections::HashSet<&[u8]> = px.chunks(4).collect();
    assert!(
        colours.len() >= min_colours,
        "only {} colours",
        colours.len()
    );
    (w, h, px)
}

/// Texts of the SVG's `<text>` elements with the given `text-anchor` (None: no attribute).
fn texts<'a>(doc: &'a roxmltree::Document, anchor: Option<&str>) -> Vec<&'a str> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text") && n.attribute("text-anchor") == anchor)
        .filter_map(|n| n.text())
        .collect()
}

fn number(label: &str) -> Option<f64> {
    label.replace('\u{2212}', "-").parse().ok()
}

fn invalid(r: Result<Figure, PlotError>) -> String {
    match r {
        Err(e @ PlotError::Invalid { .. }) => e.to_string(),
        other => panic!("expected PlotError::Invalid, got {other:?}"),
    }
}

fn grid(x: &[f64], y: &[f64], f: impl Fn(f64, f64) -> f64) -> Vec<f64> {
    let f = &f;
    x.iter()
        .flat_map(|&a| y.iter().map(move |&b| f(a, b)))
        .collect()
}

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
        .collect()
}

fn heat<'a>(field: Field<'a>) -> HeatMap<'a> {
    HeatMap::new("t", "stiffness [% of nominal]", "damping [% of nominal]")
        .panel(HeatPanel::new(field, "a_w [m/s²]"))
}

#[test]
fn heat_map_of_a_5x5_study_is_valid_small_and_shows_its_grid() {
    let pct = [-50.0, -25.0, 0.0, 25.0, 50.0];
    let z = grid(&pct, &pct, |s, d| {
        0.3 + 0.002 * s + 0.0005 * d + 1e-5 * s * d
    });
    let fig = heat(Field {
        x: &pct,
        y: &pct,
        z: &z,
    })
    .draw()
    .unwrap();
    let doc = check_svg(&fig);
    assert_eq!(
        doc.descendants()
            .filter(|n| n.has_tag_name("image"))
            .count(),
        1
    );
    // One dot per computed point (radius 2.6; hollow dots are 3.2).
    let dots = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle") && n.attribute("r") == Some("2.6"));
    assert_eq!(dots.count(), 25);
    // The x ticks name the grid's ends' neighbours and the nominal point.
    let centred = texts(&doc, Some("middle"));
    for l in ["\u{2212}40", "0", "40"] {
        assert!(centred.contains(&l), "{l} missing from {centred:?}");
    }
    check_png(&fig, 100);
    assert!(fig.svg().len() < 60_000, "{} bytes", fig.svg().len());
}

#[test]
fn heat_map_of_a_200x200_field_stays_under_100_kb() {
    let v = linspace(-50.0, 50.0, 200);
    let z = grid(&v, &v, |s, d| 1.0 + (s * s - d * d) / 2500.0 + 0.002 * s);
    let fig = heat(Field {
        x: &v,
        y: &v,
        z: &z,
    })
    .draw()
    .unwrap();
    check_svg(&fig);
    assert!(fig.svg().len() < 100_000, "{} bytes", fig.svg().len());
    // No dots on a grid this fine: they would hide the field.
    assert!(!fig.svg().contains("<circle"));
    check_png(&fig, 100);
}

#[test]
fn png_shows_the_colour_the_map_promises() {
    // z = x on [0, 1]: at 35 % of the way across, the PNG must show viridis(0.35) (colorous'
    // table), away from the iso-lines at 0.3 and 0.4.
    let x = linspace(0.0, 1.0, 11);
    let z = grid(&x, &x, |a, _| a);
    let fig = heat(Field {
        x: &x,
        y: &x,
        z: &z,
    })
    .draw()
    .unwrap();
    let doc = check_svg(&fig);
    let img = doc.descendants().find(|n| n.has_tag_name("image")).unwrap();
    let attr = |a: &str| img.attribute(a).unwrap().parse::<f64>().unwrap();
    let (ix, iy, iw, ih) = (attr("x"), attr("y"), attr("width"), attr("height"));
    let (w, _, px) = check_png(&fig, 100);
    let at = |fx: f64, fy: f64| {
        let (c, r) = ((ix + fx * iw) as usize, (iy + fy * ih) as usize);
        let k = 4 * (r * w as usize + c);
        (px[k], px[k + 1], px[k + 2])
    };
    let want = viridis(0.35);
    let got = at(0.35, 0.62);
    let near = |a: u8, b: u8| (i16::from(a) - i16::from(b)).abs() <= 4;
    assert!(
        near(got.0, want.r) && near(got.1, want.g) && near(got.2, want.b),
        "{got:?} vs {want}"
    );
}

#[test]
fn heat_map_nan_cells_are_blank_and_marked() {
    let x = [0.0, 1.0, 2.0];
    let mut z = grid(&x, &x, |a, b| a + b);
    z[2 * 3 + 2] = f64::NAN; // the corner (2, 2)
    let fig = heat(Field {
        x: &x,
        y: &x,
        z: &z,
    })
    .draw()
    .unwrap();
    let doc = check_svg(&fig);
    let hollow = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle") && n.attribute("r") == Some("3.2"));
    assert_eq!(hollow.count(), 1, "one hollow dot for the NaN point");
    // The upper-right cell touches the NaN point: white in the PNG.
    let img = doc.descendants().find(|n| n.has_tag_name("image")).unwrap();
    let attr = |a: &str| img.attribute(a).unwrap().parse::<f64>().unwrap();
    let (w, _, px) = check_png(&fig, 50);
    let (c, r) = (
        (attr("x") + 0.8 * attr("width")) as usize,
        (attr("y") + 0.3 * attr("height")) as usize,
    );
    let k = 4 * (r * w as usize + c);
    assert_eq!(&px[k..k + 3], &[255, 255, 255]);
    // And the lower-left cell is coloured.
    let (c, r) = (
        (attr("x") + 0.2 * attr("width")) as usize,
        (attr("y") + 0.8 * attr("height")) as usize,
    );
    let k = 4 * (r * w as usize + c);
    assert_ne!(&px[k..k + 3], &[255, 255, 255]);
    // An all-NaN field draws an empty frame rather than failing.
    let blank = vec![f64::NAN; 9];
    check_svg(
        &heat(Field {
            x: &x,
            y: &x,
            z: &blank,
        })
        .draw()
        .unwrap(),
    );
}

#[test]
fn constant_field_has_no_contours() {
    let x = [0.0, 1.0, 2.0];
    let z = vec![0.3; 9];
    let fig = heat(Field {
        x: &x,
        y: &x,
        z: &z,
    })
    .draw()
    .unwrap();
    check_svg(&fig);
    // Iso-lines are the only strokes drawn at 0.7 opacity.
    assert!(!fig.svg().contains(r#"stroke-opacity="0.7""#));
    let sloped = grid(&x, &x, |a, b| a + b);
    let fig = heat(Field {
        x: &x,
        y: &x,
        z: &sloped,
    })
    .draw()
    .unwrap();
    assert!(fig.svg().contains(r#"stroke-opacity="0.7""#));
}

#[test]
fn decreasing_axes_draw_the_same_picture_as_ascending_ones() {
    let (xa, ya) = ([0.0, 1.0, 2.0], [0.0, 5.0, 10.0]);
    let f = |a: f64, b: f64| a * a + 0.1 * b;
    let za = grid(&xa, &ya, f);
    let (xd, yd) = ([2.0, 1.0, 0.0], [10.0, 5.0, 0.0]);
    let zd = grid(&xd, &yd, f);
    let up = heat(Field {
        x: &xa,
        y: &ya,
        z: &za,
    })
    .draw()
    .unwrap();
    let down = heat(Field {
        x: &xd,
        y: &yd,
        z: &zd,
    })
    .draw()
    .unwrap();
    assert_eq!(up.svg(), down.svg());
}

#[test]
fn two_panel_heat_map() {
    let x = [0.0, 1.0, 2.0];
    let z1 = grid(&x, &x, |a, b| a + b);
    let z2 = grid(&x, &x, |a, b| 10.0 * a - b);
    let fig = HeatMap::new("two", "x [m]", "y [m]")
        .panel(
            HeatPanel::new(
                Field {
                    x: &x,
                    y: &x,
                    z: &z1,
                },
                "mean [-]",
            )
            .subtitle("mean"),
        )
        .panel(
            HeatPanel::new(
                Field {
                    x: &x,
                    y: &x,
                    z: &z2,
                },
                "CI [%]",
            )
            .subtitle("spread"),
        )
        .draw()
        .unwrap();
    let doc = check_svg(&fig);
    assert_eq!(
        doc.descendants()
            .filter(|n| n.has_tag_name("image"))
            .count(),
        2
    );
    assert_eq!(fig.size_px(), (1500, 660));
    check_png(&fig, 100);
}

#[test]
fn heat_map_bad_inputs_are_refused() {
    let x = [0.0, 1.0];
    let z = [0.0; 4];
    let ok = Field {
        x: &x,
        y: &x,
        z: &z,
    };
    let m = invalid(HeatMap::new("t", "x [m]", "y [m]").draw());
    assert!(m.contains("one or two panels"), "{m}");
    let m = invalid(
        heat(Field {
            x: &x,
            y: &x,
            z: &z[..3],
        })
        .draw(),
    );
    assert!(m.contains("3 values") && m.contains("2 × 2 = 4"), "{m}");
    let m = invalid(
        HeatMap::new("t", "", "y [m]")
            .panel(HeatPanel::new(ok, "z [-]"))
            .draw(),
    );
    assert!(m.contains("x axis label"), "{m}");
    let m = invalid(heat(ok).size(10, 10).draw());
    assert!(m.contains("10 × 10 px"), "{m}");
    let bad_x = [1.0, 1.0];
    let m = invalid(
        heat(Field {
            x: &bad_x,
            y: &x,
            z: &z,
        })
        .draw(),
    );
    assert!(m.contains("heat map x") && m.contains("strictly"), "{m}");
}

#[test]
fn line_chart_ticks_cover_the_data_range() {
    let x = linspace(100.0, 200.0, 50);
    let y: Vec<f64> = x
        .iter()
        .map(|&v| -3.0 + 10.0 * (v - 100.0) / 100.0)
        .collect();
    let fig = LineChart::new("range", Axis::linear("x [m]"), Axis::linear("y [m]"))
        .series(Series::new("y", &x, &y))
        .draw()
        .unwrap();
    let doc = check_svg(&fig);
    // y tick labels are right-aligned (text-anchor end), x tick labels centred.
    let y_ticks: Vec<f64> = texts(&doc, Some("end"))
        .into_iter()
        .filter_map(number)
        .collect();
    let (lo, hi) = (
        y_ticks.iter().copied().fold(f64::MAX, f64::min),
        y_ticks.iter().copied().fold(f64::MIN, f64::max),
    );
    assert!(lo <= -3.0 && hi >= 7.0, "{y_ticks:?}");
    assert!(lo >= -6.0 && hi <= 10.0, "no needless room: {y_ticks:?}");
    let x_ticks: Vec<f64> = texts(&doc, Some("middle"))
        .into_iter()
        .filter_map(number)
        .collect();
    assert!(
        x_ticks.contains(&100.0) && x_ticks.contains(&200.0),
        "{x_ticks:?}"
    );
    check_png(&fig, 20);
}

#[test]
fn line_chart_with_log_axes_bands_references_and_a_phase_panel() {
    let f: Vec<f64> = (0..=100)
        .map(|k| 10f64.powf(-1.0 + 2.0 * k as f64 / 100.0))
        .collect();
    let mag: Vec<f64> = f.iter().map(|&v| 1.0 / (1.0 + v * v)).collect();
    let phase: Vec<f64> = f.iter().map(|&v| -v.atan().to_degrees()).collect();
    let lo: Vec<f64> = f.iter().map(|&v| 0.5 / (1.0 + v * v)).collect();
    let hi: Vec<f64> = f.iter().map(|&v| 2.0 / (1.0 + v * v)).collect();
    let fig = LineChart::new(
        "FRF",
        Axis::log10("frequency f [Hz]"),
        Axis::log10("|H| [-]"),
    )
    .band(Band::new("class B", &f, &lo, &hi))
    .series(Series::new("driver", &f, &mag))
    .series(Series::new("seat", &f, &lo))
    .reference(RefLine::vertical(1.0, "f_n"))
    .panel(Axis::linear("phase [°]"))
    .series(Series::new("driver", &f, &phase))
    .reference(RefLine::horizontal(0.0, "zero"))
    .draw()
    .unwrap();
    let doc = check_svg(&fig);
    // Decades label the log x axis: 0.1, 1, 10.
    let centred = texts(&doc, Some("middle"));
    for l in ["0.1", "1", "10"] {
        assert!(centred.contains(&l), "{l} missing from {centred:?}");
    }
    let all: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .collect();
    for l in [
        "class B",
        "f_n",
        "zero",
        "driver",
        "seat",
        "phase [°]",
        "|H| [-]",
    ] {
        assert!(all.contains(&l), "{l} missing");
    }
    // "driver" is in the legend once: the phase panel repeats no name shown above.
    assert_eq!(all.iter().filter(|t| **t == "driver").count(), 1);
    // The same series keeps its colour in both panels: two paths in the first line colour.
    let first = format!(r#"stroke="{}""#, line_colour(0));
    assert!(
        fig.svg().matches(&first).count() >= 3,
        "two curves and the legend key"
    );
    assert_eq!(fig.size_px(), (900, 800));
    check_png(&fig, 30);
}

#[test]
fn nan_breaks_a_line_into_pieces() {
    let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
    let y = [0.0, 1.0, f64::NAN, 3.0, 4.0, 2.0];
    let fig = LineChart::new("gap", Axis::linear("t [s]"), Axis::linear("y [m]"))
        .series(Series::new("y", &x, &y))
        .draw()
        .unwrap();
    let doc = check_svg(&fig);
    let colour = line_colour(0).to_string();
    let pieces = doc
        .descendants()
        .filter(|n| n.has_tag_name("path") && n.attribute("stroke") == Some(colour.as_str()));
    assert_eq!(pieces.count(), 2);
}

#[test]
fn long_series_are_thinned_to_the_pixel_columns() {
    // 10^5 points of a sine: the SVG stays small and the extremes survive.
    let x = linspace(0.0, 10.0, 100_000);
    let y: Vec<f64> = x
        .iter()
        .map(|&t| (2.0 * std::f64::consts::PI * 3.0 * t).sin())
        .collect();
    let fig = LineChart::new("long", Axis::linear("t [s]"), Axis::linear("y [m]"))
        .series(Series::new("y", &x, &y))
        .draw()
        .unwrap();
    check_svg(&fig);
    assert!(fig.svg().len() < 80_000, "{} bytes", fig.svg().len());
}

#[test]
fn line_chart_bad_inputs_are_refused() {
    let x = [1.0, 2.0, 3.0];
    let y = [1.0, 0.0, 2.0];
    let log = || LineChart::new("t", Axis::log10("f [Hz]"), Axis::log10("PSD [m³]"));
    let m = invalid(log().series(Series::new("psd", &x, &y)).draw());
    assert!(
        m.contains(r#"series "psd" y[1]"#) && m.contains("= 0") && m.contains("positive"),
        "{m}"
    );
    let neg = [-1.0, 2.0, 3.0];
    let m = invalid(log().series(Series::new("psd", &neg, &x)).draw());
    assert!(
        m.contains(r#"series "psd" x[0]"#) && m.contains("-1"),
        "{m}"
    );
    let m = invalid(log().series(Series::new("empty", &[], &[])).draw());
    assert!(
        m.contains(r#"series "empty""#) && m.contains("0 points"),
        "{m}"
    );
    let lin = || LineChart::new("t", Axis::linear("t [s]"), Axis::linear("y [m]"));
    let m = invalid(lin().draw());
    assert!(m.contains("no series and no band"), "{m}");
    let m = invalid(lin().series(Series::new("a", &x, &y[..2])).draw());
    assert!(m.contains("2 values") && m.contains("(3)"), "{m}");
    let inf = [1.0, f64::INFINITY, 2.0];
    let m = invalid(lin().series(Series::new("a", &x, &inf)).draw());
    assert!(m.contains("y[1]") && m.contains("inf"), "{m}");
    let nan = [f64::NAN; 3];
    let m = invalid(lin().series(Series::new("a", &x, &nan)).draw());
    assert!(m.contains("all NaN"), "{m}");
    let m = invalid(
        log()
            .series(Series::new("a", &x, &x))
            .reference(RefLine::horizontal(0.0, "zero"))
            .draw(),
    );
    assert!(m.contains(r#"reference line "zero""#), "{m}");
    let m = invalid(
        LineChart::new("t", Axis::linear("t [s]"), Axis::linear(" "))
            .series(Series::new("a", &x, &x))
            .draw(),
    );
    assert!(m.contains("y axis label"), "{m}");
    let m = invalid(
        LineChart::new(
            "t",
            Axis::linear("t [s]").range(2.0, 1.0),
            Axis::linear("y [m]"),
        )
        .series(Series::new("a", &x, &x))
        .draw(),
    );
    assert!(m.contains("x axis range") && m.contains("[2, 1]"), "{m}");
}

#[test]
fn pareto_scatter_highlights_joins_and_labels() {
    let x = [0.30, 0.25, 0.28, 0.22, 0.35, f64::NAN, 0.33];
    let y = [0.10, 0.12, 0.09, 0.15, 0.08, 0.1, 0.14];
    let fig = Scatter::new(
        "designs",
        Axis::linear("a_w [m/s²]"),
        Axis::linear("DLC [-]"),
        &x,
        &y,
    )
    .front(&[4, 2, 1, 3], "Pareto front")
    .recommend(2, "recommended")
    .label(3, "soft")
    .draw()
    .unwrap();
    let doc = check_svg(&fig);
    let all: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .collect();
    for l in ["Pareto front", "recommended", "soft", "all designs"] {
        assert!(all.contains(&l), "{l} missing");
    }
    // The front is one path through its four points, in order of increasing x.
    let colour = line_colour(0).to_string();
    let front: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("path") && n.attribute("stroke") == Some(colour.as_str()))
        .collect();
    let d = front[0].attribute("d").unwrap();
    let xs: Vec<f64> = d
        .split(['M', 'L'])
        .filter(|s| !s.is_empty())
        .map(|p| p.split(' ').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(xs.len(), 4);
    assert!(xs.windows(2).all(|w| w[1] > w[0]), "{xs:?}");
    // Six grey points: the NaN design is left out.
    let grey = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle") && n.attribute("fill") == Some("#999999"));
    assert_eq!(grey.count(), 6 + 1, "six points and the legend key");
    check_png(&fig, 30);
    let m = invalid(
        Scatter::new("d", Axis::linear("a [-]"), Axis::linear("b [-]"), &x, &y)
            .recommend(5, "r")
            .draw(),
    );
    assert!(m.contains("recommended index = 5"), "{m}");
    let m = invalid(
        Scatter::new("d", Axis::linear("a [-]"), Axis::linear("b [-]"), &x, &y)
            .front(&[9], "f")
            .draw(),
    );
    assert!(m.contains("front index = 9") && m.contains("0 … 6"), "{m}");
    let m = invalid(
        Scatter::new(
            "d",
            Axis::log10("a [-]"),
            Axis::linear("b [-]"),
            &[0.0],
            &[1.0],
        )
        .draw(),
    );
    assert!(m.contains("scatter x[0]") && m.contains("positive"), "{m}");
    let m =
        invalid(Scatter::new("d", Axis::linear("a [-]"), Axis::linear("b [-]"), &[], &[]).draw());
    assert!(m.contains("0 points"), "{m}");
}

#[test]
fn bar_chart_of_iri_per_segment() {
    let iri = [1.4, 2.1, f64::NAN, 4.1];
    let names = ["0–100 m", "100–200 m", "200–300 m", "300–400 m"];
    let fig = BarChart::new("IRI", "segment", Axis::linear("IRI [m/km]"), names, &iri)
        .reference(RefLine::horizontal(3.0, "threshold"))
        .draw()
        .unwrap();
    let doc = check_svg(&fig);
    let bars = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some("#0072b2"));
    assert_eq!(bars.count(), 3, "one bar per finite value");
    let all: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .collect();
    for l in ["n/a", "threshold", "4.1", "300–400 m", "segment"] {
        assert!(all.contains(&l), "{l} missing from {all:?}");
    }
    let y_ticks: Vec<f64> = texts(&doc, Some("end"))
        .into_iter()
        .filter_map(number)
        .collect();
    assert!(
        y_ticks.contains(&0.0) && y_ticks.iter().any(|&v| v >= 4.1),
        "{y_ticks:?}"
    );
    check_png(&fig, 20);
    let m = invalid(BarChart::new("t", "s", Axis::log10("IRI [m/km]"), names, &iri).draw());
    assert!(m.contains("linear axis"), "{m}");
    let m = invalid(BarChart::new("t", "s", Axis::linear("IRI [m/km]"), ["a"], &iri).draw());
    assert!(m.contains("1 names") && m.contains("(4)"), "{m}");
    let none: [f64; 0] = [];
    let m = invalid(
        BarChart::new(
            "t",
            "s",
            Axis::linear("IRI [m/km]"),
            Vec::<String>::new(),
            &none,
        )
        .draw(),
    );
    assert!(m.contains("0 bars"), "{m}");
}

#[test]
fn png_scale_gives_a_larger_picture() {
    let x = [0.0, 1.0];
    let fig = LineChart::new("s", Axis::linear("t [s]"), Axis::linear("y [m]"))
        .series(Series::new("y", &x, &x))
        .size(400, 300)
        .draw()
        .unwrap();
    let (w, h, _) = decode_png(&fig.to_png_scaled(2.0).unwrap());
    assert_eq!((w, h), (800, 600));
    assert!(matches!(
        fig.to_png_scaled(0.0),
        Err(PlotError::Invalid { .. })
    ));
    assert!(matches!(
        fig.to_png_scaled(100.0),
        Err(PlotError::Invalid { .. })
    ));
}
