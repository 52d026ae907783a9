//! The FMU instance: calling-sequence state machine and all FMI logic, in safe Rust.
//! The C ABI wrappers in [`crate::ffi`] only convert pointers and call into this.
//!
//! # Policies
//!
//! * An illegal call (wrong state) returns `fmi2Error`, logs `"<function>: illegal call in
//!   state <state> ..."` and leaves the state unchanged (the call has no effect).
//! * A rejected set (unknown value reference, wrong type, NaN/Inf, outside `min`/`max`, not
//!   settable in this state, rejected by [`CoSimModel::validate`] for tunables) returns
//!   `fmi2Error`, logs which variable and range, stores **none** of the values of that call
//!   (a call is atomic) and does **not** move to the Error state: the instance stays usable.
//! * A failure of the model itself (`Err` from `initialize`, `do_step`, `tunable_changed`,
//!   `terminate`, `restore_state`, `instantiate` at Reset) returns `fmi2Error` and moves to
//!   the Error state, after which only FreeInstance, Reset and SetFMUstate are accepted
//!   (plus GetTypesPlatform, GetVersion, SetDebugLogging, FreeFMUstate).
//! * A failed [`CoSimModel::validate`] at ExitInitializationMode returns `fmi2Error` and
//!   stays in InitializationMode, so that the master can correct the parameters.
//! * A panic inside the layer or the model is caught at the C boundary: `fmi2Fatal` (or
//!   NULL from Instantiate), state Fatal, after which only FreeInstance is accepted.

use crate::model::{CoSimModel, Context, Experiment, Logger, StepResult};
use crate::state::{self, LayerState, Snapshot};
use crate::types::fmi2Status::{self, *};
use crate::vars::{Causality, Layout, Value, VarKind, Variability, Variables};
use std::ffi::CString;

/// Calling-sequence states of an FMI 2.0 Co-Simulation slave.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    Instantiated = 0,
    InitializationMode = 1,
    StepComplete = 2,
    StepInProgress = 3,
    StepFailed = 4,
    StepCanceled = 5,
    Terminated = 6,
    Error = 7,
    Fatal = 8,
}

impl State {
    pub(crate) const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];
    fn bit(self) -> u16 {
        1 << (self as u8)
    }
    pub(crate) fn from_u8(v: u8) -> Option<State> {
        State::ALL.get(v as usize).copied()
    }
}

/// Sets of states in which a function may be called (bit masks).
pub(crate) mod allowed {
    use super::State::*;
    const fn m(states: &[super::State]) -> u16 {
        let mut r = 0;
        let mut i = 0;
        while i < states.len() {
            r |= 1 << (states[i] as u8);
            i += 1;
        }
        r
    }
    pub const SETUP_EXPERIMENT: u16 = m(&[Instantiated]);
    pub const ENTER_INIT: u16 = m(&[Instantiated]);
    pub const EXIT_INIT: u16 = m(&[InitializationMode]);
    pub const SET: u16 = m(&[Instantiated, InitializationMode, StepComplete]);
    pub const GET: u16 = m(&[
        InitializationMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
    ]);
    pub const GET_OUTPUT_DERIVATIVES: u16 =
        m(&[StepComplete, StepFailed, StepCanceled, Terminated]);
    pub const DO_STEP: u16 = m(&[StepComplete]);
    pub const CANCEL_STEP: u16 = m(&[StepInProgress]);
    pub const GET_STATUS: u16 = m(&[StepComplete, StepInProgress, StepFailed, Terminated]);
    pub const TERMINATE: u16 = m(&[StepComplete, StepFailed]);
    /// Reset: every state but StepInProgress and Fatal.
    pub const RESET: u16 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
    ]);
    pub const SET_DEBUG_LOGGING: u16 = RESET;
    /// GetFMUstate, SerializedFMUstateSize, SerializeFMUstate, DeSerializeFMUstate.
    pub const FMU_STATE: u16 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
    ]);
    /// SetFMUstate, FreeFMUstate: also after an error.
    pub const SET_FMU_STATE: u16 = RESET;
}

/// Relative/absolute tolerance for comparing a communication point with the FMU's time:
/// `|t_master - t_fmu| <= TIME_TOL * max(1, |t_fmu|)`. Masters accumulate `t += h` and jitter
/// by a few ulps (fmpy: 0.009999999999999998 for 0.01); 1e-9 accepts any such rounding while
/// still catching a skipped or repeated step. The same tolerance applies to the stop time.
pub const TIME_TOL: f64 = 1e-9;

pub struct Instance<M: CoSimModel> {
    pub(crate) model: M,
    pub(crate) vars: M::Vars,
    pub(crate) ctx: Context,
    pub(crate) layout: Layout,
    pub(crate) guid: String,
    pub(crate) state: State,
    pub(crate) time: f64,
    pub(crate) last_successful_time: f64,
    pub(crate) terminate_requested: bool,
    /// Strings returned by the last fmi2GetString (valid until the next call).
    pub(crate) strings: Vec<CString>,
    /// FMU states handed out by this instance and not yet freed (addresses).
    pub(crate) snapshots: Vec<*mut Snapshot>,
}

impl<M: CoSimModel> Instance<M> {
    /// Build an instance (fmi2Instantiate after the C arguments were checked).
    pub(crate) fn new(
        instance_name: String,
        resource_dir: Option<std::path::PathBuf>,
        logger: Logger,
        guid: String,
    ) -> Result<Self, Box<(Context, String)>> {
        let ctx = Context {
            instance_name,
            resource_dir,
            experiment: Experiment::default(),
            logger,
        };
        let layout = Layout::new(M::Vars::declarations());
        if let Err(errs) = layout.check() {
            let msg = format!("invalid variable declarations: {}", errs.join("; "));
            return Err(Box::new((ctx, msg)));
        }
        let vars = M::Vars::with_start_values();
        let model = match M::instantiate(&ctx) {
            Ok(m) => m,
            Err(e) => return Err(Box::new((ctx, format!("model instantiation failed: {e}")))),
        };
        Ok(Instance {
            model,
            vars,
            ctx,
            layout,
            guid,
            state: State::Instantiated,
            time: 0.0,
            last_successful_time: 0.0,
            terminate_requested: false,
            strings: Vec::new(),
            snapshots: Vec::new(),
        })
    }

    pub(crate) fn log_error(&self, msg: &str) {
        self.ctx.log_status(fmi2Error, msg);
    }

    pub(crate) fn log_event(&self, msg: &str) {
        self.ctx.log_status(fmi2OK, msg);
    }

    /// Check the calling sequence; on an illegal call log and return `Err(fmi2Error)`.
    pub(crate) fn check_state(&self, func: &str, mask: u16) -> Result<(), fmi2Status> {
        if self.state.bit() & mask != 0 {
            return Ok(());
        }
        let allowed: Vec<String> = State::ALL
            .iter()
            .filter(|s| s.bit() & mask != 0)
            .map(|s| format!("{s:?}"))
            .collect();
        self.log_error(&format!(
            "{func}: illegal call in state {:?} (allowed in: {})",
            self.state,
            allowed.join(", ")
        ));
        Err(fmi2Error)
    }

    fn fail(&mut self, msg: &str) -> fmi2Status {
        self.log_error(msg);
        self.state = State::Error;
        fmi2Error
    }

    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> fmi2Status {
        if let Err(s) = self.check_state("fmi2SetDebugLogging", allowed::SET_DEBUG_LOGGING) {
            return s;
        }
        if categories.is_empty() {
            self.ctx.logger.set_all(on);
            return fmi2OK;
        }
        if let Some(bad) = categories
            .iter()
            .find(|c| *c != "logAll" && !self.ctx.logger.categories.contains(&c.as_str()))
        {
            self.log_error(&format!(
                "fmi2SetDebugLogging: unknown log category '{bad}' (declared: {})",
                self.ctx.logger.categories.join(", ")
            ));
            return fmi2Error;
        }
        for c in categories {
            self.ctx.logger.set(c, on);
        }
        fmi2OK
    }

    pub(crate) fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> fmi2Status {
        if let Err(s) = self.check_state("fmi2SetupExperiment", allowed::SETUP_EXPERIMENT) {
            return s;
        }
        if !start.is_finite() {
            self.log_error(&format!(
                "fmi2SetupExperiment: startTime must be finite (got {start})"
            ));
            return fmi2Error;
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                self.log_error(&format!(
                    "fmi2SetupExperiment: stopTime {stop} must be finite and >= startTime {start}"
                ));
                return fmi2Error;
            }
        }
        self.ctx.experiment = Experiment {
            tolerance,
            start_time: start,
            stop_time: stop,
        };
        self.time = start;
        self.last_successful_time = start;
        self.log_event(&format!(
            "fmi2SetupExperiment: start {start}, stop {stop:?}, tolerance {tolerance:?}"
        ));
        fmi2OK
    }

    pub(crate) fn enter_initialization_mode(&mut self) -> fmi2Status {
        if let Err(s) = self.check_state("fmi2EnterInitializationMode", allowed::ENTER_INIT) {
            return s;
        }
        self.state = State::InitializationMode;
        self.log_event("fmi2EnterInitializationMode: -> InitializationMode");
        fmi2OK
    }

    pub(crate) fn exit_initialization_mode(&mut self) -> fmi2Status {
        if let Err(s) = self.check_state("fmi2ExitInitializationMode", allowed::EXIT_INIT) {
            return s;
        }
        if let Err(e) = M::validate(&self.vars) {
            self.log_error(&format!(
                "fmi2ExitInitializationMode: invalid parameters: {e}"
            ));
            return fmi2Error;
        }
        let t0 = self.ctx.experiment.start_time;
        match self.model.initialize(&mut self.vars, t0, &self.ctx) {
            Ok(()) => {
                self.time = t0;
                self.last_successful_time = t0;
                self.state = State::StepComplete;
                self.log_event("fmi2ExitInitializationMode: -> StepComplete");
                fmi2OK
            }
            Err(e) => self.fail(&format!(
                "fmi2ExitInitializationMode: model initialization failed: {e}"
            )),
        }
    }

    pub(crate) fn terminate(&mut self) -> fmi2Status {
        if let Err(s) = self.check_state("fmi2Terminate", allowed::TERMINATE) {
            return s;
        }
        match self.model.terminate(&mut self.vars, &self.ctx) {
            Ok(()) => {
                self.state = State::Terminated;
                self.log_event("fmi2Terminate: -> Terminated");
                fmi2OK
            }
            Err(e) => self.fail(&format!("fmi2Terminate: {e}")),
        }
    }

    /// Back to the just-instantiated state: a new model object, start values, time 0,
    /// no experiment. The logger settings and live FMU states are kept.
    pub(crate) fn reset(&mut self) -> fmi2Status {
        if let Err(s) = self.check_state("fmi2Reset", allowed::RESET) {
            return s;
        }
        self.ctx.experiment = Experiment::default();
        match M::instantiate(&self.ctx) {
            Ok(m) => self.model = m,
            Err(e) => return self.fail(&format!("fmi2Reset: model instantiation failed: {e}")),
        }
        self.vars = M::Vars::zeroed();
        self.layout.apply_start(&mut self.vars);
        self.time = 0.0;
        self.last_successful_time = 0.0;
        self.terminate_requested = false;
        self.strings.clear();
        self.state = State::Instantiated;
        self.log_event("fmi2Reset: -> Instantiated");
        fmi2OK
    }

    /// Read `vrs` as `kind`; the values are produced in order, or an error is logged.
    pub(crate) fn get_values(
        &mut self,
        func: &str,
        kind: VarKind,
        vrs: &[u32],
    ) -> Result<Vec<Value>, fmi2Status> {
        self.check_state(func, allowed::GET)?;
        let mut out = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            match self.layout.lookup(vr) {
                None => {
                    self.log_error(&format!("{func}: unknown value reference {vr}"));
                    return Err(fmi2Error);
                }
                Some((d, e)) if d.kind != kind => {
                    let msg = format!(
                        "{func}: value reference {vr} ('{}') is a {}, not a {}",
                        d.element_name(e),
                        d.kind.name(),
                        kind.name()
                    );
                    self.log_error(&msg);
                    return Err(fmi2Error);
                }
                Some(_) => {}
            }
            match self.vars.value(vr) {
                Some(v) => out.push(v),
                None => {
                    self.log_error(&format!("{func}: no storage for value reference {vr}"));
                    return Err(fmi2Error);
                }
            }
        }
        Ok(out)
    }

    /// Set `vrs[i] = values[i]`, atomically (all or nothing), see the module policies.
    pub(crate) fn set_values(&mut self, func: &str, vrs: &[u32], values: Vec<Value>) -> fmi2Status {
        if let Err(s) = self.check_state(func, allowed::SET) {
            return s;
        }
        let mut tunable = false;
        for (&vr, v) in vrs.iter().zip(&values) {
            let Some((d, e)) = self.layout.lookup(vr) else {
                self.log_error(&format!("{func}: unknown value reference {vr}"));
                return fmi2Error;
            };
            let problem = if d.kind != v.kind() {
                Some(format!(
                    "value reference {vr} ('{}') is a {}, not a {}",
                    d.element_name(e),
                    d.kind.name(),
                    v.kind().name()
                ))
            } else if !d.settable_in(self.state) {
                Some(format!(
                    "variable '{}' (causality {}, variability {}) cannot be set in state {:?}",
                    d.element_name(e),
                    d.causality.xml(),
                    d.effective_variability().xml(),
                    self.state
                ))
            } else {
                d.check_value(e, v).err()
            };
            if let Some(p) = problem {
                self.log_error(&format!("{func}: {p}; nothing was set"));
                return fmi2Error;
            }
            tunable |= d.causality == Causality::Parameter
                && d.effective_variability() == Variability::Tunable;
        }
        let mut old = Vec::with_capacity(vrs.len());
        for (&vr, v) in vrs.iter().zip(values) {
            if let Some(slot) = self.vars.scalar_mut(vr) {
                old.push((vr, slot.get()));
                slot.set(v);
            }
        }
        if tunable && self.state == State::StepComplete {
            if let Err(e) = M::validate(&self.vars) {
                for (vr, v) in old.into_iter().rev() {
                    if let Some(slot) = self.vars.scalar_mut(vr) {
                        slot.set(v);
                    }
                }
                self.log_error(&format!("{func}: {e}; nothing was set"));
                return fmi2Error;
            }
            if let Err(e) = self.model.tunable_changed(&self.vars, &self.ctx) {
                return self.fail(&format!("{func}: model rejected tunable change: {e}"));
            }
        }
        fmi2OK
    }

    pub(crate) fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        const F: &str = "fmi2DoStep";
        if let Err(s) = self.check_state(F, allowed::DO_STEP) {
            return s;
        }
        let tol = TIME_TOL * self.time.abs().max(1.0);
        if !t.is_finite() || (t - self.time).abs() > tol {
            self.log_error(&format!(
                "{F}: currentCommunicationPoint {t} differs from the FMU time {} (tolerance {tol:e})",
                self.time
            ));
            return fmi2Error;
        }
        if !(h.is_finite() && h > 0.0) {
            self.log_error(&format!("{F}: communicationStepSize must be > 0 (got {h})"));
            return fmi2Error;
        }
        if let Some(stop) = self.ctx.experiment.stop_time {
            if t + h > stop + TIME_TOL * stop.abs().max(1.0) {
                self.log_error(&format!(
                    "{F}: step from {t} by {h} ends past the stop time {stop}"
                ));
                return fmi2Error;
            }
        }
        match self.model.do_step(&mut self.vars, t, h, &self.ctx) {
            Ok(StepResult::Ok) => {
                self.time = t + h;
                self.last_successful_time = self.time;
                fmi2OK
            }
            Ok(StepResult::Discard(msg)) => {
                self.ctx.log_status(
                    fmi2Discard,
                    &format!("{F}: step discarded at t = {t}: {msg}"),
                );
                self.state = State::StepFailed;
                fmi2Discard
            }
            Ok(StepResult::Terminate(msg)) => {
                self.ctx.log_status(
                    fmi2Discard,
                    &format!("{F}: model requests termination at t = {t}: {msg}"),
                );
                self.terminate_requested = true;
                self.state = State::StepFailed;
                fmi2Discard
            }
            Err(e) => self.fail(&format!("{F}: step from t = {t} failed: {e}")),
        }
    }

    pub(crate) fn snapshot(&mut self) -> Snapshot {
        let values = (0..self.layout.scalars.len() as u32)
            .filter_map(|vr| self.vars.value(vr))
            .collect();
        Snapshot {
            layer: LayerState {
                state: self.state,
                time: self.time,
                experiment: self.ctx.experiment,
                last_successful_time: self.last_successful_time,
                terminate_requested: self.terminate_requested,
            },
            values,
            model: self.model.save_state(),
        }
    }

    pub(crate) fn restore(&mut self, s: &Snapshot) -> fmi2Status {
        if let Err(e) = state::check_values(&self.layout, &s.values) {
            self.log_error(&format!("fmi2SetFMUstate: {e}"));
            return fmi2Error;
        }
        if let Err(e) = self.model.restore_state(&s.model) {
            return self.fail(&format!("fmi2SetFMUstate: model state rejected: {e}"));
        }
        for (vr, v) in s.values.iter().enumerate() {
            if let Some(slot) = self.vars.scalar_mut(vr as u32) {
                slot.set(v.clone());
            }
        }
        self.state = s.layer.state;
        self.time = s.layer.time;
        self.ctx.experiment = s.layer.experiment;
        self.last_successful_time = s.layer.last_successful_time;
        self.terminate_requested = s.layer.terminate_requested;
        fmi2OK
    }
}
