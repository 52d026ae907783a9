//! The misuse matrix: the states of the calling sequence, which function is legal where,
//! valid calls of every function, and the matrix itself.

use super::assert::assert_terminated;
use super::subject::Subject;
use crate::fmi3::{
    fmi3Binary, fmi3DependencyKind, fmi3FMUState, fmi3IntervalQualifier, fmi3String, len_of,
    status_name, Fmu, ERROR, OK,
};
use std::ffi::c_int;
use std::ptr;

/// The states of the FMI 3.0 calling sequence that this face can be in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum St {
    Instantiated,
    InitializationMode,
    StepMode,
    Terminated,
}

pub const STATES: [St; 4] = [
    St::Instantiated,
    St::InitializationMode,
    St::StepMode,
    St::Terminated,
];

/// Drive a just instantiated or reset instance to `st`; returns the FMU time.
pub fn drive(s: &Subject, f: &Fmu, st: St) -> f64 {
    match st {
        St::Instantiated => 0.0,
        St::InitializationMode => {
            assert_eq!(f.enter(), OK, "{}", f.rec.dump());
            0.0
        }
        St::StepMode => {
            f.init();
            s.run(f, 0.0, 0, 1);
            s.h
        }
        St::Terminated => {
            f.init();
            s.run(f, 0.0, 0, 1);
            assert_eq!(f.terminate(), OK);
            s.h
        }
    }
}

/// Functions that this face does not support: fmi3Error in every state.
const UNSUPPORTED: &[&str] = &[
    "fmi3EnterEventMode",
    "fmi3GetClock",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3ActivateModelPartition",
];

/// Whether `func` is legal in `st` (the face's calling-sequence rules); `None`: not
/// supported at all.
pub fn legal(func: &str, st: St) -> Option<bool> {
    use St::*;
    if UNSUPPORTED.contains(&func) {
        return None;
    }
    Some(match func {
        "fmi3GetVersion" | "fmi3SetDebugLogging" | "fmi3FreeInstance" | "fmi3Reset" => true,
        "fmi3GetFMUState" | "fmi3SetFMUState" | "fmi3FreeFMUState" => true,
        "fmi3SerializedFMUStateSize" | "fmi3SerializeFMUState" | "fmi3DeserializeFMUState" => true,
        "fmi3EnterInitializationMode" => st == Instantiated,
        "fmi3ExitInitializationMode" => st == InitializationMode,
        "fmi3Terminate" | "fmi3DoStep" => st == StepMode,
        f if f.starts_with("fmi3Get") => true,
        f if f.starts_with("fmi3Set") => st != Terminated,
        _ => panic!("no rule for {func}"),
    })
}

/// Call `func` with valid arguments at FMU time `t`; `saved` is a live FMU state of this
/// instance (taken in Instantiated), `blob` a valid serialized state. Returns the status
/// (OK for void functions and a non-NULL GetVersion).
pub fn call_valid(
    s: &Subject,
    f: &Fmu,
    func: &str,
    t: f64,
    saved: &mut fmi3FMUState,
    blob: &[u8],
) -> c_int {
    let a = &f.api;
    let c = f.c;
    let vin = s.vr(s.inputs[0]);
    let n_in = len_of(s.layout, vin);
    let x_in = vec![0.0f64; n_in];
    let time = [0u32];
    let mut x = [0.0f64; 4];
    let mut u64s = [0u64; 4];
    let mut q = [fmi3IntervalQualifier::fmi3IntervalNotYetKnown; 4];
    let mut b = [0u8; 4];
    let mut n = 0usize;
    let vr0 = [vin];
    // Zero-length typed buffers: the call only passes the state check.
    macro_rules! get0 {
        ($f:ident, $t:ty) => {{
            let mut out: [$t; 1] = [Default::default()];
            (a.$f)(c, time.as_ptr(), 0, out.as_mut_ptr(), 0)
        }};
    }
    macro_rules! set0 {
        ($f:ident, $t:ty) => {{
            let v: [$t; 1] = [Default::default()];
            (a.$f)(c, time.as_ptr(), 0, v.as_ptr(), 0)
        }};
    }
    // SAFETY: valid arguments for each function (arrays hold at least the lengths passed);
    // `c` is live.
    unsafe {
        match func {
            "fmi3GetVersion" => (!(a.get_version)().is_null()) as c_int - 1,
            "fmi3SetDebugLogging" => (a.set_debug_logging)(c, true, 0, ptr::null()),
            "fmi3FreeInstance" => {
                (a.free_instance)(c);
                OK
            }
            "fmi3EnterInitializationMode" => {
                (a.enter_initialization_mode)(c, false, 0.0, 0.0, false, 0.0)
            }
            "fmi3ExitInitializationMode" => (a.exit_initialization_mode)(c),
            "fmi3EnterEventMode" => (a.enter_event_mode)(c),
            "fmi3Terminate" => (a.terminate)(c),
            "fmi3Reset" => (a.reset)(c),
            "fmi3GetFloat32" => get0!(get_float32, f32),
            "fmi3GetFloat64" => (a.get_float64)(c, time.as_ptr(), 1, x.as_mut_ptr(), 1),
            "fmi3GetInt8" => get0!(get_int8, i8),
            "fmi3GetUInt8" => get0!(get_uint8, u8),
            "fmi3GetInt16" => get0!(get_int16, i16),
            "fmi3GetUInt16" => get0!(get_uint16, u16),
            "fmi3GetInt32" => get0!(get_int32, i32),
            "fmi3GetUInt32" => get0!(get_uint32, u32),
            "fmi3GetInt64" => get0!(get_int64, i64),
            "fmi3GetUInt64" => get0!(get_uint64, u64),
            "fmi3GetBoolean" => get0!(get_boolean, u8),
            "fmi3GetString" => {
                let mut out: [fmi3String; 1] = [ptr::null()];
                (a.get_string)(c, time.as_ptr(), 0, out.as_mut_ptr(), 0)
            }
            "fmi3GetBinary" => {
                let mut sizes = [0usize; 1];
                let mut out: [fmi3Binary; 1] = [ptr::null()];
                (a.get_binary)(c, time.as_ptr(), 0, sizes.as_mut_ptr(), out.as_mut_ptr(), 0)
            }
            "fmi3GetClock" => (a.get_clock)(c, vr0.as_ptr(), 1, b.as_mut_ptr()),
            "fmi3SetFloat32" => set0!(set_float32, f32),
            "fmi3SetFloat64" => (a.set_float64)(c, vr0.as_ptr(), 1, x_in.as_ptr(), n_in),
            "fmi3SetInt8" => set0!(set_int8, i8),
            "fmi3SetUInt8" => set0!(set_uint8, u8),
            "fmi3SetInt16" => set0!(set_int16, i16),
            "fmi3SetUInt16" => set0!(set_uint16, u16),
            "fmi3SetInt32" => set0!(set_int32, i32),
            "fmi3SetUInt32" => set0!(set_uint32, u32),
            "fmi3SetInt64" => set0!(set_int64, i64),
            "fmi3SetUInt64" => set0!(set_uint64, u64),
            "fmi3SetBoolean" => set0!(set_boolean, bool),
            "fmi3SetString" => {
                let v: [fmi3String; 1] = [ptr::null()];
                (a.set_string)(c, time.as_ptr(), 0, v.as_ptr(), 0)
            }
            "fmi3SetBinary" => {
                let sizes = [0usize; 1];
                let v: [fmi3Binary; 1] = [ptr::null()];
                (a.set_binary)(c, time.as_ptr(), 0, sizes.as_ptr(), v.as_ptr(), 0)
            }
            "fmi3SetClock" => (a.set_clock)(c, vr0.as_ptr(), 1, [true].as_ptr()),
            "fmi3GetNumberOfVariableDependencies" => {
                (a.get_number_of_variable_dependencies)(c, vin, &mut n)
            }
            "fmi3GetVariableDependencies" => {
                let mut e1 = [0usize; 4];
                let mut ind = [0u32; 4];
                let mut e2 = [0usize; 4];
                let mut k = [fmi3DependencyKind::fmi3Dependent; 4];
                (a.get_variable_dependencies)(
                    c,
                    vin,
                    e1.as_mut_ptr(),
                    ind.as_mut_ptr(),
                    e2.as_mut_ptr(),
                    k.as_mut_ptr(),
                    0,
                )
            }
            "fmi3GetFMUState" => {
                let mut st: fmi3FMUState = ptr::null_mut();
                let r = (a.get_fmu_state)(c, &mut st);
                if r == OK {
                    assert_eq!((a.free_fmu_state)(c, &mut st), OK);
                }
                r
            }
            "fmi3SetFMUState" => (a.set_fmu_state)(c, *saved),
            "fmi3FreeFMUState" => (a.free_fmu_state)(c, saved),
            "fmi3SerializedFMUStateSize" => (a.serialized_fmu_state_size)(c, *saved, &mut n),
            "fmi3SerializeFMUState" => {
                let mut buf = vec![0u8; blob.len() + 64];
                (a.serialize_fmu_state)(c, *saved, buf.as_mut_ptr(), buf.len())
            }
            "fmi3DeserializeFMUState" => {
                let mut st: fmi3FMUState = ptr::null_mut();
                let r = (a.deserialize_fmu_state)(c, blob.as_ptr(), blob.len(), &mut st);
                if r == OK {
                    assert_eq!((a.free_fmu_state)(c, &mut st), OK);
                }
                r
            }
            "fmi3GetDirectionalDerivative" | "fmi3GetAdjointDerivative" => {
                let g = if func == "fmi3GetDirectionalDerivative" {
                    a.get_directional_derivative
                } else {
                    a.get_adjoint_derivative
                };
                let out = [s.vr(s.outputs[0])];
                let seed = [1.0f64];
                g(
                    c,
                    out.as_ptr(),
                    1,
                    vr0.as_ptr(),
                    1,
                    seed.as_ptr(),
                    1,
                    x.as_mut_ptr(),
                    1,
                )
            }
            "fmi3EnterConfigurationMode" => (a.enter_configuration_mode)(c),
            "fmi3ExitConfigurationMode" => (a.exit_configuration_mode)(c),
            "fmi3GetIntervalDecimal" => {
                (a.get_interval_decimal)(c, vr0.as_ptr(), 1, x.as_mut_ptr(), q.as_mut_ptr())
            }
            "fmi3GetIntervalFraction" => {
                let mut r2 = [0u64; 4];
                (a.get_interval_fraction)(
                    c,
                    vr0.as_ptr(),
                    1,
                    u64s.as_mut_ptr(),
                    r2.as_mut_ptr(),
                    q.as_mut_ptr(),
                )
            }
            "fmi3GetShiftDecimal" => (a.get_shift_decimal)(c, vr0.as_ptr(), 1, x.as_mut_ptr()),
            "fmi3GetShiftFraction" => {
                let mut r2 = [0u64; 4];
                (a.get_shift_fraction)(c, vr0.as_ptr(), 1, u64s.as_mut_ptr(), r2.as_mut_ptr())
            }
            "fmi3SetIntervalDecimal" => {
                (a.set_interval_decimal)(c, vr0.as_ptr(), 1, [1.0].as_ptr())
            }
            "fmi3SetIntervalFraction" => {
                (a.set_interval_fraction)(c, vr0.as_ptr(), 1, [1].as_ptr(), [10].as_ptr())
            }
            "fmi3SetShiftDecimal" => (a.set_shift_decimal)(c, vr0.as_ptr(), 1, [1.0].as_ptr()),
            "fmi3SetShiftFraction" => {
                (a.set_shift_fraction)(c, vr0.as_ptr(), 1, [1].as_ptr(), [10].as_ptr())
            }
            "fmi3EvaluateDiscreteStates" => (a.evaluate_discrete_states)(c),
            "fmi3UpdateDiscreteStates" => {
                let mut o = [0u8; 5];
                let p = o.as_mut_ptr();
                (a.update_discrete_states)(
                    c,
                    p,
                    p.add(1),
                    p.add(2),
                    p.add(3),
                    p.add(4),
                    x.as_mut_ptr(),
                )
            }
            "fmi3EnterContinuousTimeMode" => (a.enter_continuous_time_mode)(c),
            "fmi3CompletedIntegratorStep" => {
                let mut o = [0u8; 2];
                let p = o.as_mut_ptr();
                (a.completed_integrator_step)(c, true, p, p.add(1))
            }
            "fmi3SetTime" => (a.set_time)(c, t),
            "fmi3SetContinuousStates" => (a.set_continuous_states)(c, x.as_ptr(), 0),
            "fmi3GetContinuousStateDerivatives" => {
                (a.get_continuous_state_derivatives)(c, x.as_mut_ptr(), 0)
            }
            "fmi3GetEventIndicators" => (a.get_event_indicators)(c, x.as_mut_ptr(), 0),
            "fmi3GetContinuousStates" => (a.get_continuous_states)(c, x.as_mut_ptr(), 0),
            "fmi3GetNominalsOfContinuousStates" => {
                (a.get_nominals_of_continuous_states)(c, x.as_mut_ptr(), 0)
            }
            "fmi3GetNumberOfEventIndicators" => (a.get_number_of_event_indicators)(c, &mut n),
            "fmi3GetNumberOfContinuousStates" => (a.get_number_of_continuous_states)(c, &mut n),
            "fmi3EnterStepMode" => (a.enter_step_mode)(c),
            "fmi3GetOutputDerivatives" => {
                let out = [s.vr(s.outputs[0])];
                let k = len_of(s.layout, out[0]);
                let orders = vec![1i32; k];
                let mut d = vec![0.0; k];
                (a.get_output_derivatives)(c, out.as_ptr(), 1, orders.as_ptr(), d.as_mut_ptr(), k)
            }
            "fmi3DoStep" => {
                let mut o = [0u8; 3];
                let p = o.as_mut_ptr();
                (a.do_step)(c, t, s.h, false, p, p.add(1), p.add(2), x.as_mut_ptr())
            }
            "fmi3ActivateModelPartition" => (a.activate_model_partition)(c, 0, t),
            _ => panic!("no call for {func}"),
        }
    }
}

/// The instance functions of the matrix: every symbol but the three Instantiate functions.
pub fn matrix_functions() -> Vec<&'static str> {
    rijke_fmi_sys::fmi3::Functions::SYMBOLS
        .iter()
        .copied()
        .filter(|f| !f.starts_with("fmi3Instantiate"))
        .collect()
}

/// Where the instance of the matrix is: its state and FMU time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct At(St, f64);

/// Bring the matrix's instance from `cur` to `st` with as few plant builds as possible
/// (only a way into StepMode from elsewhere initializes the model); returns the new place.
fn ensure(s: &Subject, f: &Fmu, cur: At, st: St) -> At {
    match (cur.0, st) {
        (a, b) if a == b => cur,
        (St::StepMode, St::Terminated) => {
            assert_eq!(f.terminate(), OK, "{}", f.rec.dump());
            At(St::Terminated, cur.1)
        }
        _ => {
            assert_eq!(f.reset(), OK, "{}", f.rec.dump());
            let t = drive(s, f, st);
            At(st, t)
        }
    }
}

/// Every function in every reachable state: legal calls succeed, illegal and unsupported
/// ones return fmi3Error with a log naming the function and the state, and enter
/// Terminated; after each of those, Reset gives a run bit-identical to a clean one.
/// Returns the table.
pub fn misuse_matrix(s: &Subject) -> Vec<String> {
    let funcs = matrix_functions();
    assert_eq!(funcs.len(), 72);
    let blob = s.fmu().snapshot_bytes();
    let mut table = Vec::new();
    let mut f = s.fmu();
    // `saved`: a live FMU state of the instance, taken in Instantiated.
    let mut saved: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut saved), OK);
    let mut cur = At(St::Instantiated, 0.0);
    for st in STATES {
        for &func in &funcs {
            if saved.is_null() {
                assert_eq!(f.reset(), OK);
                assert_eq!(f.get_state(&mut saved), OK);
                cur = At(St::Instantiated, 0.0);
            }
            cur = ensure(s, &f, cur, st);
            let t = cur.1;
            f.rec.clear();
            let r = call_valid(s, &f, func, t, &mut saved, &blob);
            let log = f.rec.take();
            let state_name = format!("{st:?}");
            let expect = legal(func, st);
            match expect {
                Some(true) => {
                    assert_eq!(r, OK, "{func} in {st:?} is legal: {log:#?}");
                    assert!(
                        log.iter().all(|e| e.status < ERROR),
                        "{func} in {st:?}: {log:#?}"
                    );
                }
                Some(false) => {
                    assert_eq!(r, ERROR, "{func} in {st:?} must be fmi3Error");
                    assert!(
                        log.iter().any(|e| e.status == ERROR
                            && e.msg.contains(func)
                            && e.msg
                                .contains(&format!("illegal call in state {state_name}"))),
                        "{func} in {st:?}: no log naming function and state: {log:#?}"
                    );
                }
                None => {
                    assert_eq!(r, ERROR, "{func} (unsupported) in {st:?} must be fmi3Error");
                    assert!(
                        log.iter().any(|e| e.status == ERROR
                            && e.msg.contains(func)
                            && e.msg.contains("not supported")
                            && e.msg.contains(&format!("in state {state_name}"))),
                        "{func} (unsupported) in {st:?}: no log naming function and state: {log:#?}"
                    );
                }
            }
            let first = log
                .iter()
                .find(|e| e.status >= ERROR)
                .map(|e| e.msg.clone());
            table.push(format!(
                "| {st:?} | {func} | {} | {} | {} |",
                match expect {
                    Some(true) => "legal",
                    Some(false) => "illegal",
                    None => "unsupported",
                },
                status_name(r),
                first
                    .unwrap_or_default()
                    .chars()
                    .take(90)
                    .collect::<String>()
            ));
            if r == ERROR {
                assert_terminated(&f, &format!("{func} in {st:?}"));
                s.check_recovery(&f, &format!("{func} in {st:?}"));
                cur = At(St::StepMode, 3.0 * s.h);
                continue;
            }
            // where the legal call left the instance
            cur = match func {
                "fmi3FreeInstance" => {
                    f.c = ptr::null_mut(); // freed (with its FMU states)
                    f = s.fmu();
                    saved = ptr::null_mut();
                    At(St::Instantiated, 0.0)
                }
                "fmi3Reset" | "fmi3SetFMUState" => At(St::Instantiated, 0.0),
                "fmi3EnterInitializationMode" => At(St::InitializationMode, 0.0),
                "fmi3ExitInitializationMode" => At(St::StepMode, 0.0),
                "fmi3Terminate" => At(St::Terminated, t),
                "fmi3DoStep" => At(St::StepMode, t + s.h),
                _ => cur,
            };
        }
        s.check_recovery(&f, &format!("after matrix row {st:?}"));
        cur = At(St::StepMode, 3.0 * s.h);
    }
    let _ = cur;
    assert_eq!(f.free_state(&mut saved), OK);
    // SetFMUState leaves Terminated (after an error) for the saved state.
    assert_eq!(f.reset(), OK);
    f.init();
    let (_, t) = s.run(&f, 0.0, 0, 2);
    let mut good: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut good), OK);
    let (cont, _) = s.run(&f, t, 2, 3);
    assert_eq!(f.exit(), ERROR);
    assert_terminated(&f, "ExitInitializationMode in StepMode");
    assert_eq!(f.set_state(good), OK, "{}", f.rec.dump());
    assert_eq!(s.run(&f, t, 2, 3).0, cont, "SetFMUState after an error");
    assert_eq!(f.free_state(&mut good), OK);
    table
}
