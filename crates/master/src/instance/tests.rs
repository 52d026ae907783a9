use super::log::{rijke_master_log_message, rijke_master_logger, LogEnv, LogRecord};
use crate::error::Status;
use rijke_fmi_sys::fmi2::fmi2Status;
use std::ffi::{c_int, c_void, CString};
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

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
