//! The `busdyn` binary end to end: defaults run with no files, outputs are written, and every
//! bad input exits non-zero with a message naming the value, the place and what is allowed,
//! leaving existing output files untouched.

use super::common::*;

#[test]
fn simulate_runs_on_embedded_defaults_and_writes_csv() {
    let out = tmp("nominal.csv");
    let o = busdyn(&["simulate", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("synthetic stand-in"), "{s}");
    assert!(s.contains("64104.5") && s.contains("108547.6"), "{s}");
    let csv = std::fs::read_to_string(&out).unwrap();
    // The first line says where the numbers came from; readers skip `#` lines.
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .starts_with("# busdyn simulate: default road (synthetic stand-in")
    );
    let header = csv.lines().nth(1).unwrap();
    for col in [
        "t_s",
        "acc_driver_m_s2",
        "tyre_load_front_n",
        "tyre_load_rear_n",
        "contact_force_driver_seat_n",
        "susp_deflection_front_m",
    ] {
        assert!(
            header.split(',').any(|h| h == col),
            "missing {col} in {header}"
        );
    }
    assert_eq!(csv.lines().count(), 7003);
}

#[test]
fn params_prints_the_effective_parameters() {
    let o = busdyn(&["params"]);
    assert!(o.status.success());
    assert!(stdout(&o).contains("c_fa  = 350000.0"), "{}", stdout(&o));
}

#[test]
fn bad_run_options_are_reported() {
    assert_fails(&["simulate", "--speed", "-5"], &["speed", "-5"]);
    assert_fails(
        &["simulate", "--solver", "euler"],
        &["solver = euler", "rk4, dopri5, exact"],
    );
    assert_fails(&["simulate", "--dt", "0"], &["dt"]);
    assert_fails(
        &["simulate", "--duration", "0.0015"],
        &["whole number of steps"],
    );
    assert_fails(&["simulate", "--initial", "rest"], &["zero or equilibrium"]);
    assert_fails(
        &["simulate", "--duration", "60"],
        &["road profile too short", "m long"],
    );
    assert_fails(&["simulate", "--class", "Q"], &["A, B, C"]);
    assert_fails(
        &["simulate", "--bandpass", "3"],
        &["--bandpass", "SHORT,LONG"],
    );
    assert_fails(
        &["simulate", "--length", "nan"],
        &["length", "only together with a synthetic road"],
    );
    assert_fails(
        &["simulate", "--bump-at", "60"],
        &["bump position", "bump height"],
    );
    assert_fails(
        &["simulate", "--front-start", "0"],
        &["front-wheel start", "at least 5.650 m"],
    );
}

#[test]
fn bad_files_are_reported_with_file_and_line() {
    let road = tmp("bad_road.csv");
    std::fs::write(&road, "distance_m,elevation_m\n0,0\n1,oops\n").unwrap();
    let r = road.to_str().unwrap();
    assert_fails(&["simulate", "--road", r], &[&format!("{r}:3:"), "oops"]);
    let params = tmp("bad.toml");
    std::fs::write(&params, "preset = \"ik301\"\nc_fz = 1.0\n").unwrap();
    let p = params.to_str().unwrap();
    assert_fails(&["simulate", "--params", p], &[&format!("{p}:2:"), "c_fz"]);
    assert_fails(
        &["simulate", "--road", "/no/such/road.csv"],
        &["cannot read", "/no/such/road.csv"],
    );
}

#[test]
fn a_failed_run_leaves_an_existing_output_untouched() {
    let out = tmp("keep.csv");
    std::fs::write(&out, "precious").unwrap();
    let o = busdyn(&["simulate", "--speed", "0", "--out", out.to_str().unwrap()]);
    assert!(!o.status.success());
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious");
    let o = busdyn(&["simulate", "--out", "/no/such/dir/x.csv"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("does not exist"), "{}", stderr(&o));
}

#[test]
fn a_run_whose_comfort_cannot_be_computed_keeps_everything_else() {
    // 200 Hz is below the Wk filter's 250 Hz minimum: the run and its road load are fine, its
    // comfort metrics cannot be computed. The histories and road-load figures are written, the
    // command succeeds with a warning naming what was skipped, and the JSON marks it null.
    let out = tmp("coarse.csv");
    let json = tmp("coarse.json");
    let o = busdyn(&[
        "simulate",
        "--dt",
        "0.005",
        "--out",
        out.to_str().unwrap(),
        "--metrics-json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("warning: skipped: ISO 2631-1 comfort"), "{s}");
    assert!(s.contains("250 Hz"), "{s}");
    assert!(s.contains("DLC = std(Z)/Z_st"), "{s}");
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), 1403);
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(j["metrics"]["comfort"].is_null(), "{j}");
    assert!(j["metrics"]["front_axle_load"]["dlc"].as_f64().unwrap() > 0.0);
    // A run shorter than the wheelbase delay has no spatial damage factor, and says so.
    let o = busdyn(&["simulate", "--speed", "10", "--duration", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("spatial damage factor unavailable"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn road_subcommand_writes_a_profile_that_simulate_reads_back() {
    let road = tmp("classB.csv");
    let o = busdyn(&[
        "road",
        "generate",
        "--class",
        "B",
        "--seed",
        "3",
        "--length",
        "300",
        "--out",
        road.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = busdyn(&["simulate", "--road", road.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn sweep_prints_the_papers_tables_and_writes_rows_and_plots() {
    let out = tmp("sweep.csv");
    let plots = tmp("plots");
    let o = busdyn(&[
        "sweep",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--plot",
        plots.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    for needle in [
        "Table 4",
        "Table 6",
        "Table 7",
        "Fig. 9 grid",
        "Fig. 13b grid",
        "synthetic stand-in",
        "0.418",
    ] {
        assert!(s.contains(needle), "'{needle}' missing:\n{s}");
    }
    let csv = std::fs::read_to_string(&out).unwrap();
    assert_eq!(csv.lines().count(), 27);
    assert!(csv.lines().next().unwrap().contains("synthetic stand-in"));
    let header = csv.lines().nth(1).unwrap();
    assert!(
        header.starts_with(
            "case,stiffness_pct,damping_pct,c_fa_n_m,c_ra_n_m,b_fa_n_s_m,b_ra_n_s_m,aw_m_s2"
        ),
        "{header}"
    );
    for stem in ["aw", "dlc_front", "dlc_rear", "cf_front", "cf_rear"] {
        for ext in ["svg", "png"] {
            let f = plots.join(format!("{stem}.{ext}"));
            assert!(
                std::fs::metadata(&f)
                    .map(|m| m.len() > 1000)
                    .unwrap_or(false),
                "{}",
                f.display()
            );
        }
    }
}

#[test]
fn sweep_results_do_not_depend_on_the_thread_count() {
    let a = tmp("t1.csv");
    let b = tmp("t2.csv");
    for (t, f) in [("1", &a), ("2", &b)] {
        let o = busdyn(&[
            "sweep",
            "--threads",
            t,
            "--vary",
            "stiffness=-50:50:3",
            "--vary",
            "speed_kmh=60,90",
            "--out",
            f.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

// Each replicate is an ordinary sweep on one of the printed seeds: the summary columns are the
// sample mean, the sample standard deviation and mean ± t·s/√n with t(0.975, 2 dof) = 4.303
// (Student's t table, e.g. NIST/SEMATECH e-Handbook 1.3.6.7.2), recomputed here from three
// plain `sweep --seed S` runs.
#[test]
fn replicated_sweeps_summarise_the_plain_sweeps_of_their_seeds_and_map_them() {
    let common = [
        "--class",
        "B",
        "--vary",
        "stiffness=-20,20",
        "--vary",
        "damping=-20,0,20",
        "--duration",
        "2",
    ];
    let rep = tmp("replicates.csv");
    let maps = tmp("replicate-maps");
    let mut args = vec!["sweep", "--replicates", "3", "--threads", "2"];
    args.extend(common);
    args.extend([
        "--out",
        rep.to_str().unwrap(),
        "--plot",
        maps.to_str().unwrap(),
    ]);
    let o = busdyn(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("Student t = 4.303, 2 dof"), "{s}");
    assert!(
        s.contains("Fig. 9 grid - a_w [m/s²], mean ± 95 % half-width"),
        "{s}"
    );
    let seeds: Vec<String> = s
        .lines()
        .find_map(|l| l.split("; seeds ").nth(1))
        .expect("the seeds line")
        .split(" (")
        .next()
        .unwrap()
        .split(", ")
        .map(String::from)
        .collect();
    assert_eq!(seeds.len(), 3, "{s}");
    assert_eq!(seeds[0], "1", "replicate 0 is the road's own seed");

    let plain: Vec<_> = seeds
        .iter()
        .map(|seed| {
            let f = tmp(&format!("plain-{seed}.csv"));
            let mut args = vec!["sweep", "--seed", seed.as_str()];
            args.extend(common);
            args.extend(["--out", f.to_str().unwrap()]);
            let o = busdyn(&args);
            assert!(o.status.success(), "{}", stderr(&o));
            csv_columns(&f)
        })
        .collect();
    let (sh, sc) = csv_columns(&rep);
    let column = |name: &str| col(&sh, &sc, name);
    for metric in ["aw_m_s2", "dlc_front", "cf_rear"] {
        let mean = column(&format!("{metric}_mean"));
        let std = column(&format!("{metric}_std"));
        let lo = column(&format!("{metric}_ci95_lo"));
        let hi = column(&format!("{metric}_ci95_hi"));
        assert_eq!(mean.len(), 6);
        for k in 0..6 {
            let x: Vec<f64> = plain.iter().map(|(h, c)| col(h, c, metric)[k]).collect();
            let m = x.iter().sum::<f64>() / 3.0;
            let sd = (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / 2.0).sqrt();
            let h = 4.303 * sd / 3f64.sqrt();
            let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * b.abs().max(1e-12);
            assert!(
                close(mean[k], m, 1e-12),
                "{metric}[{k}]: {} vs {m}",
                mean[k]
            );
            assert!(close(std[k], sd, 1e-9), "{metric}[{k}]: {} vs {sd}", std[k]);
            // 4.303 is the table's rounding of 4.302653.
            assert!(
                close(hi[k] - m, h, 1e-4) && close(m - lo[k], h, 1e-4),
                "{metric}[{k}]"
            );
        }
    }
    for stem in ["aw", "dlc_front", "dlc_rear", "cf_front", "cf_rear"] {
        let f = maps.join(format!("{stem}_replicates.svg"));
        let svg = std::fs::read_to_string(&f).unwrap_or_default();
        assert!(
            svg.contains("mean of 3 road realisations"),
            "{}",
            f.display()
        );
        assert!(maps.join(format!("{stem}_replicates.png")).exists());
    }

    // The same numbers on one thread.
    let one = tmp("replicates-1.csv");
    let mut args = vec!["sweep", "--replicates", "3", "--threads", "1"];
    args.extend(common);
    args.extend(["--out", one.to_str().unwrap()]);
    assert!(busdyn(&args).status.success());
    assert_eq!(std::fs::read(&rep).unwrap(), std::fs::read(&one).unwrap());

    // A measured road has one realisation; a seed axis would fight the replicates.
    let road = tmp("replicate-road.csv");
    assert!(
        busdyn(&["road", "generate", "--out", road.to_str().unwrap()])
            .status
            .success()
    );
    assert_fails(
        &[
            "sweep",
            "--replicates",
            "3",
            "--road",
            road.to_str().unwrap(),
        ],
        &["measured", "synthetic road"],
    );
    assert_fails(
        &["sweep", "--replicates", "3", "--vary", "seed=1,2"],
        &["seed", "drop the seed axis"],
    );
    assert_fails(&["sweep", "--replicates", "1"], &["--replicates", "2 to"]);
}

// A grid larger than one chunk (busdyn_core::defaults::SWEEP_CHUNK_CASES = 4096 cases) streams
// its rows into --out: one header, every case once and in order, each row the same numbers as
// a one-case sweep of its own stiffness and damping; the paper's tables (lines through nominal)
// and the heat maps still come out, from what the sweep kept.
#[test]
fn a_grid_larger_than_a_chunk_streams_its_rows_and_keeps_its_tables_and_maps() {
    let big = tmp("streamed.csv");
    let maps = tmp("streamed-maps");
    let o = busdyn(&[
        "sweep",
        "--steps",
        "71",
        "--duration",
        "1",
        "--threads",
        "2",
        "--out",
        big.to_str().unwrap(),
        "--plot",
        maps.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(
        s.contains("5041 cases") && s.contains("wrote 5041 rows"),
        "{s}"
    );
    let text = std::fs::read_to_string(&big).unwrap();
    let lines: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(lines.len(), 5042);
    assert_eq!(text.lines().filter(|l| l.starts_with("case,")).count(), 1);
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let rows: Vec<Vec<&str>> = lines[1..].iter().map(|l| l.split(',').collect()).collect();
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[0].parse::<f64>().unwrap(), k as f64);
    }
    let (si, di, aw) = (col("stiffness_pct"), col("damping_pct"), col("aw_m_s2"));
    let pct = |r: &Vec<&str>, j: usize| r[j].parse::<f64>().unwrap();
    // First chunk, last chunk, and the line through nominal damping at -50 % stiffness.
    let probe = |r: &Vec<&str>| pct(r, di) == 0.0 && pct(r, si) == -50.0;
    let nominal_line = rows.iter().find(|r| probe(r)).expect("(-50 %, 0 %)");
    for r in [&rows[1], &rows[4500], nominal_line] {
        let one = tmp("one-case.csv");
        let (sv, dv) = (format!("{}", pct(r, si)), format!("{}", pct(r, di)));
        let o = busdyn(&[
            "sweep",
            "--vary",
            &format!("stiffness={sv}"),
            "--vary",
            &format!("damping={dv}"),
            "--duration",
            "1",
            "--out",
            one.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let t = std::fs::read_to_string(&one).unwrap();
        let single: Vec<&str> = t.lines().filter(|l| !l.starts_with('#')).collect();
        assert_eq!(single[0], lines[0]);
        let v: Vec<&str> = single[1].split(',').collect();
        assert_eq!(v[1..], r[1..], "case {}", r[0]);
    }
    // Table 4's first row is the -50 % stiffness case at nominal damping.
    let expect = format!("{:.3}", nominal_line[aw].parse::<f64>().unwrap());
    let row = s
        .lines()
        .skip_while(|l| !l.starts_with("Table 4"))
        .find(|l| l.trim_start().starts_with("-50.0%"))
        .expect("Table 4 row");
    assert!(row.contains(&expect), "{row} vs {expect}");
    for stem in ["aw", "dlc_front", "dlc_rear", "cf_front", "cf_rear"] {
        assert!(maps.join(format!("{stem}.svg")).exists(), "{stem}");
    }
}

#[test]
fn bad_sweeps_are_reported() {
    assert_fails(
        &["sweep", "--threads", "0"],
        &["--threads", "from 1 to 1024"],
    );
    assert_fails(
        &["sweep", "--threads", "30000", "--steps", "2"],
        &["threads", "from 1 to 1024"],
    );
    assert_fails(
        &[
            "sweep",
            "--vary",
            "stiffness=10",
            "--vary",
            "stiffness=-20,20",
        ],
        &["change different things"],
    );
    assert_fails(
        &["sweep", "--seed", "5"],
        &["seed", "only together with a synthetic road"],
    );
    assert_fails(
        &["sweep", "--vary", "stifness=-50,50"],
        &["stifness", "stiffness", "c_fa", "speed_kmh"],
    );
    assert_fails(&["sweep", "--vary", "damping=-50:50:0"], &["empty range"]);
    assert_fails(
        &["sweep", "--vary", "stiffness=-120,0"],
        &["-120", "positive"],
    );
    assert_fails(
        &["sweep", "--vary", "b_fa=abs:-1,1"],
        &["b_fa", "zero or a positive"],
    );
    assert_fails(&["sweep", "--steps", "1"], &["--steps", "from 2 to 1000"]);
}

#[test]
fn metrics_weights_a_column_of_a_record() {
    let rec = tmp("record.csv");
    let o = busdyn(&["simulate", "--out", rec.to_str().unwrap()]);
    assert!(o.status.success());
    let sim = stdout(&o);
    let json = tmp("m.json");
    let o = busdyn(&[
        "metrics",
        rec.to_str().unwrap(),
        "--column",
        "acc_driver_m_s2",
        "--metrics-json",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    // The same a_w as simulate printed (the CSV holds round-trip floats), inferred fs 1000 Hz.
    let aw_line = |t: &str| {
        t.lines()
            .find(|l| l.contains("a_w (time domain)"))
            .unwrap()
            .split_whitespace()
            .nth(3)
            .unwrap()
            .to_string()
    };
    assert_eq!(aw_line(&s), aw_line(&sim));
    assert!(s.contains("1000 Hz"), "{s}");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(j["aw"].as_f64().unwrap() > 0.0);
}

#[test]
fn bad_metric_inputs_are_reported() {
    let rec = tmp("short.csv");
    std::fs::write(&rec, "t_s,a\n0,1\n0.001,2\n").unwrap();
    let r = rec.to_str().unwrap();
    assert_fails(
        &["metrics", r, "--column", "b"],
        &["no column `b`", "t_s, a"],
    );
    assert_fails(&["metrics", r, "--column", "a"], &["samples"]);
    assert_fails(
        &["metrics", r, "--column", "a", "--weighting", "Wz"],
        &["Wz", "Wk"],
    );
    let bad = tmp("bad.csv");
    std::fs::write(&bad, "a\n1\nx\n").unwrap();
    assert_fails(
        &[
            "metrics",
            bad.to_str().unwrap(),
            "--column",
            "a",
            "--fs",
            "100",
        ],
        &[":3:", "`x` is not a number"],
    );
    let nofs = tmp("nofs.csv");
    std::fs::write(&nofs, "a\n1\n2\n").unwrap();
    assert_fails(
        &["metrics", nofs.to_str().unwrap(), "--column", "a"],
        &["--fs"],
    );
}
