//! The model-facing API: [`CoSimModel`], [`ModelInfo`], [`Context`] (logging, resources).
//! Nothing here depends on an FMI version: a face supplies the [`LogSink`] that reaches its
//! master's callback.

use super::vars::Variables;
use std::path::PathBuf;

/// Status of a call, common to FMI 2.0 and 3.0 (same codes 0..4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// Result of a successful [`CoSimModel::do_step`].
#[derive(Debug, Clone, PartialEq)]
pub enum StepResult {
    /// The step was completed.
    Ok,
    /// The step could not be completed (Discard; FMI 2.0: state StepFailed; FMI 3.0: the
    /// instance stays as before the call); the message is logged. The master may read
    /// outputs, restore a saved state, or terminate.
    Discard(String),
    /// Like `Discard`, and the model asks the master to end the simulation
    /// (FMI 2.0: `fmi2GetBooleanStatus(fmi2Terminated)` returns true; FMI 3.0:
    /// `terminateSimulation`).
    Terminate(String),
}

/// SI base-unit exponents (and factor/offset) of a unit definition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
    pub factor: f64,
    pub offset: f64,
}

/// A `<Unit>` of the model description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    pub base: BaseUnit,
}

impl UnitDef {
    /// A unit with all exponents 0 (dimensionless), factor 1, offset 0.
    pub const fn new(name: &'static str) -> Self {
        UnitDef {
            name,
            base: BaseUnit {
                kg: 0,
                m: 0,
                s: 0,
                a: 0,
                k: 0,
                mol: 0,
                cd: 0,
                rad: 0,
                factor: 1.0,
                offset: 0.0,
            },
        }
    }
    pub const fn kg(mut self, e: i32) -> Self {
        self.base.kg = e;
        self
    }
    pub const fn m(mut self, e: i32) -> Self {
        self.base.m = e;
        self
    }
    pub const fn s(mut self, e: i32) -> Self {
        self.base.s = e;
        self
    }
    pub const fn a(mut self, e: i32) -> Self {
        self.base.a = e;
        self
    }
    pub const fn k(mut self, e: i32) -> Self {
        self.base.k = e;
        self
    }
    pub const fn mol(mut self, e: i32) -> Self {
        self.base.mol = e;
        self
    }
    pub const fn cd(mut self, e: i32) -> Self {
        self.base.cd = e;
        self
    }
    pub const fn rad(mut self, e: i32) -> Self {
        self.base.rad = e;
        self
    }
    pub const fn factor(mut self, f: f64) -> Self {
        self.base.factor = f;
        self
    }
    pub const fn offset(mut self, o: f64) -> Self {
        self.base.offset = o;
        self
    }
}

/// Frequently used unit definitions.
pub mod units {
    use super::UnitDef;
    pub const ONE: UnitDef = UnitDef::new("1");
    pub const S: UnitDef = UnitDef::new("s").s(1);
    pub const M: UnitDef = UnitDef::new("m").m(1);
    pub const M2: UnitDef = UnitDef::new("m2").m(2);
    pub const K: UnitDef = UnitDef::new("K").k(1);
    pub const M_PER_S: UnitDef = UnitDef::new("m/s").m(1).s(-1);
    pub const PER_S: UnitDef = UnitDef::new("1/s").s(-1);
    pub const HZ: UnitDef = UnitDef::new("Hz").s(-1);
    pub const PA: UnitDef = UnitDef::new("Pa").kg(1).m(-1).s(-2);
    pub const V: UnitDef = UnitDef::new("V").kg(1).m(2).s(-3).a(-1);
    pub const KG_PER_M3: UnitDef = UnitDef::new("kg/m3").kg(1).m(-3);
    pub const W: UnitDef = UnitDef::new("W").kg(1).m(2).s(-3);
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

/// Static description of a model (everything in the model description that is not a
/// variable). The GUID is not given: it is derived from the generated description.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    /// Name of the shared library (`binaries/<platform>/<id>.so`) and of the FMU.
    pub model_identifier: &'static str,
    pub model_name: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub copyright: &'static str,
    pub license: &'static str,
    pub default_experiment: Option<DefaultExperiment>,
    /// Model-specific log categories `(name, description)`, in addition to the layer's
    /// [`LAYER_LOG_CATEGORIES`].
    pub log_categories: &'static [(&'static str, &'static str)],
    /// Every unit used by a Real variable must be listed.
    pub units: &'static [UnitDef],
    pub needs_execution_tool: bool,
    pub can_be_instantiated_only_once_per_process: bool,
}

impl ModelInfo {
    /// Defaults for everything but the identifier, so a model can write
    /// `ModelInfo { units: &[...], ..ModelInfo::new("id", "name") }`.
    pub const fn new(model_identifier: &'static str, model_name: &'static str) -> Self {
        ModelInfo {
            model_identifier,
            model_name,
            description: "",
            author: "",
            version: "",
            copyright: "",
            license: "",
            default_experiment: None,
            log_categories: &[],
            units: &[],
            needs_execution_tool: false,
            can_be_instantiated_only_once_per_process: false,
        }
    }
}

/// Log categories the layer always declares (each face describes them in its description).
pub const LAYER_LOG_CATEGORIES: [&str; 6] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];

/// A co-simulation model. The model code sees only its own struct and the typed variables;
/// FMI calling sequence, checks, logging plumbing and state handling live in the layer.
pub trait CoSimModel: Sized + Send + 'static {
    /// The struct generated by [`variables!`](crate::variables).
    type Vars: Variables;
    /// Identifier, name, units, log categories, default experiment...
    const INFO: ModelInfo;

    /// Create the model (Instantiate and Reset). Start values are already in the
    /// variables; resources are under `ctx.resource_dir()`.
    fn instantiate(ctx: &Context) -> Result<Self, String>;

    /// Sets the calculated parameters the model knows from instantiation (from its
    /// resources, say); called after Instantiate and Reset, start values in place.
    fn calculated(&self, _vars: &mut Self::Vars) {}

    /// Model-level parameter checks, run at ExitInitializationMode and after a tunable
    /// parameter was set while stepping. A message must name the variable and its valid range.
    /// (Per-variable `min`/`max` are checked by the layer on every set.)
    fn validate(_vars: &Self::Vars) -> Result<(), String> {
        Ok(())
    }

    /// In Initialization Mode, before a Get of an output or a calculated parameter: compute
    /// them from the variables as they are (valid: [`validate`](Self::validate) passed).
    /// Called again only after a variable changed. Default: nothing (their values are known
    /// from instantiation, or are start values until ExitInitializationMode).
    fn initialization_values(
        &mut self,
        _vars: &mut Self::Vars,
        _ctx: &Context,
    ) -> Result<(), String> {
        Ok(())
    }

    /// ExitInitializationMode: all parameters and inputs are known; must compute the
    /// outputs. An `Err` is a model failure (FMI 2.0: state Error; FMI 3.0: Terminated).
    fn initialize(
        &mut self,
        vars: &mut Self::Vars,
        start_time: f64,
        ctx: &Context,
    ) -> Result<(), String>;

    /// Advance from `t` to `t + h`: read inputs from `vars`, write outputs. An `Err` is a
    /// model failure.
    fn do_step(
        &mut self,
        vars: &mut Self::Vars,
        t: f64,
        h: f64,
        ctx: &Context,
    ) -> Result<StepResult, String>;

    /// Called after tunable parameters were set while stepping (and validated).
    fn tunable_changed(&mut self, _vars: &Self::Vars, _ctx: &Context) -> Result<(), String> {
        Ok(())
    }

    /// Terminate.
    fn terminate(&mut self, _vars: &mut Self::Vars, _ctx: &Context) -> Result<(), String> {
        Ok(())
    }

    /// Everything the model carries besides `vars` (states, noise generator, held inputs,
    /// counters...). The layer adds the variables and its own state.
    fn save_state(&self) -> Vec<u8>;

    /// Inverse of [`save_state`](Self::save_state); must reject malformed bytes with `Err`.
    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String>;

    /// Checks model bytes of a deserialized FMU state without restoring them, so that
    /// DeSerializeFMUstate already rejects a state that [`restore_state`](Self::restore_state)
    /// would refuse (the message names what is wrong). Default: accept (the model decides
    /// at SetFMUstate).
    fn validate_state(&self, _bytes: &[u8]) -> Result<(), String> {
        Ok(())
    }
}

/// Experiment settings (FMI 2.0 SetupExperiment, FMI 3.0 EnterInitializationMode).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Experiment {
    pub tolerance: Option<f64>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

/// Where log messages go: implemented by each face for its master's callback.
pub trait LogSink {
    fn emit(&self, instance: &str, status: Status, category: &str, msg: &str);
}

/// What a model may know about its instance: name, resources, experiment, logger.
pub struct Context {
    pub(crate) instance_name: String,
    pub(crate) resource_dir: Option<PathBuf>,
    pub(crate) experiment: Experiment,
    pub(crate) logger: Logger,
}

impl Context {
    pub fn instance_name(&self) -> &str {
        &self.instance_name
    }
    /// The `resources/` directory of the unpacked FMU, if the master gave one.
    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.resource_dir.as_deref()
    }
    pub fn experiment(&self) -> &Experiment {
        &self.experiment
    }
    /// Log `msg` in `category` (one of the declared categories) with status OK.
    pub fn log(&self, category: &str, msg: &str) {
        self.logger
            .log(&self.instance_name, Status::Ok, category, msg);
    }
    /// Log a warning (category `logStatusWarning`).
    pub fn warn(&self, msg: &str) {
        self.logger.log(
            &self.instance_name,
            Status::Warning,
            "logStatusWarning",
            msg,
        );
    }
    pub(crate) fn log_status(&self, status: Status, msg: &str) {
        let cat = match status {
            Status::Ok => "logEvents",
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Error => "logStatusError",
            Status::Fatal => "logStatusFatal",
        };
        self.logger.log(&self.instance_name, status, cat, msg);
    }
}

/// The face's sink plus the per-category switches.
pub(crate) struct Logger {
    pub(crate) sink: Box<dyn LogSink>,
    /// All categories (layer + model), in model-description order.
    pub(crate) categories: Vec<&'static str>,
    pub(crate) enabled: Vec<bool>,
}

impl Logger {
    /// The layer's and the model's categories, all on or off by `logging_on`.
    pub(crate) fn new<M: CoSimModel>(sink: Box<dyn LogSink>, logging_on: bool) -> Self {
        let mut categories: Vec<&'static str> = LAYER_LOG_CATEGORIES.to_vec();
        categories.extend(M::INFO.log_categories.iter().map(|c| c.0));
        let mut l = Logger {
            sink,
            enabled: vec![false; categories.len()],
            categories,
        };
        l.set_all(logging_on);
        l
    }

    /// `loggingOn` for all categories. Errors and fatal errors stay enabled when logging
    /// is switched off globally (they can be disabled by naming them explicitly).
    pub(crate) fn set_all(&mut self, on: bool) {
        for (c, e) in self.categories.iter().zip(self.enabled.iter_mut()) {
            *e = on || matches!(*c, "logStatusError" | "logStatusFatal");
        }
    }

    /// Enable/disable one category by name; `logAll` switches all of them.
    pub(crate) fn set(&mut self, name: &str, on: bool) -> bool {
        if name == "logAll" {
            self.enabled.iter_mut().for_each(|e| *e = on);
            return true;
        }
        match self.categories.iter().position(|c| *c == name) {
            Some(i) => {
                self.enabled[i] = on;
                true
            }
            None => false,
        }
    }

    fn is_enabled(&self, name: &str) -> Option<bool> {
        self.categories
            .iter()
            .position(|c| *c == name)
            .map(|i| self.enabled[i])
    }

    pub(crate) fn log(&self, instance: &str, status: Status, category: &str, msg: &str) {
        // An undeclared category is reported under logEvents, with its name in the text.
        match self.is_enabled(category) {
            Some(true) => self.sink.emit(instance, status, category, msg),
            Some(false) => {}
            None => {
                if self.is_enabled("logEvents") == Some(true) {
                    let text = format!("[{category}] {msg}");
                    self.sink.emit(instance, status, "logEvents", &text);
                }
            }
        }
    }
}
