//! Modal LQG controller design (paper Sect. 4, spec section 6) and its runtime.

pub mod closed_loop;
pub mod design;
pub mod discrete;
pub mod modal;
pub mod projection;
pub mod report;
pub mod synth;

pub use design::{design, design_with, design_with_options, Design, DesignOptions, ModeDesign};
pub mod runtime;
