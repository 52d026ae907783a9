//! `rijke simulate` (the default command): the paper's closed-loop runs through the master
//! and the FMUs, Fig. 13 (Sect. 6.1) and the experiment of Figs. 14-15 (Sect. 6.2).

use super::args::{non_negative, numbers, positive};
use crate::experiment::report::{summarise, write_csv, write_spectrum_figure, write_time_figure};
use crate::experiment::scenario::Scenario;
use crate::experiment::through_master;
use crate::package::{package_all, version_dir};
use anyhow::{bail, Context, Result};
use clap::Args;
use rijke_fmi_export::package::FmiVersion;
use std::path::PathBuf;

#[derive(Args, Clone, Debug)]
pub struct SimulateArgs {
    /// Where fig13.csv/png, fig14.csv/png, fig15.png and summary.json go.
    #[arg(long, default_value = "out")]
    pub out_dir: PathBuf,
    /// Where the FMUs are (`<dir>/2.0`, `<dir>/3.0`; packaged there first if missing or with
    /// --repackage).
    #[arg(long, default_value = "target/fmu")]
    pub fmu_dir: PathBuf,
    #[arg(long)]
    pub repackage: bool,
    /// FMI version of the FMUs to run: 2 or 3 (the results are the same bit for bit).
    #[arg(long, default_value = "2", value_name = "2|3")]
    pub fmi: String,
    /// Noise seed of the plant.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Noise RMS at each grid's downstream velocity (m/s).
    #[arg(long, default_value = "1e-5", allow_hyphen_values = true)]
    pub noise_rms: String,
    /// Initial modal amplitudes cos 5, sin 5, cos 6 (Pa), comma separated.
    #[arg(long, default_value = "50,50,100", allow_hyphen_values = true)]
    pub a0: String,
    /// Fig. 13 switch-on times of cos 5, sin 5, cos 6 (s); 'off' leaves one off.
    #[arg(long, default_value = "9.0,11.0,4.0", allow_hyphen_values = true)]
    pub t_on: String,
    /// Fig. 13 duration (s).
    #[arg(long, default_value = "15", allow_hyphen_values = true)]
    pub stop: String,
    /// Experiment (Figs. 14-15) switch-on times of cos 5, sin 5, cos 6 (s).
    #[arg(long, default_value = "11.2,21.4,30.8", allow_hyphen_values = true)]
    pub experiment_t_on: String,
    /// Initial amplitudes of the experiment's warm-up (cos 5, sin 5, cos 6; Pa).
    #[arg(long, default_value = "50,50,1", allow_hyphen_values = true)]
    pub experiment_a0: String,
    /// Experiment duration (s) after its 10 s warm-up.
    #[arg(long, default_value = "35", allow_hyphen_values = true)]
    pub experiment_stop: String,
    /// Only the Fig. 13 run.
    #[arg(long)]
    pub skip_experiment: bool,
}

/// `2` / `3` as a version.
pub fn fmi_version(flag: &str, text: &str) -> Result<FmiVersion> {
    match text.trim() {
        "2" | "2.0" => Ok(FmiVersion::V2),
        "3" | "3.0" => Ok(FmiVersion::V3),
        _ => bail!("{flag} '{text}': must be 2 or 3"),
    }
}

/// Three switch-on times (cos 5, sin 5, cos 6) for `flag`; `off` leaves one off.
pub fn switch_times(flag: &str, text: &str) -> Result<[Option<f64>; 3]> {
    let v: Vec<&str> = text.split(',').collect();
    if v.len() != 3 {
        bail!(
            "{flag} '{text}': needs three values (cos 5, sin 5, cos 6), got {}",
            v.len()
        );
    }
    let mut out = [None; 3];
    for (o, x) in out.iter_mut().zip(v) {
        if x.trim() == "off" {
            continue;
        }
        *o = Some(
            super::args::number(flag, x)
                .map_err(|_| anyhow::anyhow!("{flag} value '{x}' is not a number or 'off'"))?,
        );
    }
    Ok(out)
}

pub fn run(args: &SimulateArgs) -> Result<()> {
    let noise_rms = non_negative("--noise-rms", &args.noise_rms)?;
    let a0 = numbers("--a0", &args.a0, 3, "cos 5, sin 5, cos 6")?;
    let stop = positive("--stop", &args.stop)?;
    let experiment_stop = positive("--experiment-stop", &args.experiment_stop)?;
    let experiment_a0 = numbers(
        "--experiment-a0",
        &args.experiment_a0,
        3,
        "cos 5, sin 5, cos 6",
    )?;
    let t_on = switch_times("--t-on", &args.t_on)?;
    let experiment_t_on = switch_times("--experiment-t-on", &args.experiment_t_on)?;
    let version = fmi_version("--fmi", &args.fmi)?;
    let dir = version_dir(&args.fmu_dir, version);
    let plant_fmu = dir.join("AnnularRijke.fmu");
    let ctrl_fmu = dir.join("ModalLQG.fmu");
    if args.repackage || stale(&plant_fmu) || stale(&ctrl_fmu) {
        eprintln!("packaging the FMUs into {} ...", args.fmu_dir.display());
        package_all(&args.fmu_dir).map_err(anyhow::Error::msg)?;
    }
    std::fs::create_dir_all(&args.out_dir)
        .with_context(|| format!("cannot create --out-dir {}", args.out_dir.display()))?;
    let configure = |mut sc: Scenario, a0: &[f64], t_on: [Option<f64>; 3], stop: f64| {
        sc.plant.noise_seed = args.seed;
        sc.plant.noise_rms = noise_rms;
        sc.plant.a0 = [a0[0], a0[1], a0[2]];
        sc.t_on = t_on;
        sc.stop = stop;
        sc
    };
    let mut runs = vec![(configure(Scenario::simulation(), &a0, t_on, stop), false)];
    if !args.skip_experiment {
        runs.push((
            configure(
                Scenario::experiment(),
                &experiment_a0,
                experiment_t_on,
                experiment_stop,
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
        let s = summarise(&sc, &tr, whole);
        write_csv(&base.with_extension("csv"), &tr).map_err(anyhow::Error::msg)?;
        write_time_figure(&base.with_extension("png"), &sc, &tr, &s).map_err(anyhow::Error::msg)?;
        if whole {
            write_spectrum_figure(&args.out_dir.join("fig15.png"), "fig15", &tr, &s)
                .map_err(anyhow::Error::msg)?;
        }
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

/// Whether `fmu` is missing or older than this executable: then it may come from older model
/// code (cargo rebuilds `rijke` whenever a model crate changes), and the run packages anew.
fn stale(fmu: &std::path::Path) -> bool {
    let modified = |p: &std::path::Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    match (
        modified(fmu),
        std::env::current_exe().ok().as_deref().and_then(modified),
    ) {
        (Some(f), Some(exe)) => f < exe,
        (Some(_), None) => false,
        (None, _) => true,
    }
}
