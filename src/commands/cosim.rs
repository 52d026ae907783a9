//! `rijke cosim`: co-simulate FMI 2.0 / 3.0 Co-Simulation FMUs, or the system of an SSP 1.0
//! package, with a fixed communication step and Jacobi exchange; results as CSV.

use super::args::{positive, stop_after, time};
use anyhow::{bail, Context, Result};
use clap::Args;
use rijke_master::ssp::Experiment;
use rijke_master::{
    instance_names, Connection, CosimConfig, Fmu, InputTable, LogRecord, Progress, Simulation, Ssp,
    StartValue,
};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Args, Clone, Debug)]
pub struct CosimArgs {
    /// The FMUs (FMI 2.0 or 3.0, mixed as needed), or one SSP 1.0 package (.ssp). Instance
    /// names are the model identifiers (the file stems where they clash), or the SSP's
    /// component names.
    #[arg(required = true, value_name = "FMU|SSP")]
    pub fmus: Vec<PathBuf>,
    /// SSP: apply the package's parameter set NAME (an .ssv in it) after the SSD's parameter
    /// bindings, with its time span.
    #[arg(long, value_name = "NAME")]
    pub parameter_set: Option<String>,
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
    /// Start time (s); default: the SSP's (parameter set, then DefaultExperiment), else 0.
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub start_time: Option<String>,
    /// Stop time (s); default: the SSP's, else the DefaultExperiment of the first FMU that
    /// has one.
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub stop: Option<String>,
    /// Communication step size (s); default: the SSP's, else the DefaultExperiment of the
    /// first FMU that has one.
    #[arg(long, value_name = "H", allow_hyphen_values = true)]
    pub step: Option<String>,
    /// Drive inputs from a CSV table (the FMI cross-check's _in.csv): a time column, then one
    /// column per input ('p_mic[3]' or 'A.p_mic[3]'), set at every communication point (a
    /// row's values at its time, linear interpolation between rows).
    #[arg(long, value_name = "FILE.csv")]
    pub input: Option<PathBuf>,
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

/// The instances and the configuration without the options common to both sources.
type Setup = (Vec<(String, Arc<Fmu>)>, CosimConfig);

/// The SSP given as the only file, if so.
fn ssp_path(args: &CosimArgs) -> Result<Option<&Path>> {
    let is_ssp = |p: &PathBuf| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
    match args.fmus.as_slice() {
        [p] if is_ssp(p) => Ok(Some(p.as_path())),
        files if files.iter().any(is_ssp) => {
            bail!("an SSP package runs alone: give it as the only file (no FMUs beside it)")
        }
        _ => Ok(None),
    }
}

/// The experiment the options give, each time over `default`'s.
fn times(args: &CosimArgs, default: Experiment) -> Result<(f64, f64, f64)> {
    let start = match &args.start_time {
        Some(s) => time("--start-time", s)?,
        None => default.start_time.unwrap_or(0.0),
    };
    let stop = match &args.stop {
        Some(s) => stop_after("--stop", s, start)?,
        None => default
            .stop_time
            .context("no --stop given and no DefaultExperiment stopTime (SSP or FMU)")?,
    };
    let step = match &args.step {
        Some(s) => positive("--step", s)?,
        None => default
            .step_size
            .context("no --step given and no DefaultExperiment stepSize (SSP or FMU)")?,
    };
    Ok((start, stop, step))
}

/// The system of an SSP: its components, connections, parameter bindings (and set), times.
fn from_ssp(args: &CosimArgs, path: &Path) -> Result<Setup> {
    if !args.connect.is_empty() || args.no_auto_connect {
        bail!("--connect and --no-auto-connect do not apply to an SSP: its SSD defines the connections");
    }
    let ssp = Ssp::open(path)?;
    let set = args.parameter_set.as_deref();
    let (start, stop, step) = times(args, ssp.experiment(set)?)?;
    let mut config = ssp.config(set)?;
    config.start_time = start;
    config.stop_time = stop;
    config.step = step;
    Ok((ssp.instances(), config))
}

/// FMU files, connected by --connect and by equal names.
fn from_fmus(args: &CosimArgs) -> Result<Setup> {
    if args.parameter_set.is_some() {
        bail!("--parameter-set applies to an SSP package only");
    }
    let connections = args
        .connect
        .iter()
        .map(|c| Connection::parse(c).map_err(|e| anyhow::anyhow!("--connect: {e}")))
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
    let default = fmus
        .iter()
        .find_map(|f| f.description().default_experiment)
        .map(|d| Experiment {
            start_time: None,
            stop_time: d.stop_time,
            step_size: d.step_size,
        })
        .unwrap_or_default();
    let (start, stop, step) = times(args, default)?;
    let mut config = CosimConfig::new(stop, step);
    config.start_time = start;
    config.connections = connections;
    config.connect_by_name = !args.no_auto_connect;
    Ok((names.into_iter().zip(fmus).collect(), config))
}

pub fn run(args: &CosimArgs) -> Result<()> {
    let (instances, mut config) = match ssp_path(args)? {
        Some(p) => from_ssp(args, p)?,
        None => from_fmus(args)?,
    };
    for s in &args.start {
        let sv = StartValue::parse(s).map_err(|e| anyhow::anyhow!("--start: {e}"))?;
        config.start_values.push(sv);
    }
    if let Some(p) = &args.input {
        config.input = Some(InputTable::read_csv(p)?);
    }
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

    let mut sim = Simulation::new(instances, config)?;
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
        sim.run_to_csv(std::io::stdout(), Some(&mut progress))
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
