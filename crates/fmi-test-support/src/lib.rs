//! Test support for the FMU crates (`fmus/*`): everything their C-ABI tests and the valgrind
//! example need to call an FMU exactly as a master does.
//!
//! * [`build`]: locate or build an FMU crate's cdylib in the test's own target directory and
//!   profile, load it once per process.
//! * [`fmi2`] and [`fmi3`]: an FMU handle per version, loaded through the one loader of the
//!   workspace, [`rijke_fmi_sys::fmi2::Functions::load`] and
//!   [`rijke_fmi_sys::fmi3::Functions::load`], with a log recorder and helpers for the
//!   calling sequence, get/set of every type and the FMU-state functions. Statuses are the
//!   raw `c_int` of the tables, so an out-of-range status is observed, not undefined.
//! * [`blob`]: crafting serialized FMU states (through `rijke_fmi_export::core::snapshot`
//!   and `core::hash::checksum64`, never a second implementation of the format).
//! * [`mem`]: resident set size; [`rng`]: the deterministic generator of the fuzzers.
//! * [`fmi3::suite`]: the FMI 3.0 reliability suite, run by each FMU crate on its own model.
//!
//! x86_64 Linux only (the FMI 2.0 logger trick, `/proc/self/statm`, `malloc_trim`).
#![deny(unsafe_op_in_unsafe_fn)]
// The helpers hand FMU-state and callback pointers to the FMU unchecked on purpose: the FMU
// must validate every FMU-state pointer against its own live states before any use (which
// is what the tests exercise, with NULL, freed and foreign pointers), and the callback
// structs come from `callbacks()` or are NULL.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

pub mod blob;
pub mod build;
pub mod fmi2;
pub mod fmi3;
pub mod log;
pub mod mem;
pub mod rng;

pub use build::{build_other, file_uri, own_so, profile_dir, so_path};
pub use log::{Entry, Recorder};
pub use mem::{fix_mmap_threshold, page_size, rss_pages, rss_pages_trimmed};
pub use rng::Rng;

use rijke_fmi_export::Layout;

/// Scalar index (the FMI 2.0 value reference) of `name` (e.g. `"p_mic[3]"`) in a layout.
pub fn vr_in(layout: &Layout, name: &str) -> u32 {
    (0..layout.scalars.len() as u32)
        .find(|&v| layout.lookup(v).map(|(d, e)| d.element_name(e)).as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no variable {name}"))
}
