//! Logging: the records an FMU logs, the environment handed to its logger, the C shim and
//! the callbacks that collect the messages of a call.

use crate::error::Status;
use crate::library::c_string;
use rijke_fmi_sys::fmi2::{fmi2ComponentEnvironment, fmi2Status, fmi2String};
use rijke_fmi_sys::RawStatus;
use std::ffi::{c_char, c_int, c_void, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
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

/// The environment handed to the logger: the sink plus the messages of the current call.
pub(super) struct LogEnv {
    /// The instance name (FMI 3.0's logMessage does not pass one).
    pub(super) name: String,
    pub(super) sink: Option<LogSink>,
    pub(super) recent: Mutex<Vec<(Option<Status>, String)>>,
    /// Whether `recent` may hold messages (set under its lock), so that the calls of a
    /// silent FMU skip the lock.
    pub(super) pending: AtomicBool,
}

/// Messages kept per call at most (a chatty FMU must not grow memory without bound).
const MAX_RECENT: usize = 64;

extern "C" {
    /// The variadic FMI 2.0 logger, defined in `src/logger.c`; it formats the message and
    /// calls [`rijke_master_log_message`].
    pub(super) fn rijke_master_logger(
        env: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
    pub(super) fn calloc(nobj: usize, size: usize) -> *mut c_void;
    pub(super) fn free(obj: *mut c_void);
}

/// Called by the C logger shim with the formatted message. Never unwinds.
///
/// # Safety
/// `env` is NULL or the `LogEnv` of a live [`Instance`](super::Instance); the strings are
/// NULL or NUL-terminated and valid for the duration of the call.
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
pub(super) unsafe extern "C" fn log_message3(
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
