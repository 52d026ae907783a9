//! Instantiation, debug logging, setup, initialization, termination, reset and FreeInstance.

use super::log::{calloc, free, log_message3, rijke_master_logger, LogEnv, LogSink};
use super::{b2, Experiment, Instance};
use crate::archive::file_uri;
use crate::error::{Error, Result};
use crate::library::Api;
use crate::Fmu;
use rijke_fmi_sys::fmi2::{fmi2CallbackFunctions, fmi2False, fmi2Type};
use rijke_fmi_sys::RawStatus;
use std::ffi::{c_char, c_int, c_void, CString};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// Options of [`Fmu::instantiate`].
#[derive(Clone, Default)]
pub struct InstanceOptions {
    /// `loggingOn` of Instantiate (errors are logged by most FMUs in any case).
    pub logging_on: bool,
    /// Where the FMU's messages go (besides the error messages, which are always kept).
    pub sink: Option<LogSink>,
}

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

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
