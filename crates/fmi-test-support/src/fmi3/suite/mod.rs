//! The FMI 3.0 reliability suite, shared by the three FMUs: each FMU crate describes its
//! model in a [`Subject`] and calls one function of this module per test.
//!
//! What the FMI 3.0 face promises (see `rijke_fmi_export::fmi3`): value reference 0 is the
//! independent `time`, declaration k has k + 1; states Instantiated, InitializationMode,
//! StepMode, Terminated; every call returning fmi3Error enters Terminated, from where Reset,
//! the FMU-state functions and the getters work; a discarded step leaves the instance as it
//! was; functions of other interfaces return fmi3Error with a log message.

mod assert;
mod description;
mod errors;
mod exports;
mod fmu_states;
mod fuzz;
mod load;
mod pointers;
mod references;
mod states;
mod subject;

pub use self::assert::{assert_rejected, assert_terminated};
pub use self::description::description_matches;
pub use self::errors::{logging, terminated_after_error};
pub use self::exports::{exports, instantiate_arguments};
pub use self::fmu_states::fmu_states;
pub use self::fuzz::fuzz;
pub use self::load::{cycles_and_rss, faces_agree, threads};
pub use self::pointers::null_pointers;
pub use self::references::{bad_references, bad_values};
pub use self::states::{call_valid, drive, legal, matrix_functions, misuse_matrix, St, STATES};
pub use self::subject::{resource_path, Foreign, Subject};
