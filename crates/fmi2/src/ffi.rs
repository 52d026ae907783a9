//! The C ABI layer: generic implementations of every FMI 2.0 common and Co-Simulation
//! function, called by the thin `#[no_mangle]` wrappers that [`export_fmi2!`](crate::export_fmi2)
//! generates. This is the only module with `unsafe` code.
//!
//! Every function catches panics (`catch_unwind`) and returns `fmi2Fatal` (NULL for
//! Instantiate) instead of unwinding into C; a panicking instance is put into the Fatal state.
//!
//! # Safety (common to all functions)
//! The caller (the FMI master) must respect the FMI 2.0 C API: `c` is NULL or a pointer
//! returned by [`instantiate`] of the same model type and not yet freed; array arguments
//! point to at least `nvr` (resp. `n`) valid elements when non-NULL; strings are
//! NUL-terminated; an instance is not called from two threads at the same time.

use crate::instance::{allowed, Instance, State};
use crate::model::{c_string, CoSimModel, Logger, LAYER_LOG_CATEGORIES};
use crate::state::{self, Snapshot};
use crate::types::fmi2Status::{self, *};
use crate::types::*;
use crate::vars::{Value, VarKind};
use std::ffi::{c_char, c_int, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// Call the master's variadic logger as `logger(env, name, status, category, "%s", msg)`.
pub(crate) fn call_logger(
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

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// Run `f` on the instance behind `c`, catching panics.
///
/// # Safety
/// See the module documentation.
unsafe fn with_instance<M: CoSimModel>(
    c: fmi2Component,
    func: &str,
    f: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Error;
    }
    let p = c.cast::<Instance<M>>();
    let r = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` is non-NULL and, by the caller's contract, a live instance of type M
        // that no other thread uses during this call; the borrow ends with the closure.
        let inst = unsafe { &mut *p };
        f(inst)
    }));
    match r {
        Ok(s) => s,
        Err(e) => {
            let msg = format!("{func}: internal error (panic): {}", panic_text(&*e));
            let _ = catch_unwind(AssertUnwindSafe(|| {
                // SAFETY: as above; the previous borrow ended when the closure unwound.
                let inst = unsafe { &mut *p };
                inst.state = State::Fatal;
                inst.ctx.log_status(fmi2Fatal, &msg);
            }));
            fmi2Fatal
        }
    }
}

/// `&[T]` from a C array; `None` if `p` is NULL while `n > 0`.
///
/// # Safety
/// `p` must point to `n` valid elements when non-NULL.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-NULL and, by the caller's contract, valid for `n` elements.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// `&mut [T]` from a C array; `None` if `p` is NULL while `n > 0`.
///
/// # Safety
/// `p` must point to `n` valid, writable elements when non-NULL.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-NULL and, by the caller's contract, valid and writable for `n` elements.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// A Rust string from a C string (lossy UTF-8); `None` for NULL.
///
/// # Safety
/// `s` must be NULL or NUL-terminated.
unsafe fn opt_str(s: fmi2String) -> Option<String> {
    if s.is_null() {
        None
    } else {
        // SAFETY: non-NULL NUL-terminated string by the caller's contract.
        Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
    }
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
    let r = catch_unwind(AssertUnwindSafe(|| {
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
        let mut categories: Vec<&'static str> = LAYER_LOG_CATEGORIES.iter().map(|c| c.0).collect();
        categories.extend(M::INFO.log_categories.iter().map(|c| c.0));
        let log = Logger::new(
            logger,
            cb.componentEnvironment,
            categories,
            logging_on != fmi2False,
        );
        let name_s = name.clone().unwrap_or_default();
        let early_error = |msg: &str| {
            log.log(&name_s, fmi2Error, "logStatusError", msg);
        };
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
        let expected = crate::xml::guid::<M>();
        if given_guid.as_deref() != Some(expected.as_str()) {
            early_error(&format!(
                "fmi2Instantiate: wrong GUID {:?}, expected {expected}",
                given_guid.unwrap_or_default()
            ));
            return ptr::null_mut();
        }
        let resource_dir = res.as_deref().and_then(crate::uri::file_uri_to_path);
        if let (Some(r), None) = (&res, &resource_dir) {
            log.log(
                &name,
                fmi2Warning,
                "logStatusWarning",
                &format!(
                    "fmi2Instantiate: cannot use fmuResourceLocation '{r}' (not a local file URI)"
                ),
            );
        }
        match Instance::<M>::new(name, resource_dir, log, expected) {
            Ok(inst) => {
                inst.log_event("fmi2Instantiate: -> Instantiated");
                Box::into_raw(Box::new(inst)).cast()
            }
            Err(e) => {
                let (ctx, msg) = *e;
                ctx.log_status(fmi2Error, &format!("fmi2Instantiate: {msg}"));
                ptr::null_mut()
            }
        }
    }));
    r.unwrap_or(ptr::null_mut())
}

/// `fmi2FreeInstance`; also frees FMU states this instance handed out and that the master
/// did not free.
///
/// # Safety
/// See the module documentation; `c` is invalid afterwards.
pub unsafe fn free_instance<M: CoSimModel>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` came from Box::into_raw in `instantiate` (caller's contract) and is
        // freed exactly once here.
        let inst = unsafe { Box::from_raw(c.cast::<Instance<M>>()) };
        for s in &inst.snapshots {
            // SAFETY: every pointer in `snapshots` came from Box::into_raw and was not freed
            // (FreeFMUstate removes it from the list).
            drop(unsafe { Box::from_raw(*s) });
        }
        drop(inst);
    }));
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
    let body = |inst: &mut Instance<M>| {
        // SAFETY: `categories` holds `n` strings by the caller's contract.
        let Some(cats) = (unsafe { slice(categories, n) }) else {
            inst.log_error("fmi2SetDebugLogging: categories is NULL with nCategories > 0");
            return fmi2Error;
        };
        let mut names = Vec::with_capacity(n);
        for &s in cats {
            // SAFETY: each entry is NULL or a NUL-terminated string.
            match unsafe { opt_str(s) } {
                Some(s) => names.push(s),
                None => {
                    inst.log_error("fmi2SetDebugLogging: NULL category name");
                    return fmi2Error;
                }
            }
        }
        inst.set_debug_logging(logging_on != fmi2False, &names)
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M>(c, "fmi2SetDebugLogging", body) }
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
    // SAFETY: caller's contract.
    unsafe {
        with_instance::<M>(c, "fmi2SetupExperiment", |inst| {
            inst.setup_experiment(
                (tolerance_defined != fmi2False).then_some(tolerance),
                start_time,
                (stop_time_defined != fmi2False).then_some(stop_time),
            )
        })
    }
}

macro_rules! simple {
    ($(#[$m:meta])* $name:ident, $fname:literal, $method:ident) => {
        $(#[$m])*
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $name<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
            // SAFETY: caller's contract.
            unsafe { with_instance::<M>(c, $fname, |inst| inst.$method()) }
        }
    };
}

simple!(
    /// `fmi2EnterInitializationMode`.
    enter_initialization_mode,
    "fmi2EnterInitializationMode",
    enter_initialization_mode
);
simple!(
    /// `fmi2ExitInitializationMode`.
    exit_initialization_mode,
    "fmi2ExitInitializationMode",
    exit_initialization_mode
);
simple!(
    /// `fmi2Terminate`.
    terminate,
    "fmi2Terminate",
    terminate
);
simple!(
    /// `fmi2Reset`.
    reset,
    "fmi2Reset",
    reset
);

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
    put: impl Fn(&mut Instance<M>, Value, &mut T),
) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        if let Err(s) = inst.check_state(func, allowed::GET) {
            return s;
        }
        // SAFETY: `vr` and `value` hold `nvr` elements by the caller's contract.
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            inst.log_error(&format!("{func}: NULL vr or value array with nvr = {nvr}"));
            return fmi2Error;
        };
        match inst.get_values(func, kind, vrs) {
            Ok(vals) => {
                for (v, o) in vals.into_iter().zip(out.iter_mut()) {
                    put(inst, v, o);
                }
                fmi2OK
            }
            Err(s) => s,
        }
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M>(c, func, body) }
}

/// `fmi2GetReal`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_real<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: caller's contract.
    unsafe {
        get_generic::<M, _>(
            c,
            "fmi2GetReal",
            VarKind::Real,
            vr,
            nvr,
            value,
            |_, v, o| {
                if let Value::Real(x) = v {
                    *o = x;
                }
            },
        )
    }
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
    // SAFETY: caller's contract.
    unsafe {
        get_generic::<M, _>(
            c,
            "fmi2GetInteger",
            VarKind::Integer,
            vr,
            nvr,
            value,
            |_, v, o| {
                if let Value::Integer(x) = v {
                    *o = x;
                }
            },
        )
    }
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
    // SAFETY: caller's contract.
    unsafe {
        get_generic::<M, _>(
            c,
            "fmi2GetBoolean",
            VarKind::Boolean,
            vr,
            nvr,
            value,
            |_, v, o| {
                if let Value::Boolean(x) = v {
                    *o = if x { fmi2True } else { fmi2False };
                }
            },
        )
    }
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
    const F: &str = "fmi2GetString";
    let body = |inst: &mut Instance<M>| {
        if let Err(s) = inst.check_state(F, allowed::GET) {
            return s;
        }
        // SAFETY: `vr` and `value` hold `nvr` elements by the caller's contract.
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            inst.log_error(&format!("{F}: NULL vr or value array with nvr = {nvr}"));
            return fmi2Error;
        };
        match inst.get_values(F, VarKind::String, vrs) {
            Ok(vals) => {
                inst.strings = vals
                    .into_iter()
                    .map(|v| match v {
                        Value::String(s) => c_string(&s),
                        _ => CString::default(),
                    })
                    .collect();
                for (s, o) in inst.strings.iter().zip(out.iter_mut()) {
                    *o = s.as_ptr();
                }
                fmi2OK
            }
            Err(s) => s,
        }
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M>(c, F, body) }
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
    let body = |inst: &mut Instance<M>| {
        if let Err(s) = inst.check_state(func, allowed::SET) {
            return s;
        }
        // SAFETY: `vr` and `value` hold `nvr` elements by the caller's contract.
        let (Some(vrs), Some(vals)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) })
        else {
            inst.log_error(&format!("{func}: NULL vr or value array with nvr = {nvr}"));
            return fmi2Error;
        };
        let mut converted = Vec::with_capacity(nvr);
        for &v in vals {
            match conv(v) {
                Ok(v) => converted.push(v),
                Err(e) => {
                    inst.log_error(&format!("{func}: {e}; nothing was set"));
                    return fmi2Error;
                }
            }
        }
        inst.set_values(func, vrs, converted)
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M>(c, func, body) }
}

/// `fmi2SetReal`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_real<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: caller's contract.
    unsafe { set_generic::<M, _>(c, "fmi2SetReal", vr, nvr, value, |v| Ok(Value::Real(v))) }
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
    let conv = |s: fmi2String| {
        if s.is_null() {
            return Err("NULL string value".to_string());
        }
        // SAFETY: non-NULL NUL-terminated string by the caller's contract.
        let cs = unsafe { CStr::from_ptr(s) };
        cs.to_str()
            .map(|s| Value::String(s.to_string()))
            .map_err(|_| "string value is not valid UTF-8".to_string())
    };
    // SAFETY: caller's contract.
    unsafe { set_generic::<M, _>(c, "fmi2SetString", vr, nvr, value, conv) }
}

/// `fmi2GetFMUstate`: allocates a new state if `*state` is NULL, else overwrites the state
/// `*state` (which must be one of this instance's).
///
/// # Safety
/// See the module documentation; `state` must be NULL or point to a writable pointer.
pub unsafe fn get_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    let body = |inst: &mut Instance<M>| {
        if let Err(s) = inst.check_state(F, allowed::FMU_STATE) {
            return s;
        }
        if state.is_null() {
            inst.log_error(&format!("{F}: FMUstate pointer is NULL"));
            return fmi2Error;
        }
        let snap = inst.snapshot();
        // SAFETY: `state` is non-NULL and points to a readable, writable fmi2FMUstate.
        let cur = unsafe { *state }.cast::<Snapshot>();
        if cur.is_null() {
            let p = Box::into_raw(Box::new(snap));
            inst.snapshots.push(p);
            // SAFETY: as above.
            unsafe { *state = p.cast() };
        } else if inst.snapshots.contains(&cur) {
            // SAFETY: `cur` is a live snapshot of this instance (checked above).
            unsafe { *cur = snap };
        } else {
            inst.log_error(&format!(
                "{F}: *FMUstate is not NULL and not a state of this instance"
            ));
            return fmi2Error;
        }
        fmi2OK
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M>(c, F, body) }
}

/// Look up a live snapshot of `inst`.
fn own_snapshot<M: CoSimModel>(
    inst: &Instance<M>,
    func: &str,
    state: fmi2FMUstate,
) -> Option<*mut Snapshot> {
    let p = state.cast::<Snapshot>();
    if !p.is_null() && inst.snapshots.contains(&p) {
        Some(p)
    } else {
        inst.log_error(&format!(
            "{func}: FMUstate is NULL or not a state of this instance"
        ));
        None
    }
}

/// `fmi2SetFMUstate`: restores everything (variables, model state, time, calling-sequence
/// state, experiment); allowed also in the Error state.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_fmu_state<M: CoSimModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    let body = |inst: &mut Instance<M>| {
        if let Err(s) = inst.check_state(F, allowed::SET_FMU_STATE) {
            return s;
        }
        let Some(p) = own_snapshot(inst, F, state) else {
            return fmi2Error;
        };
        // SAFETY: `p` is a live snapshot owned by this instance; cloned before use so
        // no borrow of it overlaps the mutation of `inst`.
        let snap = unsafe { (*p).clone() };
        inst.restore(&snap)
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M>(c, F, body) }
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to NULL (NULL `*state` is a no-op).
///
/// # Safety
/// See the module documentation.
pub unsafe fn free_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    let body = |inst: &mut Instance<M>| {
        if let Err(s) = inst.check_state(F, allowed::SET_FMU_STATE) {
            return s;
        }
        if state.is_null() {
            inst.log_error(&format!("{F}: FMUstate pointer is NULL"));
            return fmi2Error;
        }
        // SAFETY: non-NULL pointer to an fmi2FMUstate by the caller's contract.
        let cur = unsafe { *state };
        if cur.is_null() {
            return fmi2OK;
        }
        let Some(p) = own_snapshot(inst, F, cur) else {
            return fmi2Error;
        };
        inst.snapshots.retain(|&x| x != p);
        // SAFETY: `p` came from Box::into_raw and was just removed from the live list,
        // so it is freed exactly once; then the master's pointer is cleared.
        unsafe {
            drop(Box::from_raw(p));
            *state = ptr::null_mut();
        }
        fmi2OK
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M>(c, F, body) }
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
    const F: &str = "fmi2SerializedFMUstateSize";
    let body = |inst: &mut Instance<M>| {
        if let Err(s) = inst.check_state(F, allowed::FMU_STATE) {
            return s;
        }
        let Some(p) = own_snapshot(inst, F, state) else {
            return fmi2Error;
        };
        if size.is_null() {
            inst.log_error(&format!("{F}: size pointer is NULL"));
            return fmi2Error;
        }
        // SAFETY: `p` is a live snapshot of this instance; `size` is non-NULL, writable.
        unsafe { *size = state::serialize(&*p, &inst.guid).len() };
        fmi2OK
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M>(c, F, body) }
}

/// `fmi2SerializeFMUstate`: `size` must be at least the serialized size.
///
/// # Safety
/// See the module documentation.
pub unsafe fn serialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    data: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    let body = |inst: &mut Instance<M>| {
        if let Err(s) = inst.check_state(F, allowed::FMU_STATE) {
            return s;
        }
        let Some(p) = own_snapshot(inst, F, state) else {
            return fmi2Error;
        };
        // SAFETY: `p` is a live snapshot of this instance.
        let bytes = state::serialize(unsafe { &*p }, &inst.guid);
        if size < bytes.len() {
            inst.log_error(&format!(
                "{F}: buffer of {size} bytes is too small, {} needed",
                bytes.len()
            ));
            return fmi2Error;
        }
        // SAFETY: `data` holds `size` writable bytes by the caller's contract.
        let Some(out) = (unsafe { slice_mut(data.cast::<u8>(), size) }) else {
            inst.log_error(&format!("{F}: data is NULL"));
            return fmi2Error;
        };
        out[..bytes.len()].copy_from_slice(&bytes);
        fmi2OK
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M>(c, F, body) }
}

/// `fmi2DeSerializeFMUstate`: validates the blob (see [`crate::state`]); on success stores a new
/// state in `*state` (or overwrites `*state` if it is one of this instance's).
///
/// # Safety
/// See the module documentation.
pub unsafe fn deserialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    data: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    let body = |inst: &mut Instance<M>| {
        if let Err(s) = inst.check_state(F, allowed::FMU_STATE) {
            return s;
        }
        // SAFETY: `data` holds `size` bytes by the caller's contract.
        let Some(bytes) = (unsafe { slice(data.cast::<u8>(), size) }) else {
            inst.log_error(&format!("{F}: data is NULL"));
            return fmi2Error;
        };
        if state.is_null() {
            inst.log_error(&format!("{F}: FMUstate pointer is NULL"));
            return fmi2Error;
        }
        let snap = match state::deserialize(bytes, &inst.guid, &inst.layout) {
            Ok(s) => s,
            Err(e) => {
                inst.log_error(&format!("{F}: invalid serialized state: {e}"));
                return fmi2Error;
            }
        };
        // SAFETY: `state` is non-NULL and points to a readable, writable fmi2FMUstate.
        let cur = unsafe { *state }.cast::<Snapshot>();
        if cur.is_null() {
            let p = Box::into_raw(Box::new(snap));
            inst.snapshots.push(p);
            // SAFETY: as above.
            unsafe { *state = p.cast() };
        } else if inst.snapshots.contains(&cur) {
            // SAFETY: `cur` is a live snapshot of this instance.
            unsafe { *cur = snap };
        } else {
            inst.log_error(&format!(
                "{F}: *FMUstate is not NULL and not a state of this instance"
            ));
            return fmi2Error;
        }
        fmi2OK
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M>(c, F, body) }
}

/// `fmi2GetDirectionalDerivative`: not supported (providesDirectionalDerivative = false).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_directional_derivative<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    // SAFETY: caller's contract.
    unsafe {
        with_instance::<M>(c, F, |inst| {
            if let Err(s) = inst.check_state(F, allowed::GET) {
                return s;
            }
            inst.log_error(&format!(
                "{F}: not supported (providesDirectionalDerivative=\"false\")"
            ));
            fmi2Error
        })
    }
}

/// `fmi2SetRealInputDerivatives`: not supported (canInterpolateInputs = false).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_real_input_derivatives<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    // SAFETY: caller's contract.
    unsafe {
        with_instance::<M>(c, F, |inst| {
            if let Err(s) = inst.check_state(F, allowed::SET) {
                return s;
            }
            inst.log_error(&format!(
                "{F}: not supported (canInterpolateInputs=\"false\")"
            ));
            fmi2Error
        })
    }
}

/// `fmi2GetRealOutputDerivatives`: not supported (maxOutputDerivativeOrder = 0).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_real_output_derivatives<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    // SAFETY: caller's contract.
    unsafe {
        with_instance::<M>(c, F, |inst| {
            if let Err(s) = inst.check_state(F, allowed::GET_OUTPUT_DERIVATIVES) {
                return s;
            }
            inst.log_error(&format!(
                "{F}: not supported (maxOutputDerivativeOrder=\"0\")"
            ));
            fmi2Error
        })
    }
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
    // SAFETY: caller's contract.
    unsafe {
        with_instance::<M>(c, "fmi2DoStep", |inst| {
            inst.do_step(current_communication_point, communication_step_size)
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
        with_instance::<M>(c, F, |inst| {
            match inst.check_state(F, allowed::CANCEL_STEP) {
                Err(s) => s,
                Ok(()) => {
                    inst.log_error(&format!("{F}: no asynchronous steps"));
                    fmi2Error
                }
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
    f: impl FnOnce(&Instance<M>, c_int) -> Option<T>,
) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        if let Err(s) = inst.check_state(func, allowed::GET_STATUS) {
            return s;
        }
        if value.is_null() {
            inst.log_error(&format!("{func}: value pointer is NULL"));
            return fmi2Error;
        }
        match f(inst, kind) {
            Some(v) => {
                // SAFETY: non-NULL writable pointer by the caller's contract.
                unsafe { *value = v };
                fmi2OK
            }
            None => {
                inst.log_error(&format!("{func}: status kind {kind} is not available"));
                fmi2Discard
            }
        }
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M>(c, func, body) }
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
