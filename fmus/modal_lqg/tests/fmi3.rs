//! The ModalLQG FMU's FMI 3.0 face through its C ABI: the shared reliability suite of
//! `rijke_fmi_test_support::fmi3::suite` (misuse matrix over all 75 functions, NULL
//! pointers, bad references, NaN/Inf and out-of-range parameters and inputs, FMU states
//! with corrupted, truncated, empty, foreign and FMI 2.0 blobs, FMI 3.0 = FMI 2.0 bit for
//! bit, 8 threads, fuzzing) and the controller's own cases (resources, enormous step,
//! non-finite controller internals in an FMU state).
//!
//! `cargo test --release -p modal-lqg-fmu --test fmi3 -- --nocapture` prints tables.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use rijke_fmi_export::{Layout, Variables};
use rijke_fmi_test_support::blob;
use rijke_fmi_test_support::fmi3::suite::{self, resource_path, Foreign, Subject};
use rijke_fmi_test_support::fmi3::*;
use rijke_fmi_test_support::rng::fuzz_calls;
use rijke_fmu_models::controller::{ControllerVars, ModalLqg};
use rijke_fmu_models::plant::{AnnularRijke, PlantVars};
use std::path::PathBuf;
use std::ptr;
use std::sync::OnceLock;

const H: f64 = 1.0 / 8192.0;

fn layout() -> &'static Layout {
    static L: OnceLock<Layout> = OnceLock::new();
    L.get_or_init(|| Layout::new(ControllerVars::declarations()))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rijke-fmi3-ctl-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A resources directory with the hot rig's design (computed once per process).
fn resources() -> PathBuf {
    static R: OnceLock<PathBuf> = OnceLock::new();
    R.get_or_init(|| {
        let d = rijke_model::control::design::design(&rijke_model::rig::RigParams::hot()).unwrap();
        let dir = tmp("good");
        std::fs::write(dir.join("design.json"), serde_json::to_vec(&d).unwrap()).unwrap();
        dir
    })
    .clone()
}

/// Microphone pressures at step k (a spinning m = 5 and a standing m = 6 wave).
fn input(k: usize) -> Vec<f64> {
    let t = k as f64 * H;
    (0..12)
        .map(|i| {
            let th = i as f64 * std::f64::consts::PI / 6.0;
            let w = 2.0 * std::f64::consts::PI * 557.0 * t;
            80.0 * (5.0 * th - w).cos() + 50.0 * (6.0 * th).cos() * (w * 1.005).sin()
        })
        .collect()
}

fn plant() -> Foreign {
    static L: OnceLock<Layout> = OnceLock::new();
    Foreign {
        so: build_other("annular-rijke-fmu", "AnnularRijke"),
        token: rijke_fmi_export::fmi3::instantiation_token::<AnnularRijke>(),
        guid: rijke_fmi_export::fmi2::guid::<AnnularRijke>(),
        resources: None,
        layout: L.get_or_init(|| Layout::new(PlantVars::declarations())),
    }
}

fn subject() -> &'static Subject {
    static S: OnceLock<Subject> = OnceLock::new();
    S.get_or_init(|| {
        Subject::new(
            "ModalLQG",
            own_so(env!("CARGO_PKG_NAME"), "ModalLQG"),
            rijke_fmi_export::fmi3::instantiation_token::<ModalLqg>(),
            rijke_fmi_export::fmi2::guid::<ModalLqg>(),
            layout(),
            Some(resources()),
            H,
            &["p_mic"],
            input,
            &[
                "v_act", "y_m5c", "y_m5s", "y_m6c", "u_m5c", "u_m5s", "u_m6c",
            ],
        )
        .with_foreign(plant())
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
        &rijke_fmi_export::fmi3::model_description_xml::<ModalLqg>(),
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
    suite::faces_agree(subject(), 2000);
}

#[test]
fn fmi3_threads() {
    suite::threads(subject(), 200);
}

#[test]
fn fmi3_fuzz() {
    let n = fuzz_calls(8000);
    println!(
        "| fuzz | {} |",
        suite::fuzz(subject(), n, 0x5eed_c0c0_abcd_0001)
    );
}

/// Resources: NULL, a missing or malformed design file make Instantiate return NULL with a
/// message naming the file; a `file:` URI is accepted as well as a path.
#[test]
fn fmi3_resources() {
    let a = subject().api();
    let tok = &subject().token;
    let malformed = tmp("malformed");
    std::fs::write(malformed.join("design.json"), b"{\"modes\": [1, 2,").unwrap();
    let no_file = tmp("nofile");
    let cases: Vec<(&str, Option<String>, Vec<&str>)> = vec![
        ("no resourcePath", None, vec!["design.json"]),
        (
            "missing design.json",
            Some(resource_path(&no_file)),
            vec!["cannot read design file", "nofile/design.json"],
        ),
        (
            "malformed design.json",
            Some(resource_path(&malformed)),
            vec!["malformed/design.json", "is malformed"],
        ),
        (
            "relative path",
            Some("resources/".into()),
            vec!["design.json"],
        ),
    ];
    for (what, res, needles) in cases {
        let (c, rec) = instantiate_raw(&a, tok, res.as_deref(), false);
        assert!(c.is_null(), "{what}: Instantiate must return NULL");
        let errs = rec.errors();
        assert!(
            errs.iter()
                .any(|m| m.contains("fmi3InstantiateCoSimulation")
                    && needles.iter().all(|n| m.contains(n))),
            "{what}: no message with {needles:?}: {errs:#?}"
        );
    }
    for res in [
        resource_path(&resources()),
        file_uri(&resources()),
        resources().display().to_string(),
    ] {
        let (c, rec) = instantiate_raw(&a, tok, Some(&res), true);
        assert!(!c.is_null(), "{res}: {}", rec.dump());
        let f = Fmu {
            api: a,
            c,
            rec,
            layout: layout(),
        };
        f.init();
        assert_eq!(
            subject().run(&f, 0.0, 0, 3).0,
            subject().reference(3),
            "{res}"
        );
    }
}

/// An enormous communication step must not hang the controller: fmi3Discard, still in
/// StepMode with nothing changed; normal steps continue the clean run.
#[test]
fn fmi3_enormous_step_is_discarded() {
    let s = subject();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let f = fmu();
        f.init();
        let (_, t) = s.run(&f, 0.0, 0, 2);
        let snap = f.snapshot_bytes();
        for h in [1e300, f64::MAX, 1e7] {
            f.rec.clear();
            let (st, o) = f.step_out(t, h);
            assert_eq!(st, DISCARD, "h = {h}: {}", f.rec.dump());
            assert_eq!(o.last_successful_time, t);
            assert!(
                f.rec.contains(&["fmi3DoStep", "controller samples"]),
                "{}",
                f.rec.dump()
            );
            assert_eq!(f.snapshot_bytes(), snap);
        }
        assert_eq!(s.run(&f, t, 2, 3).0, s.reference(5)[2 * 12..].to_vec());
        tx.send(()).unwrap();
    });
    rx.recv_timeout(std::time::Duration::from_secs(60))
        .expect("DoStep with an enormous step hangs");
}

/// Offsets in the controller's model bytes (see `ModalLqg::save_state`): start time,
/// sample counter, 3 held pressures, 3 held commands, then per mode `enabled` (1 byte),
/// `t_on` and the estimator state.
const MODE0_T_ON: usize = 16 + 48 + 1;
const MODE0_Z0: usize = MODE0_T_ON + 8;

/// Corrupted controller internals (checksum recomputed): a NaN/Inf in an estimator state or
/// a switch-on time is rejected at DeserializeFMUState with a message naming it (before,
/// such a state was accepted and the estimator silently reset to zero on the next step).
#[test]
fn fmi3_nonfinite_controller_internals_rejected() {
    let s = subject();
    let f = fmu();
    f.init();
    let (_, t) = s.run(&f, 0.0, 0, 7);
    let good = f.snapshot_bytes();
    let (cont, _) = s.run(&f, t, 7, 5);
    let z_last = blob::decode(&good, blob::MAGIC_FMI3, &s.token, layout())
        .model
        .len()
        - 8;
    let cases: Vec<(&str, usize, f64, Vec<&str>)> = vec![
        (
            "first estimator state NaN",
            MODE0_Z0,
            f64::NAN,
            vec!["z[0]", "NaN", "not finite"],
        ),
        (
            "first estimator state -Inf",
            MODE0_Z0 + 8,
            f64::NEG_INFINITY,
            vec!["z[1]", "-inf", "not finite"],
        ),
        (
            "last estimator state Inf",
            z_last,
            f64::INFINITY,
            vec!["estimator state", "inf", "not finite"],
        ),
        (
            "switch-on time NaN",
            MODE0_T_ON,
            f64::NAN,
            vec!["t_on", "NaN", "not finite"],
        ),
    ];
    for (what, at, x, needles) in cases {
        let b = blob::craft(&good, blob::MAGIC_FMI3, &s.token, layout(), |st| {
            st.model[at..at + 8].copy_from_slice(&x.to_le_bytes())
        });
        f.rec.clear();
        let mut st: fmi3FMUState = ptr::null_mut();
        let r = f.deserialize(&b, &mut st);
        assert!(st.is_null(), "{what}: *FMUState set");
        let mut n = vec![
            "fmi3DeserializeFMUState",
            "model state rejected",
            "controller state",
        ];
        n.extend(needles);
        suite::assert_rejected(&f, r, &n, what);
        // the instance recovers with its good state and continues the clean run
        assert_eq!(f.load_blob(&good), OK, "{}", f.rec.dump());
        assert_eq!(s.run(&f, t, 7, 5).0, cont, "{what}");
        assert_eq!(f.load_blob(&good), OK);
    }
    // a finite but unusual internal is accepted
    let b = blob::craft(&good, blob::MAGIC_FMI3, &s.token, layout(), |st| {
        st.model[MODE0_Z0..MODE0_Z0 + 8].copy_from_slice(&1e3f64.to_le_bytes())
    });
    assert_eq!(f.load_blob(&b), OK, "{}", f.rec.dump());
    let (other, _) = s.run(&f, t, 7, 5);
    assert_ne!(other, cont, "the crafted estimator state is used");
}

/// Tunable parameters changed while stepping (Boolean enables, Float64 switch-on times)
/// through the FMI 3.0 face give the FMI 2.0 face's run bit for bit; a rejected tunable
/// (out of range) is reverted and terminates the FMI 3.0 instance.
#[test]
fn fmi3_tunables_equal_fmi2() {
    let s = subject();
    let f3 = fmu();
    f3.init();
    let f2 = s.fmu2();
    f2.init();
    let vr2 = |n: &str| rijke_fmi_test_support::vr_in(layout(), n);
    let (in2, out2) = (s.scalars(s.inputs), s.scalars(s.outputs));
    let mut t = 0.0;
    let (mut b3, mut b2) = (Vec::new(), Vec::new());
    for (k, (enable, t_on)) in [(false, 0.0), (true, 0.01), (true, 0.0), (false, 0.0)]
        .into_iter()
        .enumerate()
    {
        assert_eq!(f3.set_bool(&[f3.vr("enable_m5s")], &[enable]), OK);
        assert_eq!(f3.set_f64(&[f3.vr("t_on_m6c")], &[t_on]), OK);
        assert_eq!(f2.set_boolean(&[vr2("enable_m5s")], &[enable as i32]), 0);
        assert_eq!(f2.set_real(&[vr2("t_on_m6c")], &[t_on]), 0);
        let (b, t3) = s.run(&f3, t, 100 * k, 100);
        b3.extend(b);
        let (b, _) = f2.run_bits(&in2, input, &out2, (t, H), 100 * k, 100);
        b2.extend(b);
        t = t3;
    }
    assert!(b3 == b2, "tunable changes differ between the faces");
    let r = f3.set_f64(&[f3.vr("t_on_m5c")], &[2e9]);
    suite::assert_rejected(
        &f3,
        r,
        &["fmi3SetFloat64", "'t_on_m5c'"],
        "t_on out of range",
    );
    assert_eq!(f3.get_f64(&[f3.vr("t_on_m5c")]).unwrap(), vec![0.0]);
}
