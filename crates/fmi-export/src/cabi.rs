//! C-ABI helpers shared by the two faces: pointer-to-slice conversion, panic containment,
//! and the functions whose logic is the same in FMI 2.0 and 3.0 (free an instance, debug
//! logging, the six FMU-state functions). Each face wraps these with its names and status
//! type.
//!
//! # Safety (common to all functions)
//! The caller (the FMI master) must respect the FMI C API: `c` is NULL or a pointer returned
//! by the face's Instantiate for the same model type and not yet freed; array arguments
//! point to at least the given number of valid elements when non-NULL; strings are
//! NUL-terminated; an instance is not called from two threads at the same time.

use crate::core::face::{Face, Op};
use crate::core::instance::Instance;
use crate::core::machine::{Mask, State};
use crate::core::model::{CoSimModel, Status};
use crate::core::snapshot::Snapshot;
use std::ffi::{c_char, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// A C string from `s`, interior NULs replaced by U+FFFD.
pub(crate) fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{fffd}")).unwrap_or_default()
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

/// Run `f` on the instance behind `c`, catching panics (which put the instance into Fatal).
/// NULL `c`: Error.
///
/// # Safety
/// See the module documentation.
pub(crate) unsafe fn with_instance<M: CoSimModel, F: Face>(
    c: *mut c_void,
    func: &str,
    f: impl FnOnce(&mut Instance<M, F>) -> Status,
) -> Status {
    if c.is_null() {
        return Status::Error;
    }
    let p = c.cast::<Instance<M, F>>();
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
                inst.log_fatal(&msg);
            }));
            Status::Fatal
        }
    }
}

/// Run `f` catching panics, for the calls that have no instance yet (Instantiate).
pub(crate) fn guarded<T>(f: impl FnOnce() -> T, on_panic: T) -> T {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(on_panic)
}

/// `&[T]` from a C array; `None` if `p` is NULL while `n > 0`.
///
/// # Safety
/// `p` must point to `n` valid elements when non-NULL.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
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
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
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
pub(crate) unsafe fn opt_str(s: *const c_char) -> Option<String> {
    if s.is_null() {
        None
    } else {
        // SAFETY: non-NULL NUL-terminated string by the caller's contract.
        Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
    }
}

/// A UTF-8 string value from C (NULL or invalid UTF-8 is an error).
///
/// # Safety
/// `s` must be NULL or NUL-terminated.
pub(crate) unsafe fn utf8(s: *const c_char) -> Result<String, String> {
    if s.is_null() {
        return Err("NULL string value".to_string());
    }
    // SAFETY: non-NULL NUL-terminated string by the caller's contract.
    let cs = unsafe { CStr::from_ptr(s) };
    cs.to_str()
        .map(str::to_string)
        .map_err(|_| "string value is not valid UTF-8".to_string())
}

/// FreeInstance; also frees the FMU states this instance handed out and that the master
/// did not free.
///
/// # Safety
/// See the module documentation; `c` is invalid afterwards.
pub(crate) unsafe fn free_instance<M: CoSimModel, F: Face>(c: *mut c_void) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` came from Box::into_raw in Instantiate (caller's contract) and is
        // freed exactly once here.
        let inst = unsafe { Box::from_raw(c.cast::<Instance<M, F>>()) };
        for s in &inst.snapshots {
            // SAFETY: every pointer in `snapshots` came from Box::into_raw and was not freed
            // (FreeFMUstate removes it from the list).
            drop(unsafe { Box::from_raw(*s) });
        }
        drop(inst);
    }));
}

/// SetDebugLogging.
///
/// # Safety
/// See the module documentation.
pub(crate) unsafe fn set_debug_logging<M: CoSimModel, F: Face>(
    c: *mut c_void,
    func: &str,
    logging_on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Status {
    let body = |inst: &mut Instance<M, F>| {
        // SAFETY: `categories` holds `n` strings by the caller's contract.
        let Some(cats) = (unsafe { slice(categories, n) }) else {
            return inst.reject(&format!("{func}: categories is NULL with nCategories > 0"));
        };
        let mut names = Vec::with_capacity(n);
        for &s in cats {
            // SAFETY: each entry is NULL or a NUL-terminated string.
            match unsafe { opt_str(s) } {
                Some(s) => names.push(s),
                None => return inst.reject(&format!("{func}: NULL category name")),
            }
        }
        inst.set_debug_logging(func, logging_on, &names)
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M, F>(c, func, body) }
}

/// Stores `snap` in `*state`: a new FMU state if `*state` is NULL, else overwrites the one
/// `*state` points to (which must be one of this instance's).
///
/// # Safety
/// `state` is non-NULL and points to a readable, writable FMU-state pointer.
unsafe fn store_snapshot<M: CoSimModel, F: Face>(
    inst: &mut Instance<M, F>,
    func: &str,
    state: *mut *mut c_void,
    snap: Snapshot,
) -> Status {
    // SAFETY: by the function's contract.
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
        return inst.reject(&format!(
            "{func}: *FMUstate is not NULL and not a state of this instance"
        ));
    }
    Status::Ok
}

/// Look up a live snapshot of `inst`.
fn own_snapshot<M: CoSimModel, F: Face>(
    inst: &mut Instance<M, F>,
    func: &str,
    state: *mut c_void,
) -> Result<*mut Snapshot, Status> {
    let p = state.cast::<Snapshot>();
    if !p.is_null() && inst.snapshots.contains(&p) {
        Ok(p)
    } else {
        Err(inst.reject(&format!(
            "{func}: FMUstate is NULL or not a state of this instance"
        )))
    }
}

/// GetFMUstate: allocates a new state if `*state` is NULL, else overwrites `*state`.
///
/// # Safety
/// See the module documentation; `state` must be NULL or point to a writable pointer.
pub(crate) unsafe fn get_fmu_state<M: CoSimModel, F: Face>(
    c: *mut c_void,
    func: &str,
    state: *mut *mut c_void,
) -> Status {
    let body = |inst: &mut Instance<M, F>| {
        if let Err(s) = inst.check_state(func, Op::FmuState) {
            return s;
        }
        if state.is_null() {
            return inst.reject(&format!("{func}: FMUstate pointer is NULL"));
        }
        let snap = inst.snapshot();
        // SAFETY: `state` is non-NULL and points to an FMU-state pointer (caller's contract).
        unsafe { store_snapshot(inst, func, state, snap) }
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M, F>(c, func, body) }
}

/// SetFMUstate: restores everything (variables, model state, time, calling-sequence state,
/// experiment); allowed also after an error.
///
/// # Safety
/// See the module documentation.
pub(crate) unsafe fn set_fmu_state<M: CoSimModel, F: Face>(
    c: *mut c_void,
    func: &str,
    state: *mut c_void,
) -> Status {
    let body = |inst: &mut Instance<M, F>| {
        if let Err(s) = inst.check_state(func, Op::SetFmuState) {
            return s;
        }
        let p = match own_snapshot(inst, func, state) {
            Ok(p) => p,
            Err(s) => return s,
        };
        // SAFETY: `p` is a live snapshot owned by this instance; cloned before use so
        // no borrow of it overlaps the mutation of `inst`.
        let snap = unsafe { (*p).clone() };
        inst.restore(func, &snap)
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M, F>(c, func, body) }
}

/// FreeFMUstate: frees `*state` and sets it to NULL (NULL `*state` is a no-op).
///
/// # Safety
/// See the module documentation.
pub(crate) unsafe fn free_fmu_state<M: CoSimModel, F: Face>(
    c: *mut c_void,
    func: &str,
    state: *mut *mut c_void,
) -> Status {
    let body = |inst: &mut Instance<M, F>| {
        if let Err(s) = inst.check_state(func, Op::SetFmuState) {
            return s;
        }
        if state.is_null() {
            return inst.reject(&format!("{func}: FMUstate pointer is NULL"));
        }
        // SAFETY: non-NULL pointer to an FMU-state pointer by the caller's contract.
        let cur = unsafe { *state };
        if cur.is_null() {
            return Status::Ok;
        }
        let p = match own_snapshot(inst, func, cur) {
            Ok(p) => p,
            Err(s) => return s,
        };
        inst.snapshots.retain(|&x| x != p);
        // SAFETY: `p` came from Box::into_raw and was just removed from the live list,
        // so it is freed exactly once; then the master's pointer is cleared.
        unsafe {
            drop(Box::from_raw(p));
            *state = ptr::null_mut();
        }
        Status::Ok
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M, F>(c, func, body) }
}

/// SerializedFMUstateSize.
///
/// # Safety
/// See the module documentation.
pub(crate) unsafe fn serialized_fmu_state_size<M: CoSimModel, F: Face>(
    c: *mut c_void,
    func: &str,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    let body = |inst: &mut Instance<M, F>| {
        if let Err(s) = inst.check_state(func, Op::FmuState) {
            return s;
        }
        let p = match own_snapshot(inst, func, state) {
            Ok(p) => p,
            Err(s) => return s,
        };
        if size.is_null() {
            return inst.reject(&format!("{func}: size pointer is NULL"));
        }
        // SAFETY: `p` is a live snapshot of this instance; `size` is non-NULL, writable.
        unsafe { *size = inst.serialize(&*p).len() };
        Status::Ok
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M, F>(c, func, body) }
}

/// SerializeFMUstate: `size` must be at least the serialized size.
///
/// # Safety
/// See the module documentation.
pub(crate) unsafe fn serialize_fmu_state<M: CoSimModel, F: Face>(
    c: *mut c_void,
    func: &str,
    state: *mut c_void,
    data: *mut u8,
    size: usize,
) -> Status {
    let body = |inst: &mut Instance<M, F>| {
        if let Err(s) = inst.check_state(func, Op::FmuState) {
            return s;
        }
        let p = match own_snapshot(inst, func, state) {
            Ok(p) => p,
            Err(s) => return s,
        };
        // SAFETY: `p` is a live snapshot of this instance.
        let bytes = inst.serialize(unsafe { &*p });
        if size < bytes.len() {
            return inst.reject(&format!(
                "{func}: buffer of {size} bytes is too small, {} needed",
                bytes.len()
            ));
        }
        // SAFETY: `data` holds `size` writable bytes by the caller's contract.
        let Some(out) = (unsafe { slice_mut(data, size) }) else {
            return inst.reject(&format!("{func}: data is NULL"));
        };
        out[..bytes.len()].copy_from_slice(&bytes);
        Status::Ok
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M, F>(c, func, body) }
}

/// DeSerializeFMUstate: validates the blob (see [`crate::core::snapshot`]); on success
/// stores a new state in `*state` (or overwrites `*state` if it is one of this instance's).
///
/// # Safety
/// See the module documentation.
pub(crate) unsafe fn deserialize_fmu_state<M: CoSimModel, F: Face>(
    c: *mut c_void,
    func: &str,
    data: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Status {
    let body = |inst: &mut Instance<M, F>| {
        if let Err(s) = inst.check_state(func, Op::FmuState) {
            return s;
        }
        // SAFETY: `data` holds `size` bytes by the caller's contract.
        let Some(bytes) = (unsafe { slice(data, size) }) else {
            return inst.reject(&format!("{func}: data is NULL"));
        };
        if state.is_null() {
            return inst.reject(&format!("{func}: FMUstate pointer is NULL"));
        }
        let snap = match inst.deserialize(bytes) {
            Ok(s) => s,
            Err(e) => return inst.reject(&format!("{func}: invalid serialized state: {e}")),
        };
        // SAFETY: `state` is non-NULL and points to an FMU-state pointer (caller's contract).
        unsafe { store_snapshot(inst, func, state, snap) }
    };
    // SAFETY: caller's contract.
    unsafe { with_instance::<M, F>(c, func, body) }
}

/// A function the face does not support: the state check (`allowed`, if any), then Error
/// with a log saying why.
///
/// # Safety
/// See the module documentation.
pub(crate) unsafe fn unsupported<M: CoSimModel, F: Face>(
    c: *mut c_void,
    func: &str,
    allowed: Option<Mask>,
    why: &str,
) -> Status {
    // SAFETY: caller's contract.
    unsafe {
        with_instance::<M, F>(c, func, |inst| {
            if let Some(mask) = allowed {
                if let Err(s) = inst.check_mask(func, mask) {
                    return s;
                }
            }
            inst.reject(&format!("{func}: not supported ({why})"))
        })
    }
}
