//! The FMI 2.0 C ABI: generic implementations of every FMI 2.0 common and Co-Simulation
//! function, called by the thin `#[no_mangle]` wrappers that [`export_fmi2!`](crate::export_fmi2)
//! generates. The logic shared with FMI 3.0 lives in `crate::cabi` and the core.
//!
//! Every function catches panics and returns `fmi2Fatal` (NULL for Instantiate) instead of
//! unwinding into C; a panicking instance is put into the Fatal state.
//!
//! # Safety (common to all functions)
//! The caller (the FMI master) must respect the FMI 2.0 C API: `c` is NULL or a pointer
//! returned by [`instantiate`] of the same model type and not yet freed; array arguments
//! point to at least `nvr` (resp. `n`) valid elements when non-NULL; strings are
//! NUL-terminated; an instance is not called from two threads at the same time.

use super::types::fmi2Status;
use super::types::*;
use super::{allowed, status, Fmi2};
use crate::cabi::{self, c_string, guarded, opt_str, slice, slice_mut, with_instance};
use crate::core::face::{Face, Op};
use crate::core::instance::Instance;
use crate::core::model::{CoSimModel, LogSink, Status};
use crate::core::vars::{Value, VarKind};
use std::ffi::{c_char, c_int, CStr, CString};
use std::ptr;

type Inst<M> = Instance<M, Fmi2>;

/// Call the master's variadic logger as `logger(env, name, status, category, "%s", msg)`.
fn call_logger(
    func: fmi2CallbackLogger,
    env: fmi2ComponentEnvironment,
    instance: &CStr,
    status: fmi2Status,
    category: &CStr,
    msg: &CStr,
) {
    const FMT: &[u8] = b"%s\0";
    // SAFETY: `func` is the non-NULL logger the master gave to fmi2Instantiate; all string
    // arguments are valid NUL-terminated strings that outlive the call, the format "%s"
    // consumes exactly the one `const char*` vararg passed.
    unsafe {
        func(
            env,
            instance.as_ptr(),
            status,
            category.as_ptr(),
            FMT.as_ptr().cast::<c_char>(),
            msg.as_ptr(),
        )
    }
}

/// The master's variadic logger as the core's log sink.
struct Sink {
    func: fmi2CallbackLogger,
    env: fmi2ComponentEnvironment,
}

impl LogSink for Sink {
    fn emit(&self, instance: &str, s: Status, category: &str, msg: &str) {
        let (i, c, m) = (c_string(instance), c_string(category), c_string(msg));
        call_logger(self.func, self.env, &i, status(s), &c, &m);
    }
}

/// [`with_instance`] with the FMI 2.0 status.
///
/// # Safety
/// See the module documentation.
unsafe fn run<M: CoSimModel>(
    c: fmi2Component,
    func: &str,
    f: impl FnOnce(&mut Inst<M>) -> Status,
) -> fmi2Status {
    // SAFETY: caller's contract.
    status(unsafe { with_instance::<M, Fmi2>(c, func, f) })
}

pub fn get_types_platform() -> *const c_char {
    FMI2_TYPES_PLATFORM.as_ptr().cast()
}

pub fn get_version() -> *const c_char {
    FMI2_VERSION.as_ptr().cast()
}

/// `fmi2Instantiate`.
///
/// # Safety
/// See the module documentation; `functions` must be NULL or point to a valid struct.
pub unsafe fn instantiate<M: CoSimModel>(
    instance_name: fmi2String,
    fmu_type: c_int,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let body = || {
        if functions.is_null() {
            return ptr::null_mut();
        }
        // SAFETY: non-NULL, points to a valid fmi2CallbackFunctions by the caller's contract;
        // it is copied, the master need not keep it alive.
        let cb: fmi2CallbackFunctions = unsafe { *functions };
        let Some(logger) = cb.logger else {
            return ptr::null_mut();
        };
        // SAFETY: NULL or NUL-terminated strings by the caller's contract.
        let (name, given_guid, res) = unsafe {
            (
                opt_str(instance_name),
                opt_str(guid),
                opt_str(resource_location),
            )
        };
        let sink = Sink {
            func: logger,
            env: cb.componentEnvironment,
        };
        let name_s = name.clone().unwrap_or_default();
        let early_error = |msg: &str| sink.emit(&name_s, Status::Error, "logStatusError", msg);
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            early_error("fmi2Instantiate: instanceName must be a non-empty string");
            return ptr::null_mut();
        };
        if fmu_type != fmi2Type::fmi2CoSimulation as c_int {
            early_error(&format!(
                "fmi2Instantiate: fmuType {fmu_type} is not supported, this FMU implements fmi2CoSimulation (1) only"
            ));
            return ptr::null_mut();
        }
        let expected = super::guid::<M>();
        if given_guid.as_deref() != Some(expected.as_str()) {
            early_error(&format!(
                "fmi2Instantiate: wrong GUID {:?}, expected {expected}",
                given_guid.unwrap_or_default()
            ));
            return ptr::null_mut();
        }
        let resource_dir = res.as_deref().and_then(crate::core::uri::file_uri_to_path);
        if let (Some(r), None, true) = (&res, &resource_dir, logging_on != fmi2False) {
            sink.emit(
                &name,
                Status::Warning,
                "logStatusWarning",
                &format!(
                    "fmi2Instantiate: cannot use fmuResourceLocation '{r}' (not a local file URI)"
                ),
            );
        }
        match Inst::<M>::new(
            name,
            resource_dir,
            Box::new(sink),
            logging_on != fmi2False,
            expected,
        ) {
            Ok(inst) => {
                inst.log_event("fmi2Instantiate: -> Instantiated");
                Box::into_raw(Box::new(inst)).cast()
            }
            Err(e) => {
                let (ctx, msg) = *e;
                ctx.log_status(Status::Error, &format!("fmi2Instantiate: {msg}"));
                ptr::null_mut()
            }
        }
    };
    guarded(body, ptr::null_mut())
}

/// `fmi2FreeInstance`; also frees FMU states this instance handed out and that the master
/// did not free.
///
/// # Safety
/// See the module documentation; `c` is invalid afterwards.
pub unsafe fn free_instance<M: CoSimModel>(c: fmi2Component) {
    // SAFETY: caller's contract.
    unsafe { cabi::free_instance::<M, Fmi2>(c) }
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_debug_logging<M: CoSimModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: caller's contract.
    status(unsafe {
        cabi::set_debug_logging::<M, Fmi2>(
            c,
            "fmi2SetDebugLogging",
            logging_on != fmi2False,
            n,
            categories,
        )
    })
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn setup_experiment<M: CoSimModel>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetupExperiment";
    // SAFETY: caller's contract.
    unsafe {
        run::<M>(c, F, |inst| {
            inst.setup_experiment(
                F,
                (tolerance_defined != fmi2False).then_some(tolerance),
                start_time,
                (stop_time_defined != fmi2False).then_some(stop_time),
            )
        })
    }
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn enter_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2EnterInitializationMode";
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, F, |inst| inst.enter_initialization_mode(F, None)) }
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn exit_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2ExitInitializationMode";
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, F, |inst| inst.exit_initialization_mode(F)) }
}

/// `fmi2Terminate`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn terminate<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2Terminate";
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, F, |inst| inst.terminate(F)) }
}

/// `fmi2Reset`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn reset<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2Reset";
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, F, |inst| inst.reset(F)) }
}

/// Common part of the getters: read `vrs` as `kind` and write them with `put`.
///
/// # Safety
/// See the module documentation.
unsafe fn get_generic<M: CoSimModel, T>(
    c: fmi2Component,
    func: &'static str,
    kind: VarKind,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    put: impl Fn(&mut Inst<M>, Vec<Value>, &mut [T]),
) -> fmi2Status {
    let body = |inst: &mut Inst<M>| {
        if let Err(s) = inst.check_state(func, Op::Get) {
            return s;
        }
        // SAFETY: `vr` and `value` hold `nvr` elements by the caller's contract.
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            return inst.reject(&format!("{func}: NULL vr or value array with nvr = {nvr}"));
        };
        match inst.get_values(func, kind, vrs) {
            Ok(vals) => {
                put(inst, vals, out);
                Status::Ok
            }
            Err(s) => s,
        }
    };
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, func, body) }
}

/// `fmi2GetReal` (without allocating: a master calls it every step).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_real<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetReal";
    let body = |inst: &mut Inst<M>| {
        if let Err(s) = inst.check_state(F, Op::Get) {
            return s;
        }
        // SAFETY: `vr` and `value` hold `nvr` elements by the caller's contract.
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            return inst.reject(&format!("{F}: NULL vr or value array with nvr = {nvr}"));
        };
        inst.get_reals(F, vrs.iter().copied(), out)
    };
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, F, body) }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_integer<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let put = |_: &mut Inst<M>, vals: Vec<Value>, out: &mut [fmi2Integer]| {
        for (v, o) in vals.into_iter().zip(out) {
            if let Value::Integer(x) = v {
                *o = x;
            }
        }
    };
    // SAFETY: caller's contract.
    unsafe { get_generic::<M, _>(c, "fmi2GetInteger", VarKind::Integer, vr, nvr, value, put) }
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_boolean<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let put = |_: &mut Inst<M>, vals: Vec<Value>, out: &mut [fmi2Boolean]| {
        for (v, o) in vals.into_iter().zip(out) {
            if let Value::Boolean(x) = v {
                *o = if x { fmi2True } else { fmi2False };
            }
        }
    };
    // SAFETY: caller's contract.
    unsafe { get_generic::<M, _>(c, "fmi2GetBoolean", VarKind::Boolean, vr, nvr, value, put) }
}

/// `fmi2GetString`: the returned pointers stay valid until the next fmi2GetString call on
/// this instance (or Reset/FreeInstance); they are owned by the instance.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_string<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    let put = |inst: &mut Inst<M>, vals: Vec<Value>, out: &mut [fmi2String]| {
        inst.strings = vals
            .into_iter()
            .map(|v| match v {
                Value::String(s) => c_string(&s),
                _ => CString::default(),
            })
            .collect();
        for (s, o) in inst.strings.iter().zip(out) {
            *o = s.as_ptr();
        }
    };
    // SAFETY: caller's contract.
    unsafe { get_generic::<M, _>(c, "fmi2GetString", VarKind::String, vr, nvr, value, put) }
}

/// Common part of the setters.
///
/// # Safety
/// See the module documentation.
unsafe fn set_generic<M: CoSimModel, T: Copy>(
    c: fmi2Component,
    func: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    conv: impl Fn(T) -> Result<Value, String>,
) -> fmi2Status {
    let body = |inst: &mut Inst<M>| {
        if let Err(s) = inst.check_state(func, Op::Set) {
            return s;
        }
        // SAFETY: `vr` and `value` hold `nvr` elements by the caller's contract.
        let (Some(vrs), Some(vals)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) })
        else {
            return inst.reject(&format!("{func}: NULL vr or value array with nvr = {nvr}"));
        };
        let mut converted = Vec::with_capacity(nvr);
        for &v in vals {
            match conv(v) {
                Ok(v) => converted.push(v),
                Err(e) => return inst.reject(&format!("{func}: {e}; nothing was set")),
            }
        }
        inst.set_values(func, vrs, converted)
    };
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, func, body) }
}

/// `fmi2SetReal` (without allocating for inputs: a master calls it every step).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_real<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetReal";
    let body = |inst: &mut Inst<M>| {
        if let Err(s) = inst.check_state(F, Op::Set) {
            return s;
        }
        // SAFETY: `vr` and `value` hold `nvr` elements by the caller's contract.
        let (Some(vrs), Some(vals)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) })
        else {
            return inst.reject(&format!("{F}: NULL vr or value array with nvr = {nvr}"));
        };
        inst.set_reals(F, vrs.iter().copied(), vals)
    };
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, F, body) }
}

/// `fmi2SetInteger`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_integer<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: caller's contract.
    unsafe {
        set_generic::<M, _>(c, "fmi2SetInteger", vr, nvr, value, |v| {
            Ok(Value::Integer(v))
        })
    }
}

/// `fmi2SetBoolean` (any non-zero value is true).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_boolean<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: caller's contract.
    unsafe {
        set_generic::<M, _>(c, "fmi2SetBoolean", vr, nvr, value, |v| {
            Ok(Value::Boolean(v != fmi2False))
        })
    }
}

/// `fmi2SetString` (strings are copied; NULL or invalid UTF-8 is rejected).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_string<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: each value is NULL or NUL-terminated by the caller's contract.
    let conv = |s: fmi2String| unsafe { cabi::utf8(s) }.map(Value::String);
    // SAFETY: caller's contract.
    unsafe { set_generic::<M, _>(c, "fmi2SetString", vr, nvr, value, conv) }
}

/// `fmi2GetFMUstate`.
///
/// # Safety
/// See the module documentation; `state` must be NULL or point to a writable pointer.
pub unsafe fn get_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: caller's contract.
    status(unsafe { cabi::get_fmu_state::<M, Fmi2>(c, "fmi2GetFMUstate", state) })
}

/// `fmi2SetFMUstate`: allowed also in the Error state.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_fmu_state<M: CoSimModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: caller's contract.
    status(unsafe { cabi::set_fmu_state::<M, Fmi2>(c, "fmi2SetFMUstate", state) })
}

/// `fmi2FreeFMUstate`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn free_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: caller's contract.
    status(unsafe { cabi::free_fmu_state::<M, Fmi2>(c, "fmi2FreeFMUstate", state) })
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn serialized_fmu_state_size<M: CoSimModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: caller's contract.
    status(unsafe {
        cabi::serialized_fmu_state_size::<M, Fmi2>(c, "fmi2SerializedFMUstateSize", state, size)
    })
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn serialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    data: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: caller's contract.
    status(unsafe {
        cabi::serialize_fmu_state::<M, Fmi2>(c, "fmi2SerializeFMUstate", state, data.cast(), size)
    })
}

/// `fmi2DeSerializeFMUstate`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn deserialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    data: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: caller's contract.
    status(unsafe {
        cabi::deserialize_fmu_state::<M, Fmi2>(
            c,
            "fmi2DeSerializeFMUstate",
            data.cast(),
            size,
            state,
        )
    })
}

/// `fmi2GetDirectionalDerivative`: not supported (providesDirectionalDerivative = false).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_directional_derivative<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    let allowed = Some(Fmi2::allowed(Op::Get));
    // SAFETY: caller's contract.
    status(unsafe {
        cabi::unsupported::<M, Fmi2>(
            c,
            "fmi2GetDirectionalDerivative",
            allowed,
            "providesDirectionalDerivative=\"false\"",
        )
    })
}

/// `fmi2SetRealInputDerivatives`: not supported (canInterpolateInputs = false).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_real_input_derivatives<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    let allowed = Some(Fmi2::allowed(Op::Set));
    // SAFETY: caller's contract.
    status(unsafe {
        cabi::unsupported::<M, Fmi2>(
            c,
            "fmi2SetRealInputDerivatives",
            allowed,
            "canInterpolateInputs=\"false\"",
        )
    })
}

/// `fmi2GetRealOutputDerivatives`: not supported (maxOutputDerivativeOrder = 0).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_real_output_derivatives<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: caller's contract.
    status(unsafe {
        cabi::unsupported::<M, Fmi2>(
            c,
            "fmi2GetRealOutputDerivatives",
            Some(allowed::GET_OUTPUT_DERIVATIVES),
            "maxOutputDerivativeOrder=\"0\"",
        )
    })
}

/// `fmi2DoStep` (synchronous; never returns fmi2Pending).
///
/// # Safety
/// See the module documentation.
pub unsafe fn do_step<M: CoSimModel>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2DoStep";
    // SAFETY: caller's contract.
    unsafe {
        run::<M>(c, F, |inst| {
            inst.do_step(F, current_communication_point, communication_step_size)
        })
    }
}

/// `fmi2CancelStep`: only legal in StepInProgress, which this synchronous FMU never enters.
///
/// # Safety
/// See the module documentation.
pub unsafe fn cancel_step<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2CancelStep";
    // SAFETY: caller's contract.
    unsafe {
        run::<M>(c, F, |inst| {
            match inst.check_mask(F, allowed::CANCEL_STEP) {
                Err(s) => s,
                Ok(()) => inst.reject(&format!("{F}: no asynchronous steps")),
            }
        })
    }
}

/// Common part of the status getters: state check, NULL check, then `f`.
///
/// # Safety
/// See the module documentation.
unsafe fn status_generic<M: CoSimModel, T>(
    c: fmi2Component,
    func: &'static str,
    kind: c_int,
    value: *mut T,
    f: impl FnOnce(&Inst<M>, c_int) -> Option<T>,
) -> fmi2Status {
    let body = |inst: &mut Inst<M>| {
        if let Err(s) = inst.check_mask(func, allowed::GET_STATUS) {
            return s;
        }
        if value.is_null() {
            return inst.reject(&format!("{func}: value pointer is NULL"));
        }
        match f(inst, kind) {
            Some(v) => {
                // SAFETY: non-NULL writable pointer by the caller's contract.
                unsafe { *value = v };
                Status::Ok
            }
            None => {
                inst.log_error(&format!("{func}: status kind {kind} is not available"));
                Status::Discard
            }
        }
    };
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, func, body) }
}

/// `fmi2GetStatus`: `fmi2DoStepStatus` is not available (no asynchronous steps): fmi2Discard.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_status<M: CoSimModel>(
    c: fmi2Component,
    kind: c_int,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: caller's contract.
    unsafe { status_generic::<M, fmi2Status>(c, "fmi2GetStatus", kind, value, |_, _| None) }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_real_status<M: CoSimModel>(
    c: fmi2Component,
    kind: c_int,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: caller's contract.
    unsafe {
        status_generic::<M, fmi2Real>(c, "fmi2GetRealStatus", kind, value, |inst, k| {
            (k == fmi2StatusKind::fmi2LastSuccessfulTime as c_int)
                .then_some(inst.last_successful_time)
        })
    }
}

/// `fmi2GetIntegerStatus`: no integer status is defined in FMI 2.0: fmi2Discard.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_integer_status<M: CoSimModel>(
    c: fmi2Component,
    kind: c_int,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: caller's contract.
    unsafe { status_generic::<M, fmi2Integer>(c, "fmi2GetIntegerStatus", kind, value, |_, _| None) }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` (true after the model asked to terminate).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_boolean_status<M: CoSimModel>(
    c: fmi2Component,
    kind: c_int,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: caller's contract.
    unsafe {
        status_generic::<M, fmi2Boolean>(c, "fmi2GetBooleanStatus", kind, value, |inst, k| {
            (k == fmi2StatusKind::fmi2Terminated as c_int).then_some(if inst.terminate_requested {
                fmi2True
            } else {
                fmi2False
            })
        })
    }
}

/// `fmi2GetStringStatus`: `fmi2PendingStatus` is not available: fmi2Discard.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_string_status<M: CoSimModel>(
    c: fmi2Component,
    kind: c_int,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: caller's contract.
    unsafe { status_generic::<M, fmi2String>(c, "fmi2GetStringStatus", kind, value, |_, _| None) }
}
