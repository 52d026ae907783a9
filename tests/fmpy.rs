//! The packaged FMUs, FMI 2.0 and 3.0, checked by fmpy (an independent importer and master):
//! validation of all four, the open-loop limit cycle, the closed loop, bit-identity with the
//! library plant and with our master, FMU state. Needs Python with fmpy: `scripts/test.sh`
//! makes `.venv` and sets `RIJKE_PYTHON`.

use rijke::package::Packaged;
use rijke_model::plant::{Plant, PlantConfig};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
#[path = "../benches/common/mod.rs"]
mod common;
use common::python;

const H: f64 = 1.0 / 8192.0;

/// Packages both FMUs in both versions once per test binary.
fn packaged() -> &'static Packaged {
    static FMUS: OnceLock<Packaged> = OnceLock::new();
    FMUS.get_or_init(|| {
        let dir = rijke::package::target_dir().join("fmu-test");
        rijke::package::package_all(&dir).expect("packaging the FMUs")
    })
}

/// The FMI 2.0 plant and controller.
fn fmus() -> (&'static PathBuf, &'static PathBuf) {
    let p = &packaged().fmi2;
    (&p[0], &p[1])
}

/// The FMI 3.0 plant and controller.
fn fmus3() -> (&'static PathBuf, &'static PathBuf) {
    let p = &packaged().fmi3;
    (&p[0], &p[1])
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
fn fmpy_validate_reports_no_problem_in_all_four_fmus() {
    let args: Vec<&str> = std::iter::once("validate")
        .chain(packaged().all().map(|p| s(p)))
        .collect();
    let v = check(&args);
    assert_eq!(v["validated"].as_array().unwrap().len(), 4);
}

#[test]
fn open_loop_grows_into_a_saturated_limit_cycle_near_560_hz() {
    let (plant, _) = fmus();
    check(&["open_loop", s(plant), "6"]);
}

#[test]
fn fmpy_simulates_the_fmi3_plant_into_the_same_limit_cycle() {
    let (plant, _) = fmus3();
    check(&["open_loop", s(plant), "6"]);
}

#[test]
fn closed_loop_in_fmpy_decays() {
    let (plant, ctrl) = fmus();
    check(&["closed_loop", s(plant), s(ctrl), "2"]);
    let (plant, ctrl) = fmus3();
    let v = check(&["closed_loop", s(plant), s(ctrl), "2"]);
    assert_eq!(v["fmi_versions"], serde_json::json!(["3.0", "3.0"]));
}

/// The FMI 3.0 closed loop stepped by fmpy, the same loop through our master, and the FMI
/// 2.0 loop through our master: bit for bit the same trace (compressed Fig. 13 switch times
/// so that every controller acts).
#[test]
fn fmi3_closed_loop_in_fmpy_equals_our_master_and_the_fmi2_loop_bit_for_bit() {
    use rijke::experiment::scenario::Scenario;
    use rijke::experiment::through_master;
    let sc = Scenario {
        t_on: [Some(0.3), Some(0.5), Some(0.1)],
        stop: 0.75,
        ..Scenario::simulation()
    };
    let mut starts = serde_json::Map::new();
    for sv in through_master::start_values(&sc) {
        let (inst, name) = sv.variable.split_once('.').unwrap();
        let value = match sv.value.as_str() {
            "true" => serde_json::Value::Bool(true),
            "false" => serde_json::Value::Bool(false),
            x => serde_json::json!(x.parse::<f64>().unwrap()),
        };
        starts
            .entry(inst.to_string())
            .or_insert_with(|| serde_json::json!({}))
            .as_object_mut()
            .unwrap()
            .insert(name.to_string(), value);
    }
    let starts = serde_json::Value::Object(starts).to_string();
    let (p3, c3) = fmus3();
    let (p2, c2) = fmus();
    let out = std::env::temp_dir().join(format!("rijke-cl3-{}.csv", std::process::id()));
    let stop = sc.stop.to_string();
    check(&["closed_loop_trace", s(p3), s(c3), &starts, &stop, s(&out)]);
    let text = std::fs::read_to_string(&out).unwrap();
    std::fs::remove_file(&out).ok();
    let ours3 = through_master::run(&sc, p3, c3, None).unwrap();
    let ours2 = through_master::run(&sc, p2, c2, None).unwrap();
    let mut n = 0;
    for (k, line) in text.lines().enumerate() {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let row = |t: &rijke::experiment::analysis::Trace| {
            [t.t[k], t.p3[k], t.modal[0][k], t.modal[1][k], t.modal[2][k]].map(f64::to_bits)
        };
        let fmpy = [v[0], v[1], v[2], v[3], v[4]].map(f64::to_bits);
        assert_eq!(
            fmpy,
            row(&ours3),
            "fmpy FMI 3 vs our master FMI 3 at row {k}"
        );
        assert_eq!(
            row(&ours3),
            row(&ours2),
            "FMI 3 vs FMI 2 through our master at row {k}"
        );
        n += 1;
    }
    assert_eq!(n, ours3.t.len());
    assert!(n > 6000, "{n} rows");
}

#[test]
fn plant_fmu_is_bit_identical_to_the_library_plant() {
    for (plant, _) in [fmus(), fmus3()] {
        plant_trace_matches_the_library(plant);
    }
}

fn plant_trace_matches_the_library(plant: &Path) {
    let steps = 3000;
    let out = std::env::temp_dir().join(format!(
        "rijke-trace-{}-{}.csv",
        std::process::id(),
        plant
            .parent()
            .unwrap()
            .file_name()
            .unwrap()
            .to_string_lossy()
    ));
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
    for (plant, ctrl) in [fmus(), fmus3()] {
        check(&["state", s(plant)]);
        check(&["state", s(ctrl)]);
    }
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
