//! The paper's closed-loop runs (Sect. 6.1 simulation, Sect. 6.2 experiment): scenarios,
//! measured criteria and figures.

pub mod analysis;
pub mod report;
pub mod rigs;
pub mod scenario;
pub mod study;
pub mod through_master;
