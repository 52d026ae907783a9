//! Design pipeline timing: model -> three sampled controllers (goal: under 1 s).
//! Run: `cargo bench --bench design`.

use rijke_model::control::design;
use rijke_model::control::modal::minimal_model;
use rijke_model::rig::modal::Azimuthal;
use rijke_model::rig::RigParams;
mod common;
use common::median;

fn main() {
    let p = RigParams::hot();
    let minimal = median(5, || {
        minimal_model(&p, Azimuthal::cos(5), 1.0).unwrap();
        minimal_model(&p, Azimuthal::cos(6), 1.0).unwrap();
    });
    let total = median(5, || {
        design(&p).unwrap();
    });
    println!(
        "minimal modal models (m=5, m=6): {:8.1} ms",
        minimal.as_secs_f64() * 1e3
    );
    println!(
        "whole pipeline (design):         {:8.1} ms",
        total.as_secs_f64() * 1e3
    );
    println!(
        "ratio to the 1 s goal:           {:8.3}",
        total.as_secs_f64()
    );
}
