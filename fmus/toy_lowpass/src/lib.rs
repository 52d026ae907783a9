//! Toy FMU: first-order low-pass `y' = (u - y) / tau`, integrated exactly over each
//! communication step (`y <- u + (y - u) * exp(-h / tau)` with `u` held), plus a step counter.
//! It exists to test the rijke-fmi-export layer (both faces) end to end.

use rijke_fmi_export::{units, CoSimModel, Context, DefaultExperiment, ModelInfo, StepResult};

rijke_fmi_export::variables! {
    /// Variables of the low-pass FMU.
    pub struct LowPassVars {
        /// Time constant.
        tau: Real { causality: parameter, variability: tunable, unit: "s", start: 0.5, min: 1e-6, max: 1e6, description: "Time constant" },
        /// Input.
        u: Real { causality: input, unit: "V", start: 0.0, description: "Input signal" },
        /// Filtered output (a state: depends on no input at a communication point).
        y: Real { causality: output, unit: "V", depends_on: [], description: "Filtered output" },
        /// Initial output.
        y0: Real { causality: parameter, variability: fixed, unit: "V", start: 0.0, min: -1e3, max: 1e3, description: "Initial value of y" },
        /// Number of completed steps.
        steps: Integer { causality: output, variability: discrete, depends_on: [], description: "Number of completed steps" },
        /// Freeze the filter (y held) when false.
        enabled: Boolean { causality: parameter, variability: tunable, start: true, description: "Filter enabled" },
        /// Gain array (to exercise arrays): y_gain[i] = gain[i] * y.
        gain: [Real; 2] { causality: parameter, variability: fixed, start: [1.0, 2.0], min: -10.0, max: 10.0, description: "Output gains" },
        /// Gained outputs.
        y_gain: [Real; 2] { causality: output, unit: "V", depends_on: [], description: "Gained outputs" },
        /// A label (to exercise strings).
        label: String { causality: parameter, variability: fixed, start: "lowpass", description: "Free-text label" },
        /// Refuse steps longer than this (to exercise fmi2Discard); 0 = no limit.
        max_step: Real { causality: parameter, variability: fixed, unit: "s", start: 0.0, min: 0.0, description: "Steps longer than this are discarded (0: no limit)" },
    }
}

/// The toy model: its only internal state is the step counter (`y` lives in the variables).
pub struct LowPass {
    steps: i32,
}

impl LowPass {
    fn outputs(vars: &mut LowPassVars) {
        for i in 0..2 {
            vars.y_gain[i] = vars.gain[i] * vars.y;
        }
    }
}

impl CoSimModel for LowPass {
    type Vars = LowPassVars;
    const INFO: ModelInfo = ModelInfo {
        description: "First-order low-pass filter (toy FMU of rijke-fmi-export)",
        author: "rijke",
        version: "0.1.0",
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(2.0),
            tolerance: None,
            step_size: Some(0.01),
        }),
        log_categories: &[("logModel", "Messages of the low-pass model")],
        units: &[units::S, units::V],
        ..ModelInfo::new("toy_lowpass", "ToyLowPass")
    };

    fn instantiate(ctx: &Context) -> Result<Self, String> {
        ctx.log(
            "logModel",
            &format!("instantiated, resources: {:?}", ctx.resource_dir()),
        );
        Ok(LowPass { steps: 0 })
    }

    fn validate(vars: &LowPassVars) -> Result<(), String> {
        if vars.enabled && vars.tau > 1e5 {
            return Err(format!(
                "variable 'tau' = {} must be <= 1e5 while 'enabled' is true (valid range [1e-6, 1e5])",
                vars.tau
            ));
        }
        Ok(())
    }

    fn initialize(
        &mut self,
        vars: &mut LowPassVars,
        start_time: f64,
        ctx: &Context,
    ) -> Result<(), String> {
        vars.y = vars.y0;
        self.steps = 0;
        vars.steps = 0;
        Self::outputs(vars);
        ctx.log(
            "logModel",
            &format!("initialized at t = {start_time}, y = {}", vars.y),
        );
        Ok(())
    }

    fn do_step(
        &mut self,
        vars: &mut LowPassVars,
        _t: f64,
        h: f64,
        _ctx: &Context,
    ) -> Result<StepResult, String> {
        if vars.u.abs() > 1e12 {
            return Err(format!(
                "input 'u' = {} is outside the physical range [-1e12, 1e12]",
                vars.u
            ));
        }
        if vars.max_step > 0.0 && h > vars.max_step {
            return Ok(StepResult::Discard(format!(
                "step size {h} exceeds max_step = {} (valid range (0, {}])",
                vars.max_step, vars.max_step
            )));
        }
        if vars.enabled {
            let a = (-h / vars.tau).exp();
            vars.y = vars.u + (vars.y - vars.u) * a;
        }
        self.steps += 1;
        vars.steps = self.steps;
        Self::outputs(vars);
        Ok(StepResult::Ok)
    }

    fn tunable_changed(&mut self, vars: &LowPassVars, ctx: &Context) -> Result<(), String> {
        ctx.log(
            "logModel",
            &format!("tau = {}, enabled = {}", vars.tau, vars.enabled),
        );
        Ok(())
    }

    fn save_state(&self) -> Vec<u8> {
        self.steps.to_le_bytes().to_vec()
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let b: [u8; 4] = bytes
            .try_into()
            .map_err(|_| format!("expected 4 bytes of model state, got {}", bytes.len()))?;
        self.steps = i32::from_le_bytes(b);
        Ok(())
    }
}

rijke_fmi_export::export_fmi2!(LowPass);
rijke_fmi_export::export_fmi3!(LowPass);
