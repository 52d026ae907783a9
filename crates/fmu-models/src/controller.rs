//! The controller FMU model `ModalLQG`: the sampled modal LQG controllers of
//! `rijke_model::control` behind the FMI variables.
//!
//! **Sampling semantics.** The controllers run on their own clock, `t_k = t_start + k Ts`,
//! `Ts` the design's sample period (1/8192 s for the paper's design). A `doStep` from `t` to `t + h` processes every sample instant in
//! `[t, t + h)`: each reads the microphone inputs as set for this step (held), computes the
//! command and advances the estimators. The outputs `v_act` at the end of the step are the
//! command of the last processed sample, held until the next one (zero-order hold). With
//! `h = Ts` the command computed from the pressures at `t_k` is presented at `t_k + Ts`:
//! one sample of computation delay, as in a real-time controller, and no direct
//! feedthrough from `p_mic` to `v_act` at a communication point, so any master (including a
//! plain Jacobi one) can couple it. Steps shorter than `Ts` are fine (no sample may fall in
//! them); longer steps see the input held over several samples.

use rijke_fmi_export::{units, CoSimModel, Context, DefaultExperiment, ModelInfo, StepResult};
use rijke_model::control::design::{Design, MIN_SAMPLE_RATE_HZ};
use rijke_model::control::runtime::ModalController;

/// The design file inside the FMU's `resources/`.
pub const DESIGN_FILE: &str = "design.json";
/// Sample period of the paper's design (s): the default experiment's step.
pub const SAMPLE_PERIOD: f64 = 1.0 / 8192.0;
/// A sample instant this close (relative to `Ts`) to the end of a step belongs to the next.
const SAMPLE_TOL: f64 = 1e-6;
/// Most samples one `doStep` may process (2048 s at 8192 Hz); a longer step is discarded
/// instead of running for hours (or, for h near f64::MAX, forever).
pub const MAX_SAMPLES_PER_STEP: f64 = (1u64 << 24) as f64;

rijke_fmi_export::variables! {
    /// Variables of the ModalLQG FMU.
    pub struct ControllerVars {
        p_mic: [Real; 12] { causality: input, unit: "Pa", start: 0.0, min: -1e7, max: 1e7,
            description: "Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" },
        v_act: [Real; 6] { causality: output, unit: "V", depends_on: [],
            description: "Speaker voltage j (speaker at 30 + (j-1) 60 deg), held between samples" },
        y_m5c: Real { causality: output, unit: "Pa", depends_on: [],
            description: "Measured modal pressure cos m=5 at the last sample" },
        y_m5s: Real { causality: output, unit: "Pa", depends_on: [],
            description: "Measured modal pressure sin m=5 at the last sample" },
        y_m6c: Real { causality: output, unit: "Pa", depends_on: [],
            description: "Measured modal pressure cos m=6 at the last sample" },
        u_m5c: Real { causality: output, unit: "V", depends_on: [],
            description: "Applied modal voltage of the cos m=5 controller (0 while inactive)" },
        u_m5s: Real { causality: output, unit: "V", depends_on: [],
            description: "Applied modal voltage of the sin m=5 controller (0 while inactive)" },
        u_m6c: Real { causality: output, unit: "V", depends_on: [],
            description: "Applied modal voltage of the cos m=6 controller (0 while inactive)" },
        enable_m5c: Boolean { causality: parameter, variability: tunable, start: true,
            description: "cos m=5 controller enabled (active from t_on_m5c)" },
        enable_m5s: Boolean { causality: parameter, variability: tunable, start: true,
            description: "sin m=5 controller enabled (active from t_on_m5s)" },
        enable_m6c: Boolean { causality: parameter, variability: tunable, start: true,
            description: "cos m=6 controller enabled (active from t_on_m6c)" },
        t_on_m5c: Real { causality: parameter, variability: tunable, unit: "s", start: 0.0, min: -1e9, max: 1e9,
            description: "Switch-on time of the cos m=5 controller; before it the estimator runs, the output is zero" },
        t_on_m5s: Real { causality: parameter, variability: tunable, unit: "s", start: 0.0, min: -1e9, max: 1e9,
            description: "Switch-on time of the sin m=5 controller" },
        t_on_m6c: Real { causality: parameter, variability: tunable, unit: "s", start: 0.0, min: -1e9, max: 1e9,
            description: "Switch-on time of the cos m=6 controller" },
        sample_period: Real { causality: calculated_parameter, unit: "s",
            description: "Controller sample period: 1/sample_rate_hz of resources/design.json (1/8192 s for the paper's design)" },
    }
}

/// The ModalLQG model.
pub struct ModalLqg {
    /// Sample period of the loaded design (s).
    ts: f64,
    template: ModalController,
    ctl: ModalController,
    start: f64,
    next_sample: u64,
}

impl ModalLqg {
    fn apply_parameters(&mut self, v: &ControllerVars) {
        let p = [
            (v.enable_m5c, v.t_on_m5c),
            (v.enable_m5s, v.t_on_m5s),
            (v.enable_m6c, v.t_on_m6c),
        ];
        for (i, (e, t)) in p.into_iter().enumerate() {
            self.ctl.set(i, e, t);
        }
    }

    fn write_outputs(&self, v: &mut ControllerVars, v_act: Option<[f64; 6]>) {
        if let Some(va) = v_act {
            v.v_act = va;
        }
        let g = |x: &Vec<f64>, i: usize| x.get(i).copied().unwrap_or(0.0);
        v.y_m5c = g(&self.ctl.last_p, 0);
        v.y_m5s = g(&self.ctl.last_p, 1);
        v.y_m6c = g(&self.ctl.last_p, 2);
        let s = self.ctl.scale;
        v.u_m5c = g(&self.ctl.last_v, 0) / s;
        v.u_m5s = g(&self.ctl.last_v, 1) / s;
        v.u_m6c = g(&self.ctl.last_v, 2) / s;
    }
}

/// Reads and checks the design file; the message names the file and the problem.
pub fn load_design(path: &std::path::Path) -> Result<(ModalController, f64), String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read design file {}: {e}", path.display()))?;
    let design: Design = serde_json::from_str(&text)
        .map_err(|e| format!("design file {} is malformed: {e}", path.display()))?;
    if design.modes.len() != 3 {
        return Err(format!(
            "design file {}: expected 3 controlled modes (5c, 5s, 6c), found {}",
            path.display(),
            design.modes.len()
        ));
    }
    let rate = design.sample_rate_hz;
    if !(rate.is_finite() && (MIN_SAMPLE_RATE_HZ..=1e6).contains(&rate)) {
        return Err(format!(
            "design file {}: sample rate {rate} Hz outside [{MIN_SAMPLE_RATE_HZ}, 1e6] Hz",
            path.display()
        ));
    }
    // The controllers were sampled for one period: the FMU's clock must be that one.
    if let Some(m) = design
        .modes
        .iter()
        .find(|m| (m.controller.h * rate - 1.0).abs() > 1e-9)
    {
        return Err(format!(
            "design file {}: sample rate {rate} Hz, but controller {} was sampled at {} Hz",
            path.display(),
            m.label,
            1.0 / m.controller.h
        ));
    }
    ModalController::new(&design)
        .map(|c| (c, 1.0 / rate))
        .map_err(|e| format!("design file {}: {e}", path.display()))
}

impl CoSimModel for ModalLqg {
    type Vars = ControllerVars;
    const INFO: ModelInfo = ModelInfo {
        description:
            "Modal LQG controllers of the annular Rijke tube (Gelbert et al. 2012): cos/sin m=5 \
                      and cos m=6, sampled at the design's rate (8192 Hz)",
        author: "rijke project",
        version: env!("CARGO_PKG_VERSION"),
        license: "MIT",
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(15.0),
            tolerance: None,
            step_size: Some(SAMPLE_PERIOD),
        }),
        log_categories: &[("logModel", "Controller loading and switching messages")],
        units: &[units::PA, units::V, units::S],
        ..ModelInfo::new("ModalLQG", "ModalLQG")
    };

    fn instantiate(ctx: &Context) -> Result<Self, String> {
        let dir = ctx.resource_dir().ok_or(
            "no fmuResourceLocation given: the design file resources/design.json is needed",
        )?;
        let path = dir.join(DESIGN_FILE);
        let (template, ts) = load_design(&path)?;
        ctx.log(
            "logModel",
            &format!("loaded {} ({} Hz)", path.display(), 1.0 / ts),
        );
        Ok(ModalLqg {
            ts,
            ctl: template.clone(),
            template,
            start: 0.0,
            next_sample: 0,
        })
    }

    fn calculated(&self, v: &mut ControllerVars) {
        v.sample_period = self.ts;
    }

    fn initialize(
        &mut self,
        v: &mut ControllerVars,
        start_time: f64,
        _ctx: &Context,
    ) -> Result<(), String> {
        self.ctl = self.template.clone();
        self.apply_parameters(v);
        self.start = start_time;
        self.next_sample = 0;
        self.write_outputs(v, Some([0.0; 6]));
        Ok(())
    }

    fn do_step(
        &mut self,
        v: &mut ControllerVars,
        t: f64,
        h: f64,
        _ctx: &Context,
    ) -> Result<StepResult, String> {
        let end = t + h;
        // The sample clock must sit at (or just before) the step start; a restored state with
        // a non-finite or far-behind clock would make the loop below run (nearly) forever.
        let tk0 = self.start + self.next_sample as f64 * self.ts;
        if !tk0.is_finite() || tk0 < t - (1.0 + SAMPLE_TOL) * self.ts {
            return Err(format!(
                "controller sample clock t_k = {tk0:e} s is inconsistent with the step start {t} s"
            ));
        }
        if h / self.ts > MAX_SAMPLES_PER_STEP {
            return Ok(StepResult::Discard(format!(
                "communication step {h:e} s spans more than {MAX_SAMPLES_PER_STEP} controller \
                 samples; use shorter steps"
            )));
        }
        let mut last = None;
        loop {
            let tk = self.start + self.next_sample as f64 * self.ts;
            if tk >= end - SAMPLE_TOL * self.ts {
                break;
            }
            last = Some(self.ctl.step(tk, &v.p_mic));
            self.next_sample += 1;
        }
        self.write_outputs(v, last);
        Ok(StepResult::Ok)
    }

    fn tunable_changed(&mut self, v: &ControllerVars, ctx: &Context) -> Result<(), String> {
        self.apply_parameters(v);
        ctx.log(
            "logModel",
            &format!(
                "controllers: 5c {} from {} s, 5s {} from {} s, 6c {} from {} s",
                v.enable_m5c, v.t_on_m5c, v.enable_m5s, v.t_on_m5s, v.enable_m6c, v.t_on_m6c
            ),
        );
        Ok(())
    }

    fn save_state(&self) -> Vec<u8> {
        let mut out = Vec::new();
        out.extend_from_slice(&self.start.to_le_bytes());
        out.extend_from_slice(&self.next_sample.to_le_bytes());
        for x in self.ctl.last_p.iter().chain(&self.ctl.last_v) {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out.extend_from_slice(&self.ctl.to_bytes());
        out
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let (start, next_sample, ctl) = self.parse_state(bytes)?;
        self.start = start;
        self.next_sample = next_sample;
        self.ctl = ctl;
        Ok(())
    }

    /// Every controller internal (estimator states, switch-on times, held values, start
    /// time) of well-formed model bytes must be finite: a NaN/Inf would otherwise be reset
    /// to zero silently on the next step. Bytes of another length are left to
    /// `restore_state`, which rejects them at SetFMUstate as before.
    fn validate_state(&self, bytes: &[u8]) -> Result<(), String> {
        let len = 16 + 8 * (self.ctl.last_p.len() + self.ctl.last_v.len()) + self.ctl.bytes_len();
        if bytes.len() != len {
            return Ok(());
        }
        self.parse_state(bytes).map(|_| ())
    }
}

impl ModalLqg {
    /// The model bytes of an FMU state as (start time, next sample, controller), checked.
    fn parse_state(&self, bytes: &[u8]) -> Result<(f64, u64, ModalController), String> {
        let k = self.ctl.last_p.len() + self.ctl.last_v.len();
        let head = 16 + 8 * k;
        if bytes.len() < head {
            return Err(format!(
                "controller state: {} bytes, at least {head} expected",
                bytes.len()
            ));
        }
        let f = |o: usize| f64::from_le_bytes(bytes[o..o + 8].try_into().unwrap());
        let mut ctl = self.ctl.clone();
        ctl.from_bytes(&bytes[head..])?;
        let np = ctl.last_p.len();
        for i in 0..k {
            let x = f(16 + 8 * i);
            if i < np {
                ctl.last_p[i] = x;
            } else {
                ctl.last_v[i - np] = x;
            }
        }
        let start = f(0);
        if !start.is_finite() {
            return Err(format!(
                "controller state: start time {start} is not finite"
            ));
        }
        if let Some(x) = ctl
            .last_p
            .iter()
            .chain(&ctl.last_v)
            .find(|x| !x.is_finite())
        {
            return Err(format!("controller state: held value {x} is not finite"));
        }
        let next_sample = u64::from_le_bytes(bytes[8..16].try_into().unwrap());
        Ok((start, next_sample, ctl))
    }
}

/// Introduction of the controller's `documentation/index.html`.
pub const DOCUMENTATION: &str = r#"
<p>The modal LQG controllers of Gelbert, Moeck, Paschereit and King (2012) for the annular Rijke
tube: one controller per unstable azimuthal mode (cos m = 5, sin m = 5, cos m = 6).</p>
<h2>What it does</h2>
<ul>
<li>Per sample (8192 Hz): modal decomposition of the 12 microphone pressures,
p_m = e_mic_m<sup>T</sup> p_mic (Eq. 15), divided by (rho c)_us (the controllers were designed
for the scaled pressure p/(rho c) of the paper's model); each controller: an estimator of a
12-state balanced truncation of the modal model (LQR with output weighting Q = R = 1, Kalman
Qn = 10000, Rn = 1) discretised by Tustin; modal recombination v_act = sum e_act_m u_m / 400
(Eq. 16, speaker gain 400 m/(s V) at run time, 1 in the design).</li>
<li>A controller is active when enabled and t &gt;= t_on. While inactive its estimator keeps
running with the input really applied (zero), so switching on is bumpless.</li>
<li>Sampling: the inputs are read at the controller's own instants t_k = t_start + k/8192 s
within each step; the command computed at t_k is output from t_k + 1/8192 s (one sample of
computation delay, no direct feedthrough), held until the next sample. Any communication step
works; 1/8192 s is the natural one.</li>
<li>The design is read from <code>resources/design.json</code> at instantiation (written by
<code>rijke design</code>); a missing or malformed file makes fmi2Instantiate fail with a
message naming the file.</li>
</ul>
<h2>Deviations from the paper</h2>
<ul>
<li>Minimal modal models have 82 (m = 5) and 60 (m = 6) states, the paper 81 and 59: the
symmetry-block realisation is exactly minimal; the paper's tolerance-based minreal on the
976-state projection likely dropped one weakly controllable/observable mode.</li>
<li>The paper gives no discretisation method; Tustin is used (ZOH of the controller is also
stable, with slightly less damping).</li>
</ul>
"#;
