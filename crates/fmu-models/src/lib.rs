//! The two FMU models, free of FMI plumbing (that lives in `rijke-fmi-export`): the plant
//! [`plant::AnnularRijke`] and the controllers [`controller::ModalLqg`]. Each declares its
//! variables once with `variables!`; the crates under `fmus/` export them as FMI 2.0 and
//! FMI 3.0 from one binary with one macro line per version.
//!
//! To add a variable: one line in the model's `variables!` block (name, type, causality,
//! unit, start, range, description) and its use in the model's equations; then regenerate
//! the checked-in descriptions (`UPDATE_MODEL_DESCRIPTION=1 cargo test --test
//! model_descriptions`).

pub mod controller;
pub mod plant;
