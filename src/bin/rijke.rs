//! `rijke`: the command-line front end (model eigenvalues, frequency responses, export).

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};
use rijke::plot::{write_png, Panel, Series};
use rijke_model::lti::freq::{bode, linspace};
use rijke_model::rig::analysis::{
    eigen_rows, frequency_response, half_wave_family, paper_frequency,
};
use rijke_model::rig::{network, RigParams};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "rijke",
    version,
    about = "Annular Rijke tube: network model, modal LQG control, FMI 2.0 FMUs"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Args, Clone)]
struct ModelOpts {
    /// Heating grids off (T_ds = T_us everywhere).
    #[arg(long)]
    cold: bool,
    /// Rig parameters as JSON (a serialised `RigParams`; per-tube values allowed).
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
}

impl ModelOpts {
    fn params(&self) -> Result<RigParams> {
        let mut p = match &self.params {
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .with_context(|| format!("cannot read --params {}", path.display()))?;
                serde_json::from_str(&text).with_context(|| {
                    format!("--params {}: not a valid RigParams JSON", path.display())
                })?
            }
            None => RigParams::hot(),
        };
        if self.cold {
            p.set_hot(false);
        }
        p.validate()
            .map_err(|e| anyhow::anyhow!("invalid rig parameters: {e}"))?;
        Ok(p)
    }
}

#[derive(Subcommand)]
enum Command {
    /// The paper's closed-loop runs through the master and the FMUs: Fig. 13 (Sect. 6.1) and
    /// the experiment of Figs. 14-15 (Sect. 6.2). What `cargo run --release` does.
    Simulate(SimulateArgs),
    /// Build the FMU binaries (cargo, profile `fmu`) and write AnnularRijke.fmu and ModalLQG.fmu.
    Package {
        #[arg(long, default_value = "target/fmu")]
        out_dir: PathBuf,
    },
    /// All eigenvalues of the complete model, with the half-wave family of Fig. 12.
    Eig {
        #[command(flatten)]
        model: ModelOpts,
        /// Print every eigenvalue with freq_hz >= 0 as JSON.
        #[arg(long)]
        json: bool,
        /// Scatter plot of growth rate against frequency.
        #[arg(long, value_name = "FILE.png")]
        plot: Option<PathBuf>,
    },
    /// Write the complete linear model (A, B, C, D, signal names) as JSON.
    ExportSs {
        #[command(flatten)]
        model: ModelOpts,
        /// Speaker gain K (m/(s V)).
        #[arg(long, default_value_t = 400.0)]
        speaker_gain: f64,
        #[arg(long, value_name = "FILE.json")]
        out: PathBuf,
    },
    /// Magnitude and phase of one input-output pair (the paper's Fig. 7).
    Freqresp {
        #[command(flatten)]
        model: ModelOpts,
        /// Input signal: v_act[1..6], n[k], d[k], or a modal input v_act[5c].
        #[arg(long, default_value = "v_act[1]")]
        input: String,
        /// Output signal: p_mic[1..12], u_us[k], or a modal output p_mic[5c].
        #[arg(long, default_value = "p_mic[2]")]
        output: String,
        #[arg(long, default_value_t = 100.0)]
        fmin: f64,
        #[arg(long, default_value_t = 1000.0)]
        fmax: f64,
        #[arg(long, default_value_t = 901)]
        n: usize,
        #[arg(long, default_value_t = 400.0)]
        speaker_gain: f64,
        #[arg(long)]
        json: bool,
        #[arg(long, value_name = "FILE.png")]
        plot: Option<PathBuf>,
    },
    /// Modal LQG design (paper Sect. 4): three sampled controllers, written as JSON.
    Design {
        #[command(flatten)]
        model: ModelOpts,
        #[arg(long, value_name = "FILE.json", default_value = "design.json")]
        out: PathBuf,
        /// Directory for fig9.png (full vs reduced modal models) and fig10.png (plant,
        /// controller, closed loop).
        #[arg(long, value_name = "DIR")]
        plot: Option<PathBuf>,
    },
    /// Co-simulate FMI 2.0 Co-Simulation FMUs: fixed communication step, Jacobi exchange,
    /// results as CSV.
    Cosim(CosimArgs),
}

#[derive(Args)]
struct CosimArgs {
    /// The FMUs. Instance names are the model identifiers (the file stems where they clash).
    #[arg(required = true, value_name = "FMU")]
    fmus: Vec<PathBuf>,
    /// Connect an output to an input, 'A.x->B.y' (repeatable). Inputs not connected
    /// explicitly are connected to the output of the same name of another FMU.
    #[arg(long, value_name = "A.x->B.y")]
    connect: Vec<String>,
    /// Connect only what --connect says (no connection by equal names).
    #[arg(long)]
    no_auto_connect: bool,
    /// Start value, 'B.t_on_m6c=4' (repeatable; the instance may be left out when the
    /// variable name is unique).
    #[arg(long, value_name = "A.x=VALUE")]
    start: Vec<String>,
    /// Start time (s).
    #[arg(
        long,
        value_name = "T",
        default_value = "0",
        allow_hyphen_values = true
    )]
    start_time: String,
    /// Stop time (s); default: the DefaultExperiment of the first FMU that has one.
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    stop: Option<String>,
    /// Communication step size (s); default: the DefaultExperiment of the first FMU that has one.
    #[arg(long, value_name = "H", allow_hyphen_values = true)]
    step: Option<String>,
    /// Output CSV ('-': standard output).
    #[arg(long, value_name = "FILE.csv", default_value = "results.csv")]
    out: PathBuf,
    /// Variable to record, 'A.p_mic[3]' or a unique name (repeatable); default: all outputs.
    #[arg(long, value_name = "A.x")]
    record: Vec<String>,
    /// Show progress even on short runs or when stderr is not a terminal.
    #[arg(long)]
    progress: bool,
    /// Switch the FMUs' debug logging on and print all their messages to stderr
    /// (otherwise only warnings are printed; errors end the run with their message).
    #[arg(long)]
    log: bool,
}

#[derive(Args, Clone)]
struct SimulateArgs {
    /// Where fig13.csv/png, fig14.csv/png, fig15.png and summary.json go.
    #[arg(long, default_value = "out")]
    out_dir: PathBuf,
    /// Where the FMUs are (packaged there first if missing or with --repackage).
    #[arg(long, default_value = "target/fmu")]
    fmu_dir: PathBuf,
    #[arg(long)]
    repackage: bool,
    /// Noise seed of the plant.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Noise RMS at each grid's downstream velocity (m/s).
    #[arg(long, default_value_t = 1e-5)]
    noise_rms: f64,
    /// Initial modal amplitudes cos 5, sin 5, cos 6 (Pa), comma separated.
    #[arg(long, default_value = "50,50,100", value_delimiter = ',')]
    a0: Vec<f64>,
    /// Fig. 13 switch-on times of cos 5, sin 5, cos 6 (s); 'off' leaves one off.
    #[arg(long, default_value = "9.0,11.0,4.0", value_delimiter = ',')]
    t_on: Vec<String>,
    /// Fig. 13 duration (s).
    #[arg(long, default_value_t = 15.0)]
    stop: f64,
    /// Experiment (Figs. 14-15) switch-on times of cos 5, sin 5, cos 6 (s).
    #[arg(long, default_value = "11.2,21.4,30.8", value_delimiter = ',')]
    experiment_t_on: Vec<String>,
    /// Initial amplitudes of the experiment's warm-up (cos 5, sin 5, cos 6; Pa).
    #[arg(long, default_value = "50,50,1", value_delimiter = ',')]
    experiment_a0: Vec<f64>,
    /// Experiment duration (s) after its 10 s warm-up.
    #[arg(long, default_value_t = 35.0)]
    experiment_stop: f64,
    /// Only the Fig. 13 run.
    #[arg(long)]
    skip_experiment: bool,
}

fn switch_times(flag: &str, v: &[String]) -> Result<[Option<f64>; 3]> {
    if v.len() != 3 {
        bail!(
            "{flag} needs three values (cos 5, sin 5, cos 6), got {}",
            v.len()
        );
    }
    let mut out = [None; 3];
    for (o, text) in out.iter_mut().zip(v) {
        if text.trim() == "off" {
            continue;
        }
        let t: f64 = text
            .trim()
            .parse()
            .map_err(|_| anyhow::anyhow!("{flag} value '{text}' is not a number or 'off'"))?;
        if !t.is_finite() {
            bail!("{flag} value '{text}' must be finite");
        }
        *o = Some(t);
    }
    Ok(out)
}

fn simulate(args: SimulateArgs) -> Result<()> {
    use rijke::experiment::report::{
        summarise, write_csv, write_spectrum_figure, write_time_figure,
    };
    use rijke::experiment::scenario::Scenario;
    use rijke::experiment::through_master;

    if !(args.noise_rms.is_finite() && args.noise_rms >= 0.0) {
        bail!("--noise-rms {} must be finite and >= 0", args.noise_rms);
    }
    if args.a0.len() != 3 || args.a0.iter().any(|a| !a.is_finite()) {
        bail!(
            "--a0 needs three finite amplitudes (cos 5, sin 5, cos 6), got {:?}",
            args.a0
        );
    }
    if !(args.stop.is_finite() && args.stop > 0.0) {
        bail!("--stop {} must be finite and > 0", args.stop);
    }
    if !(args.experiment_stop.is_finite() && args.experiment_stop > 0.0) {
        bail!(
            "--experiment-stop {} must be finite and > 0",
            args.experiment_stop
        );
    }
    let plant_fmu = args.fmu_dir.join("2.0/AnnularRijke.fmu");
    let ctrl_fmu = args.fmu_dir.join("2.0/ModalLQG.fmu");
    if args.repackage || !plant_fmu.exists() || !ctrl_fmu.exists() {
        eprintln!("packaging the FMUs into {} ...", args.fmu_dir.display());
        rijke::package::package_all(&args.fmu_dir).map_err(anyhow::Error::msg)?;
    }
    std::fs::create_dir_all(&args.out_dir)
        .with_context(|| format!("cannot create --out-dir {}", args.out_dir.display()))?;
    if args.experiment_a0.len() != 3 || args.experiment_a0.iter().any(|a| !a.is_finite()) {
        bail!(
            "--experiment-a0 needs three finite amplitudes (cos 5, sin 5, cos 6), got {:?}",
            args.experiment_a0
        );
    }
    let configure = |mut sc: Scenario, a0: &[f64], t_on: [Option<f64>; 3], stop: f64| {
        sc.plant.noise_seed = args.seed;
        sc.plant.noise_rms = args.noise_rms;
        sc.plant.a0 = [a0[0], a0[1], a0[2]];
        sc.t_on = t_on;
        sc.stop = stop;
        sc
    };
    let mut runs = vec![(
        configure(
            Scenario::simulation(),
            &args.a0,
            switch_times("--t-on", &args.t_on)?,
            args.stop,
        ),
        false,
    )];
    if !args.skip_experiment {
        runs.push((
            configure(
                Scenario::experiment(),
                &args.experiment_a0,
                switch_times("--experiment-t-on", &args.experiment_t_on)?,
                args.experiment_stop,
            ),
            true,
        ));
    }
    let mut summaries = Vec::new();
    for (sc, whole) in runs {
        let pb = indicatif::ProgressBar::new(sc.steps() as u64);
        pb.set_style(
            indicatif::ProgressStyle::with_template(&format!(
                "{} {{bar:40}} {{pos}}/{{len}} steps ({{elapsed}}, eta {{eta}})",
                sc.name
            ))
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        let t0 = std::time::Instant::now();
        let mut tick = |p: rijke_master::Progress| {
            if p.step.is_multiple_of(1024) {
                pb.set_position(p.step as u64);
            }
        };
        let tr = through_master::run(&sc, &plant_fmu, &ctrl_fmu, Some(&mut tick))
            .map_err(anyhow::Error::msg)?;
        pb.finish_and_clear();
        let wall = t0.elapsed().as_secs_f64();
        let base = args.out_dir.join(sc.name);
        write_csv(&base.with_extension("csv"), &tr).map_err(anyhow::Error::msg)?;
        write_time_figure(&base.with_extension("png"), &sc, &tr).map_err(anyhow::Error::msg)?;
        if whole {
            write_spectrum_figure(&args.out_dir.join("fig15.png"), &sc, &tr)
                .map_err(anyhow::Error::msg)?;
        }
        let s = summarise(&sc, &tr, whole);
        println!("{s}");
        println!(
            "  {:.1} s simulated ({} steps) in {wall:.1} s of wall time: {:.2}x real time",
            sc.stop - sc.start,
            sc.steps(),
            (sc.stop - sc.start) / wall
        );
        summaries.push(s);
    }
    let summary_path = args.out_dir.join("summary.json");
    std::fs::write(&summary_path, serde_json::to_string_pretty(&summaries)?)
        .with_context(|| format!("cannot write {}", summary_path.display()))?;
    println!(
        "wrote fig13.csv, fig13.png{} and summary.json to {}",
        if args.skip_experiment {
            ""
        } else {
            ", fig14.csv, fig14.png, fig15.png"
        },
        args.out_dir.display()
    );
    Ok(())
}

fn main() {
    let cli = Cli::parse();
    if let Err(e) = run(cli) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        None => run(Cli::parse_from(["rijke", "simulate"])),
        Some(Command::Simulate(args)) => simulate(args),
        Some(Command::Eig { model, json, plot }) => eig(&model, json, plot),
        Some(Command::Package { out_dir }) => {
            for f in rijke::package::package_all(&out_dir)
                .map_err(anyhow::Error::msg)?
                .all()
            {
                let size = std::fs::metadata(&f).map(|m| m.len()).unwrap_or(0);
                println!("wrote {} ({:.1} kB)", f.display(), size as f64 / 1e3);
            }
            Ok(())
        }
        Some(Command::ExportSs {
            model,
            speaker_gain,
            out,
        }) => export_ss(&model, speaker_gain, out),
        Some(Command::Freqresp {
            model,
            input,
            output,
            fmin,
            fmax,
            n,
            speaker_gain,
            json,
            plot,
        }) => freqresp(
            &model,
            &input,
            &output,
            (fmin, fmax, n),
            speaker_gain,
            json,
            plot,
        ),
        Some(Command::Design { model, out, plot }) => design_cmd(&model, out, plot),
        Some(Command::Cosim(args)) => cosim(args),
    }
}

fn eig(model: &ModelOpts, json: bool, plot: Option<PathBuf>) -> Result<()> {
    let p = model.params()?;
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
        write_png(&path, 900, 500, &[panel]).map_err(anyhow::Error::msg)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

fn export_ss(model: &ModelOpts, speaker_gain: f64, out: PathBuf) -> Result<()> {
    if !(speaker_gain.is_finite() && speaker_gain > 0.0) {
        bail!("--speaker-gain {speaker_gain} must be finite and > 0");
    }
    let p = model.params()?;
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
    std::fs::write(&out, serde_json::to_string(&doc)?)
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

fn freqresp(
    model: &ModelOpts,
    input: &str,
    output: &str,
    (fmin, fmax, n): (f64, f64, usize),
    speaker_gain: f64,
    json: bool,
    plot: Option<PathBuf>,
) -> Result<()> {
    if !(fmin.is_finite() && fmin >= 0.0) {
        bail!("--fmin {fmin} must be finite and >= 0");
    }
    if !(fmax.is_finite() && fmax > fmin) {
        bail!("--fmax {fmax} must be finite and > --fmin {fmin}");
    }
    if n == 0 {
        bail!("--n {n} must be at least 1");
    }
    let p = model.params()?;
    let net = network::build(&p, speaker_gain).map_err(anyhow::Error::msg)?;
    let f = linspace(fmin, fmax, n);
    let h = frequency_response(&net, input, output, &f).map_err(anyhow::Error::msg)?;
    let (mag, phase) = bode(&h);
    if json {
        println!(
            "{}",
            serde_json::json!({"freq_hz": f, "mag_db": mag, "phase_deg": phase})
        );
    } else {
        println!("{:>10} {:>12} {:>12}", "f (Hz)", "|H| (dB)", "phase (deg)");
        let stride = (n / 40).max(1);
        for k in (0..n).step_by(stride) {
            println!("{:>10.2} {:>12.3} {:>12.2}", f[k], mag[k], phase[k]);
        }
    }
    if let Some(path) = plot {
        let title = format!("{output} / {input}");
        let m = Panel::new(&title, "frequency (Hz)", "magnitude (dB)").with(Series::line(
            "",
            f.iter().copied().zip(mag.iter().copied()).collect(),
        ));
        let ph = Panel::new("", "frequency (Hz)", "phase (deg)").with(Series::line(
            "",
            f.iter().copied().zip(phase.iter().copied()).collect(),
        ));
        write_png(&path, 900, 350, &[m, ph]).map_err(anyhow::Error::msg)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

fn design_cmd(model: &ModelOpts, out: PathBuf, plot: Option<PathBuf>) -> Result<()> {
    use num_complex::Complex64;
    use rijke_model::control::closed_loop::{
        continuous, discrete, sampled_plant, speaker_to_mics, summarise,
    };
    use rijke_model::control::modal::minimal_model;
    use rijke_model::lti::eig::eigenvalues;
    use rijke_model::lti::freq::eval;
    let p = model.params()?;
    let d = rijke_model::control::design(&p).map_err(anyhow::Error::msg)?;
    std::fs::write(&out, serde_json::to_string_pretty(&d)?)
        .with_context(|| format!("cannot write --out {}", out.display()))?;
    println!(
        "design written to {} (method {:?}, {} Hz, plant hash {})",
        out.display(),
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
    let net = network::build(&p, d.actuation_scale).map_err(anyhow::Error::msg)?;
    let plant = speaker_to_mics(&net).map_err(anyhow::Error::msg)?;
    let ctrls: Vec<_> = d
        .modes
        .iter()
        .map(|m| (m.pattern, m.continuous.controller()))
        .collect();
    let refs: Vec<_> = ctrls.iter().map(|(a, c)| (*a, c)).collect();
    let ev = eigenvalues(&continuous(
        &plant,
        &refs,
        rijke_model::control::closed_loop::Scales::of(&d),
    ))
    .map_err(anyhow::Error::msg)?;
    let fmt = |s: &rijke_model::control::closed_loop::Summary| {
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
    };
    println!("complete loop, continuous: {}", fmt(&summarise(&ev, None)));
    let h = 1.0 / d.sample_rate_hz;
    let pd = sampled_plant(&net, h).map_err(anyhow::Error::msg)?;
    let c: Vec<_> = d
        .modes
        .iter()
        .map(|m| (m.pattern, &m.controller, true))
        .collect();
    let evd = eigenvalues(&discrete(
        &pd,
        &c,
        rijke_model::control::closed_loop::Scales::of(&d),
    ))
    .map_err(anyhow::Error::msg)?;
    println!(
        "complete loop, sampled:    {}",
        fmt(&summarise(&evd, Some(h)))
    );
    if let Some(dir) = plot {
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create --plot {}", dir.display()))?;
        let f = linspace(100.0, 1000.0, 901);
        let s = |f: f64| Complex64::new(0.0, 2.0 * std::f64::consts::PI * f);
        let mut fig9 = Vec::new();
        let mut fig10 = Vec::new();
        for m in [&d.modes[0], &d.modes[2]] {
            let full = minimal_model(&p, m.pattern, 1.0)
                .map_err(anyhow::Error::msg)?
                .sys;
            let red = &m.continuous.reduced;
            let ctl = m.continuous.controller();
            let g: Vec<Complex64> = f.iter().map(|&x| eval(&full, s(x))[(0, 0)]).collect();
            let gr: Vec<Complex64> = f.iter().map(|&x| eval(red, s(x))[(0, 0)]).collect();
            let gc: Vec<Complex64> = f.iter().map(|&x| eval(&ctl, s(x))[(0, 0)]).collect();
            // u = C y with positive feedback convention of lqg_controller (u = -K x_hat):
            // loop L = -C P, complementary sensitivity L / (1 + L).
            let t: Vec<Complex64> = gr
                .iter()
                .zip(&gc)
                .map(|(p, c)| {
                    let l = -c * p;
                    l / (1.0 + l)
                })
                .collect();
            let pts = |v: &[f64]| f.iter().copied().zip(v.iter().copied()).collect::<Vec<_>>();
            let (m1, p1) = bode(&g);
            let (m2, p2) = bode(&gr);
            let (m3, p3) = bode(&gc);
            let (m4, p4) = bode(&t);
            let name = if m.pattern.m == 5 {
                "cos/sin m=5"
            } else {
                "cos m=6"
            };
            fig9.push(
                Panel::new(&format!("{name}: magnitude"), "f (Hz)", "dB")
                    .with(Series::line(
                        format!("minimal ({})", full.order()),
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

/// Parse a time argument, naming the flag and the value on failure.
fn time_arg(flag: &str, text: &str) -> Result<f64> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| anyhow::anyhow!("{flag} '{text}': not a number"))?;
    if !v.is_finite() {
        bail!("{flag} '{text}': must be finite");
    }
    Ok(v)
}

fn cosim(args: CosimArgs) -> Result<()> {
    use rijke_master::{
        instance_names, Connection, CosimConfig, Fmu, LogRecord, Progress, Simulation, StartValue,
    };
    use std::io::IsTerminal;
    use std::sync::Arc;

    let start_time = time_arg("--start-time", &args.start_time)?;
    let stop = args
        .stop
        .as_deref()
        .map(|s| time_arg("--stop", s))
        .transpose()?;
    let step = args
        .step
        .as_deref()
        .map(|s| time_arg("--step", s))
        .transpose()?;
    if let (Some(h), Some(text)) = (step, &args.step) {
        if h <= 0.0 {
            bail!("--step '{text}': must be a positive number");
        }
    }
    if let (Some(t1), Some(text)) = (stop, &args.stop) {
        if t1 <= start_time {
            bail!("--stop '{text}': must be greater than the start time {start_time}");
        }
    }
    let connections = args
        .connect
        .iter()
        .map(|c| Connection::parse(c).map_err(|e| anyhow::anyhow!("--connect: {e}")))
        .collect::<Result<Vec<_>>>()?;
    let start_values = args
        .start
        .iter()
        .map(|s| StartValue::parse(s).map_err(|e| anyhow::anyhow!("--start: {e}")))
        .collect::<Result<Vec<_>>>()?;

    let fmus = args
        .fmus
        .iter()
        .map(|p| Fmu::open(p))
        .collect::<Result<Vec<_>, _>>()?;
    let named: Vec<_> = args
        .fmus
        .iter()
        .zip(&fmus)
        .map(|(p, f)| (p.as_path(), f.description()))
        .collect();
    let names = instance_names(&named);
    let default = |pick: fn(&rijke_master::DefaultExperiment) -> Option<f64>| {
        fmus.iter()
            .find_map(|f| f.description().default_experiment.as_ref().and_then(pick))
    };
    let stop = stop
        .or_else(|| default(|d| d.stop_time))
        .context("no --stop given and no FMU has a DefaultExperiment stopTime")?;
    let step = step
        .or_else(|| default(|d| d.step_size))
        .context("no --step given and no FMU has a DefaultExperiment stepSize")?;

    let mut config = CosimConfig::new(stop, step);
    config.start_time = start_time;
    config.start_values = start_values;
    config.connections = connections;
    config.connect_by_name = !args.no_auto_connect;
    config.record = (!args.record.is_empty()).then(|| args.record.clone());
    config.logging_on = args.log;
    let steps = config.steps()?;

    let terminal = std::io::stderr().is_terminal();
    let bar = (terminal && (args.progress || steps >= 10_000)).then(|| {
        let pb = indicatif::ProgressBar::new(steps as u64);
        pb.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} steps  t = {msg} s  [{elapsed_precise} < {eta_precise}]",
            )
            .expect("valid template"),
        );
        pb
    });
    let log_all = args.log;
    let log_bar = bar.clone();
    config.log_sink = Some(Arc::new(move |r: &LogRecord| {
        if log_all || r.status == Some(rijke_master::Status::Warning) {
            let status = r
                .status
                .map_or("invalid status".to_string(), |s| format!("{s:?}"));
            let line = format!("[{}] {status} {}: {}", r.instance, r.category, r.message);
            match &log_bar {
                Some(pb) => pb.suspend(|| eprintln!("{line}")),
                None => eprintln!("{line}"),
            }
        }
    }));

    let mut sim = Simulation::new(names.into_iter().zip(fmus).collect(), config)?;
    for c in sim.connections() {
        eprintln!("connect {c}");
    }
    let mut last_tenth = 0;
    let plain = args.progress && !terminal;
    let mut progress = |p: Progress| {
        if let Some(pb) = &bar {
            pb.set_position(p.step as u64);
            if p.step.is_multiple_of(64) || p.step == p.steps {
                pb.set_message(format!("{:.4}", p.time));
            }
        } else if plain {
            let tenth = 10 * p.step / p.steps.max(1);
            if tenth > last_tenth || p.step == 0 {
                last_tenth = tenth;
                eprintln!("{:3}% t = {:.6} s", 10 * tenth, p.time);
            }
        }
    };
    let result = if args.out.as_os_str() == "-" {
        sim.run_to_csv(std::io::stdout().lock(), Some(&mut progress))
    } else {
        let file = std::fs::File::create(&args.out)
            .with_context(|| format!("cannot create --out {}", args.out.display()))?;
        sim.run_to_csv(file, Some(&mut progress))
    };
    if let Some(pb) = &bar {
        pb.finish_and_clear();
    }
    result?;
    if args.out.as_os_str() != "-" {
        println!(
            "wrote {} ({} rows, time + {} variables)",
            args.out.display(),
            steps + 1,
            sim.recorded().len()
        );
    }
    Ok(())
}
