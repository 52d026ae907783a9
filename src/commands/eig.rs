//! `rijke eig`: all eigenvalues of the complete model, with the half-wave family of Fig. 12.

use super::args::ModelOpts;
use crate::plot::{write_png, Panel, Series};
use anyhow::Result;
use clap::Args;
use rijke_model::rig::analysis::{eigen_rows, half_wave_family, paper_frequency};
use std::path::PathBuf;

#[derive(Args, Clone, Debug)]
pub struct EigArgs {
    #[command(flatten)]
    pub model: ModelOpts,
    /// Print every eigenvalue with freq_hz >= 0 as JSON.
    #[arg(long)]
    pub json: bool,
    /// Scatter plot of growth rate against frequency.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
}

pub fn run(args: &EigArgs) -> Result<()> {
    let (json, plot) = (args.json, &args.plot);
    let p = args.model.params()?;
    let rows = eigen_rows(&p).map_err(anyhow::Error::msg)?;
    if json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        let hot = p.tubes[0].t_ds != p.tubes[0].t_us;
        println!(
            "Annular Rijke tube, {} ({} eigenvalues with f >= 0)",
            if hot { "hot" } else { "cold" },
            rows.len()
        );
        println!("\nLow-frequency axial half-wave family (paper Fig. 12):");
        println!(
            "  {:>8} {:>10} {:>14} {:>10}",
            "mode", "f (Hz)", "growth (1/s)", "paper (Hz)"
        );
        for r in half_wave_family(&rows) {
            let paper = if hot {
                paper_frequency(r.m.unwrap_or(99))
            } else {
                None
            };
            println!(
                "  {:>4} m={} {:>10.2} {:>14.4} {:>10}",
                r.trig.unwrap_or("-"),
                r.m.map(|m| m.to_string()).unwrap_or("-".into()),
                r.freq_hz,
                r.growth_rate,
                paper.map(|f| format!("{f:.0}")).unwrap_or_default()
            );
        }
        let zeros = rows.iter().filter(|r| r.kind == "structural zero").count();
        let unstable: Vec<_> = rows
            .iter()
            .filter(|r| r.kind != "structural zero" && r.growth_rate > 0.0)
            .collect();
        println!("\nPade approximants (phase error at 1 kHz):");
        let t = &p.tubes[0];
        let c_us = p.gas.sound_speed(t.t_us);
        let c_ds = p.gas.sound_speed(t.t_ds);
        for (name, tau, n) in [
            (
                "open end round trip 2 xm/c_us",
                2.0 * t.xm / c_us,
                p.pade.open_end,
            ),
            (
                "mic to grid (xg-xm)/c_us",
                (t.xg - t.xm) / c_us,
                p.pade.mic_grid,
            ),
            (
                "grid to annulus (Lt-xg)/c_ds",
                (t.lt - t.xg) / c_ds,
                p.pade.grid_annulus,
            ),
            ("speaker delay", p.speakers.delay, p.pade.speaker),
        ] {
            println!(
                "  {name:<32} tau = {:.4} ms, order {n}: {:.2e} deg",
                tau * 1e3,
                rijke_model::lti::pade::phase_error_deg(tau, n, 1000.0)
            );
        }
        println!("\nStructural zeros (|s| < 1e-3, slug flow, spec section 4): {zeros} with f >= 0");
        println!("Unstable eigenvalues (f >= 0): {}", unstable.len());
        for r in unstable {
            println!(
                "  {} m={} {:.2} Hz, {:+.4} 1/s",
                r.trig.unwrap_or("-"),
                r.m.map(|m| m.to_string()).unwrap_or("-".into()),
                r.freq_hz,
                r.growth_rate
            );
        }
    }
    if let Some(path) = plot {
        let pts: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.freq_hz > 50.0 && r.freq_hz < 1000.0 && r.growth_rate > -100.0)
            .map(|r| (r.freq_hz, r.growth_rate))
            .collect();
        let panel = Panel::new(
            "Eigenvalues of the complete model",
            "frequency (Hz)",
            "growth rate (1/s)",
        )
        .with(Series::scatter("", pts));
        write_png(path, 900, 500, &[panel]).map_err(anyhow::Error::msg)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}
