//! The FMU instance: calling-sequence state machine and all FMI logic, in safe Rust and for
//! both FMI versions (the [`Face`] supplies what differs). The C ABI glue of each face only
//! converts pointers and calls into this.
//!
//! # Policies
//!
//! * An illegal call (wrong state) returns Error, logs `"<function>: illegal call in state
//!   <state> ..."` and has no effect; FMI 2.0 leaves the state unchanged, FMI 3.0 enters
//!   Terminated as its standard requires after any Error.
//! * A rejected set (unknown value reference, wrong type, NaN/Inf, outside `min`/`max`, not
//!   settable in this state, rejected by [`CoSimModel::validate`] for tunables) returns
//!   Error, logs which variable and range and stores **none** of the values of that call
//!   (a call is atomic).
//! * A failure of the model itself (`Err` from `initialize`, `do_step`, `tunable_changed`,
//!   `terminate`, `restore_state`, `instantiate` at Reset) returns Error and moves to the
//!   face's failure state (FMI 2.0 Error: only FreeInstance, Reset and SetFMUstate are then
//!   accepted; FMI 3.0 Terminated).
//! * A failed [`CoSimModel::validate`] at ExitInitializationMode returns Error; FMI 2.0
//!   stays in InitializationMode so that the master can correct the parameters.
//! * A panic inside the layer or the model is caught at the C boundary: Fatal (or NULL from
//!   Instantiate), state Fatal, after which only FreeInstance is accepted.

use super::face::{Face, Op};
use super::machine::{self, Mask, State};
use super::model::{CoSimModel, Context, Experiment, LogSink, Logger, Status, StepResult};
use super::snapshot::{self, LayerState, Snapshot};
use super::vars::{Causality, Layout, ScalarMut, Value, VarKind, Variables};
use std::ffi::CString;
use std::marker::PhantomData;

/// Relative/absolute tolerance for comparing a communication point with the FMU's time:
/// `|t_master - t_fmu| <= TIME_TOL * max(1, |t_fmu|)`. Masters accumulate `t += h` and jitter
/// by a few ulps (fmpy: 0.009999999999999998 for 0.01); 1e-9 accepts any such rounding while
/// still catching a skipped or repeated step. The same tolerance applies to the stop time.
pub const TIME_TOL: f64 = 1e-9;

pub struct Instance<M: CoSimModel, F: Face> {
    pub(crate) model: M,
    pub(crate) vars: M::Vars,
    pub(crate) ctx: Context,
    pub(crate) layout: Layout,
    /// GUID (FMI 2.0) or instantiation token (FMI 3.0).
    pub(crate) token: String,
    pub(crate) state: State,
    pub(crate) time: f64,
    pub(crate) last_successful_time: f64,
    pub(crate) terminate_requested: bool,
    /// Strings returned by the last GetString (valid until the next call).
    pub(crate) strings: Vec<CString>,
    /// FMU states handed out by this instance and not yet freed (addresses).
    pub(crate) snapshots: Vec<*mut Snapshot>,
    /// In Initialization Mode: whether the outputs and calculated parameters were computed
    /// ([`CoSimModel::initialization_values`]) from the variables as they are now.
    init_values_current: bool,
    face: PhantomData<F>,
}

impl<M: CoSimModel, F: Face> Instance<M, F> {
    /// Build an instance (Instantiate after the C arguments were checked). On failure the
    /// context is handed back so that the caller can log through it.
    pub(crate) fn new(
        instance_name: String,
        resource_dir: Option<std::path::PathBuf>,
        sink: Box<dyn LogSink>,
        logging_on: bool,
        token: String,
    ) -> Result<Self, Box<(Context, String)>> {
        let ctx = Context {
            instance_name,
            resource_dir,
            experiment: Experiment::default(),
            logger: Logger::new::<M>(sink, logging_on),
        };
        let layout = Layout::new(M::Vars::declarations());
        if let Err(errs) = layout.check() {
            let msg = format!("invalid variable declarations: {}", errs.join("; "));
            return Err(Box::new((ctx, msg)));
        }
        let mut vars = M::Vars::with_start_values();
        let model = match M::instantiate(&ctx) {
            Ok(m) => m,
            Err(e) => return Err(Box::new((ctx, format!("model instantiation failed: {e}")))),
        };
        model.calculated(&mut vars);
        Ok(Instance {
            model,
            vars,
            ctx,
            layout,
            token,
            state: State::Instantiated,
            time: 0.0,
            last_successful_time: 0.0,
            terminate_requested: false,
            strings: Vec::new(),
            snapshots: Vec::new(),
            init_values_current: false,
            face: PhantomData,
        })
    }

    pub(crate) fn log_error(&self, msg: &str) {
        self.ctx.log_status(Status::Error, msg);
    }

    pub(crate) fn log_fatal(&self, msg: &str) {
        self.ctx.log_status(Status::Fatal, msg);
    }

    pub(crate) fn log_event(&self, msg: &str) {
        self.ctx.log_status(Status::Ok, msg);
    }

    /// Log `msg` and reject the call: Error, state as the face says.
    pub(crate) fn reject(&mut self, msg: &str) -> Status {
        self.log_error(msg);
        self.state = F::after_rejection(self.state);
        Status::Error
    }

    /// Log `msg` for a failure of the model: Error and the face's failure state.
    fn fail(&mut self, msg: &str) -> Status {
        self.log_error(msg);
        self.state = F::after_failure();
        Status::Error
    }

    /// Check the calling sequence; on an illegal call log and return `Err(Error)`.
    pub(crate) fn check_state(&mut self, func: &str, op: Op) -> Result<(), Status> {
        self.check_mask(func, F::allowed(op))
    }

    /// [`check_state`](Self::check_state) for a face-specific set of states.
    pub(crate) fn check_mask(&mut self, func: &str, mask: Mask) -> Result<(), Status> {
        if self.state.bit() & mask != 0 {
            return Ok(());
        }
        let allowed: Vec<&str> = State::ALL
            .iter()
            .filter(|s| s.bit() & mask != 0)
            .map(|s| F::state_name(*s))
            .collect();
        let msg = format!(
            "{func}: illegal call in state {} (allowed in: {})",
            F::state_name(self.state),
            allowed.join(", ")
        );
        Err(self.reject(&msg))
    }

    pub(crate) fn set_debug_logging(
        &mut self,
        func: &str,
        on: bool,
        categories: &[String],
    ) -> Status {
        if let Err(s) = self.check_state(func, Op::SetDebugLogging) {
            return s;
        }
        if categories.is_empty() {
            self.ctx.logger.set_all(on);
            return Status::Ok;
        }
        if let Some(bad) = categories
            .iter()
            .find(|c| *c != "logAll" && !self.ctx.logger.categories.contains(&c.as_str()))
        {
            let msg = format!(
                "{func}: unknown log category '{bad}' (declared: {})",
                self.ctx.logger.categories.join(", ")
            );
            return self.reject(&msg);
        }
        for c in categories {
            self.ctx.logger.set(c, on);
        }
        Status::Ok
    }

    /// Checks and stores the experiment (start time, optional stop time and tolerance).
    pub(crate) fn set_experiment(
        &mut self,
        func: &str,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), Status> {
        if !start.is_finite() {
            return Err(self.reject(&format!("{func}: startTime must be finite (got {start})")));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return Err(self.reject(&format!(
                    "{func}: stopTime {stop} must be finite and >= startTime {start}"
                )));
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
            "{func}: start {start}, stop {stop:?}, tolerance {tolerance:?}"
        ));
        Ok(())
    }

    /// FMI 2.0 SetupExperiment.
    pub(crate) fn setup_experiment(
        &mut self,
        func: &str,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        if let Err(s) = self.check_state(func, Op::SetupExperiment) {
            return s;
        }
        match self.set_experiment(func, tolerance, start, stop) {
            Ok(()) => Status::Ok,
            Err(s) => s,
        }
    }

    /// EnterInitializationMode; FMI 3.0 passes the experiment with it.
    pub(crate) fn enter_initialization_mode(
        &mut self,
        func: &str,
        experiment: Option<(Option<f64>, f64, Option<f64>)>,
    ) -> Status {
        if let Err(s) = self.check_state(func, Op::EnterInitializationMode) {
            return s;
        }
        if let Some((tol, start, stop)) = experiment {
            if let Err(s) = self.set_experiment(func, tol, start, stop) {
                return s;
            }
        }
        self.state = State::InitializationMode;
        self.init_values_current = false;
        self.log_event(&format!("{func}: -> {}", F::state_name(self.state)));
        Status::Ok
    }

    /// Before a Get in Initialization Mode that reads an output or a calculated parameter:
    /// lets the model compute them from the current variables (once per change), so that
    /// they are the values of these parameters, not left-overs. Invalid parameters reject
    /// the Get (nothing else changes).
    fn ensure_initialization_values(
        &mut self,
        func: &str,
        mut idx: impl Iterator<Item = u32>,
    ) -> Result<(), Status> {
        if self.state != State::InitializationMode || self.init_values_current {
            return Ok(());
        }
        let computed = |i: u32| {
            matches!(self.layout.lookup(i), Some((d, _))
                if matches!(d.causality, Causality::Output | Causality::CalculatedParameter))
        };
        if !idx.any(computed) {
            return Ok(());
        }
        if let Err(e) = M::validate(&self.vars) {
            return Err(self.reject(&format!(
                "{func}: outputs and calculated parameters cannot be computed from invalid \
                 parameters: {e}"
            )));
        }
        match self.model.initialization_values(&mut self.vars, &self.ctx) {
            Ok(()) => {
                self.init_values_current = true;
                Ok(())
            }
            Err(e) => Err(self.reject(&format!("{func}: {e}"))),
        }
    }

    pub(crate) fn exit_initialization_mode(&mut self, func: &str) -> Status {
        if let Err(s) = self.check_state(func, Op::ExitInitializationMode) {
            return s;
        }
        if let Err(e) = M::validate(&self.vars) {
            return self.reject(&format!("{func}: invalid parameters: {e}"));
        }
        let t0 = self.ctx.experiment.start_time;
        match self.model.initialize(&mut self.vars, t0, &self.ctx) {
            Ok(()) => {
                self.time = t0;
                self.last_successful_time = t0;
                self.state = State::StepComplete;
                self.log_event(&format!("{func}: -> {}", F::state_name(self.state)));
                Status::Ok
            }
            Err(e) => self.fail(&format!("{func}: model initialization failed: {e}")),
        }
    }

    pub(crate) fn terminate(&mut self, func: &str) -> Status {
        if let Err(s) = self.check_state(func, Op::Terminate) {
            return s;
        }
        match self.model.terminate(&mut self.vars, &self.ctx) {
            Ok(()) => {
                self.state = State::Terminated;
                self.log_event(&format!("{func}: -> {}", F::state_name(self.state)));
                Status::Ok
            }
            Err(e) => self.fail(&format!("{func}: {e}")),
        }
    }

    /// Back to the just-instantiated state: a new model object, start values, time 0,
    /// no experiment. The logger settings and live FMU states are kept.
    pub(crate) fn reset(&mut self, func: &str) -> Status {
        if let Err(s) = self.check_state(func, Op::Reset) {
            return s;
        }
        self.ctx.experiment = Experiment::default();
        match M::instantiate(&self.ctx) {
            Ok(m) => self.model = m,
            Err(e) => return self.fail(&format!("{func}: model instantiation failed: {e}")),
        }
        self.vars = M::Vars::zeroed();
        self.layout.apply_start(&mut self.vars);
        self.model.calculated(&mut self.vars);
        self.time = 0.0;
        self.last_successful_time = 0.0;
        self.terminate_requested = false;
        self.strings.clear();
        self.state = State::Instantiated;
        self.log_event(&format!("{func}: -> {}", F::state_name(self.state)));
        Status::Ok
    }

    /// `value reference <vr> ('<name>')` of scalar index `i`, in the face's numbering.
    fn describe(&self, i: u32) -> String {
        match self.layout.lookup(i) {
            Some((d, e)) => format!(
                "value reference {} ('{}')",
                F::value_reference_of(&self.layout, i),
                d.element_name(e)
            ),
            None => format!("value reference {i}"),
        }
    }

    /// Check that scalar `i` exists and is a `kind`; else reject the call.
    fn check_kind(&mut self, func: &str, i: u32, kind: VarKind) -> Result<(), Status> {
        match self.layout.lookup(i) {
            None => Err(self.reject(&format!("{func}: unknown value reference {i}"))),
            Some((d, _)) if d.kind != kind => {
                let msg = format!(
                    "{func}: {} is a {}, not a {}",
                    self.describe(i),
                    F::type_name(d.kind),
                    F::type_name(kind)
                );
                Err(self.reject(&msg))
            }
            Some(_) => Ok(()),
        }
    }

    /// Read the scalars `idx` (checked to exist) as `kind`; in order, or an error is logged.
    pub(crate) fn get_values(
        &mut self,
        func: &str,
        kind: VarKind,
        idx: &[u32],
    ) -> Result<Vec<Value>, Status> {
        self.check_state(func, Op::Get)?;
        self.ensure_initialization_values(func, idx.iter().copied())?;
        let mut out = Vec::with_capacity(idx.len());
        for &i in idx {
            self.check_kind(func, i, kind)?;
            match self.vars.value(i) {
                Some(v) => out.push(v),
                None => {
                    return Err(self.reject(&format!("{func}: no storage for value reference {i}")));
                }
            }
        }
        Ok(out)
    }

    /// [`get_values`](Self::get_values) of Reals into `out`, without allocating: what every
    /// communication step of a master calls.
    pub(crate) fn get_reals(
        &mut self,
        func: &str,
        idx: impl Iterator<Item = u32> + Clone,
        out: &mut [f64],
    ) -> Status {
        if let Err(s) = self.check_state(func, Op::Get) {
            return s;
        }
        if let Err(s) = self.ensure_initialization_values(func, idx.clone()) {
            return s;
        }
        if let Some(run) = consecutive(idx.clone(), out.len()).and_then(|i| self.vars.reals_mut(i))
        {
            if let Some(run) = run.get(..out.len()) {
                out.copy_from_slice(run);
                return Status::Ok;
            }
        }
        for (i, o) in idx.zip(out) {
            if !self.layout.is_kind(i, VarKind::Real) {
                if let Err(s) = self.check_kind(func, i, VarKind::Real) {
                    return s;
                }
            }
            match self.vars.scalar_mut(i) {
                Some(ScalarMut::Real(x)) => *o = *x,
                _ => return self.reject(&format!("{func}: no storage for value reference {i}")),
            }
        }
        Status::Ok
    }

    /// Whether scalar `i` may take `v` in this state (type, settable, range); the message
    /// that rejects the call otherwise. `Ok(true)` for a tunable parameter changed while
    /// stepping.
    fn check_set(&self, i: u32, v: &Value) -> Result<bool, String> {
        let Some((d, e)) = self.layout.lookup(i) else {
            return Err(format!("unknown value reference {i}"));
        };
        let problem = if d.kind != v.kind() {
            format!(
                "{} is a {}, not a {}",
                self.describe(i),
                F::type_name(d.kind),
                F::type_name(v.kind())
            )
        } else if !machine::settable(d, self.state) {
            format!(
                "variable '{}' (causality {}, variability {}) cannot be set in state {}",
                d.element_name(e),
                d.causality.xml(),
                d.effective_variability().xml(),
                F::state_name(self.state)
            )
        } else {
            match d.check_value(e, v) {
                Ok(()) => return Ok(machine::is_tunable_change(d, self.state)),
                Err(p) => p,
            }
        };
        Err(format!("{problem}; nothing was set"))
    }

    /// Set scalars `idx[k] = values[k]`, atomically (all or nothing), see the policies.
    pub(crate) fn set_values(&mut self, func: &str, idx: &[u32], values: Vec<Value>) -> Status {
        if let Err(s) = self.check_state(func, Op::Set) {
            return s;
        }
        let mut tunable = false;
        for (&i, v) in idx.iter().zip(&values) {
            match self.check_set(i, v) {
                Ok(t) => tunable |= t,
                Err(p) => return self.reject(&format!("{func}: {p}")),
            }
        }
        let mut old = Vec::with_capacity(idx.len());
        for (&i, v) in idx.iter().zip(values) {
            if let Some(slot) = self.vars.scalar_mut(i) {
                old.push((i, slot.get()));
                slot.set(v);
            }
        }
        self.init_values_current = false;
        if tunable {
            if let Err(e) = M::validate(&self.vars) {
                for (i, v) in old.into_iter().rev() {
                    if let Some(slot) = self.vars.scalar_mut(i) {
                        slot.set(v);
                    }
                }
                return self.reject(&format!("{func}: {e}; nothing was set"));
            }
            if let Err(e) = self.model.tunable_changed(&self.vars, &self.ctx) {
                return self.fail(&format!("{func}: model rejected tunable change: {e}"));
            }
        }
        Status::Ok
    }

    /// [`set_values`](Self::set_values) of Reals without allocating (inputs every step);
    /// a set that changes a tunable parameter takes the general path (validation, undo).
    pub(crate) fn set_reals(
        &mut self,
        func: &str,
        idx: impl Iterator<Item = u32> + Clone,
        values: &[f64],
    ) -> Status {
        if let Err(s) = self.check_state(func, Op::Set) {
            return s;
        }
        // The inputs of every step: one table entry per value; anything else, or a value
        // that fails, goes through the full checks below (and their messages).
        if self.state == State::StepComplete
            && idx
                .clone()
                .zip(values)
                .all(|(i, &x)| self.layout.step_input_accepts(i, x))
        {
            self.write_reals(idx, values);
            return Status::Ok;
        }
        let mut tunable = false;
        for (i, &x) in idx.clone().zip(values) {
            match self.check_set(i, &Value::Real(x)) {
                Ok(t) => tunable |= t,
                Err(p) => return self.reject(&format!("{func}: {p}")),
            }
        }
        if tunable {
            let idx: Vec<u32> = idx.collect();
            let vals = values.iter().map(|&x| Value::Real(x)).collect();
            return self.set_values(func, &idx, vals);
        }
        self.write_reals(idx, values);
        Status::Ok
    }

    /// Store checked Reals `idx[k] = values[k]`: one slice copy for a run of consecutive
    /// scalars (a whole array), else scalar by scalar.
    fn write_reals(&mut self, idx: impl Iterator<Item = u32> + Clone, values: &[f64]) {
        let run = consecutive(idx.clone(), values.len()).and_then(|i| self.vars.reals_mut(i));
        match run.and_then(|r| r.get_mut(..values.len())) {
            Some(run) => run.copy_from_slice(values),
            None => {
                for (i, &x) in idx.zip(values) {
                    if let Some(ScalarMut::Real(slot)) = self.vars.scalar_mut(i) {
                        *slot = x;
                    }
                }
            }
        }
        self.init_values_current = false;
    }

    /// DoStep from `t` by `h`. A discarded step leaves the instance as the model left it
    /// (the face decides the state); `terminate_requested` tells whether the model asked to
    /// end the simulation.
    pub(crate) fn do_step(&mut self, func: &str, t: f64, h: f64) -> Status {
        if let Err(s) = self.check_state(func, Op::DoStep) {
            return s;
        }
        let tol = TIME_TOL * self.time.abs().max(1.0);
        if !t.is_finite() || (t - self.time).abs() > tol {
            let msg = format!(
                "{func}: currentCommunicationPoint {t} differs from the FMU time {} (tolerance {tol:e})",
                self.time
            );
            return self.reject(&msg);
        }
        if !(h.is_finite() && h > 0.0) {
            return self.reject(&format!(
                "{func}: communicationStepSize must be > 0 (got {h})"
            ));
        }
        if let Some(stop) = self.ctx.experiment.stop_time {
            if t + h > stop + TIME_TOL * stop.abs().max(1.0) {
                return self.reject(&format!(
                    "{func}: step from {t} by {h} ends past the stop time {stop}"
                ));
            }
        }
        match self.model.do_step(&mut self.vars, t, h, &self.ctx) {
            Ok(StepResult::Ok) => {
                self.time = t + h;
                self.last_successful_time = self.time;
                Status::Ok
            }
            Ok(StepResult::Discard(msg)) => {
                self.ctx.log_status(
                    Status::Discard,
                    &format!("{func}: step discarded at t = {t}: {msg}"),
                );
                self.state = F::after_discard(self.state);
                Status::Discard
            }
            Ok(StepResult::Terminate(msg)) => {
                self.ctx.log_status(
                    Status::Discard,
                    &format!("{func}: model requests termination at t = {t}: {msg}"),
                );
                self.terminate_requested = true;
                self.state = F::after_discard(self.state);
                Status::Discard
            }
            Err(e) => self.fail(&format!("{func}: step from t = {t} failed: {e}")),
        }
    }

    pub(crate) fn snapshot(&mut self) -> Snapshot {
        let values = (0..self.layout.scalars.len() as u32)
            .filter_map(|i| self.vars.value(i))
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

    pub(crate) fn restore(&mut self, func: &str, s: &Snapshot) -> Status {
        if let Err(e) = snapshot::check_values(&self.layout, &s.values) {
            return self.reject(&format!("{func}: {e}"));
        }
        if let Err(e) = self.model.restore_state(&s.model) {
            return self.fail(&format!("{func}: model state rejected: {e}"));
        }
        for (i, v) in s.values.iter().enumerate() {
            if let Some(slot) = self.vars.scalar_mut(i as u32) {
                slot.set(v.clone());
            }
        }
        self.state = s.layer.state;
        self.time = s.layer.time;
        self.ctx.experiment = s.layer.experiment;
        self.last_successful_time = s.layer.last_successful_time;
        self.terminate_requested = s.layer.terminate_requested;
        self.init_values_current = false;
        Status::Ok
    }

    /// The serialized form of snapshot `s` of this instance.
    pub(crate) fn serialize(&self, s: &Snapshot) -> Vec<u8> {
        snapshot::serialize(s, F::STATE_MAGIC, &self.token)
    }

    /// A snapshot from serialized bytes, validated against this FMU (layer and model).
    pub(crate) fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot, String> {
        let s = snapshot::deserialize(bytes, F::STATE_MAGIC, &self.token, &self.layout)?;
        self.model
            .validate_state(&s.model)
            .map_err(|e| format!("model state rejected: {e}"))?;
        Ok(s)
    }
}

/// The first of `n` scalar indices if they are `i, i + 1, ..` (a whole array, as masters
/// ask for one): then one slice copy moves them all.
fn consecutive(mut idx: impl Iterator<Item = u32>, n: usize) -> Option<u32> {
    let first = idx.next()?;
    let mut count = 1;
    for i in idx {
        if Some(i) != first.checked_add(count) {
            return None;
        }
        count += 1;
    }
    (count as usize == n).then_some(first)
}

#[cfg(test)]
mod tests {
    use super::consecutive;

    #[test]
    fn consecutive_runs_only() {
        assert_eq!(consecutive([4, 5, 6].into_iter(), 3), Some(4));
        assert_eq!(consecutive([4].into_iter(), 1), Some(4));
        // a gap, a repeat, a reversed pair, a count that is not the values' count
        assert_eq!(consecutive([4, 6, 7].into_iter(), 3), None);
        assert_eq!(consecutive([4, 4].into_iter(), 2), None);
        assert_eq!(consecutive([5, 4].into_iter(), 2), None);
        assert_eq!(consecutive([4, 5].into_iter(), 3), None);
        assert_eq!(consecutive(std::iter::empty(), 0), None);
        assert_eq!(consecutive([u32::MAX, 0].into_iter(), 2), None);
    }
}
