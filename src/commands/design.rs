//! `rijke design`: the modal LQG design (paper Sect. 4), three sampled controllers written as
//! JSON, with its verification (orders, Hankel singular values, residuals, the complete
//! loop's eigenvalues) and optionally Figs. 9-10.

use super::args::ModelOpts;
use crate::plot::{write_png, Panel, Series};
use anyhow::{Context, Result};
use clap::Args;
use rijke_model::control::closed_loop::Summary;
use rijke_model::control::report::{complete_loop, mode_poles, mode_responses};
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
    #[command(flatten)]
    pub choices: DesignChoices,
}

/// The design's choices; the defaults are the paper's (Sect. 4).
#[derive(Args, Clone, Debug)]
pub struct DesignChoices {
    /// `lqry` output weight Q.
    #[arg(
        long = "q",
        allow_negative_numbers = true,
        value_name = "Q",
        default_value_t = 1.0
    )]
    pub q: f64,
    /// `lqry` input weight R.
    #[arg(
        long = "r",
        allow_negative_numbers = true,
        value_name = "R",
        default_value_t = 1.0
    )]
    pub r: f64,
    /// Kalman process-noise intensity Qn (at the plant input).
    #[arg(
        long = "qn",
        allow_negative_numbers = true,
        value_name = "QN",
        default_value_t = 10000.0
    )]
    pub qn: f64,
    /// Kalman measurement-noise intensity Rn.
    #[arg(
        long = "rn",
        allow_negative_numbers = true,
        value_name = "RN",
        default_value_t = 1.0
    )]
    pub rn: f64,
    /// Order of the reduced modal models (balanced truncation, the unstable part kept).
    #[arg(long, value_name = "N", default_value_t = 12)]
    pub order: usize,
    /// Controller sample rate (Hz).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "HZ",
        default_value_t = 8192.0
    )]
    pub rate: f64,
    /// Discretisation of the continuous controllers.
    #[arg(long, value_enum, default_value = "tustin")]
    pub method: MethodArg,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum MethodArg {
    Tustin,
    Zoh,
}

impl DesignChoices {
    /// The options, checked: a bad value is named (`--rate 100`).
    pub fn options(&self) -> Result<rijke_model::control::DesignOptions> {
        use rijke_model::control::discrete::Method;
        let o = rijke_model::control::DesignOptions {
            weights: rijke_model::control::synth::Weights {
                order: self.order,
                q: self.q,
                r: self.r,
                qn: self.qn,
                rn: self.rn,
            },
            sample_rate_hz: self.rate,
            method: match self.method {
                MethodArg::Tustin => Method::Tustin,
                MethodArg::Zoh => Method::Zoh,
            },
        };
        o.validate().map_err(|e| {
            let flag = if e.starts_with("sample rate") {
                format!("--rate {}", self.rate)
            } else if e.starts_with("reduced order") {
                format!("--order {}", self.order)
            } else {
                let name = e.split(' ').next().unwrap_or("").to_lowercase();
                let value = match name.as_str() {
                    "q" => self.q,
                    "r" => self.r,
                    "qn" => self.qn,
                    _ => self.rn,
                };
                format!("--{name} {value}")
            };
            anyhow::anyhow!("{flag}: {e}")
        })?;
        Ok(o)
    }
}

/// `a+bi` of a pole in 1/s with its frequency in Hz.
fn pole_text(z: &num_complex::Complex64) -> String {
    format!(
        "{:+.2}{:+.0}i ({:.1} Hz)",
        z.re,
        z.im,
        z.im / (2.0 * std::f64::consts::PI)
    )
}

fn row(name: &str, cells: impl IntoIterator<Item = String>) -> String {
    let mut line = format!("  {name:<28}");
    for c in cells {
        line.push_str(&format!("{c:>26}"));
    }
    line
}

fn loop_rows(name: &str, s: &Summary) {
    println!(
        "  {name}: {} eigenvalues, {} structural zeros excluded, largest growth rate {:.3} 1/s",
        s.n, s.structural_zeros, s.max_growth_rate
    );
    let least: Vec<String> = s.least_damped.iter().take(4).map(pole_text).collect();
    println!("    least damped: {}", least.join(", "));
}

pub fn run(args: &DesignArgs) -> Result<()> {
    let p = args.model.params()?;
    let options = args.choices.options()?;
    let d = rijke_model::control::design_with_options(&p, &options).map_err(|e| {
        if e.contains("order") {
            anyhow::anyhow!("--order {}: {e}", options.weights.order)
        } else {
            anyhow::anyhow!(e)
        }
    })?;
    std::fs::write(&args.out, serde_json::to_string_pretty(&d)?)
        .with_context(|| format!("cannot write --out {}", args.out.display()))?;
    println!(
        "{}: {} sampled controllers ({:?}, {} Hz), plant hash {}\n",
        args.out.display(),
        d.modes.len(),
        d.method,
        d.sample_rate_hz,
        d.plant_hash
    );
    let cols = |f: &dyn Fn(&rijke_model::control::ModeDesign) -> String| -> Vec<String> {
        d.modes.iter().map(f).collect()
    };
    println!("{}", row("", cols(&|m| m.label.clone())));
    println!("orders (states)");
    println!(
        "{}",
        row(
            "projection (Eq. 17)",
            cols(&|m| m.orders.projection.to_string())
        )
    );
    println!(
        "{}",
        row(
            "symmetry block",
            cols(&|m| m.orders.symmetry_block.to_string())
        )
    );
    println!(
        "{}",
        row("minimal", cols(&|m| m.orders.minimal.to_string()))
    );
    println!(
        "{}",
        row(
            "staircase minreal (check)",
            cols(&|m| m.orders.staircase_minreal.to_string())
        )
    );
    println!(
        "{}",
        row(
            "reduced (balanced)",
            cols(&|m| m.orders.reduced.to_string())
        )
    );
    println!(
        "{}",
        row("unstable", cols(&|m| m.orders.n_unstable.to_string()))
    );
    println!("relative residuals");
    let e = |x: f64| format!("{x:.1e}");
    println!(
        "{}",
        row(
            "Lyapunov, controllability",
            cols(&|m| e(m.continuous.residuals.lyap.0))
        )
    );
    println!(
        "{}",
        row(
            "Lyapunov, observability",
            cols(&|m| e(m.continuous.residuals.lyap.1))
        )
    );
    println!(
        "{}",
        row("LQR Riccati", cols(&|m| e(m.continuous.residuals.care_lqr)))
    );
    println!(
        "{}",
        row(
            "Kalman Riccati",
            cols(&|m| e(m.continuous.residuals.care_kalman))
        )
    );
    println!("poles (1/s, upper half plane)");
    let poles: Vec<_> = d
        .modes
        .iter()
        .map(mode_poles)
        .collect::<Result<_, _>>()
        .map_err(anyhow::Error::msg)?;
    let pick = |v: &[num_complex::Complex64], k: usize| v.get(k).map(pole_text).unwrap_or_default();
    println!(
        "{}",
        row(
            "unstable (reduced plant)",
            poles.iter().map(|p| pick(&p.unstable, 0))
        )
    );
    println!(
        "{}",
        row(
            "regulator A-BK, least damped",
            poles.iter().map(|p| pick(&p.regulator, 0))
        )
    );
    println!(
        "{}",
        row(
            "estimator A-LC, least damped",
            poles.iter().map(|p| pick(&p.estimator, 0))
        )
    );
    println!(
        "{}",
        row(
            "estimator A-LC, fastest |s|",
            poles.iter().map(|p| {
                let m = p.estimator.iter().map(|z| z.norm()).fold(0.0, f64::max);
                format!("{m:.0} rad/s")
            })
        )
    );
    println!("Hankel singular values of the stable part (first 8)");
    for m in &d.modes {
        let h: Vec<String> = m
            .continuous
            .hankel_sv
            .iter()
            .take(8)
            .map(|x| format!("{x:.4}"))
            .collect();
        println!("  {:<28}{}", m.label, h.join("  "));
    }
    let check = complete_loop(&p, &d).map_err(anyhow::Error::msg)?;
    println!("complete loop (the 976-state plant with all three controllers)");
    loop_rows("continuous", &check.continuous);
    loop_rows(
        &format!("sampled at {} Hz", d.sample_rate_hz),
        &check.sampled,
    );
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
