//! The FMI cross-check folder (`rijke package --cross-check DIR`): fmpy's vendor-repository
//! validator finds no problem in it, fmpy simulating each FMU with its `_in.csv` (as its
//! cross-check runner does) reproduces the `_ref.csv`, and the references are the closed
//! loop's own signals. Needs Python with fmpy (`scripts/test.sh` sets `RIJKE_PYTHON`).

mod support;

use rijke::cross_check::{CrossCheck, STEPS};
use rijke::experiment::scenario::STEP;
use rijke_master::{CosimConfig, Simulation};
use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;
use support::{check, column, read_csv, s};

/// The folder, written once per test binary.
fn folder() -> &'static (PathBuf, CrossCheck, [PathBuf; 2]) {
    static XC: OnceLock<(PathBuf, CrossCheck, [PathBuf; 2])> = OnceLock::new();
    XC.get_or_init(|| {
        let (p, _) = support::package("fmu-test-xc");
        let dir = rijke::package::target_dir().join("xc-test");
        if dir.exists() {
            std::fs::remove_dir_all(&dir).unwrap();
        }
        let xc = rijke::cross_check::write(&dir, &p.fmi2).expect("writing the cross-check folder");
        (dir, xc, p.fmi2)
    })
}

const MODELS: [&str; 2] = ["AnnularRijke", "ModalLQG"];

#[test]
fn the_folder_follows_the_cross_check_rules() {
    let (_, xc, _) = folder();
    for (dir, model) in xc.fmu_dirs.iter().zip(MODELS) {
        let tail: Vec<String> = dir
            .iter()
            .rev()
            .take(7)
            .map(|c| c.to_string_lossy().to_string())
            .collect();
        let version = env!("CARGO_PKG_VERSION");
        assert_eq!(
            tail,
            [model, version, "rijke", "linux64", "cs", "2.0", "fmus"],
            "{dir:?}"
        );
        for suffix in [".fmu", "_in.csv", "_ref.csv", "_ref.opt"] {
            let f = dir.join(format!("{model}{suffix}"));
            let size = std::fs::metadata(&f).unwrap().len();
            let limit = if suffix == ".fmu" { 10e6 } else { 1e6 };
            assert!((size as f64) < limit, "{f:?}: {size} bytes");
        }
        let opt = std::fs::read_to_string(dir.join(format!("{model}_ref.opt"))).unwrap();
        let keys: Vec<&str> = opt.lines().map(|l| l.split(',').next().unwrap()).collect();
        assert_eq!(keys, ["StartTime", "StopTime", "StepSize", "RelTol"]);
        assert!(opt
            .lines()
            .all(|l| l.split(',').count() == 2
                && l.split(',').nth(1).unwrap().parse::<f64>().is_ok()));
        let reference = read_csv(&dir.join(format!("{model}_ref.csv")));
        assert!(reference.0.len() - 1 <= 10, "{:?}", reference.0);
        assert_eq!(reference.1.len(), STEPS + 1);
        let readme = std::fs::read_to_string(dir.join("ReadMe.md")).unwrap();
        for h in [
            "## The model",
            "## What the reference shows",
            "## How it was produced",
        ] {
            assert!(readme.contains(h), "{model}: {h}");
        }
    }
    // Our master as an importer: passed, its output the reference.
    for (dir, (mdir, model)) in xc.result_dirs.iter().zip(xc.fmu_dirs.iter().zip(MODELS)) {
        assert!(dir.join("passed").exists(), "{dir:?}");
        let out = std::fs::read(dir.join(format!("{model}_out.csv"))).unwrap();
        let reference = std::fs::read(mdir.join(format!("{model}_ref.csv"))).unwrap();
        assert!(out == reference, "{model}");
    }
}

/// Each FMU alone, driven by the loop's signals, must give the loop's own outputs: the
/// references equal a fresh closed-loop run bit for bit.
#[test]
fn the_references_are_the_closed_loops_signals() {
    let (_, xc, fmi2) = folder();
    let mut cfg = CosimConfig::new(STEPS as f64 * STEP, STEP);
    let refs: Vec<_> = xc
        .fmu_dirs
        .iter()
        .zip(MODELS)
        .map(|(d, m)| (m, read_csv(&d.join(format!("{m}_ref.csv")))))
        .collect();
    cfg.record = Some(
        refs.iter()
            .flat_map(|(m, r)| r.0[1..].iter().map(move |n| format!("{m}.{n}")))
            .collect(),
    );
    let files = [fmi2[0].as_path(), fmi2[1].as_path()];
    let lp = Simulation::from_files(&files, cfg)
        .unwrap()
        .run_to_results()
        .unwrap();
    for (m, r) in &refs {
        for n in &r.0[1..] {
            let a = column(r, n);
            let b = lp.column(&format!("{m}.{n}")).unwrap();
            assert_eq!(
                a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                b.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                "{m}.{n}"
            );
        }
    }
}

/// fmpy importing both FMUs as its cross-check runner does, then fmpy's validator over the
/// folder with its results and ours.
#[test]
fn fmpy_reproduces_the_references_and_the_validator_finds_no_problem() {
    let (dir, _, _) = folder();
    let start = std::time::Instant::now();
    let v = check(&["cross_check", s(dir)]);
    for m in MODELS {
        let r = &v["models"][m];
        assert_eq!(r["verdict"], "passed", "{m}: {r}");
        assert_eq!(
            r["same_time_grid"], true,
            "{m}: fmpy stepped otherwise: {r}"
        );
        let worst = r["max_rel_to_range"].as_f64().unwrap();
        println!(
            "{m}: fmpy vs _ref.csv: max |error| / reference range = {worst:e} (band: 0.1), {} rows",
            r["rows"]
        );
        assert!(worst <= 1e-9, "{m}: {worst:e}");
    }
    let out = Command::new(support::python())
        .args(["-m", "fmpy.cross_check.validate_vendor_repo", s(dir)])
        .output()
        .expect("run fmpy's validator");
    let text = String::from_utf8_lossy(&out.stdout);
    println!("{text}");
    assert!(
        out.status.success(),
        "{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("0 problems found"), "{text}");
    // Both FMUs, and the results of both importers (fmpy and ours) for both.
    assert!(text.contains("Validated 2 FMUs and 4 results"), "{text}");
    println!(
        "fmpy cross-check and validation: {:.1} s",
        start.elapsed().as_secs_f64()
    );
}
