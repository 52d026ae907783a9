//! The packaged FMUs checked by fmpy (an independent importer and master): validation, the
//! open-loop limit cycle, the closed loop, bit-identity with the library plant, FMU state.
//! Needs Python with fmpy: `scripts/test.sh` makes `.venv` and sets `RIJKE_PYTHON`.

use rijke_model::plant::{Plant, PlantConfig};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
#[path = "../benches/common/mod.rs"]
mod common;
use common::python;

const H: f64 = 1.0 / 8192.0;

/// Packages both FMUs once per test binary.
fn fmus() -> &'static (PathBuf, PathBuf) {
    static FMUS: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    FMUS.get_or_init(|| {
        let dir = rijke::package::target_dir().join("fmu-test");
        let files = rijke::package::package_all(&dir).expect("packaging the FMUs");
        (files.fmi2[0].clone(), files.fmi2[1].clone())
    })
}

/// Runs a subcommand of tests/python/fmpy_checks.py; returns its JSON result.
fn check(args: &[&str]) -> serde_json::Value {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/python/fmpy_checks.py");
    let out = Command::new(python())
        .arg(script)
        .args(args)
        .output()
        .expect("cannot run Python: run scripts/test.sh, which creates .venv with fmpy");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let last = stdout.lines().last().unwrap_or("");
    let v: serde_json::Value = serde_json::from_str(last).unwrap_or_else(|_| {
        panic!("fmpy check {args:?} gave no result (is fmpy installed? run scripts/test.sh)\n{stdout}\n{stderr}")
    });
    println!("{args:?}: {v}");
    assert_eq!(v["ok"], true, "fmpy check {args:?} failed: {v}\n{stderr}");
    v
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn fmpy_validate_reports_no_problem() {
    let (plant, ctrl) = fmus();
    check(&["validate", s(plant), s(ctrl)]);
}

#[test]
fn open_loop_grows_into_a_saturated_limit_cycle_near_560_hz() {
    let (plant, _) = fmus();
    check(&["open_loop", s(plant), "6"]);
}

#[test]
fn closed_loop_in_fmpy_decays() {
    let (plant, ctrl) = fmus();
    check(&["closed_loop", s(plant), s(ctrl), "2"]);
}

#[test]
fn plant_fmu_is_bit_identical_to_the_library_plant() {
    let (plant, _) = fmus();
    let steps = 3000;
    let out = std::env::temp_dir().join(format!("rijke-trace-{}.csv", std::process::id()));
    check(&["plant_trace", s(plant), &steps.to_string(), s(&out)]);
    let text = std::fs::read_to_string(&out).unwrap();
    std::fs::remove_file(&out).ok();
    let mut lib = Plant::new(PlantConfig::default()).unwrap();
    let mut n = 0;
    for (k, line) in text.lines().enumerate() {
        let v: [f64; 6] = std::array::from_fn(|j| (((k * 7 + j * 3) % 11) as f64 - 5.0) * 0.01);
        lib.step(&v, H).unwrap();
        let fmu: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(
            fmu.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            lib.p_mic().iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            "step {k}"
        );
        n += 1;
    }
    assert_eq!(n, steps);
}

#[test]
fn fmu_state_get_set_and_serialize_continue_bit_identically() {
    let (plant, ctrl) = fmus();
    check(&["state", s(plant)]);
    check(&["state", s(ctrl)]);
}

#[test]
fn fmu_binaries_link_only_the_c_runtime() {
    fmus();
    let dir = rijke::package::binary_dir();
    for id in ["AnnularRijke", "ModalLQG"] {
        let so = dir.join(format!("lib{id}.so"));
        let out = Command::new("ldd").arg(&so).output().expect("ldd");
        let text = String::from_utf8_lossy(&out.stdout);
        for line in text.lines() {
            let lib = line.split_whitespace().next().unwrap_or("");
            let allowed = [
                "linux-vdso",
                "libc.so",
                "libm.so",
                "libgcc_s.so",
                "ld-linux",
            ]
            .iter()
            .any(|a| lib.contains(a));
            assert!(allowed, "{id}: unexpected dependency {line}");
        }
    }
}
