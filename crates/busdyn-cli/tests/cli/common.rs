//! What every module of the CLI's integration tests shares: running the binary, reading what it
//! printed and wrote, and comparing JSON trees.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// The `busdyn` binary cargo built for these tests.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_busdyn"))
}

/// Run `busdyn ARGS` to the end.
pub fn busdyn(args: &[&str]) -> Output {
    bin().args(args).output().expect("run busdyn")
}

/// Bytes as text (lossy UTF-8).
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// What a run printed on standard output.
pub fn stdout(o: &Output) -> String {
    text(&o.stdout)
}

/// What a run printed on standard error.
pub fn stderr(o: &Output) -> String {
    text(&o.stderr)
}

/// Run `busdyn ARGS`, which must exit 0, and return its standard output.
pub fn ok(args: &[&str]) -> String {
    let o = busdyn(args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    stdout(&o)
}

/// `busdyn ARGS` exits 2 without a panic, and its message holds every one of `needles`.
pub fn assert_fails(args: &[&str], needles: &[&str]) {
    let o = busdyn(args);
    let e = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{args:?} should fail: {}{e}",
        stdout(&o)
    );
    assert!(!e.contains("panicked"), "{args:?}: {e}");
    for n in needles {
        assert!(e.contains(n), "{args:?}: '{n}' not in: {e}");
    }
}

/// `name` in this test run's own folder under the system's temporary folder.
pub fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("busdyn-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A path as an argument.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A JSON file's tree.
pub fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// How far two numbers of [`assert_close`] may differ: `rel` × the larger magnitude + `abs`.
#[derive(Clone, Copy)]
pub struct Tol {
    /// Relative part.
    pub rel: f64,
    /// Absolute part.
    pub abs: f64,
}

/// Equal JSON trees: the same keys in the same order, the same texts, numbers within `tol`.
pub fn assert_close(a: &Value, b: &Value, at: &str, tol: Tol) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= tol.rel * x.abs().max(y.abs()) + tol.abs,
                "{at}: {x} vs {y}"
            );
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(
                x.keys().collect::<Vec<_>>(),
                y.keys().collect::<Vec<_>>(),
                "{at}"
            );
            for (k, v) in x {
                assert_close(v, &y[k], &format!("{at}.{k}"), tol);
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                assert_close(v, w, &format!("{at}[{i}]"), tol);
            }
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

/// Header and rows of a CSV busdyn wrote (after its `#` comment lines), as text.
pub fn csv_rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (header, rows)
}

/// Header and columns of a CSV busdyn wrote; a cell that is not a number (a label) is NaN.
pub fn csv_columns(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    columns(path, |v| v.parse().unwrap_or(f64::NAN))
}

/// Header and columns of a CSV busdyn wrote, every cell of which must be a number.
pub fn csv_numbers(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    columns(path, |v| v.parse().unwrap())
}

fn columns(path: &Path, number: fn(&str) -> f64) -> (Vec<String>, Vec<Vec<f64>>) {
    let (header, rows) = csv_rows(path);
    let mut cols = vec![Vec::new(); header.len()];
    for row in &rows {
        for (c, v) in cols.iter_mut().zip(row) {
            c.push(number(v));
        }
    }
    (header, cols)
}

/// The column `name` of [`csv_columns`]' or [`csv_numbers`]' result.
pub fn col<'a>(h: &[String], c: &'a [Vec<f64>], name: &str) -> &'a [f64] {
    let i = h
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("no column {name} in {h:?}"));
    &c[i]
}
