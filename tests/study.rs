//! Monte-Carlo studies: `rijke sample` (one sample through our master) and the Dask driver
//! `python -m rijke_study` (tests/python/study_checks.py, in the `.venv` of
//! `scripts/python-env.sh`): a 2-worker LocalCluster gives the sequential table exactly, a
//! killed worker loses no sample, a bad spec is refused before any work, an interrupted study
//! resumes without recomputing.

mod support;

use rijke::package::Packaged;
use serde_json::Value;
use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;
use support::s;

/// Both FMUs packaged once per test binary.
fn packaged() -> &'static Packaged {
    static FMUS: OnceLock<Packaged> = OnceLock::new();
    FMUS.get_or_init(|| support::package("study-test").0)
}

fn fmu_dir() -> PathBuf {
    packaged().fmi2[0]
        .parent()
        .expect("FMU folder")
        .to_path_buf()
}

/// A fresh work folder for one check.
fn work(name: &str) -> PathBuf {
    let dir = rijke::package::target_dir().join("study-test").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("work folder");
    dir
}

fn study_check(name: &str) -> Value {
    let fmus = fmu_dir();
    let dir = work(name);
    support::check_script(
        "study_checks.py",
        &[name, env!("CARGO_BIN_EXE_rijke"), s(&fmus), s(&dir)],
    )
}

/// `rijke sample [args] -` with `spec` on standard input.
fn sample(spec: &Value, args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rijke"))
        .arg("sample")
        .args(args)
        .arg("-")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run rijke sample");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(spec.to_string().as_bytes())
        .expect("write the spec");
    child.wait_with_output().expect("rijke sample")
}

/// A spec with the packaged FMUs and `extra` merged in.
fn spec(extra: Value) -> Value {
    let p = packaged();
    let mut v = serde_json::json!({
        "open_loop_s": 2.0,
        "closed_loop_s": 1.0,
        "plant_fmu": s(&p.fmi2[0]),
        "controller_fmu": s(&p.fmi2[1]),
    });
    for (k, x) in extra.as_object().expect("object") {
        v[k] = x.clone();
    }
    v
}

fn row(out: &Output) -> Value {
    let stdout = String::from_utf8_lossy(&out.stdout);
    serde_json::from_str(stdout.lines().last().unwrap_or("")).unwrap_or_else(|_| {
        panic!(
            "no JSON row: {stdout}\n{}",
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

/// The row of a sample that must succeed (its standard error otherwise).
fn ok_row(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    row(out)
}

/// Twelve relative deviations, all zero but tube `k`'s (1-based).
fn at(k: usize, d: f64) -> Value {
    let mut v = vec![0.0; 12];
    v[k - 1] = d;
    serde_json::json!(v)
}

#[test]
fn a_six_sample_study_on_two_workers_equals_the_sequential_one() {
    let v = study_check("equality");
    assert_eq!(v["rows"], 6);
}

#[test]
fn a_killed_worker_leaves_the_table_complete_with_each_sample_once() {
    let v = study_check("worker_loss");
    assert_eq!(v["rows"], 6);
    assert!(v["killed"]["pid"].as_u64().is_some(), "{v}");
}

#[test]
fn a_bad_study_spec_is_refused_before_any_work_starts() {
    let v = study_check("bad_spec");
    assert!(v["cases"].as_u64().unwrap() >= 10, "{v}");
}

#[test]
fn an_interrupted_study_resumes_without_recomputing_finished_samples() {
    let v = study_check("resume");
    assert_eq!(v["third_run_invocations"], 0);
}

#[test]
fn sample_refuses_bad_spec_values_naming_them() {
    let cases = [
        (
            serde_json::json!({"deviations": {"heat_gian": at(1, 0.01)}}),
            "unknown quantity 'heat_gian'",
        ),
        (
            serde_json::json!({"deviations": {"Lt": [0.01, 0.02]}}),
            "deviations.Lt: needs 12 values (one per tube), got 2",
        ),
        (
            serde_json::json!({"open_loop_s": -1.0}),
            "open_loop_s = -1: must be a number of seconds",
        ),
        (
            serde_json::json!({"closed_loop_s": 0.1}),
            "closed_loop_s = 0.1: must be a number of seconds",
        ),
        (
            serde_json::json!({"noise_seed": 4_000_000_000u64}),
            "noise_seed = 4000000000: must be at most 2147483647",
        ),
        (
            serde_json::json!({"noise_rms": -1e-5}),
            "noise_rms = -0.00001: must be >= 0",
        ),
        (serde_json::json!({"a0": [1, 2, 3]}), "unknown field `a0`"),
        (
            serde_json::json!({"controllers": "mine"}),
            "controllers = 'mine': must be 'nominal' or 'own'",
        ),
        (
            serde_json::json!({"plant_fmu": "/nonexistent/AnnularRijke.fmu"}),
            "/nonexistent/AnnularRijke.fmu: no such FMU",
        ),
    ];
    for (extra, want) in cases {
        let out = sample(&spec(extra.clone()), &[]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{extra}: {stderr}");
        assert!(stderr.contains(want), "{extra}: {stderr:?} lacks {want:?}");
    }
}

#[test]
fn sample_reports_an_unphysical_rig_as_a_row_with_exit_status_3() {
    // Tube 1's microphone moved onto its grid (xm = 0.045 m x 2 = xg).
    let out = sample(
        &spec(serde_json::json!({"deviations": {"xm": at(1, 1.0)}})),
        &[],
    );
    assert_eq!(out.status.code(), Some(3));
    let r = row(&out);
    assert_eq!(r["status"], "invalid_rig");
    let why = r["error"].as_str().unwrap();
    assert!(why.contains("tube 1") && why.contains("xm"), "{why}");
    // A length that is not positive is named with its tube.
    let out = sample(
        &spec(serde_json::json!({"deviations": {"Lt": at(5, -1.5)}})),
        &[],
    );
    assert_eq!(out.status.code(), Some(3));
    let why = row(&out)["error"].as_str().unwrap().to_string();
    assert!(why.contains("tube 5 Lt"), "{why}");
}

#[test]
fn sample_starts_are_the_scenario_and_the_rig_of_the_spec() {
    let out = sample(
        &spec(serde_json::json!({
            "deviations": {"heat_gain": at(1, 0.01), "ct": at(1, 0.0)},
            "open_loop_s": 4.0, "a0_pa": [10.0, 20.0, 30.0], "noise_seed": 77
        })),
        &["--starts"],
    );
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let starts: Vec<&str> = text.lines().collect();
    for want in [
        "ModalLQG.t_on_m5c=4",
        "ModalLQG.t_on_m5s=4",
        "ModalLQG.t_on_m6c=4",
        "ModalLQG.enable_m6c=true",
        "AnnularRijke.a0_m5s=20",
        "AnnularRijke.noise_seed=77",
        "AnnularRijke.tube_heat_gain[1]=0.505",
        "AnnularRijke.tube_heat_gain[12]=0.5",
    ] {
        assert!(starts.contains(&want), "{want} not in {starts:?}");
    }
    // A quantity without deviation is left to the FMU's defaults.
    assert!(!text.contains("tube_ct"), "{text}");
}

/// The eigenvalue columns of a sample come from the plant FMU's `eig_*` calculated
/// parameters: those of the library's `unstable_modes` of the same rig (an asymmetric one, so
/// the pair splits).
#[test]
fn sample_eigenvalues_are_the_rigs() {
    let out = sample(
        &spec(serde_json::json!({
            "deviations": {"heat_gain": at(3, 0.02), "Lt": at(7, -0.004)},
        })),
        &[],
    );
    let r = ok_row(&out);
    let mut rig = rijke_model::rig::RigParams::hot();
    rig.tubes[2].heat_gain *= 1.02;
    rig.tubes[6].lt *= 1.0 - 0.004;
    let modes = rijke_model::plant::modes::unstable_modes(&rig).unwrap();
    let labels: Vec<&str> = modes.iter().map(|m| m.label.as_str()).collect();
    assert_eq!(r["eig_labels"], labels.join(","), "{r}");
    for m in modes.iter().filter(|m| m.label != "other") {
        assert_eq!(
            r[format!("{}_freq_hz", m.label)].as_f64(),
            Some(m.freq_hz),
            "{r}"
        );
        assert_eq!(
            r[format!("{}_growth_rate_per_s", m.label)].as_f64(),
            Some(m.growth_rate),
            "{r}"
        );
    }
    assert!(r["m5_split_hz"].as_f64().unwrap() > 1e-3, "{r}");
}

/// The nominal rig from the paper's start (50/50/100 Pa) reaches the cos 6 cycle, which
/// holds the m = 5 pair down; from 50/50/1 Pa the spinning m = 5 cycle (README: Figs. 13
/// and 14); the nominal controllers stabilise both.
#[test]
fn nominal_samples_reach_the_known_limit_cycles_and_the_controllers_stabilise_them() {
    for (a0, want) in [
        ([50.0, 50.0, 100.0], "cos6"),
        ([50.0, 50.0, 1.0], "spinning_m5"),
    ] {
        let out = sample(
            &spec(serde_json::json!({"open_loop_s": 10.0, "closed_loop_s": 2.0, "a0_pa": a0})),
            &[],
        );
        let r = ok_row(&out);
        assert_eq!(r["status"], "ok");
        assert_eq!(r["ol_type"], want, "{r}");
        assert_eq!(r["cl_stable"], true, "{r}");
        assert_eq!(r["cl_growing"], false, "{r}");
        assert!(r["cl_reduction_db"].as_f64().unwrap() > 60.0, "{r}");
        // The symmetric rig's m = 5 pair is degenerate; m = 5 and m = 6 grow.
        assert!(r["m5_split_hz"].as_f64().unwrap() < 1e-6, "{r}");
        for m in ["m5a", "m5b", "m6"] {
            assert!(
                r[format!("{m}_growth_rate_per_s")].as_f64().unwrap() > 0.0,
                "{r}"
            );
        }
    }
}

/// `"controllers": "own"`: the sample designs controllers for its own (asymmetric) rig and
/// closes the loop with them: stable, and not the nominal run.
#[test]
fn a_sample_with_its_own_design_closes_the_loop_with_it() {
    let gains: Vec<f64> = (0..12).map(|k| 0.005 * ((k as f64) * 2.1).sin()).collect();
    let base = serde_json::json!({"open_loop_s": 3.0, "closed_loop_s": 2.0,
        "deviations": {"heat_gain": gains}});
    let mut own = base.clone();
    own["controllers"] = "own".into();
    let (r_nom, r_own) = (
        row(&sample(&spec(base), &[])),
        row(&sample(&spec(own), &[])),
    );
    assert_eq!(r_nom["controllers"], "nominal", "{r_nom}");
    assert!(r_nom["design_s"].is_null(), "{r_nom}");
    assert_eq!(r_own["controllers"], "own", "{r_own}");
    assert!(r_own["design_s"].as_f64().unwrap() > 0.0, "{r_own}");
    for r in [&r_nom, &r_own] {
        assert_eq!(r["status"], "ok", "{r}");
        assert_eq!(r["cl_stable"], true, "{r}");
    }
    // The same rig and noise: only the controllers differ.
    assert_eq!(r_nom["ol_m6c_pa"], r_own["ol_m6c_pa"]);
    assert_ne!(r_nom["cl_end_m6c_pa"], r_own["cl_end_m6c_pa"]);
}
