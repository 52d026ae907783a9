//! The AnnularRijke FMU's FMI 3.0 face through its C ABI: the shared reliability suite of
//! `rijke_fmi_test_support::fmi3::suite` (misuse matrix over all 75 functions, NULL
//! pointers, bad references, NaN/Inf and out-of-range parameters and inputs, FMU states
//! with corrupted, truncated, empty, foreign and FMI 2.0 blobs, FMI 3.0 = FMI 2.0 bit for
//! bit, 8 threads, fuzzing) and the plant's own cases (blown-up state, enormous step,
//! unusable model state, geometry validation).
//!
//! `cargo test --release -p annular-rijke-fmu --test fmi3 -- --nocapture` prints tables.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use rijke_fmi_export::{Layout, Variables};
use rijke_fmi_test_support::blob;
use rijke_fmi_test_support::fmi3::suite::{self, Foreign, Subject};
use rijke_fmi_test_support::fmi3::*;
use rijke_fmi_test_support::rng::fuzz_calls;
use rijke_fmu_models::controller::{ControllerVars, ModalLqg};
use rijke_fmu_models::plant::{AnnularRijke, PlantVars};
use std::ptr;
use std::sync::OnceLock;

const H: f64 = 1.0 / 8192.0;

fn layout() -> &'static Layout {
    static L: OnceLock<Layout> = OnceLock::new();
    L.get_or_init(|| Layout::new(PlantVars::declarations()))
}

/// Voltages of step k (deterministic, within the declared range).
fn input(k: usize) -> Vec<f64> {
    (0..6)
        .map(|j| 0.3 * ((k * (j + 1)) as f64 * 0.37).sin())
        .collect()
}

/// The controller FMU (built on demand) with a design in a temporary resources directory.
fn controller() -> Foreign {
    static L: OnceLock<Layout> = OnceLock::new();
    let dir = std::env::temp_dir().join(format!("rijke-fmi3-plant-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let design = rijke_model::control::design::design(&rijke_model::rig::RigParams::hot()).unwrap();
    std::fs::write(
        dir.join("design.json"),
        serde_json::to_vec(&design).unwrap(),
    )
    .unwrap();
    Foreign {
        so: build_other("modal-lqg-fmu", "ModalLQG"),
        token: rijke_fmi_export::fmi3::instantiation_token::<ModalLqg>(),
        guid: rijke_fmi_export::fmi2::guid::<ModalLqg>(),
        resources: Some(dir),
        layout: L.get_or_init(|| Layout::new(ControllerVars::declarations())),
    }
}

fn subject() -> &'static Subject {
    static S: OnceLock<Subject> = OnceLock::new();
    S.get_or_init(|| {
        Subject::new(
            "AnnularRijke",
            own_so(env!("CARGO_PKG_NAME"), "AnnularRijke"),
            rijke_fmi_export::fmi3::instantiation_token::<AnnularRijke>(),
            rijke_fmi_export::fmi2::guid::<AnnularRijke>(),
            layout(),
            None,
            H,
            &["v_act"],
            input,
            &["p_mic", "p_m5c", "p_m5s", "p_m6c"],
        )
        .with_foreign(controller())
    })
}

fn fmu() -> Fmu {
    subject().fmu()
}

#[test]
fn fmi3_exports() {
    suite::exports(subject());
}

#[test]
fn fmi3_instantiate_arguments() {
    suite::instantiate_arguments(subject());
    // A resource path the plant cannot use is only a warning (it needs no resources).
    let (c, rec) = instantiate_raw(
        &subject().api(),
        &subject().token,
        Some("relative/dir"),
        true,
    );
    assert!(!c.is_null(), "{}", rec.dump());
    assert!(
        rec.contains(&["resourcePath", "not an absolute path"]),
        "{}",
        rec.dump()
    );
    // SAFETY: live instance, freed once.
    unsafe { (subject().api().free_instance)(c) };
}

#[test]
fn fmi3_misuse_matrix() {
    let table = suite::misuse_matrix(subject());
    println!("| state | function | calling sequence | status | first error message |");
    println!("|---|---|---|---|---|");
    for l in &table {
        println!("{l}");
    }
}

#[test]
fn fmi3_terminated_after_error() {
    suite::terminated_after_error(subject());
}

#[test]
fn fmi3_logging() {
    suite::logging(subject());
}

#[test]
fn fmi3_description_matches_face() {
    suite::description_matches(
        subject(),
        &rijke_fmi_export::fmi3::model_description_xml::<AnnularRijke>(),
    );
}

#[test]
fn fmi3_null_pointers() {
    suite::null_pointers(subject());
}

#[test]
fn fmi3_bad_references() {
    suite::bad_references(subject());
}

#[test]
fn fmi3_bad_values() {
    for row in suite::bad_values(subject()) {
        println!("{row}");
    }
}

#[test]
fn fmi3_fmu_states() {
    for row in suite::fmu_states(subject()) {
        println!("{row}");
    }
}

#[test]
fn fmi3_equals_fmi2() {
    suite::faces_agree(subject(), 400);
}

#[test]
fn fmi3_threads() {
    suite::threads(subject(), 40);
}

#[test]
fn fmi3_fuzz() {
    let n = fuzz_calls(1000);
    println!(
        "| fuzz | {} |",
        suite::fuzz(subject(), n, 0x5eed_3333_abcd_0001)
    );
}

fn craft(b: &[u8], edit: impl FnOnce(&mut rijke_fmi_export::core::snapshot::Snapshot)) -> Vec<u8> {
    blob::craft(b, blob::MAGIC_FMI3, &subject().token, layout(), edit)
}

/// Replace every number in every array named "z" of the model's JSON state by `x`.
fn scale_z(model: &mut Vec<u8>, x: f64) {
    fn walk(v: &mut serde_json::Value, x: f64) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, e) in m.iter_mut() {
                    if k == "z" {
                        if let serde_json::Value::Array(a) = e {
                            for n in a.iter_mut() {
                                *n = serde_json::json!(x);
                            }
                        }
                    } else {
                        walk(e, x);
                    }
                }
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(|e| walk(e, x)),
            _ => {}
        }
    }
    let mut v: serde_json::Value = serde_json::from_slice(model).expect("model state is JSON");
    walk(&mut v, x);
    *model = serde_json::to_vec(&v).unwrap();
}

/// A finite but enormous state: the step overflows, fmi3Discard naming the problem; the
/// instance stays in StepMode with its state, outputs and time unchanged (FMI 3.0: a
/// discarded step leaves the instance as before the call).
#[test]
fn fmi3_blown_up_state_is_discarded() {
    let s = subject();
    let f = fmu();
    f.init();
    let (_, t) = s.run(&f, 0.0, 0, 1);
    let mut good: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut good), OK);
    let blown = craft(&f.snapshot_bytes(), |st| scale_z(&mut st.model, 1e308));
    assert_eq!(f.load_blob(&blown), OK, "{}", f.rec.dump());
    let before = f.get_f64(&s.output_vrs()).unwrap();
    let snap = f.snapshot_bytes();
    f.rec.clear();
    let (st, o) = f.step_out(t, H);
    assert_eq!(st, DISCARD, "{}", f.rec.dump());
    assert_eq!(o.last_successful_time, t);
    assert!(
        f.rec
            .contains(&["fmi3DoStep", "step discarded", "not finite"]),
        "{}",
        f.rec.dump()
    );
    let y = f.get_f64(&s.output_vrs()).unwrap();
    assert!(y.iter().all(|x| x.is_finite()), "{y:?}");
    assert_eq!(y, before);
    assert_eq!(
        f.snapshot_bytes(),
        snap,
        "the discarded step changed the instance"
    );
    // still in StepMode: the master goes back to its saved state and continues
    assert_eq!(f.set_state(good), OK);
    assert_eq!(s.run(&f, t, 1, 3).0, s.reference(4)[15..].to_vec());
    assert_eq!(f.free_state(&mut good), OK);
}

/// An enormous communication step does not hang: discarded, still in StepMode, a normal
/// step afterwards continues the clean run.
#[test]
fn fmi3_enormous_step_is_discarded() {
    let s = subject();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let f = fmu();
        f.init();
        let (_, t) = s.run(&f, 0.0, 0, 2);
        for h in [1e300, f64::MAX, 1e7] {
            f.rec.clear();
            let (st, o) = f.step_out(t, h);
            assert_eq!(st, DISCARD, "h = {h}: {}", f.rec.dump());
            assert_eq!(o.last_successful_time, t);
            assert!(
                f.rec.contains(&["fmi3DoStep", "internal steps"]),
                "{}",
                f.rec.dump()
            );
        }
        assert_eq!(s.run(&f, t, 2, 3).0, s.reference(5)[2 * 15..].to_vec());
        tx.send(()).unwrap();
    });
    rx.recv_timeout(std::time::Duration::from_secs(120))
        .expect("DoStep with an enormous step hangs");
}

/// Model bytes that are not a plant state: SetFMUState fails in the model (Error,
/// Terminated, naming the problem); Reset or a good state recovers.
#[test]
fn fmi3_unusable_model_state() {
    let s = subject();
    let f = fmu();
    f.init();
    let good_blob = f.snapshot_bytes();
    let bad = craft(&good_blob, |st| st.model = b"{not a plant state".to_vec());
    let mut st: fmi3FMUState = ptr::null_mut();
    assert_eq!(
        f.deserialize(&bad, &mut st),
        OK,
        "the layer accepts the envelope"
    );
    f.rec.clear();
    let r = f.set_state(st);
    suite::assert_rejected(
        &f,
        r,
        &["fmi3SetFMUState", "model state rejected", "malformed"],
        "bad model",
    );
    assert_eq!(f.free_state(&mut st), OK);
    assert_eq!(f.load_blob(&good_blob), OK, "{}", f.rec.dump());
    assert_eq!(s.run(&f, 0.0, 0, 3).0, s.reference(3));
    s.check_recovery(&f, "after an unusable model state");
}

/// The geometry checks at ExitInitializationMode: fmi3Error naming the variables,
/// Terminated, Reset recovers.
#[test]
fn fmi3_geometry_validation() {
    let s = subject();
    let f = fmu();
    for (vars, vals, needle) in [
        (["xm", "xg"], [0.2, 0.1], "'xm'"),
        (["R_inner", "R_outer"], [0.5, 0.4], "'R_inner'"),
    ] {
        assert_eq!(f.reset(), OK);
        let vrs: Vec<u32> = vars.iter().map(|v| f.vr(v)).collect();
        assert_eq!(f.set_f64(&vrs, &vals), OK);
        assert_eq!(f.enter(), OK);
        let r = f.exit();
        suite::assert_rejected(
            &f,
            r,
            &["fmi3ExitInitializationMode", "invalid parameters", needle],
            needle,
        );
    }
    // parameters are fixed: not settable in StepMode
    assert_eq!(f.reset(), OK);
    f.init();
    let r = f.set_f64(&[f.vr("T_ds")], &[900.0]);
    suite::assert_rejected(
        &f,
        r,
        &["'T_ds'", "cannot be set in state StepMode"],
        "fixed",
    );
    s.check_recovery(&f, "after validation errors");
}

/// Parameters set through the FMI 3.0 face give the FMI 2.0 face's run (noise and seed).
#[test]
fn fmi3_parameters_equal_fmi2() {
    let s = subject();
    let f3 = fmu();
    assert_eq!(f3.set_i32(&[f3.vr("noise_seed")], &[7]), OK);
    assert_eq!(f3.set_f64(&[f3.vr("noise_rms")], &[1e-3]), OK);
    assert_eq!(f3.set_bool(&[f3.vr("hot")], &[true]), OK);
    f3.init();
    let f2 = s.fmu2();
    let vr2 = |n: &str| rijke_fmi_test_support::vr_in(layout(), n);
    assert_eq!(f2.set_integer(&[vr2("noise_seed")], &[7]), 0);
    assert_eq!(f2.set_real(&[vr2("noise_rms")], &[1e-3]), 0);
    f2.init();
    let (b3, _) = s.run(&f3, 0.0, 0, 50);
    let (b2, _) = f2.run_bits(
        &s.scalars(s.inputs),
        input,
        &s.scalars(s.outputs),
        (0.0, H),
        0,
        50,
    );
    assert!(b3 == b2, "noisy runs differ between the faces");
    assert_ne!(
        b3[..20 * 15].to_vec(),
        s.reference(20),
        "noise changes the run"
    );
}
