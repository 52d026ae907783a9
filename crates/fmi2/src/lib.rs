//! FMI 2.0 Co-Simulation export layer.
//!
//! A model crate is a `cdylib` with
//!
//! 1. one [`variables!`] block (the single source of truth for every variable: Rust field,
//!    value reference, start/min/max/unit, causality, model-description entry),
//! 2. a struct implementing [`CoSimModel`] (equations only: no C types, no state machine),
//! 3. one line `rijke_fmi2::export_fmi2!(MyModel);`,
//! 4. a one-line `build.rs` linking with `-z nodelete`:
//!    `println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");`
//!
//! and [`model_description_xml`] + [`package::write_fmu`] (feature `package`) produce the FMU.
//!
//! See [`vars`] for the value-reference scheme, [`instance`] for the calling-sequence
//! policies, [`state`] for the serialized FMU state format.
#![deny(unsafe_op_in_unsafe_fn)]

mod export;
pub mod ffi;
pub mod instance;
mod macros;
pub mod model;
#[cfg(feature = "package")]
pub mod package;
pub mod state;
pub mod types;
pub mod uri;
pub mod vars;
pub mod xml;

pub use instance::{State, TIME_TOL};
pub use model::{
    units, BaseUnit, CoSimModel, Context, DefaultExperiment, Experiment, ModelInfo, StepResult,
    UnitDef, LAYER_LOG_CATEGORIES,
};
pub use vars::{
    Causality, Initial, ScalarMut, Start, Value, VarDecl, VarKind, VarSlot, Variability, Variables,
};
pub use xml::{check_model, guid, model_description_xml};
