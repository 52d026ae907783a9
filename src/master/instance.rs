//! A safe wrapper around one FMI 2.0 Co-Simulation instance.
//!
//! Every FMI status other than `fmi2OK` and `fmi2Warning` becomes an [`Error::Fmi`] naming the
//! instance, the function, the simulation time and the messages the FMU logged during the
//! call. Warnings are forwarded to the log sink only.

use super::archive::file_uri;
use super::description::{ScalarVariable, Value, VarType};
use super::error::{Error, Result};
use super::library::{c_string, status, Functions, Status};
use super::Fmu;
use rijke_fmi2::types::*;
use std::ffi::{c_char, c_int, c_void, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// One message logged by an FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRecord {
    /// Instance name as passed by the FMU.
    pub instance: String,
    /// Status of the message (`None`: the FMU passed an invalid status value).
    pub status: Option<fmi2Status>,
    pub category: String,
    pub message: String,
}

/// Receiver of the messages an FMU logs (called from within FMI calls, on the calling thread).
/// A panic in the sink is caught and the message dropped.
pub type LogSink = Arc<dyn Fn(&LogRecord) + Send + Sync>;

/// Options of [`Fmu::instantiate`].
#[derive(Clone, Default)]
pub struct InstanceOptions {
    /// `loggingOn` of fmi2Instantiate (errors are logged by most FMUs in any case).
    pub logging_on: bool,
    /// Where the FMU's messages go (besides the error messages, which are always kept).
    pub sink: Option<LogSink>,
}

/// The environment handed to the logger: the sink plus the messages of the current call.
struct LogEnv {
    sink: Option<LogSink>,
    recent: Mutex<Vec<(Option<fmi2Status>, String)>>,
    /// Whether `recent` may hold messages (set under its lock), so that the calls of a
    /// silent FMU skip the lock.
    pending: AtomicBool,
}

/// Messages kept per call at most (a chatty FMU must not grow memory without bound).
const MAX_RECENT: usize = 64;

extern "C" {
    /// The variadic logger, defined in `src/master/logger.c`; it formats the message and calls
    /// [`rijke_master_log_message`].
    fn rijke_master_logger(
        env: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
    fn calloc(nobj: usize, size: usize) -> *mut c_void;
    fn free(obj: *mut c_void);
}

/// Called by the C logger shim with the formatted message. Never unwinds.
///
/// # Safety
/// `env` is NULL or the `LogEnv` of a live [`Instance`]; the strings are NULL or
/// NUL-terminated and valid for the duration of the call.
#[no_mangle]
pub unsafe extern "C" fn rijke_master_log_message(
    env: *mut c_void,
    instance_name: *const c_char,
    status_value: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if env.is_null() {
            return;
        }
        // SAFETY: `env` is the `componentEnvironment` this master passed to fmi2Instantiate:
        // a `Box<LogEnv>` owned by the `Instance`, alive until after fmi2FreeInstance.
        let env = unsafe { &*(env as *const LogEnv) };
        // SAFETY: the FMU passes NUL-terminated strings (or NULL, read as empty); the
        // message comes from the shim's buffer, valid during this call.
        let (instance, category, message) = unsafe {
            (
                c_string(instance_name),
                c_string(category),
                c_string(message),
            )
        };
        let record = LogRecord {
            instance,
            status: status(status_value),
            category,
            message,
        };
        {
            let mut recent = env.recent.lock().unwrap_or_else(|e| e.into_inner());
            if recent.len() < MAX_RECENT {
                recent.push((record.status, record.message.clone()));
            }
            env.pending.store(true, Ordering::Release);
        }
        if let Some(sink) = &env.sink {
            sink(&record);
        }
    }));
}

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// A saved FMU state (`fmi2FMUstate`), valid only with the instance that produced it.
/// Freed by [`Instance::free_state`] or when the instance is dropped.
#[derive(Debug)]
pub struct FmuState {
    ptr: fmi2FMUstate,
    owner: u64,
    /// Master time of the snapshot (`None` for a deserialized state).
    time: Option<f64>,
}

impl FmuState {
    /// Simulation time of the snapshot, when known.
    pub fn time(&self) -> Option<f64> {
        self.time
    }
}

/// One instance of an FMU (freed with fmi2FreeInstance on drop).
pub struct Instance {
    c: fmi2Component,
    fns: Functions,
    name: String,
    time: f64,
    id: u64,
    live_states: Vec<fmi2FMUstate>,
    log_env: Box<LogEnv>,
    _callbacks: Box<fmi2CallbackFunctions>,
    // Last: keeps the library and the unpacked resources alive while the instance exists.
    fmu: Arc<Fmu>,
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.name)
            .field("time", &self.time)
            .finish()
    }
}

/// Types that travel through fmi2Get*/fmi2Set* unchanged.
trait Scalar: Copy + Default {}
impl Scalar for f64 {}
impl Scalar for c_int {}

impl Instance {
    pub(crate) fn new(fmu: Arc<Fmu>, name: &str, options: InstanceOptions) -> Result<Instance> {
        let c_name = CString::new(name)
            .map_err(|_| Error::Config(format!("instance name {name:?} contains a NUL byte")))?;
        let desc = fmu.description();
        let guid = CString::new(desc.guid.as_str())
            .map_err(|_| Error::Config("the GUID contains a NUL byte".to_string()))?;
        let uri = CString::new(file_uri(&fmu.archive().resources_dir()))
            .map_err(|_| Error::Config("the resource path contains a NUL byte".to_string()))?;
        let log_env = Box::new(LogEnv {
            sink: options.sink,
            recent: Mutex::new(Vec::new()),
            pending: AtomicBool::new(false),
        });
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(rijke_master_logger),
            allocateMemory: Some(calloc),
            freeMemory: Some(free),
            stepFinished: None,
            componentEnvironment: &*log_env as *const LogEnv as *mut c_void,
        });
        let fns = fmu.library().fns;
        // SAFETY: all strings are NUL-terminated and outlive the call; `callbacks` and the
        // `LogEnv` it points to are boxed (stable addresses) and owned by the returned
        // `Instance`, which frees the FMU instance before dropping them.
        let c = unsafe {
            (fns.instantiate)(
                c_name.as_ptr(),
                fmi2Type::fmi2CoSimulation as c_int,
                guid.as_ptr(),
                uri.as_ptr(),
                &*callbacks,
                fmi2False,
                if options.logging_on {
                    fmi2True
                } else {
                    fmi2False
                },
            )
        };
        let mut inst = Instance {
            c,
            fns,
            name: name.to_string(),
            time: 0.0,
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            live_states: Vec::new(),
            log_env,
            _callbacks: callbacks,
            fmu,
        };
        if c.is_null() {
            let messages = inst.take_messages();
            // Nothing to free: prevent Drop from calling fmi2FreeInstance(NULL).
            inst.c = std::ptr::null_mut();
            return Err(Error::Fmi {
                instance: name.to_string(),
                function: "fmi2Instantiate",
                time: 0.0,
                status: None,
                messages,
            });
        }
        Ok(inst)
    }

    /// Instance name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The FMU this is an instance of.
    pub fn fmu(&self) -> &Arc<Fmu> {
        &self.fmu
    }

    /// Current simulation time as the master sees it (start time, then the end of the last
    /// successful step).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The model variable `name`, or an error "`<instance>` has no variable `name`".
    pub fn variable(&self, name: &str) -> Result<&ScalarVariable> {
        self.fmu
            .description()
            .variable(name)
            .ok_or_else(|| Error::Config(format!("{} has no variable {name}", self.name)))
    }

    fn clear_messages(&self) {
        if !self.log_env.pending.load(Ordering::Acquire) {
            return;
        }
        let mut recent = self
            .log_env
            .recent
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        recent.clear();
        self.log_env.pending.store(false, Ordering::Release);
    }

    /// The messages logged since the last call: those with status >= Warning if any, else all.
    fn take_messages(&self) -> Vec<String> {
        let all = std::mem::take(
            &mut *self
                .log_env
                .recent
                .lock()
                .unwrap_or_else(|e| e.into_inner()),
        );
        let severe: Vec<String> = all
            .iter()
            .filter(|(s, _)| s.is_none_or(|s| s >= fmi2Status::fmi2Warning))
            .map(|(_, m)| m.clone())
            .collect();
        if severe.is_empty() {
            all.into_iter().map(|(_, m)| m).collect()
        } else {
            severe
        }
    }

    fn check(&self, function: &'static str, s: Status) -> Result<()> {
        match status(s) {
            Some(fmi2Status::fmi2OK | fmi2Status::fmi2Warning) => {
                self.clear_messages();
                Ok(())
            }
            st => Err(Error::Fmi {
                instance: self.name.clone(),
                function,
                time: self.time,
                status: st,
                messages: self.take_messages(),
            }),
        }
    }

    /// `fmi2SetDebugLogging(loggingOn, categories)` (no categories: all).
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Result<()> {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c))
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| Error::Config("a log category contains a NUL byte".to_string()))?;
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        self.clear_messages();
        // SAFETY: `c` is a live instance; `ptrs` holds `ptrs.len()` valid C strings.
        let s = unsafe {
            (self.fns.set_debug_logging)(
                self.c,
                if logging_on { fmi2True } else { fmi2False },
                ptrs.len(),
                ptrs.as_ptr(),
            )
        };
        self.check("fmi2SetDebugLogging", s)
    }

    /// `fmi2SetupExperiment`; the master time becomes `start`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        self.time = start;
        self.clear_messages();
        let b = |o: bool| if o { fmi2True } else { fmi2False };
        // SAFETY: `c` is a live instance; plain value arguments.
        let s = unsafe {
            (self.fns.setup_experiment)(
                self.c,
                b(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                b(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s)
    }

    fn call0(&mut self, function: &'static str, f: super::library::FnComponent) -> Result<()> {
        self.clear_messages();
        // SAFETY: `f` is one of the FMI functions taking only the component; `c` is live.
        let s = unsafe { f(self.c) };
        self.check(function, s)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        self.call0(
            "fmi2EnterInitializationMode",
            self.fns.enter_initialization_mode,
        )
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        self.call0(
            "fmi2ExitInitializationMode",
            self.fns.exit_initialization_mode,
        )
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<()> {
        self.call0("fmi2Terminate", self.fns.terminate)
    }

    /// `fmi2Reset` (back to the just-instantiated state; master time 0).
    pub fn reset(&mut self) -> Result<()> {
        self.call0("fmi2Reset", self.fns.reset)?;
        self.time = 0.0;
        Ok(())
    }

    fn get_raw<T: Scalar>(
        &mut self,
        function: &'static str,
        f: super::library::FnGet<T>,
        vrs: &[u32],
        out: &mut [T],
    ) -> Result<()> {
        if vrs.len() != out.len() {
            return Err(Error::Config(format!(
                "{}: {function}: {} value references but room for {} values",
                self.name,
                vrs.len(),
                out.len()
            )));
        }
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `out` hold `vrs.len()` elements of the C types.
        let s = unsafe { f(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        self.check(function, s)
    }

    fn set_raw<T: Scalar>(
        &mut self,
        function: &'static str,
        f: super::library::FnSet<T>,
        vrs: &[u32],
        values: &[T],
    ) -> Result<()> {
        if vrs.len() != values.len() {
            return Err(Error::Config(format!(
                "{}: {function}: {} value references but {} values",
                self.name,
                vrs.len(),
                values.len()
            )));
        }
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `values` hold `vrs.len()` elements of the C types.
        let s = unsafe { f(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check(function, s)
    }

    /// `fmi2GetReal` into `out` (same length as `vrs`).
    pub fn get_real_into(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        self.get_raw("fmi2GetReal", self.fns.get_real, vrs, out)
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; vrs.len()];
        self.get_real_into(vrs, &mut out)?;
        Ok(out)
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        self.set_raw("fmi2SetReal", self.fns.set_real, vrs, values)
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32]) -> Result<Vec<i32>> {
        let mut out = vec![0; vrs.len()];
        self.get_raw("fmi2GetInteger", self.fns.get_integer, vrs, &mut out)?;
        Ok(out)
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        self.set_raw("fmi2SetInteger", self.fns.set_integer, vrs, values)
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32]) -> Result<Vec<bool>> {
        let mut out = vec![fmi2False; vrs.len()];
        self.get_raw("fmi2GetBoolean", self.fns.get_boolean, vrs, &mut out)?;
        Ok(out.into_iter().map(|b| b != fmi2False).collect())
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        let raw: Vec<fmi2Boolean> = values
            .iter()
            .map(|&b| if b { fmi2True } else { fmi2False })
            .collect();
        self.set_raw("fmi2SetBoolean", self.fns.set_boolean, vrs, &raw)
    }

    /// `fmi2GetString` (copied out immediately: the FMU's buffers are only valid until the
    /// next call).
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>> {
        let mut out: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `out` hold `vrs.len()` elements.
        let s = unsafe { (self.fns.get_string)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        self.check("fmi2GetString", s)?;
        // SAFETY: after fmi2OK each pointer is NULL or a NUL-terminated string owned by the
        // FMU, valid until the next call into it; copied here.
        Ok(out.into_iter().map(|p| unsafe { c_string(p) }).collect())
    }

    /// `fmi2SetString`.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<()> {
        if vrs.len() != values.len() {
            return Err(Error::Config(format!(
                "{}: fmi2SetString: {} value references but {} values",
                self.name,
                vrs.len(),
                values.len()
            )));
        }
        let owned: Vec<CString> = values
            .iter()
            .map(|v| CString::new(*v))
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| {
                Error::Config(format!("{}: a string value contains a NUL byte", self.name))
            })?;
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `ptrs` hold `vrs.len()` elements, the strings outlive
        // the call (the FMU copies them).
        let s = unsafe { (self.fns.set_string)(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) };
        self.check("fmi2SetString", s)
    }

    /// Read the variable `name` (any type).
    pub fn get(&mut self, name: &str) -> Result<Value> {
        let v = self.variable(name)?;
        let (vr, ty) = (v.value_reference, v.var_type);
        Ok(match ty {
            VarType::Real => Value::Real(self.get_real(&[vr])?[0]),
            VarType::Integer | VarType::Enumeration => Value::Integer(self.get_integer(&[vr])?[0]),
            VarType::Boolean => Value::Boolean(self.get_boolean(&[vr])?[0]),
            VarType::String => Value::String(self.get_string(&[vr])?.remove(0)),
        })
    }

    /// Write the variable `name`; the value's type must match the variable's (an Integer is
    /// accepted for a Real).
    pub fn set(&mut self, name: &str, value: &Value) -> Result<()> {
        let v = self.variable(name)?;
        let (vr, ty) = (v.value_reference, v.var_type);
        match (ty, value) {
            (VarType::Real, Value::Real(x)) => self.set_real(&[vr], &[*x]),
            (VarType::Real, Value::Integer(i)) => self.set_real(&[vr], &[*i as f64]),
            (VarType::Integer | VarType::Enumeration, Value::Integer(i)) => {
                self.set_integer(&[vr], &[*i])
            }
            (VarType::Boolean, Value::Boolean(b)) => self.set_boolean(&[vr], &[*b]),
            (VarType::String, Value::String(s)) => self.set_string(&[vr], &[s.as_str()]),
            _ => Err(Error::Config(format!(
                "{}.{name} is a {ty:?} variable, cannot set it to {value:?}",
                self.name
            ))),
        }
    }

    /// `fmi2DoStep(t, h)`: on success the master time becomes `t + h`. `fmi2Discard` is an
    /// error like `fmi2Error`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        self.time = t;
        // Promise not to roll back only when no saved state could be used for it.
        let no_prior = if self.live_states.is_empty() {
            fmi2True
        } else {
            fmi2False
        };
        self.clear_messages();
        // SAFETY: `c` is live; plain value arguments.
        let s = unsafe { (self.fns.do_step)(self.c, t, h, no_prior) };
        self.check("fmi2DoStep", s)?;
        self.time = t + h;
        Ok(())
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&mut self) -> Result<f64> {
        let mut t = 0.0;
        self.clear_messages();
        // SAFETY: `c` is live; `t` is a valid out pointer.
        let s = unsafe {
            (self.fns.get_real_status)(
                self.c,
                fmi2StatusKind::fmi2LastSuccessfulTime as c_int,
                &mut t,
            )
        };
        self.check("fmi2GetRealStatus", s)?;
        Ok(t)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: the FMU asked to end the simulation.
    pub fn terminated_status(&mut self) -> Result<bool> {
        let mut b = fmi2False;
        self.clear_messages();
        // SAFETY: `c` is live; `b` is a valid out pointer.
        let s = unsafe {
            (self.fns.get_boolean_status)(self.c, fmi2StatusKind::fmi2Terminated as c_int, &mut b)
        };
        self.check("fmi2GetBooleanStatus", s)?;
        Ok(b != fmi2False)
    }

    fn own(&self, state: &FmuState, function: &str) -> Result<()> {
        if state.owner == self.id {
            Ok(())
        } else {
            Err(Error::Config(format!(
                "{}: {function}: the FMU state belongs to another instance",
                self.name
            )))
        }
    }

    /// `fmi2GetFMUstate`: a new snapshot.
    pub fn get_state(&mut self) -> Result<FmuState> {
        let mut p: fmi2FMUstate = std::ptr::null_mut();
        self.clear_messages();
        // SAFETY: `c` is live; `p` is NULL, so the FMU allocates a new state.
        let s = unsafe { (self.fns.get_fmu_state)(self.c, &mut p) };
        self.check("fmi2GetFMUstate", s)?;
        if p.is_null() {
            return Err(self.null_state("fmi2GetFMUstate"));
        }
        self.live_states.push(p);
        Ok(FmuState {
            ptr: p,
            owner: self.id,
            time: Some(self.time),
        })
    }

    fn null_state(&self, function: &'static str) -> Error {
        Error::Fmi {
            instance: self.name.clone(),
            function,
            time: self.time,
            status: Some(fmi2Status::fmi2OK),
            messages: vec!["returned fmi2OK but no FMU state".to_string()],
        }
    }

    /// `fmi2SetFMUstate`: restore a snapshot of this instance (and its master time).
    pub fn set_state(&mut self, state: &FmuState) -> Result<()> {
        self.own(state, "fmi2SetFMUstate")?;
        self.clear_messages();
        // SAFETY: `c` is live; `state.ptr` was produced by this instance and not freed
        // (checked by ownership; freeing consumes the `FmuState`).
        let s = unsafe { (self.fns.set_fmu_state)(self.c, state.ptr) };
        self.check("fmi2SetFMUstate", s)?;
        match state.time {
            Some(t) => self.time = t,
            None => {
                if let Ok(t) = self.last_successful_time() {
                    self.time = t;
                }
            }
        }
        Ok(())
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_state(&mut self, state: FmuState) -> Result<()> {
        self.own(&state, "fmi2FreeFMUstate")?;
        self.live_states.retain(|&p| p != state.ptr);
        let mut p = state.ptr;
        self.clear_messages();
        // SAFETY: `c` is live; `p` is a state of this instance, freed once (it left
        // `live_states` and the `FmuState` is consumed).
        let s = unsafe { (self.fns.free_fmu_state)(self.c, &mut p) };
        self.check("fmi2FreeFMUstate", s)
    }

    /// `fmi2SerializedFMUstateSize` + `fmi2SerializeFMUstate`.
    pub fn serialize_state(&mut self, state: &FmuState) -> Result<Vec<u8>> {
        self.own(state, "fmi2SerializeFMUstate")?;
        let mut size = 0usize;
        self.clear_messages();
        // SAFETY: `c` is live; `state.ptr` is a live state of this instance.
        let s = unsafe { (self.fns.serialized_fmu_state_size)(self.c, state.ptr, &mut size) };
        self.check("fmi2SerializedFMUstateSize", s)?;
        let mut buf = vec![0u8; size];
        self.clear_messages();
        // SAFETY: `buf` has room for `size` bytes as the FMU requested.
        let s = unsafe {
            (self.fns.serialize_fmu_state)(
                self.c,
                state.ptr,
                buf.as_mut_ptr() as *mut fmi2Byte,
                size,
            )
        };
        self.check("fmi2SerializeFMUstate", s)?;
        Ok(buf)
    }

    /// `fmi2DeSerializeFMUstate`: a new state of this instance from serialized bytes.
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<FmuState> {
        let mut p: fmi2FMUstate = std::ptr::null_mut();
        self.clear_messages();
        // SAFETY: `c` is live; `bytes` holds `bytes.len()` bytes; `p` is NULL, so the FMU
        // allocates a new state.
        let s = unsafe {
            (self.fns.deserialize_fmu_state)(
                self.c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                &mut p,
            )
        };
        self.check("fmi2DeSerializeFMUstate", s)?;
        if p.is_null() {
            return Err(self.null_state("fmi2DeSerializeFMUstate"));
        }
        self.live_states.push(p);
        Ok(FmuState {
            ptr: p,
            owner: self.id,
            time: None,
        })
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if self.c.is_null() {
            return;
        }
        for mut p in std::mem::take(&mut self.live_states) {
            // SAFETY: `c` is live and `p` is one of its states not freed yet; the status is
            // ignored (nothing can be done about it in drop).
            unsafe { (self.fns.free_fmu_state)(self.c, &mut p) };
        }
        // SAFETY: `c` is live and freed exactly once; the callbacks and log environment are
        // dropped only after this (fields drop after `drop`).
        unsafe { (self.fns.free_instance)(self.c) };
        self.c = std::ptr::null_mut();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env_with_sink() -> (Box<LogEnv>, Arc<Mutex<Vec<LogRecord>>>) {
        let got: Arc<Mutex<Vec<LogRecord>>> = Arc::default();
        let g = Arc::clone(&got);
        let env = Box::new(LogEnv {
            sink: Some(Arc::new(move |r: &LogRecord| {
                g.lock().unwrap().push(r.clone())
            })),
            recent: Mutex::new(Vec::new()),
            pending: AtomicBool::new(false),
        });
        (env, got)
    }

    #[test]
    fn c_shim_formats_long_messages_and_forwards_them() {
        let (env, got) = env_with_sink();
        let long = CString::new("y".repeat(5000)).unwrap();
        let fmt = CString::new("%s|%d|%.2f|100%%").unwrap();
        let (name, cat) = (
            CString::new("inst").unwrap(),
            CString::new("logAll").unwrap(),
        );
        // SAFETY: a printf format matching its arguments; `env` is a live LogEnv.
        unsafe {
            rijke_master_logger(
                &*env as *const LogEnv as *mut c_void,
                name.as_ptr(),
                fmi2Status::fmi2Warning,
                cat.as_ptr(),
                fmt.as_ptr(),
                long.as_ptr(),
                42 as c_int,
                2.5f64,
            );
        }
        let got = got.lock().unwrap();
        assert_eq!(got.len(), 1);
        let r = &got[0];
        assert_eq!(r.instance, "inst");
        assert_eq!(r.category, "logAll");
        assert_eq!(r.status, Some(fmi2Status::fmi2Warning));
        assert_eq!(r.message, format!("{}|42|2.50|100%", "y".repeat(5000)));
        assert_eq!(env.recent.lock().unwrap().len(), 1);
    }

    #[test]
    fn panicking_sink_and_bad_status_do_not_unwind() {
        let env = Box::new(LogEnv {
            sink: Some(Arc::new(|_: &LogRecord| panic!("sink panics"))),
            recent: Mutex::new(Vec::new()),
            pending: AtomicBool::new(false),
        });
        let msg = CString::new("hello").unwrap();
        // SAFETY: a live LogEnv, NULL or valid strings.
        unsafe {
            rijke_master_log_message(
                &*env as *const LogEnv as *mut c_void,
                std::ptr::null(),
                99,
                std::ptr::null(),
                msg.as_ptr(),
            )
        };
        let recent = env.recent.lock().unwrap();
        assert_eq!(recent.as_slice(), [(None, "hello".to_string())]);
        // SAFETY: a NULL environment is ignored.
        unsafe {
            rijke_master_log_message(
                std::ptr::null_mut(),
                msg.as_ptr(),
                0,
                msg.as_ptr(),
                msg.as_ptr(),
            )
        };
    }
}
