//! `rijke cosim`: co-simulate FMI 2.0 / 3.0 Co-Simulation FMUs with a fixed communication
//! step and Jacobi exchange; results as CSV.

use super::args::{positive, stop_after, time};
use anyhow::{Context, Result};
use clap::Args;
use rijke_master::{
    instance_names, Connection, CosimConfig, Fmu, LogRecord, Progress, Simulation, StartValue,
};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Arc;

#[derive(Args, Clone, Debug)]
pub struct CosimArgs {
    /// The FMUs (FMI 2.0 or 3.0, mixed as needed). Instance names are the model identifiers
    /// (the file stems where they clash).
    #[arg(required = true, value_name = "FMU")]
    pub fmus: Vec<PathBuf>,
    /// Connect an output to an input, 'A.x->B.y' (repeatable; FMI 3.0 array elements as
    /// 'A.p_mic[3]'). Inputs not connected explicitly are connected to the output of the same
    /// name of another FMU.
    #[arg(long, value_name = "A.x->B.y")]
    pub connect: Vec<String>,
    /// Connect only what --connect says (no connection by equal names).
    #[arg(long)]
    pub no_auto_connect: bool,
    /// Start value, 'B.t_on_m6c=4' (repeatable; the instance may be left out when the
    /// variable name is unique).
    #[arg(long, value_name = "A.x=VALUE")]
    pub start: Vec<String>,
    /// Start time (s).
    #[arg(
        long,
        value_name = "T",
        default_value = "0",
        allow_hyphen_values = true
    )]
    pub start_time: String,
    /// Stop time (s); default: the DefaultExperiment of the first FMU that has one.
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub stop: Option<String>,
    /// Communication step size (s); default: the DefaultExperiment of the first FMU that has one.
    #[arg(long, value_name = "H", allow_hyphen_values = true)]
    pub step: Option<String>,
    /// Output CSV ('-': standard output).
    #[arg(long, value_name = "FILE.csv", default_value = "results.csv")]
    pub out: PathBuf,
    /// Variable to record, 'A.p_mic[3]' or a unique name (repeatable); default: all outputs.
    #[arg(long, value_name = "A.x")]
    pub record: Vec<String>,
    /// Print the connections in use (explicit and by equal names) before the run.
    #[arg(long)]
    pub verbose: bool,
    /// Show progress even on short runs or when stderr is not a terminal.
    #[arg(long)]
    pub progress: bool,
    /// Switch the FMUs' debug logging on and print all their messages to stderr
    /// (otherwise only warnings are printed; errors end the run with their message).
    #[arg(long)]
    pub log: bool,
}

pub fn run(args: &CosimArgs) -> Result<()> {
    let start_time = time("--start-time", &args.start_time)?;
    let stop = args
        .stop
        .as_deref()
        .map(|s| stop_after("--stop", s, start_time))
        .transpose()?;
    let step = args
        .step
        .as_deref()
        .map(|s| positive("--step", s))
        .transpose()?;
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
    if args.verbose {
        for c in sim.connections() {
            eprintln!("connect {c}");
        }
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
