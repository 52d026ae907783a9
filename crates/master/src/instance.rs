//! A safe wrapper around one FMI 2.0 or 3.0 Co-Simulation instance.
//!
//! Every status other than OK and Warning becomes an [`Error::Fmi`] naming the instance,
//! the function, the simulation time and the messages the FMU logged during the call.
//! Warnings are forwarded to the log sink only.
//!
//! Values travel per value reference: an FMI 3.0 array variable transfers all its elements
//! with its one value reference (`out.len()` is then the total of the elements); FMI 2.0
//! transfers one value per value reference. [`Instance::get`] and [`Instance::set`] work on
//! single scalars by name in both versions.

use super::archive::file_uri;
use super::description::{FmiVersion, ScalarVariable, Value, VarType};
use super::error::{Error, Result, Status};
use super::library::{c_string, Api};
use super::Fmu;
use rijke_fmi_sys::fmi2::{
    fmi2CallbackFunctions, fmi2ComponentEnvironment, fmi2FMUstate, fmi2False, fmi2Status,
    fmi2StatusKind, fmi2String, fmi2True, fmi2Type,
};
use rijke_fmi_sys::RawStatus;
use std::ffi::{c_char, c_int, c_void, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// One message logged by an FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRecord {
    /// Instance name (as passed by an FMI 2.0 FMU; the master's name for FMI 3.0).
    pub instance: String,
    /// Status of the message (`None`: the FMU passed an invalid status value).
    pub status: Option<Status>,
    pub category: String,
    pub message: String,
}

/// Receiver of the messages an FMU logs (called from within FMI calls, on the calling thread).
/// A panic in the sink is caught and the message dropped.
pub type LogSink = Arc<dyn Fn(&LogRecord) + Send + Sync>;

/// Options of [`Fmu::instantiate`].
#[derive(Clone, Default)]
pub struct InstanceOptions {
    /// `loggingOn` of Instantiate (errors are logged by most FMUs in any case).
    pub logging_on: bool,
    /// Where the FMU's messages go (besides the error messages, which are always kept).
    pub sink: Option<LogSink>,
}

/// The environment handed to the logger: the sink plus the messages of the current call.
struct LogEnv {
    /// The instance name (FMI 3.0's logMessage does not pass one).
    name: String,
    sink: Option<LogSink>,
    recent: Mutex<Vec<(Option<Status>, String)>>,
    /// Whether `recent` may hold messages (set under its lock), so that the calls of a
    /// silent FMU skip the lock.
    pending: AtomicBool,
}

/// Messages kept per call at most (a chatty FMU must not grow memory without bound).
const MAX_RECENT: usize = 64;

extern "C" {
    /// The variadic FMI 2.0 logger, defined in `src/logger.c`; it formats the message and
    /// calls [`rijke_master_log_message`].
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
        // SAFETY: `env` is the `componentEnvironment` this master passed to Instantiate:
        // a `Box<LogEnv>` owned by the `Instance`, alive until after FreeInstance.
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
            status: Status::from_raw(status_value),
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

/// FMI 3.0 `logMessage` (not variadic): the master's name for the instance, then as above.
///
/// # Safety
/// As [`rijke_master_log_message`].
unsafe extern "C" fn log_message3(
    env: *mut c_void,
    status_value: RawStatus,
    category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: `env` is a live `LogEnv` (see above); its name is a valid Rust string.
    let name = unsafe { &(*(env as *const LogEnv)).name };
    let Ok(c_name) = CString::new(name.as_str()) else {
        return;
    };
    // SAFETY: forwarded unchanged with a valid instance name.
    unsafe { rijke_master_log_message(env, c_name.as_ptr(), status_value, category, message) }
}

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// A saved FMU state, valid only with the instance that produced it.
/// Freed by [`Instance::free_state`] or when the instance is dropped.
#[derive(Debug)]
pub struct FmuState {
    ptr: *mut c_void,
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

/// The experiment an FMI 3.0 instance receives with EnterInitializationMode.
#[derive(Debug, Clone, Copy, Default)]
struct Experiment {
    tolerance: Option<f64>,
    start: f64,
    stop: Option<f64>,
}

/// One instance of an FMU (freed with FreeInstance on drop).
pub struct Instance {
    c: *mut c_void,
    api: Api,
    name: String,
    time: f64,
    id: u64,
    live_states: Vec<*mut c_void>,
    experiment: Experiment,
    /// FMI 3.0: what the last DoStep reported.
    last_successful_time: f64,
    terminate_requested: bool,
    log_env: Box<LogEnv>,
    _callbacks: Option<Box<fmi2CallbackFunctions>>,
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

fn b2(b: bool) -> c_int {
    if b {
        fmi2True
    } else {
        fmi2False
    }
}

/// Function names of the two versions, for errors.
macro_rules! fname {
    ($api:expr, $v2:literal, $v3:literal) => {
        match $api {
            Api::V2(_) => $v2,
            Api::V3(_) => $v3,
        }
    };
}

impl Instance {
    pub(crate) fn new(fmu: Arc<Fmu>, name: &str, options: InstanceOptions) -> Result<Instance> {
        let c_name = CString::new(name)
            .map_err(|_| Error::Config(format!("instance name {name:?} contains a NUL byte")))?;
        let desc = fmu.description();
        let token = CString::new(desc.guid.as_str())
            .map_err(|_| Error::Config("the GUID contains a NUL byte".to_string()))?;
        let log_env = Box::new(LogEnv {
            name: name.to_string(),
            sink: options.sink,
            recent: Mutex::new(Vec::new()),
            pending: AtomicBool::new(false),
        });
        let env = &*log_env as *const LogEnv as *mut c_void;
        let api = fmu.library().api;
        let mut callbacks = None;
        let (c, function) = match api {
            Api::V2(f) => {
                let uri = CString::new(file_uri(&fmu.archive().resources_dir())).map_err(|_| {
                    Error::Config("the resource path contains a NUL byte".to_string())
                })?;
                let cb = Box::new(fmi2CallbackFunctions {
                    logger: Some(rijke_master_logger),
                    allocateMemory: Some(calloc),
                    freeMemory: Some(free),
                    stepFinished: None,
                    componentEnvironment: env,
                });
                // SAFETY: all strings are NUL-terminated and outlive the call; `cb` and the
                // `LogEnv` it points to are boxed (stable addresses) and owned by the
                // returned `Instance`, which frees the FMU instance before dropping them.
                let c = unsafe {
                    (f.instantiate)(
                        c_name.as_ptr(),
                        fmi2Type::fmi2CoSimulation as c_int,
                        token.as_ptr(),
                        uri.as_ptr(),
                        &*cb,
                        fmi2False,
                        b2(options.logging_on),
                    )
                };
                callbacks = Some(cb);
                (c, "fmi2Instantiate")
            }
            Api::V3(f) => {
                let mut dir = fmu.archive().resources_dir().to_string_lossy().into_owned();
                dir.push(std::path::MAIN_SEPARATOR);
                let path = CString::new(dir).map_err(|_| {
                    Error::Config("the resource path contains a NUL byte".to_string())
                })?;
                // SAFETY: as above; the logger is a plain `extern "C"` function and `env`
                // the boxed `LogEnv`; no event mode, no early return, no intermediate update.
                let c = unsafe {
                    (f.instantiate_co_simulation)(
                        c_name.as_ptr(),
                        token.as_ptr(),
                        path.as_ptr(),
                        false,
                        options.logging_on,
                        false,
                        false,
                        std::ptr::null(),
                        0,
                        env,
                        Some(log_message3),
                        None,
                    )
                };
                (c, "fmi3InstantiateCoSimulation")
            }
        };
        let mut inst = Instance {
            c,
            api,
            name: name.to_string(),
            time: 0.0,
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            live_states: Vec::new(),
            experiment: Experiment::default(),
            last_successful_time: 0.0,
            terminate_requested: false,
            log_env,
            _callbacks: callbacks,
            fmu,
        };
        if c.is_null() {
            let messages = inst.take_messages();
            // Nothing to free: prevent Drop from calling FreeInstance(NULL).
            inst.c = std::ptr::null_mut();
            return Err(Error::Fmi {
                instance: name.to_string(),
                function,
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

    /// The FMI version of the instance.
    pub fn fmi_version(&self) -> FmiVersion {
        match self.api {
            Api::V2(_) => FmiVersion::V2,
            Api::V3(_) => FmiVersion::V3,
        }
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
            .filter(|(s, _)| s.is_none_or(|s| s >= Status::Warning))
            .map(|(_, m)| m.clone())
            .collect();
        if severe.is_empty() {
            all.into_iter().map(|(_, m)| m).collect()
        } else {
            severe
        }
    }

    fn check(&self, function: &'static str, s: RawStatus) -> Result<()> {
        match Status::from_raw(s) {
            Some(Status::Ok | Status::Warning) => {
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

    /// SetDebugLogging(loggingOn, categories) (no categories: all).
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Result<()> {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c))
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| Error::Config("a log category contains a NUL byte".to_string()))?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        self.clear_messages();
        // SAFETY: `c` is a live instance; `ptrs` holds `ptrs.len()` valid C strings.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => {
                    (f.set_debug_logging)(self.c, b2(logging_on), ptrs.len(), ptrs.as_ptr())
                }
                Api::V3(f) => (f.set_debug_logging)(self.c, logging_on, ptrs.len(), ptrs.as_ptr()),
            }
        };
        self.check(
            fname!(self.api, "fmi2SetDebugLogging", "fmi3SetDebugLogging"),
            s,
        )
    }

    /// FMI 2.0 SetupExperiment; for FMI 3.0 the experiment is kept for
    /// EnterInitializationMode. The master time becomes `start`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        self.time = start;
        self.experiment = Experiment {
            tolerance,
            start,
            stop,
        };
        let Api::V2(f) = &self.api else {
            return Ok(());
        };
        self.clear_messages();
        // SAFETY: `c` is a live instance; plain value arguments.
        let s = unsafe {
            (f.setup_experiment)(
                self.c,
                b2(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                b2(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s)
    }

    /// EnterInitializationMode (FMI 3.0: with the experiment of `setup_experiment`).
    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        self.clear_messages();
        let x = self.experiment;
        // SAFETY: `c` is a live instance; plain value arguments.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.enter_initialization_mode)(self.c),
                Api::V3(f) => (f.enter_initialization_mode)(
                    self.c,
                    x.tolerance.is_some(),
                    x.tolerance.unwrap_or(0.0),
                    x.start,
                    x.stop.is_some(),
                    x.stop.unwrap_or(0.0),
                ),
            }
        };
        self.check(
            fname!(
                self.api,
                "fmi2EnterInitializationMode",
                "fmi3EnterInitializationMode"
            ),
            s,
        )
    }

    fn call0(
        &mut self,
        function: &'static str,
        f: unsafe extern "C" fn(*mut c_void) -> RawStatus,
    ) -> Result<()> {
        self.clear_messages();
        // SAFETY: `f` is one of the FMI functions taking only the instance; `c` is live.
        let s = unsafe { f(self.c) };
        self.check(function, s)
    }

    /// ExitInitializationMode (FMI 3.0: into Step Mode; event mode is not used).
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        let (name, f) = match &self.api {
            Api::V2(f) => ("fmi2ExitInitializationMode", f.exit_initialization_mode),
            Api::V3(f) => ("fmi3ExitInitializationMode", f.exit_initialization_mode),
        };
        self.last_successful_time = self.experiment.start;
        self.call0(name, f)
    }

    /// Terminate.
    pub fn terminate(&mut self) -> Result<()> {
        let (name, f) = match &self.api {
            Api::V2(f) => ("fmi2Terminate", f.terminate),
            Api::V3(f) => ("fmi3Terminate", f.terminate),
        };
        self.call0(name, f)
    }

    /// Reset (back to the just-instantiated state; master time 0).
    pub fn reset(&mut self) -> Result<()> {
        let (name, f) = match &self.api {
            Api::V2(f) => ("fmi2Reset", f.reset),
            Api::V3(f) => ("fmi3Reset", f.reset),
        };
        self.call0(name, f)?;
        self.time = 0.0;
        self.experiment = Experiment::default();
        self.terminate_requested = false;
        Ok(())
    }

    fn check_len(&self, function: &str, vrs: &[u32], n: usize) -> Result<()> {
        if matches!(self.api, Api::V2(_)) && vrs.len() != n {
            return Err(Error::Config(format!(
                "{}: {function}: {} value references but room for {n} values",
                self.name,
                vrs.len()
            )));
        }
        Ok(())
    }

    /// GetReal / GetFloat64 into `out` (FMI 2.0: one value per reference; FMI 3.0: all
    /// elements of each).
    pub fn get_real_into(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        let function = fname!(self.api, "fmi2GetReal", "fmi3GetFloat64");
        self.check_len(function, vrs, out.len())?;
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `out` hold the lengths passed.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()),
                Api::V3(f) => {
                    (f.get_float64)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
                }
            }
        };
        self.check(function, s)
    }

    /// The number of values `vrs` transfer.
    fn count(&self, vrs: &[u32]) -> usize {
        match self.api {
            Api::V2(_) => vrs.len(),
            Api::V3(_) => {
                let d = self.fmu.description();
                vrs.iter()
                    .map(|vr| {
                        d.variables
                            .iter()
                            .find(|v| v.value_reference == *vr)
                            .map_or(1, |v| v.count() as usize)
                    })
                    .sum()
            }
        }
    }

    /// GetReal / GetFloat64.
    pub fn get_real(&mut self, vrs: &[u32]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.count(vrs)];
        self.get_real_into(vrs, &mut out)?;
        Ok(out)
    }

    /// SetReal / SetFloat64.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        let function = fname!(self.api, "fmi2SetReal", "fmi3SetFloat64");
        self.check_len(function, vrs, values.len())?;
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `values` hold the lengths passed.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()),
                Api::V3(f) => (f.set_float64)(
                    self.c,
                    vrs.as_ptr(),
                    vrs.len(),
                    values.as_ptr(),
                    values.len(),
                ),
            }
        };
        self.check(function, s)
    }

    /// GetInteger / GetInt32.
    pub fn get_integer(&mut self, vrs: &[u32]) -> Result<Vec<i32>> {
        let function = fname!(self.api, "fmi2GetInteger", "fmi3GetInt32");
        let mut out = vec![0; self.count(vrs)];
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `out` hold the lengths passed.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.get_integer)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()),
                Api::V3(f) => {
                    (f.get_int32)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
                }
            }
        };
        self.check(function, s)?;
        Ok(out)
    }

    /// SetInteger / SetInt32.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        let function = fname!(self.api, "fmi2SetInteger", "fmi3SetInt32");
        self.check_len(function, vrs, values.len())?;
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `values` hold the lengths passed.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.set_integer)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()),
                Api::V3(f) => (f.set_int32)(
                    self.c,
                    vrs.as_ptr(),
                    vrs.len(),
                    values.as_ptr(),
                    values.len(),
                ),
            }
        };
        self.check(function, s)
    }

    /// GetBoolean.
    pub fn get_boolean(&mut self, vrs: &[u32]) -> Result<Vec<bool>> {
        let function = fname!(self.api, "fmi2GetBoolean", "fmi3GetBoolean");
        let n = self.count(vrs);
        self.clear_messages();
        let (s, out) = match &self.api {
            Api::V2(f) => {
                let mut out = vec![fmi2False; n];
                // SAFETY: `c` is live; `vrs` and `out` hold the lengths passed.
                let s =
                    unsafe { (f.get_boolean)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
                (s, out.into_iter().map(|b| b != fmi2False).collect())
            }
            Api::V3(f) => {
                // Read as bytes: a byte other than 0/1 from the FMU is then no UB.
                let mut out = vec![0u8; n];
                // SAFETY: as above.
                let s = unsafe {
                    (f.get_boolean)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n)
                };
                (s, out.into_iter().map(|b| b != 0).collect())
            }
        };
        self.check(function, s)?;
        Ok(out)
    }

    /// SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        let function = fname!(self.api, "fmi2SetBoolean", "fmi3SetBoolean");
        self.check_len(function, vrs, values.len())?;
        self.clear_messages();
        let s = match &self.api {
            Api::V2(f) => {
                let raw: Vec<c_int> = values.iter().map(|&b| b2(b)).collect();
                // SAFETY: `c` is live; `vrs` and `raw` hold the lengths passed.
                unsafe { (f.set_boolean)(self.c, vrs.as_ptr(), vrs.len(), raw.as_ptr()) }
            }
            // SAFETY: as above.
            Api::V3(f) => unsafe {
                (f.set_boolean)(
                    self.c,
                    vrs.as_ptr(),
                    vrs.len(),
                    values.as_ptr(),
                    values.len(),
                )
            },
        };
        self.check(function, s)
    }

    /// GetString (copied out immediately: the FMU's buffers are only valid until the next
    /// call).
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>> {
        let function = fname!(self.api, "fmi2GetString", "fmi3GetString");
        let mut out: Vec<*const c_char> = vec![std::ptr::null(); self.count(vrs)];
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `out` hold the lengths passed.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.get_string)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()),
                Api::V3(f) => {
                    (f.get_string)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
                }
            }
        };
        self.check(function, s)?;
        // SAFETY: after OK each pointer is NULL or a NUL-terminated string owned by the
        // FMU, valid until the next call into it; copied here.
        Ok(out.into_iter().map(|p| unsafe { c_string(p) }).collect())
    }

    /// SetString.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<()> {
        let function = fname!(self.api, "fmi2SetString", "fmi3SetString");
        self.check_len(function, vrs, values.len())?;
        let owned: Vec<CString> = values
            .iter()
            .map(|v| CString::new(*v))
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| {
                Error::Config(format!("{}: a string value contains a NUL byte", self.name))
            })?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        self.clear_messages();
        // SAFETY: `c` is live; `vrs` and `ptrs` hold the lengths passed, the strings outlive
        // the call (the FMU copies them).
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.set_string)(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()),
                Api::V3(f) => {
                    (f.set_string)(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr(), ptrs.len())
                }
            }
        };
        self.check(function, s)
    }

    /// Read the scalar `name` (any type; an element of an FMI 3.0 array is read with its
    /// array).
    pub fn get(&mut self, name: &str) -> Result<Value> {
        let v = self.variable(name)?.clone();
        let (vr, k) = (v.value_reference, v.index() as usize);
        Ok(match v.var_type {
            VarType::Real => Value::Real(self.get_real(&[vr])?[k]),
            VarType::Integer | VarType::Enumeration => Value::Integer(self.get_integer(&[vr])?[k]),
            VarType::Boolean => Value::Boolean(self.get_boolean(&[vr])?[k]),
            VarType::String => Value::String(self.get_string(&[vr])?.swap_remove(k)),
            VarType::Unsupported(t) => return Err(unsupported(&self.name, name, t)),
        })
    }

    /// Write the scalar `name`; the value's type must match the variable's (an Integer is
    /// accepted for a Real). An element of an FMI 3.0 array is written with its array (the
    /// other elements keep their current values).
    pub fn set(&mut self, name: &str, value: &Value) -> Result<()> {
        let v = self.variable(name)?.clone();
        let (vr, k) = (v.value_reference, v.index() as usize);
        let whole = v.element.is_some();
        let mismatch = || {
            Error::Config(format!(
                "{}.{name} is a {:?} variable, cannot set it to {value:?}",
                self.name, v.var_type
            ))
        };
        match (v.var_type, value) {
            (VarType::Real, Value::Real(_) | Value::Integer(_)) => {
                let x = value.as_f64().expect("numeric");
                let mut all = if whole {
                    self.get_real(&[vr])?
                } else {
                    vec![0.0]
                };
                all[k] = x;
                self.set_real(&[vr], &all)
            }
            (VarType::Integer | VarType::Enumeration, Value::Integer(i)) => {
                let mut all = if whole {
                    self.get_integer(&[vr])?
                } else {
                    vec![0]
                };
                all[k] = *i;
                self.set_integer(&[vr], &all)
            }
            (VarType::Boolean, Value::Boolean(b)) => {
                let mut all = if whole {
                    self.get_boolean(&[vr])?
                } else {
                    vec![false]
                };
                all[k] = *b;
                self.set_boolean(&[vr], &all)
            }
            (VarType::String, Value::String(s)) => {
                let mut all = if whole {
                    self.get_string(&[vr])?
                } else {
                    vec![String::new()]
                };
                all[k] = s.clone();
                let refs: Vec<&str> = all.iter().map(String::as_str).collect();
                self.set_string(&[vr], &refs)
            }
            (VarType::Unsupported(t), _) => Err(unsupported(&self.name, name, t)),
            _ => Err(mismatch()),
        }
    }

    /// DoStep(t, h): on success the master time becomes `t + h`. Discard is an error like
    /// Error.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        self.time = t;
        // Promise not to roll back only when no saved state could be used for it.
        let no_prior = self.live_states.is_empty();
        self.clear_messages();
        let (function, s) = match &self.api {
            // SAFETY: `c` is live; plain value arguments.
            Api::V2(f) => ("fmi2DoStep", unsafe {
                (f.do_step)(self.c, t, h, b2(no_prior))
            }),
            Api::V3(f) => {
                let (mut event, mut term, mut early) = (0u8, 0u8, 0u8);
                let mut last = t;
                // SAFETY: `c` is live; the out arguments are valid, writable locals.
                let s = unsafe {
                    (f.do_step)(
                        self.c, t, h, no_prior, &mut event, &mut term, &mut early, &mut last,
                    )
                };
                self.terminate_requested = term != 0;
                self.last_successful_time = last;
                ("fmi3DoStep", s)
            }
        };
        self.check(function, s)?;
        self.time = t + h;
        Ok(())
    }

    /// The time up to which the last step succeeded (FMI 2.0
    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`, FMI 3.0 DoStep's `lastSuccessfulTime`).
    pub fn last_successful_time(&mut self) -> Result<f64> {
        let Api::V2(f) = &self.api else {
            return Ok(self.last_successful_time);
        };
        let mut t = 0.0;
        self.clear_messages();
        // SAFETY: `c` is live; `t` is a valid out pointer.
        let s = unsafe {
            (f.get_real_status)(
                self.c,
                fmi2StatusKind::fmi2LastSuccessfulTime as c_int,
                &mut t,
            )
        };
        self.check("fmi2GetRealStatus", s)?;
        Ok(t)
    }

    /// Whether the FMU asked to end the simulation (FMI 2.0
    /// `fmi2GetBooleanStatus(fmi2Terminated)`, FMI 3.0 DoStep's `terminateSimulation`).
    pub fn terminated_status(&mut self) -> Result<bool> {
        let Api::V2(f) = &self.api else {
            return Ok(self.terminate_requested);
        };
        let mut b = fmi2False;
        self.clear_messages();
        // SAFETY: `c` is live; `b` is a valid out pointer.
        let s = unsafe {
            (f.get_boolean_status)(self.c, fmi2StatusKind::fmi2Terminated as c_int, &mut b)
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

    /// GetFMUstate: a new snapshot.
    pub fn get_state(&mut self) -> Result<FmuState> {
        let function = fname!(self.api, "fmi2GetFMUstate", "fmi3GetFMUState");
        let mut p: fmi2FMUstate = std::ptr::null_mut();
        self.clear_messages();
        // SAFETY: `c` is live; `p` is NULL, so the FMU allocates a new state.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.get_fmu_state)(self.c, &mut p),
                Api::V3(f) => (f.get_fmu_state)(self.c, &mut p),
            }
        };
        self.check(function, s)?;
        if p.is_null() {
            return Err(self.null_state(function));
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
            status: Some(Status::Ok),
            messages: vec!["returned OK but no FMU state".to_string()],
        }
    }

    /// SetFMUstate: restore a snapshot of this instance (and its master time).
    pub fn set_state(&mut self, state: &FmuState) -> Result<()> {
        let function = fname!(self.api, "fmi2SetFMUstate", "fmi3SetFMUState");
        self.own(state, function)?;
        self.clear_messages();
        // SAFETY: `c` is live; `state.ptr` was produced by this instance and not freed
        // (checked by ownership; freeing consumes the `FmuState`).
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.set_fmu_state)(self.c, state.ptr),
                Api::V3(f) => (f.set_fmu_state)(self.c, state.ptr),
            }
        };
        self.check(function, s)?;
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

    /// FreeFMUstate.
    pub fn free_state(&mut self, state: FmuState) -> Result<()> {
        let function = fname!(self.api, "fmi2FreeFMUstate", "fmi3FreeFMUState");
        self.own(&state, function)?;
        self.live_states.retain(|&p| p != state.ptr);
        let mut p = state.ptr;
        self.clear_messages();
        // SAFETY: `c` is live; `p` is a state of this instance, freed once (it left
        // `live_states` and the `FmuState` is consumed).
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.free_fmu_state)(self.c, &mut p),
                Api::V3(f) => (f.free_fmu_state)(self.c, &mut p),
            }
        };
        self.check(function, s)
    }

    /// SerializedFMUstateSize + SerializeFMUstate.
    pub fn serialize_state(&mut self, state: &FmuState) -> Result<Vec<u8>> {
        let (fsize, fser) = match self.api {
            Api::V2(_) => ("fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate"),
            Api::V3(_) => ("fmi3SerializedFMUStateSize", "fmi3SerializeFMUState"),
        };
        self.own(state, fser)?;
        let mut size = 0usize;
        self.clear_messages();
        // SAFETY: `c` is live; `state.ptr` is a live state of this instance.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => (f.serialized_fmu_state_size)(self.c, state.ptr, &mut size),
                Api::V3(f) => (f.serialized_fmu_state_size)(self.c, state.ptr, &mut size),
            }
        };
        self.check(fsize, s)?;
        let mut buf = vec![0u8; size];
        self.clear_messages();
        // SAFETY: `buf` has room for `size` bytes as the FMU requested.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => {
                    (f.serialize_fmu_state)(self.c, state.ptr, buf.as_mut_ptr().cast(), size)
                }
                Api::V3(f) => (f.serialize_fmu_state)(self.c, state.ptr, buf.as_mut_ptr(), size),
            }
        };
        self.check(fser, s)?;
        Ok(buf)
    }

    /// DeSerializeFMUstate: a new state of this instance from serialized bytes.
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<FmuState> {
        let function = fname!(
            self.api,
            "fmi2DeSerializeFMUstate",
            "fmi3DeserializeFMUState"
        );
        let mut p: fmi2FMUstate = std::ptr::null_mut();
        self.clear_messages();
        // SAFETY: `c` is live; `bytes` holds `bytes.len()` bytes; `p` is NULL, so the FMU
        // allocates a new state.
        let s = unsafe {
            match &self.api {
                Api::V2(f) => {
                    (f.deserialize_fmu_state)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut p)
                }
                Api::V3(f) => {
                    (f.deserialize_fmu_state)(self.c, bytes.as_ptr(), bytes.len(), &mut p)
                }
            }
        };
        self.check(function, s)?;
        if p.is_null() {
            return Err(self.null_state(function));
        }
        self.live_states.push(p);
        Ok(FmuState {
            ptr: p,
            owner: self.id,
            time: None,
        })
    }
}

fn unsupported(instance: &str, name: &str, t: &str) -> Error {
    Error::Config(format!(
        "{instance}.{name}: variables of type {t} are not supported by this master"
    ))
}

impl Drop for Instance {
    fn drop(&mut self) {
        if self.c.is_null() {
            return;
        }
        for mut p in std::mem::take(&mut self.live_states) {
            // SAFETY: `c` is live and `p` is one of its states not freed yet; the status is
            // ignored (nothing can be done about it in drop).
            unsafe {
                match &self.api {
                    Api::V2(f) => (f.free_fmu_state)(self.c, &mut p),
                    Api::V3(f) => (f.free_fmu_state)(self.c, &mut p),
                }
            };
        }
        // SAFETY: `c` is live and freed exactly once; the callbacks and log environment are
        // dropped only after this (fields drop after `drop`).
        unsafe {
            match &self.api {
                Api::V2(f) => (f.free_instance)(self.c),
                Api::V3(f) => (f.free_instance)(self.c),
            }
        };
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
            name: "test".to_string(),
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
        assert_eq!(r.status, Some(Status::Warning));
        assert_eq!(r.message, format!("{}|42|2.50|100%", "y".repeat(5000)));
        assert_eq!(env.recent.lock().unwrap().len(), 1);
    }

    #[test]
    fn panicking_sink_and_bad_status_do_not_unwind() {
        let env = Box::new(LogEnv {
            name: "test".to_string(),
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
