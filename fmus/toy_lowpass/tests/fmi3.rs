//! The toy FMU's FMI 3.0 face through its C ABI: the shared reliability suite of
//! `rijke_fmi_test_support::fmi3::suite` (misuse matrix over all 75 functions, NULL
//! pointers, bad references and values, FMU states and foreign blobs, FMI 3.0 = FMI 2.0 bit
//! for bit, threads, fuzzing) plus the toy's own cases (discard, model error, strings).
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use rijke_fmi_export::{Layout, Variables};
use rijke_fmi_test_support::fmi3::suite::{self, Subject};
use rijke_fmi_test_support::fmi3::*;
use rijke_fmi_test_support::rng::fuzz_calls;
use std::sync::OnceLock;
use toy_lowpass::{LowPass, LowPassVars};

const H: f64 = 0.01;

fn layout() -> &'static Layout {
    static L: OnceLock<Layout> = OnceLock::new();
    L.get_or_init(|| Layout::new(LowPassVars::declarations()))
}

fn input(k: usize) -> Vec<f64> {
    vec![(k as f64 * 0.37).sin() + 0.25]
}

fn subject() -> &'static Subject {
    static S: OnceLock<Subject> = OnceLock::new();
    S.get_or_init(|| {
        Subject::new(
            "toy_lowpass",
            rijke_fmi_test_support::so_path("toy_lowpass").expect("libtoy_lowpass.so"),
            rijke_fmi_export::fmi3::instantiation_token::<LowPass>(),
            rijke_fmi_export::fmi2::guid::<LowPass>(),
            layout(),
            None,
            H,
            &["u"],
            input,
            &["y", "y_gain"],
        )
    })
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
    assert_eq!(table.len(), 4 * 72);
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
        &rijke_fmi_export::fmi3::model_description_xml::<LowPass>(),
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
    suite::faces_agree(subject(), 200);
}

#[test]
fn fmi3_threads() {
    suite::threads(subject(), 200);
}

#[test]
fn fmi3_fuzz() {
    let n = fuzz_calls(20_000);
    println!("| fuzz | {} |", suite::fuzz(subject(), n, 0x70f3_0000_0001));
}

fn fmu() -> Fmu {
    subject().fmu()
}

/// A discarded step leaves the instance as before the call: still in StepMode, same time,
/// same outputs; a shorter step then works.
#[test]
fn fmi3_discard_keeps_step_mode() {
    let f = fmu();
    assert_eq!(f.set_f64(&[f.vr("max_step")], &[0.05]), OK);
    f.init();
    assert_eq!(f.set_f64(&[f.vr("u")], &[1.0]), OK);
    assert_eq!(f.step(0.0, 0.05), OK);
    let before = f.get_f64(&[0, f.vr("y"), f.vr("y_gain")]).unwrap();
    let snap = f.snapshot_bytes();
    f.rec.clear();
    let (s, o) = f.step_out(0.05, 0.1);
    assert_eq!(s, DISCARD);
    assert_eq!(o.last_successful_time, 0.05);
    assert_eq!(
        (
            o.event_handling_needed,
            o.early_return,
            o.terminate_simulation
        ),
        (0, 0, 0)
    );
    assert!(f.rec.take().iter().any(|e| e.status == DISCARD
        && e.category == "logStatusDiscard"
        && e.msg.contains("max_step")));
    assert_eq!(f.get_f64(&[0, f.vr("y"), f.vr("y_gain")]).unwrap(), before);
    assert_eq!(f.snapshot_bytes(), snap, "a discarded step changes nothing");
    assert_eq!(
        f.step(0.05, 0.05),
        OK,
        "still in StepMode: {}",
        f.rec.dump()
    );
    assert_eq!(f.terminate(), OK);
}

/// A failure of the model itself: fmi3Error and Terminated (getters still work), Reset
/// recovers.
#[test]
fn fmi3_model_error_enters_terminated() {
    let f = fmu();
    f.init();
    assert_eq!(f.set_f64(&[f.vr("u")], &[1e13]), OK);
    let s = f.step(0.0, 0.1);
    suite::assert_rejected(
        &f,
        s,
        &["fmi3DoStep", "'u'", "[-1e12, 1e12]"],
        "model error",
    );
    assert!(
        f.get_f64(&[f.vr("y")]).is_ok(),
        "getters work in Terminated"
    );
    assert_eq!(f.step(0.0, 0.1), ERROR);
    assert!(f
        .rec
        .contains(&["fmi3DoStep", "illegal call in state Terminated"]));
    subject().check_recovery(&f, "after a model error");
}

/// Model-level validation: at ExitInitializationMode (Terminated after it) and for a
/// tunable in StepMode (reverted, Terminated).
#[test]
fn fmi3_validation() {
    let f = fmu();
    assert_eq!(f.set_f64(&[f.vr("tau")], &[5e5]), OK);
    assert_eq!(f.enter(), OK);
    let s = f.exit();
    suite::assert_rejected(
        &f,
        s,
        &["fmi3ExitInitializationMode", "invalid parameters", "'tau'"],
        "exit",
    );
    assert_eq!(f.reset(), OK);
    f.init();
    let s = f.set_f64(&[f.vr("tau")], &[2e5]);
    suite::assert_rejected(&f, s, &["'tau'", "valid range"], "tunable");
    assert_eq!(f.get_f64(&[f.vr("tau")]).unwrap(), vec![0.5], "reverted");
    subject().check_recovery(&f, "after validation errors");
}

/// Strings, Booleans and Int32 through the FMI 3.0 types.
#[test]
fn fmi3_types() {
    let f = fmu();
    let label = f.vr("label");
    assert_eq!(f.set_string(&[label], &["50% done, %s %n"]), OK);
    assert_eq!(
        f.get_string(&[label, label]).unwrap(),
        vec!["50% done, %s %n"; 2]
    );
    assert_eq!(f.set_bool(&[f.vr("enabled")], &[false]), OK);
    f.init();
    assert_eq!(f.get_bool(&[f.vr("enabled")]).unwrap(), vec![0]);
    assert_eq!(f.set_f64(&[f.vr("u")], &[1.0]), OK);
    assert_eq!(f.step(0.0, 0.1), OK);
    assert_eq!(
        f.get_f64(&[f.vr("y")]).unwrap(),
        vec![0.0],
        "disabled filter holds y"
    );
    assert_eq!(f.set_bool(&[f.vr("enabled")], &[true]), OK);
    assert_eq!(f.step(0.1, 0.1), OK);
    assert_eq!(f.get_i32(&[f.vr("steps")]).unwrap(), vec![2]);
    assert_eq!(f.get_bool(&[f.vr("enabled")]).unwrap(), vec![1]);
    assert_eq!(f.get_f64(&[0]).unwrap(), vec![0.2]);
    // a fixed parameter in StepMode
    let s = f.set_f64(&[f.vr("y0")], &[0.3]);
    suite::assert_rejected(&f, s, &["'y0'", "cannot be set in state StepMode"], "fixed");
}

/// The experiment of EnterInitializationMode: start time, stop time, time checks.
#[test]
fn fmi3_experiment_and_time_checks() {
    let f = fmu();
    assert_eq!(f.enter_with(Some(1e-6), 1.0, Some(1.05)), OK);
    assert_eq!(f.exit(), OK);
    assert_eq!(f.get_f64(&[0]).unwrap(), vec![1.0]);
    assert_eq!(f.step(1.0, 0.01), OK);
    assert_eq!(f.step(1.0099999999999998, 0.01), OK, "fmpy-style jitter");
    let s = f.step(1.02, 0.04);
    suite::assert_rejected(&f, s, &["past the stop time"], "stop time");
    for (t, h, what) in [
        (0.0, 0.01, "differs from the FMU time"),
        (1.02, 0.0, "communicationStepSize"),
        (1.02, -0.01, "communicationStepSize"),
        (1.02, f64::NAN, "communicationStepSize"),
        (f64::NAN, 0.01, "differs from the FMU time"),
    ] {
        assert_eq!(f.reset(), OK);
        assert_eq!(f.enter_with(None, 1.0, None), OK);
        assert_eq!(f.exit(), OK);
        assert_eq!(f.step(1.0, 0.02), OK);
        let s = f.step(t, h);
        suite::assert_rejected(&f, s, &["fmi3DoStep", what], what);
    }
    assert_eq!(f.reset(), OK);
    for (start, stop, what) in [
        (f64::NAN, None, "startTime"),
        (f64::INFINITY, None, "startTime"),
        (1.0, Some(0.5), "stopTime"),
        (0.0, Some(f64::NAN), "stopTime"),
    ] {
        let s = f.enter_with(None, start, stop);
        suite::assert_rejected(&f, s, &["fmi3EnterInitializationMode", what], what);
        assert_eq!(f.reset(), OK);
    }
}
