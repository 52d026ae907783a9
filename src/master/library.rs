//! Loading an FMU's shared library and resolving the FMI 2.0 functions the master calls.
//!
//! Statuses are declared as `c_int` (not the `fmi2Status` enum) so that a misbehaving FMU
//! returning an out-of-range value cannot cause undefined behaviour; see [`status`].

use super::error::{Error, Result};
use rijke_fmi2::types::*;
use std::ffi::{c_char, c_int};
use std::path::{Path, PathBuf};

pub(crate) type Status = c_int;
pub(crate) type FnInstantiate = unsafe extern "C" fn(
    fmi2String,
    c_int,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
pub(crate) type FnFreeInstance = unsafe extern "C" fn(fmi2Component);
pub(crate) type FnComponent = unsafe extern "C" fn(fmi2Component) -> Status;
pub(crate) type FnString = unsafe extern "C" fn() -> *const c_char;
pub(crate) type FnSetDebugLogging =
    unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> Status;
pub(crate) type FnSetupExperiment =
    unsafe extern "C" fn(fmi2Component, fmi2Boolean, f64, f64, fmi2Boolean, f64) -> Status;
pub(crate) type FnGet<T> =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut T) -> Status;
pub(crate) type FnSet<T> =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const T) -> Status;
pub(crate) type FnGetState = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> Status;
pub(crate) type FnSetState = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> Status;
pub(crate) type FnStateSize =
    unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> Status;
pub(crate) type FnSerialize =
    unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> Status;
pub(crate) type FnDeserialize =
    unsafe extern "C" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> Status;
pub(crate) type FnDoStep = unsafe extern "C" fn(fmi2Component, f64, f64, fmi2Boolean) -> Status;
pub(crate) type FnRealStatus = unsafe extern "C" fn(fmi2Component, c_int, *mut f64) -> Status;
pub(crate) type FnBooleanStatus =
    unsafe extern "C" fn(fmi2Component, c_int, *mut fmi2Boolean) -> Status;

/// The resolved FMI 2.0 functions.
#[derive(Clone, Copy)]
pub(crate) struct Functions {
    pub get_types_platform: FnString,
    pub get_version: FnString,
    pub set_debug_logging: FnSetDebugLogging,
    pub instantiate: FnInstantiate,
    pub free_instance: FnFreeInstance,
    pub setup_experiment: FnSetupExperiment,
    pub enter_initialization_mode: FnComponent,
    pub exit_initialization_mode: FnComponent,
    pub terminate: FnComponent,
    pub reset: FnComponent,
    pub get_real: FnGet<fmi2Real>,
    pub get_integer: FnGet<fmi2Integer>,
    pub get_boolean: FnGet<fmi2Boolean>,
    pub get_string: FnGet<fmi2String>,
    pub set_real: FnSet<fmi2Real>,
    pub set_integer: FnSet<fmi2Integer>,
    pub set_boolean: FnSet<fmi2Boolean>,
    pub set_string: FnSet<fmi2String>,
    pub get_fmu_state: FnGetState,
    pub set_fmu_state: FnSetState,
    pub free_fmu_state: FnGetState,
    pub serialized_fmu_state_size: FnStateSize,
    pub serialize_fmu_state: FnSerialize,
    pub deserialize_fmu_state: FnDeserialize,
    pub do_step: FnDoStep,
    pub get_real_status: FnRealStatus,
    pub get_boolean_status: FnBooleanStatus,
}

/// An FMU shared library with its FMI 2.0 functions resolved.
pub struct Library {
    pub(crate) fns: Functions,
    path: PathBuf,
    // Kept last: the function pointers above must not outlive the loaded library.
    _lib: libloading::Library,
}

impl std::fmt::Debug for Library {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Library").field("path", &self.path).finish()
    }
}

/// Convert a returned status value (`None`: not a valid `fmi2Status`).
pub(crate) fn status(s: Status) -> Option<fmi2Status> {
    use fmi2Status::*;
    Some(match s {
        0 => fmi2OK,
        1 => fmi2Warning,
        2 => fmi2Discard,
        3 => fmi2Error,
        4 => fmi2Fatal,
        5 => fmi2Pending,
        _ => return None,
    })
}

impl Library {
    /// Load `path` and resolve every FMI 2.0 function the master uses; a missing one is an
    /// error naming the symbol.
    pub fn load(path: &Path) -> Result<Library> {
        // SAFETY: loading a library runs its initialisers; an FMU is trusted native code by
        // the nature of FMI (the master executes it anyway).
        let lib = unsafe { libloading::Library::new(path) }.map_err(|e| Error::Library {
            path: path.to_path_buf(),
            message: format!("cannot load the FMU's shared library: {e}"),
        })?;
        macro_rules! sym {
            ($name:literal) => {{
                // SAFETY: the symbol is an FMI 2.0 function whose C signature is the type of
                // the field it is stored in (fmi2FunctionTypes.h); statuses are read as int.
                let s = unsafe { lib.get(concat!($name, "\0").as_bytes()) }.map_err(|e| {
                    Error::Library {
                        path: path.to_path_buf(),
                        message: format!("the library does not export {}: {e}", $name),
                    }
                })?;
                *s
            }};
        }
        let fns = Functions {
            get_types_platform: sym!("fmi2GetTypesPlatform"),
            get_version: sym!("fmi2GetVersion"),
            set_debug_logging: sym!("fmi2SetDebugLogging"),
            instantiate: sym!("fmi2Instantiate"),
            free_instance: sym!("fmi2FreeInstance"),
            setup_experiment: sym!("fmi2SetupExperiment"),
            enter_initialization_mode: sym!("fmi2EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi2ExitInitializationMode"),
            terminate: sym!("fmi2Terminate"),
            reset: sym!("fmi2Reset"),
            get_real: sym!("fmi2GetReal"),
            get_integer: sym!("fmi2GetInteger"),
            get_boolean: sym!("fmi2GetBoolean"),
            get_string: sym!("fmi2GetString"),
            set_real: sym!("fmi2SetReal"),
            set_integer: sym!("fmi2SetInteger"),
            set_boolean: sym!("fmi2SetBoolean"),
            set_string: sym!("fmi2SetString"),
            get_fmu_state: sym!("fmi2GetFMUstate"),
            set_fmu_state: sym!("fmi2SetFMUstate"),
            free_fmu_state: sym!("fmi2FreeFMUstate"),
            serialized_fmu_state_size: sym!("fmi2SerializedFMUstateSize"),
            serialize_fmu_state: sym!("fmi2SerializeFMUstate"),
            deserialize_fmu_state: sym!("fmi2DeSerializeFMUstate"),
            do_step: sym!("fmi2DoStep"),
            get_real_status: sym!("fmi2GetRealStatus"),
            get_boolean_status: sym!("fmi2GetBooleanStatus"),
        };
        let lib = Library {
            fns,
            path: path.to_path_buf(),
            _lib: lib,
        };
        let platform = lib.types_platform();
        if platform != "default" {
            return Err(Error::Library {
                path: path.to_path_buf(),
                message: format!(
                    "fmi2GetTypesPlatform returned \"{platform}\", expected \"default\""
                ),
            });
        }
        let version = lib.version();
        if !version.starts_with("2.") {
            return Err(Error::Library {
                path: path.to_path_buf(),
                message: format!("fmi2GetVersion returned \"{version}\", expected \"2.0\""),
            });
        }
        Ok(lib)
    }

    /// Path of the loaded library.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `fmi2GetTypesPlatform()`.
    pub fn types_platform(&self) -> String {
        // SAFETY: the function takes no argument and returns a static C string or NULL.
        unsafe { c_string((self.fns.get_types_platform)()) }
    }

    /// `fmi2GetVersion()`.
    pub fn version(&self) -> String {
        // SAFETY: as above.
        unsafe { c_string((self.fns.get_version)()) }
    }
}

/// Copy a C string (NULL: empty).
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string valid for the duration of the call.
pub(crate) unsafe fn c_string(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: guaranteed by the caller.
        unsafe { std::ffi::CStr::from_ptr(p) }
            .to_string_lossy()
            .into_owned()
    }
}
