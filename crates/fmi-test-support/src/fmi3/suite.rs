//! The FMI 3.0 reliability suite, shared by the three FMUs: each FMU crate describes its
//! model in a [`Subject`] and calls one function of this module per test.
//!
//! What the FMI 3.0 face promises (see `rijke_fmi_export::fmi3`): value reference 0 is the
//! independent `time`, declaration k has k + 1; states Instantiated, InitializationMode,
//! StepMode, Terminated; every call returning fmi3Error enters Terminated, from where Reset,
//! the FMU-state functions and the getters work; a discarded step leaves the instance as it
//! was; functions of other interfaces return fmi3Error with a log message.

use super::*;
use crate::blob;
use crate::fmi2;
use rijke_fmi_export::{Causality, VarKind, Variability};
use std::path::PathBuf;
use std::sync::OnceLock;

/// Another FMU of the workspace, for foreign FMU states.
pub struct Foreign {
    pub so: PathBuf,
    pub token: String,
    pub guid: String,
    /// The FMI 3.0 resource path (a directory) and the FMI 2.0 location (a file URI).
    pub resources: Option<PathBuf>,
    pub layout: &'static Layout,
}

/// One FMU under test.
pub struct Subject {
    /// The model identifier (library name).
    pub name: &'static str,
    pub so: PathBuf,
    /// FMI 3.0 instantiation token and FMI 2.0 GUID.
    pub token: String,
    pub guid: String,
    pub layout: &'static Layout,
    /// The unpacked `resources/` directory, if the model needs one.
    pub resources: Option<PathBuf>,
    /// Communication step of the runs.
    pub h: f64,
    /// Float64 inputs set before every step (declaration names), and their values at step k
    /// (all elements, in order).
    pub inputs: &'static [&'static str],
    pub input: fn(usize) -> Vec<f64>,
    /// Float64 outputs compared bit for bit (declaration names).
    pub outputs: &'static [&'static str],
    /// Another FMU whose states this one must reject.
    pub foreign: Option<Foreign>,
    /// Steps of the reference run (the runs after recovery use a prefix).
    pub reference_steps: usize,
    reference: OnceLock<Vec<u64>>,
}

/// The FMI 3.0 resource path of a directory: absolute, with a trailing separator.
pub fn resource_path(dir: &Path) -> String {
    let abs = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    format!("{}/", abs.display())
}

impl Subject {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: &'static str,
        so: PathBuf,
        token: String,
        guid: String,
        layout: &'static Layout,
        resources: Option<PathBuf>,
        h: f64,
        inputs: &'static [&'static str],
        input: fn(usize) -> Vec<f64>,
        outputs: &'static [&'static str],
    ) -> Self {
        Subject {
            name,
            so,
            token,
            guid,
            layout,
            resources,
            h,
            inputs,
            input,
            outputs,
            foreign: None,
            reference_steps: 20,
            reference: OnceLock::new(),
        }
    }

    pub fn with_foreign(mut self, f: Foreign) -> Self {
        self.foreign = Some(f);
        self
    }

    pub fn api(&self) -> Api {
        api_of(&self.so)
    }
    pub fn api2(&self) -> fmi2::Api {
        fmi2::api_of(&self.so)
    }
    pub fn res3(&self) -> Option<String> {
        self.resources.as_deref().map(resource_path)
    }
    pub fn res2(&self) -> Option<String> {
        self.resources.as_deref().map(file_uri)
    }
    /// A fresh FMI 3.0 instance.
    pub fn fmu(&self) -> Fmu {
        Fmu::new(self.api(), &self.token, self.res3().as_deref(), self.layout)
    }
    /// A fresh FMI 2.0 instance of the same binary.
    pub fn fmu2(&self) -> fmi2::Fmu {
        fmi2::Fmu::new(self.api2(), &self.guid, self.res2().as_deref())
    }
    pub fn vr(&self, name: &str) -> u32 {
        vr_of(self.layout, name)
    }
    pub fn input_vrs(&self) -> Vec<u32> {
        self.inputs.iter().map(|n| self.vr(n)).collect()
    }
    pub fn output_vrs(&self) -> Vec<u32> {
        self.outputs.iter().map(|n| self.vr(n)).collect()
    }
    /// The FMI 2.0 value references (scalar indices) of the same inputs or outputs.
    pub fn scalars(&self, names: &[&str]) -> Vec<u32> {
        names
            .iter()
            .flat_map(|n| {
                let d = self.layout.decls.iter().position(|d| d.name == *n).unwrap();
                let first = self.layout.first[d];
                first..first + self.layout.decls[d].len()
            })
            .collect()
    }
    fn n_out(&self) -> usize {
        n_values(self.layout, &self.output_vrs())
    }
    /// `n` steps from `t0` (step index from `k0`) with the reference input.
    pub fn run(&self, f: &Fmu, t0: f64, k0: usize, n: usize) -> (Vec<u64>, f64) {
        f.run_bits(
            &self.input_vrs(),
            self.input,
            &self.output_vrs(),
            (t0, self.h),
            k0,
            n,
        )
    }
    /// The output bits of a clean run of `n` steps (n <= reference_steps).
    pub fn reference(&self, n: usize) -> Vec<u64> {
        let r = self.reference.get_or_init(|| {
            let f = self.fmu();
            f.init();
            self.run(&f, 0.0, 0, self.reference_steps).0
        });
        r[..n * self.n_out()].to_vec()
    }
    /// After Reset (asserted here): init and 3 steps, bit-identical to a clean run.
    pub fn check_recovery(&self, f: &Fmu, what: &str) {
        assert_eq!(f.reset(), OK, "{what}: Reset: {}", f.rec.dump());
        f.init();
        assert_eq!(
            self.run(f, 0.0, 0, 3).0,
            self.reference(3),
            "{what}: run after Reset differs from a clean run"
        );
    }
}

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

// ---------------------------------------------------------------------------------------
// Exports and instantiation.

/// Every function of `fmi3Functions.h` is exported; GetVersion; Model Exchange and
/// Scheduled Execution instantiation return NULL with a message.
pub fn exports(s: &Subject) {
    let lib = crate::build::library(&s.so);
    assert_eq!(rijke_fmi_sys::fmi3::Functions::SYMBOLS.len(), 75);
    for name in rijke_fmi_sys::fmi3::Functions::SYMBOLS {
        // SAFETY: only checks that the symbol exists.
        let sym = unsafe { lib.get::<*const c_void>(name.as_bytes()) };
        assert!(sym.is_ok(), "{}: missing {name}", s.name);
    }
    let a = s.api();
    // SAFETY: a static string.
    let v = unsafe { CStr::from_ptr((a.get_version)()) };
    assert_eq!(v.to_str().unwrap(), "3.0");
    let rec = Recorder::default();
    let env = &rec as *const Recorder as *mut c_void;
    let name = CString::new("x").unwrap();
    let tok = CString::new(s.token.clone()).unwrap();
    // SAFETY: valid strings and callbacks; the environment is `rec`.
    unsafe {
        let me = (a.instantiate_model_exchange)(
            name.as_ptr(),
            tok.as_ptr(),
            ptr::null(),
            false,
            true,
            env,
            Some(record),
        );
        assert!(me.is_null());
        let se = (a.instantiate_scheduled_execution)(
            name.as_ptr(),
            tok.as_ptr(),
            ptr::null(),
            false,
            true,
            env,
            Some(record),
            None,
            None,
            None,
        );
        assert!(se.is_null());
        // Without a logger: NULL, silently.
        let me = (a.instantiate_model_exchange)(
            name.as_ptr(),
            tok.as_ptr(),
            ptr::null(),
            false,
            true,
            env,
            None,
        );
        assert!(me.is_null());
    }
    for f in [
        "fmi3InstantiateModelExchange",
        "fmi3InstantiateScheduledExecution",
    ] {
        assert!(rec.contains(&[f, "not supported"]), "{f}: {}", rec.dump());
    }
}

/// fmi3InstantiateCoSimulation with bad arguments: NULL and a message, never a crash; a
/// NULL logger is legal (the instance works silently).
pub fn instantiate_arguments(s: &Subject) {
    let a = s.api();
    let res = s.res3();
    let base = InstantiateArgs::new(&s.token, res.as_deref());
    let cases: Vec<(&str, InstantiateArgs, &str)> = vec![
        (
            "NULL name",
            InstantiateArgs {
                name: None,
                ..base.clone()
            },
            "instanceName",
        ),
        (
            "empty name",
            InstantiateArgs {
                name: Some(""),
                ..base.clone()
            },
            "instanceName",
        ),
        (
            "wrong token",
            InstantiateArgs {
                token: Some("{wrong}"),
                ..base.clone()
            },
            "wrong instantiationToken",
        ),
        (
            "NULL token",
            InstantiateArgs {
                token: None,
                ..base.clone()
            },
            "wrong instantiationToken",
        ),
        (
            "FMI 2.0 GUID as token",
            InstantiateArgs {
                token: Some(&s.guid),
                ..base.clone()
            },
            "wrong instantiationToken",
        ),
        (
            "eventModeUsed",
            InstantiateArgs {
                event_mode_used: true,
                ..base.clone()
            },
            "eventModeUsed",
        ),
        (
            "required intermediate variables",
            InstantiateArgs {
                required_intermediate: &[1, 2],
                ..base.clone()
            },
            "intermediate",
        ),
    ];
    for (what, args, needle) in cases {
        let rec = Recorder::default();
        let c = instantiate_with(&a, &args, &rec);
        assert!(c.is_null(), "{what}: must return NULL");
        assert!(
            rec.contains(&["fmi3InstantiateCoSimulation", needle]),
            "{what}: {}",
            rec.dump()
        );
        assert!(rec.take().iter().all(|e| e.status == ERROR));
        // the same without a logger: NULL, no crash
        let c = instantiate_with(
            &a,
            &InstantiateArgs {
                with_logger: false,
                ..args
            },
            &rec,
        );
        assert!(c.is_null(), "{what} (no logger): must return NULL");
    }
    // earlyReturnAllowed is accepted (the FMU never returns early).
    let rec = Box::<Recorder>::default();
    let c = instantiate_with(
        &a,
        &InstantiateArgs {
            early_return_allowed: true,
            ..base.clone()
        },
        &rec,
    );
    assert!(!c.is_null(), "{}", rec.dump());
    let f = Fmu {
        api: a,
        c,
        rec,
        layout: s.layout,
    };
    f.init();
    assert_eq!(s.run(&f, 0.0, 0, 3).0, s.reference(3));
    drop(f);
    // No logger: works, and errors are silent.
    let rec = Box::<Recorder>::default();
    let c = instantiate_with(
        &a,
        &InstantiateArgs {
            with_logger: false,
            ..base.clone()
        },
        &rec,
    );
    assert!(!c.is_null());
    let f = Fmu {
        api: a,
        c,
        rec,
        layout: s.layout,
    };
    assert_eq!(f.step(0.0, s.h), ERROR);
    assert!(f.rec.take().is_empty());
    assert_eq!(f.reset(), OK);
    f.init();
    assert_eq!(s.run(&f, 0.0, 0, 3).0, s.reference(3));
    // loggingOn = false: events are silent, errors are still reported.
    let (c, rec) = instantiate_raw(&a, &s.token, res.as_deref(), false);
    assert!(!c.is_null());
    let f = Fmu {
        api: a,
        c,
        rec,
        layout: s.layout,
    };
    f.init();
    assert!(f.rec.take().iter().all(|e| e.status != OK));
    assert_eq!(f.exit(), ERROR);
    assert!(f
        .rec
        .contains(&["fmi3ExitInitializationMode", "illegal call"]));
    // FreeInstance(NULL) is a no-op.
    // SAFETY: NULL is allowed.
    unsafe { (a.free_instance)(ptr::null_mut()) };
}

// ---------------------------------------------------------------------------------------
// The misuse matrix.

/// The states of the FMI 3.0 calling sequence that this face can be in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum St {
    Instantiated,
    InitializationMode,
    StepMode,
    Terminated,
}

pub const STATES: [St; 4] = [
    St::Instantiated,
    St::InitializationMode,
    St::StepMode,
    St::Terminated,
];

/// Drive a just instantiated or reset instance to `st`; returns the FMU time.
pub fn drive(s: &Subject, f: &Fmu, st: St) -> f64 {
    match st {
        St::Instantiated => 0.0,
        St::InitializationMode => {
            assert_eq!(f.enter(), OK, "{}", f.rec.dump());
            0.0
        }
        St::StepMode => {
            f.init();
            s.run(f, 0.0, 0, 1);
            s.h
        }
        St::Terminated => {
            f.init();
            s.run(f, 0.0, 0, 1);
            assert_eq!(f.terminate(), OK);
            s.h
        }
    }
}

/// Functions that this face does not support: fmi3Error in every state.
const UNSUPPORTED: &[&str] = &[
    "fmi3EnterEventMode",
    "fmi3GetClock",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3ActivateModelPartition",
];

/// Whether `func` is legal in `st` (the face's calling-sequence rules); `None`: not
/// supported at all.
pub fn legal(func: &str, st: St) -> Option<bool> {
    use St::*;
    if UNSUPPORTED.contains(&func) {
        return None;
    }
    Some(match func {
        "fmi3GetVersion" | "fmi3SetDebugLogging" | "fmi3FreeInstance" | "fmi3Reset" => true,
        "fmi3GetFMUState" | "fmi3SetFMUState" | "fmi3FreeFMUState" => true,
        "fmi3SerializedFMUStateSize" | "fmi3SerializeFMUState" | "fmi3DeserializeFMUState" => true,
        "fmi3EnterInitializationMode" => st == Instantiated,
        "fmi3ExitInitializationMode" => st == InitializationMode,
        "fmi3Terminate" | "fmi3DoStep" => st == StepMode,
        f if f.starts_with("fmi3Get") => true,
        f if f.starts_with("fmi3Set") => st != Terminated,
        _ => panic!("no rule for {func}"),
    })
}

/// Call `func` with valid arguments at FMU time `t`; `saved` is a live FMU state of this
/// instance (taken in Instantiated), `blob` a valid serialized state. Returns the status
/// (OK for void functions and a non-NULL GetVersion).
pub fn call_valid(
    s: &Subject,
    f: &Fmu,
    func: &str,
    t: f64,
    saved: &mut fmi3FMUState,
    blob: &[u8],
) -> c_int {
    let a = &f.api;
    let c = f.c;
    let vin = s.vr(s.inputs[0]);
    let n_in = len_of(s.layout, vin);
    let x_in = vec![0.0f64; n_in];
    let time = [0u32];
    let mut x = [0.0f64; 4];
    let mut u64s = [0u64; 4];
    let mut q = [fmi3IntervalQualifier::fmi3IntervalNotYetKnown; 4];
    let mut b = [0u8; 4];
    let mut n = 0usize;
    let vr0 = [vin];
    // Zero-length typed buffers: the call only passes the state check.
    macro_rules! get0 {
        ($f:ident, $t:ty) => {{
            let mut out: [$t; 1] = [Default::default()];
            (a.$f)(c, time.as_ptr(), 0, out.as_mut_ptr(), 0)
        }};
    }
    macro_rules! set0 {
        ($f:ident, $t:ty) => {{
            let v: [$t; 1] = [Default::default()];
            (a.$f)(c, time.as_ptr(), 0, v.as_ptr(), 0)
        }};
    }
    // SAFETY: valid arguments for each function (arrays hold at least the lengths passed);
    // `c` is live.
    unsafe {
        match func {
            "fmi3GetVersion" => (!(a.get_version)().is_null()) as c_int - 1,
            "fmi3SetDebugLogging" => (a.set_debug_logging)(c, true, 0, ptr::null()),
            "fmi3FreeInstance" => {
                (a.free_instance)(c);
                OK
            }
            "fmi3EnterInitializationMode" => {
                (a.enter_initialization_mode)(c, false, 0.0, 0.0, false, 0.0)
            }
            "fmi3ExitInitializationMode" => (a.exit_initialization_mode)(c),
            "fmi3EnterEventMode" => (a.enter_event_mode)(c),
            "fmi3Terminate" => (a.terminate)(c),
            "fmi3Reset" => (a.reset)(c),
            "fmi3GetFloat32" => get0!(get_float32, f32),
            "fmi3GetFloat64" => (a.get_float64)(c, time.as_ptr(), 1, x.as_mut_ptr(), 1),
            "fmi3GetInt8" => get0!(get_int8, i8),
            "fmi3GetUInt8" => get0!(get_uint8, u8),
            "fmi3GetInt16" => get0!(get_int16, i16),
            "fmi3GetUInt16" => get0!(get_uint16, u16),
            "fmi3GetInt32" => get0!(get_int32, i32),
            "fmi3GetUInt32" => get0!(get_uint32, u32),
            "fmi3GetInt64" => get0!(get_int64, i64),
            "fmi3GetUInt64" => get0!(get_uint64, u64),
            "fmi3GetBoolean" => get0!(get_boolean, u8),
            "fmi3GetString" => {
                let mut out: [fmi3String; 1] = [ptr::null()];
                (a.get_string)(c, time.as_ptr(), 0, out.as_mut_ptr(), 0)
            }
            "fmi3GetBinary" => {
                let mut sizes = [0usize; 1];
                let mut out: [fmi3Binary; 1] = [ptr::null()];
                (a.get_binary)(c, time.as_ptr(), 0, sizes.as_mut_ptr(), out.as_mut_ptr(), 0)
            }
            "fmi3GetClock" => (a.get_clock)(c, vr0.as_ptr(), 1, b.as_mut_ptr()),
            "fmi3SetFloat32" => set0!(set_float32, f32),
            "fmi3SetFloat64" => (a.set_float64)(c, vr0.as_ptr(), 1, x_in.as_ptr(), n_in),
            "fmi3SetInt8" => set0!(set_int8, i8),
            "fmi3SetUInt8" => set0!(set_uint8, u8),
            "fmi3SetInt16" => set0!(set_int16, i16),
            "fmi3SetUInt16" => set0!(set_uint16, u16),
            "fmi3SetInt32" => set0!(set_int32, i32),
            "fmi3SetUInt32" => set0!(set_uint32, u32),
            "fmi3SetInt64" => set0!(set_int64, i64),
            "fmi3SetUInt64" => set0!(set_uint64, u64),
            "fmi3SetBoolean" => set0!(set_boolean, bool),
            "fmi3SetString" => {
                let v: [fmi3String; 1] = [ptr::null()];
                (a.set_string)(c, time.as_ptr(), 0, v.as_ptr(), 0)
            }
            "fmi3SetBinary" => {
                let sizes = [0usize; 1];
                let v: [fmi3Binary; 1] = [ptr::null()];
                (a.set_binary)(c, time.as_ptr(), 0, sizes.as_ptr(), v.as_ptr(), 0)
            }
            "fmi3SetClock" => (a.set_clock)(c, vr0.as_ptr(), 1, [true].as_ptr()),
            "fmi3GetNumberOfVariableDependencies" => {
                (a.get_number_of_variable_dependencies)(c, vin, &mut n)
            }
            "fmi3GetVariableDependencies" => {
                let mut e1 = [0usize; 4];
                let mut ind = [0u32; 4];
                let mut e2 = [0usize; 4];
                let mut k = [fmi3DependencyKind::fmi3Dependent; 4];
                (a.get_variable_dependencies)(
                    c,
                    vin,
                    e1.as_mut_ptr(),
                    ind.as_mut_ptr(),
                    e2.as_mut_ptr(),
                    k.as_mut_ptr(),
                    0,
                )
            }
            "fmi3GetFMUState" => {
                let mut st: fmi3FMUState = ptr::null_mut();
                let r = (a.get_fmu_state)(c, &mut st);
                if r == OK {
                    assert_eq!((a.free_fmu_state)(c, &mut st), OK);
                }
                r
            }
            "fmi3SetFMUState" => (a.set_fmu_state)(c, *saved),
            "fmi3FreeFMUState" => (a.free_fmu_state)(c, saved),
            "fmi3SerializedFMUStateSize" => (a.serialized_fmu_state_size)(c, *saved, &mut n),
            "fmi3SerializeFMUState" => {
                let mut buf = vec![0u8; blob.len() + 64];
                (a.serialize_fmu_state)(c, *saved, buf.as_mut_ptr(), buf.len())
            }
            "fmi3DeserializeFMUState" => {
                let mut st: fmi3FMUState = ptr::null_mut();
                let r = (a.deserialize_fmu_state)(c, blob.as_ptr(), blob.len(), &mut st);
                if r == OK {
                    assert_eq!((a.free_fmu_state)(c, &mut st), OK);
                }
                r
            }
            "fmi3GetDirectionalDerivative" | "fmi3GetAdjointDerivative" => {
                let g = if func == "fmi3GetDirectionalDerivative" {
                    a.get_directional_derivative
                } else {
                    a.get_adjoint_derivative
                };
                let out = [s.vr(s.outputs[0])];
                let seed = [1.0f64];
                g(
                    c,
                    out.as_ptr(),
                    1,
                    vr0.as_ptr(),
                    1,
                    seed.as_ptr(),
                    1,
                    x.as_mut_ptr(),
                    1,
                )
            }
            "fmi3EnterConfigurationMode" => (a.enter_configuration_mode)(c),
            "fmi3ExitConfigurationMode" => (a.exit_configuration_mode)(c),
            "fmi3GetIntervalDecimal" => {
                (a.get_interval_decimal)(c, vr0.as_ptr(), 1, x.as_mut_ptr(), q.as_mut_ptr())
            }
            "fmi3GetIntervalFraction" => {
                let mut r2 = [0u64; 4];
                (a.get_interval_fraction)(
                    c,
                    vr0.as_ptr(),
                    1,
                    u64s.as_mut_ptr(),
                    r2.as_mut_ptr(),
                    q.as_mut_ptr(),
                )
            }
            "fmi3GetShiftDecimal" => (a.get_shift_decimal)(c, vr0.as_ptr(), 1, x.as_mut_ptr()),
            "fmi3GetShiftFraction" => {
                let mut r2 = [0u64; 4];
                (a.get_shift_fraction)(c, vr0.as_ptr(), 1, u64s.as_mut_ptr(), r2.as_mut_ptr())
            }
            "fmi3SetIntervalDecimal" => {
                (a.set_interval_decimal)(c, vr0.as_ptr(), 1, [1.0].as_ptr())
            }
            "fmi3SetIntervalFraction" => {
                (a.set_interval_fraction)(c, vr0.as_ptr(), 1, [1].as_ptr(), [10].as_ptr())
            }
            "fmi3SetShiftDecimal" => (a.set_shift_decimal)(c, vr0.as_ptr(), 1, [1.0].as_ptr()),
            "fmi3SetShiftFraction" => {
                (a.set_shift_fraction)(c, vr0.as_ptr(), 1, [1].as_ptr(), [10].as_ptr())
            }
            "fmi3EvaluateDiscreteStates" => (a.evaluate_discrete_states)(c),
            "fmi3UpdateDiscreteStates" => {
                let mut o = [0u8; 5];
                let p = o.as_mut_ptr();
                (a.update_discrete_states)(
                    c,
                    p,
                    p.add(1),
                    p.add(2),
                    p.add(3),
                    p.add(4),
                    x.as_mut_ptr(),
                )
            }
            "fmi3EnterContinuousTimeMode" => (a.enter_continuous_time_mode)(c),
            "fmi3CompletedIntegratorStep" => {
                let mut o = [0u8; 2];
                let p = o.as_mut_ptr();
                (a.completed_integrator_step)(c, true, p, p.add(1))
            }
            "fmi3SetTime" => (a.set_time)(c, t),
            "fmi3SetContinuousStates" => (a.set_continuous_states)(c, x.as_ptr(), 0),
            "fmi3GetContinuousStateDerivatives" => {
                (a.get_continuous_state_derivatives)(c, x.as_mut_ptr(), 0)
            }
            "fmi3GetEventIndicators" => (a.get_event_indicators)(c, x.as_mut_ptr(), 0),
            "fmi3GetContinuousStates" => (a.get_continuous_states)(c, x.as_mut_ptr(), 0),
            "fmi3GetNominalsOfContinuousStates" => {
                (a.get_nominals_of_continuous_states)(c, x.as_mut_ptr(), 0)
            }
            "fmi3GetNumberOfEventIndicators" => (a.get_number_of_event_indicators)(c, &mut n),
            "fmi3GetNumberOfContinuousStates" => (a.get_number_of_continuous_states)(c, &mut n),
            "fmi3EnterStepMode" => (a.enter_step_mode)(c),
            "fmi3GetOutputDerivatives" => {
                let out = [s.vr(s.outputs[0])];
                let k = len_of(s.layout, out[0]);
                let orders = vec![1i32; k];
                let mut d = vec![0.0; k];
                (a.get_output_derivatives)(c, out.as_ptr(), 1, orders.as_ptr(), d.as_mut_ptr(), k)
            }
            "fmi3DoStep" => {
                let mut o = [0u8; 3];
                let p = o.as_mut_ptr();
                (a.do_step)(c, t, s.h, false, p, p.add(1), p.add(2), x.as_mut_ptr())
            }
            "fmi3ActivateModelPartition" => (a.activate_model_partition)(c, 0, t),
            _ => panic!("no call for {func}"),
        }
    }
}

/// The instance functions of the matrix: every symbol but the three Instantiate functions.
pub fn matrix_functions() -> Vec<&'static str> {
    rijke_fmi_sys::fmi3::Functions::SYMBOLS
        .iter()
        .copied()
        .filter(|f| !f.starts_with("fmi3Instantiate"))
        .collect()
}

/// Where the instance of the matrix is: its state and FMU time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct At(St, f64);

/// Bring the matrix's instance from `cur` to `st` with as few plant builds as possible
/// (only a way into StepMode from elsewhere initializes the model); returns the new place.
fn ensure(s: &Subject, f: &Fmu, cur: At, st: St) -> At {
    match (cur.0, st) {
        (a, b) if a == b => cur,
        (St::StepMode, St::Terminated) => {
            assert_eq!(f.terminate(), OK, "{}", f.rec.dump());
            At(St::Terminated, cur.1)
        }
        _ => {
            assert_eq!(f.reset(), OK, "{}", f.rec.dump());
            let t = drive(s, f, st);
            At(st, t)
        }
    }
}

/// Every function in every reachable state: legal calls succeed, illegal and unsupported
/// ones return fmi3Error with a log naming the function and the state, and enter
/// Terminated; after each of those, Reset gives a run bit-identical to a clean one.
/// Returns the table.
pub fn misuse_matrix(s: &Subject) -> Vec<String> {
    let funcs = matrix_functions();
    assert_eq!(funcs.len(), 72);
    let blob = s.fmu().snapshot_bytes();
    let mut table = Vec::new();
    let mut f = s.fmu();
    // `saved`: a live FMU state of the instance, taken in Instantiated.
    let mut saved: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut saved), OK);
    let mut cur = At(St::Instantiated, 0.0);
    for st in STATES {
        for &func in &funcs {
            if saved.is_null() {
                assert_eq!(f.reset(), OK);
                assert_eq!(f.get_state(&mut saved), OK);
                cur = At(St::Instantiated, 0.0);
            }
            cur = ensure(s, &f, cur, st);
            let t = cur.1;
            f.rec.clear();
            let r = call_valid(s, &f, func, t, &mut saved, &blob);
            let log = f.rec.take();
            let state_name = format!("{st:?}");
            let expect = legal(func, st);
            match expect {
                Some(true) => {
                    assert_eq!(r, OK, "{func} in {st:?} is legal: {log:#?}");
                    assert!(
                        log.iter().all(|e| e.status < ERROR),
                        "{func} in {st:?}: {log:#?}"
                    );
                }
                Some(false) => {
                    assert_eq!(r, ERROR, "{func} in {st:?} must be fmi3Error");
                    assert!(
                        log.iter().any(|e| e.status == ERROR
                            && e.msg.contains(func)
                            && e.msg
                                .contains(&format!("illegal call in state {state_name}"))),
                        "{func} in {st:?}: no log naming function and state: {log:#?}"
                    );
                }
                None => {
                    assert_eq!(r, ERROR, "{func} (unsupported) in {st:?} must be fmi3Error");
                    assert!(
                        log.iter().any(|e| e.status == ERROR
                            && e.msg.contains(func)
                            && e.msg.contains("not supported")
                            && e.msg.contains(&format!("in state {state_name}"))),
                        "{func} (unsupported) in {st:?}: no log naming function and state: {log:#?}"
                    );
                }
            }
            let first = log
                .iter()
                .find(|e| e.status >= ERROR)
                .map(|e| e.msg.clone());
            table.push(format!(
                "| {st:?} | {func} | {} | {} | {} |",
                match expect {
                    Some(true) => "legal",
                    Some(false) => "illegal",
                    None => "unsupported",
                },
                status_name(r),
                first
                    .unwrap_or_default()
                    .chars()
                    .take(90)
                    .collect::<String>()
            ));
            if r == ERROR {
                assert_terminated(&f, &format!("{func} in {st:?}"));
                s.check_recovery(&f, &format!("{func} in {st:?}"));
                cur = At(St::StepMode, 3.0 * s.h);
                continue;
            }
            // where the legal call left the instance
            cur = match func {
                "fmi3FreeInstance" => {
                    f.c = ptr::null_mut(); // freed (with its FMU states)
                    f = s.fmu();
                    saved = ptr::null_mut();
                    At(St::Instantiated, 0.0)
                }
                "fmi3Reset" | "fmi3SetFMUState" => At(St::Instantiated, 0.0),
                "fmi3EnterInitializationMode" => At(St::InitializationMode, 0.0),
                "fmi3ExitInitializationMode" => At(St::StepMode, 0.0),
                "fmi3Terminate" => At(St::Terminated, t),
                "fmi3DoStep" => At(St::StepMode, t + s.h),
                _ => cur,
            };
        }
        s.check_recovery(&f, &format!("after matrix row {st:?}"));
        cur = At(St::StepMode, 3.0 * s.h);
    }
    let _ = cur;
    assert_eq!(f.free_state(&mut saved), OK);
    // SetFMUState leaves Terminated (after an error) for the saved state.
    assert_eq!(f.reset(), OK);
    f.init();
    let (_, t) = s.run(&f, 0.0, 0, 2);
    let mut good: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut good), OK);
    let (cont, _) = s.run(&f, t, 2, 3);
    assert_eq!(f.exit(), ERROR);
    assert_terminated(&f, "ExitInitializationMode in StepMode");
    assert_eq!(f.set_state(good), OK, "{}", f.rec.dump());
    assert_eq!(s.run(&f, t, 2, 3).0, cont, "SetFMUState after an error");
    assert_eq!(f.free_state(&mut good), OK);
    table
}

// ---------------------------------------------------------------------------------------
// NULL pointers, bad value references, bad values.

/// NULL instance for every instance function, NULL arrays and NULL out pointers.
pub fn null_pointers(s: &Subject) {
    let a = s.api();
    let blob = s.fmu().snapshot_bytes();
    // NULL instance: Error, no crash (there is no instance to log to).
    let null = Fmu {
        api: a,
        c: ptr::null_mut(),
        rec: Box::default(),
        layout: s.layout,
    };
    for func in matrix_functions() {
        if matches!(func, "fmi3GetVersion" | "fmi3FreeInstance") {
            continue;
        }
        let mut saved: fmi3FMUState = ptr::null_mut();
        let r = call_valid(s, &null, func, 0.0, &mut saved, &blob);
        assert_eq!(r, ERROR, "{func}(NULL instance)");
    }
    drop(null);
    let f = s.fmu();
    f.init();
    let (_, t) = s.run(&f, 0.0, 0, 2);
    let vout = s.vr(s.outputs[0]);
    let n_out = len_of(s.layout, vout);
    let v = [vout];
    let x = vec![0.0; n_out];
    let mut st: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    type Case<'a> = (&'a str, &'a str, Box<dyn Fn(&Fmu) -> c_int + 'a>);
    let cases: Vec<Case> = vec![
        (
            "GetFloat64 NULL valueReferences",
            "fmi3GetFloat64",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_float64)(f.c, ptr::null(), 1, x.clone().as_mut_ptr(), n_out) }
            }),
        ),
        (
            "GetFloat64 NULL values",
            "fmi3GetFloat64",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_float64)(f.c, v.as_ptr(), 1, ptr::null_mut(), n_out) }
            }),
        ),
        (
            "SetFloat64 NULL values",
            "fmi3SetFloat64",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_float64)(f.c, v.as_ptr(), 1, ptr::null(), n_out) }
            }),
        ),
        (
            "SetFloat64 NULL valueReferences",
            "fmi3SetFloat64",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_float64)(f.c, ptr::null(), 1, x.as_ptr(), n_out) }
            }),
        ),
        (
            "GetInt32 NULL values",
            "fmi3GetInt32",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_int32)(f.c, v.as_ptr(), 1, ptr::null_mut(), 1) }
            }),
        ),
        (
            "SetInt32 NULL values",
            "fmi3SetInt32",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_int32)(f.c, v.as_ptr(), 1, ptr::null(), 1) }
            }),
        ),
        (
            "GetBoolean NULL values",
            "fmi3GetBoolean",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_boolean)(f.c, v.as_ptr(), 1, ptr::null_mut(), 1) }
            }),
        ),
        (
            "SetBoolean NULL values",
            "fmi3SetBoolean",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_boolean)(f.c, v.as_ptr(), 1, ptr::null(), 1) }
            }),
        ),
        (
            "GetString NULL values",
            "fmi3GetString",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_string)(f.c, v.as_ptr(), 1, ptr::null_mut(), 1) }
            }),
        ),
        (
            "SetString NULL values",
            "fmi3SetString",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_string)(f.c, v.as_ptr(), 1, ptr::null(), 1) }
            }),
        ),
        (
            "SetString NULL string",
            "fmi3SetString",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    let p: [fmi3String; 1] = [ptr::null()];
                    (f.api.set_string)(f.c, v.as_ptr(), 1, p.as_ptr(), 1)
                }
            }),
        ),
        (
            "GetFloat32 NULL values",
            "fmi3GetFloat32",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_float32)(f.c, v.as_ptr(), 1, ptr::null_mut(), 1) }
            }),
        ),
        (
            "GetBinary NULL values",
            "fmi3GetBinary",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    (f.api.get_binary)(f.c, v.as_ptr(), 1, ptr::null_mut(), ptr::null_mut(), 1)
                }
            }),
        ),
        (
            "SetBinary NULL values",
            "fmi3SetBinary",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_binary)(f.c, v.as_ptr(), 1, ptr::null(), ptr::null(), 1) }
            }),
        ),
        (
            "SetDebugLogging NULL categories",
            "fmi3SetDebugLogging",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_debug_logging)(f.c, true, 2, ptr::null()) }
            }),
        ),
        (
            "SetDebugLogging NULL category name",
            "fmi3SetDebugLogging",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    let p: [fmi3String; 1] = [ptr::null()];
                    (f.api.set_debug_logging)(f.c, true, 1, p.as_ptr())
                }
            }),
        ),
        (
            "SetDebugLogging unknown category",
            "unknown log category",
            Box::new(|f: &Fmu| f.debug_logging(true, &["noSuchCategory"])),
        ),
        (
            "GetFMUState NULL pointer",
            "fmi3GetFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.get_fmu_state)(f.c, ptr::null_mut()) }
            }),
        ),
        (
            "GetFMUState foreign *FMUState",
            "fmi3GetFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    let mut bogus = 8usize as fmi3FMUState;
                    (f.api.get_fmu_state)(f.c, &mut bogus)
                }
            }),
        ),
        (
            "SetFMUState NULL",
            "fmi3SetFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_fmu_state)(f.c, ptr::null_mut()) }
            }),
        ),
        (
            "SetFMUState not a state of this instance",
            "fmi3SetFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.set_fmu_state)(f.c, 8usize as fmi3FMUState) }
            }),
        ),
        (
            "FreeFMUState NULL pointer",
            "fmi3FreeFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.free_fmu_state)(f.c, ptr::null_mut()) }
            }),
        ),
        (
            "SerializedFMUStateSize NULL size",
            "fmi3SerializedFMUStateSize",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.serialized_fmu_state_size)(f.c, st, ptr::null_mut()) }
            }),
        ),
        (
            "SerializedFMUStateSize NULL state",
            "fmi3SerializedFMUStateSize",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.serialized_fmu_state_size)(f.c, ptr::null_mut(), &mut 0) }
            }),
        ),
        (
            "SerializeFMUState NULL data",
            "fmi3SerializeFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe { (f.api.serialize_fmu_state)(f.c, st, ptr::null_mut(), 1 << 24) }
            }),
        ),
        (
            "SerializeFMUState too small",
            "too small",
            Box::new(|f: &Fmu| f.serialize_into(st, 10)),
        ),
        (
            "DeserializeFMUState NULL data",
            "fmi3DeserializeFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    (f.api.deserialize_fmu_state)(f.c, ptr::null(), 100, &mut ptr::null_mut())
                }
            }),
        ),
        (
            "DeserializeFMUState NULL state pointer",
            "fmi3DeserializeFMUState",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    (f.api.deserialize_fmu_state)(f.c, blob.as_ptr(), blob.len(), ptr::null_mut())
                }
            }),
        ),
        (
            "DoStep NULL out pointers",
            "fmi3DoStep",
            Box::new(|f: &Fmu| {
                // SAFETY: live instance; NULL is what is tested, other pointers are valid.
                unsafe {
                    (f.api.do_step)(
                        f.c,
                        t,
                        s.h,
                        false,
                        ptr::null_mut(),
                        ptr::null_mut(),
                        ptr::null_mut(),
                        ptr::null_mut(),
                    )
                }
            }),
        ),
    ];
    for (what, needle, call) in &cases {
        // each case from StepMode at time t, through the saved state
        assert_eq!(f.set_state(st), OK, "{what}: {}", f.rec.dump());
        f.rec.clear();
        let r = call(&f);
        assert_rejected(&f, r, &[needle], what);
    }
    drop(cases);
    // NULL arrays with zero lengths are fine.
    assert_eq!(f.set_state(st), OK);
    // SAFETY: zero-length arrays are not touched.
    unsafe {
        assert_eq!((a.get_float64)(f.c, ptr::null(), 0, ptr::null_mut(), 0), OK);
        assert_eq!((a.set_float64)(f.c, ptr::null(), 0, ptr::null(), 0), OK);
        assert_eq!((a.get_string)(f.c, ptr::null(), 0, ptr::null_mut(), 0), OK);
        assert_eq!((a.set_debug_logging)(f.c, true, 0, ptr::null()), OK);
        let mut z: fmi3FMUState = ptr::null_mut();
        assert_eq!(
            (a.free_fmu_state)(f.c, &mut z),
            OK,
            "FreeFMUState(&NULL) is a no-op"
        );
    }
    // and the instance continues as if nothing had happened
    let (after, _) = s.run(&f, t, 2, 3);
    assert_eq!(after, s.reference(5)[2 * s.n_out()..].to_vec());
    assert_eq!(f.free_state(&mut st), OK);
    s.check_recovery(&f, "after NULL pointers");
}

/// Unknown value references, wrong types, nValues mismatches, setting `time`, the absent
/// types with value references.
pub fn bad_references(s: &Subject) {
    let f = s.fmu();
    f.init();
    let (_, t) = s.run(&f, 0.0, 0, 2);
    let mut st: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    let nd = s.layout.decls.len() as u32;
    let first_of = |k: VarKind| {
        s.layout
            .decls
            .iter()
            .position(|d| d.kind == k)
            .map(|d| d as u32 + 1)
    };
    let real = s.vr(s.outputs[0]);
    let n_real = len_of(s.layout, real);
    let input = s.vr(s.inputs[0]);
    let n_in = len_of(s.layout, input);
    let int = first_of(VarKind::Integer);
    let boolean = first_of(VarKind::Boolean);
    let string = first_of(VarKind::String);
    let mut rows = Vec::new();
    let mut case = |what: &str, needles: &[&str], call: &dyn Fn(&Fmu) -> c_int| {
        assert_eq!(f.set_state(st), OK, "{what}: {}", f.rec.dump());
        f.rec.clear();
        let r = call(&f);
        assert_rejected(&f, r, needles, what);
        rows.push(what.to_string());
    };
    for bad in [nd + 1, nd + 1000, u32::MAX] {
        let b = bad.to_string();
        case(
            "GetFloat64 unknown",
            &["fmi3GetFloat64", "unknown value reference", &b],
            &|f| f.get_f64(&[bad]).err().unwrap_or(OK),
        );
        case(
            "SetFloat64 unknown",
            &["fmi3SetFloat64", "unknown value reference", &b],
            &|f| f.set_f64(&[bad], &[0.0]),
        );
        case(
            "GetInt32 unknown",
            &["fmi3GetInt32", "unknown value reference", &b],
            &|f| f.get_i32(&[bad]).err().unwrap_or(OK),
        );
        case(
            "SetInt32 unknown",
            &["fmi3SetInt32", "unknown value reference", &b],
            &|f| f.set_i32(&[bad], &[0]),
        );
        case(
            "GetBoolean unknown",
            &["fmi3GetBoolean", "unknown value reference", &b],
            &|f| f.get_bool(&[bad]).err().unwrap_or(OK),
        );
        case(
            "SetBoolean unknown",
            &["fmi3SetBoolean", "unknown value reference", &b],
            &|f| f.set_bool(&[bad], &[true]),
        );
        case(
            "GetString unknown",
            &["fmi3GetString", "unknown value reference", &b],
            &|f| f.get_string(&[bad]).err().unwrap_or(OK),
        );
        case(
            "SetString unknown",
            &["fmi3SetString", "unknown value reference", &b],
            &|f| f.set_string(&[bad], &["x"]),
        );
    }
    // a valid reference followed by an unknown one: nothing is read or set
    case(
        "GetFloat64 valid + unknown",
        &["unknown value reference"],
        &|f| {
            // SAFETY: live instance; arrays of the lengths passed.
            unsafe {
                let v = [real, nd + 1];
                let mut out = vec![0.0; n_real + 1];
                (f.api.get_float64)(f.c, v.as_ptr(), 2, out.as_mut_ptr(), n_real + 1)
            }
        },
    );
    // wrong types
    let name_of = |vr: u32| s.layout.decls[vr as usize - 1].name;
    let rn = format!("'{}'", name_of(real));
    case(
        "GetInt32 of a Float64",
        &["fmi3GetInt32", &rn, "is a Float64, not a Int32"],
        &|f| {
            let mut out = vec![0i32; n_real];
            // SAFETY: live instance; arrays of the lengths passed.
            unsafe { (f.api.get_int32)(f.c, [real].as_ptr(), 1, out.as_mut_ptr(), n_real) }
        },
    );
    case(
        "GetBoolean of time",
        &["fmi3GetBoolean", "'time'", "Float64"],
        &|f| {
            let mut out = [0u8; 1];
            // SAFETY: live instance; arrays of the lengths passed.
            unsafe { (f.api.get_boolean)(f.c, [0].as_ptr(), 1, out.as_mut_ptr(), 1) }
        },
    );
    case(
        "SetInt32 of a Float64 input",
        &["fmi3SetInt32", "is a Float64, not a Int32"],
        &|f| f.set_i32(&[input], &vec![0; n_in]),
    );
    case(
        "SetString of a Float64 input",
        &["fmi3SetString", "is a Float64, not a String"],
        &|f| f.set_string(&[input], &vec!["1"; n_in]),
    );
    if let Some(int) = int {
        let n = format!("'{}'", name_of(int));
        case(
            "GetFloat64 of an Int32",
            &["fmi3GetFloat64", &n, "is a Int32, not a Float64"],
            &|f| f.get_f64(&[int]).err().unwrap_or(OK),
        );
        case(
            "SetBoolean of an Int32",
            &["fmi3SetBoolean", &n, "not a Boolean"],
            &|f| f.set_bool(&[int], &[true]),
        );
    }
    if let Some(b) = boolean {
        let n = format!("'{}'", name_of(b));
        case(
            "GetInt32 of a Boolean",
            &["fmi3GetInt32", &n, "is a Boolean, not a Int32"],
            &|f| f.get_i32(&[b]).err().unwrap_or(OK),
        );
        case(
            "SetFloat64 of a Boolean",
            &["fmi3SetFloat64", &n, "not a Float64"],
            &|f| f.set_f64(&[b], &[1.0]),
        );
    }
    if let Some(sv) = string {
        let n = format!("'{}'", name_of(sv));
        case(
            "GetFloat64 of a String",
            &["fmi3GetFloat64", &n, "is a String, not a Float64"],
            &|f| f.get_f64(&[sv]).err().unwrap_or(OK),
        );
    }
    // the types without variables, with value references
    for (func, what) in [
        ("fmi3GetFloat32", "Float32"),
        ("fmi3GetInt8", "Int8"),
        ("fmi3GetUInt64", "UInt64"),
        ("fmi3SetFloat32", "Float32"),
        ("fmi3SetUInt16", "UInt16"),
        ("fmi3GetBinary", "Binary"),
        ("fmi3SetBinary", "Binary"),
    ] {
        for vr in [0, real, nd + 1] {
            let label = format!("{func} of value reference {vr}");
            let needles: &[&str] = if vr == nd + 1 { &[func] } else { &[func, what] };
            case(&label, needles, &|f| {
                let n = len_of(s.layout, vr);
                // SAFETY: live instance; buffers large enough for `n` elements of any type.
                unsafe {
                    let mut buf = vec![0u64; n + 1];
                    let p = buf.as_mut_ptr();
                    let sizes = vec![1usize; n + 1];
                    let bins: Vec<fmi3Binary> = vec![[0u8].as_ptr(); n + 1];
                    let v = [vr];
                    match func {
                        "fmi3GetFloat32" => (f.api.get_float32)(f.c, v.as_ptr(), 1, p.cast(), n),
                        "fmi3GetInt8" => (f.api.get_int8)(f.c, v.as_ptr(), 1, p.cast(), n),
                        "fmi3GetUInt64" => (f.api.get_uint64)(f.c, v.as_ptr(), 1, p.cast(), n),
                        "fmi3SetFloat32" => (f.api.set_float32)(f.c, v.as_ptr(), 1, p.cast(), n),
                        "fmi3SetUInt16" => (f.api.set_uint16)(f.c, v.as_ptr(), 1, p.cast(), n),
                        "fmi3GetBinary" => (f.api.get_binary)(
                            f.c,
                            v.as_ptr(),
                            1,
                            buf.as_mut_ptr().cast(),
                            p.add(0).cast(),
                            n,
                        ),
                        _ => {
                            (f.api.set_binary)(f.c, v.as_ptr(), 1, sizes.as_ptr(), bins.as_ptr(), n)
                        }
                    }
                }
            });
        }
    }
    // nValues mismatches
    for dn in [-1isize, 1, 100] {
        let n = (n_real as isize + dn).max(0) as usize;
        let label = format!("GetFloat64 nValues {n} for {n_real} elements");
        let want = format!("nValues = {n}");
        case(&label, &["fmi3GetFloat64", &want], &|f| {
            let mut out = vec![0.0; n.max(1)];
            // SAFETY: live instance; `out` holds `n` elements.
            unsafe { (f.api.get_float64)(f.c, [real].as_ptr(), 1, out.as_mut_ptr(), n) }
        });
        let n = (n_in as isize + dn).max(0) as usize;
        let label = format!("SetFloat64 nValues {n} for {n_in} elements");
        let want = format!("nValues = {n}");
        case(&label, &["fmi3SetFloat64", &want], &|f| {
            let v = vec![0.0; n.max(1)];
            // SAFETY: live instance; `v` holds `n` elements.
            unsafe { (f.api.set_float64)(f.c, [input].as_ptr(), 1, v.as_ptr(), n) }
        });
    }
    // time: readable, not settable
    case(
        "SetFloat64 of time",
        &["fmi3SetFloat64", "'time' cannot be set"],
        &|f| f.set_f64(&[0], &[1.0]),
    );
    case(
        "SetFloat64 of an input and time",
        &["fmi3SetFloat64", "'time' cannot be set"],
        &|f| {
            let mut v = vec![0.0; n_in];
            v.push(1.0);
            f.set_f64(&[input, 0], &v)
        },
    );
    assert_eq!(f.set_state(st), OK);
    assert_eq!(f.get_f64(&[0]).unwrap(), vec![t], "time after two steps");
    let both = f.get_f64(&[0, real, 0]).unwrap();
    assert_eq!(both.len(), n_real + 2);
    assert_eq!((both[0], both[n_real + 1]), (t, t));
    // the rejected sets changed nothing: the continuation equals the clean run's
    let (after, _) = s.run(&f, t, 2, 3);
    assert_eq!(after, s.reference(5)[2 * s.n_out()..].to_vec());
    assert_eq!(f.free_state(&mut st), OK);
    s.check_recovery(&f, "after bad references");
    assert!(rows.len() > 40, "{}", rows.len());
}

/// Values each settable Float64/Int32 variable must refuse: NaN, infinities and values
/// outside `min`/`max`.
fn bad_values_of(d: &rijke_fmi_export::VarDecl) -> Vec<(String, f64)> {
    let mut v = Vec::new();
    if d.kind == VarKind::Real {
        v.push(("NaN".into(), f64::NAN));
        v.push(("inf".into(), f64::INFINITY));
        v.push(("-inf".into(), f64::NEG_INFINITY));
    }
    if let Some(min) = d.min {
        let below = if d.kind == VarKind::Integer {
            min - 1.0
        } else {
            min - min.abs().max(1.0) * 1e-3
        };
        if d.kind == VarKind::Real || below >= i32::MIN as f64 {
            v.push((format!("{below:e} < min"), below));
        }
    }
    if let Some(max) = d.max {
        let above = if d.kind == VarKind::Integer {
            max + 1.0
        } else {
            max + max.abs().max(1.0) * 1e-3
        };
        if d.kind == VarKind::Real || above <= i32::MAX as f64 {
            v.push((format!("{above:e} > max"), above));
        }
    }
    v
}

/// NaN/Inf and out-of-range values for every settable Float64 and Int32 variable (in
/// Instantiated, in InitializationMode, and for inputs and tunables in StepMode): fmi3Error
/// naming the variable, nothing set, Terminated; Reset and a clean run afterwards.
pub fn bad_values(s: &Subject) -> Vec<String> {
    let f = s.fmu();
    let mut rows = Vec::new();
    for (d, decl) in s.layout.decls.iter().enumerate() {
        let vr = d as u32 + 1;
        let n = decl.len() as usize;
        let settable_in = |st: St| match st {
            St::Instantiated | St::InitializationMode => {
                decl.causality == Causality::Input || decl.causality == Causality::Parameter
            }
            St::StepMode => {
                decl.causality == Causality::Input
                    || (decl.causality == Causality::Parameter
                        && decl.effective_variability() == Variability::Tunable)
            }
            St::Terminated => false,
        };
        if !matches!(decl.kind, VarKind::Real | VarKind::Integer)
            || decl.effective_variability() == Variability::Constant
        {
            continue;
        }
        for st in [St::Instantiated, St::InitializationMode, St::StepMode] {
            if !settable_in(st) {
                continue;
            }
            for (what, x) in bad_values_of(decl) {
                assert_eq!(f.reset(), OK);
                drive(s, &f, st);
                let before = f.snapshot_bytes();
                f.rec.clear();
                // the first element keeps a valid value: the call is atomic
                let r = if decl.kind == VarKind::Real {
                    let mut v = vec![x; n];
                    if n > 1 {
                        v[0] = 0.0f64
                            .clamp(decl.min.unwrap_or(f64::MIN), decl.max.unwrap_or(f64::MAX));
                    }
                    f.set_f64(&[vr], &v)
                } else {
                    f.set_i32(&[vr], &vec![x as i32; n])
                };
                let label = format!("{} = {what} in {st:?}", decl.name);
                assert_rejected(&f, r, &[&format!("'{}", decl.name)], &label);
                // Nothing was set: the getters (legal in Terminated) return the old values,
                // and the FMU state equals the one before but for the calling-sequence state.
                let after = f.snapshot_bytes();
                let magic = blob::MAGIC_FMI3;
                let (b, a) = (
                    blob::decode(&before, magic, &s.token, s.layout),
                    blob::decode(&after, magic, &s.token, s.layout),
                );
                assert_eq!(b.values, a.values, "{label}: a value was set");
                assert_eq!(b.model, a.model, "{label}: the model changed");
                rows.push(format!("| {label} | fmi3Error, nothing set, Terminated |"));
            }
        }
    }
    s.check_recovery(&f, "after bad values");
    assert!(!rows.is_empty());
    rows
}

// ---------------------------------------------------------------------------------------
// FMU states.

/// Round trips (get/set, serialize/deserialize, into a fresh instance) continue bit for
/// bit; corrupted, truncated, empty, trailing-garbage, foreign-token and other-version
/// blobs are rejected with a message, *FMUState stays NULL, and the instance (Terminated
/// after each rejection) recovers with SetFMUState.
pub fn fmu_states(s: &Subject) -> Vec<String> {
    let mut rows = Vec::new();
    let f = s.fmu();
    f.init();
    let (_, t) = s.run(&f, 0.0, 0, 5);
    let mut st: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    let blob = f.serialize(st);
    let (cont, t2) = s.run(&f, t, 5, 5);
    assert_eq!(f.set_state(st), OK);
    assert_eq!(s.run(&f, t, 5, 5).0, cont, "get/set round trip");
    // overwrite in place
    let old = st;
    assert_eq!(f.get_state(&mut st), OK);
    assert_eq!(st, old, "GetFMUState overwrites *FMUState in place");
    let mut d: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.deserialize(&blob, &mut d), OK);
    assert_eq!(f.serialize(d), blob, "serialize(deserialize(b)) == b");
    assert_eq!(f.set_state(d), OK);
    assert_eq!(s.run(&f, t, 5, 5).0, cont, "deserialize round trip");
    assert_eq!(f.free_state(&mut d), OK);
    assert!(d.is_null());
    assert_eq!(f.set_state(st), OK);
    assert_eq!(f.get_f64(&[0]).unwrap(), vec![t2]);
    // a state of another instance is rejected
    let g = s.fmu();
    g.rec.clear();
    let r = g.set_state(st);
    assert_rejected(
        &g,
        r,
        &["fmi3SetFMUState", "not a state of this instance"],
        "foreign pointer",
    );
    assert_eq!(f.free_state(&mut st), OK);
    // into a fresh instance, after Reset, after an error (Terminated)
    for how in ["fresh instance", "after Reset", "Terminated after an error"] {
        let g = s.fmu();
        match how {
            "after Reset" => {
                g.init();
                s.run(&g, 0.0, 0, 2);
                assert_eq!(g.reset(), OK);
            }
            "Terminated after an error" => {
                assert_eq!(g.step(0.0, s.h), ERROR);
                assert_terminated(&g, how);
            }
            _ => {}
        }
        assert_eq!(g.load_blob(&blob), OK, "{how}: {}", g.rec.dump());
        assert_eq!(s.run(&g, t, 5, 5).0, cont, "{how}: continuation differs");
        rows.push(format!(
            "| serialize, deserialize into {how}, continue 5 steps | bit-identical |"
        ));
    }
    // bad blobs
    let g = s.fmu();
    g.init();
    s.run(&g, 0.0, 0, 1);
    let mut good: fmi3FMUState = ptr::null_mut();
    assert_eq!(g.get_state(&mut good), OK);
    let reference_state = g.snapshot_bytes();
    let reject = |what: &str, b: &[u8], needles: &[&str]| {
        g.rec.clear();
        let mut out: fmi3FMUState = ptr::null_mut();
        let r = g.deserialize(b, &mut out);
        assert!(out.is_null(), "{what}: *FMUState set");
        let mut n = vec!["fmi3DeserializeFMUState"];
        n.extend_from_slice(needles);
        assert_rejected(&g, r, &n, what);
        // the live state is still there: back to StepMode with it
        assert_eq!(g.set_state(good), OK, "{what}: {}", g.rec.dump());
    };
    let mut lens: Vec<usize> = (0..64).collect();
    lens.extend((64..blob.len()).step_by(97));
    lens.push(blob.len() - 1);
    let mut k = 0;
    for n in lens {
        reject(&format!("truncated to {n}"), &blob[..n], &[]);
        k += 1;
    }
    for i in (0..blob.len()).step_by(7).chain([blob.len() - 1]) {
        let mut b = blob.clone();
        b[i] ^= 0x5a;
        reject(&format!("byte {i} flipped"), &b, &[]);
        k += 1;
    }
    reject("empty", &[], &["too short"]);
    reject(
        "checksum",
        &{
            let mut b = blob.clone();
            b[40] ^= 1;
            b
        },
        &["checksum"],
    );
    reject(
        "foreign token",
        &blob::with_foreign_token(&blob),
        &["another FMU"],
    );
    reject(
        "trailing byte",
        &blob::with_trailing_byte(&blob),
        &["trailing"],
    );
    // the same model's FMI 2.0 state (same binary) into the FMI 3.0 face, as written and
    // relabelled with the FMI 3.0 magic
    let f2 = s.fmu2();
    f2.init();
    let blob2 = f2.snapshot_bytes();
    reject("FMI 2.0 state of the same model", &blob2, &["bad magic"]);
    reject(
        "FMI 2.0 state with the FMI 3.0 magic",
        &blob::with_magic(&blob2, blob::MAGIC_FMI3),
        &["another FMU"],
    );
    // and this FMI 3.0 state into the FMI 2.0 face: rejected, the FMI 2.0 instance keeps
    // its state (FMI 2.0 rules)
    for (what, b, needle) in [
        ("FMI 3.0 state", blob.clone(), "bad magic"),
        (
            "FMI 3.0 state with the FMI 2.0 magic",
            blob::with_magic(&blob, blob::MAGIC_FMI2),
            "another FMU",
        ),
    ] {
        f2.rec.clear();
        let mut out: rijke_fmi_sys::fmi2::fmi2FMUstate = ptr::null_mut();
        assert_eq!(
            f2.deserialize(&b, &mut out),
            fmi2::ERROR,
            "{what} into FMI 2.0"
        );
        assert!(out.is_null());
        assert!(
            f2.rec.contains(&["fmi2DeSerializeFMUstate", needle]),
            "{what}: {}",
            f2.rec.dump()
        );
        assert_eq!(f2.step(0.0, s.h), fmi2::OK, "FMI 2.0 instance still steps");
        assert_eq!(f2.reset(), fmi2::OK);
        f2.init();
    }
    // another FMU's states, both ways
    if let Some(o) = &s.foreign {
        let of = Fmu::new(
            api_of(&o.so),
            &o.token,
            o.resources.as_deref().map(resource_path).as_deref(),
            o.layout,
        );
        of.init();
        let oblob = of.snapshot_bytes();
        reject("another FMU's FMI 3.0 state", &oblob, &["another FMU"]);
        of.rec.clear();
        let mut out: fmi3FMUState = ptr::null_mut();
        let r = of.deserialize(&blob, &mut out);
        assert!(out.is_null());
        assert_rejected(
            &of,
            r,
            &["fmi3DeserializeFMUState", "another FMU"],
            "into the other FMU",
        );
        let of2 = fmi2::Fmu::new(
            fmi2::api_of(&o.so),
            &o.guid,
            o.resources.as_deref().map(file_uri).as_deref(),
        );
        of2.init();
        reject(
            "another FMU's FMI 2.0 state",
            &of2.snapshot_bytes(),
            &["bad magic"],
        );
        k += 3;
    }
    // the instance is untouched by all of it
    assert_eq!(g.snapshot_bytes(), reference_state);
    assert_eq!(s.run(&g, s.h, 1, 3).0, s.reference(4)[s.n_out()..].to_vec());
    assert_eq!(g.free_state(&mut good), OK);
    rows.push(format!(
        "| {k} truncated/flipped/empty/foreign/other-version blobs | all fmi3Error, *FMUState NULL, SetFMUState recovers |"
    ));
    // Reset, then a normal run
    s.check_recovery(&g, "after bad blobs");
    rows
}

// ---------------------------------------------------------------------------------------
// Faces, threads, memory, fuzzing.

/// The FMI 3.0 face's outputs equal the FMI 2.0 face's bit for bit on the same run (same
/// binary), and so does every other Float64/Int32/Boolean variable at the end.
pub fn faces_agree(s: &Subject, n: usize) {
    let f3 = s.fmu();
    f3.init();
    let f2 = s.fmu2();
    f2.init();
    let (b3, t3) = s.run(&f3, 0.0, 0, n);
    let (b2, t2) = f2.run_bits(
        &s.scalars(s.inputs),
        s.input,
        &s.scalars(s.outputs),
        (0.0, s.h),
        0,
        n,
    );
    assert_eq!(t3, t2);
    assert_eq!(b3.len(), b2.len());
    assert!(b3 == b2, "{}: FMI 3.0 and FMI 2.0 outputs differ", s.name);
    for (d, decl) in s.layout.decls.iter().enumerate() {
        let vr3 = d as u32 + 1;
        let sc = s.scalars(&[decl.name]);
        match decl.kind {
            VarKind::Real => {
                let a: Vec<u64> = f3
                    .get_f64(&[vr3])
                    .unwrap()
                    .iter()
                    .map(|x| x.to_bits())
                    .collect();
                let b: Vec<u64> = f2
                    .get_real(&sc)
                    .unwrap()
                    .iter()
                    .map(|x| x.to_bits())
                    .collect();
                assert_eq!(a, b, "{}", decl.name);
            }
            VarKind::Integer => {
                assert_eq!(f3.get_i32(&[vr3]).unwrap(), f2.get_integer(&sc).unwrap());
            }
            VarKind::Boolean => {
                let a: Vec<i32> = f3
                    .get_bool(&[vr3])
                    .unwrap()
                    .iter()
                    .map(|&x| x as i32)
                    .collect();
                assert_eq!(a, f2.get_boolean(&sc).unwrap(), "{}", decl.name);
            }
            VarKind::String => {}
        }
    }
    assert_eq!(f3.get_f64(&[0]).unwrap(), vec![t2]);
    assert_eq!(f2.last_successful_time().unwrap(), t3);
}

/// 8 instances in 8 threads give the sequential results (each thread its own input phase).
pub fn threads(s: &Subject, n: usize) {
    let one = |k: usize| {
        let f = s.fmu();
        f.init();
        f.run_bits(
            &s.input_vrs(),
            |j| (s.input)(j + 7 * k),
            &s.output_vrs(),
            (0.0, s.h),
            0,
            n,
        )
        .0
    };
    let sequential: Vec<Vec<u64>> = (0..8).map(one).collect();
    let threaded: Vec<Vec<u64>> = std::thread::scope(|sc| {
        let hs: Vec<_> = (0..8).map(|k| sc.spawn(move || one(k))).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(threaded == sequential, "{}: threaded runs differ", s.name);
    assert_ne!(sequential[0], sequential[1], "different inputs must differ");
}

/// `n` instantiate/set/GetFMUState/serialize/illegal call/free cycles and `full` cycles
/// with initialization, steps, a state round trip and Reset: the resident memory does not
/// grow (run alone in its test binary). Returns the table rows.
pub fn cycles_and_rss(s: &Subject, n: usize, full: usize) -> Vec<String> {
    let a = s.api();
    let res = s.res3();
    let input = s.input_vrs();
    let x = (s.input)(0);
    crate::mem::fix_mmap_threshold();
    let cycle = || {
        let f = Fmu::new(a, &s.token, res.as_deref(), s.layout);
        assert_eq!(f.set_f64(&input, &x), OK);
        let mut st: fmi3FMUState = ptr::null_mut();
        assert_eq!(f.get_state(&mut st), OK);
        let _ = f.snapshot_bytes();
        // leave `st` live: FreeInstance must free it; an illegal call logs and terminates
        assert_eq!(f.step(0.0, s.h), ERROR);
    };
    for _ in 0..n / 20 + 1 {
        cycle();
    }
    let before = rss_pages_trimmed();
    for _ in 0..n {
        cycle();
    }
    let g1 = (rss_pages_trimmed() as i64 - before as i64) * page_size() as i64 / 1024;
    let mut rows = vec![format!(
        "| {n} instantiate/set/GetFMUState/serialize/illegal DoStep/free cycles | RSS growth {g1} KiB |"
    )];
    assert!(
        g1 < 1024,
        "{}: RSS grew by {g1} KiB over {n} cycles",
        s.name
    );
    let full_cycle = || {
        let f = Fmu::new(a, &s.token, res.as_deref(), s.layout);
        f.init();
        s.run(&f, 0.0, 0, 4);
        let mut st: fmi3FMUState = ptr::null_mut();
        assert_eq!(f.get_state(&mut st), OK);
        let b = f.serialize(st);
        assert_eq!(f.load_blob(&b), OK);
        assert_eq!(f.reset(), OK);
    };
    for _ in 0..full / 10 + 1 {
        full_cycle();
    }
    // The floor of a window of cycles (a plant build's transient workspaces spread the
    // RSS after a single cycle by several MB; a leak raises the floor).
    let window = (full / 4).max(1);
    let rss: Vec<usize> = (0..full)
        .map(|_| {
            full_cycle();
            rss_pages_trimmed()
        })
        .collect();
    let floor = |w: &[usize]| w.iter().copied().min().unwrap_or(0) as i64;
    let g2 = (floor(&rss[full - window..]) - floor(&rss[..window])) * page_size() as i64 / 1024;
    rows.push(format!(
        "| {full} instantiate/initialize/4 steps/state round trip/reset/free cycles | RSS floor growth {g2} KiB |"
    ));
    assert!(
        g2 < 1200,
        "{}: the RSS floor grew by {g2} KiB over {full} full cycles",
        s.name
    );
    rows
}

/// Bounded random calls over the FMI 3.0 API: only valid statuses, never Fatal, no
/// non-finite Float64 handed out, and the instance recovers with Reset. Returns a summary.
pub fn fuzz(s: &Subject, n: usize, seed: u64) -> String {
    let mut rng = Rng(seed);
    let f = s.fmu();
    let a = f.api;
    let c = f.c;
    let nd = s.layout.decls.len() as u64;
    let mut states: Vec<fmi3FMUState> = Vec::new();
    let mut freed: Vec<fmi3FMUState> = Vec::new();
    let mut blobs: Vec<Vec<u8>> = vec![Vec::new(), s.fmu().snapshot_bytes()];
    let mut counts = [0usize; 5];
    let (mut resets, mut inits) = (0, 0);
    let mut t = 0.0;
    // The calling-sequence state as far as known (None: after SetFMUState), and the
    // input step counter of the progress calls.
    let mut phase = Some(St::Instantiated);
    let mut k = 0usize;
    let pick_state =
        |rng: &mut Rng, states: &[fmi3FMUState], freed: &[fmi3FMUState]| match rng.below(4) {
            0 if !freed.is_empty() => rng.pick(freed),
            1 => ptr::null_mut(),
            _ if !states.is_empty() => rng.pick(states),
            _ => ptr::null_mut(),
        };
    for _ in 0..n {
        let nvr = rng.pick(&[0usize, 1, 1, 2, 3]);
        let vrs: Vec<u32> = (0..nvr)
            .map(|_| {
                if rng.chance(0.1) {
                    rng.pick(&[nd as u32 + 1, 9999, u32::MAX])
                } else {
                    rng.below(nd + 1) as u32
                }
            })
            .collect();
        // nValues: usually the right total, sometimes off
        let right = n_values(s.layout, &vrs);
        let nv = if rng.chance(0.85) {
            right
        } else {
            rng.below(right as u64 + 3) as usize
        };
        let cap = nv.max(right) + 1;
        let reals: Vec<f64> = (0..cap)
            .map(|_| if rng.chance(0.3) { rng.real() } else { 0.1 })
            .collect();
        let ints: Vec<i32> = (0..cap)
            .map(|_| rng.pick(&[0, 1, -1, 7, i32::MAX, i32::MIN]))
            .collect();
        let bools: Vec<bool> = (0..cap).map(|_| rng.chance(0.5)).collect();
        let null = rng.chance(0.05);
        let vp = if null { ptr::null() } else { vrs.as_ptr() };
        let h = match rng.below(6) {
            0 => -s.h,
            1 => 0.0,
            2 => rng.real(),
            _ => s.h * (1 + rng.below(3)) as f64,
        };
        let tt = if rng.chance(0.9) { t } else { rng.real() };
        let mut out_r = vec![f64::NAN; cap];
        let mut out_i = vec![0i32; cap];
        let mut out_b = vec![0u8; cap];
        let mut out_s: Vec<fmi3String> = vec![ptr::null(); cap];
        // Now and then the next call of a normal calling sequence, so that the random
        // calls also meet an initialized, stepping instance.
        if rng.chance(0.3) {
            let r = match phase {
                Some(St::Instantiated) => f.enter(),
                Some(St::InitializationMode) => f.exit(),
                Some(St::StepMode) => {
                    let _ = f.set_f64(&s.input_vrs(), &(s.input)(k));
                    k += 1;
                    f.step(t, s.h)
                }
                _ => f.reset(),
            };
            assert!(
                (0..=3).contains(&r),
                "{}: progress call: status {r}",
                s.name
            );
            counts[r as usize] += 1;
            phase = match (r, phase) {
                (ERROR, _) => Some(St::Terminated),
                (DISCARD, p) => p,
                (_, Some(St::Instantiated)) => Some(St::InitializationMode),
                (_, Some(St::InitializationMode)) => {
                    inits += 1;
                    t = 0.0;
                    Some(St::StepMode)
                }
                (_, Some(St::StepMode)) => {
                    t += s.h;
                    Some(St::StepMode)
                }
                _ => {
                    resets += 1;
                    t = 0.0;
                    Some(St::Instantiated)
                }
            };
            f.rec.clear();
            continue;
        }
        let func = rng.below(30);
        // SAFETY: every non-NULL pointer is valid for its length (buffers hold `cap` >= nv
        // elements); FMU-state pointers are live or freed ones of this instance (checked by
        // the layer before any use).
        let r = unsafe {
            match func {
                0 | 1 => (a.set_float64)(c, vp, nvr, reals.as_ptr(), nv),
                2 | 3 => (a.get_float64)(c, vp, nvr, out_r.as_mut_ptr(), nv),
                4 => (a.set_int32)(c, vp, nvr, ints.as_ptr(), nv),
                5 => (a.get_int32)(c, vp, nvr, out_i.as_mut_ptr(), nv),
                6 => (a.set_boolean)(c, vp, nvr, bools.as_ptr(), nv),
                7 => (a.get_boolean)(c, vp, nvr, out_b.as_mut_ptr(), nv),
                8 => (a.get_string)(c, vp, nvr, out_s.as_mut_ptr(), nv),
                9 => (a.enter_initialization_mode)(
                    c,
                    rng.chance(0.5),
                    rng.real(),
                    if rng.chance(0.8) { 0.0 } else { rng.real() },
                    rng.chance(0.3),
                    if rng.chance(0.5) {
                        rng.real().abs()
                    } else {
                        1e6
                    },
                ),
                10 => {
                    let r = (a.exit_initialization_mode)(c);
                    if r == OK {
                        inits += 1;
                        let mut x = [0.0];
                        if (a.get_float64)(c, [0].as_ptr(), 1, x.as_mut_ptr(), 1) == OK {
                            t = x[0];
                        }
                    }
                    r
                }
                11..=13 => {
                    let mut o = [7u8; 3];
                    let mut lst = f64::NAN;
                    let p = o.as_mut_ptr();
                    let r = (a.do_step)(c, tt, h, rng.chance(0.5), p, p.add(1), p.add(2), &mut lst);
                    if r == OK {
                        t = tt + h;
                        assert_eq!(lst, t);
                    }
                    if r <= DISCARD {
                        assert!(o[0] == 0 && o[2] == 0 && o[1] <= 1, "DoStep out {o:?}");
                        assert!(lst.is_finite());
                    }
                    r
                }
                14 => (a.terminate)(c),
                15 => {
                    resets += 1;
                    t = 0.0;
                    (a.reset)(c)
                }
                16 => {
                    let mut st = if rng.chance(0.3) {
                        pick_state(&mut rng, &states, &freed)
                    } else {
                        ptr::null_mut()
                    };
                    let was = st;
                    let r = (a.get_fmu_state)(c, &mut st);
                    if r == OK && was.is_null() {
                        states.push(st);
                    }
                    r
                }
                17 => {
                    let r = (a.set_fmu_state)(c, pick_state(&mut rng, &states, &freed));
                    if r == OK {
                        let mut x = [0.0];
                        if (a.get_float64)(c, [0].as_ptr(), 1, x.as_mut_ptr(), 1) == OK {
                            t = x[0];
                        }
                    }
                    r
                }
                18 => {
                    let mut st = pick_state(&mut rng, &states, &freed);
                    let was = st;
                    let r = (a.free_fmu_state)(c, &mut st);
                    if r == OK && !was.is_null() {
                        states.retain(|&x| x != was);
                        freed.push(was);
                    }
                    r
                }
                19 => {
                    let st = pick_state(&mut rng, &states, &freed);
                    let mut size = 0usize;
                    let r = (a.serialized_fmu_state_size)(c, st, &mut size);
                    if r == OK {
                        let mut buf = vec![0u8; size + rng.below(3) as usize];
                        let cut = if rng.chance(0.2) { size / 2 } else { buf.len() };
                        let r2 = (a.serialize_fmu_state)(c, st, buf.as_mut_ptr(), cut);
                        if r2 == OK {
                            buf.truncate(size);
                            blobs.push(buf);
                            if blobs.len() > 8 {
                                blobs.remove(2);
                            }
                        }
                        r2
                    } else {
                        r
                    }
                }
                20 => {
                    let mut b = blobs[rng.below(blobs.len() as u64) as usize].clone();
                    match rng.below(5) {
                        0 if !b.is_empty() => {
                            let i = rng.below(b.len() as u64) as usize;
                            b[i] ^= 1 << rng.below(8);
                        }
                        1 => b.truncate(rng.below(b.len() as u64 + 1) as usize),
                        2 => b = (0..rng.below(200)).map(|_| rng.next() as u8).collect(),
                        _ => {}
                    }
                    let mut st = if rng.chance(0.3) {
                        pick_state(&mut rng, &states, &freed)
                    } else {
                        ptr::null_mut()
                    };
                    let was = st;
                    let r = (a.deserialize_fmu_state)(c, b.as_ptr(), b.len(), &mut st);
                    if r == OK && was.is_null() {
                        states.push(st);
                    }
                    r
                }
                21 => (a.set_debug_logging)(c, rng.chance(0.5), 0, ptr::null()),
                22 => {
                    let mut x = [0.0f32; 4];
                    (a.get_float32)(c, vp, nvr, x.as_mut_ptr(), nv.min(4))
                }
                23 => (a.enter_event_mode)(c),
                24 => (a.enter_step_mode)(c),
                25 => {
                    let mut x = [0.0f64; 4];
                    (a.get_continuous_states)(c, x.as_mut_ptr(), rng.below(5) as usize)
                }
                26 => {
                    let mut o = [0u8; 5];
                    let mut x = 0.0;
                    let p = o.as_mut_ptr();
                    (a.update_discrete_states)(c, p, p.add(1), p.add(2), p.add(3), p.add(4), &mut x)
                }
                27 => {
                    let strs = [c"0".as_ptr(); 8];
                    (a.set_string)(c, vp, nvr, strs.as_ptr(), nv.min(8))
                }
                28 => {
                    let mut x = [0.0f64; 4];
                    let k = [s.vr(s.inputs[0])];
                    (a.get_directional_derivative)(
                        c,
                        vp,
                        nvr,
                        k.as_ptr(),
                        1,
                        [1.0].as_ptr(),
                        1,
                        x.as_mut_ptr(),
                        nv.min(4),
                    )
                }
                _ => (a.set_time)(c, rng.real()),
            }
        };
        assert!(
            (0..=3).contains(&r),
            "{}: call {func}: status {r} ({})",
            s.name,
            f.rec.dump()
        );
        counts[r as usize] += 1;
        if (func == 2 || func == 3) && r == OK {
            assert!(
                out_r[..nv].iter().all(|x| x.is_finite()),
                "{}: GetFloat64 handed out {:?}",
                s.name,
                &out_r[..nv]
            );
        }
        phase = match (r, func) {
            (ERROR, _) => Some(St::Terminated),
            (OK, 9) => Some(St::InitializationMode),
            (OK, 10) => Some(St::StepMode),
            (OK, 14) => Some(St::Terminated),
            (OK, 15) => Some(St::Instantiated),
            (OK, 17) => None,
            _ => phase,
        };
        if r == ERROR {
            // FMI 3.0: every error enters Terminated (from where Reset recovers).
            if rng.chance(0.5) {
                resets += 1;
                // SAFETY: `c` is the live instance of `a`.
                let r = unsafe { (a.reset)(c) };
                assert_eq!(r, OK, "Reset after error: {}", f.rec.dump());
                t = 0.0;
                phase = Some(St::Instantiated);
            }
        }
        f.rec.clear();
    }
    s.check_recovery(&f, "after fuzzing");
    for mut st in states {
        assert_eq!(f.free_state(&mut st), OK);
    }
    assert!(
        counts[OK as usize] > n / 10,
        "{}: too few successful calls: {counts:?}",
        s.name
    );
    format!(
        "{n} calls (seed {seed:#x}): OK {}, Warning {}, Discard {}, Error {}, Fatal {}; {resets} resets, {inits} initializations, {k} stepping steps",
        counts[0], counts[1], counts[2], counts[3], counts[4]
    )
}

/// After an error the instance is in Terminated: the getters of every type, GetFMUState
/// and serialization work and report the values of before the error; SetFMUState brings
/// the saved StepMode back and the run continues bit for bit; Terminate is illegal.
pub fn terminated_after_error(s: &Subject) {
    let f = s.fmu();
    f.init();
    let (_, t) = s.run(&f, 0.0, 0, 2);
    let mut st: fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    let of = |k: VarKind| -> Vec<u32> {
        (0..s.layout.decls.len())
            .filter(|&d| s.layout.decls[d].kind == k)
            .map(|d| d as u32 + 1)
            .collect()
    };
    let (reals, ints, bools, strs) = (
        of(VarKind::Real),
        of(VarKind::Integer),
        of(VarKind::Boolean),
        of(VarKind::String),
    );
    let read = |f: &Fmu| {
        (
            f.get_f64(&reals)
                .unwrap()
                .iter()
                .map(|x| x.to_bits())
                .collect::<Vec<_>>(),
            f.get_i32(&ints).unwrap(),
            f.get_bool(&bools).unwrap(),
            f.get_string(&strs).unwrap(),
            f.get_f64(&[0]).unwrap(),
        )
    };
    let before = read(&f);
    let blob = f.snapshot_bytes();
    f.rec.clear();
    let r = f.step(t + 1.0, s.h);
    assert_rejected(
        &f,
        r,
        &["fmi3DoStep", "differs from the FMU time"],
        "wrong time",
    );
    assert_eq!(read(&f), before, "getters after an error");
    let after = f.snapshot_bytes();
    let (b, a) = (
        blob::decode(&blob, blob::MAGIC_FMI3, &s.token, s.layout),
        blob::decode(&after, blob::MAGIC_FMI3, &s.token, s.layout),
    );
    assert_eq!((b.values, b.model), (a.values, a.model));
    for (what, r) in [
        ("Terminate", f.terminate()),
        ("ExitInitializationMode", f.exit()),
        ("DoStep", f.step(t, s.h)),
    ] {
        assert_eq!(r, ERROR, "{what} in Terminated");
    }
    assert!(f
        .rec
        .contains(&["fmi3Terminate", "illegal call in state Terminated"]));
    assert_eq!(f.set_state(st), OK, "{}", f.rec.dump());
    assert_eq!(
        s.run(&f, t, 2, 3).0,
        s.reference(5)[2 * s.n_out()..].to_vec()
    );
    assert_eq!(f.free_state(&mut st), OK);
}

/// Log categories: unknown ones are refused; with logging off the calling-sequence events
/// are silent while errors are still reported; one category alone; logAll.
pub fn logging(s: &Subject) {
    let f = s.fmu();
    f.rec.clear();
    assert_eq!(f.debug_logging(false, &[]), OK);
    f.init();
    assert!(
        f.rec.take().iter().all(|e| e.status != OK),
        "events logged with logging off"
    );
    let r = f.step(1.0, s.h);
    assert_eq!(r, ERROR);
    let e = f.rec.take();
    assert!(
        e.len() == 1 && e[0].category == "logStatusError" && e[0].msg.contains("fmi3DoStep"),
        "{e:#?}"
    );
    assert_eq!(f.reset(), OK);
    assert!(
        f.rec.take().is_empty(),
        "Reset event logged with logging off"
    );
    assert_eq!(f.debug_logging(true, &["logEvents"]), OK);
    f.init();
    let e = f.rec.take();
    assert!(
        !e.is_empty() && e.iter().all(|x| x.category == "logEvents"),
        "{e:#?}"
    );
    assert!(e
        .iter()
        .any(|x| x.msg.contains("fmi3ExitInitializationMode")));
    assert_eq!(f.debug_logging(false, &["logEvents"]), OK);
    assert_eq!(f.terminate(), OK);
    assert!(f.rec.take().is_empty());
    assert_eq!(f.debug_logging(true, &["logAll"]), OK);
    assert_eq!(f.reset(), OK);
    assert!(f.rec.contains(&["fmi3Reset"]), "{}", f.rec.dump());
    // several categories at once
    let cats = [
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusError",
        "logStatusFatal",
    ];
    assert_eq!(f.debug_logging(true, &cats), OK, "{}", f.rec.dump());
    let r = f.debug_logging(true, &["logEvents", "noSuchCategory"]);
    assert_rejected(
        &f,
        r,
        &[
            "fmi3SetDebugLogging",
            "unknown log category 'noSuchCategory'",
        ],
        "unknown",
    );
    s.check_recovery(&f, "after logging");
}

/// The FMI 3.0 model description (`xml`, as the binary's model generates it) agrees with
/// the face: `time` at 0, every declaration at its value reference with its type and
/// element count, and the start values are what the instance reports in Instantiated.
pub fn description_matches(s: &Subject, xml: &str) {
    use rijke_fmi_schema::fmi3::{ModelDescription, Variable};
    let md = ModelDescription::from_xml(xml).expect("valid FMI 3.0 description");
    assert_eq!(
        md.model_variables.variables.len(),
        s.layout.decls.len() + 1,
        "one variable per declaration and time"
    );
    let f = s.fmu();
    for v in &md.model_variables.variables {
        let c = v.common();
        let vr = c.value_reference;
        assert_eq!(vr, s.vr(c.name), "value reference of '{}'", c.name);
        let n = v.element_count(&md).unwrap() as usize;
        assert_eq!(n, len_of(s.layout, vr), "elements of '{}'", c.name);
        let kind = kind_of(s.layout, vr);
        let reported: Vec<String> = match v {
            Variable::Float64(_) => {
                assert_eq!(kind, Some(VarKind::Real), "'{}'", c.name);
                f.get_f64(&[vr])
                    .unwrap()
                    .iter()
                    .map(|x| format!("{x:?}"))
                    .collect()
            }
            Variable::Int32(_) => {
                assert_eq!(kind, Some(VarKind::Integer), "'{}'", c.name);
                f.get_i32(&[vr])
                    .unwrap()
                    .iter()
                    .map(|x| x.to_string())
                    .collect()
            }
            Variable::Boolean(_) => {
                assert_eq!(kind, Some(VarKind::Boolean), "'{}'", c.name);
                f.get_bool(&[vr])
                    .unwrap()
                    .iter()
                    .map(|&x| {
                        assert!(x <= 1, "'{}': boolean byte {x}", c.name);
                        (x == 1).to_string()
                    })
                    .collect()
            }
            Variable::String(_) => {
                assert_eq!(kind, Some(VarKind::String), "'{}'", c.name);
                f.get_string(&[vr]).unwrap()
            }
            other => panic!("'{}': unexpected type {:?}", c.name, other.base_type()),
        };
        for (i, r) in reported.iter().enumerate() {
            if let Some(start) = v.start_text(i) {
                assert_eq!(&start, r, "start of '{}' element {i}", c.name);
            }
        }
    }
}
