//! The version-neutral core: variable declarations ([`vars`], [`variables!`](crate::variables)),
//! the model trait ([`model`]), the calling-sequence states and rules ([`machine`]), the
//! instance logic shared by both faces ([`instance`], parametrised by a [`face::Face`]) and
//! the FMU-state format ([`snapshot`]). Nothing here knows a C type.
//!
//! Dependencies run one way: `vars` <- `machine`, `model` <- `snapshot` <- `instance`;
//! `hash` and `uri` stand alone.

pub mod face;
pub mod hash;
pub mod instance;
pub mod machine;
mod macros;
pub mod model;
pub mod snapshot;
pub mod uri;
pub mod vars;
