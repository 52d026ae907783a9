//! End-to-end tests of the toy FMU through its C ABI: the built `libtoy_lowpass.so` is loaded
//! through `rijke_fmi_sys::fmi2::Functions` (rijke-fmi-test-support) and called exactly as a
//! master would. The recording logger (x86_64 SysV only) is the test-support crate's.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use rijke_fmi_export::fmi2::types::*;
use rijke_fmi_export::Layout;
use rijke_fmi_export::Variables;
use rijke_fmi_test_support::fmi2::status::*;
use rijke_fmi_test_support::fmi2::{api_of, callbacks, instantiate_with, Api, Fmu, Recorder};
use std::ffi::{c_int, CStr, CString};
use std::path::PathBuf;
use std::ptr;
use toy_lowpass::LowPassVars;

/// The cdylib built with this test (cargo writes it to `deps/`; a plain `cargo build` uplifts
/// it to the profile directory): the newest of the two.
fn so_path() -> PathBuf {
    rijke_fmi_test_support::so_path("toy_lowpass")
        .unwrap_or_else(|| panic!("libtoy_lowpass.so not found near the test executable"))
}

fn vr(name: &str) -> u32 {
    let layout = Layout::new(LowPassVars::declarations());
    rijke_fmi_test_support::vr_in(&layout, name)
}

fn guid() -> String {
    rijke_fmi_export::fmi2::guid::<toy_lowpass::LowPass>()
}

fn load() -> Api {
    api_of(&so_path())
}

/// Raw Instantiate call.
fn instantiate_raw(
    api: &Api,
    name: &str,
    fmu_type: c_int,
    guid: &str,
    res: Option<&str>,
    cb: *const fmi2CallbackFunctions,
) -> fmi2Component {
    instantiate_with(api, name, fmu_type, guid, res, cb, true)
}

/// An instance with the toy's resource location.
fn new_fmu() -> Fmu {
    Fmu::new(load(), &guid(), Some("file:///tmp/toy%20res/resources"))
}

/// Setup (stop 10), enter, exit.
fn init(f: &Fmu) {
    f.init_with_stop(Some(10.0));
}

fn real(f: &Fmu, name: &str) -> f64 {
    f.get_real(&[vr(name)]).expect(name)[0]
}

/// Serialize, and check that a buffer one byte too small is refused.
fn serialize(f: &Fmu, s: fmi2FMUstate) -> Vec<u8> {
    let buf = f.serialize(s);
    assert_eq!(f.serialize_into(s, buf.len() - 1), fmi2Error);
    buf
}

/// Run `n` steps of `h` from `t`, accumulating time as fmpy does; returns (y, steps).
fn run(f: &Fmu, t0: f64, h: f64, n: usize) -> (Vec<u64>, f64) {
    let mut t = t0;
    let mut trace = Vec::new();
    for _ in 0..n {
        assert_eq!(f.step(t, h), fmi2OK, "{}", f.rec.dump());
        t += h;
        let v = f.get_real(&[vr("y"), vr("y_gain[2]")]).unwrap();
        trace.extend(v.iter().map(|x| x.to_bits()));
        trace.push(f.get_integer(&[vr("steps")]).unwrap()[0] as u64);
    }
    (trace, t)
}

#[test]
fn types_platform_and_version() {
    let api = load();
    let tp = api.get_types_platform;
    let v = api.get_version;
    // SAFETY: static strings.
    unsafe {
        assert_eq!(CStr::from_ptr(tp()).to_str().unwrap(), "default");
        assert_eq!(CStr::from_ptr(v()).to_str().unwrap(), "2.0");
    }
}

#[test]
fn all_functions_exported() {
    let so = so_path();
    for name in [
        "fmi2GetTypesPlatform",
        "fmi2GetVersion",
        "fmi2SetDebugLogging",
        "fmi2Instantiate",
        "fmi2FreeInstance",
        "fmi2SetupExperiment",
        "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode",
        "fmi2Terminate",
        "fmi2Reset",
        "fmi2GetReal",
        "fmi2GetInteger",
        "fmi2GetBoolean",
        "fmi2GetString",
        "fmi2SetReal",
        "fmi2SetInteger",
        "fmi2SetBoolean",
        "fmi2SetString",
        "fmi2GetFMUstate",
        "fmi2SetFMUstate",
        "fmi2FreeFMUstate",
        "fmi2SerializedFMUstateSize",
        "fmi2SerializeFMUstate",
        "fmi2DeSerializeFMUstate",
        "fmi2GetDirectionalDerivative",
        "fmi2SetRealInputDerivatives",
        "fmi2GetRealOutputDerivatives",
        "fmi2DoStep",
        "fmi2CancelStep",
        "fmi2GetStatus",
        "fmi2GetRealStatus",
        "fmi2GetIntegerStatus",
        "fmi2GetBooleanStatus",
        "fmi2GetStringStatus",
    ] {
        assert!(
            rijke_fmi_test_support::build::exports_symbol(&so, name),
            "missing {name}"
        );
    }
}

#[test]
fn full_calling_sequence_matches_exact_solution() {
    let f = new_fmu();
    assert!(
        f.rec
            .contains(&["resources: Some(\"/tmp/toy res/resources\")"]),
        "{}",
        f.rec.dump()
    );
    assert_eq!(f.set_real(&[vr("tau")], &[0.25]), fmi2OK);
    init(&f);
    assert_eq!(real(&f, "y"), 0.0);
    assert_eq!(f.set_real(&[vr("u")], &[1.0]), fmi2OK);
    let (_, t) = run(&f, 0.0, 0.01, 100);
    let y = real(&f, "y");
    let exact = 1.0 - (-t / 0.25f64).exp();
    assert!((y - exact).abs() < 1e-12, "y = {y}, exact {exact}");
    assert_eq!(real(&f, "y_gain[1]"), y);
    assert_eq!(real(&f, "y_gain[2]"), 2.0 * y);
    assert_eq!(f.get_integer(&[vr("steps")]).unwrap(), vec![100]);
    assert_eq!(f.get_boolean(&[vr("enabled")]).unwrap(), vec![1]);
    // Variable step sizes.
    assert_eq!(f.step(t, 0.5), fmi2OK);
    assert_eq!(f.step(t + 0.5, 0.001), fmi2OK);
    assert_eq!(f.terminate(), fmi2OK);
    assert_eq!(real(&f, "y").to_bits(), real(&f, "y").to_bits());
    assert_eq!(f.step(t + 0.501, 0.01), fmi2Error);
}

#[test]
fn instantiate_rejects_bad_arguments() {
    let api = load();
    let rec = Recorder::default();
    let cb = callbacks(&rec);
    let g = guid();
    assert!(instantiate_raw(&api, "x", 1, "{wrong}", None, &*cb).is_null());
    assert!(rec.contains(&["wrong GUID"]), "{}", rec.dump());
    assert!(instantiate_raw(&api, "x", 0, &g, None, &*cb).is_null());
    assert!(rec.contains(&["fmuType 0"]), "{}", rec.dump());
    assert!(instantiate_raw(&api, "", 1, &g, None, &*cb).is_null());
    assert!(instantiate_raw(&api, "x", 1, &g, None, ptr::null()).is_null());
    let no_logger = fmi2CallbackFunctions {
        logger: None,
        ..*cb
    };
    assert!(instantiate_raw(&api, "x", 1, &g, None, &no_logger).is_null());
    let c = instantiate_raw(&api, "x", 1, &g, None, &*cb);
    assert!(!c.is_null());
    let free = api.free_instance;
    // SAFETY: live instance; NULL is ignored.
    unsafe {
        free(c);
        free(ptr::null_mut());
    }
    for e in rec.take() {
        if e.status == fmi2Error {
            assert_eq!(e.category, "logStatusError");
        }
    }
}

#[test]
fn many_instances_and_threads() {
    let api = load();
    let rec = Recorder::default();
    let cb = callbacks(&rec);
    let g = guid();
    let free = api.free_instance;
    for _ in 0..200 {
        let c = instantiate_raw(&api, "x", 1, &g, None, &*cb);
        assert!(!c.is_null());
        // SAFETY: live instance.
        unsafe { free(c) };
    }
    let handles: Vec<_> = (0..4)
        .map(|i| {
            std::thread::spawn(move || {
                let f = new_fmu();
                init(&f);
                f.set_real(&[vr("u")], &[i as f64]);
                run(&f, 0.0, 0.01, 50).0
            })
        })
        .collect();
    let traces: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_ne!(traces[1], traces[2]);
}

#[test]
fn illegal_calls_return_error_and_keep_state() {
    let f = new_fmu();
    f.rec.take();
    assert_eq!(f.step(0.0, 0.1), fmi2Error);
    assert!(f
        .rec
        .contains(&["fmi2DoStep", "illegal call", "Instantiated"]));
    assert_eq!(f.get_real(&[vr("y")]), Err(fmi2Error));
    assert!(f.rec.contains(&["fmi2GetReal", "Instantiated"]));
    assert_eq!(f.exit(), fmi2Error);
    assert_eq!(f.terminate(), fmi2Error);
    assert_eq!(f.cancel_step(), fmi2Error);
    // Outputs (initial calculated) are not settable in Instantiated.
    assert_eq!(f.set_real(&[vr("y")], &[1.0]), fmi2Error);
    assert!(f
        .rec
        .contains(&["'y'", "cannot be set in state Instantiated"]));
    // Still usable.
    assert_eq!(f.setup(0.0, None), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.setup(0.0, None), fmi2Error);
    assert_eq!(f.enter(), fmi2Error);
    assert_eq!(f.set_real(&[vr("y0")], &[0.5]), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    assert_eq!(real(&f, "y"), 0.5);
    // StepComplete: fixed parameter rejected, tunable and input accepted.
    assert_eq!(f.set_real(&[vr("y0")], &[0.7]), fmi2Error);
    assert!(f.rec.contains(&["'y0'", "StepComplete"]));
    assert_eq!(f.set_real(&[vr("tau"), vr("u")], &[1.0, 2.0]), fmi2OK);
    assert_eq!(f.set_boolean(&[vr("enabled")], &[0]), fmi2OK);
    assert_eq!(f.enter(), fmi2Error);
    assert_eq!(f.cancel_step(), fmi2Error);
    // Unsupported functions.
    let dd = f.api.get_real_output_derivatives;
    // SAFETY: live instance; arguments unused.
    assert_eq!(
        unsafe { dd(f.c, ptr::null(), 0, ptr::null(), ptr::null_mut()) },
        fmi2Error
    );
    assert!(f.rec.contains(&["not supported"]));
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    assert_eq!(real(&f, "y"), 0.5, "disabled filter holds y");
    assert_eq!(f.terminate(), fmi2OK);
    assert_eq!(f.set_real(&[vr("u")], &[1.0]), fmi2Error);
    assert_eq!(f.terminate(), fmi2Error);
    assert_eq!(real(&f, "y"), 0.5);
}

#[test]
fn range_checks_reject_without_error_state() {
    let f = new_fmu();
    f.rec.take();
    assert_eq!(f.set_real(&[vr("tau")], &[-1.0]), fmi2Error);
    assert!(
        f.rec.contains(&["'tau'", "-1", "[1e-6", "1000000"]),
        "{}",
        f.rec.dump()
    );
    assert_eq!(f.set_real(&[vr("u")], &[f64::NAN]), fmi2Error);
    assert_eq!(f.set_real(&[vr("u")], &[f64::INFINITY]), fmi2Error);
    assert_eq!(f.set_real(&[vr("gain[2]")], &[11.0]), fmi2Error);
    // Atomic: the valid first value of a rejected call is not stored either.
    assert_eq!(f.set_real(&[vr("u"), vr("tau")], &[3.0, 0.0]), fmi2Error);
    init(&f);
    assert_eq!(real(&f, "tau"), 0.5);
    assert_eq!(real(&f, "u"), 0.0);
    // Model-level validation of a tunable in StepComplete: rejected and reverted.
    assert_eq!(f.set_real(&[vr("tau")], &[2e5]), fmi2Error);
    assert!(
        f.rec.contains(&["'tau'", "valid range"]),
        "{}",
        f.rec.dump()
    );
    assert_eq!(real(&f, "tau"), 0.5);
    assert_eq!(f.set_real(&[vr("tau")], &[0.1]), fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
}

#[test]
fn validate_at_exit_initialization_keeps_init_mode() {
    let f = new_fmu();
    assert_eq!(f.set_real(&[vr("tau")], &[5e5]), fmi2OK);
    assert_eq!(f.setup(0.0, None), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2Error);
    assert!(f.rec.contains(&["invalid parameters", "'tau'"]));
    assert_eq!(f.set_real(&[vr("tau")], &[5.0]), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
}

#[test]
fn unknown_vr_wrong_type_null_pointers() {
    let f = new_fmu();
    init(&f);
    f.rec.take();
    assert_eq!(f.get_real(&[999]), Err(fmi2Error));
    assert!(f.rec.contains(&["unknown value reference 999"]));
    assert_eq!(f.set_real(&[999], &[1.0]), fmi2Error);
    assert_eq!(f.get_real(&[vr("steps")]), Err(fmi2Error));
    assert!(f.rec.contains(&["'steps'", "Integer", "not a Real"]));
    assert_eq!(f.get_integer(&[vr("y")]), Err(fmi2Error));
    assert_eq!(f.set_integer(&[vr("u")], &[1]), fmi2Error);
    let g = f.api.get_real;
    let s = f.api.set_real;
    let v = [vr("y")];
    let mut out = [0.0];
    // SAFETY: NULL arrays are what is being tested; nvr = 0 reads nothing.
    unsafe {
        assert_eq!(g(f.c, ptr::null(), 1, out.as_mut_ptr()), fmi2Error);
        assert_eq!(g(f.c, v.as_ptr(), 1, ptr::null_mut()), fmi2Error);
        assert_eq!(s(f.c, v.as_ptr(), 1, ptr::null()), fmi2Error);
        assert_eq!(g(f.c, ptr::null(), 0, ptr::null_mut()), fmi2OK);
        assert_eq!(s(f.c, ptr::null(), 0, ptr::null()), fmi2OK);
        assert_eq!(
            g(ptr::null_mut(), v.as_ptr(), 1, out.as_mut_ptr()),
            fmi2Error
        );
    }
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
}

#[test]
fn strings_roundtrip_and_stay_valid() {
    let f = new_fmu();
    let set = f.api.set_string;
    let get = f.api.get_string;
    let text = CString::new("50% done, %s %n").unwrap();
    let v = [vr("label")];
    // SAFETY: arrays of one element.
    unsafe {
        assert_eq!(set(f.c, v.as_ptr(), 1, &text.as_ptr()), fmi2OK);
        let null: fmi2String = ptr::null();
        assert_eq!(set(f.c, v.as_ptr(), 1, &null), fmi2Error);
    }
    init(&f);
    let mut out: [fmi2String; 2] = [ptr::null(); 2];
    let vv = [vr("label"), vr("label")];
    // SAFETY: arrays of two elements; the strings live until the next GetString.
    unsafe {
        assert_eq!(get(f.c, vv.as_ptr(), 2, out.as_mut_ptr()), fmi2OK);
        assert_eq!(real(&f, "y"), 0.0); // other calls do not invalidate them
        assert_eq!(CStr::from_ptr(out[0]).to_str().unwrap(), "50% done, %s %n");
        assert_eq!(CStr::from_ptr(out[1]).to_str().unwrap(), "50% done, %s %n");
    }
}

#[test]
fn fmu_state_get_set_continues_bit_identically() {
    let f = new_fmu();
    init(&f);
    f.set_real(&[vr("u")], &[1.0]);
    let (_, t) = run(&f, 0.0, 0.01, 10);
    let mut s: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), fmi2OK);
    assert!(!s.is_null());
    let (a, ta) = run(&f, t, 0.01, 20);
    // Change an input after the snapshot: restoring must bring back u = 1 too.
    f.set_real(&[vr("u")], &[-5.0]);
    assert_eq!(f.set_state(s), fmi2OK);
    assert_eq!(real(&f, "u"), 1.0);
    let (b, tb) = run(&f, t, 0.01, 20);
    assert_eq!(a, b);
    assert_eq!(ta, tb);
    // Overwrite the same state object in place.
    let old = s;
    assert_eq!(f.get_state(&mut s), fmi2OK);
    assert_eq!(s, old);
    // Serialize / deserialize into a new state and into a second instance.
    let blob = serialize(&f, s);
    let (c1, _) = run(&f, tb, 0.01, 15);
    let mut s2: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.deserialize(&blob, &mut s2), fmi2OK);
    assert_eq!(f.set_state(s2), fmi2OK);
    let (c2, _) = run(&f, tb, 0.01, 15);
    assert_eq!(c1, c2);
    let g = new_fmu();
    let mut s3: fmi2FMUstate = ptr::null_mut();
    assert_eq!(g.deserialize(&blob, &mut s3), fmi2OK);
    assert_eq!(g.set_state(s3), fmi2OK);
    let (c3, _) = run(&g, tb, 0.01, 15);
    assert_eq!(c1, c3);
    // A state of another instance is rejected.
    assert_eq!(g.set_state(s), fmi2Error);
    assert_eq!(f.free_state(&mut s), fmi2OK);
    assert!(s.is_null());
    assert_eq!(f.free_state(&mut s), fmi2OK, "freeing NULL is a no-op");
    assert_eq!(f.set_state(old), fmi2Error, "freed state is rejected");
    assert_eq!(f.free_state(&mut s2), fmi2OK);
    assert_eq!(g.free_state(&mut s3), fmi2OK);
}

#[test]
fn fmu_state_restores_calling_sequence_state() {
    let f = new_fmu();
    let mut s: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), fmi2OK); // in Instantiated
    init(&f);
    run(&f, 0.0, 0.1, 3);
    assert_eq!(f.set_state(s), fmi2OK);
    assert_eq!(f.step(0.3, 0.1), fmi2Error, "back in Instantiated");
    init(&f);
    // Leave a state unfreed: FreeInstance releases it.
    let mut leak: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.get_state(&mut leak), fmi2OK);
}

fn fnv1a64(data: &[u8]) -> u64 {
    rijke_fmi_export::core::hash::checksum64(data)
}

#[test]
fn corrupted_truncated_foreign_blobs_rejected() {
    let f = new_fmu();
    init(&f);
    run(&f, 0.0, 0.01, 5);
    let mut s: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), fmi2OK);
    let blob = serialize(&f, s);
    let mut out: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.deserialize(&[], &mut out), fmi2Error);
    for cut in [1, 8, blob.len() / 2, blob.len() - 1] {
        assert_eq!(
            f.deserialize(&blob[..cut], &mut out),
            fmi2Error,
            "cut {cut}"
        );
    }
    for i in [0, 9, 20, blob.len() / 2, blob.len() - 9, blob.len() - 1] {
        let mut b = blob.clone();
        b[i] ^= 0x40;
        assert_eq!(f.deserialize(&b, &mut out), fmi2Error, "flip {i}");
    }
    assert!(f.rec.contains(&["checksum"]));
    // Another FMU's GUID with a correct checksum.
    let mut b = blob.clone();
    b[17] = if b[17] == b'a' { b'b' } else { b'a' }; // inside the GUID
    let n = b.len();
    let sum = fnv1a64(&b[..n - 8]);
    b[n - 8..].copy_from_slice(&sum.to_le_bytes());
    assert_eq!(f.deserialize(&b, &mut out), fmi2Error);
    assert!(f.rec.contains(&["another FMU"]), "{}", f.rec.dump());
    // Trailing garbage with a correct checksum.
    let mut b = blob[..n - 8].to_vec();
    b.push(0);
    let sum = fnv1a64(&b);
    b.extend_from_slice(&sum.to_le_bytes());
    assert_eq!(f.deserialize(&b, &mut out), fmi2Error);
    assert!(out.is_null());
    assert_eq!(f.deserialize(&blob, &mut out), fmi2OK);
    assert_eq!(f.free_state(&mut out), fmi2OK);
    assert_eq!(f.free_state(&mut s), fmi2OK);
}

#[test]
fn reset_returns_to_instantiated_with_start_values() {
    let f = new_fmu();
    assert_eq!(f.set_real(&[vr("y0")], &[0.3]), fmi2OK);
    init(&f);
    f.set_real(&[vr("u")], &[1.0]);
    run(&f, 0.0, 0.1, 5);
    assert_eq!(f.reset(), fmi2OK);
    assert_eq!(f.get_real(&[vr("y")]), Err(fmi2Error), "Instantiated again");
    init(&f);
    assert_eq!(real(&f, "y0"), 0.0);
    assert_eq!(real(&f, "u"), 0.0);
    assert_eq!(real(&f, "y"), 0.0);
    assert_eq!(f.get_integer(&[vr("steps")]).unwrap(), vec![0]);
    assert_eq!(f.step(0.0, 0.1), fmi2OK, "time restarts at 0");
}

#[test]
fn model_error_enters_error_state() {
    let f = new_fmu();
    init(&f);
    assert_eq!(f.set_real(&[vr("u")], &[1e13]), fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2Error);
    assert!(f.rec.contains(&["'u'", "[-1e12, 1e12]"]));
    assert_eq!(f.get_real(&[vr("y")]), Err(fmi2Error));
    assert!(f.rec.contains(&["fmi2GetReal", "state Error"]));
    assert_eq!(f.set_real(&[vr("u")], &[0.0]), fmi2Error);
    let mut s: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), fmi2Error);
    assert_eq!(f.reset(), fmi2OK);
    init(&f);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
}

#[test]
fn do_step_time_checks() {
    let f = new_fmu();
    assert_eq!(f.setup(0.0, Some(0.05)), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    assert_eq!(f.step(0.0, 0.0), fmi2Error);
    assert_eq!(f.step(0.0, -0.01), fmi2Error);
    assert_eq!(f.step(0.0, f64::NAN), fmi2Error);
    assert_eq!(f.step(0.001, 0.01), fmi2Error);
    assert!(f.rec.contains(&["differs from the FMU time"]));
    assert_eq!(f.step(0.0, 0.01), fmi2OK);
    // fmpy-style jitter is accepted.
    assert_eq!(f.step(0.009999999999999998, 0.01), fmi2OK);
    assert_eq!(f.step(0.02, 0.04), fmi2Error);
    assert!(f.rec.contains(&["past the stop time"]));
    assert_eq!(f.step(0.02, 0.03), fmi2OK);
    assert_eq!(f.step(0.05, 0.01), fmi2Error);
}

#[test]
fn discard_goes_to_step_failed() {
    let f = new_fmu();
    assert_eq!(f.set_real(&[vr("max_step")], &[0.05]), fmi2OK);
    init(&f);
    let stat_r = f.api.get_real_status;
    let stat_b = f.api.get_boolean_status;
    let stat = f.api.get_status;
    assert_eq!(f.step(0.0, 0.05), fmi2OK);
    assert_eq!(f.step(0.05, 0.1), fmi2Discard);
    assert!(f.rec.contains(&["max_step"]));
    assert!(f
        .rec
        .take()
        .iter()
        .any(|e| e.status == fmi2Discard && e.category == "logStatusDiscard"));
    assert_eq!(f.step(0.05, 0.01), fmi2Error, "StepFailed");
    let mut t = 0.0;
    let mut b = 7;
    let mut st = fmi2OK;
    // SAFETY: writable out pointers.
    unsafe {
        assert_eq!(stat_r(f.c, 2, &mut t), fmi2OK);
        assert_eq!(stat_b(f.c, 3, &mut b), fmi2OK);
        assert_eq!(stat_r(f.c, 0, &mut t), fmi2Discard);
        assert_eq!(stat(f.c, 0, &mut st), fmi2Discard);
        assert_eq!(stat_r(f.c, 2, ptr::null_mut()), fmi2Error);
    }
    assert_eq!(t, 0.05);
    assert_eq!(b, fmi2False);
    assert!(f.get_real(&[vr("y")]).is_ok());
    assert_eq!(f.terminate(), fmi2OK);
}

#[test]
fn logging_categories() {
    let f = new_fmu();
    f.rec.take();
    assert_eq!(f.debug_logging(true, &["noSuchCategory"]), fmi2Error);
    assert!(f.rec.contains(&["unknown log category 'noSuchCategory'"]));
    // All off: events are silent, errors still reported.
    assert_eq!(f.debug_logging(false, &[]), fmi2OK);
    f.rec.take();
    init(&f);
    assert!(f.rec.take().is_empty());
    assert_eq!(f.step(1.0, 0.1), fmi2Error);
    let e = f.rec.take();
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].category, "logStatusError");
    // Enable only the model's category.
    assert_eq!(f.debug_logging(true, &["logModel"]), fmi2OK);
    assert_eq!(f.set_real(&[vr("tau")], &[0.2]), fmi2OK);
    let e = f.rec.take();
    assert!(e.iter().all(|x| x.category == "logModel"), "{e:?}");
    assert!(e.iter().any(|x| x.msg.contains("tau = 0.2")));
    // logAll enables everything.
    assert_eq!(f.debug_logging(true, &["logAll"]), fmi2OK);
    assert_eq!(f.terminate(), fmi2OK);
    assert!(f.rec.contains(&["fmi2Terminate"]));
}
