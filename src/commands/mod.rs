//! The `rijke` subcommands: each module declares its options (clap) and does the work; the
//! binary (`src/bin/rijke.rs`) only parses and dispatches.

// The argument docs are the CLI's help text, written as users type the values
// ('A.p_mic[3]', '<platform>'), not as rustdoc links or markup.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

pub mod args;
pub mod cosim;
pub mod design;
pub mod eig;
pub mod export_ss;
pub mod freqresp;
pub mod package;
pub mod sample;
pub mod simulate;

/// An error that ends `rijke` with its own exit status instead of 1 (`rijke sample`: 3 for
/// a rig that is not physical, so that a study records it instead of failing).
#[derive(Debug)]
pub struct ExitCode {
    pub code: i32,
    pub message: String,
}

impl std::fmt::Display for ExitCode {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ExitCode {}
