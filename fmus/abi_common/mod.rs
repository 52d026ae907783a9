//! Shared C-ABI harness of the reliability tests of both FMU crates (included with
//! `#[path = "../../abi_common/mod.rs"]` from their `tests/`): loads an FMU's `.so` with libloading and calls it exactly as
//! a master does. Every FMI function is declared returning `c_int` (not the Rust enum), so
//! that an out-of-range status would be observed instead of being undefined behaviour.
//!
//! Logger: a variadic callback cannot be defined in stable Rust; the recorder takes the 5
//! fixed parameters plus one `const char*`, which on x86_64 SysV receives the first vararg
//! (the layer always calls `logger(env, name, status, category, "%s", msg)`). x86_64 Linux
//! only, as the toy FMU's ABI tests.
#![allow(dead_code)]

use libloading::Library;
use rijke_fmi_export::fmi2::types::*;
use rijke_fmi_export::Layout;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::ptr;
use std::sync::{Mutex, OnceLock};

pub const OK: c_int = 0;
pub const WARNING: c_int = 1;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const FATAL: c_int = 4;

pub fn status_name(s: c_int) -> &'static str {
    match s {
        0 => "fmi2OK",
        1 => "fmi2Warning",
        2 => "fmi2Discard",
        3 => "fmi2Error",
        4 => "fmi2Fatal",
        5 => "fmi2Pending",
        _ => "INVALID",
    }
}

#[derive(Debug, Clone)]
pub struct Entry {
    pub status: c_int,
    pub category: String,
    pub msg: String,
}

#[derive(Default)]
pub struct Recorder {
    pub entries: Mutex<Vec<Entry>>,
}

impl Recorder {
    pub fn take(&self) -> Vec<Entry> {
        std::mem::take(&mut *self.entries.lock().unwrap())
    }
    pub fn clear(&self) {
        self.entries.lock().unwrap().clear();
    }
    /// Some entry contains all `needles`.
    pub fn contains(&self, needles: &[&str]) -> bool {
        self.entries
            .lock()
            .unwrap()
            .iter()
            .any(|e| needles.iter().all(|n| e.msg.contains(n)))
    }
    pub fn dump(&self) -> String {
        let e = self.entries.lock().unwrap();
        let n = e.len();
        format!("{:#?}", &e[n.saturating_sub(8)..])
    }
    pub fn errors(&self) -> Vec<String> {
        self.entries
            .lock()
            .unwrap()
            .iter()
            .filter(|e| e.status >= ERROR)
            .map(|e| e.msg.clone())
            .collect()
    }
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
    c_int,
    fmi2String,
    fmi2String,
    *const c_char,
);

pub fn logger() -> fmi2CallbackLogger {
    // SAFETY: see the module comment (x86_64 SysV: the first vararg arrives as 6th argument;
    // fmi2Status is a C enum passed as int).
    unsafe { std::mem::transmute::<RecordFn, fmi2CallbackLogger>(record as RecordFn) }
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
pub type FC = unsafe extern "C" fn(fmi2Component) -> c_int;
pub type FGetR = unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut f64) -> c_int;
pub type FSetR = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const f64) -> c_int;
pub type FGetI = unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut c_int) -> c_int;
pub type FSetI = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const c_int) -> c_int;
pub type FGetS = unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut fmi2String) -> c_int;
pub type FSetS = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const fmi2String) -> c_int;
pub type FSetup = unsafe extern "C" fn(fmi2Component, c_int, f64, f64, c_int, f64) -> c_int;
pub type FStep = unsafe extern "C" fn(fmi2Component, f64, f64, c_int) -> c_int;
pub type FGetState = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> c_int;
pub type FSetState = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> c_int;
pub type FSize = unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> c_int;
pub type FSer = unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut c_char, usize) -> c_int;
pub type FDe =
    unsafe extern "C" fn(fmi2Component, *const c_char, usize, *mut fmi2FMUstate) -> c_int;
pub type FDbg = unsafe extern "C" fn(fmi2Component, c_int, usize, *const fmi2String) -> c_int;
pub type FStatR = unsafe extern "C" fn(fmi2Component, c_int, *mut f64) -> c_int;
pub type FStatI = unsafe extern "C" fn(fmi2Component, c_int, *mut c_int) -> c_int;
pub type FStatS = unsafe extern "C" fn(fmi2Component, c_int, *mut fmi2String) -> c_int;
pub type FDirDer = unsafe extern "C" fn(
    fmi2Component,
    *const u32,
    usize,
    *const u32,
    usize,
    *const f64,
    *mut f64,
) -> c_int;
pub type FInDer =
    unsafe extern "C" fn(fmi2Component, *const u32, usize, *const c_int, *const f64) -> c_int;
pub type FFree = unsafe extern "C" fn(fmi2Component);
pub type FStr = unsafe extern "C" fn() -> *const c_char;

/// All FMI 2.0 CS functions of one loaded library.
#[derive(Clone, Copy)]
pub struct Api {
    pub types_platform: FStr,
    pub version: FStr,
    pub set_debug_logging: FDbg,
    pub instantiate: FInst,
    pub free_instance: FFree,
    pub setup_experiment: FSetup,
    pub enter_init: FC,
    pub exit_init: FC,
    pub terminate: FC,
    pub reset: FC,
    pub get_real: FGetR,
    pub get_integer: FGetI,
    pub get_boolean: FGetI,
    pub get_string: FGetS,
    pub set_real: FSetR,
    pub set_integer: FSetI,
    pub set_boolean: FSetI,
    pub set_string: FSetS,
    pub get_fmu_state: FGetState,
    pub set_fmu_state: FSetState,
    pub free_fmu_state: FGetState,
    pub serialized_size: FSize,
    pub serialize: FSer,
    pub deserialize: FDe,
    pub get_directional_derivative: FDirDer,
    pub set_real_input_derivatives: FInDer,
    pub get_real_output_derivatives: FInDer,
    pub do_step: FStep,
    pub cancel_step: FC,
    pub get_status: FStatI,
    pub get_real_status: FStatR,
    pub get_integer_status: FStatI,
    pub get_boolean_status: FStatI,
    pub get_string_status: FStatS,
}

macro_rules! sym {
    ($lib:expr, $name:literal) => {{
        // SAFETY: the symbol has the FMI 2.0 signature of the field it is stored in.
        let s: libloading::Symbol<_> = unsafe { $lib.get($name.as_bytes()) }.expect($name);
        *s
    }};
}

impl Api {
    fn load(lib: &Library) -> Api {
        Api {
            types_platform: sym!(lib, "fmi2GetTypesPlatform"),
            version: sym!(lib, "fmi2GetVersion"),
            set_debug_logging: sym!(lib, "fmi2SetDebugLogging"),
            instantiate: sym!(lib, "fmi2Instantiate"),
            free_instance: sym!(lib, "fmi2FreeInstance"),
            setup_experiment: sym!(lib, "fmi2SetupExperiment"),
            enter_init: sym!(lib, "fmi2EnterInitializationMode"),
            exit_init: sym!(lib, "fmi2ExitInitializationMode"),
            terminate: sym!(lib, "fmi2Terminate"),
            reset: sym!(lib, "fmi2Reset"),
            get_real: sym!(lib, "fmi2GetReal"),
            get_integer: sym!(lib, "fmi2GetInteger"),
            get_boolean: sym!(lib, "fmi2GetBoolean"),
            get_string: sym!(lib, "fmi2GetString"),
            set_real: sym!(lib, "fmi2SetReal"),
            set_integer: sym!(lib, "fmi2SetInteger"),
            set_boolean: sym!(lib, "fmi2SetBoolean"),
            set_string: sym!(lib, "fmi2SetString"),
            get_fmu_state: sym!(lib, "fmi2GetFMUstate"),
            set_fmu_state: sym!(lib, "fmi2SetFMUstate"),
            free_fmu_state: sym!(lib, "fmi2FreeFMUstate"),
            serialized_size: sym!(lib, "fmi2SerializedFMUstateSize"),
            serialize: sym!(lib, "fmi2SerializeFMUstate"),
            deserialize: sym!(lib, "fmi2DeSerializeFMUstate"),
            get_directional_derivative: sym!(lib, "fmi2GetDirectionalDerivative"),
            set_real_input_derivatives: sym!(lib, "fmi2SetRealInputDerivatives"),
            get_real_output_derivatives: sym!(lib, "fmi2GetRealOutputDerivatives"),
            do_step: sym!(lib, "fmi2DoStep"),
            cancel_step: sym!(lib, "fmi2CancelStep"),
            get_status: sym!(lib, "fmi2GetStatus"),
            get_real_status: sym!(lib, "fmi2GetRealStatus"),
            get_integer_status: sym!(lib, "fmi2GetIntegerStatus"),
            get_boolean_status: sym!(lib, "fmi2GetBooleanStatus"),
            get_string_status: sym!(lib, "fmi2GetStringStatus"),
        }
    }
}

/// Directory of the test executable's profile (`target/<profile>`).
pub fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.parent().unwrap().parent().unwrap().to_path_buf()
}

/// `lib<name>.so` built with this test (cargo writes it to `deps/`; a plain `cargo build`
/// uplifts it to the profile directory): the newest of the two.
pub fn so_path(name: &str) -> Option<PathBuf> {
    let prof = profile_dir();
    [prof.join("deps"), prof.clone()]
        .iter()
        .map(|d| d.join(format!("lib{name}.so")))
        .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
        .max()
        .map(|(_, p)| p)
}

/// The `.so` of the crate whose tests run. Cargo does not build the `cdylib` of a
/// cdylib-only crate for its integration tests, so it is built (once per process, same
/// target directory and profile) with `cargo build -p $CARGO_PKG_NAME`.
pub fn own_so(lib: &str) -> PathBuf {
    static P: OnceLock<PathBuf> = OnceLock::new();
    P.get_or_init(|| build_other(env!("CARGO_PKG_NAME"), lib))
        .clone()
}

/// Builds another FMU crate of the workspace into this test's target directory (same
/// profile) and returns its `.so`.
pub fn build_other(package: &str, lib: &str) -> PathBuf {
    let prof = profile_dir();
    let release = prof.file_name().is_some_and(|n| n == "release");
    let target = prof.parent().unwrap();
    let mut cmd = std::process::Command::new(env!("CARGO"));
    cmd.args(["build", "-p", package])
        .env("CARGO_TARGET_DIR", target)
        .current_dir(env!("CARGO_MANIFEST_DIR"));
    if release {
        cmd.arg("--release");
    }
    let st = cmd.status().expect("run cargo build");
    assert!(st.success(), "cargo build -p {package} failed");
    let p = prof.join(format!("lib{lib}.so"));
    assert!(p.exists(), "{} missing", p.display());
    p
}

/// Load a library once per process (never unloaded: the FMUs are linked `-z nodelete`).
pub fn api_of(path: &Path) -> Api {
    static LIBS: OnceLock<Mutex<Vec<(PathBuf, &'static Library)>>> = OnceLock::new();
    let libs = LIBS.get_or_init(Default::default);
    let mut l = libs.lock().unwrap();
    if let Some((_, lib)) = l.iter().find(|(p, _)| p == path) {
        return Api::load(lib);
    }
    // SAFETY: loading our own cdylib, whose initialisers are trivial.
    let lib: &'static Library = Box::leak(Box::new(
        unsafe { Library::new(path) }.expect("load FMU library"),
    ));
    l.push((path.to_path_buf(), lib));
    Api::load(lib)
}

/// Value reference of `name` (e.g. `"p_mic[3]"`) in a layout.
pub fn vr_in(layout: &Layout, name: &str) -> u32 {
    (0..layout.scalars.len() as u32)
        .find(|&v| layout.lookup(v).map(|(d, e)| d.element_name(e)).as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no variable {name}"))
}

/// `file://` URI of a directory.
pub fn file_uri(dir: &Path) -> String {
    format!("file://{}", dir.display()).replace(' ', "%20")
}

/// One instance with its recorder.
pub struct Fmu {
    pub api: Api,
    pub c: fmi2Component,
    pub rec: Box<Recorder>,
    pub cb: Box<fmi2CallbackFunctions>,
}

// The instance is used by one thread at a time (moved, never shared).
unsafe impl Send for Fmu {}

pub fn callbacks(rec: &Recorder) -> Box<fmi2CallbackFunctions> {
    Box::new(fmi2CallbackFunctions {
        logger: Some(logger()),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: rec as *const Recorder as *mut c_void,
    })
}

/// Raw Instantiate; returns the component (maybe NULL) and the recorder.
pub fn instantiate_raw(
    api: &Api,
    guid: &str,
    res: Option<&str>,
    logging_on: bool,
) -> (fmi2Component, Box<Recorder>, Box<fmi2CallbackFunctions>) {
    let rec = Box::<Recorder>::default();
    let cb = callbacks(&rec);
    let name = CString::new("inst").unwrap();
    let guid = CString::new(guid).unwrap();
    let res = res.map(|r| CString::new(r).unwrap());
    // SAFETY: valid C strings and callback struct.
    let c = unsafe {
        (api.instantiate)(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            res.as_ref().map_or(ptr::null(), |r| r.as_ptr()),
            &*cb,
            fmi2False,
            logging_on as c_int,
        )
    };
    (c, rec, cb)
}

impl Fmu {
    pub fn new(api: Api, guid: &str, res: Option<&str>) -> Fmu {
        let (c, rec, cb) = instantiate_raw(&api, guid, res, true);
        assert!(!c.is_null(), "instantiate failed: {}", rec.dump());
        Fmu { api, c, rec, cb }
    }
    pub fn enter(&self) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        unsafe { (self.api.enter_init)(self.c) }
    }
    pub fn exit(&self) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        unsafe { (self.api.exit_init)(self.c) }
    }
    pub fn terminate(&self) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        unsafe { (self.api.terminate)(self.c) }
    }
    pub fn reset(&self) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        unsafe { (self.api.reset)(self.c) }
    }
    pub fn setup(&self, start: f64, stop: Option<f64>) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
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
        assert_eq!(self.setup(0.0, None), OK, "{}", self.rec.dump());
        assert_eq!(self.enter(), OK, "{}", self.rec.dump());
        assert_eq!(self.exit(), OK, "{}", self.rec.dump());
    }
    pub fn step(&self, t: f64, h: f64) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        unsafe { (self.api.do_step)(self.c, t, h, fmi2False) }
    }
    pub fn get_real(&self, vrs: &[u32]) -> Result<Vec<f64>, c_int> {
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        let s = unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == OK {
            Ok(out)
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

    pub fn set_real(&self, vrs: &[u32], v: &[f64]) -> c_int {
        assert_eq!(vrs.len(), v.len());
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        unsafe { (self.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }
    pub fn get_integer(&self, vrs: &[u32]) -> Result<Vec<c_int>, c_int> {
        let mut out = vec![0; vrs.len()];
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        let s =
            unsafe { (self.api.get_integer)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    pub fn set_integer(&self, vrs: &[u32], v: &[c_int]) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        unsafe { (self.api.set_integer)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }
    pub fn set_boolean(&self, vrs: &[u32], v: &[c_int]) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        unsafe { (self.api.set_boolean)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }
    pub fn get_state(&self, s: &mut fmi2FMUstate) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        unsafe { (self.api.get_fmu_state)(self.c, s) }
    }
    pub fn set_state(&self, s: fmi2FMUstate) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        unsafe { (self.api.set_fmu_state)(self.c, s) }
    }
    pub fn free_state(&self, s: &mut fmi2FMUstate) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        unsafe { (self.api.free_fmu_state)(self.c, s) }
    }
    /// Serialize a state (asserts OK).
    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: `self.c` is a live instance; the pointers are valid for the lengths passed.
        unsafe {
            assert_eq!(
                (self.api.serialized_size)(self.c, s, &mut n),
                OK,
                "{}",
                self.rec.dump()
            );
            let mut buf = vec![0u8; n];
            assert_eq!(
                (self.api.serialize)(self.c, s, buf.as_mut_ptr().cast(), n),
                OK
            );
            buf
        }
    }
    pub fn deserialize(&self, data: &[u8], s: &mut fmi2FMUstate) -> c_int {
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        unsafe { (self.api.deserialize)(self.c, data.as_ptr().cast(), data.len(), s) }
    }
    /// A serialized snapshot of the current state (get, serialize, free).
    pub fn snapshot_bytes(&self) -> Vec<u8> {
        let mut s: fmi2FMUstate = ptr::null_mut();
        assert_eq!(self.get_state(&mut s), OK, "{}", self.rec.dump());
        let b = self.serialize(s);
        assert_eq!(self.free_state(&mut s), OK);
        b
    }
    pub fn last_successful_time(&self) -> Result<f64, c_int> {
        let mut t = f64::NAN;
        // SAFETY: `self.c` is a live instance of `self.api`; the pointers are valid for the lengths passed.
        let s = unsafe { (self.api.get_real_status)(self.c, 2, &mut t) };
        if s == OK {
            Ok(t)
        } else {
            Err(s)
        }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: live instance, freed once.
        unsafe { (self.api.free_instance)(self.c) };
    }
}

/// Resident set size in pages (/proc/self/statm, second field).
pub fn rss_pages() -> usize {
    let s = std::fs::read_to_string("/proc/self/statm").unwrap();
    s.split_whitespace().nth(1).unwrap().parse().unwrap()
}

extern "C" {
    /// glibc: return free heap memory to the system (so that RSS measures live memory, not
    /// the allocator's retained free lists).
    fn malloc_trim(pad: usize) -> c_int;
}

/// Resident set size in pages after `malloc_trim(0)`.
pub fn rss_pages_trimmed() -> usize {
    // SAFETY: plain glibc call without pointers.
    unsafe { malloc_trim(0) };
    rss_pages()
}

pub fn page_size() -> usize {
    4096
}

/// Deterministic pseudo-random generator (xorshift64*), for the bounded fuzz tests.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    pub fn chance(&mut self, p: f64) -> bool {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 * 1.0 < p
    }
    pub fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len() as u64) as usize]
    }
    /// A "nasty" real: NaN, infinities, huge, tiny, negative, zero, plausible values.
    pub fn real(&mut self) -> f64 {
        match self.below(12) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => f64::MAX,
            4 => -1e300,
            5 => 0.0,
            6 => -0.0,
            7 => f64::MIN_POSITIVE,
            8 => (self.next() as i64) as f64 * 1e-15,
            9 => (self.below(2_000_000) as f64 - 1e6) * 1e-3,
            10 => f64::from_bits(self.next()),
            _ => self.below(1000) as f64 * 0.01,
        }
    }
}
