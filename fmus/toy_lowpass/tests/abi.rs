//! End-to-end tests of the toy FMU through its C ABI: the built `libtoy_lowpass.so` is loaded
//! with libloading and called exactly as a master would.
//!
//! Test logger: a variadic callback cannot be *defined* in stable Rust. The recorder below is
//! declared with the 5 fixed parameters plus one `const char*`, which on x86_64 SysV receives
//! the first vararg (the layer always calls `logger(env, name, status, category, "%s", msg)`,
//! so that vararg is the message) in the same register. The function pointer is transmuted to
//! the variadic `fmi2CallbackLogger` type. This is only valid on x86_64 SysV (Linux).
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use libloading::Library;
use rijke_fmi_export::fmi2::types::fmi2Status::{self, *};
use rijke_fmi_export::fmi2::types::*;
use rijke_fmi_export::Layout;
use rijke_fmi_export::Variables;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::PathBuf;
use std::ptr;
use std::sync::Mutex;
use toy_lowpass::LowPassVars;

#[derive(Debug, Clone)]
struct Entry {
    status: fmi2Status,
    category: String,
    msg: String,
}

#[derive(Default)]
struct Recorder {
    entries: Mutex<Vec<Entry>>,
}

impl Recorder {
    fn take(&self) -> Vec<Entry> {
        std::mem::take(&mut *self.entries.lock().unwrap())
    }
    fn contains(&self, needles: &[&str]) -> bool {
        self.entries
            .lock()
            .unwrap()
            .iter()
            .any(|e| needles.iter().all(|n| e.msg.contains(n)))
    }
    fn dump(&self) -> String {
        format!("{:#?}", self.entries.lock().unwrap())
    }
}

unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    fmt: fmi2String,
    arg: *const c_char,
) {
    // SAFETY: env is the &Recorder given at instantiation; strings are NUL-terminated.
    unsafe {
        assert!(!name.is_null() && !category.is_null() && !fmt.is_null());
        assert_eq!(CStr::from_ptr(fmt).to_bytes(), b"%s");
        let rec = &*(env as *const Recorder);
        rec.entries.lock().unwrap().push(Entry {
            status,
            category: CStr::from_ptr(category).to_string_lossy().into_owned(),
            msg: CStr::from_ptr(arg).to_string_lossy().into_owned(),
        });
    }
}

type RecordFn = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);

fn logger() -> fmi2CallbackLogger {
    // SAFETY: see the module comment (x86_64 SysV: the first vararg arrives as 6th argument).
    unsafe { std::mem::transmute::<RecordFn, fmi2CallbackLogger>(record as RecordFn) }
}

/// The cdylib built with this test (cargo writes it to `deps/`; a plain `cargo build` uplifts
/// it to the profile directory): the newest of the two.
fn so_path() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    [deps.to_path_buf(), deps.parent().unwrap().to_path_buf()]
        .iter()
        .map(|d| d.join("libtoy_lowpass.so"))
        .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
        .max()
        .map(|(_, p)| p)
        .unwrap_or_else(|| panic!("libtoy_lowpass.so not found near {}", exe.display()))
}

fn vr(name: &str) -> u32 {
    let layout = Layout::new(LowPassVars::declarations());
    (0..layout.scalars.len() as u32)
        .find(|&v| layout.lookup(v).map(|(d, e)| d.element_name(e)).as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no variable {name}"))
}

fn guid() -> String {
    rijke_fmi_export::fmi2::guid::<toy_lowpass::LowPass>()
}

/// The loaded library and one instance with its recorder.
struct Fmu {
    lib: Library,
    c: fmi2Component,
    rec: Box<Recorder>,
    _cb: Box<fmi2CallbackFunctions>,
}

macro_rules! sym {
    ($lib:expr, $name:literal, $t:ty) => {{
        // SAFETY: the symbol has the FMI 2.0 signature `$t`.
        let s: libloading::Symbol<$t> = unsafe { $lib.get($name.as_bytes()) }.expect($name);
        *s
    }};
}

type FInst = unsafe extern "C" fn(
    fmi2String,
    c_int,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
type FC = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
type FGetR = unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut f64) -> fmi2Status;
type FSetR = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const f64) -> fmi2Status;
type FGetI = unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut c_int) -> fmi2Status;
type FSetI = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const c_int) -> fmi2Status;
type FGetS = unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut fmi2String) -> fmi2Status;
type FSetS =
    unsafe extern "C" fn(fmi2Component, *const u32, usize, *const fmi2String) -> fmi2Status;
type FSetup = unsafe extern "C" fn(fmi2Component, c_int, f64, f64, c_int, f64) -> fmi2Status;
type FStep = unsafe extern "C" fn(fmi2Component, f64, f64, c_int) -> fmi2Status;
type FGetState = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
type FSetState = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
type FSize = unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
type FSer = unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut c_char, usize) -> fmi2Status;
type FDe =
    unsafe extern "C" fn(fmi2Component, *const c_char, usize, *mut fmi2FMUstate) -> fmi2Status;
type FDbg = unsafe extern "C" fn(fmi2Component, c_int, usize, *const fmi2String) -> fmi2Status;
type FStatR = unsafe extern "C" fn(fmi2Component, c_int, *mut f64) -> fmi2Status;
type FStatB = unsafe extern "C" fn(fmi2Component, c_int, *mut c_int) -> fmi2Status;
type FStat = unsafe extern "C" fn(fmi2Component, c_int, *mut fmi2Status) -> fmi2Status;

fn load() -> Library {
    // SAFETY: loading our own cdylib, whose initialisers are trivial.
    unsafe { Library::new(so_path()) }.expect("load libtoy_lowpass.so")
}

fn callbacks(rec: &Recorder) -> Box<fmi2CallbackFunctions> {
    Box::new(fmi2CallbackFunctions {
        logger: Some(logger()),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: rec as *const Recorder as *mut c_void,
    })
}

/// Raw Instantiate call.
fn instantiate_raw(
    lib: &Library,
    name: &str,
    fmu_type: c_int,
    guid: &str,
    res: Option<&str>,
    cb: *const fmi2CallbackFunctions,
) -> fmi2Component {
    let f = sym!(lib, "fmi2Instantiate", FInst);
    let name = CString::new(name).unwrap();
    let guid = CString::new(guid).unwrap();
    let res = res.map(|r| CString::new(r).unwrap());
    // SAFETY: valid C strings and callback struct.
    unsafe {
        f(
            name.as_ptr(),
            fmu_type,
            guid.as_ptr(),
            res.as_ref().map_or(ptr::null(), |r| r.as_ptr()),
            cb,
            fmi2False,
            fmi2True,
        )
    }
}

impl Fmu {
    fn new() -> Fmu {
        Self::with_resources(Some("file:///tmp/toy%20res/resources"))
    }

    fn with_resources(res: Option<&str>) -> Fmu {
        let lib = load();
        let rec = Box::<Recorder>::default();
        let cb = callbacks(&rec);
        let c = instantiate_raw(&lib, "toy", 1, &guid(), res, &*cb);
        assert!(!c.is_null(), "instantiate failed: {}", rec.dump());
        Fmu {
            lib,
            c,
            rec,
            _cb: cb,
        }
    }

    fn call(&self, name: &str) -> fmi2Status {
        let f = match name {
            "enter" => sym!(self.lib, "fmi2EnterInitializationMode", FC),
            "exit" => sym!(self.lib, "fmi2ExitInitializationMode", FC),
            "terminate" => sym!(self.lib, "fmi2Terminate", FC),
            "reset" => sym!(self.lib, "fmi2Reset", FC),
            "cancel" => sym!(self.lib, "fmi2CancelStep", FC),
            _ => panic!("{name}"),
        };
        // SAFETY: live instance.
        unsafe { f(self.c) }
    }

    fn setup(&self, stop: Option<f64>) -> fmi2Status {
        let f = sym!(self.lib, "fmi2SetupExperiment", FSetup);
        // SAFETY: live instance.
        unsafe {
            f(
                self.c,
                0,
                0.0,
                0.0,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        }
    }

    fn init(&self) {
        assert_eq!(self.setup(Some(10.0)), fmi2OK);
        assert_eq!(self.call("enter"), fmi2OK);
        assert_eq!(self.call("exit"), fmi2OK);
    }

    fn get_real(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi2Status> {
        let f = sym!(self.lib, "fmi2GetReal", FGetR);
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: arrays of nvr elements.
        let s = unsafe { f(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == fmi2OK {
            Ok(out)
        } else {
            Err(s)
        }
    }

    fn real(&self, name: &str) -> f64 {
        self.get_real(&[vr(name)]).expect(name)[0]
    }

    fn set_real(&self, vrs: &[u32], v: &[f64]) -> fmi2Status {
        let f = sym!(self.lib, "fmi2SetReal", FSetR);
        // SAFETY: arrays of nvr elements.
        unsafe { f(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }

    fn get_int(&self, vrs: &[u32], sym_name: &str) -> Result<Vec<c_int>, fmi2Status> {
        let f = match sym_name {
            "int" => sym!(self.lib, "fmi2GetInteger", FGetI),
            _ => sym!(self.lib, "fmi2GetBoolean", FGetI),
        };
        let mut out = vec![0; vrs.len()];
        // SAFETY: arrays of nvr elements.
        let s = unsafe { f(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == fmi2OK {
            Ok(out)
        } else {
            Err(s)
        }
    }

    fn set_int(&self, vrs: &[u32], v: &[c_int], sym_name: &str) -> fmi2Status {
        let f = match sym_name {
            "int" => sym!(self.lib, "fmi2SetInteger", FSetI),
            _ => sym!(self.lib, "fmi2SetBoolean", FSetI),
        };
        // SAFETY: arrays of nvr elements.
        unsafe { f(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }

    fn step(&self, t: f64, h: f64) -> fmi2Status {
        let f = sym!(self.lib, "fmi2DoStep", FStep);
        // SAFETY: live instance.
        unsafe { f(self.c, t, h, fmi2False) }
    }

    fn get_state(&self, s: &mut fmi2FMUstate) -> fmi2Status {
        let f = sym!(self.lib, "fmi2GetFMUstate", FGetState);
        // SAFETY: live instance, writable pointer.
        unsafe { f(self.c, s) }
    }

    fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        let f = sym!(self.lib, "fmi2SetFMUstate", FSetState);
        // SAFETY: live instance.
        unsafe { f(self.c, s) }
    }

    fn free_state(&self, s: &mut fmi2FMUstate) -> fmi2Status {
        let f = sym!(self.lib, "fmi2FreeFMUstate", FGetState);
        // SAFETY: live instance, writable pointer.
        unsafe { f(self.c, s) }
    }

    fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let fsize = sym!(self.lib, "fmi2SerializedFMUstateSize", FSize);
        let fser = sym!(self.lib, "fmi2SerializeFMUstate", FSer);
        let mut n = 0usize;
        // SAFETY: live instance and state; buffer of n bytes.
        unsafe {
            assert_eq!(fsize(self.c, s, &mut n), fmi2OK);
            let mut buf = vec![0u8; n];
            assert_eq!(fser(self.c, s, buf.as_mut_ptr().cast(), n), fmi2OK);
            assert_eq!(fser(self.c, s, buf.as_mut_ptr().cast(), n - 1), fmi2Error);
            buf
        }
    }

    fn deserialize(&self, data: &[u8], s: &mut fmi2FMUstate) -> fmi2Status {
        let f = sym!(self.lib, "fmi2DeSerializeFMUstate", FDe);
        // SAFETY: data of len bytes, writable state pointer.
        unsafe { f(self.c, data.as_ptr().cast(), data.len(), s) }
    }

    fn debug_logging(&self, on: bool, cats: &[&str]) -> fmi2Status {
        let f = sym!(self.lib, "fmi2SetDebugLogging", FDbg);
        let cs: Vec<CString> = cats.iter().map(|c| CString::new(*c).unwrap()).collect();
        let ps: Vec<fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: array of n C strings.
        unsafe { f(self.c, on as c_int, ps.len(), ps.as_ptr()) }
    }

    /// Run `n` steps of `h` from `t`, accumulating time as fmpy does; returns (y, steps).
    fn run(&self, t0: f64, h: f64, n: usize) -> (Vec<u64>, f64) {
        let mut t = t0;
        let mut trace = Vec::new();
        for _ in 0..n {
            assert_eq!(self.step(t, h), fmi2OK, "{}", self.rec.dump());
            t += h;
            let v = self.get_real(&[vr("y"), vr("y_gain[2]")]).unwrap();
            trace.extend(v.iter().map(|x| x.to_bits()));
            trace.push(self.get_int(&[vr("steps")], "int").unwrap()[0] as u64);
        }
        (trace, t)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        let f = sym!(
            self.lib,
            "fmi2FreeInstance",
            unsafe extern "C" fn(fmi2Component)
        );
        // SAFETY: live instance, freed once.
        unsafe { f(self.c) };
    }
}

#[test]
fn types_platform_and_version() {
    let lib = load();
    let tp = sym!(
        lib,
        "fmi2GetTypesPlatform",
        unsafe extern "C" fn() -> *const c_char
    );
    let v = sym!(
        lib,
        "fmi2GetVersion",
        unsafe extern "C" fn() -> *const c_char
    );
    // SAFETY: static strings.
    unsafe {
        assert_eq!(CStr::from_ptr(tp()).to_str().unwrap(), "default");
        assert_eq!(CStr::from_ptr(v()).to_str().unwrap(), "2.0");
    }
}

#[test]
fn all_functions_exported() {
    let lib = load();
    for name in [
        "fmi2GetTypesPlatform",
        "fmi2GetVersion",
        "fmi2SetDebugLogging",
        "fmi2Instantiate",
        "fmi2FreeInstance",
        "fmi2SetupExperiment",
        "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode",
        "fmi2Terminate",
        "fmi2Reset",
        "fmi2GetReal",
        "fmi2GetInteger",
        "fmi2GetBoolean",
        "fmi2GetString",
        "fmi2SetReal",
        "fmi2SetInteger",
        "fmi2SetBoolean",
        "fmi2SetString",
        "fmi2GetFMUstate",
        "fmi2SetFMUstate",
        "fmi2FreeFMUstate",
        "fmi2SerializedFMUstateSize",
        "fmi2SerializeFMUstate",
        "fmi2DeSerializeFMUstate",
        "fmi2GetDirectionalDerivative",
        "fmi2SetRealInputDerivatives",
        "fmi2GetRealOutputDerivatives",
        "fmi2DoStep",
        "fmi2CancelStep",
        "fmi2GetStatus",
        "fmi2GetRealStatus",
        "fmi2GetIntegerStatus",
        "fmi2GetBooleanStatus",
        "fmi2GetStringStatus",
    ] {
        // SAFETY: only checks that the symbol exists.
        let s: Result<libloading::Symbol<*const c_void>, _> = unsafe { lib.get(name.as_bytes()) };
        assert!(s.is_ok(), "missing {name}");
    }
}

#[test]
fn full_calling_sequence_matches_exact_solution() {
    let f = Fmu::new();
    assert!(
        f.rec
            .contains(&["resources: Some(\"/tmp/toy res/resources\")"]),
        "{}",
        f.rec.dump()
    );
    assert_eq!(f.set_real(&[vr("tau")], &[0.25]), fmi2OK);
    f.init();
    assert_eq!(f.real("y"), 0.0);
    assert_eq!(f.set_real(&[vr("u")], &[1.0]), fmi2OK);
    let (_, t) = f.run(0.0, 0.01, 100);
    let y = f.real("y");
    let exact = 1.0 - (-t / 0.25f64).exp();
    assert!((y - exact).abs() < 1e-12, "y = {y}, exact {exact}");
    assert_eq!(f.real("y_gain[1]"), y);
    assert_eq!(f.real("y_gain[2]"), 2.0 * y);
    assert_eq!(f.get_int(&[vr("steps")], "int").unwrap(), vec![100]);
    assert_eq!(f.get_int(&[vr("enabled")], "bool").unwrap(), vec![1]);
    // Variable step sizes.
    assert_eq!(f.step(t, 0.5), fmi2OK);
    assert_eq!(f.step(t + 0.5, 0.001), fmi2OK);
    assert_eq!(f.call("terminate"), fmi2OK);
    assert_eq!(f.real("y").to_bits(), f.real("y").to_bits());
    assert_eq!(f.step(t + 0.501, 0.01), fmi2Error);
}

#[test]
fn instantiate_rejects_bad_arguments() {
    let lib = load();
    let rec = Recorder::default();
    let cb = callbacks(&rec);
    let g = guid();
    assert!(instantiate_raw(&lib, "x", 1, "{wrong}", None, &*cb).is_null());
    assert!(rec.contains(&["wrong GUID"]), "{}", rec.dump());
    assert!(instantiate_raw(&lib, "x", 0, &g, None, &*cb).is_null());
    assert!(rec.contains(&["fmuType 0"]), "{}", rec.dump());
    assert!(instantiate_raw(&lib, "", 1, &g, None, &*cb).is_null());
    assert!(instantiate_raw(&lib, "x", 1, &g, None, ptr::null()).is_null());
    let no_logger = fmi2CallbackFunctions {
        logger: None,
        ..*cb
    };
    assert!(instantiate_raw(&lib, "x", 1, &g, None, &no_logger).is_null());
    let c = instantiate_raw(&lib, "x", 1, &g, None, &*cb);
    assert!(!c.is_null());
    let free = sym!(lib, "fmi2FreeInstance", unsafe extern "C" fn(fmi2Component));
    // SAFETY: live instance; NULL is ignored.
    unsafe {
        free(c);
        free(ptr::null_mut());
    }
    for e in rec.take() {
        if e.status == fmi2Error {
            assert_eq!(e.category, "logStatusError");
        }
    }
}

#[test]
fn many_instances_and_threads() {
    let lib = load();
    let rec = Recorder::default();
    let cb = callbacks(&rec);
    let g = guid();
    let free = sym!(lib, "fmi2FreeInstance", unsafe extern "C" fn(fmi2Component));
    for _ in 0..200 {
        let c = instantiate_raw(&lib, "x", 1, &g, None, &*cb);
        assert!(!c.is_null());
        // SAFETY: live instance.
        unsafe { free(c) };
    }
    let handles: Vec<_> = (0..4)
        .map(|i| {
            std::thread::spawn(move || {
                let f = Fmu::new();
                f.init();
                f.set_real(&[vr("u")], &[i as f64]);
                f.run(0.0, 0.01, 50).0
            })
        })
        .collect();
    let traces: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_ne!(traces[1], traces[2]);
}

#[test]
fn illegal_calls_return_error_and_keep_state() {
    let f = Fmu::new();
    f.rec.take();
    assert_eq!(f.step(0.0, 0.1), fmi2Error);
    assert!(f
        .rec
        .contains(&["fmi2DoStep", "illegal call", "Instantiated"]));
    assert_eq!(f.get_real(&[vr("y")]), Err(fmi2Error));
    assert!(f.rec.contains(&["fmi2GetReal", "Instantiated"]));
    assert_eq!(f.call("exit"), fmi2Error);
    assert_eq!(f.call("terminate"), fmi2Error);
    assert_eq!(f.call("cancel"), fmi2Error);
    // Outputs (initial calculated) are not settable in Instantiated.
    assert_eq!(f.set_real(&[vr("y")], &[1.0]), fmi2Error);
    assert!(f
        .rec
        .contains(&["'y'", "cannot be set in state Instantiated"]));
    // Still usable.
    assert_eq!(f.setup(None), fmi2OK);
    assert_eq!(f.call("enter"), fmi2OK);
    assert_eq!(f.setup(None), fmi2Error);
    assert_eq!(f.call("enter"), fmi2Error);
    assert_eq!(f.set_real(&[vr("y0")], &[0.5]), fmi2OK);
    assert_eq!(f.call("exit"), fmi2OK);
    assert_eq!(f.real("y"), 0.5);
    // StepComplete: fixed parameter rejected, tunable and input accepted.
    assert_eq!(f.set_real(&[vr("y0")], &[0.7]), fmi2Error);
    assert!(f.rec.contains(&["'y0'", "StepComplete"]));
    assert_eq!(f.set_real(&[vr("tau"), vr("u")], &[1.0, 2.0]), fmi2OK);
    assert_eq!(f.set_int(&[vr("enabled")], &[0], "bool"), fmi2OK);
    assert_eq!(f.call("enter"), fmi2Error);
    assert_eq!(f.call("cancel"), fmi2Error);
    // Unsupported functions.
    let dd = sym!(
        f.lib,
        "fmi2GetRealOutputDerivatives",
        unsafe extern "C" fn(
            fmi2Component,
            *const u32,
            usize,
            *const c_int,
            *mut f64,
        ) -> fmi2Status
    );
    // SAFETY: live instance; arguments unused.
    assert_eq!(
        unsafe { dd(f.c, ptr::null(), 0, ptr::null(), ptr::null_mut()) },
        fmi2Error
    );
    assert!(f.rec.contains(&["not supported"]));
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    assert_eq!(f.real("y"), 0.5, "disabled filter holds y");
    assert_eq!(f.call("terminate"), fmi2OK);
    assert_eq!(f.set_real(&[vr("u")], &[1.0]), fmi2Error);
    assert_eq!(f.call("terminate"), fmi2Error);
    assert_eq!(f.real("y"), 0.5);
}

#[test]
fn range_checks_reject_without_error_state() {
    let f = Fmu::new();
    f.rec.take();
    assert_eq!(f.set_real(&[vr("tau")], &[-1.0]), fmi2Error);
    assert!(
        f.rec.contains(&["'tau'", "-1", "[1e-6", "1000000"]),
        "{}",
        f.rec.dump()
    );
    assert_eq!(f.set_real(&[vr("u")], &[f64::NAN]), fmi2Error);
    assert_eq!(f.set_real(&[vr("u")], &[f64::INFINITY]), fmi2Error);
    assert_eq!(f.set_real(&[vr("gain[2]")], &[11.0]), fmi2Error);
    // Atomic: the valid first value of a rejected call is not stored either.
    assert_eq!(f.set_real(&[vr("u"), vr("tau")], &[3.0, 0.0]), fmi2Error);
    f.init();
    assert_eq!(f.real("tau"), 0.5);
    assert_eq!(f.real("u"), 0.0);
    // Model-level validation of a tunable in StepComplete: rejected and reverted.
    assert_eq!(f.set_real(&[vr("tau")], &[2e5]), fmi2Error);
    assert!(
        f.rec.contains(&["'tau'", "valid range"]),
        "{}",
        f.rec.dump()
    );
    assert_eq!(f.real("tau"), 0.5);
    assert_eq!(f.set_real(&[vr("tau")], &[0.1]), fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
}

#[test]
fn validate_at_exit_initialization_keeps_init_mode() {
    let f = Fmu::new();
    assert_eq!(f.set_real(&[vr("tau")], &[5e5]), fmi2OK);
    assert_eq!(f.setup(None), fmi2OK);
    assert_eq!(f.call("enter"), fmi2OK);
    assert_eq!(f.call("exit"), fmi2Error);
    assert!(f.rec.contains(&["invalid parameters", "'tau'"]));
    assert_eq!(f.set_real(&[vr("tau")], &[5.0]), fmi2OK);
    assert_eq!(f.call("exit"), fmi2OK);
}

#[test]
fn unknown_vr_wrong_type_null_pointers() {
    let f = Fmu::new();
    f.init();
    f.rec.take();
    assert_eq!(f.get_real(&[999]), Err(fmi2Error));
    assert!(f.rec.contains(&["unknown value reference 999"]));
    assert_eq!(f.set_real(&[999], &[1.0]), fmi2Error);
    assert_eq!(f.get_real(&[vr("steps")]), Err(fmi2Error));
    assert!(f.rec.contains(&["'steps'", "Integer", "not a Real"]));
    assert_eq!(f.get_int(&[vr("y")], "int"), Err(fmi2Error));
    assert_eq!(f.set_int(&[vr("u")], &[1], "int"), fmi2Error);
    let g = sym!(f.lib, "fmi2GetReal", FGetR);
    let s = sym!(f.lib, "fmi2SetReal", FSetR);
    let v = [vr("y")];
    let mut out = [0.0];
    // SAFETY: NULL arrays are what is being tested; nvr = 0 reads nothing.
    unsafe {
        assert_eq!(g(f.c, ptr::null(), 1, out.as_mut_ptr()), fmi2Error);
        assert_eq!(g(f.c, v.as_ptr(), 1, ptr::null_mut()), fmi2Error);
        assert_eq!(s(f.c, v.as_ptr(), 1, ptr::null()), fmi2Error);
        assert_eq!(g(f.c, ptr::null(), 0, ptr::null_mut()), fmi2OK);
        assert_eq!(s(f.c, ptr::null(), 0, ptr::null()), fmi2OK);
        assert_eq!(
            g(ptr::null_mut(), v.as_ptr(), 1, out.as_mut_ptr()),
            fmi2Error
        );
    }
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
}

#[test]
fn strings_roundtrip_and_stay_valid() {
    let f = Fmu::new();
    let set = sym!(f.lib, "fmi2SetString", FSetS);
    let get = sym!(f.lib, "fmi2GetString", FGetS);
    let text = CString::new("50% done, %s %n").unwrap();
    let v = [vr("label")];
    // SAFETY: arrays of one element.
    unsafe {
        assert_eq!(set(f.c, v.as_ptr(), 1, &text.as_ptr()), fmi2OK);
        let null: fmi2String = ptr::null();
        assert_eq!(set(f.c, v.as_ptr(), 1, &null), fmi2Error);
    }
    f.init();
    let mut out: [fmi2String; 2] = [ptr::null(); 2];
    let vv = [vr("label"), vr("label")];
    // SAFETY: arrays of two elements; the strings live until the next GetString.
    unsafe {
        assert_eq!(get(f.c, vv.as_ptr(), 2, out.as_mut_ptr()), fmi2OK);
        assert_eq!(f.real("y"), 0.0); // other calls do not invalidate them
        assert_eq!(CStr::from_ptr(out[0]).to_str().unwrap(), "50% done, %s %n");
        assert_eq!(CStr::from_ptr(out[1]).to_str().unwrap(), "50% done, %s %n");
    }
}

#[test]
fn fmu_state_get_set_continues_bit_identically() {
    let f = Fmu::new();
    f.init();
    f.set_real(&[vr("u")], &[1.0]);
    let (_, t) = f.run(0.0, 0.01, 10);
    let mut s: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), fmi2OK);
    assert!(!s.is_null());
    let (a, ta) = f.run(t, 0.01, 20);
    // Change an input after the snapshot: restoring must bring back u = 1 too.
    f.set_real(&[vr("u")], &[-5.0]);
    assert_eq!(f.set_state(s), fmi2OK);
    assert_eq!(f.real("u"), 1.0);
    let (b, tb) = f.run(t, 0.01, 20);
    assert_eq!(a, b);
    assert_eq!(ta, tb);
    // Overwrite the same state object in place.
    let old = s;
    assert_eq!(f.get_state(&mut s), fmi2OK);
    assert_eq!(s, old);
    // Serialize / deserialize into a new state and into a second instance.
    let blob = f.serialize(s);
    let (c1, _) = f.run(tb, 0.01, 15);
    let mut s2: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.deserialize(&blob, &mut s2), fmi2OK);
    assert_eq!(f.set_state(s2), fmi2OK);
    let (c2, _) = f.run(tb, 0.01, 15);
    assert_eq!(c1, c2);
    let g = Fmu::new();
    let mut s3: fmi2FMUstate = ptr::null_mut();
    assert_eq!(g.deserialize(&blob, &mut s3), fmi2OK);
    assert_eq!(g.set_state(s3), fmi2OK);
    let (c3, _) = g.run(tb, 0.01, 15);
    assert_eq!(c1, c3);
    // A state of another instance is rejected.
    assert_eq!(g.set_state(s), fmi2Error);
    assert_eq!(f.free_state(&mut s), fmi2OK);
    assert!(s.is_null());
    assert_eq!(f.free_state(&mut s), fmi2OK, "freeing NULL is a no-op");
    assert_eq!(f.set_state(old), fmi2Error, "freed state is rejected");
    assert_eq!(f.free_state(&mut s2), fmi2OK);
    assert_eq!(g.free_state(&mut s3), fmi2OK);
}

#[test]
fn fmu_state_restores_calling_sequence_state() {
    let f = Fmu::new();
    let mut s: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), fmi2OK); // in Instantiated
    f.init();
    f.run(0.0, 0.1, 3);
    assert_eq!(f.set_state(s), fmi2OK);
    assert_eq!(f.step(0.3, 0.1), fmi2Error, "back in Instantiated");
    f.init();
    // Leave a state unfreed: FreeInstance releases it.
    let mut leak: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.get_state(&mut leak), fmi2OK);
}

fn fnv1a64(data: &[u8]) -> u64 {
    rijke_fmi_export::core::hash::checksum64(data)
}

#[test]
fn corrupted_truncated_foreign_blobs_rejected() {
    let f = Fmu::new();
    f.init();
    f.run(0.0, 0.01, 5);
    let mut s: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), fmi2OK);
    let blob = f.serialize(s);
    let mut out: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.deserialize(&[], &mut out), fmi2Error);
    for cut in [1, 8, blob.len() / 2, blob.len() - 1] {
        assert_eq!(
            f.deserialize(&blob[..cut], &mut out),
            fmi2Error,
            "cut {cut}"
        );
    }
    for i in [0, 9, 20, blob.len() / 2, blob.len() - 9, blob.len() - 1] {
        let mut b = blob.clone();
        b[i] ^= 0x40;
        assert_eq!(f.deserialize(&b, &mut out), fmi2Error, "flip {i}");
    }
    assert!(f.rec.contains(&["checksum"]));
    // Another FMU's GUID with a correct checksum.
    let mut b = blob.clone();
    b[17] = if b[17] == b'a' { b'b' } else { b'a' }; // inside the GUID
    let n = b.len();
    let sum = fnv1a64(&b[..n - 8]);
    b[n - 8..].copy_from_slice(&sum.to_le_bytes());
    assert_eq!(f.deserialize(&b, &mut out), fmi2Error);
    assert!(f.rec.contains(&["another FMU"]), "{}", f.rec.dump());
    // Trailing garbage with a correct checksum.
    let mut b = blob[..n - 8].to_vec();
    b.push(0);
    let sum = fnv1a64(&b);
    b.extend_from_slice(&sum.to_le_bytes());
    assert_eq!(f.deserialize(&b, &mut out), fmi2Error);
    assert!(out.is_null());
    assert_eq!(f.deserialize(&blob, &mut out), fmi2OK);
    assert_eq!(f.free_state(&mut out), fmi2OK);
    assert_eq!(f.free_state(&mut s), fmi2OK);
}

#[test]
fn reset_returns_to_instantiated_with_start_values() {
    let f = Fmu::new();
    assert_eq!(f.set_real(&[vr("y0")], &[0.3]), fmi2OK);
    f.init();
    f.set_real(&[vr("u")], &[1.0]);
    f.run(0.0, 0.1, 5);
    assert_eq!(f.call("reset"), fmi2OK);
    assert_eq!(f.get_real(&[vr("y")]), Err(fmi2Error), "Instantiated again");
    f.init();
    assert_eq!(f.real("y0"), 0.0);
    assert_eq!(f.real("u"), 0.0);
    assert_eq!(f.real("y"), 0.0);
    assert_eq!(f.get_int(&[vr("steps")], "int").unwrap(), vec![0]);
    assert_eq!(f.step(0.0, 0.1), fmi2OK, "time restarts at 0");
}

#[test]
fn model_error_enters_error_state() {
    let f = Fmu::new();
    f.init();
    assert_eq!(f.set_real(&[vr("u")], &[1e13]), fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2Error);
    assert!(f.rec.contains(&["'u'", "[-1e12, 1e12]"]));
    assert_eq!(f.get_real(&[vr("y")]), Err(fmi2Error));
    assert!(f.rec.contains(&["fmi2GetReal", "state Error"]));
    assert_eq!(f.set_real(&[vr("u")], &[0.0]), fmi2Error);
    let mut s: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), fmi2Error);
    assert_eq!(f.call("reset"), fmi2OK);
    f.init();
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
}

#[test]
fn do_step_time_checks() {
    let f = Fmu::new();
    assert_eq!(f.setup(Some(0.05)), fmi2OK);
    assert_eq!(f.call("enter"), fmi2OK);
    assert_eq!(f.call("exit"), fmi2OK);
    assert_eq!(f.step(0.0, 0.0), fmi2Error);
    assert_eq!(f.step(0.0, -0.01), fmi2Error);
    assert_eq!(f.step(0.0, f64::NAN), fmi2Error);
    assert_eq!(f.step(0.001, 0.01), fmi2Error);
    assert!(f.rec.contains(&["differs from the FMU time"]));
    assert_eq!(f.step(0.0, 0.01), fmi2OK);
    // fmpy-style jitter is accepted.
    assert_eq!(f.step(0.009999999999999998, 0.01), fmi2OK);
    assert_eq!(f.step(0.02, 0.04), fmi2Error);
    assert!(f.rec.contains(&["past the stop time"]));
    assert_eq!(f.step(0.02, 0.03), fmi2OK);
    assert_eq!(f.step(0.05, 0.01), fmi2Error);
}

#[test]
fn discard_goes_to_step_failed() {
    let f = Fmu::new();
    assert_eq!(f.set_real(&[vr("max_step")], &[0.05]), fmi2OK);
    f.init();
    let stat_r = sym!(f.lib, "fmi2GetRealStatus", FStatR);
    let stat_b = sym!(f.lib, "fmi2GetBooleanStatus", FStatB);
    let stat = sym!(f.lib, "fmi2GetStatus", FStat);
    assert_eq!(f.step(0.0, 0.05), fmi2OK);
    assert_eq!(f.step(0.05, 0.1), fmi2Discard);
    assert!(f.rec.contains(&["max_step"]));
    assert!(f
        .rec
        .take()
        .iter()
        .any(|e| e.status == fmi2Discard && e.category == "logStatusDiscard"));
    assert_eq!(f.step(0.05, 0.01), fmi2Error, "StepFailed");
    let mut t = 0.0;
    let mut b = 7;
    let mut st = fmi2OK;
    // SAFETY: writable out pointers.
    unsafe {
        assert_eq!(stat_r(f.c, 2, &mut t), fmi2OK);
        assert_eq!(stat_b(f.c, 3, &mut b), fmi2OK);
        assert_eq!(stat_r(f.c, 0, &mut t), fmi2Discard);
        assert_eq!(stat(f.c, 0, &mut st), fmi2Discard);
        assert_eq!(stat_r(f.c, 2, ptr::null_mut()), fmi2Error);
    }
    assert_eq!(t, 0.05);
    assert_eq!(b, fmi2False);
    assert!(f.get_real(&[vr("y")]).is_ok());
    assert_eq!(f.call("terminate"), fmi2OK);
}

#[test]
fn logging_categories() {
    let f = Fmu::new();
    f.rec.take();
    assert_eq!(f.debug_logging(true, &["noSuchCategory"]), fmi2Error);
    assert!(f.rec.contains(&["unknown log category 'noSuchCategory'"]));
    // All off: events are silent, errors still reported.
    assert_eq!(f.debug_logging(false, &[]), fmi2OK);
    f.rec.take();
    f.init();
    assert!(f.rec.take().is_empty());
    assert_eq!(f.step(1.0, 0.1), fmi2Error);
    let e = f.rec.take();
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].category, "logStatusError");
    // Enable only the model's category.
    assert_eq!(f.debug_logging(true, &["logModel"]), fmi2OK);
    assert_eq!(f.set_real(&[vr("tau")], &[0.2]), fmi2OK);
    let e = f.rec.take();
    assert!(e.iter().all(|x| x.category == "logModel"), "{e:?}");
    assert!(e.iter().any(|x| x.msg.contains("tau = 0.2")));
    // logAll enables everything.
    assert_eq!(f.debug_logging(true, &["logAll"]), fmi2OK);
    assert_eq!(f.call("terminate"), fmi2OK);
    assert!(f.rec.contains(&["fmi2Terminate"]));
}
