//! The FMI 2.0 face through [`rijke_fmi_sys::fmi2::Functions`].
//!
//! Logger: a variadic callback cannot be defined in stable Rust; the recorder takes the 5
//! fixed parameters plus one `const char*`, which on x86_64 SysV receives the first vararg
//! (the layer always calls `logger(env, name, status, category, "%s", msg)`). x86_64 Linux
//! only.

use crate::build::library;
pub use crate::log::{Entry, Recorder};
pub use rijke_fmi_sys::fmi2::*;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::Path;
use std::ptr;

pub use crate::{
    build_other, file_uri, own_so, page_size, profile_dir, rss_pages, rss_pages_trimmed, so_path,
    vr_in, Rng,
};
pub use rijke_fmi_sys::fmi2::Functions as Api;

pub const OK: c_int = 0;
pub const WARNING: c_int = 1;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const FATAL: c_int = 4;

/// The statuses under their C names, as raw `c_int` (what the function tables return).
#[allow(non_upper_case_globals)]
pub mod status {
    use std::ffi::c_int;
    pub const fmi2OK: c_int = 0;
    pub const fmi2Warning: c_int = 1;
    pub const fmi2Discard: c_int = 2;
    pub const fmi2Error: c_int = 3;
    pub const fmi2Fatal: c_int = 4;
    pub const fmi2Pending: c_int = 5;
}

pub fn status_name(s: c_int) -> &'static str {
    fmi2Status::from_raw(s).map_or("INVALID", fmi2Status::name)
}

unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    name: fmi2String,
    status: c_int,
    category: fmi2String,
    fmt: fmi2String,
    arg: *const c_char,
) {
    // SAFETY: env is the &Recorder given at instantiation; strings are NUL-terminated.
    unsafe {
        assert!(!name.is_null() && !category.is_null() && !fmt.is_null() && !arg.is_null());
        assert_eq!(CStr::from_ptr(fmt).to_bytes(), b"%s");
        let rec = &*(env as *const Recorder);
        rec.push(Entry {
            status,
            category: CStr::from_ptr(category).to_string_lossy().into_owned(),
            msg: CStr::from_ptr(arg).to_string_lossy().into_owned(),
        });
    }
}

type RecordFn = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    c_int,
    fmi2String,
    fmi2String,
    *const c_char,
);

/// The recording logger (its environment must be a `&Recorder`).
pub fn logger() -> fmi2CallbackLogger {
    // SAFETY: see the module comment (x86_64 SysV: the first vararg arrives as 6th argument;
    // fmi2Status is a C enum passed as int).
    unsafe { std::mem::transmute::<RecordFn, fmi2CallbackLogger>(record as RecordFn) }
}

/// The FMI 2.0 function table of the library at `path` (loaded once per process).
pub fn api_of(path: &Path) -> Api {
    // SAFETY: the workspace's FMU libraries export the FMI 2.0 functions with the
    // standard's signatures (the table's field types).
    unsafe { Api::load(library(path)) }.unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Callbacks with the recording logger writing into `rec`.
pub fn callbacks(rec: &Recorder) -> Box<fmi2CallbackFunctions> {
    Box::new(fmi2CallbackFunctions {
        logger: Some(logger()),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: rec as *const Recorder as *mut c_void,
    })
}

/// Raw fmi2Instantiate with every argument given (`cb` may be NULL).
pub fn instantiate_with(
    api: &Api,
    name: &str,
    fmu_type: c_int,
    guid: &str,
    res: Option<&str>,
    cb: *const fmi2CallbackFunctions,
    logging_on: bool,
) -> fmi2Component {
    let name = CString::new(name).unwrap();
    let guid = CString::new(guid).unwrap();
    let res = res.map(|r| CString::new(r).unwrap());
    // SAFETY: valid C strings; `cb` is NULL or a valid callback struct.
    unsafe {
        (api.instantiate)(
            name.as_ptr(),
            fmu_type,
            guid.as_ptr(),
            res.as_ref().map_or(ptr::null(), |r| r.as_ptr()),
            cb,
            fmi2False,
            logging_on as c_int,
        )
    }
}

/// Raw Instantiate (Co-Simulation, name "inst"); returns the component (maybe NULL) and
/// the recorder.
pub fn instantiate_raw(
    api: &Api,
    guid: &str,
    res: Option<&str>,
    logging_on: bool,
) -> (fmi2Component, Box<Recorder>, Box<fmi2CallbackFunctions>) {
    let rec = Box::<Recorder>::default();
    let cb = callbacks(&rec);
    let c = instantiate_with(api, "inst", 1, guid, res, &*cb, logging_on);
    (c, rec, cb)
}

/// One instance with its recorder (freed on drop).
pub struct Fmu {
    pub api: Api,
    pub c: fmi2Component,
    pub rec: Box<Recorder>,
    pub cb: Box<fmi2CallbackFunctions>,
}

// SAFETY: the instance is used by one thread at a time (moved, never shared).
unsafe impl Send for Fmu {}

impl Fmu {
    pub fn new(api: Api, guid: &str, res: Option<&str>) -> Fmu {
        let (c, rec, cb) = instantiate_raw(&api, guid, res, true);
        assert!(!c.is_null(), "instantiate failed: {}", rec.dump());
        Fmu { api, c, rec, cb }
    }
    pub fn enter(&self) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`.
        unsafe { (self.api.enter_initialization_mode)(self.c) }
    }
    pub fn exit(&self) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`.
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }
    pub fn terminate(&self) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`.
        unsafe { (self.api.terminate)(self.c) }
    }
    pub fn reset(&self) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`.
        unsafe { (self.api.reset)(self.c) }
    }
    pub fn cancel_step(&self) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`.
        unsafe { (self.api.cancel_step)(self.c) }
    }
    pub fn setup(&self, start: f64, stop: Option<f64>) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`.
        unsafe {
            (self.api.setup_experiment)(
                self.c,
                0,
                0.0,
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        }
    }
    /// Setup (start 0, no stop), enter, exit; asserts OK.
    pub fn init(&self) {
        self.init_with_stop(None);
    }
    /// Setup (start 0, `stop`), enter, exit; asserts OK.
    pub fn init_with_stop(&self, stop: Option<f64>) {
        assert_eq!(self.setup(0.0, stop), OK, "{}", self.rec.dump());
        assert_eq!(self.enter(), OK, "{}", self.rec.dump());
        assert_eq!(self.exit(), OK, "{}", self.rec.dump());
    }
    pub fn step(&self, t: f64, h: f64) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`.
        unsafe { (self.api.do_step)(self.c, t, h, fmi2False) }
    }
    pub fn debug_logging(&self, on: bool, cats: &[&str]) -> c_int {
        let cs: Vec<CString> = cats.iter().map(|c| CString::new(*c).unwrap()).collect();
        let ps: Vec<fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live instance; an array of `ps.len()` C strings.
        unsafe { (self.api.set_debug_logging)(self.c, on as c_int, ps.len(), ps.as_ptr()) }
    }
    pub fn get_real(&self, vrs: &[u32]) -> Result<Vec<f64>, c_int> {
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: live instance; both arrays hold `vrs.len()` elements.
        let s = unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    pub fn set_real(&self, vrs: &[u32], v: &[f64]) -> c_int {
        assert_eq!(vrs.len(), v.len());
        // SAFETY: live instance; both arrays hold `vrs.len()` elements.
        unsafe { (self.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }
    pub fn get_integer(&self, vrs: &[u32]) -> Result<Vec<c_int>, c_int> {
        let mut out = vec![0; vrs.len()];
        // SAFETY: live instance; both arrays hold `vrs.len()` elements.
        let s =
            unsafe { (self.api.get_integer)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    pub fn set_integer(&self, vrs: &[u32], v: &[c_int]) -> c_int {
        // SAFETY: live instance; both arrays hold `vrs.len()` elements.
        unsafe { (self.api.set_integer)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }
    pub fn get_boolean(&self, vrs: &[u32]) -> Result<Vec<c_int>, c_int> {
        let mut out = vec![0; vrs.len()];
        // SAFETY: live instance; both arrays hold `vrs.len()` elements.
        let s =
            unsafe { (self.api.get_boolean)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    pub fn set_boolean(&self, vrs: &[u32], v: &[c_int]) -> c_int {
        // SAFETY: live instance; both arrays hold `vrs.len()` elements.
        unsafe { (self.api.set_boolean)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }
    /// GetString, copied out at once (the FMU's strings live until its next GetString).
    pub fn get_string(&self, vrs: &[u32]) -> Result<Vec<String>, c_int> {
        let mut out: Vec<fmi2String> = vec![ptr::null(); vrs.len()];
        // SAFETY: live instance; both arrays hold `vrs.len()` elements; the returned
        // strings are NUL-terminated and valid until the next GetString.
        unsafe {
            let s = (self.api.get_string)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr());
            if s != OK {
                return Err(s);
            }
            Ok(out
                .iter()
                .map(|&p| {
                    assert!(!p.is_null(), "GetString returned OK with a NULL string");
                    CStr::from_ptr(p).to_string_lossy().into_owned()
                })
                .collect())
        }
    }
    pub fn set_string(&self, vrs: &[u32], v: &[&str]) -> c_int {
        assert_eq!(vrs.len(), v.len());
        let cs: Vec<CString> = v.iter().map(|s| CString::new(*s).unwrap()).collect();
        let ps: Vec<fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live instance; both arrays hold `vrs.len()` elements.
        unsafe { (self.api.set_string)(self.c, vrs.as_ptr(), vrs.len(), ps.as_ptr()) }
    }
    pub fn get_state(&self, s: &mut fmi2FMUstate) -> c_int {
        // SAFETY: live instance; `s` is a writable FMU-state pointer.
        unsafe { (self.api.get_fmu_state)(self.c, s) }
    }
    pub fn set_state(&self, s: fmi2FMUstate) -> c_int {
        // SAFETY: live instance; the FMU checks that `s` is one of its states.
        unsafe { (self.api.set_fmu_state)(self.c, s) }
    }
    pub fn free_state(&self, s: &mut fmi2FMUstate) -> c_int {
        // SAFETY: live instance; `s` is a writable FMU-state pointer.
        unsafe { (self.api.free_fmu_state)(self.c, s) }
    }
    /// Serialize a state (asserts OK).
    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: live instance; the buffer holds `n` bytes.
        unsafe {
            assert_eq!(
                (self.api.serialized_fmu_state_size)(self.c, s, &mut n),
                OK,
                "{}",
                self.rec.dump()
            );
            let mut buf = vec![0u8; n];
            assert_eq!(
                (self.api.serialize_fmu_state)(self.c, s, buf.as_mut_ptr().cast(), n),
                OK
            );
            buf
        }
    }
    /// SerializeFMUstate into a buffer of `size` bytes (to test a too small buffer).
    pub fn serialize_into(&self, s: fmi2FMUstate, size: usize) -> c_int {
        let mut buf = vec![0u8; size];
        // SAFETY: live instance; the buffer holds `size` bytes.
        unsafe { (self.api.serialize_fmu_state)(self.c, s, buf.as_mut_ptr().cast(), size) }
    }
    pub fn deserialize(&self, data: &[u8], s: &mut fmi2FMUstate) -> c_int {
        // SAFETY: live instance; `data` holds `data.len()` bytes; `s` is writable.
        unsafe { (self.api.deserialize_fmu_state)(self.c, data.as_ptr().cast(), data.len(), s) }
    }
    /// A serialized snapshot of the current state (get, serialize, free).
    pub fn snapshot_bytes(&self) -> Vec<u8> {
        let mut s: fmi2FMUstate = ptr::null_mut();
        assert_eq!(self.get_state(&mut s), OK, "{}", self.rec.dump());
        let b = self.serialize(s);
        assert_eq!(self.free_state(&mut s), OK);
        b
    }
    /// Deserialize `blob` and set it; returns the first status that is not OK (or OK).
    pub fn load_blob(&self, blob: &[u8]) -> c_int {
        let mut s: fmi2FMUstate = ptr::null_mut();
        let d = self.deserialize(blob, &mut s);
        if d != OK {
            return d;
        }
        let r = self.set_state(s);
        assert_eq!(self.free_state(&mut s), OK);
        r
    }
    pub fn last_successful_time(&self) -> Result<f64, c_int> {
        let mut t = f64::NAN;
        // SAFETY: live instance; `t` is writable.
        let s = unsafe { (self.api.get_real_status)(self.c, 2, &mut t) };
        if s == OK {
            Ok(t)
        } else {
            Err(s)
        }
    }
    /// Steps `n` times by `h` from `t0`, setting `inputs` to `input(k)` (k from `k0`) before
    /// each step; returns the bits of `outputs` after every step, and the end time.
    pub fn run_bits(
        &self,
        inputs: &[u32],
        input: impl Fn(usize) -> Vec<f64>,
        outputs: &[u32],
        (t0, h): (f64, f64),
        k0: usize,
        n: usize,
    ) -> (Vec<u64>, f64) {
        let mut t = t0;
        let mut bits = Vec::new();
        for k in k0..k0 + n {
            assert_eq!(self.set_real(inputs, &input(k)), OK, "{}", self.rec.dump());
            assert_eq!(self.step(t, h), OK, "{}", self.rec.dump());
            t += h;
            let y = self.get_real(outputs).unwrap();
            assert!(y.iter().all(|x| x.is_finite()), "{y:?}");
            bits.extend(y.iter().map(|x| x.to_bits()));
        }
        (bits, t)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: live instance (or NULL, a no-op), freed once.
        unsafe { (self.api.free_instance)(self.c) };
    }
}
