//! `rijke design`: the modal LQG design (paper Sect. 4), three sampled controllers written as
//! JSON, with its verification (orders, Hankel singular values, residuals, the complete
//! loop's eigenvalues) and optionally Figs. 9-10.

use super::args::ModelOpts;
use crate::plot::{write_png, Panel, Series};
use anyhow::{Context, Result};
use clap::Args;
use rijke_model::control::closed_loop::Summary;
use rijke_model::control::report::{complete_loop, mode_responses};
use rijke_model::lti::freq::{bode, linspace};
use std::path::PathBuf;

#[derive(Args, Clone, Debug)]
pub struct DesignArgs {
    #[command(flatten)]
    pub model: ModelOpts,
    #[arg(long, value_name = "FILE.json", default_value = "design.json")]
    pub out: PathBuf,
    /// Directory for fig9.png (full vs reduced modal models) and fig10.png (plant,
    /// controller, closed loop).
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
}

fn loop_text(s: &Summary) -> String {
    let l: Vec<String> = s
        .least_damped
        .iter()
        .take(4)
        .map(|z| format!("{:.2}{:+.1}i", z.re, z.im))
        .collect();
    format!(
        "{} eigenvalues, {} structural zeros, max growth {:.3} 1/s; least damped {}",
        s.n,
        s.structural_zeros,
        s.max_growth_rate,
        l.join(", ")
    )
}

pub fn run(args: &DesignArgs) -> Result<()> {
    let p = args.model.params()?;
    let d = rijke_model::control::design(&p).map_err(anyhow::Error::msg)?;
    std::fs::write(&args.out, serde_json::to_string_pretty(&d)?)
        .with_context(|| format!("cannot write --out {}", args.out.display()))?;
    println!(
        "design written to {} (method {:?}, {} Hz, plant hash {})",
        args.out.display(),
        d.method,
        d.sample_rate_hz,
        d.plant_hash
    );
    for m in &d.modes {
        let o = &m.orders;
        println!(
            "{}: projection {} -> symmetry block {} -> minimal {} (staircase minreal {}) -> reduced {} ({} unstable)",
            m.label, o.projection, o.symmetry_block, o.minimal, o.staircase_minreal, o.reduced, o.n_unstable
        );
        let hsv: Vec<String> = m
            .continuous
            .hankel_sv
            .iter()
            .take(15)
            .map(|x| format!("{x:.4}"))
            .collect();
        println!("  Hankel SVs (stable part): {}", hsv.join(" "));
        println!("  residuals {:?}", m.continuous.residuals);
    }
    let check = complete_loop(&p, &d).map_err(anyhow::Error::msg)?;
    println!(
        "complete loop, continuous: {}",
        loop_text(&check.continuous)
    );
    println!("complete loop, sampled:    {}", loop_text(&check.sampled));
    if let Some(dir) = &args.plot {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create --plot {}", dir.display()))?;
        let f = linspace(100.0, 1000.0, 901);
        let mut fig9 = Vec::new();
        let mut fig10 = Vec::new();
        for r in mode_responses(&p, &d, &f).map_err(anyhow::Error::msg)? {
            let pts = |v: &[f64]| f.iter().copied().zip(v.iter().copied()).collect::<Vec<_>>();
            let (m1, p1) = bode(&r.minimal);
            let (m2, p2) = bode(&r.reduced);
            let (m3, p3) = bode(&r.controller);
            let (m4, p4) = bode(&r.closed_loop);
            let name = &r.label;
            fig9.push(
                Panel::new(&format!("{name}: magnitude"), "f (Hz)", "dB")
                    .with(Series::line(
                        format!("minimal ({})", r.minimal_order),
                        pts(&m1),
                    ))
                    .with(Series::line("reduced (12)", pts(&m2))),
            );
            fig9.push(
                Panel::new(&format!("{name}: phase"), "f (Hz)", "deg")
                    .with(Series::line("minimal", pts(&p1)))
                    .with(Series::line("reduced", pts(&p2))),
            );
            fig10.push(
                Panel::new(&format!("{name}: magnitude"), "f (Hz)", "dB")
                    .with(Series::line("plant (reduced)", pts(&m2)))
                    .with(Series::line("controller", pts(&m3)))
                    .with(Series::line("closed loop (Eq. 18)", pts(&m4))),
            );
            fig10.push(
                Panel::new(&format!("{name}: phase"), "f (Hz)", "deg")
                    .with(Series::line("plant", pts(&p2)))
                    .with(Series::line("controller", pts(&p3)))
                    .with(Series::line("closed loop", pts(&p4))),
            );
        }
        write_png(&dir.join("fig9.png"), 900, 300, &fig9).map_err(anyhow::Error::msg)?;
        write_png(&dir.join("fig10.png"), 900, 300, &fig10).map_err(anyhow::Error::msg)?;
        println!("plots written to {}", dir.display());
    }
    Ok(())
}
