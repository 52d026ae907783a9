//! FMU export for FMI 2.0 and FMI 3.0 Co-Simulation from one set of declarations.
//!
//! A model crate is a `cdylib` with
//!
//! 1. one [`variables!`] block (the single source of truth for every variable: Rust field,
//!    value references, start/min/max/unit, causality, model-description entries),
//! 2. a struct implementing [`CoSimModel`] (equations only: no C types, no state machine),
//! 3. one line per FMI version: `rijke_fmi_export::export_fmi2!(MyModel);` and
//!    `rijke_fmi_export::export_fmi3!(MyModel);` (both in the same binary),
//! 4. a one-line `build.rs` linking with `-z nodelete`:
//!    `println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");`
//!
//! and [`fmi2::model_description_xml`] / [`fmi3::model_description_xml`] with
//! [`package`] (feature `package`) produce the FMUs.
//!
//! Layout: [`core`] is version-neutral (declarations, model trait, calling-sequence rules,
//! FMU-state format); [`fmi2`] and [`fmi3`] are the two faces (C ABI glue, export macro,
//! description builder, each version's state names and masks). A third face would be one
//! more module beside them.
#![deny(unsafe_op_in_unsafe_fn)]

mod cabi;
pub mod core;
mod describe;
pub mod fmi2;
pub mod fmi3;
#[cfg(feature = "package")]
pub mod package;

pub use crate::core::instance::TIME_TOL;
pub use crate::core::machine::State;
pub use crate::core::model::{
    units, BaseUnit, CoSimModel, Context, DefaultExperiment, Experiment, ModelInfo, Status,
    StepResult, UnitDef, LAYER_LOG_CATEGORIES,
};
pub use crate::core::vars::{
    Causality, Initial, Layout, ScalarMut, Start, Value, VarDecl, VarKind, VarSlot, Variability,
    Variables,
};

/// Consistency checks of a model's declarations and info (both faces' descriptions are
/// built from them): legal combinations, start values, units declared, log categories
/// unique, identifier usable as a file name. Returns every problem.
pub fn check_model<M: CoSimModel>() -> Result<(), Vec<String>> {
    let layout = Layout::new(<M::Vars as Variables>::declarations());
    let mut errs = layout.check().err().unwrap_or_default();
    let info: &ModelInfo = &M::INFO;
    let id = info.model_identifier;
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        errs.push(format!(
            "modelIdentifier '{id}' must be non-empty and use only [A-Za-z0-9_]"
        ));
    }
    for d in &layout.decls {
        if let Some(u) = d.unit {
            if !info.units.iter().any(|x| x.name == u) {
                errs.push(format!(
                    "variable '{}': unit '{u}' is not in ModelInfo::units",
                    d.name
                ));
            }
        }
        if d.name == "time" {
            errs.push("variable 'time' is reserved for FMI 3.0's independent variable".into());
        }
    }
    let mut cats: Vec<&str> = LAYER_LOG_CATEGORIES.to_vec();
    for (c, _) in info.log_categories {
        if cats.contains(c) {
            errs.push(format!("log category '{c}' declared twice"));
        }
        cats.push(c);
    }
    if errs.is_empty() {
        Ok(())
    } else {
        Err(errs)
    }
}
