//! `rijke freqresp`: magnitude and phase of one input-output pair (the paper's Fig. 7).

use super::args::{non_negative, number, positive, ModelOpts};
use crate::plot::{write_png, Panel, Series};
use anyhow::{bail, Result};
use clap::Args;
use rijke_model::lti::freq::{bode, linspace};
use rijke_model::rig::analysis::frequency_response;
use rijke_model::rig::network;
use std::path::PathBuf;

#[derive(Args, Clone, Debug)]
pub struct FreqrespArgs {
    #[command(flatten)]
    pub model: ModelOpts,
    /// Input signal: v_act[1..6], n[k], d[k], or a modal input v_act[5c].
    #[arg(long, default_value = "v_act[1]")]
    pub input: String,
    /// Output signal: p_mic[1..12], u_us[k], or a modal output p_mic[5c].
    #[arg(long, default_value = "p_mic[2]")]
    pub output: String,
    #[arg(long, default_value = "100", allow_hyphen_values = true)]
    pub fmin: String,
    #[arg(long, default_value = "1000", allow_hyphen_values = true)]
    pub fmax: String,
    #[arg(long, default_value_t = 901)]
    pub n: usize,
    #[arg(long, default_value = "400", allow_hyphen_values = true)]
    pub speaker_gain: String,
    #[arg(long)]
    pub json: bool,
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
}

/// The unit of a signal of the network: speaker voltages (V), microphone pressures (Pa),
/// velocities (m/s: noise and dead-zone inputs, grid inputs u_us).
fn unit_of(signal: &str) -> &'static str {
    match signal.split('[').next().unwrap_or("") {
        "v_act" => "V",
        "p_mic" => "Pa",
        _ => "(m/s)",
    }
}

pub fn run(args: &FreqrespArgs) -> Result<()> {
    let (input, output, json, plot) = (&args.input, &args.output, args.json, &args.plot);
    let fmin = non_negative("--fmin", &args.fmin)?;
    let fmax = number("--fmax", &args.fmax)?;
    if fmax <= fmin {
        bail!("--fmax '{}': must be greater than --fmin {fmin}", args.fmax);
    }
    let n = args.n;
    if n == 0 {
        bail!("--n {n}: must be at least 1");
    }
    let speaker_gain = positive("--speaker-gain", &args.speaker_gain)?;
    let p = args.model.params()?;
    let net = network::build(&p, speaker_gain).map_err(anyhow::Error::msg)?;
    let f = linspace(fmin, fmax, n);
    let h = frequency_response(&net, input, output, &f).map_err(anyhow::Error::msg)?;
    let (mag, phase) = bode(&h);
    let unit = format!("{}/{}", unit_of(output), unit_of(input));
    if json {
        println!(
            "{}",
            serde_json::json!({"freq_hz": f, "mag_db": mag, "mag_reference": format!("1 {unit}"),
                "phase_deg": phase})
        );
    } else {
        let mag_head = format!("|H| (dB re 1 {unit})");
        println!("{:>10} {mag_head:>22} {:>12}", "f (Hz)", "phase (deg)");
        let stride = (n / 40).max(1);
        for k in (0..n).step_by(stride) {
            println!("{:>10.2} {:>22.3} {:>12.2}", f[k], mag[k], phase[k]);
        }
    }
    if let Some(path) = plot {
        let m = Panel::new(
            &format!("{output} / {input}: magnitude"),
            "frequency (Hz)",
            &format!("magnitude (dB re 1 {unit})"),
        )
        .with(Series::line(
            "",
            f.iter().copied().zip(mag.iter().copied()).collect(),
        ));
        let ph = Panel::new(
            &format!("{output} / {input}: phase"),
            "frequency (Hz)",
            "phase (deg)",
        )
        .with(Series::line(
            "",
            f.iter().copied().zip(phase.iter().copied()).collect(),
        ));
        write_png(path, 900, 350, &[m, ph]).map_err(anyhow::Error::msg)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}
