//! Issue 27, hardening round 2: every long loop stops on Ctrl-C or SIGTERM (exit 130, no file
//! left behind, temporary or partial); outputs are exactly the files named, never a
//! write-protected one, and a failure to write them (or help and version) is an error; a
//! request beyond the memory the process can really get (`ulimit -v`) is a clean error.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use super::common::{bin, busdyn, s, text};

fn files_in(d: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

/// Wait for `child` (a generous minute: a stop that never comes fails instead of hanging).
fn wait_or_kill(mut child: Child, what: &str) -> Output {
    let deadline = Instant::now() + Duration::from_secs(60);
    while Instant::now() < deadline {
        if child.try_wait().unwrap().is_some() {
            return child.wait_with_output().unwrap();
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let _ = child.kill();
    let o = child.wait_with_output().unwrap();
    panic!(
        "{what}: still running a minute after the signal: {}",
        text(&o.stderr)
    );
}

/// Start `args` in `dir`, send `signal` after half a second, and check the command stopped as
/// an interrupted command does: exit 130, "interrupted" on standard error, and of the files in
/// `dir` only those of `keep` (its inputs).
#[cfg(unix)]
fn stops_on(signal: &str, args: &[&str], dir: &Path, keep: &[PathBuf]) {
    let what = format!("{signal} {args:?}");
    let child = bin()
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    let sent = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success(), "{what}");
    let o = wait_or_kill(child, &what);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{what}: {err}");
    assert!(err.contains("interrupted"), "{what}: {err}");
    assert!(!err.contains("panicked"), "{what}: {err}");
    let mut expected = keep.to_vec();
    expected.sort();
    assert_eq!(files_in(dir), expected, "{what}: files left behind");
}

#[cfg(unix)]
#[test]
fn every_long_loop_stops_on_sigint_and_sigterm_leaving_no_file() {
    for signal in ["-INT", "-TERM"] {
        // The examples: rk4 with 10^6 substeps (7·10^9 steps), a long dopri5 run, the
        // simulation inside validate, a long assessment, a sweep writing its CSV.
        let d = tempfile::tempdir().unwrap();
        stops_on(
            signal,
            &[
                "simulate",
                "--solver",
                "rk4",
                "--substeps",
                "1000000",
                "--out",
                "x.csv",
            ],
            d.path(),
            &[],
        );
        stops_on(
            signal,
            &[
                "simulate",
                "--class",
                "A",
                "--length",
                "50000",
                "--duration",
                "2000",
                "--solver",
                "dopri5",
                "--rtol",
                "1e-10",
                "--atol",
                "1e-12",
                "--out",
                "x.csv",
            ],
            d.path(),
            &[],
        );
        stops_on(
            signal,
            &[
                "sweep",
                "--threads",
                "2",
                "--steps",
                "300",
                "--out",
                "s.csv",
            ],
            d.path(),
            &[],
        );
        // validate: a record of the nominal run, compared with a 7·10^8-step rk4 simulation.
        let rec = d.path().join("rec.csv");
        let o = busdyn(&["simulate", "--out", s(&rec)]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        stops_on(
            signal,
            &[
                "validate",
                "--measured",
                "rec.csv",
                "--quantity",
                "driver",
                "--solver",
                "rk4",
                "--substeps",
                "100000",
                "--json",
                "v.json",
            ],
            d.path(),
            std::slice::from_ref(&rec),
        );
        // assess: 32 cases simulated at dt = 10 µs (about a million samples each).
        let toml = d.path().join("long.toml");
        let example = busdyn(&["assess", "--example"]);
        let mut scenario = text(&example.stdout).replace("dt_s = 0.001 ", "dt_s = 0.00001");
        assert!(scenario.contains("dt_s = 0.00001"), "the example sets dt_s");
        for i in 0..30 {
            scenario.push_str(&format!("[[cases]]\nname = \"c{i}\"\npreset = \"ik301\"\n"));
        }
        std::fs::write(&toml, scenario).unwrap();
        stops_on(
            signal,
            &["assess", "long.toml", "--json", "a.json"],
            d.path(),
            &[rec.clone(), toml.clone()],
        );
    }
}

/// `metrics` reading an endless record from a pipe stops while it reads.
#[cfg(unix)]
#[test]
fn metrics_stops_while_it_reads_an_endless_pipe() {
    use std::io::Write;
    for signal in ["-INT", "-TERM"] {
        let mut child = bin()
            .args(["metrics", "/dev/stdin", "--column", "a", "--fs", "1000"])
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdin = child.stdin.take().unwrap();
        let feeder = std::thread::spawn(move || {
            let rows = "0.125\n".repeat(10_000);
            if stdin.write_all(b"a\n").is_err() {
                return;
            }
            // Until the reader goes away.
            while stdin.write_all(rows.as_bytes()).is_ok() {}
        });
        std::thread::sleep(Duration::from_millis(500));
        let sent = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let o = wait_or_kill(child, "metrics");
        feeder.join().unwrap();
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(130), "{signal}: {err}");
        assert!(err.contains("interrupted"), "{signal}: {err}");
    }
}

#[cfg(unix)]
#[test]
fn a_write_protected_output_is_refused_and_left_as_it_was() {
    use std::os::unix::fs::PermissionsExt;
    let d = tempfile::tempdir().unwrap();
    let ro = d.path().join("ro.txt");
    let road = d.path().join("road.csv");
    let o = busdyn(&["road", "generate", "--out", s(&road)]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    // The mode bits are checked as such, so the refusal holds for root too (whom the system
    // lets write anything).
    let cases: Vec<Vec<&str>> = vec![
        vec!["simulate", "--out", s(&ro)],
        vec!["simulate", "--metrics-json", s(&ro)],
        vec!["road", "filter", s(&road), s(&ro), "--lowpass", "1"],
        vec!["road", "generate", "--out", s(&ro)],
        vec!["modes", "--json", s(&ro)],
    ];
    for args in &cases {
        std::fs::write(&ro, "keep me\n").unwrap();
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o444)).unwrap();
        let o = busdyn(args);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("ro.txt") && err.contains("write-protected"),
            "{args:?}: {err}"
        );
        assert_eq!(
            std::fs::read_to_string(&ro).unwrap(),
            "keep me\n",
            "{args:?}"
        );
        let mode = std::fs::metadata(&ro).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o444, "{args:?}");
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o644)).unwrap();
    }
    // A writable file is replaced as before, keeping its mode.
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o640)).unwrap();
    let o = busdyn(&["simulate", "--metrics-json", s(&ro)]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(std::fs::read_to_string(&ro).unwrap().starts_with('{'));
    let mode = std::fs::metadata(&ro).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o640);
    let mut expected = vec![road, ro];
    expected.sort();
    assert_eq!(files_in(d.path()), expected, "no temporary file left");
}

#[test]
fn a_figure_is_written_exactly_where_named_as_its_extension_says() {
    let d = tempfile::tempdir().unwrap();
    // The examples and more: no extension, an unknown one, a device.
    for flag_args in [
        vec!["frf", "--points", "20", "--plot"],
        vec!["road", "psd", "--plot"],
        vec!["recommend", "--steps", "2", "--plot"],
        vec!["assess", "--plot"],
    ] {
        for bad in ["NAME", "p.jpg", "/dev/full", "fig.svg.txt"] {
            let p = if bad.starts_with('/') {
                bad.to_string()
            } else {
                s(&d.path().join(bad)).to_string()
            };
            let mut args = flag_args.clone();
            args.push(&p);
            let o = busdyn(&args);
            let err = text(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
            assert!(err.contains(".svg or .png"), "{args:?}: {err}");
        }
        assert!(
            files_in(d.path()).is_empty(),
            "{flag_args:?}: nothing written"
        );
        assert!(!Path::new("/dev/full.svg").exists());
        for good in ["f.svg", "f.PNG"] {
            let p = d.path().join(good);
            let mut args = flag_args.clone();
            args.push(s(&p));
            let o = busdyn(&args);
            let out = text(&o.stdout);
            assert!(o.status.success(), "{args:?}: {}", text(&o.stderr));
            assert!(out.contains(&p.display().to_string()), "{out}");
            let bytes = std::fs::read(&p).unwrap();
            if good.ends_with("svg") {
                assert!(text(&bytes).contains("<svg"), "{args:?}");
            } else {
                // The PNG signature (ISO/IEC 15948, 5.2).
                assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{args:?}");
            }
            assert_eq!(
                files_in(d.path()),
                vec![p.clone()],
                "{args:?}: only that file"
            );
            std::fs::remove_file(&p).unwrap();
        }
    }
}

#[cfg(unix)]
#[test]
fn help_and_version_into_a_full_device_fail_with_a_message() {
    for args in [
        vec!["--help"],
        vec!["--version"],
        vec!["simulate", "--help"],
        vec!["help", "sweep"],
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = bin().args(&args).stdout(full).output().unwrap();
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("standard output") && err.contains("No space left"),
            "{err}"
        );
        // Into a working pipe they still succeed.
        let o = busdyn(&args);
        assert!(o.status.success(), "{args:?}");
        assert!(!o.stdout.is_empty());
    }
}

/// Run `busdyn ARGS` under `ulimit -v 4000000` (about 3.8 GiB of address space), with
/// `input` (a shell pipeline) as its standard input if given.
#[cfg(target_os = "linux")]
fn under_ulimit(args: &str, input: Option<&str>) -> Output {
    let exe = env!("CARGO_BIN_EXE_busdyn");
    let script = match input {
        Some(pipe) => format!("ulimit -v 4000000; {pipe} | {exe} {args}"),
        None => format!("ulimit -v 4000000; exec {exe} {args}"),
    };
    Command::new("bash")
        .args(["-c", &script])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

#[cfg(target_os = "linux")]
#[test]
fn requests_beyond_the_address_space_limit_are_clean_errors() {
    let d = tempfile::tempdir().unwrap();
    let html = d.path().join("r.html");
    let report = format!("report --steps 1000 --out {}", s(&html));
    // The examples: each used to pass the check against MemAvailable and abort.
    for args in [
        "recommend --steps 1000",
        report.as_str(),
        "simulate --class A --length 230100 --spacing 0.1 --duration 10000",
        "road generate --class A --length 4999999",
    ] {
        let o = under_ulimit(args, None);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args}: {err}");
        assert!(
            err.contains("needed") && err.contains("ulimit -v"),
            "{args}: {err}"
        );
        assert!(!err.contains("memory allocation"), "{args}: {err}");
    }
    assert!(files_in(d.path()).is_empty());
    // Endless inputs from a pipe: one endless line, endless valid rows.
    let endless_line = "(printf 'distance_m,elevation_m\\n0,'; cat /dev/zero | tr '\\0' 1)";
    let o = under_ulimit("road info /dev/stdin", Some(endless_line));
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("line longer than 16777216 bytes"), "{err}");
    let o = under_ulimit(
        "metrics /dev/stdin --column a --fs 1000",
        Some("(printf 'a\\n'; yes 0.5)"),
    );
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("record column") && err.contains("needed"),
        "{err}"
    );
    // What fits still runs under the same limit.
    let o = under_ulimit("simulate", None);
    assert!(o.status.success(), "{}", text(&o.stderr));
}
