//! Assertions on an instance after a call: in Terminated; rejected with a message.

use crate::fmi3::{status_name, Fmu, ERROR};
use std::ffi::c_int;
use std::ptr;

/// The instance is in Terminated (probed with a zero-length SetFloat64, illegal there only;
/// it leaves the instance in Terminated).
pub fn assert_terminated(f: &Fmu, what: &str) {
    f.rec.clear();
    // SAFETY: live instance; zero-length arrays are not read.
    let s = unsafe { (f.api.set_float64)(f.c, ptr::null(), 0, ptr::null(), 0) };
    assert_eq!(s, ERROR, "{what}: the instance must be in Terminated");
    assert!(
        f.rec
            .contains(&["fmi3SetFloat64", "illegal call in state Terminated"]),
        "{what}: {}",
        f.rec.dump()
    );
}

/// The last call failed: Error with a log entry of status Error containing every needle,
/// and the instance is in Terminated.
pub fn assert_rejected(f: &Fmu, s: c_int, needles: &[&str], what: &str) {
    assert_eq!(
        s,
        ERROR,
        "{what}: status {}: {}",
        status_name(s),
        f.rec.dump()
    );
    let log = f.rec.take();
    assert!(
        log.iter()
            .any(|e| e.status == ERROR && needles.iter().all(|n| e.msg.contains(n))),
        "{what}: no error message with {needles:?}: {log:#?}"
    );
    assert!(
        log.iter()
            .filter(|e| e.status == ERROR)
            .all(|e| e.category == "logStatusError"),
        "{what}: {log:#?}"
    );
    assert_terminated(f, what);
}
