//! The `busdyn` binary end to end: defaults run with no files, outputs are written, and every
//! bad input exits non-zero with a message naming the value, the place and what is allowed,
//! leaving existing output files untouched.

use std::path::PathBuf;
use std::process::{Command, Output};

fn busdyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_busdyn")).args(args).output().expect("run busdyn")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("busdyn-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn simulate_runs_on_embedded_defaults_and_writes_csv() {
    let out = tmp("nominal.csv");
    let o = busdyn(&["simulate", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("synthetic stand-in"), "{s}");
    assert!(s.contains("64104.5") && s.contains("108547.6"), "{s}");
    let csv = std::fs::read_to_string(&out).unwrap();
    let header = csv.lines().next().unwrap();
    for col in ["t_s", "acc_driver_m_s2", "tyre_load_front_n", "tyre_load_rear_n", "contact_force_driver_seat_n", "susp_deflection_front_m"] {
        assert!(header.split(',').any(|h| h == col), "missing {col} in {header}");
    }
    assert_eq!(csv.lines().count(), 7002);
}

#[test]
fn params_prints_the_effective_parameters() {
    let o = busdyn(&["params"]);
    assert!(o.status.success());
    assert!(stdout(&o).contains("c_fa  = 350000.0"), "{}", stdout(&o));
}

fn assert_fails(args: &[&str], needles: &[&str]) {
    let o = busdyn(args);
    assert_eq!(o.status.code(), Some(2), "{args:?} should fail: {}", stdout(&o));
    let e = stderr(&o);
    for n in needles {
        assert!(e.contains(n), "{args:?}: '{n}' not in: {e}");
    }
}

#[test]
fn bad_run_options_are_reported() {
    assert_fails(&["simulate", "--speed", "-5"], &["speed", "-5"]);
    assert_fails(&["simulate", "--solver", "euler"], &["euler", "rk4, dopri5, exact"]);
    assert_fails(&["simulate", "--dt", "0"], &["dt"]);
    assert_fails(&["simulate", "--duration", "0.0015"], &["whole number of steps"]);
    assert_fails(&["simulate", "--initial", "rest"], &["zero or equilibrium"]);
    assert_fails(&["simulate", "--duration", "60"], &["road profile too short", "m long"]);
    assert_fails(&["simulate", "--class", "Q"], &["A, B, C"]);
    assert_fails(&["simulate", "--bandpass", "3"], &["SHORT,LONG"]);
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
    assert_fails(&["simulate", "--road", "/no/such/road.csv"], &["cannot read", "/no/such/road.csv"]);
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
fn road_subcommand_writes_a_profile_that_simulate_reads_back() {
    let road = tmp("classB.csv");
    let o = busdyn(&["road", "--class", "B", "--seed", "3", "--length", "300", "--out", road.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = busdyn(&["simulate", "--road", road.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
}
