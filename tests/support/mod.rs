//! Shared by tests/ssp.rs, tests/cross_check.rs and tests/study.rs: packaging once per test
//! binary, the Python checks of tests/python/, the CLI.
#![allow(dead_code)]

use rijke::package::Packaged;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

#[path = "../../benches/common/mod.rs"]
mod common;
pub use common::python;

/// Packages both FMUs in both versions and the SSP into `target/<name>` (a folder per test
/// binary: binaries run in parallel).
pub fn package(name: &str) -> (Packaged, PathBuf) {
    let dir = rijke::package::target_dir().join(name);
    let packaged = rijke::package::package_all(&dir).expect("packaging the FMUs");
    let ssp = rijke::ssp::write_ssp(&dir, &packaged.fmi2).expect("writing the SSP");
    (packaged, ssp)
}

/// Runs a subcommand of tests/python/ssp_checks.py, which must pass; its JSON result.
pub fn check(args: &[&str]) -> serde_json::Value {
    check_script("ssp_checks.py", args)
}

/// Runs a subcommand of tests/python/`script`, which must pass; its JSON result (the last
/// line of its output).
pub fn check_script(script: &str, args: &[&str]) -> serde_json::Value {
    let script = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/python")
        .join(script);
    let out = Command::new(python())
        .arg(&script)
        .args(args)
        .output()
        .expect("cannot run Python: run scripts/test.sh, which creates .venv with fmpy");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let last = stdout.lines().last().unwrap_or("");
    let v: serde_json::Value = serde_json::from_str(last).unwrap_or_else(|_| {
        panic!("check {args:?} gave no result (is fmpy installed? run scripts/test.sh)\n{stdout}\n{stderr}")
    });
    println!("{args:?}: {v}");
    assert_eq!(v["ok"], true, "check {args:?} failed: {v}\n{stderr}");
    v
}

/// The `rijke` binary with `args`.
pub fn rijke(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rijke"))
        .args(args)
        .output()
        .expect("run rijke")
}

pub fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// A CSV written by our master or the checks: header names and rows.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let names = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
        .collect();
    (names, rows)
}

/// The column `name` of a CSV read by [`read_csv`].
pub fn column(csv: &(Vec<String>, Vec<Vec<f64>>), name: &str) -> Vec<f64> {
    let j = csv
        .0
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", csv.0));
    csv.1.iter().map(|r| r[j]).collect()
}
