//! The plant FMU model `AnnularRijke`: the time-domain plant of `rijke_model::plant` behind the
//! FMI variables. Start values come from the library defaults (one source of truth).

use rijke_fmi_export::{
    units, CoSimModel, Context, DefaultExperiment, ModelInfo, StepResult, UnitDef,
};
use rijke_model::plant::modes::ModeNear;
use rijke_model::plant::{Plant, PlantConfig, PlantState};
use rijke_model::rig::params::{Annulus, Speakers, Tube, N_TUBES};
use rijke_model::rig::RigParams;

fn tube() -> Tube {
    Tube::default()
}
fn annulus() -> Annulus {
    Annulus::default()
}
fn speakers() -> Speakers {
    Speakers::default()
}
fn plant() -> PlantConfig {
    PlantConfig::default()
}

rijke_fmi_export::variables! {
    /// Variables of the AnnularRijke FMU.
    pub struct PlantVars {
        v_act: [Real; 6] { causality: input, unit: "V", start: 0.0, min: -1e3, max: 1e3,
            description: "Speaker voltage; speaker j at 30 + (j-1) 60 deg" },
        p_mic: [Real; 12] { causality: output, unit: "Pa", depends_on: [],
            description: "Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" },
        p_m5c: Real { causality: output, unit: "Pa", depends_on: [],
            description: "Modal pressure cos m=5: e_mic(cos 5)^T p_mic" },
        p_m5s: Real { causality: output, unit: "Pa", depends_on: [],
            description: "Modal pressure sin m=5: e_mic(sin 5)^T p_mic" },
        p_m6c: Real { causality: output, unit: "Pa", depends_on: [],
            description: "Modal pressure cos m=6: e_mic(cos 6)^T p_mic" },
        hot: Boolean { causality: parameter, start: true,
            description: "Heating grids on (T_ds downstream); off: the downstream gas is at T_us" },
        T_us: Real { causality: parameter, unit: "K", start: tube().t_us, min: 100.0, max: 2000.0,
            description: "Upstream (cold) gas temperature" },
        T_ds: Real { causality: parameter, unit: "K", start: tube().t_ds, min: 100.0, max: 2000.0,
            description: "Downstream (hot) gas temperature, grids and annulus (used when hot)" },
        ct: Real { causality: parameter, unit: "s", start: tube().ct, min: 1e-6, max: 1.0,
            description: "Heat-release time constant of F(s) = 0.5/(1 + s ct)" },
        alpha: Real { causality: parameter, unit: "1", start: annulus().alpha, min: 0.0, max: 1.0,
            description: "Annulus modal damping factor: alpha_ml = alpha omega_ml" },
        u_sat: Real { causality: parameter, unit: "m/s", start: plant().u_sat, min: 1e-6, max: 100.0,
            description: "Saturation of each grid's heat-release input u_us" },
        noise_rms: Real { causality: parameter, unit: "m/s", start: plant().noise_rms, min: 0.0, max: 10.0,
            description: "RMS of the white noise at each grid's downstream velocity (new sample every 1/8192 s)" },
        noise_seed: Integer { causality: parameter, start: plant().noise_seed as i32, min: 0, max: 2147483647,
            description: "Seed of the deterministic noise generator" },
        a0_m5c: Real { causality: parameter, unit: "Pa", start: plant().a0[0], min: -1e5, max: 1e5,
            description: "Initial amplitude along the unstable cos m=5 eigenvector (phase 0); 0 with the others: start from rest" },
        a0_m5s: Real { causality: parameter, unit: "Pa", start: plant().a0[1], min: -1e5, max: 1e5,
            description: "Initial amplitude along the unstable sin m=5 eigenvector, a quarter period behind cos m=5" },
        a0_m6c: Real { causality: parameter, unit: "Pa", start: plant().a0[2], min: -1e5, max: 1e5,
            description: "Initial amplitude along the unstable cos m=6 eigenvector (phase 0)" },
        Lt: Real { causality: parameter, unit: "m", start: tube().lt, min: 0.01, max: 5.0,
            description: "Tube length, open end to annulus (all tubes)" },
        xg: Real { causality: parameter, unit: "m", start: tube().xg, min: 0.001, max: 5.0,
            description: "Grid position from the open end; xm < xg < Lt" },
        xm: Real { causality: parameter, unit: "m", start: tube().xm, min: 0.001, max: 5.0,
            description: "Microphone position from the open end; xm < xg" },
        Rt: Real { causality: parameter, unit: "m", start: tube().rt, min: 0.001, max: 0.5,
            description: "Tube inner radius" },
        La: Real { causality: parameter, unit: "m", start: annulus().la, min: 0.01, max: 10.0,
            description: "Annulus axial length" },
        R_outer: Real { causality: parameter, unit: "m", start: annulus().r_outer, min: 0.01, max: 10.0,
            description: "Annulus outer radius; R_inner < R_outer" },
        R_inner: Real { causality: parameter, unit: "m", start: annulus().r_inner, min: 0.001, max: 10.0,
            description: "Annulus inner radius" },
        xsp: Real { causality: parameter, unit: "m", start: speakers().xsp, min: 0.0, max: 10.0,
            description: "Speaker axial position downstream of the annulus' upstream wall; xsp <= La" },
        K_speaker: Real { causality: parameter, unit: "m/(s.V)", start: speakers().gain, min: 1e-3, max: 1e6,
            description: "Speaker gain K of G(s) = K (s/(s + 2 pi 200))^2 exp(-0.6 ms s)" },
        substeps: Integer { causality: parameter, start: plant().substeps as i32, min: 1, max: 64,
            description: "Internal steps per 1/8192 s; the saturation excess is held over one internal step" },
        heat_gain: Real { causality: parameter, unit: "1", start: tube().heat_gain, min: 0.0, max: 10.0,
            description: "Heat-release gain g of F(s) = g/(1 + s ct), all tubes (Eq. 10: 0.5)" },
        tube_Lt: [Real; 12] { causality: parameter, unit: "m", start: tube().lt, min: 0.01, max: 5.0,
            description: "Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" },
        tube_xg: [Real; 12] { causality: parameter, unit: "m", start: tube().xg, min: 0.001, max: 5.0,
            description: "Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k < xg_k < Lt_k" },
        tube_xm: [Real; 12] { causality: parameter, unit: "m", start: tube().xm, min: 0.001, max: 5.0,
            description: "Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" },
        tube_Rt: [Real; 12] { causality: parameter, unit: "m", start: tube().rt, min: 0.001, max: 0.5,
            description: "Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" },
        tube_T_us: [Real; 12] { causality: parameter, unit: "K", start: tube().t_us, min: 100.0, max: 2000.0,
            description: "Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" },
        tube_T_ds: [Real; 12] { causality: parameter, unit: "K", start: tube().t_ds, min: 100.0, max: 2000.0,
            description: "Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" },
        tube_ct: [Real; 12] { causality: parameter, unit: "s", start: tube().ct, min: 1e-6, max: 1.0,
            description: "Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" },
        tube_heat_gain: [Real; 12] { causality: parameter, unit: "1", start: tube().heat_gain, min: 0.0, max: 10.0,
            description: "Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" },
        eig_count: Integer { causality: calculated_parameter,
            description: "Eigenvalues of the rig near the unstable modes: 540-580 Hz, decaying slower than 20 1/s, by frequency (from the plant's decomposition)" },
        eig_labels: String { causality: calculated_parameter,
            description: "Their labels, comma-separated: m5a, m5b (the m=5 pair, lower frequency first), m6, other (controlled patterns under half of the eigenvector's microphone pressure)" },
        eig_freq: [Real; 8] { causality: calculated_parameter, unit: "Hz",
            description: "Frequency of eigenvalue k (0 beyond eig_count)" },
        eig_growth_rate: [Real; 8] { causality: calculated_parameter, unit: "1/s",
            description: "Real part of eigenvalue k: positive grows (0 beyond eig_count)" },
        eig_fraction_m5c: [Real; 8] { causality: calculated_parameter, unit: "1",
            description: "Fraction of eigenvector k's |p_mic|^2 in the cos m=5 pattern" },
        eig_fraction_m5s: [Real; 8] { causality: calculated_parameter, unit: "1",
            description: "Fraction of eigenvector k's |p_mic|^2 in the sin m=5 pattern" },
        eig_fraction_m6c: [Real; 8] { causality: calculated_parameter, unit: "1",
            description: "Fraction of eigenvector k's |p_mic|^2 in the cos m=6 pattern" },
    }
}

/// Slots of the `eig_*` arrays: more than rigs have near the unstable modes (5, the
/// symmetric rig and each of the 200 random rigs of the no-hang test); further ones are left
/// out (`eig_count` still counts them).
pub const EIG_SLOTS: usize = 8;

/// One per-tube quantity: the all-tube variable, the per-tube array and the nominal value.
/// Tube k's value is `per_tube[k] * (all / nominal)`, so the per-tube arrays (defaults: the
/// nominal values) and the all-tube parameters combine: either alone gives its own values,
/// both scale.
struct PerTube<'a> {
    all_name: &'static str,
    all: f64,
    per_tube: &'a [f64; N_TUBES],
    nominal: f64,
}

impl PerTube<'_> {
    fn value(&self, k: usize) -> f64 {
        // The all-tube factor first: exactly 1 at its default, so tube values are exact.
        self.per_tube[k] * (self.all / self.nominal)
    }
    /// Whether tube k takes the all-tube value (its per-tube entry is the nominal one).
    fn is_nominal(&self, k: usize) -> bool {
        self.per_tube[k] == self.nominal
    }
    /// How tube k's value came about, for messages.
    fn origin(&self, k: usize) -> String {
        if self.is_nominal(k) {
            format!("'{}' = {}", self.all_name, self.all)
        } else {
            format!(
                "'{}' = {} x 'tube_{}[{}]' = {} / {}",
                self.all_name,
                self.all,
                self.all_name,
                k + 1,
                self.per_tube[k],
                self.nominal
            )
        }
    }
}

/// The per-tube quantities in the order of `Tube`'s fields.
fn per_tube(v: &PlantVars) -> [PerTube<'_>; 8] {
    let n = tube();
    let q = |all_name, all, per_tube, nominal| PerTube {
        all_name,
        all,
        per_tube,
        nominal,
    };
    [
        q("Lt", v.Lt, &v.tube_Lt, n.lt),
        q("xg", v.xg, &v.tube_xg, n.xg),
        q("xm", v.xm, &v.tube_xm, n.xm),
        q("Rt", v.Rt, &v.tube_Rt, n.rt),
        q("T_us", v.T_us, &v.tube_T_us, n.t_us),
        q("T_ds", v.T_ds, &v.tube_T_ds, n.t_ds),
        q("ct", v.ct, &v.tube_ct, n.ct),
        q("heat_gain", v.heat_gain, &v.tube_heat_gain, n.heat_gain),
    ]
}

/// Tube k of the rig the variables describe.
fn tube_of(v: &PlantVars, k: usize) -> Tube {
    let [lt, xg, xm, rt, t_us, t_ds, ct, heat_gain] = per_tube(v).map(|q| q.value(k));
    Tube {
        lt,
        xg,
        xm,
        rt,
        t_us,
        t_ds: if v.hot { t_ds } else { t_us },
        ct,
        heat_gain,
    }
}

/// Checks that `small < large` in every tube, naming the tube and the variables.
fn check_order(v: &PlantVars, small: usize, large: usize) -> Result<(), String> {
    let q = per_tube(v);
    let (a, b) = (&q[small], &q[large]);
    for k in 0..N_TUBES {
        if a.value(k) < b.value(k) {
            continue;
        }
        return Err(if a.is_nominal(k) && b.is_nominal(k) {
            format!(
                "variable '{}' = {} must be smaller than '{}' = {} (valid range below {})",
                a.all_name, a.all, b.all_name, b.all, b.all_name
            )
        } else {
            format!(
                "tube {}: {} = {} m ({}) must be smaller than {} = {} m ({})",
                k + 1,
                a.all_name,
                a.value(k),
                a.origin(k),
                b.all_name,
                b.value(k),
                b.origin(k)
            )
        });
    }
    Ok(())
}

/// Checks each tube's effective values against the ranges of their variables.
fn check_ranges(v: &PlantVars) -> Result<(), String> {
    let decls = <PlantVars as rijke_fmi_export::Variables>::declarations();
    for q in per_tube(v) {
        let Some(d) = decls.iter().find(|d| d.name == q.all_name) else {
            continue;
        };
        let (lo, hi) = (
            d.min.unwrap_or(f64::NEG_INFINITY),
            d.max.unwrap_or(f64::INFINITY),
        );
        for k in 0..N_TUBES {
            let x = q.value(k);
            if !(x >= lo && x <= hi) {
                return Err(format!(
                    "tube {}: {} = {x} ({}) is outside [{lo}, {hi}]",
                    k + 1,
                    q.all_name,
                    q.origin(k)
                ));
            }
        }
    }
    Ok(())
}

/// Builds the plant configuration from the variables.
pub fn config(v: &PlantVars) -> PlantConfig {
    let mut rig = RigParams::hot();
    let t_ds = if v.hot { v.T_ds } else { v.T_us };
    rig.set_temperatures(v.T_us, t_ds);
    for (k, t) in rig.tubes.iter_mut().enumerate() {
        *t = tube_of(v, k);
    }
    rig.annulus.alpha = v.alpha;
    rig.annulus.la = v.La;
    rig.annulus.r_outer = v.R_outer;
    rig.annulus.r_inner = v.R_inner;
    rig.speakers.xsp = v.xsp;
    rig.speakers.gain = v.K_speaker;
    PlantConfig {
        rig,
        u_sat: v.u_sat,
        noise_rms: v.noise_rms,
        noise_seed: v.noise_seed as u64,
        a0: [v.a0_m5c, v.a0_m5s, v.a0_m6c],
        substeps: v.substeps as usize,
        ..PlantConfig::default()
    }
}

/// Most internal steps one `doStep` may take (2048 s at 8192 Hz, substeps = 1); a longer
/// step is discarded instead of running for hours (or, for h near f64::MAX, forever).
pub const MAX_INTERNAL_STEPS: f64 = (1u64 << 24) as f64;

/// The AnnularRijke model: the plant is built at the end of initialization.
pub struct AnnularRijke {
    plant: Option<Plant>,
    /// The plant built in Initialization Mode for a Get of its outputs or eigenvalues;
    /// ExitInitializationMode takes it if the parameters are still the same.
    prepared: Option<Plant>,
}

const MODEL_UNITS: &[UnitDef] = &[
    units::V,
    units::PA,
    units::K,
    units::S,
    units::M,
    units::M_PER_S,
    units::ONE,
    units::HZ,
    units::PER_S,
    UnitDef::new("m/(s.V)").kg(-1).m(-1).s(2).a(1),
];

impl AnnularRijke {
    /// The plant of the variables' parameters (the one prepared in Initialization Mode if
    /// they are still its own), its outputs and eigenvalues written into the variables.
    fn plant_for(&mut self, v: &mut PlantVars) -> Result<Plant, String> {
        let cfg = config(v);
        let plant = match self.prepared.take() {
            Some(p) if *p.config() == cfg => p,
            _ => Plant::new(cfg)?,
        };
        Self::write_outputs(&plant, v);
        Self::write_modes(&plant.modes_near_unstable()?, v);
        Ok(plant)
    }

    fn write_modes(modes: &[ModeNear], v: &mut PlantVars) {
        v.eig_count = modes.len() as i32;
        v.eig_labels = modes
            .iter()
            .map(|m| m.label.as_str())
            .collect::<Vec<_>>()
            .join(",");
        for k in 0..EIG_SLOTS {
            let m = modes.get(k);
            v.eig_freq[k] = m.map_or(0.0, |m| m.freq_hz);
            v.eig_growth_rate[k] = m.map_or(0.0, |m| m.growth_rate);
            v.eig_fraction_m5c[k] = m.map_or(0.0, |m| m.fraction[0]);
            v.eig_fraction_m5s[k] = m.map_or(0.0, |m| m.fraction[1]);
            v.eig_fraction_m6c[k] = m.map_or(0.0, |m| m.fraction[2]);
        }
    }

    fn write_outputs(plant: &Plant, v: &mut PlantVars) {
        v.p_mic.copy_from_slice(plant.p_mic());
        let m = plant.modal_pressures();
        v.p_m5c = m[0];
        v.p_m5s = m[1];
        v.p_m6c = m[2];
    }
}

impl CoSimModel for AnnularRijke {
    type Vars = PlantVars;
    const INFO: ModelInfo = ModelInfo {
        description:
            "Annular Rijke tube (Gelbert et al. 2012): 976-state acoustic network of 12 heated \
                      tubes and an annulus, with heat-release saturation and noise",
        author: "rijke project",
        version: env!("CARGO_PKG_VERSION"),
        license: "MIT",
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(15.0),
            tolerance: None,
            step_size: Some(1.0 / 8192.0),
        }),
        log_categories: &[("logModel", "Plant construction and stepping messages")],
        units: MODEL_UNITS,
        ..ModelInfo::new("AnnularRijke", "AnnularRijke")
    };

    fn instantiate(_ctx: &Context) -> Result<Self, String> {
        Ok(AnnularRijke {
            plant: None,
            prepared: None,
        })
    }

    fn validate(v: &PlantVars) -> Result<(), String> {
        // Tube fields: Lt 0, xg 1, xm 2.
        check_order(v, 2, 1)?;
        check_order(v, 1, 0)?;
        check_ranges(v)?;
        if v.R_inner >= v.R_outer {
            return Err(format!(
                "variable 'R_inner' = {} must be smaller than 'R_outer' = {} (valid range [0.001, R_outer))",
                v.R_inner, v.R_outer
            ));
        }
        if v.xsp > v.La {
            return Err(format!(
                "variable 'xsp' = {} must not exceed 'La' = {} (valid range [0, La])",
                v.xsp, v.La
            ));
        }
        config(v).validate()
    }

    fn initialize(
        &mut self,
        v: &mut PlantVars,
        start_time: f64,
        ctx: &Context,
    ) -> Result<(), String> {
        let t0 = std::time::Instant::now();
        let plant = self.plant_for(v)?;
        if start_time != 0.0 {
            ctx.log(
                "logModel",
                &format!("start time {start_time}: the initial state is the state at that time"),
            );
        }
        ctx.log(
            "logModel",
            &format!(
                "plant built in {:.1} ms; components {:?}",
                t0.elapsed().as_secs_f64() * 1e3,
                plant.component_sizes()
            ),
        );
        self.plant = Some(plant);
        Ok(())
    }

    fn initialization_values(&mut self, v: &mut PlantVars, _ctx: &Context) -> Result<(), String> {
        self.prepared = Some(self.plant_for(v)?);
        Ok(())
    }

    fn do_step(
        &mut self,
        v: &mut PlantVars,
        _t: f64,
        h: f64,
        _ctx: &Context,
    ) -> Result<StepResult, String> {
        let plant = self.plant.as_mut().ok_or("the plant is not initialized")?;
        let internal = plant.internal_steps(h);
        if internal > MAX_INTERNAL_STEPS {
            return Ok(StepResult::Discard(format!(
                "communication step {h:e} s needs {internal:e} internal steps, more than \
                 {MAX_INTERNAL_STEPS}; use shorter steps"
            )));
        }
        // A failed step leaves the plant as it was (Plant::step is atomic).
        if let Err(e) = plant.step(&v.v_act, h) {
            return Ok(StepResult::Discard(e));
        }
        Self::write_outputs(plant, v);
        Ok(StepResult::Ok)
    }

    fn save_state(&self) -> Vec<u8> {
        match &self.plant {
            Some(p) => serde_json::to_vec(&SavedPlant {
                config: p.config().clone(),
                state: p.state(),
            })
            .unwrap_or_default(),
            None => Vec::new(),
        }
    }

    /// Restores a plant saved by [`save_state`](Self::save_state). The saved configuration
    /// decides which plant the state belongs to: an instance that has no plant yet (fresh,
    /// reset) or one built from other parameters gets the saved plant rebuilt first.
    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        if bytes.is_empty() {
            self.plant = None;
            return Ok(());
        }
        let saved: SavedPlant =
            serde_json::from_slice(bytes).map_err(|e| format!("plant state is malformed: {e}"))?;
        match &mut self.plant {
            Some(p) if *p.config() == saved.config => p.restore(&saved.state),
            _ => {
                let mut p = Plant::new(saved.config)?;
                p.restore(&saved.state)?;
                self.plant = Some(p);
                Ok(())
            }
        }
    }
}

/// The model part of an FMU state: the plant's configuration and its evolving state.
#[derive(serde::Serialize, serde::Deserialize)]
struct SavedPlant {
    config: PlantConfig,
    state: PlantState,
}

/// Introduction of the plant's `documentation/index.html`.
pub const DOCUMENTATION: &str = r#"
<p>The annular Rijke tube of Gelbert, Moeck, Paschereit and King, <i>Feedback control of unstable
thermoacoustic modes in an annular Rijke tube</i>, Control Engineering Practice 20 (2012) 770-782:
twelve tubes with heating grids feed one annulus. The acoustic network has 976 states
(12 x (7 + 8 + 1 + 16) tube states, 550 annulus states, 6 x 7 speaker states); with the grids hot,
cos/sin m = 5 (557 Hz) and cos m = 6 (560 Hz) are unstable with growth rates of 0.31 and 0.45 1/s.</p>
<h2>Model</h2>
<ul>
<li>Linear part propagated exactly over each step with the inputs held (matrix exponential per
decoupled block of the 12-fold rotational symmetry); any positive communication step works.</li>
<li>Saturation at +-<code>u_sat</code> of each grid's heat-release input: the linear loop stays
inside the exact propagation and only the dead-zone excess u_us - sat(u_us) is fed back, held
over an internal step of 1/8192 s / <code>substeps</code>.</li>
<li>White noise of RMS <code>noise_rms</code> at each grid's downstream velocity, a new
independent sample per tube every 1/8192 s of absolute time, deterministic for a given
<code>noise_seed</code>.</li>
<li>Initial state along the unstable eigenvectors of cos 5, sin 5, cos 6, scaled to
<code>a0_*</code> Pa of modal pressure; sin 5 starts a quarter period behind cos 5 (a spinning
start). All zero: start from rest.</li>
<li>Calculated parameters <code>eig_count</code>, <code>eig_labels</code>, <code>eig_freq</code>,
<code>eig_growth_rate</code>, <code>eig_fraction_*</code>: the rig's eigenvalues near the unstable
modes (540-580 Hz, decaying slower than 20 1/s), labelled m5a, m5b, m6 or other, from the
decomposition of the plant, so a study of asymmetric rigs reads them instead of decomposing the rig
again. A Get of them or of an output in Initialization Mode builds the plant from the parameters
set so far (ExitInitializationMode then reuses it).</li>
<li>Outputs at a communication point depend on the state only (no direct feedthrough from
<code>v_act</code>).</li>
</ul>
<h2>Limits</h2>
<ul>
<li>Parameters are fixed (set before initialization); geometry requires xm &lt; xg &lt; Lt,
R_inner &lt; R_outer, xsp &lt;= La.</li>
<li>Per-tube parameters <code>tube_Lt</code>, <code>tube_xg</code>, <code>tube_xm</code>,
<code>tube_Rt</code>, <code>tube_T_us</code>, <code>tube_T_ds</code>, <code>tube_ct</code>,
<code>tube_heat_gain</code> (12 values each, defaults the nominal tube) make an asymmetric rig. Tube
k's value is the all-tube parameter times <code>tube_Q[k]</code> divided by its default: set either
alone to get its values, both to scale. Each tube must satisfy xm &lt; xg &lt; Lt and the all-tube
variable's range; a violation is refused at ExitInitializationMode, naming the tube and the
variables. The annulus stays at <code>T_ds</code>. An asymmetric rig couples the tube patterns:
it is still propagated exactly (one coupled unit), at a higher cost per step.</li>
<li>Without control the model has two stable limit cycles (cos m = 6 alone, or a spinning m = 5
pair); the paper's experiment shows both mixed, which this model has no coupling to produce.</li>
</ul>
<h2>Deviations from the paper</h2>
<ul>
<li>Geometry reconstructed (tube length 0.290 m and grid position 0.090 m calibrated): m = 0 and
m = 1 sit about 13 and 7 Hz above the paper's 162 and 234 Hz.</li>
<li>Speaker-to-microphone propagation delay 0.75 ms instead of 0.61 ms.</li>
<li>Radiation impedance realised as Z(s) = M s Rr/(M s + Rr) (same low-frequency expansion as
the paper's improper Z = He^2/4 + i 0.6133 He).</li>
<li>The noise level and the initial perturbation are not given by the paper.</li>
</ul>
"#;
