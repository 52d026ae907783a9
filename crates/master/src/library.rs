//! Loading an FMU's shared library and resolving the functions of its FMI version, through
//! the one function table of `rijke-fmi-sys` (statuses read as `int`, so that a misbehaving
//! FMU returning an out-of-range value cannot cause undefined behaviour).

use super::description::FmiVersion;
use super::error::{Error, Result};
use rijke_fmi_sys::{fmi2, fmi3};
use std::ffi::c_char;
use std::path::{Path, PathBuf};

/// The resolved functions of one FMI version. Copied once into each instance, so that a
/// call is one indirect jump (the size difference of the two tables is irrelevant).
#[derive(Clone, Copy)]
#[allow(clippy::large_enum_variant)]
pub(crate) enum Api {
    V2(fmi2::Functions),
    V3(fmi3::Functions),
}

/// An FMU shared library with its FMI functions resolved.
pub struct Library {
    pub(crate) api: Api,
    path: PathBuf,
    // Kept last: the function pointers above must not outlive the loaded library.
    _lib: libloading::Library,
}

impl std::fmt::Debug for Library {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Library").field("path", &self.path).finish()
    }
}

impl Library {
    /// Load `path` and resolve every function of `version`; a missing one is an error
    /// naming the symbol. Checks what the library says its version (and, for FMI 2.0, its
    /// types platform) is.
    pub fn load(path: &Path, version: FmiVersion) -> Result<Library> {
        let err = |message: String| Error::Library {
            path: path.to_path_buf(),
            message,
        };
        // SAFETY: loading a library runs its initialisers; an FMU is trusted native code by
        // the nature of FMI (the master executes it anyway).
        let lib = unsafe { libloading::Library::new(path) }
            .map_err(|e| err(format!("cannot load the FMU's shared library: {e}")))?;
        // SAFETY: the library is an FMU of `version`, whose symbols have the C signatures of
        // that version's standard (the types of the table's fields).
        let api = match version {
            FmiVersion::V2 => Api::V2(unsafe { fmi2::Functions::load(&lib) }.map_err(err)?),
            FmiVersion::V3 => Api::V3(unsafe { fmi3::Functions::load(&lib) }.map_err(err)?),
        };
        let lib = Library {
            api,
            path: path.to_path_buf(),
            _lib: lib,
        };
        let v = lib.version();
        match version {
            FmiVersion::V2 => {
                let platform = lib.types_platform();
                if platform != "default" {
                    return Err(err(format!(
                        "fmi2GetTypesPlatform returned \"{platform}\", expected \"default\""
                    )));
                }
                if !v.starts_with("2.") {
                    return Err(err(format!(
                        "fmi2GetVersion returned \"{v}\", expected \"2.0\""
                    )));
                }
            }
            FmiVersion::V3 => {
                if !v.starts_with("3.") {
                    return Err(err(format!(
                        "fmi3GetVersion returned \"{v}\", expected \"3.0\""
                    )));
                }
            }
        }
        Ok(lib)
    }

    /// Path of the loaded library.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The FMI version of the loaded functions.
    pub fn fmi_version(&self) -> FmiVersion {
        match self.api {
            Api::V2(_) => FmiVersion::V2,
            Api::V3(_) => FmiVersion::V3,
        }
    }

    /// `fmi2GetTypesPlatform()` (FMI 3.0 has none: empty).
    pub fn types_platform(&self) -> String {
        match &self.api {
            // SAFETY: the function takes no argument and returns a static C string or NULL.
            Api::V2(f) => unsafe { c_string((f.get_types_platform)()) },
            Api::V3(_) => String::new(),
        }
    }

    /// `fmi2GetVersion()` / `fmi3GetVersion()`.
    pub fn version(&self) -> String {
        // SAFETY: the functions take no argument and return a static C string or NULL.
        unsafe {
            c_string(match &self.api {
                Api::V2(f) => (f.get_version)(),
                Api::V3(f) => (f.get_version)(),
            })
        }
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
