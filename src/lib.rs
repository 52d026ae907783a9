//! The command-line tool's library: the paper's closed-loop runs ([`experiment`]), FMU
//! packaging ([`package`]), the SSP package of the loop ([`ssp`]), the FMI cross-check
//! folder ([`cross_check`]) and figures ([`plot`]). The model lives in `rijke-model`, the FMU
//! models in `rijke-fmu-models`, the FMI faces in `rijke-fmi-export`, the master in
//! `rijke-master`.

pub mod commands;
pub mod cross_check;
pub mod experiment;
pub mod package;
pub mod plot;
pub mod ssp;
