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

use self::log::LogEnv;
use crate::description::{FmiVersion, ScalarVariable};
use crate::error::{Error, Result, Status};
use crate::library::Api;
use crate::Fmu;
use rijke_fmi_sys::fmi2::{fmi2CallbackFunctions, fmi2False, fmi2True};
use rijke_fmi_sys::RawStatus;
use std::ffi::{c_int, c_void};
use std::sync::atomic::Ordering;
use std::sync::Arc;

/// Function names of the two versions, for errors.
macro_rules! fname {
    ($api:expr, $v2:literal, $v3:literal) => {
        match $api {
            Api::V2(_) => $v2,
            Api::V3(_) => $v3,
        }
    };
}

mod lifecycle;
mod log;
mod state;
mod step;
#[cfg(test)]
mod tests;
mod variables;

pub use self::log::{rijke_master_log_message, LogRecord, LogSink};
pub use lifecycle::InstanceOptions;
pub use state::FmuState;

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

impl Instance {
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
}
