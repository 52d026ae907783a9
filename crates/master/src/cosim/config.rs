//! The configuration of a co-simulation and its value types: variable references,
//! connections, start values, progress reports.

use crate::error::{Error, Result};
use crate::input::InputTable;
use crate::instance::LogSink;
use std::fmt;

/// A variable of one instance, `instance.name`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct VarRef {
    pub instance: String,
    pub name: String,
}

impl VarRef {
    /// Split `A.x` at the first `.` (instance names never contain one; variable names may).
    pub fn split(text: &str) -> Option<VarRef> {
        let (i, n) = text.trim().split_once('.')?;
        if i.is_empty() || n.is_empty() {
            return None;
        }
        Some(VarRef {
            instance: i.to_string(),
            name: n.to_string(),
        })
    }
}

impl fmt::Display for VarRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}.{}", self.instance, self.name)
    }
}

/// A connection `from` (an output) -> `to` (an input).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Connection {
    pub from: VarRef,
    pub to: VarRef,
}

impl Connection {
    /// Parse `A.x->B.y`.
    pub fn parse(text: &str) -> Result<Connection> {
        let bad = || Error::Config(format!("connection '{text}': expected the form 'A.x->B.y'"));
        let (a, b) = text.split_once("->").ok_or_else(bad)?;
        Ok(Connection {
            from: VarRef::split(a).ok_or_else(bad)?,
            to: VarRef::split(b).ok_or_else(bad)?,
        })
    }
}

impl fmt::Display for Connection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}->{}", self.from, self.to)
    }
}

/// A start value `B.t_on_m6c=4` (the variable may be unqualified when its name is unique).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StartValue {
    pub variable: String,
    pub value: String,
}

impl StartValue {
    /// Parse `NAME=VALUE`.
    pub fn parse(text: &str) -> Result<StartValue> {
        match text.split_once('=') {
            Some((n, v)) if !n.trim().is_empty() => Ok(StartValue {
                variable: n.trim().to_string(),
                value: v.trim().to_string(),
            }),
            _ => Err(Error::Config(format!(
                "start value '{text}': expected the form 'A.x=VALUE'"
            ))),
        }
    }
}

impl fmt::Display for StartValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.variable, self.value)
    }
}

/// Progress report, once per communication step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Steps done.
    pub step: usize,
    /// Steps in total.
    pub steps: usize,
    /// Current time.
    pub time: f64,
}

/// What to simulate.
#[derive(Clone)]
pub struct CosimConfig {
    pub start_time: f64,
    pub stop_time: f64,
    /// Communication step size.
    pub step: f64,
    pub start_values: Vec<StartValue>,
    /// Explicit connections.
    pub connections: Vec<Connection>,
    /// Also connect every input not connected explicitly to the output of the same name of
    /// another FMU (default true).
    pub connect_by_name: bool,
    /// Variables to record (`A.x`, or a name unique among the FMUs); `None`: all outputs.
    pub record: Option<Vec<String>>,
    /// Inputs driven from a table (columns named `A.x` or by a unique name), set at every
    /// communication point; inputs it drives are not connected by name.
    pub input: Option<InputTable>,
    /// Instance options (logging) applied to every FMU.
    pub logging_on: bool,
    pub log_sink: Option<LogSink>,
}

impl CosimConfig {
    /// `start_time = 0`, no start values or explicit connections, by-name connections on,
    /// all outputs recorded, logging off.
    pub fn new(stop_time: f64, step: f64) -> CosimConfig {
        CosimConfig {
            start_time: 0.0,
            stop_time,
            step,
            start_values: Vec::new(),
            connections: Vec::new(),
            connect_by_name: true,
            record: None,
            input: None,
            logging_on: false,
            log_sink: None,
        }
    }

    /// Number of communication steps; rejects non-finite or non-positive steps and a stop
    /// time that is not `start + n * step` (relative tolerance 1e-9), naming the values.
    pub fn steps(&self) -> Result<usize> {
        let (t0, t1, h) = (self.start_time, self.stop_time, self.step);
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::Config(format!(
                "step size {h}: must be a positive finite number"
            )));
        }
        if !t0.is_finite() {
            return Err(Error::Config(format!(
                "start time {t0}: must be a finite number"
            )));
        }
        if !(t1.is_finite() && t1 > t0) {
            return Err(Error::Config(format!(
                "stop time {t1}: must be a finite number greater than the start time {t0}"
            )));
        }
        let n = (t1 - t0) / h;
        let k = n.round();
        if (k - n).abs() > 1e-9 * n.max(1.0) || k < 1.0 {
            return Err(Error::Config(format!(
                "stop time {t1}: not the start time {t0} plus a whole number of steps of {h} \
                 ({n} steps)"
            )));
        }
        if k > 1e12 {
            return Err(Error::Config(format!(
                "step size {h}: {k} steps from {t0} to {t1} are too many"
            )));
        }
        Ok(k as usize)
    }
}
