//! The annular Rijke tube of Gelbert, Moeck, Paschereit and King (2012) as a library: the
//! state-space toolkit, the acoustic network model, the time-domain plant and the modal LQG
//! controller design. No FMI, CLI or plotting dependencies: the FMU models, the master and
//! the command-line tool build on this crate.

pub mod control;
pub mod lti;
pub mod plant;
pub mod rig;
