//! One sample of a Monte-Carlo study of asymmetric rigs (`rijke sample`): a rig whose tubes
//! deviate from the nominal one, its eigenvalues near the symmetric rig's unstable modes, the
//! open-loop limit cycle it reaches and what the nominal controllers do to it.
//!
//! The run goes through our master with the FMI 2.0 FMUs: the plant starts along its unstable
//! eigenvectors (`a0`), runs without control for `open_loop_s` (T), then all three
//! controllers switch on at T and the loop runs for `closed_loop_s`.
//!
//! Every threshold of the classification is a constant of this module (documented where it
//! is defined, listed in the README's "Studies" section):
//!
//! * open-loop type at T, from the modal amplitudes `sqrt(2) RMS` over `[T - 0.5, T)`
//!   ([`OL_WINDOW`]); the m = 5 pair's amplitude is `sqrt(A5c^2 + A5s^2)`:
//!   - `decaying`: the largest amplitude is below [`OL_NONE_PA`], or every amplitude fell by
//!     at least [`OL_DECAYING`] against the half second before;
//!   - `cos6`: the m = 5 pair is below [`OL_PRESENT`] times cos 6;
//!   - `mixed`: both m = 5 and cos 6 are at least [`OL_PRESENT`] times the larger;
//!   - `spinning_m5` / `standing_m5`: cos 6 below [`OL_PRESENT`] times the m = 5 pair, which
//!     spins when `|spin| >= `[`OL_SPIN`]. The spin ratio `2 Im(Zc conj Zs) / (|Zc|^2 +
//!     |Zs|^2)` of the pair's components (spectra `Zc`, `Zs` over the window) is `2 r sin(phi)
//!     / (1 + r^2)` for an amplitude ratio `r` and a phase lag `phi` of sin 5 behind cos 5:
//!     +-1 for a wave spinning either way, 0 for a standing one at any orientation.
//! * closed loop, from the modal amplitudes over the last [`CL_END_WINDOW`] (at most a
//!   quarter of the closed-loop span) and the window before it: stable when every mode is
//!   at the floor (below [`CL_FLOOR_PA_PER_NOISE`] times the noise RMS: ten times the
//!   noise-driven level of the nominal closed loop), or has fallen by [`CL_END_FRACTION`]
//!   against its largest switch-on amplitude and is still falling. A mode above the floor
//!   that is not falling is growing (or held in a cycle): unstable. A closed-loop growth
//!   that stays below the floor within the run is not seen.

use super::analysis::{amplitude, Trace};
use super::report::{mode_decay, spectra, LAST_WINDOW};
use super::scenario::Scenario;
use super::through_master::{self, start, PLANT};
use rijke_master::StartValue;
use rijke_model::control::{design_with_options, DesignOptions};
use rijke_model::plant::modes::{m5_split_hz, ModeNear};
use rijke_model::plant::PlantConfig;
use rijke_model::rig::params::{Tube, N_TUBES};
use rijke_model::rig::RigParams;
use rustfft::{num_complex::Complex, FftPlanner};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Open-loop classification window before T (s).
pub const OL_WINDOW: f64 = 0.5;
/// Below this largest modal amplitude (Pa) the open loop has no cycle: `decaying`.
pub const OL_NONE_PA: f64 = 1.0;
/// A mode (or the m = 5 pair) takes part in the cycle from this fraction of the larger one
/// on (-20 dB).
pub const OL_PRESENT: f64 = 0.1;
/// Every amplitude falling by this fraction over the last half second: `decaying`.
pub const OL_DECAYING: f64 = 0.05;
/// An m = 5 pair spins from this |spin ratio| on (1: pure spinning, 0: standing).
pub const OL_SPIN: f64 = 0.5;
/// The open-loop state counts as settled when no amplitude changed by more than this
/// fraction against the half second before (the summary's criterion).
pub const OL_SETTLED: f64 = super::report::SETTLED;
/// Window (s) of the closed loop's end amplitudes (at most a quarter of the closed loop).
pub const CL_END_WINDOW: f64 = 0.5;
/// The closed-loop floor per unit noise RMS (Pa per m/s): 0.1 Pa at the default 1e-5 m/s,
/// ten times the noise-driven modal level (~0.01 Pa) of the nominal closed loop.
pub const CL_FLOOR_PA_PER_NOISE: f64 = 1e4;
/// A mode above the floor counts as decaying only once it is this fraction (-20 dB) of the
/// largest modal amplitude at switch-on.
pub const CL_END_FRACTION: f64 = 0.1;
/// Shortest open loop (s): the classification compares two half seconds before T.
pub const MIN_OPEN_LOOP: f64 = 1.0;
/// Shortest closed loop (s).
pub const MIN_CLOSED_LOOP: f64 = 0.5;
/// Longest run (s): the trace is held in memory (4 values per 1/8192 s).
pub const MAX_RUN: f64 = 600.0;

/// A tube quantity a study may vary per tube; its name is the plant FMU's parameter
/// (`tube_<name>[k]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Quantity {
    Lt,
    Xg,
    Xm,
    Rt,
    TUs,
    TDs,
    Ct,
    HeatGain,
}

/// All of them, in the order of the plant FMU's declarations.
pub const QUANTITIES: [Quantity; 8] = [
    Quantity::Lt,
    Quantity::Xg,
    Quantity::Xm,
    Quantity::Rt,
    Quantity::TUs,
    Quantity::TDs,
    Quantity::Ct,
    Quantity::HeatGain,
];

impl Quantity {
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Lt => "Lt",
            Quantity::Xg => "xg",
            Quantity::Xm => "xm",
            Quantity::Rt => "Rt",
            Quantity::TUs => "T_us",
            Quantity::TDs => "T_ds",
            Quantity::Ct => "ct",
            Quantity::HeatGain => "heat_gain",
        }
    }

    pub fn parse(name: &str) -> Option<Quantity> {
        QUANTITIES.into_iter().find(|q| q.name() == name)
    }

    pub fn get(self, t: &Tube) -> f64 {
        match self {
            Quantity::Lt => t.lt,
            Quantity::Xg => t.xg,
            Quantity::Xm => t.xm,
            Quantity::Rt => t.rt,
            Quantity::TUs => t.t_us,
            Quantity::TDs => t.t_ds,
            Quantity::Ct => t.ct,
            Quantity::HeatGain => t.heat_gain,
        }
    }

    fn value_mut(self, t: &mut Tube) -> &mut f64 {
        match self {
            Quantity::Lt => &mut t.lt,
            Quantity::Xg => &mut t.xg,
            Quantity::Xm => &mut t.xm,
            Quantity::Rt => &mut t.rt,
            Quantity::TUs => &mut t.t_us,
            Quantity::TDs => &mut t.t_ds,
            Quantity::Ct => &mut t.ct,
            Quantity::HeatGain => &mut t.heat_gain,
        }
    }

    /// The nominal (symmetric hot rig's) value.
    pub fn nominal(self) -> f64 {
        self.get(&Tube::default())
    }
}

fn quantity_names() -> String {
    QUANTITIES.map(Quantity::name).join(", ")
}

/// The JSON a sample is given (see `rijke sample --help`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SpecJson {
    #[serde(default)]
    deviations: BTreeMap<String, Vec<f64>>,
    open_loop_s: f64,
    closed_loop_s: f64,
    a0_pa: Option<[f64; 3]>,
    noise_seed: Option<u64>,
    noise_rms: Option<f64>,
    plant_fmu: Option<PathBuf>,
    controller_fmu: Option<PathBuf>,
    controllers: Option<String>,
}

/// The controllers a sample's closed loop runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Controllers {
    /// The nominal (symmetric rig's) design, as `controller_fmu` carries it.
    Nominal,
    /// A design for the sampled rig itself (`rijke design --params`, the paper's weights),
    /// carried by a copy of `controller_fmu`.
    Own,
}

impl Controllers {
    pub fn name(self) -> &'static str {
        match self {
            Controllers::Nominal => "nominal",
            Controllers::Own => "own",
        }
    }
}

/// One sample: the rig's relative per-tube deviations and the run.
#[derive(Clone, Debug, PartialEq)]
pub struct SampleSpec {
    /// Per quantity, tube k's value is `nominal * (1 + d[k])`.
    pub deviations: Vec<(Quantity, [f64; N_TUBES])>,
    /// T: the open loop, after which all three controllers switch on (s).
    pub open_loop_s: f64,
    pub closed_loop_s: f64,
    /// Initial amplitudes along the unstable eigenvectors (cos 5, sin 5, cos 6; Pa).
    pub a0: [f64; 3],
    pub noise_seed: u64,
    pub noise_rms: f64,
    pub plant_fmu: PathBuf,
    pub controller_fmu: PathBuf,
    pub controllers: Controllers,
}

/// Where `rijke package` writes the FMI 2.0 FMUs (relative to the working directory).
pub const DEFAULT_FMU_DIR: &str = "target/fmu/2.0";

fn finite(name: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{name} = {v}: must be finite"))
    }
}

impl SampleSpec {
    /// Parses and checks a spec; the message names the bad key or value.
    pub fn parse(text: &str) -> Result<SampleSpec, String> {
        let j: SpecJson = serde_json::from_str(text).map_err(|e| e.to_string())?;
        let mut deviations = Vec::new();
        for (name, d) in &j.deviations {
            let q = Quantity::parse(name).ok_or_else(|| {
                format!(
                    "deviations: unknown quantity '{name}' (valid: {})",
                    quantity_names()
                )
            })?;
            let d: [f64; N_TUBES] = d.as_slice().try_into().map_err(|_| {
                format!(
                    "deviations.{name}: needs {N_TUBES} values (one per tube), got {}",
                    d.len()
                )
            })?;
            for (k, v) in d.iter().enumerate() {
                // Whether nominal * (1 + d) is physical is the rig check's to say.
                finite(&format!("deviations.{name}[{}]", k + 1), *v)?;
            }
            deviations.push((q, d));
        }
        deviations.sort_by_key(|(q, _)| *q);
        let span = |name: &str, v: f64, min: f64| -> Result<f64, String> {
            if v.is_finite() && v >= min && v <= MAX_RUN {
                Ok(v)
            } else {
                Err(format!(
                    "{name} = {v}: must be a number of seconds in [{min}, {MAX_RUN}]"
                ))
            }
        };
        let open_loop_s = span("open_loop_s", j.open_loop_s, MIN_OPEN_LOOP)?;
        let closed_loop_s = span("closed_loop_s", j.closed_loop_s, MIN_CLOSED_LOOP)?;
        if open_loop_s + closed_loop_s > MAX_RUN {
            return Err(format!(
                "open_loop_s + closed_loop_s = {}: at most {MAX_RUN} s",
                open_loop_s + closed_loop_s
            ));
        }
        let defaults = PlantConfig::default();
        let a0 = j.a0_pa.unwrap_or(defaults.a0);
        for (i, v) in a0.iter().enumerate() {
            finite(&format!("a0_pa[{i}]"), *v)?;
        }
        let noise_seed = j.noise_seed.unwrap_or(defaults.noise_seed);
        // The FMU's noise_seed is an FMI Integer (32 bits).
        if noise_seed > i32::MAX as u64 {
            return Err(format!(
                "noise_seed = {noise_seed}: must be at most {}",
                i32::MAX
            ));
        }
        let noise_rms = finite("noise_rms", j.noise_rms.unwrap_or(defaults.noise_rms))?;
        if noise_rms < 0.0 {
            return Err(format!("noise_rms = {noise_rms}: must be >= 0"));
        }
        let controllers = match j.controllers.as_deref() {
            None | Some("nominal") => Controllers::Nominal,
            Some("own") => Controllers::Own,
            Some(other) => {
                return Err(format!(
                    "controllers = '{other}': must be 'nominal' or 'own'"
                ))
            }
        };
        let dir = PathBuf::from(DEFAULT_FMU_DIR);
        Ok(SampleSpec {
            controllers,
            deviations,
            open_loop_s,
            closed_loop_s,
            a0,
            noise_seed,
            noise_rms,
            plant_fmu: j.plant_fmu.unwrap_or_else(|| dir.join("AnnularRijke.fmu")),
            controller_fmu: j.controller_fmu.unwrap_or_else(|| dir.join("ModalLQG.fmu")),
        })
    }

    /// The sampled rig, checked (the message names the tube and the quantity).
    pub fn rig(&self) -> Result<RigParams, String> {
        let mut rig = RigParams::hot();
        for (q, d) in &self.deviations {
            for (t, d) in rig.tubes.iter_mut().zip(d) {
                *q.value_mut(t) = q.nominal() * (1.0 + d);
            }
        }
        rig.validate()?;
        Ok(rig)
    }

    /// The run: open loop to T, all controllers on at T, stop at T + closed loop.
    pub fn scenario(&self) -> Scenario {
        let t = self.open_loop_s;
        Scenario {
            name: "sample",
            t_on: [Some(t); 3],
            start: 0.0,
            stop: t + self.closed_loop_s,
            plant: PlantConfig {
                a0: self.a0,
                noise_seed: self.noise_seed,
                noise_rms: self.noise_rms,
                ..PlantConfig::default()
            },
        }
    }

    /// The per-tube start values of the plant FMU, `tube_<Q>[k] = nominal(Q) (1 + d_k)`
    /// (its rule: effective value = all-tube parameter x `tube_Q[k]` / nominal(Q), the
    /// all-tube parameters staying nominal). Only quantities that deviate are set, so a
    /// nominal sample runs on any plant FMU.
    pub fn tube_start_values(&self, rig: &RigParams) -> Vec<StartValue> {
        let mut v = Vec::new();
        for (q, d) in &self.deviations {
            if d.iter().all(|d| *d == 0.0) {
                continue;
            }
            for (k, t) in rig.tubes.iter().enumerate() {
                v.push(start(
                    &format!("{PLANT}.tube_{}[{}]", q.name(), k + 1),
                    q.get(t),
                ));
            }
        }
        v
    }
}

/// Every start value of the sample's run (the scenario's, then the rig's), as a plain
/// `rijke cosim` of the same run needs them.
pub fn start_values(spec: &SampleSpec) -> Result<Vec<StartValue>, SampleError> {
    let rig = spec.rig().map_err(SampleError::InvalidRig)?;
    let mut v = through_master::start_values(&spec.scenario());
    v.extend(spec.tube_start_values(&rig));
    Ok(v)
}

/// Why a sample gave no row.
#[derive(Clone, Debug, PartialEq)]
pub enum SampleError {
    /// The spec is well formed but the rig it describes is not physical.
    InvalidRig(String),
    /// Anything else (FMUs missing, a failed run).
    Failed(String),
}

impl std::fmt::Display for SampleError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            SampleError::InvalidRig(m) => write!(f, "invalid rig: {m}"),
            SampleError::Failed(m) => write!(f, "{m}"),
        }
    }
}

/// One sample's results: a flat row, every quantity with its unit in its name; `null`
/// where a quantity does not exist for this rig (an eigenvalue label not found, a decay
/// not measurable).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Row {
    pub status: &'static str,
    /// `nominal` or `own` (a design for this rig).
    pub controllers: &'static str,
    /// Wall time of the own design (s).
    pub design_s: Option<f64>,
    /// Labels of the eigenvalues near the unstable modes (540 to 580 Hz, decaying slower
    /// than 20 1/s), by frequency: `m5a`, `m5b` (the m = 5 pair, lower frequency first),
    /// `m6`, `other` (see `rijke_model::plant::modes`).
    pub eig_labels: String,
    /// How many of them grow.
    pub eig_n_unstable: usize,
    pub m5a_freq_hz: Option<f64>,
    pub m5a_growth_rate_per_s: Option<f64>,
    pub m5b_freq_hz: Option<f64>,
    pub m5b_growth_rate_per_s: Option<f64>,
    pub m6_freq_hz: Option<f64>,
    pub m6_growth_rate_per_s: Option<f64>,
    /// `f(m5b) - f(m5a)`: the split of the degenerate pair.
    pub m5_split_hz: Option<f64>,
    /// Open loop at T: `cos6`, `spinning_m5`, `standing_m5`, `mixed` or `decaying`.
    pub ol_type: &'static str,
    pub ol_window_start_s: f64,
    pub ol_window_end_s: f64,
    pub ol_m5c_pa: f64,
    pub ol_m5s_pa: f64,
    pub ol_m6c_pa: f64,
    /// `sqrt(A5c^2 + A5s^2)`.
    pub ol_m5_pa: f64,
    /// `A5s / A5c`.
    pub ol_m5_ratio: f64,
    /// Phase lag of sin 5 behind cos 5 (degrees).
    pub ol_m5_phase_deg: f64,
    /// Spin ratio of the m = 5 pair (+-1 spinning, 0 standing).
    pub ol_m5_spin: f64,
    /// Largest relative change of an amplitude against the half second before.
    pub ol_relative_change: f64,
    pub ol_settled: bool,
    pub cl_stable: bool,
    /// Some mode above the floor and not falling at the end.
    pub cl_growing: bool,
    pub cl_end_m5c_pa: f64,
    pub cl_end_m5s_pa: f64,
    pub cl_end_m6c_pa: f64,
    pub cl_floor_pa: f64,
    /// Reduction of the PSD peak (400-700 Hz) at microphone 3 from the second before T to
    /// the end of the closed loop.
    pub cl_reduction_db: f64,
    pub cl_uncontrolled_peak_hz: f64,
    pub cl_uncontrolled_peak_db: f64,
    pub cl_controlled_peak_hz: f64,
    pub cl_controlled_peak_db: f64,
    pub cl_decay_m5c_per_s: Option<f64>,
    pub cl_decay_m5s_per_s: Option<f64>,
    pub cl_decay_m6c_per_s: Option<f64>,
}

/// What `rijke sample` prints for an invalid rig.
#[derive(Serialize)]
pub struct InvalidRow<'a> {
    pub status: &'static str,
    pub error: &'a str,
}

/// Runs one sample: eigenvalues, the run through our master, the classification.
pub fn run_sample(spec: &SampleSpec) -> Result<Row, SampleError> {
    let rig = spec.rig().map_err(SampleError::InvalidRig)?;
    for f in [&spec.plant_fmu, &spec.controller_fmu] {
        if !f.is_file() {
            return Err(SampleError::Failed(format!(
                "{}: no such FMU (`rijke package` writes them to {DEFAULT_FMU_DIR})",
                f.display()
            )));
        }
    }
    let sc = spec.scenario();
    // An own design travels in a copy of the controller FMU (kept until the run is done).
    let (own, design_s) = match spec.controllers {
        Controllers::Nominal => (None, None),
        Controllers::Own => {
            let t0 = std::time::Instant::now();
            let d = design_with_options(&rig, &DesignOptions::default())
                .map_err(|e| SampleError::Failed(format!("design for the sampled rig: {e}")))?;
            let json = serde_json::to_vec(&d).map_err(|e| SampleError::Failed(e.to_string()))?;
            let dir = tempfile::tempdir().map_err(|e| SampleError::Failed(e.to_string()))?;
            let fmu = with_design(&spec.controller_fmu, &json, dir.path())
                .map_err(SampleError::Failed)?;
            (Some((dir, fmu)), Some(t0.elapsed().as_secs_f64()))
        }
    };
    let controller = own.as_ref().map_or(&spec.controller_fmu, |(_, f)| f);
    // The eigenvalues come from the plant FMU, which decomposes the rig at initialization.
    let (tr, modes) = through_master::run_with(
        &sc,
        &spec.tube_start_values(&rig),
        &spec.plant_fmu,
        controller,
        None,
    )
    .map_err(SampleError::Failed)?;
    let mut r = row(spec, &modes, &tr);
    r.design_s = design_s;
    Ok(r)
}

/// A copy of the controller FMU `fmu` in `dir` whose `resources/design.json` is `design`.
pub fn with_design(
    fmu: &std::path::Path,
    design: &[u8],
    dir: &std::path::Path,
) -> Result<PathBuf, String> {
    use std::io::Write;
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", fmu.display());
    let src = std::fs::File::open(fmu).map_err(|e| err(&e))?;
    let mut zin = zip::ZipArchive::new(src).map_err(|e| err(&e))?;
    let name = fmu.file_name().ok_or_else(|| err(&"not a file"))?;
    let out = dir.join(name);
    let mut zout = zip::ZipWriter::new(std::fs::File::create(&out).map_err(|e| err(&e))?);
    let resource = format!("resources/{}", rijke_fmu_models::controller::DESIGN_FILE);
    let mut found = false;
    for i in 0..zin.len() {
        let f = zin.by_index_raw(i).map_err(|e| err(&e))?;
        if f.name().map_err(|e| err(&e))? == resource {
            found = true;
            continue;
        }
        zout.raw_copy_file(f).map_err(|e| err(&e))?;
    }
    if !found {
        return Err(err(&format!("no {resource}: not a ModalLQG FMU")));
    }
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    zout.start_file(resource.as_str(), opts)
        .map_err(|e| err(&e))?;
    zout.write_all(design).map_err(|e| err(&e))?;
    zout.finish().map_err(|e| err(&e))?;
    Ok(out)
}

/// The row of a recorded run (eigenvalues given).
pub fn row(spec: &SampleSpec, modes: &[ModeNear], tr: &Trace) -> Row {
    let t = spec.open_loop_s;
    let stop = t + spec.closed_loop_s;
    let pick = |label: &str| modes.iter().find(|m| m.label == label);
    let (m5a, m5b, m6) = (pick("m5a"), pick("m5b"), pick("m6"));
    let ol = open_loop(tr, t);
    let cl = closed_loop(tr, t, stop, spec.noise_rms);
    // The controlled spectrum: the last LAST_WINDOW s, or the second half of a shorter
    // closed loop (its first half holds the decay).
    let w = LAST_WINDOW.min(0.5 * spec.closed_loop_s);
    let sp = spectra(tr, ((t - 1.0).max(0.0), t), (stop - w, stop));
    let decay = |i: usize| mode_decay(tr, i, t, stop, (stop - w, stop)).decay_rate_per_s;
    Row {
        status: "ok",
        controllers: spec.controllers.name(),
        design_s: None,
        eig_labels: modes
            .iter()
            .map(|m| m.label.as_str())
            .collect::<Vec<_>>()
            .join(","),
        eig_n_unstable: modes.iter().filter(|m| m.growth_rate > 0.0).count(),
        m5a_freq_hz: m5a.map(|m| m.freq_hz),
        m5a_growth_rate_per_s: m5a.map(|m| m.growth_rate),
        m5b_freq_hz: m5b.map(|m| m.freq_hz),
        m5b_growth_rate_per_s: m5b.map(|m| m.growth_rate),
        m6_freq_hz: m6.map(|m| m.freq_hz),
        m6_growth_rate_per_s: m6.map(|m| m.growth_rate),
        m5_split_hz: m5_split_hz(modes),
        ol_type: ol.kind,
        ol_window_start_s: t - OL_WINDOW,
        ol_window_end_s: t,
        ol_m5c_pa: ol.amplitude[0],
        ol_m5s_pa: ol.amplitude[1],
        ol_m6c_pa: ol.amplitude[2],
        ol_m5_pa: ol.m5,
        ol_m5_ratio: ol.ratio,
        ol_m5_phase_deg: ol.phase_deg,
        ol_m5_spin: ol.spin,
        ol_relative_change: ol.relative_change,
        ol_settled: ol.relative_change < OL_SETTLED,
        cl_stable: cl.stable,
        cl_growing: cl.growing,
        cl_end_m5c_pa: cl.end[0],
        cl_end_m5s_pa: cl.end[1],
        cl_end_m6c_pa: cl.end[2],
        cl_floor_pa: cl.floor,
        cl_reduction_db: sp.reduction_db,
        cl_uncontrolled_peak_hz: sp.uncontrolled_peak_hz,
        cl_uncontrolled_peak_db: sp.uncontrolled_peak_db,
        cl_controlled_peak_hz: sp.controlled_peak_hz,
        cl_controlled_peak_db: sp.controlled_peak_db,
        cl_decay_m5c_per_s: decay(0),
        cl_decay_m5s_per_s: decay(1),
        cl_decay_m6c_per_s: decay(2),
    }
}

/// The open-loop state at T.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenLoop {
    pub kind: &'static str,
    /// cos 5, sin 5, cos 6 over `[T - 0.5, T)` (Pa).
    pub amplitude: [f64; 3],
    pub m5: f64,
    pub ratio: f64,
    pub phase_deg: f64,
    pub spin: f64,
    pub relative_change: f64,
}

/// Classifies the open loop at `t` (see the module documentation).
pub fn open_loop(tr: &Trace, t: f64) -> OpenLoop {
    let now_w = tr.window(t - OL_WINDOW, t);
    let before_w = tr.window(t - 2.0 * OL_WINDOW, t - OL_WINDOW);
    let now = [0, 1, 2].map(|i| amplitude(&tr.modal[i], now_w.clone()));
    let before = [0, 1, 2].map(|i| amplitude(&tr.modal[i], before_w.clone()));
    let total: f64 = now.iter().sum();
    let relative_change = (0..3)
        .filter(|&i| now[i] > 1e-3 * total)
        .map(|i| (now[i] - before[i]).abs() / now[i])
        .fold(0.0, f64::max);
    let m5 = now[0].hypot(now[1]);
    let (ratio, phase_deg, spin) = pair(&tr.modal[0][now_w.clone()], &tr.modal[1][now_w]);
    let largest = m5.max(now[2]);
    let falling = (0..3).all(|i| now[i] <= (1.0 - OL_DECAYING) * before[i]);
    let kind = if largest < OL_NONE_PA || falling {
        "decaying"
    } else if m5 < OL_PRESENT * now[2] {
        "cos6"
    } else if now[2] >= OL_PRESENT * largest {
        "mixed"
    } else if spin.abs() >= OL_SPIN {
        "spinning_m5"
    } else {
        "standing_m5"
    };
    OpenLoop {
        kind,
        amplitude: now,
        m5,
        ratio,
        phase_deg,
        spin,
        relative_change,
    }
}

/// Amplitude ratio `|Zs| / |Zc|`, phase lag (degrees) of `s` behind `c` and spin ratio
/// `2 Im(Zc conj Zs) / (|Zc|^2 + |Zs|^2)`, from the spectra summed over the positive
/// frequencies (the analytic signals' mean products).
pub fn pair(c: &[f64], s: &[f64]) -> (f64, f64, f64) {
    let n = c.len().min(s.len());
    if n < 4 {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let fft = FftPlanner::new().plan_fft_forward(n);
    let spectrum = |x: &[f64]| {
        let mut b: Vec<Complex<f64>> = x[..n].iter().map(|v| Complex::new(*v, 0.0)).collect();
        fft.process(&mut b);
        b
    };
    let (zc, zs) = (spectrum(c), spectrum(s));
    let mut cross = Complex::new(0.0, 0.0);
    let (mut pc, mut ps) = (0.0, 0.0);
    for k in 1..n.div_ceil(2) {
        cross += zc[k] * zs[k].conj();
        pc += zc[k].norm_sqr();
        ps += zs[k].norm_sqr();
    }
    let ratio = if pc > 0.0 { (ps / pc).sqrt() } else { f64::NAN };
    let spin = if pc + ps > 0.0 {
        2.0 * cross.im / (pc + ps)
    } else {
        0.0
    };
    (ratio, cross.arg().to_degrees(), spin)
}

/// The closed loop's end state.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosedLoop {
    pub stable: bool,
    pub growing: bool,
    /// cos 5, sin 5, cos 6 over the last window (Pa).
    pub end: [f64; 3],
    pub floor: f64,
}

/// Judges the closed loop from `t_on` to `stop` (see the module documentation).
pub fn closed_loop(tr: &Trace, t_on: f64, stop: f64, noise_rms: f64) -> ClosedLoop {
    let w = CL_END_WINDOW.min(0.25 * (stop - t_on));
    let end = [0, 1, 2].map(|i| amplitude(&tr.modal[i], tr.window(stop - w, stop)));
    let prev = [0, 1, 2].map(|i| amplitude(&tr.modal[i], tr.window(stop - 2.0 * w, stop - w)));
    let on = [0, 1, 2]
        .map(|i| amplitude(&tr.modal[i], tr.window(t_on - OL_WINDOW, t_on)))
        .into_iter()
        .fold(0.0, f64::max);
    let floor = CL_FLOOR_PA_PER_NOISE * noise_rms;
    let ok = |i: usize| end[i] <= floor || (end[i] <= CL_END_FRACTION * on && end[i] < prev[i]);
    let growing = (0..3).any(|i| end[i] > floor && end[i] >= prev[i]);
    ClosedLoop {
        stable: (0..3).all(ok),
        growing,
        end,
        floor,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const H: f64 = 1.0 / 8192.0;
    const F: f64 = 558.0;

    /// A trace over `[0, stop)` whose modal pressures are `modal(t)`.
    fn trace(stop: f64, modal: impl Fn(f64) -> [f64; 3]) -> Trace {
        let mut tr = Trace::default();
        for k in 0..(stop / H).round() as usize {
            let t = k as f64 * H;
            let m = modal(t);
            tr.push(t, m[0] + m[1] + m[2], m);
        }
        tr
    }

    /// A named synthetic run: modal pressures against time.
    type Case = (&'static str, Box<dyn Fn(f64) -> [f64; 3]>);

    fn wave(a: f64, phase: f64, t: f64) -> f64 {
        a * (2.0 * PI * F * t - phase).cos()
    }

    #[test]
    fn the_open_loop_types_follow_the_documented_rule() {
        let cases: [Case; 6] = [
            (
                "cos6",
                Box::new(|t| [wave(3.0, 0.0, t), 0.0, wave(500.0, 0.0, t)]),
            ),
            (
                "spinning_m5",
                // Unequal (170 / 202 Pa) but a quarter period apart: still spinning.
                Box::new(|t| [wave(170.0, 0.0, t), wave(202.0, PI / 2.0, t), 1.0]),
            ),
            (
                "standing_m5",
                // In phase, any orientation: standing.
                Box::new(|t| [wave(300.0, 0.0, t), wave(120.0, 0.0, t), 0.0]),
            ),
            (
                "mixed",
                Box::new(|t| {
                    [
                        wave(200.0, 0.0, t),
                        wave(200.0, PI / 2.0, t),
                        wave(300.0, 0.0, t),
                    ]
                }),
            ),
            (
                "decaying",
                Box::new(|t| {
                    let a = 100.0 * (-0.5 * t).exp();
                    [wave(a, 0.0, t), wave(a, PI / 2.0, t), wave(2.0 * a, 0.0, t)]
                }),
            ),
            (
                "decaying",
                Box::new(|t| [wave(0.5, 0.0, t), 0.0, wave(0.6, 0.0, t)]),
            ),
        ];
        for (want, f) in cases {
            let ol = open_loop(&trace(3.0, f), 3.0);
            assert_eq!(ol.kind, want, "{ol:?}");
        }
    }

    #[test]
    fn the_pair_gives_ratio_phase_and_spin() {
        let tr = trace(1.0, |t| [wave(100.0, 0.0, t), wave(50.0, PI / 3.0, t), 0.0]);
        let w = tr.window(0.5, 1.0);
        let (ratio, phase, spin) = pair(&tr.modal[0][w.clone()], &tr.modal[1][w]);
        assert!((ratio - 0.5).abs() < 1e-2, "{ratio}");
        assert!((phase - 60.0).abs() < 1.0, "{phase}");
        let want = 2.0 * 0.5 * (PI / 3.0).sin() / 1.25;
        assert!((spin - want).abs() < 1e-2, "{spin} vs {want}");
    }

    #[test]
    fn the_closed_loop_is_stable_only_when_every_mode_decays_or_sits_at_the_floor() {
        let on = 2.0;
        let stop = 4.0;
        let decays = trace(stop, |t| {
            let a = if t < on {
                500.0
            } else {
                500.0 * (-20.0 * (t - on)).exp()
            };
            [wave(0.005, 0.0, t), 0.0, wave(a.max(0.005), 0.0, t)]
        });
        let c = closed_loop(&decays, on, stop, 1e-5);
        assert!(c.stable && !c.growing, "{c:?}");
        let held = trace(stop, |t| [0.0, 0.0, wave(300.0, 0.0, t)]);
        let c = closed_loop(&held, on, stop, 1e-5);
        assert!(!c.stable && c.growing, "{c:?}");
        // A mode held down at switch-on that the controllers destabilise.
        let grows = trace(stop, |t| {
            let a5 = if t < on {
                0.3
            } else {
                0.3 * (2.0 * (t - on)).exp()
            };
            [
                wave(a5, 0.0, t),
                0.0,
                wave(if t < on { 500.0 } else { 0.005 }, 0.0, t),
            ]
        });
        let c = closed_loop(&grows, on, stop, 1e-5);
        assert!(!c.stable && c.growing, "{c:?}");
    }

    #[test]
    fn a_deviation_scales_the_nominal_value_of_its_tube() {
        let mut d = [0.0; N_TUBES];
        d[2] = 0.01;
        let spec = SampleSpec::parse(
            &serde_json::json!({"deviations": {"heat_gain": d}, "open_loop_s": 2, "closed_loop_s": 1})
                .to_string(),
        )
        .unwrap();
        let rig = spec.rig().unwrap();
        assert_eq!(rig.tubes[2].heat_gain, 0.5 * 1.01);
        assert_eq!(rig.tubes[3], Tube::default());
    }
}
