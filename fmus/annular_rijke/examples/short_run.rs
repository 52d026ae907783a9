//! A short closed loop (plant + controller, 100 steps of 1/8192 s) through the C ABI of both
//! built FMU libraries, for valgrind / LeakSanitizer (issue 6, item 5).
//!
//! ```sh
//! export CARGO_TARGET_DIR=/work/target-rel
//! cargo build --release -p annular-rijke-fmu -p modal-lqg-fmu
//! cargo build --release -p annular-rijke-fmu --example short_run
//! $CARGO_TARGET_DIR/release/examples/short_run --write-design /tmp/rijke-res   # design.json
//! valgrind --leak-check=full --error-exitcode=1 \
//!     $CARGO_TARGET_DIR/release/examples/short_run /tmp/rijke-res
//! ```
//!
//! Also exercises FMU state get/serialize/deserialize/set/free, Reset, an illegal call and
//! a rejected SetReal, and leaves one FMU state for FreeInstance to free.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use libloading::Library;
use rijke_fmi_export::fmi2::types::*;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::PathBuf;
use std::ptr;

unsafe extern "C" fn log(
    _env: fmi2ComponentEnvironment,
    name: fmi2String,
    status: c_int,
    _category: fmi2String,
    _fmt: fmi2String,
    msg: *const c_char,
) {
    // SAFETY: NUL-terminated strings from the FMU (the message is the "%s" argument).
    unsafe {
        if status >= 3 && std::env::var_os("SHORT_RUN_QUIET").is_none() {
            eprintln!(
                "[{}] {}",
                CStr::from_ptr(name).to_string_lossy(),
                CStr::from_ptr(msg).to_string_lossy()
            );
        }
    }
}

type LogFn = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    c_int,
    fmi2String,
    fmi2String,
    *const c_char,
);

struct Fmu<'a> {
    c: fmi2Component,
    lib: &'a Library,
}

macro_rules! f {
    ($fmu:expr, $name:literal, $t:ty) => {{
        // SAFETY: FMI 2.0 signature `$t`.
        #[allow(unused_unsafe)]
        let s: libloading::Symbol<$t> = unsafe { $fmu.lib.get($name.as_bytes()) }.expect($name);
        *s
    }};
}

type FC = unsafe extern "C" fn(fmi2Component) -> c_int;
type FR = unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut f64) -> c_int;
type FW = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const f64) -> c_int;

impl<'a> Fmu<'a> {
    fn new(lib: &'a Library, guid: &str, res: Option<String>) -> Fmu<'a> {
        let cb = fmi2CallbackFunctions {
            // SAFETY: x86_64 SysV, the first vararg arrives as the 6th argument.
            logger: Some(unsafe { std::mem::transmute::<LogFn, fmi2CallbackLogger>(log as LogFn) }),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::null_mut::<c_void>(),
        };
        let name = CString::new("short_run").unwrap();
        let guid = CString::new(guid).unwrap();
        let res = res.map(|r| CString::new(r).unwrap());
        type FI = unsafe extern "C" fn(
            fmi2String,
            c_int,
            fmi2String,
            fmi2String,
            *const fmi2CallbackFunctions,
            fmi2Boolean,
            fmi2Boolean,
        ) -> fmi2Component;
        let tmp = Fmu {
            c: ptr::null_mut(),
            lib,
        };
        let inst = f!(tmp, "fmi2Instantiate", FI);
        // dropping it calls FreeInstance(NULL): a no-op
        drop(tmp);
        // SAFETY: valid strings and callbacks.
        let c = unsafe {
            inst(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                res.as_ref().map_or(ptr::null(), |r| r.as_ptr()),
                &cb,
                0,
                1,
            )
        };
        assert!(!c.is_null(), "instantiate failed");
        Fmu { c, lib }
    }
    fn call(&self, name: &str) -> c_int {
        let g = match name {
            "enter" => f!(self, "fmi2EnterInitializationMode", FC),
            "exit" => f!(self, "fmi2ExitInitializationMode", FC),
            "terminate" => f!(self, "fmi2Terminate", FC),
            "reset" => f!(self, "fmi2Reset", FC),
            _ => unreachable!(),
        };
        // SAFETY: live instance.
        unsafe { g(self.c) }
    }
    fn init(&self) {
        type FS = unsafe extern "C" fn(fmi2Component, c_int, f64, f64, c_int, f64) -> c_int;
        // SAFETY: live instance.
        assert_eq!(
            unsafe { f!(self, "fmi2SetupExperiment", FS)(self.c, 0, 0.0, 0.0, 1, 1.0) },
            0
        );
        assert_eq!(self.call("enter"), 0);
        assert_eq!(self.call("exit"), 0);
    }
    fn get(&self, vrs: &[u32]) -> Vec<f64> {
        let mut v = vec![0.0; vrs.len()];
        // SAFETY: arrays of nvr elements.
        assert_eq!(
            unsafe { f!(self, "fmi2GetReal", FR)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) },
            0
        );
        v
    }
    fn set(&self, vrs: &[u32], v: &[f64]) -> c_int {
        // SAFETY: arrays of nvr elements.
        unsafe { f!(self, "fmi2SetReal", FW)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }
    fn step(&self, t: f64, h: f64) -> c_int {
        type F = unsafe extern "C" fn(fmi2Component, f64, f64, c_int) -> c_int;
        // SAFETY: live instance.
        unsafe { f!(self, "fmi2DoStep", F)(self.c, t, h, 0) }
    }
    /// get, serialize, deserialize, set, free; one state left live when `leave` is set.
    fn state_round_trip(&self, leave: bool) {
        type G = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> c_int;
        type S = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> c_int;
        type Z = unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> c_int;
        type W = unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut c_char, usize) -> c_int;
        type D =
            unsafe extern "C" fn(fmi2Component, *const c_char, usize, *mut fmi2FMUstate) -> c_int;
        let mut s: fmi2FMUstate = ptr::null_mut();
        let mut d: fmi2FMUstate = ptr::null_mut();
        let mut n = 0usize;
        // SAFETY: live instance, valid pointers and sizes.
        unsafe {
            assert_eq!(f!(self, "fmi2GetFMUstate", G)(self.c, &mut s), 0);
            assert_eq!(
                f!(self, "fmi2SerializedFMUstateSize", Z)(self.c, s, &mut n),
                0
            );
            let mut buf = vec![0u8; n];
            assert_eq!(
                f!(self, "fmi2SerializeFMUstate", W)(self.c, s, buf.as_mut_ptr().cast(), n),
                0
            );
            assert_eq!(
                f!(self, "fmi2DeSerializeFMUstate", D)(self.c, buf.as_ptr().cast(), n, &mut d),
                0
            );
            assert_eq!(f!(self, "fmi2SetFMUstate", S)(self.c, d), 0);
            buf[n / 2] ^= 1;
            let mut bad: fmi2FMUstate = ptr::null_mut();
            assert_eq!(
                f!(self, "fmi2DeSerializeFMUstate", D)(self.c, buf.as_ptr().cast(), n, &mut bad),
                3
            );
            assert_eq!(f!(self, "fmi2FreeFMUstate", G)(self.c, &mut d), 0);
            if !leave {
                assert_eq!(f!(self, "fmi2FreeFMUstate", G)(self.c, &mut s), 0);
            }
        }
    }
}

impl Drop for Fmu<'_> {
    fn drop(&mut self) {
        type F = unsafe extern "C" fn(fmi2Component);
        // SAFETY: live instance, freed once.
        unsafe { f!(self, "fmi2FreeInstance", F)(self.c) };
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let prof: PathBuf = std::env::current_exe()
        .unwrap()
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .into();
    if args.get(1).map(String::as_str) == Some("--write-design") {
        let dir = PathBuf::from(args.get(2).expect("--write-design DIR"));
        std::fs::create_dir_all(&dir).unwrap();
        let d = rijke_model::control::design::design(&rijke_model::rig::RigParams::hot()).unwrap();
        std::fs::write(dir.join("design.json"), serde_json::to_vec(&d).unwrap()).unwrap();
        println!("wrote {}", dir.join("design.json").display());
        return;
    }
    let res = PathBuf::from(
        args.get(1)
            .expect("usage: short_run RESOURCES_DIR | --write-design DIR"),
    );
    // SAFETY: our own cdylibs (linked -z nodelete).
    let (plib, clib) = unsafe {
        (
            Library::new(prof.join("libAnnularRijke.so")).expect("libAnnularRijke.so"),
            Library::new(prof.join("libModalLQG.so")).expect("libModalLQG.so"),
        )
    };
    let plant = Fmu::new(
        &plib,
        &rijke_fmi_export::fmi2::guid::<rijke_fmu_models::plant::AnnularRijke>(),
        None,
    );
    let ctl = Fmu::new(
        &clib,
        &rijke_fmi_export::fmi2::guid::<rijke_fmu_models::controller::ModalLqg>(),
        Some(format!(
            "file://{}",
            std::fs::canonicalize(&res).unwrap().display()
        )),
    );
    // an illegal call and a rejected set (error paths allocate messages)
    std::env::set_var("SHORT_RUN_QUIET", "1");
    assert_eq!(plant.step(0.0, 1.0 / 8192.0), 3);
    assert_eq!(plant.set(&[0], &[f64::NAN]), 3);
    std::env::remove_var("SHORT_RUN_QUIET");
    plant.init();
    ctl.init();
    // plant: p_mic[1..12] are vrs 6..18, v_act[1..6] vrs 0..6; controller: p_mic 0..12, v_act 12..18
    let p_vrs: Vec<u32> = (6..18).collect();
    let v_plant: Vec<u32> = (0..6).collect();
    let c_in: Vec<u32> = (0..12).collect();
    let c_out: Vec<u32> = (12..18).collect();
    let h = 1.0 / 8192.0;
    let mut t = 0.0;
    let mut last = 0.0;
    for k in 0..100 {
        let p = plant.get(&p_vrs);
        let v = ctl.get(&c_out);
        assert_eq!(ctl.set(&c_in, &p), 0);
        assert_eq!(plant.set(&v_plant, &v), 0);
        assert_eq!(plant.step(t, h), 0);
        assert_eq!(ctl.step(t, h), 0);
        t += h;
        if k == 50 {
            plant.state_round_trip(false);
            ctl.state_round_trip(true);
        }
        last = p[0];
    }
    assert!(last.is_finite());
    assert_eq!(plant.call("terminate"), 0);
    assert_eq!(ctl.call("terminate"), 0);
    assert_eq!(ctl.call("reset"), 0);
    plant.state_round_trip(true); // left live: FreeInstance frees it
    println!("closed loop: 100 steps, p_mic[1] = {last:.6} Pa at t = {t:.6} s");
}
