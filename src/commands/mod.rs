//! The `rijke` subcommands: each module declares its options (clap) and does the work; the
//! binary (`src/bin/rijke.rs`) only parses and dispatches.

pub mod args;
pub mod cosim;
pub mod design;
pub mod eig;
pub mod export_ss;
pub mod freqresp;
pub mod package;
pub mod simulate;
