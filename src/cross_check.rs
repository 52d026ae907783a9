//! Both FMI 2.0 FMUs in the layout of the FMI cross-check (the vendor repositories that
//! `fmpy.cross_check.validate_vendor_repo` validates):
//!
//! ```text
//! DIR/fmus/2.0/cs/<platform>/rijke/<version>/<Model>/
//!     <Model>.fmu  <Model>_in.csv  <Model>_ref.csv  <Model>_ref.opt  ReadMe.md
//! DIR/results/2.0/cs/<platform>/rijke/<version>/rijke/<version>/<Model>/
//!     passed  <Model>_out.csv  ReadMe.md
//! ```
//!
//! The references come from our master: the closed loop at the FMUs' default start values
//! for [`STEPS`] steps of 1/8192 s gives each FMU's inputs (the plant the controller's
//! voltages, the controller the plant's pressures), written as `_in.csv`; each FMU alone,
//! driven by its `_in.csv`, gives its `_ref.csv`. The results entry is our master importing
//! the written files again, as any importing tool would. No start values are needed: an
//! importer runs the FMU as it is.

use crate::experiment::scenario::STEP;
use crate::ssp::{CONTROLLER, PLANT};
use rijke_master::{CosimConfig, InputTable, Results, Simulation};
use std::path::{Path, PathBuf};

/// Communication steps of a reference: fmpy's cross-check runner takes the DefaultExperiment
/// step (1/8192 s) and doubles it while more than 1000 steps remain, so at 1000 steps it
/// steps as the reference does; the files stay far below the rules' 1 MB.
pub const STEPS: usize = 1000;
/// The exporting (and importing) tool's name and version in the folder names.
pub const TOOL: &str = "rijke";
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// One FMU's entry: its inputs (from the other FMU in the loop) and reference outputs.
struct Entry {
    id: &'static str,
    fmu: PathBuf,
    /// The other FMU's outputs driving this one's inputs of the same names.
    inputs: Vec<String>,
    /// At most 10 outputs, as the rules ask.
    reference: Vec<String>,
    /// What the ReadMe says of the model.
    about: &'static str,
}

fn numbered(base: &str, ks: impl IntoIterator<Item = usize>) -> Vec<String> {
    ks.into_iter().map(|k| format!("{base}[{k}]")).collect()
}

/// What was written.
#[derive(Debug, Clone)]
pub struct CrossCheck {
    /// `DIR/fmus/2.0/cs/<platform>/rijke/<version>/<Model>` per FMU.
    pub fmu_dirs: Vec<PathBuf>,
    /// Our master's results entry per FMU.
    pub result_dirs: Vec<PathBuf>,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> String + '_ {
    move |e| format!("cannot write {}: {e}", path.display())
}

/// Writes the cross-check folder `dir` for the FMI 2.0 plant and controller.
pub fn write(dir: &Path, fmi2: &[PathBuf; 2]) -> Result<CrossCheck, String> {
    let platform = rijke_master::archive::platform_dir();
    let entries = [
        Entry {
            id: PLANT,
            fmu: fmi2[0].clone(),
            inputs: numbered("v_act", 1..=6),
            reference: [
                numbered("p_mic", [1, 3, 5, 7, 9, 11]),
                vec!["p_m5c".into(), "p_m5s".into(), "p_m6c".into()],
            ]
            .concat(),
            about: "the annular Rijke tube's acoustic plant (Gelbert et al. 2012): 976 states, \
                    12 heated tubes and an annulus, heat-release saturation and noise. Inputs: \
                    the 6 speaker voltages v_act[1..6] (V); outputs: the 12 microphone \
                    pressures p_mic[1..12] (Pa) and the modal pressures p_m5c, p_m5s, p_m6c \
                    (Pa)",
        },
        Entry {
            id: CONTROLLER,
            fmu: fmi2[1].clone(),
            inputs: numbered("p_mic", 1..=12),
            reference: [
                numbered("v_act", 1..=6),
                vec!["u_m5c".into(), "u_m5s".into(), "u_m6c".into()],
            ]
            .concat(),
            about: "the modal LQG controllers of the annular Rijke tube (Gelbert et al. 2012), \
                    one per unstable mode (cos m=5, sin m=5, cos m=6), sampled at 8192 Hz. \
                    Inputs: the 12 microphone pressures p_mic[1..12] (Pa); outputs: the 6 \
                    speaker voltages v_act[1..6] (V), the measured modal pressures y_* (Pa) and \
                    each controller's modal voltage u_* (V)",
        },
    ];
    let closed = closed_loop(fmi2, &entries)?;
    let mut out = CrossCheck {
        fmu_dirs: Vec::new(),
        result_dirs: Vec::new(),
    };
    for e in &entries {
        let md = dir
            .join("fmus/2.0/cs")
            .join(platform)
            .join(TOOL)
            .join(VERSION)
            .join(e.id);
        let rd = dir
            .join("results/2.0/cs")
            .join(platform)
            .join(TOOL)
            .join(VERSION)
            .join(TOOL)
            .join(VERSION)
            .join(e.id);
        for d in [&md, &rd] {
            if d.exists() {
                std::fs::remove_dir_all(d).map_err(io(d))?;
            }
            std::fs::create_dir_all(d).map_err(io(d))?;
        }
        write_model_dir(&md, e, &closed)?;
        write_result_dir(&rd, &md, e)?;
        out.fmu_dirs.push(md);
        out.result_dirs.push(rd);
    }
    Ok(out)
}

/// The closed loop at the FMUs' default start values, recording what drives each FMU.
fn closed_loop(fmi2: &[PathBuf; 2], entries: &[Entry]) -> Result<Results, String> {
    let mut cfg = CosimConfig::new(STEPS as f64 * STEP, STEP);
    let from = |e: &Entry| if e.id == PLANT { CONTROLLER } else { PLANT };
    cfg.record = Some(
        entries
            .iter()
            .flat_map(|e| e.inputs.iter().map(move |n| format!("{}.{n}", from(e))))
            .collect(),
    );
    let files = [fmi2[0].as_path(), fmi2[1].as_path()];
    Simulation::from_files(&files, cfg)
        .and_then(|mut s| s.run_to_results())
        .map_err(|e| format!("the closed loop for the cross-check: {e}"))
}

/// `_ref.opt`: `Name,value` lines and nothing else (fmpy's reader fails on comments).
fn ref_opt(start: f64, stop: f64, step: f64) -> String {
    format!("StartTime,{start:?}\nStopTime,{stop:?}\nStepSize,{step:?}\nRelTol,0.0001\n")
}

/// Reads `StartTime`, `StopTime`, `StepSize` of a `_ref.opt`.
fn read_opt(path: &Path) -> Result<(f64, f64, f64), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let get = |key: &str| -> Result<f64, String> {
        text.lines()
            .filter_map(|l| l.split_once(','))
            .find(|(k, _)| k.trim() == key)
            .and_then(|(_, v)| v.trim().parse().ok())
            .ok_or_else(|| format!("{}: no number for {key}", path.display()))
    };
    Ok((get("StartTime")?, get("StopTime")?, get("StepSize")?))
}

/// Runs the FMU file `fmu` alone through our master, its inputs from `input`, as `opt`
/// says, recording `columns`.
fn run_alone(fmu: &Path, input: &Path, opt: &Path, columns: &[String]) -> Result<Results, String> {
    let (start, stop, step) = read_opt(opt)?;
    let mut cfg = CosimConfig::new(stop, step);
    cfg.start_time = start;
    cfg.input = Some(InputTable::read_csv(input).map_err(|e| e.to_string())?);
    cfg.record = Some(columns.to_vec());
    Simulation::from_files(&[fmu], cfg)
        .and_then(|mut s| s.run_to_results())
        .map_err(|e| format!("{}: {e}", fmu.display()))
}

fn write_csv(path: &Path, r: &Results) -> Result<(), String> {
    let f = std::fs::File::create(path).map_err(io(path))?;
    r.write_csv(f).map_err(io(path))
}

fn write_model_dir(dir: &Path, e: &Entry, closed: &Results) -> Result<(), String> {
    let file = |suffix: &str| dir.join(format!("{}{suffix}", e.id));
    let fmu = file(".fmu");
    std::fs::copy(&e.fmu, &fmu).map_err(io(&fmu))?;
    let from = if e.id == PLANT { CONTROLLER } else { PLANT };
    let mut input = Results::new(e.inputs.clone());
    input.time = closed.time.clone();
    let cols: Vec<Vec<f64>> = e
        .inputs
        .iter()
        .map(|n| {
            closed
                .column(&format!("{from}.{n}"))
                .ok_or_else(|| format!("the closed loop did not record {from}.{n}"))
        })
        .collect::<Result<_, _>>()?;
    input.rows = (0..closed.time.len())
        .map(|k| cols.iter().map(|c| c[k]).collect())
        .collect();
    write_csv(&file("_in.csv"), &input)?;
    let stop = STEPS as f64 * STEP;
    std::fs::write(file("_ref.opt"), ref_opt(0.0, stop, STEP)).map_err(io(&file("_ref.opt")))?;
    let reference = run_alone(&fmu, &file("_in.csv"), &file("_ref.opt"), &e.reference)?;
    write_csv(&file("_ref.csv"), &reference)?;
    let readme = dir.join("ReadMe.md");
    std::fs::write(&readme, model_readme(e, &reference)).map_err(io(&readme))
}

/// Our master as an importing tool: the FMU, `_in.csv` and `_ref.opt` read back from the
/// model folder, the outputs of `_ref.csv` recorded; `passed` when the result equals the
/// reference bit for bit.
fn write_result_dir(dir: &Path, model_dir: &Path, e: &Entry) -> Result<(), String> {
    let file = |suffix: &str| model_dir.join(format!("{}{suffix}", e.id));
    let reference = InputTable::read_csv(&file("_ref.csv")).map_err(|e| e.to_string())?;
    let result = run_alone(
        &file(".fmu"),
        &file("_in.csv"),
        &file("_ref.opt"),
        &reference.names,
    )?;
    write_csv(&dir.join(format!("{}_out.csv", e.id)), &result)?;
    let same = result.time == reference.time && result.rows == reference.rows;
    let verdict = if same { "passed" } else { "failed" };
    std::fs::write(dir.join(verdict), "").map_err(io(dir))?;
    let readme = dir.join("ReadMe.md");
    std::fs::write(
        &readme,
        format!(
            "# {id} imported by {TOOL} {VERSION}\n\n\
             The co-simulation master of `rijke` ran `{id}.fmu` of the cross-check folder with \
             its `{id}_in.csv` as `{id}_ref.opt` says, the same as\n\n\
             ```\nrijke cosim {id}.fmu --input {id}_in.csv --stop {stop:?} --step {step:?} \\\n    {rec} --out {id}_out.csv\n```\n\n\
             Result: {verdict} ({})\n",
            if same {
                "equal to the reference bit for bit"
            } else {
                "differs from the reference"
            },
            id = e.id,
            stop = STEPS as f64 * STEP,
            step = STEP,
            rec = reference
                .names
                .iter()
                .map(|n| format!("--record '{n}'"))
                .collect::<Vec<_>>()
                .join(" "),
        ),
    )
    .map_err(io(&readme))
}

/// The largest |x| of `name` over `[a, b)` of the reference.
fn peak(r: &Results, name: &str, a: f64, b: f64) -> f64 {
    let col = r.column(name).unwrap_or_default();
    r.time
        .iter()
        .zip(col)
        .filter(|(t, _)| **t >= a && **t < b)
        .fold(0.0, |m, (_, x)| m.max(x.abs()))
}

/// The ReadMe of a model folder: the model, what the reference shows (measured from it), how
/// it was produced.
fn model_readme(e: &Entry, reference: &Results) -> String {
    let stop = STEPS as f64 * STEP;
    let window = 0.01;
    let shows: Vec<String> = reference
        .names
        .iter()
        .filter(|n| ["p_m5", "p_m6", "u_m"].iter().any(|m| n.starts_with(m)))
        .map(|n| {
            format!(
                "- `{n}`: peak |{n}| {:.3e} in the first {:.0} ms, {:.3e} in the last {:.0} ms",
                peak(reference, n, 0.0, window),
                window * 1e3,
                peak(reference, n, stop - window, stop + 1.0),
                window * 1e3
            )
        })
        .collect();
    let other = if e.id == PLANT { CONTROLLER } else { PLANT };
    // The FMU's defaults are the library's (one source of truth).
    let p = rijke_model::plant::PlantConfig::default();
    format!(
        "# {id}: FMI 2.0 Co-Simulation, exported by {TOOL} {VERSION}\n\n\
         ## The model\n\n{id} is {about}. The model description lists every variable with its \
         unit; `documentation/index.html` in the FMU describes the model and its parameters.\n\n\
         ## What the reference shows\n\n\
         {steps} communication steps of 1/8192 s (0 to {stop} s) of the closed loop of \
         AnnularRijke and ModalLQG at both FMUs' default start values: the plant starts from \
         {a0} Pa along its unstable cos m=5, sin m=5 and cos m=6 eigenvectors (noise seed \
         {seed}, {rms:e} m/s), and all three controllers act from t = 0 (their default switch-on \
         time), so the modes decay. `{id}_in.csv` holds the loop's {inputs} from {other} at every \
         communication point; `{id}_ref.csv` holds {n} of {id}'s outputs ({refs}). Measured from \
         the reference:\n\n{shows}\n\n\
         ## How it was produced\n\n\
         `rijke package --cross-check DIR` (this repository's co-simulation master, fixed step \
         1/8192 s, Jacobi exchange):\n\n\
         1. the closed loop AnnularRijke + ModalLQG, connected by equal names, no start values: \
         {other}'s outputs at every communication point t_k are `{id}_in.csv`;\n\
         2. `{id}.fmu` alone, no start values, its inputs set from `{id}_in.csv` at every \
         t_k (a row's values at its own time; the file holds them in shortest round-trip \
         decimal, so they are exact), its outputs recorded at every t_k: `{id}_ref.csv`.\n\n\
         An importer reproduces the reference exactly when it steps by `StepSize` = 1/8192 s and \
         sets the inputs of row k at t_k; fmpy's cross-check runner does (with {steps} steps it \
         keeps the DefaultExperiment step). The FMU takes any communication step, but other \
         steps hold the inputs over several controller samples and give a different, \
         not a wrong, trajectory.\n",
        id = e.id,
        about = e.about,
        steps = STEPS,
        inputs = e.inputs.join(", "),
        n = e.reference.len(),
        refs = e.reference.join(", "),
        shows = shows.join("\n"),
        a0 = p.a0.map(|a| a.to_string()).join(", "),
        seed = p.noise_seed,
        rms = p.noise_rms,
    )
}
