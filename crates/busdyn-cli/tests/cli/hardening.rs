//! The command line against a hostile world: readers that stop early, full devices, endless
//! inputs, requests larger than the machine, Ctrl-C, outputs that collide or are symlinks, and
//! values that are too long or of the wrong form. Each class is fixed at its root; these tests
//! hold the examples that exposed it and more of the same kind.

use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use super::common::*;

fn tmpdir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

/// Run `args` with standard output a pipe whose reader takes `keep` bytes and then goes away.
fn with_early_reader(args: &[&str], keep: usize) -> Output {
    let mut child = bin()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdout = child.stdout.take().unwrap();
    let mut buf = vec![0u8; keep];
    if keep > 0 {
        let _ = stdout.read_exact(&mut buf);
    }
    drop(stdout);
    child.wait_with_output().unwrap()
}

#[test]
fn a_reader_that_stops_early_ends_the_command_quietly() {
    // `busdyn road generate | head -1` and the like, for every command that prints.
    for args in [
        vec!["road", "generate"],
        vec!["road", "generate", "--class", "C", "--length", "2000"],
        vec!["road", "info", "--segment", "10"],
        vec!["road", "psd"],
        vec!["simulate"],
        vec!["sweep", "--threads", "2", "--steps", "3"],
        vec!["params"],
        vec!["--help"],
        vec!["sweep", "--help"],
    ] {
        for keep in [0, 20] {
            let o = with_early_reader(&args, keep);
            let err = text(&o.stderr);
            assert!(!err.contains("panicked"), "{args:?}: {err}");
            assert!(!err.contains("Broken pipe"), "{args:?}: {err}");
            assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
        }
    }
}

#[test]
fn files_asked_for_are_written_although_the_reader_went_away() {
    let d = tmpdir();
    let g = d.path().join("g.csv");
    let plots = d.path().join("plots");
    let o = with_early_reader(
        &[
            "sweep",
            "--threads",
            "2",
            "--steps",
            "3",
            "--out",
            g.to_str().unwrap(),
            "--plot",
            plots.to_str().unwrap(),
        ],
        0,
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(std::fs::read_to_string(&g).unwrap().lines().count(), 11);
    assert!(plots.join("aw.svg").is_file());
    let (out, json, psd) = (
        d.path().join("s.csv"),
        d.path().join("s.json"),
        d.path().join("p.csv"),
    );
    let o = with_early_reader(
        &[
            "simulate",
            "--out",
            out.to_str().unwrap(),
            "--metrics-json",
            json.to_str().unwrap(),
            "--psd",
            psd.to_str().unwrap(),
        ],
        10,
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    for f in [&out, &json, &psd] {
        assert!(std::fs::metadata(f).unwrap().len() > 100, "{}", f.display());
    }
    let r = d.path().join("r.csv");
    let o = with_early_reader(&["road", "generate", "--out", r.to_str().unwrap()], 0);
    assert_eq!(o.status.code(), Some(0));
    assert!(r.is_file());
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_device_is_a_clean_error() {
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    for args in [vec!["road", "generate"], vec!["params"], vec!["simulate"]] {
        let o = bin().args(&args).stdout(full()).output().unwrap();
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("standard output"), "{args:?}: {err}");
        assert!(err.contains("No space left"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    for flag in ["--out", "--psd", "--metrics-json"] {
        let o = busdyn(&["simulate", flag, "/dev/full"]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag}: {err}");
        assert!(
            err.contains("/dev/full") && err.contains("No space left"),
            "{err}"
        );
    }
}

#[test]
fn requests_beyond_the_machine_are_refused_before_allocating() {
    // 2·10^8 samples of 46 columns is 74 GB: refused with the limit and another way to do it.
    let o = busdyn(&["simulate", "--dt", "1e-8", "--duration", "1.99"]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("time histories") && err.contains("GB needed"),
        "{err}"
    );
    assert!(err.contains("a sweep"), "{err}");
    // Hours of RK4 substeps.
    let o = busdyn(&["simulate", "--solver", "rk4", "--substeps", "4000000000"]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("RK4 steps"), "{err}");
    // Grids too large: per axis, and in all.
    for args in [
        vec!["sweep", "--steps", "100000000000"],
        vec!["sweep", "--steps", "1001"],
        vec![
            "sweep",
            "--vary",
            "stiffness=-50:50:100000",
            "--vary",
            "damping=-50:50:100000",
        ],
    ] {
        let start = Instant::now();
        let o = busdyn(&args);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            !err.contains("panicked") && !err.contains("memory allocation"),
            "{err}"
        );
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "{args:?} took too long"
        );
    }
}

#[test]
fn endless_and_special_inputs_are_refused() {
    for (args, needle) in [
        (
            vec!["simulate", "--road", "/dev/zero"],
            "not a regular file",
        ),
        (
            vec!["simulate", "--params", "/dev/urandom"],
            "not a regular file",
        ),
        (vec!["metrics", "/dev/zero"], "not a regular file"),
        (vec!["simulate", "--road", "/tmp"], "is a folder"),
    ] {
        let o = busdyn(&args);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[cfg(unix)]
#[test]
fn writes_go_through_symlinks_keep_permissions_and_refuse_collisions() {
    use std::os::unix::fs::PermissionsExt;
    let d = tmpdir();
    let real = d.path().join("real.csv");
    std::fs::write(&real, "old").unwrap();
    std::fs::set_permissions(&real, std::fs::Permissions::from_mode(0o600)).unwrap();
    let link = d.path().join("link.csv");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let o = busdyn(&["road", "generate", "--out", link.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(&real)
            .unwrap()
            .contains("distance_m")
    );
    assert_eq!(
        std::fs::metadata(&real).unwrap().permissions().mode() & 0o777,
        0o600
    );
    // Character devices are written into, not replaced.
    let o = busdyn(&["simulate", "--out", "/dev/null", "--psd", "/dev/null"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    // Two outputs on one file would lose the first.
    let a = d.path().join("a.csv");
    let o = busdyn(&[
        "simulate",
        "--out",
        a.to_str().unwrap(),
        "--psd",
        d.path().join(".").join("a.csv").to_str().unwrap(),
    ]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--out and --psd"), "{err}");
    assert!(!a.exists());
    // And no temporary file is ever left behind.
    let o = busdyn(&["simulate", "--speed", "500", "--out", a.to_str().unwrap()]);
    assert!(!o.status.success());
    let names: Vec<String> = std::fs::read_dir(d.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.contains("busdyn-tmp")), "{names:?}");
}

#[cfg(unix)]
#[test]
fn ctrl_c_stops_a_sweep_cleanly() {
    let d = tmpdir();
    let out = d.path().join("big.csv");
    let child = bin()
        .args([
            "sweep",
            "--threads",
            "2",
            "--steps",
            "300",
            "--out",
            out.to_str().unwrap(),
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let started = Instant::now();
    let ok = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok);
    let o = child.wait_with_output().unwrap();
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    assert!(started.elapsed() < Duration::from_secs(10), "slow to stop");
    assert!(!out.exists(), "a partial result must not be written");
    let left: Vec<PathBuf> = std::fs::read_dir(d.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn values_reach_busdyns_own_checks_and_are_quoted_short() {
    let d = tmpdir();
    let rec = d.path().join("rec.csv");
    std::fs::write(&rec, "a\n1\n2\n3\n").unwrap();
    let r = rec.to_str().unwrap();
    let huge = "9".repeat(300);
    let blob = "x".repeat(100_000); // near the largest single argument Linux passes
    for (args, needles) in [
        // A negative number after a flag is a value, checked by busdyn.
        (
            vec!["metrics", r, "--column", "a", "--fs", "-5"],
            vec!["fs", "-5"],
        ),
        (
            vec!["simulate", "--speed", "-80"],
            vec!["speed (km/h) = -80"],
        ),
        (vec!["simulate", "--bump-height", "-0.05"], vec![]),
        // Long numbers in scientific notation, never their 300 digits.
        (vec!["simulate", "--speed", &huge], vec!["1e300"]),
        (
            vec!["simulate", "--class", "A", "--seed", &huge],
            vec!["--seed", "1e300", "9007199254740991"],
        ),
        (
            vec!["sweep", "--threads", &huge],
            vec!["--threads", "1e300"],
        ),
        (
            vec!["sweep", "--steps", "18446744073709551615"],
            vec!["1.8446744073709552e19"],
        ),
        // A megabyte of text is quoted by its first characters.
        (
            vec!["simulate", "--solver", &blob],
            vec!["solver", "characters", "rk4"],
        ),
        (
            vec!["sweep", "--vary", &format!("stiffness={blob}")],
            vec!["per cent changes"],
        ),
    ] {
        let o = busdyn(&args);
        let err = text(&o.stderr);
        if needles.is_empty() {
            assert!(o.status.success(), "{err}");
            continue;
        }
        assert_eq!(o.status.code(), Some(2), "{:?}: {err}", &args[..2]);
        for n in needles {
            assert!(err.contains(n), "{:?}: '{n}' not in {err}", &args[..2]);
        }
        assert!(!err.contains(&"9".repeat(40)), "{err}");
        assert!(err.len() < 1000, "{} bytes of message", err.len());
    }
}

#[test]
fn vary_errors_say_what_form_the_axis_takes() {
    for (spec, form) in [
        ("stiffness=soft", "per cent changes"),
        ("speed_kmh=fast", "speeds in km/h"),
        ("seed=-1", "whole-number seeds"),
        ("class=A,Z", "class letters"),
        ("c_fa=abs:", "SI values"),
    ] {
        let o = busdyn(&["sweep", "--vary", spec]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{spec}: {err}");
        assert!(err.contains(form), "{spec}: {err}");
    }
}

#[test]
fn no_output_replaces_an_input_of_the_same_command() {
    // Same file as input and output, under the same or another name: refused before anything
    // is written, the input byte for byte as it was.
    let d = tmpdir();
    let road = d.path().join("r.csv");
    let road_s = road.to_str().unwrap();
    assert!(
        busdyn(&["road", "generate", "--out", road_s])
            .status
            .success()
    );
    let params = d.path().join("p.toml");
    std::fs::write(&params, "preset = \"ik301\"\n").unwrap();
    let params_s = params.to_str().unwrap();
    let record = d.path().join("m.csv");
    let record_s = record.to_str().unwrap();
    assert!(
        busdyn(&["simulate", "--duration", "2", "--out", record_s])
            .status
            .success()
    );
    let other_name = format!("{}/./r.csv", d.path().display());
    for args in [
        vec!["simulate", "--road", road_s, "--out", road_s],
        vec!["simulate", "--road", road_s, "--out", other_name.as_str()],
        vec!["simulate", "--params", params_s, "--metrics-json", params_s],
        vec!["metrics", record_s, "--metrics-json", record_s],
        vec!["road", "filter", road_s, road_s, "--lowpass", "1"],
        vec!["road", "info", road_s, "--json", road_s],
    ] {
        let before = [&road, &params, &record].map(|p| std::fs::read(p).unwrap());
        let o = busdyn(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = text(&o.stderr);
        assert!(
            e.contains("invalid output file") && e.contains("inputs"),
            "{args:?}: {e}"
        );
        let after = [&road, &params, &record].map(|p| std::fs::read(p).unwrap());
        assert!(before == after, "{args:?} changed an input");
    }
}

#[test]
fn outputs_named_as_the_standard_output_are_written_into_it() {
    // `--out /dev/stdout` is the pipe itself (its /proc link text names no file); a reader that
    // stops early ends it quietly, as for standard output.
    let whole = busdyn(&["road", "generate", "--out", "/dev/stdout"]);
    assert!(whole.status.success(), "{}", text(&whole.stderr));
    let plain = busdyn(&["road", "generate"]);
    let body = |o: &Output| {
        let t = text(&o.stdout);
        t.lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("wrote"))
            .map(String::from)
            .collect::<Vec<_>>()
    };
    assert_eq!(body(&whole), body(&plain));
    let o = with_early_reader(&["road", "generate", "--out", "/dev/stdout"], 20);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(o.stderr.is_empty(), "{}", text(&o.stderr));
}

#[test]
fn a_huge_cell_is_quoted_short() {
    // A 10 MB text cell in a CSV column or an ERD file: the message names file, line and
    // column, and quotes the first 40 characters.
    let d = tmpdir();
    let big = "x".repeat(10_000_000);
    let csv = d.path().join("cell.csv");
    std::fs::write(&csv, format!("t_s,acc\n0,{big}\n0.001,1\n")).unwrap();
    let road = d.path().join("road.csv");
    std::fs::write(&road, format!("distance_m,elevation_m\n0,0\n1,{big}\n")).unwrap();
    for (args, line) in [
        (
            vec!["metrics", csv.to_str().unwrap(), "--column", "acc"],
            ":2:",
        ),
        (vec!["simulate", "--road", road.to_str().unwrap()], ":3:"),
    ] {
        let o = busdyn(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = text(&o.stderr);
        assert!(e.len() < 500, "{args:?}: {} bytes", e.len());
        assert!(e.contains(line) && e.contains("10000000 characters"), "{e}");
    }
}

#[test]
fn values_beyond_any_road_or_signal_are_refused_at_the_input_with_the_limit() {
    // Numbers that would overflow inside the model are refused where they come in, and no
    // message prints a 300-digit number or 2^64 - 1.
    let d = tmpdir();
    let rec = d.path().join("m.csv");
    assert!(
        busdyn(&[
            "simulate",
            "--duration",
            "2",
            "--out",
            rec.to_str().unwrap()
        ])
        .status
        .success()
    );
    for (args, needle) in [
        (vec!["simulate", "--bump-height", "1e308"], "within ±1 m"),
        (vec!["simulate", "--bump-height", "1000"], "within ±1 m"),
        (
            vec!["simulate", "--bump-height", "0.05", "--bump-length", "1e9"],
            "at most 1000 m",
        ),
        (vec!["simulate", "--gd-n0", "1e308"], "at most 1 m^3"),
        (vec!["spectral", "--gd-n0", "1e308"], "at most 1 m^3"),
        (
            vec!["road", "generate", "--class", "A", "--length", "1e308"],
            "10^8 points",
        ),
        (
            vec!["road", "generate", "--class", "A", "--spacing", "1e-300"],
            "10^8 points",
        ),
        (
            vec!["road", "generate", "--class", "A", "--spacing", "20"],
            "at most 10 m",
        ),
        (vec!["frf", "--f-max", "1e308"], "at most 10000 Hz"),
        (vec!["simulate", "--front-start", "1e308"], "±10^9 m"),
        (vec!["simulate", "--front-start", "-1e308"], "±10^9 m"),
        (
            vec!["metrics", rec.to_str().unwrap(), "--fs", "1e308"],
            "1e7] Hz",
        ),
        (vec!["sweep", "--threads", "abc"], "from 1 to 1024"),
        (
            vec!["recommend", "--threads", "99999999999999999999"],
            "from 1 to 1024",
        ),
    ] {
        let o = busdyn(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stdout));
        let e = text(&o.stderr);
        assert!(e.contains(needle), "{args:?}: {e}");
        assert!(
            !e.contains("18446744073709551615") && !e.contains("0000000000000000000000"),
            "{args:?}: {e}"
        );
    }
}
