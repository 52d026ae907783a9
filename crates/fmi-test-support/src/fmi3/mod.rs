//! The FMI 3.0 face through [`rijke_fmi_sys::fmi3::Functions`]: value references are the
//! face's (0 = `time`, declaration k has k + 1 for all its elements) and every get/set passes
//! the element total as `nValues`.

pub mod suite;

use crate::build::library;
use rijke_fmi_export::{Layout, VarKind};
pub use rijke_fmi_sys::fmi3::*;
use std::ffi::{c_int, c_void, CStr, CString};
use std::path::Path;
use std::ptr;

pub use crate::log::{Entry, Recorder};
pub use crate::{
    build_other, file_uri, own_so, page_size, profile_dir, rss_pages, rss_pages_trimmed, so_path,
    Rng,
};
pub use rijke_fmi_sys::fmi3::Functions as Api;

pub const OK: c_int = 0;
pub const WARNING: c_int = 1;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const FATAL: c_int = 4;

/// The statuses under their C names, as raw `c_int` (what the function tables return).
#[allow(non_upper_case_globals)]
pub mod status {
    use std::ffi::c_int;
    pub const fmi3OK: c_int = 0;
    pub const fmi3Warning: c_int = 1;
    pub const fmi3Discard: c_int = 2;
    pub const fmi3Error: c_int = 3;
    pub const fmi3Fatal: c_int = 4;
}

pub fn status_name(s: c_int) -> &'static str {
    fmi3Status::from_raw(s).map_or("INVALID", fmi3Status::name)
}

/// The recording `logMessage`.
///
/// # Safety
/// `env` must point to a live [`Recorder`]; `message` and `category` are NULL (category
/// only) or NUL-terminated strings.
pub unsafe extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: c_int,
    category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: env is the &Recorder given at instantiation; the strings are NULL (category
    // only, as the standard allows) or NUL-terminated.
    unsafe {
        assert!(!env.is_null() && !message.is_null());
        let rec = &*(env as *const Recorder);
        let category = if category.is_null() {
            String::new()
        } else {
            CStr::from_ptr(category).to_string_lossy().into_owned()
        };
        rec.push(Entry {
            status,
            category,
            msg: CStr::from_ptr(message).to_string_lossy().into_owned(),
        });
    }
}

/// The FMI 3.0 function table of the library at `path` (loaded once per process).
pub fn api_of(path: &Path) -> Api {
    // SAFETY: the workspace's FMU libraries export all 75 FMI 3.0 functions with the
    // standard's signatures (the table's field types).
    unsafe { Api::load(library(path)) }.unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Value reference of declaration `name` in the FMI 3.0 face (`"time"` is 0).
pub fn vr_of(layout: &Layout, name: &str) -> u32 {
    if name == "time" {
        return 0;
    }
    layout
        .decls
        .iter()
        .position(|d| d.name == name)
        .map(|d| d as u32 + 1)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

/// Number of elements of value reference `vr` (`time`: 1; unknown: 1).
pub fn len_of(layout: &Layout, vr: u32) -> usize {
    match vr.checked_sub(1).and_then(|d| layout.decls.get(d as usize)) {
        Some(d) => d.len() as usize,
        None => 1,
    }
}

/// The type of value reference `vr` (`time` is a Float64; `None`: unknown).
pub fn kind_of(layout: &Layout, vr: u32) -> Option<VarKind> {
    if vr == 0 {
        return Some(VarKind::Real);
    }
    layout.decls.get(vr as usize - 1).map(|d| d.kind)
}

/// The element total of `vrs` (the `nValues` a get/set must pass).
pub fn n_values(layout: &Layout, vrs: &[u32]) -> usize {
    vrs.iter().map(|&v| len_of(layout, v)).sum()
}

/// Arguments of fmi3InstantiateCoSimulation that tests vary.
#[derive(Clone)]
pub struct InstantiateArgs<'a> {
    pub name: Option<&'a str>,
    pub token: Option<&'a str>,
    pub resources: Option<&'a str>,
    pub logging_on: bool,
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
    pub required_intermediate: &'a [u32],
    pub with_logger: bool,
}

impl<'a> InstantiateArgs<'a> {
    pub fn new(token: &'a str, resources: Option<&'a str>) -> Self {
        InstantiateArgs {
            name: Some("inst"),
            token: Some(token),
            resources,
            logging_on: true,
            event_mode_used: false,
            early_return_allowed: false,
            required_intermediate: &[],
            with_logger: true,
        }
    }
}

/// Raw fmi3InstantiateCoSimulation logging into `rec`.
pub fn instantiate_with(api: &Api, a: &InstantiateArgs, rec: &Recorder) -> fmi3Instance {
    let cs = |s: Option<&str>| s.map(|s| CString::new(s).unwrap());
    let (name, token, res) = (cs(a.name), cs(a.token), cs(a.resources));
    let p = |s: &Option<CString>| s.as_ref().map_or(ptr::null(), |s| s.as_ptr());
    let req = if a.required_intermediate.is_empty() {
        ptr::null()
    } else {
        a.required_intermediate.as_ptr()
    };
    // SAFETY: valid (or NULL) C strings; `req` holds the given number of elements; the
    // environment is `rec`, which outlives the instance (callers keep it boxed beside it).
    unsafe {
        (api.instantiate_co_simulation)(
            p(&name),
            p(&token),
            p(&res),
            false,
            a.logging_on,
            a.event_mode_used,
            a.early_return_allowed,
            req,
            a.required_intermediate.len(),
            rec as *const Recorder as *mut c_void,
            a.with_logger.then_some(record as fmi3LogMessageCallback),
            None,
        )
    }
}

/// Raw Instantiate (name "inst"); returns the instance (maybe NULL) and the recorder.
pub fn instantiate_raw(
    api: &Api,
    token: &str,
    res: Option<&str>,
    logging_on: bool,
) -> (fmi3Instance, Box<Recorder>) {
    let rec = Box::<Recorder>::default();
    let args = InstantiateArgs {
        logging_on,
        ..InstantiateArgs::new(token, res)
    };
    let c = instantiate_with(api, &args, &rec);
    (c, rec)
}

/// The out arguments of fmi3DoStep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOut {
    pub event_handling_needed: u8,
    pub terminate_simulation: u8,
    pub early_return: u8,
    pub last_successful_time: f64,
}

/// One instance with its recorder (freed on drop) and the model's layout.
pub struct Fmu {
    pub api: Api,
    pub c: fmi3Instance,
    pub rec: Box<Recorder>,
    pub layout: &'static Layout,
}

// SAFETY: the instance is used by one thread at a time (moved, never shared).
unsafe impl Send for Fmu {}

impl Fmu {
    pub fn new(api: Api, token: &str, res: Option<&str>, layout: &'static Layout) -> Fmu {
        let (c, rec) = instantiate_raw(&api, token, res, true);
        assert!(!c.is_null(), "instantiate failed: {}", rec.dump());
        Fmu {
            api,
            c,
            rec,
            layout,
        }
    }
    pub fn vr(&self, name: &str) -> u32 {
        vr_of(self.layout, name)
    }
    pub fn enter_with(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`.
        unsafe {
            (self.api.enter_initialization_mode)(
                self.c,
                tolerance.is_some(),
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        }
    }
    /// EnterInitializationMode (no tolerance, start 0, no stop).
    pub fn enter(&self) -> c_int {
        self.enter_with(None, 0.0, None)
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
    /// Enter (start 0, no stop) and exit; asserts OK.
    pub fn init(&self) {
        assert_eq!(self.enter(), OK, "{}", self.rec.dump());
        assert_eq!(self.exit(), OK, "{}", self.rec.dump());
    }
    pub fn step_out(&self, t: f64, h: f64) -> (c_int, StepOut) {
        let mut o = StepOut {
            event_handling_needed: 7,
            terminate_simulation: 7,
            early_return: 7,
            last_successful_time: f64::NAN,
        };
        // SAFETY: live instance; the four out pointers are writable.
        let s = unsafe {
            (self.api.do_step)(
                self.c,
                t,
                h,
                false,
                &mut o.event_handling_needed,
                &mut o.terminate_simulation,
                &mut o.early_return,
                &mut o.last_successful_time,
            )
        };
        (s, o)
    }
    pub fn step(&self, t: f64, h: f64) -> c_int {
        self.step_out(t, h).0
    }
    pub fn debug_logging(&self, on: bool, cats: &[&str]) -> c_int {
        let cs: Vec<CString> = cats.iter().map(|c| CString::new(*c).unwrap()).collect();
        let ps: Vec<fmi3String> = cs.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live instance; an array of `ps.len()` C strings.
        unsafe { (self.api.set_debug_logging)(self.c, on, ps.len(), ps.as_ptr()) }
    }
    /// GetFloat64 of `vrs` (nValues = their element total).
    pub fn get_f64(&self, vrs: &[u32]) -> Result<Vec<f64>, c_int> {
        let n = n_values(self.layout, vrs);
        let mut out = vec![f64::NAN; n];
        // SAFETY: live instance; `vrs` and `out` hold the lengths passed.
        let s =
            unsafe { (self.api.get_float64)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    /// SetFloat64 of `vrs` with `v` (nValues = `v.len()`).
    pub fn set_f64(&self, vrs: &[u32], v: &[f64]) -> c_int {
        // SAFETY: live instance; `vrs` and `v` hold the lengths passed.
        unsafe { (self.api.set_float64)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()) }
    }
    pub fn get_i32(&self, vrs: &[u32]) -> Result<Vec<i32>, c_int> {
        let n = n_values(self.layout, vrs);
        let mut out = vec![0; n];
        // SAFETY: live instance; `vrs` and `out` hold the lengths passed.
        let s =
            unsafe { (self.api.get_int32)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    pub fn set_i32(&self, vrs: &[u32], v: &[i32]) -> c_int {
        // SAFETY: live instance; `vrs` and `v` hold the lengths passed.
        unsafe { (self.api.set_int32)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()) }
    }
    /// GetBoolean, read as bytes (anything but 0/1 is reported as is).
    pub fn get_bool(&self, vrs: &[u32]) -> Result<Vec<u8>, c_int> {
        let n = n_values(self.layout, vrs);
        let mut out = vec![7u8; n];
        // SAFETY: live instance; `vrs` and `out` hold the lengths passed.
        let s =
            unsafe { (self.api.get_boolean)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    pub fn set_bool(&self, vrs: &[u32], v: &[bool]) -> c_int {
        // SAFETY: live instance; `vrs` and `v` hold the lengths passed.
        unsafe { (self.api.set_boolean)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()) }
    }
    pub fn get_string(&self, vrs: &[u32]) -> Result<Vec<String>, c_int> {
        let n = n_values(self.layout, vrs);
        let mut out: Vec<fmi3String> = vec![ptr::null(); n];
        // SAFETY: live instance; `vrs` and `out` hold the lengths passed; the returned
        // strings are valid until the next GetString and copied at once.
        unsafe {
            let s = (self.api.get_string)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n);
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
        let cs: Vec<CString> = v.iter().map(|s| CString::new(*s).unwrap()).collect();
        let ps: Vec<fmi3String> = cs.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live instance; `vrs` and `ps` hold the lengths passed.
        unsafe { (self.api.set_string)(self.c, vrs.as_ptr(), vrs.len(), ps.as_ptr(), ps.len()) }
    }
    pub fn get_state(&self, s: &mut fmi3FMUState) -> c_int {
        // SAFETY: live instance; `s` is a writable FMU-state pointer.
        unsafe { (self.api.get_fmu_state)(self.c, s) }
    }
    pub fn set_state(&self, s: fmi3FMUState) -> c_int {
        // SAFETY: live instance; the FMU checks that `s` is one of its states.
        unsafe { (self.api.set_fmu_state)(self.c, s) }
    }
    pub fn free_state(&self, s: &mut fmi3FMUState) -> c_int {
        // SAFETY: live instance; `s` is a writable FMU-state pointer.
        unsafe { (self.api.free_fmu_state)(self.c, s) }
    }
    pub fn serialized_size(&self, s: fmi3FMUState) -> Result<usize, c_int> {
        let mut n = 0usize;
        // SAFETY: live instance; `n` is writable.
        let r = unsafe { (self.api.serialized_fmu_state_size)(self.c, s, &mut n) };
        if r == OK {
            Ok(n)
        } else {
            Err(r)
        }
    }
    /// Serialize a state (asserts OK).
    pub fn serialize(&self, s: fmi3FMUState) -> Vec<u8> {
        let n = self
            .serialized_size(s)
            .unwrap_or_else(|e| panic!("size: {e} {}", self.rec.dump()));
        let mut buf = vec![0u8; n];
        // SAFETY: live instance; the buffer holds `n` bytes.
        let r = unsafe { (self.api.serialize_fmu_state)(self.c, s, buf.as_mut_ptr(), n) };
        assert_eq!(r, OK, "{}", self.rec.dump());
        buf
    }
    /// SerializeFMUState into a buffer of `size` bytes (to test a too small buffer).
    pub fn serialize_into(&self, s: fmi3FMUState, size: usize) -> c_int {
        let mut buf = vec![0u8; size];
        // SAFETY: live instance; the buffer holds `size` bytes.
        unsafe { (self.api.serialize_fmu_state)(self.c, s, buf.as_mut_ptr(), size) }
    }
    pub fn deserialize(&self, data: &[u8], s: &mut fmi3FMUState) -> c_int {
        // SAFETY: live instance; `data` holds `data.len()` bytes; `s` is writable.
        unsafe { (self.api.deserialize_fmu_state)(self.c, data.as_ptr(), data.len(), s) }
    }
    /// A serialized snapshot of the current state (get, serialize, free).
    pub fn snapshot_bytes(&self) -> Vec<u8> {
        let mut s: fmi3FMUState = ptr::null_mut();
        assert_eq!(self.get_state(&mut s), OK, "{}", self.rec.dump());
        let b = self.serialize(s);
        assert_eq!(self.free_state(&mut s), OK);
        b
    }
    /// Deserialize `blob` and set it; returns the first status that is not OK (or OK).
    pub fn load_blob(&self, blob: &[u8]) -> c_int {
        let mut s: fmi3FMUState = ptr::null_mut();
        let d = self.deserialize(blob, &mut s);
        if d != OK {
            assert!(s.is_null(), "a rejected blob must leave *FMUState NULL");
            return d;
        }
        let r = self.set_state(s);
        assert_eq!(self.free_state(&mut s), OK, "{}", self.rec.dump());
        r
    }
    /// Steps `n` times by `h` from `t0`, setting `inputs` to `input(k)` (k from `k0`) before
    /// each step; returns the bits of `outputs` after every step, and the end time. Asserts
    /// OK, `lastSuccessfulTime` and the other out arguments of every step.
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
            assert_eq!(self.set_f64(inputs, &input(k)), OK, "{}", self.rec.dump());
            let (s, o) = self.step_out(t, h);
            assert_eq!(s, OK, "{}", self.rec.dump());
            assert_eq!(
                (
                    o.event_handling_needed,
                    o.terminate_simulation,
                    o.early_return
                ),
                (0, 0, 0)
            );
            assert_eq!(o.last_successful_time, t + h);
            t += h;
            let y = self.get_f64(outputs).unwrap();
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
