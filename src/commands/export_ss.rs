//! `rijke export-ss`: the complete linear model (A, B, C, D, signal names) as JSON.

use super::args::{positive, ModelOpts};
use anyhow::{Context, Result};
use clap::Args;
use rijke_model::rig::network;
use std::path::PathBuf;

#[derive(Args, Clone, Debug)]
pub struct ExportSsArgs {
    #[command(flatten)]
    pub model: ModelOpts,
    /// Speaker gain K (m/(s V)).
    #[arg(long, default_value = "400", allow_hyphen_values = true)]
    pub speaker_gain: String,
    #[arg(long, value_name = "FILE.json")]
    pub out: PathBuf,
}

pub fn run(args: &ExportSsArgs) -> Result<()> {
    let speaker_gain = positive("--speaker-gain", &args.speaker_gain)?;
    let out = &args.out;
    let p = args.model.params()?;
    let net = network::build(&p, speaker_gain).map_err(anyhow::Error::msg)?;
    let rows = |m: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
        (0..m.nrows())
            .map(|i| m.row(i).iter().copied().collect())
            .collect()
    };
    let doc = serde_json::json!({
        "a": rows(&net.ss.a), "b": rows(&net.ss.b), "c": rows(&net.ss.c), "d": rows(&net.ss.d),
        "inputs": net.ss.inputs, "outputs": net.ss.outputs,
        "speaker_gain": speaker_gain, "params": p,
    });
    std::fs::write(out, serde_json::to_string(&doc)?)
        .with_context(|| format!("cannot write --out {}", out.display()))?;
    eprintln!(
        "wrote {} ({} states, {} inputs, {} outputs)",
        out.display(),
        net.ss.order(),
        net.ss.n_inputs(),
        net.ss.n_outputs()
    );
    Ok(())
}
