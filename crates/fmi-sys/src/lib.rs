//! FMI 2.0 and FMI 3.0 C types and function tables, written by hand after the standard's
//! headers (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`, `fmi3PlatformTypes.h`,
//! `fmi3FunctionTypes.h`), so that nothing needs bindgen or libclang.
//!
//! Each version lives in its own module. The function tables ([`fmi2::Functions`],
//! [`fmi3::Functions`]) are the importer's view: every status is read as a C `int`, so that
//! an FMU returning an out-of-range value cannot cause undefined behaviour. With the feature
//! `loader` a table is resolved from a shared library in one call; the master, the test
//! harnesses and the examples all load FMUs that way.
#![deny(unsafe_op_in_unsafe_fn)]

pub mod fmi2;
pub mod fmi3;
mod table;

/// A status as returned through a function table (`fmi2Status` / `fmi3Status` as `int`).
pub type RawStatus = std::ffi::c_int;
