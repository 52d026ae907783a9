//! The FMI 3.0 C ABI: generic implementations of all 75 functions of `fmi3Functions.h`,
//! called by the thin `#[no_mangle]` wrappers that [`export_fmi3!`](crate::export_fmi3)
//! generates. The logic shared with FMI 2.0 lives in `crate::cabi` and the core.
//!
//! C `bool` arguments are received as `u8` (any non-zero byte is true), so that a master
//! passing another byte than 0/1 cannot cause undefined behaviour.
//!
//! # Safety (common to all functions)
//! The caller (the FMI master) must respect the FMI 3.0 C API: `c` is NULL or a pointer
//! returned by [`instantiate_co_simulation`] of the same model type and not yet freed; array
//! arguments point to at least the given number of valid elements when non-NULL; strings
//! are NUL-terminated; an instance is not called from two threads at the same time.

use super::types::fmi3Status;
use super::types::*;
use super::{scalars_of, status, Fmi3, TIME_VR};
use crate::cabi::{self, c_string, guarded, opt_str, slice, slice_mut, with_instance};
use crate::core::face::{Face, Op};
use crate::core::instance::Instance;
use crate::core::model::{CoSimModel, LogSink, Status};
use crate::core::vars::{Value, VarKind};
use rijke_fmi_sys::RawStatus;
use std::ffi::{c_char, CString};
use std::ptr;

type Inst<M> = Instance<M, Fmi3>;

/// The master's `logMessage` (may be NULL: then nothing is logged).
struct Sink {
    func: Option<fmi3LogMessageCallback>,
    env: fmi3InstanceEnvironment,
}

impl LogSink for Sink {
    fn emit(&self, _instance: &str, s: Status, category: &str, msg: &str) {
        let Some(f) = self.func else { return };
        let (c, m) = (c_string(category), c_string(msg));
        // SAFETY: `f` is the master's non-NULL logMessage callback; both strings are valid
        // NUL-terminated strings for the duration of the call.
        unsafe { f(self.env, status(s) as RawStatus, c.as_ptr(), m.as_ptr()) }
    }
}

/// [`with_instance`] with the FMI 3.0 status.
///
/// # Safety
/// See the module documentation.
unsafe fn run<M: CoSimModel>(
    c: fmi3Instance,
    func: &str,
    f: impl FnOnce(&mut Inst<M>) -> Status,
) -> fmi3Status {
    // SAFETY: caller's contract.
    status(unsafe { with_instance::<M, Fmi3>(c, func, f) })
}

/// A function this face does not support: the state check of `op` (if any), then
/// fmi3Error with a log naming the state and saying why (and Terminated, as after every
/// error).
///
/// # Safety
/// See the module documentation.
pub unsafe fn unsupported<M: CoSimModel>(
    c: fmi3Instance,
    func: &str,
    op: Option<Op>,
    why: &str,
) -> fmi3Status {
    // SAFETY: caller's contract.
    unsafe {
        run::<M>(c, func, |inst| {
            if let Some(op) = op {
                if let Err(s) = inst.check_state(func, op) {
                    return s;
                }
            }
            let msg = format!(
                "{func}: not supported in state {} ({why})",
                Fmi3::state_name(inst.state)
            );
            inst.reject(&msg)
        })
    }
}

pub fn get_version() -> *const c_char {
    FMI3_VERSION.as_ptr().cast()
}

/// `fmi3InstantiateCoSimulation`. `resourcePath` is the absolute path of the unpacked
/// `resources/` folder (a `file:` URI is accepted too); `eventModeUsed` and required
/// intermediate variables are refused (this FMU has neither event mode nor intermediate
/// update).
///
/// # Safety
/// See the module documentation.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: CoSimModel>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: u8,
    logging_on: u8,
    event_mode_used: u8,
    _early_return_allowed: u8,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    _intermediate_update: Option<fmi3IntermediateUpdateCallback>,
) -> fmi3Instance {
    const F: &str = "fmi3InstantiateCoSimulation";
    let body = || {
        // SAFETY: NULL or NUL-terminated strings by the caller's contract.
        let (name, token, res) = unsafe {
            (
                opt_str(instance_name),
                opt_str(instantiation_token),
                opt_str(resource_path),
            )
        };
        let sink = Sink {
            func: log_message,
            env: instance_environment,
        };
        let early_error = |msg: &str| sink.emit("", Status::Error, "logStatusError", msg);
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            early_error(&format!("{F}: instanceName must be a non-empty string"));
            return ptr::null_mut();
        };
        let expected = super::instantiation_token::<M>();
        if token.as_deref() != Some(expected.as_str()) {
            early_error(&format!(
                "{F}: wrong instantiationToken {:?}, expected {expected}",
                token.unwrap_or_default()
            ));
            return ptr::null_mut();
        }
        if event_mode_used != 0 {
            early_error(&format!(
                "{F}: eventModeUsed = true, but this FMU has no event mode (hasEventMode=\"false\")"
            ));
            return ptr::null_mut();
        }
        if n_required_intermediate_variables > 0 {
            early_error(&format!(
                "{F}: {n_required_intermediate_variables} required intermediate variables, but \
                 this FMU provides no intermediate update (providesIntermediateUpdate=\"false\")"
            ));
            return ptr::null_mut();
        }
        let resource_dir = res.as_deref().and_then(crate::core::uri::file_uri_to_path);
        if let (Some(r), None, true) = (&res, &resource_dir, logging_on != 0) {
            sink.emit(
                &name,
                Status::Warning,
                "logStatusWarning",
                &format!("{F}: cannot use resourcePath '{r}' (not an absolute path)"),
            );
        }
        match Inst::<M>::new(
            name,
            resource_dir,
            Box::new(sink),
            logging_on != 0,
            expected,
        ) {
            Ok(inst) => {
                inst.log_event(&format!("{F}: -> Instantiated"));
                Box::into_raw(Box::new(inst)).cast()
            }
            Err(e) => {
                let (ctx, msg) = *e;
                ctx.log_status(Status::Error, &format!("{F}: {msg}"));
                ptr::null_mut()
            }
        }
    };
    guarded(body, ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` / `fmi3InstantiateScheduledExecution`: this is a
/// Co-Simulation FMU only; NULL and a log message.
pub fn instantiate_other(
    func: &str,
    instance_environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    guarded(
        || {
            Sink {
                func: log_message,
                env: instance_environment,
            }
            .emit(
                "",
                Status::Error,
                "logStatusError",
                &format!("{func}: not supported, this FMU implements Co-Simulation only"),
            );
            ptr::null_mut()
        },
        ptr::null_mut(),
    )
}

/// `fmi3FreeInstance`.
///
/// # Safety
/// See the module documentation; `c` is invalid afterwards.
pub unsafe fn free_instance<M: CoSimModel>(c: fmi3Instance) {
    // SAFETY: caller's contract.
    unsafe { cabi::free_instance::<M, Fmi3>(c) }
}

/// `fmi3SetDebugLogging`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_debug_logging<M: CoSimModel>(
    c: fmi3Instance,
    logging_on: u8,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: caller's contract.
    status(unsafe {
        cabi::set_debug_logging::<M, Fmi3>(c, "fmi3SetDebugLogging", logging_on != 0, n, categories)
    })
}

/// `fmi3EnterInitializationMode` (with the experiment: tolerance, start and stop time).
///
/// # Safety
/// See the module documentation.
pub unsafe fn enter_initialization_mode<M: CoSimModel>(
    c: fmi3Instance,
    tolerance_defined: u8,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: u8,
    stop_time: fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3EnterInitializationMode";
    let experiment = (
        (tolerance_defined != 0).then_some(tolerance),
        start_time,
        (stop_time_defined != 0).then_some(stop_time),
    );
    // SAFETY: caller's contract.
    unsafe {
        run::<M>(c, F, |inst| {
            inst.enter_initialization_mode(F, Some(experiment))
        })
    }
}

/// `fmi3ExitInitializationMode`: enters StepMode (no event mode).
///
/// # Safety
/// See the module documentation.
pub unsafe fn exit_initialization_mode<M: CoSimModel>(c: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3ExitInitializationMode";
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, F, |inst| inst.exit_initialization_mode(F)) }
}

/// `fmi3Terminate`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn terminate<M: CoSimModel>(c: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3Terminate";
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, F, |inst| inst.terminate(F)) }
}

/// `fmi3Reset`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn reset<M: CoSimModel>(c: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3Reset";
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, F, |inst| inst.reset(F)) }
}

/// The scalar indices of `vrs` for a get or set of `kind` (`None`: a type with no
/// variables in this face, named `type_name`), or the rejection. `time` (value reference
/// 0) is reported as `None` in its slot.
fn resolve<M: CoSimModel>(
    inst: &mut Inst<M>,
    func: &str,
    kind: Option<VarKind>,
    type_name: &str,
    vrs: &[fmi3ValueReference],
    n_values: usize,
) -> Result<Vec<Option<std::ops::Range<u32>>>, Status> {
    let mut out = Vec::with_capacity(vrs.len());
    let mut total = 0usize;
    for &vr in vrs {
        if vr == TIME_VR {
            if kind != Some(VarKind::Real) {
                return Err(inst.reject(&format!(
                    "{func}: value reference {vr} ('time') is a Float64, not a {type_name}"
                )));
            }
            total += 1;
            out.push(None);
            continue;
        }
        let Some(r) = scalars_of(&inst.layout, vr) else {
            return Err(inst.reject(&format!("{func}: unknown value reference {vr}")));
        };
        let d = &inst.layout.decls[(vr - 1) as usize];
        if Some(d.kind) != kind {
            let msg = format!(
                "{func}: value reference {vr} ('{}') is a {}, not a {type_name}",
                d.name,
                Fmi3::type_name(d.kind)
            );
            return Err(inst.reject(&msg));
        }
        total += r.len();
        out.push(Some(r));
    }
    if total != n_values {
        return Err(inst.reject(&format!(
            "{func}: nValues = {n_values}, but the {} value references have {total} elements",
            vrs.len()
        )));
    }
    Ok(out)
}

/// Common part of the getters: the values of `vrs` (arrays expanded, `time` included) in
/// order, then `put` writes them out.
///
/// # Safety
/// See the module documentation.
#[allow(clippy::too_many_arguments)]
unsafe fn get_generic<M: CoSimModel, T>(
    c: fmi3Instance,
    func: &'static str,
    kind: Option<VarKind>,
    type_name: &'static str,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    value: *mut T,
    n_values: usize,
    put: impl Fn(&mut Inst<M>, Vec<Value>, &mut [T]),
) -> fmi3Status {
    let body = |inst: &mut Inst<M>| {
        if let Err(s) = inst.check_state(func, Op::Get) {
            return s;
        }
        // SAFETY: `vr` holds `n_vr` and `value` `n_values` elements by the caller's contract.
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, n_vr) }, unsafe {
            slice_mut(value, n_values)
        }) else {
            return inst.reject(&format!(
                "{func}: NULL valueReferences or values with nValueReferences = {n_vr}, nValues = {n_values}"
            ));
        };
        let ranges = match resolve(inst, func, kind, type_name, vrs, n_values) {
            Ok(r) => r,
            Err(s) => return s,
        };
        let Some(kind) = kind else {
            return Status::Ok; // no value references (a type without variables)
        };
        let idx: Vec<u32> = ranges.iter().flatten().flat_map(|r| r.clone()).collect();
        let vals = match inst.get_values(func, kind, &idx) {
            Ok(v) => v,
            Err(s) => return s,
        };
        let mut it = vals.into_iter();
        let mut all = Vec::with_capacity(n_values);
        for r in &ranges {
            match r {
                None => all.push(Value::Real(inst.time)),
                Some(r) => all.extend(it.by_ref().take(r.len())),
            }
        }
        put(inst, all, out);
        Status::Ok
    };
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, func, body) }
}

/// Common part of the setters.
///
/// # Safety
/// See the module documentation.
#[allow(clippy::too_many_arguments)]
unsafe fn set_generic<M: CoSimModel, T: Copy>(
    c: fmi3Instance,
    func: &'static str,
    kind: Option<VarKind>,
    type_name: &'static str,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    value: *const T,
    n_values: usize,
    conv: impl Fn(T) -> Result<Value, String>,
) -> fmi3Status {
    let body = |inst: &mut Inst<M>| {
        if let Err(s) = inst.check_state(func, Op::Set) {
            return s;
        }
        // SAFETY: `vr` holds `n_vr` and `value` `n_values` elements by the caller's contract.
        let (Some(vrs), Some(vals)) = (unsafe { slice(vr, n_vr) }, unsafe {
            slice(value, n_values)
        }) else {
            return inst.reject(&format!(
                "{func}: NULL valueReferences or values with nValueReferences = {n_vr}, nValues = {n_values}"
            ));
        };
        let ranges = match resolve(inst, func, kind, type_name, vrs, n_values) {
            Ok(r) => r,
            Err(s) => return s,
        };
        if ranges.iter().any(Option::is_none) {
            return inst.reject(&format!(
                "{func}: the independent variable 'time' cannot be set; nothing was set"
            ));
        }
        let idx: Vec<u32> = ranges.iter().flatten().flat_map(|r| r.clone()).collect();
        let mut converted = Vec::with_capacity(n_values);
        for &v in vals {
            match conv(v) {
                Ok(v) => converted.push(v),
                Err(e) => return inst.reject(&format!("{func}: {e}; nothing was set")),
            }
        }
        inst.set_values(func, &idx, converted)
    };
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, func, body) }
}

/// Getter and setter of a type no variable of this face has (Float32, Int8, ...): OK for
/// no value references, else a type error naming the variable.
macro_rules! absent_type {
    ($get:ident, $set:ident, $t:ty, $gname:literal, $sname:literal, $tname:literal) => {
        #[doc = concat!("`", $gname, "` (no ", $tname, " variables).")]
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $get<M: CoSimModel>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            n_vr: usize,
            value: *mut $t,
            n_values: usize,
        ) -> fmi3Status {
            // SAFETY: caller's contract.
            unsafe {
                get_generic::<M, $t>(
                    c,
                    $gname,
                    None,
                    $tname,
                    vr,
                    n_vr,
                    value,
                    n_values,
                    |_, _, _| {},
                )
            }
        }

        #[doc = concat!("`", $sname, "` (no ", $tname, " variables).")]
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $set<M: CoSimModel>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            n_vr: usize,
            value: *const $t,
            n_values: usize,
        ) -> fmi3Status {
            // SAFETY: caller's contract.
            unsafe {
                set_generic::<M, $t>(c, $sname, None, $tname, vr, n_vr, value, n_values, |_| {
                    Err("no variable of this type".to_string())
                })
            }
        }
    };
}

absent_type!(
    get_float32,
    set_float32,
    fmi3Float32,
    "fmi3GetFloat32",
    "fmi3SetFloat32",
    "Float32"
);
absent_type!(
    get_int8,
    set_int8,
    fmi3Int8,
    "fmi3GetInt8",
    "fmi3SetInt8",
    "Int8"
);
absent_type!(
    get_uint8,
    set_uint8,
    fmi3UInt8,
    "fmi3GetUInt8",
    "fmi3SetUInt8",
    "UInt8"
);
absent_type!(
    get_int16,
    set_int16,
    fmi3Int16,
    "fmi3GetInt16",
    "fmi3SetInt16",
    "Int16"
);
absent_type!(
    get_uint16,
    set_uint16,
    fmi3UInt16,
    "fmi3GetUInt16",
    "fmi3SetUInt16",
    "UInt16"
);
absent_type!(
    get_uint32,
    set_uint32,
    fmi3UInt32,
    "fmi3GetUInt32",
    "fmi3SetUInt32",
    "UInt32"
);
absent_type!(
    get_int64,
    set_int64,
    fmi3Int64,
    "fmi3GetInt64",
    "fmi3SetInt64",
    "Int64"
);
absent_type!(
    get_uint64,
    set_uint64,
    fmi3UInt64,
    "fmi3GetUInt64",
    "fmi3SetUInt64",
    "UInt64"
);

/// Getter and setter of a type with variables: values converted between the C type and
/// the core's [`Value`] by `$to` (read) and `$from` (written).
macro_rules! typed {
    ($get:ident, $set:ident, $t:ty, $kind:ident, $tname:literal, $gname:literal, $sname:literal,
     $to:expr, $from:expr) => {
        #[doc = concat!("`", $gname, "`.")]
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $get<M: CoSimModel>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            n_vr: usize,
            value: *mut $t,
            n_values: usize,
        ) -> fmi3Status {
            let put = |_: &mut Inst<M>, vals: Vec<Value>, out: &mut [$t]| {
                for (v, o) in vals.into_iter().zip(out) {
                    if let Some(x) = $to(v) {
                        *o = x;
                    }
                }
            };
            // SAFETY: caller's contract.
            unsafe {
                get_generic::<M, _>(
                    c,
                    $gname,
                    Some(VarKind::$kind),
                    $tname,
                    vr,
                    n_vr,
                    value,
                    n_values,
                    put,
                )
            }
        }

        #[doc = concat!("`", $sname, "`.")]
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $set<M: CoSimModel>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            n_vr: usize,
            value: *const $t,
            n_values: usize,
        ) -> fmi3Status {
            // SAFETY: caller's contract.
            unsafe {
                set_generic::<M, _>(
                    c,
                    $sname,
                    Some(VarKind::$kind),
                    $tname,
                    vr,
                    n_vr,
                    value,
                    n_values,
                    |v: $t| Ok($from(v)),
                )
            }
        }
    };
}

/// `fmi3GetFloat64` (value reference 0 is `time`; without allocating for scalars and
/// arrays: a master calls it every step).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_float64<M: CoSimModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    value: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetFloat64";
    let body = |inst: &mut Inst<M>| {
        if let Err(s) = inst.check_state(F, Op::Get) {
            return s;
        }
        // SAFETY: `vr` holds `n_vr` and `value` `n_values` elements by the caller's contract.
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, n_vr) }, unsafe {
            slice_mut(value, n_values)
        }) else {
            return inst.reject(&format!(
                "{F}: NULL valueReferences or values with nValueReferences = {n_vr}, nValues = {n_values}"
            ));
        };
        if let Err(s) = check_float64(inst, F, vrs, n_values) {
            return s;
        }
        let mut pos = 0;
        for &v in vrs {
            match scalars_of(&inst.layout, v) {
                None => {
                    out[pos] = inst.time;
                    pos += 1;
                }
                Some(r) => {
                    let n = r.len();
                    let s = inst.get_reals(F, r, &mut out[pos..pos + n]);
                    if s != Status::Ok {
                        return s;
                    }
                    pos += n;
                }
            }
        }
        Status::Ok
    };
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, F, body) }
}

/// The checks of a Float64 get or set without building the index list: value references
/// known and Float64, `nValues` their element total.
fn check_float64<M: CoSimModel>(
    inst: &mut Inst<M>,
    func: &str,
    vrs: &[fmi3ValueReference],
    n_values: usize,
) -> Result<(), Status> {
    let mut total = 0;
    for &vr in vrs {
        if vr == TIME_VR {
            total += 1;
            continue;
        }
        let Some(r) = scalars_of(&inst.layout, vr) else {
            return Err(inst.reject(&format!("{func}: unknown value reference {vr}")));
        };
        let d = &inst.layout.decls[(vr - 1) as usize];
        if d.kind != VarKind::Real {
            let msg = format!(
                "{func}: value reference {vr} ('{}') is a {}, not a Float64",
                d.name,
                Fmi3::type_name(d.kind)
            );
            return Err(inst.reject(&msg));
        }
        total += r.len();
    }
    if total != n_values {
        return Err(inst.reject(&format!(
            "{func}: nValues = {n_values}, but the {} value references have {total} elements",
            vrs.len()
        )));
    }
    Ok(())
}

/// `fmi3SetFloat64` (without allocating for inputs: a master calls it every step).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_float64<M: CoSimModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    value: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    const F: &str = "fmi3SetFloat64";
    let body = |inst: &mut Inst<M>| {
        if let Err(s) = inst.check_state(F, Op::Set) {
            return s;
        }
        // SAFETY: `vr` holds `n_vr` and `value` `n_values` elements by the caller's contract.
        let (Some(vrs), Some(vals)) = (unsafe { slice(vr, n_vr) }, unsafe {
            slice(value, n_values)
        }) else {
            return inst.reject(&format!(
                "{F}: NULL valueReferences or values with nValueReferences = {n_vr}, nValues = {n_values}"
            ));
        };
        if let Err(s) = check_float64(inst, F, vrs, n_values) {
            return s;
        }
        if vrs.contains(&TIME_VR) {
            return inst.reject(&format!(
                "{F}: the independent variable 'time' cannot be set; nothing was set"
            ));
        }
        // A few ranges (one per value reference), checked above.
        let ranges: Vec<std::ops::Range<u32>> = vrs
            .iter()
            .map(|&v| scalars_of(&inst.layout, v).unwrap_or(0..0))
            .collect();
        inst.set_reals(F, ranges.iter().flat_map(|r| r.clone()), vals)
    };
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, F, body) }
}

typed!(
    get_int32,
    set_int32,
    fmi3Int32,
    Integer,
    "Int32",
    "fmi3GetInt32",
    "fmi3SetInt32",
    |v| match v {
        Value::Integer(x) => Some(x),
        _ => None,
    },
    Value::Integer
);
// C bool as bytes: written 0/1, any non-zero byte read as true.
typed!(
    get_boolean,
    set_boolean,
    u8,
    Boolean,
    "Boolean",
    "fmi3GetBoolean",
    "fmi3SetBoolean",
    |v| match v {
        Value::Boolean(x) => Some(x as u8),
        _ => None,
    },
    |v: u8| Value::Boolean(v != 0)
);

/// `fmi3GetString`: the returned pointers stay valid until the next fmi3GetString call on
/// this instance (or Reset/FreeInstance).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_string<M: CoSimModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    value: *mut fmi3String,
    n_values: usize,
) -> fmi3Status {
    let put = |inst: &mut Inst<M>, vals: Vec<Value>, out: &mut [fmi3String]| {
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
    unsafe {
        get_generic::<M, _>(
            c,
            "fmi3GetString",
            Some(VarKind::String),
            "String",
            vr,
            n_vr,
            value,
            n_values,
            put,
        )
    }
}

/// `fmi3SetString` (strings are copied; NULL or invalid UTF-8 is rejected).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_string<M: CoSimModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    value: *const fmi3String,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: each value is NULL or NUL-terminated by the caller's contract.
    let conv = |s: fmi3String| unsafe { cabi::utf8(s) }.map(Value::String);
    // SAFETY: caller's contract.
    unsafe {
        set_generic::<M, _>(
            c,
            "fmi3SetString",
            Some(VarKind::String),
            "String",
            vr,
            n_vr,
            value,
            n_values,
            conv,
        )
    }
}

/// `fmi3GetBinary` (no Binary variables).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_binary<M: CoSimModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    _value_sizes: *mut usize,
    value: *mut fmi3Binary,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: caller's contract.
    unsafe {
        get_generic::<M, _>(
            c,
            "fmi3GetBinary",
            None,
            "Binary",
            vr,
            n_vr,
            value,
            n_values,
            |_, _, _| {},
        )
    }
}

/// `fmi3SetBinary` (no Binary variables).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_binary<M: CoSimModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    _value_sizes: *const usize,
    value: *const fmi3Binary,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: caller's contract.
    unsafe {
        set_generic::<M, _>(
            c,
            "fmi3SetBinary",
            None,
            "Binary",
            vr,
            n_vr,
            value,
            n_values,
            |_| Err("no Binary variables".to_string()),
        )
    }
}

/// `fmi3GetFMUState`.
///
/// # Safety
/// See the module documentation; `state` must be NULL or point to a writable pointer.
pub unsafe fn get_fmu_state<M: CoSimModel>(
    c: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: caller's contract.
    status(unsafe { cabi::get_fmu_state::<M, Fmi3>(c, "fmi3GetFMUState", state) })
}

/// `fmi3SetFMUState`: allowed in every state but Fatal, also after an error.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_fmu_state<M: CoSimModel>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: caller's contract.
    status(unsafe { cabi::set_fmu_state::<M, Fmi3>(c, "fmi3SetFMUState", state) })
}

/// `fmi3FreeFMUState`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn free_fmu_state<M: CoSimModel>(
    c: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: caller's contract.
    status(unsafe { cabi::free_fmu_state::<M, Fmi3>(c, "fmi3FreeFMUState", state) })
}

/// `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn serialized_fmu_state_size<M: CoSimModel>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: caller's contract.
    status(unsafe {
        cabi::serialized_fmu_state_size::<M, Fmi3>(c, "fmi3SerializedFMUStateSize", state, size)
    })
}

/// `fmi3SerializeFMUState`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn serialize_fmu_state<M: CoSimModel>(
    c: fmi3Instance,
    state: fmi3FMUState,
    data: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: caller's contract.
    status(unsafe {
        cabi::serialize_fmu_state::<M, Fmi3>(c, "fmi3SerializeFMUState", state, data, size)
    })
}

/// `fmi3DeserializeFMUState`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn deserialize_fmu_state<M: CoSimModel>(
    c: fmi3Instance,
    data: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: caller's contract.
    status(unsafe {
        cabi::deserialize_fmu_state::<M, Fmi3>(c, "fmi3DeserializeFMUState", data, size, state)
    })
}

/// `fmi3DoStep`. The out arguments are always written when non-NULL: no event handling, no
/// early return, `terminateSimulation` when the model asked to end, `lastSuccessfulTime`.
///
/// # Safety
/// See the module documentation.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: CoSimModel>(
    c: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: u8,
    event_handling_needed: *mut u8,
    terminate_simulation: *mut u8,
    early_return: *mut u8,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3DoStep";
    let body = |inst: &mut Inst<M>| {
        if event_handling_needed.is_null()
            || terminate_simulation.is_null()
            || early_return.is_null()
            || last_successful_time.is_null()
        {
            return inst.reject(&format!(
                "{F}: eventHandlingNeeded, terminateSimulation, earlyReturn and \
                 lastSuccessfulTime must not be NULL"
            ));
        }
        let s = inst.do_step(F, current_communication_point, communication_step_size);
        // SAFETY: all four are non-NULL writable pointers (checked above, caller's contract).
        unsafe {
            *event_handling_needed = 0;
            *early_return = 0;
            *terminate_simulation = inst.terminate_requested as u8;
            *last_successful_time = inst.last_successful_time;
        }
        s
    };
    // SAFETY: caller's contract.
    unsafe { run::<M>(c, F, body) }
}
