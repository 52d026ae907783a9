//! Annular Rijke tube (Gelbert, Moeck, Paschereit, King 2012): the acoustic network model,
//! the modal LQG controller design, and FMI 2.0 Co-Simulation export.

pub mod experiment;
pub mod fmi2;
pub mod fmu;
#[cfg(feature = "master")]
pub mod master;
pub mod plot;
