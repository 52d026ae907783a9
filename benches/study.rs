//! Throughput of the Monte-Carlo study driver against a plain `rijke cosim` of the same run
//! (issue 13, item 6): `cargo bench --bench study`. Packages the FMUs into target/bench-study
//! and runs benches/study_throughput.py in `.venv` (`bash scripts/python-env.sh`); the rows
//! and the ratios are printed by the script. Arguments after `--` go to the script
//! (`cargo bench --bench study -- --samples 16 --repeats 5`).

use std::process::Command;
mod common;
use common::python;

fn main() {
    let dir = rijke::package::target_dir().join("bench-study");
    let packaged = rijke::package::package_all(&dir).expect("packaging the FMUs");
    let fmu_dir = packaged.fmi2[0].parent().expect("FMU folder").to_path_buf();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/study_throughput.py");
    // cargo bench passes `--bench`; the rest are the script's options.
    let extra: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let status = Command::new(python())
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_rijke"))
        .arg(&fmu_dir)
        .arg(dir.join("work"))
        .args(&extra)
        .status()
        .expect("cannot run Python: bash scripts/python-env.sh makes .venv");
    if !status.success() {
        eprintln!("benches/study_throughput.py failed ({status})");
        std::process::exit(1);
    }
}
