//! The co-simulation loop: several FMUs, start values, output -> input connections, a fixed
//! communication step and Jacobi-type exchange (read all outputs at `t`, set all inputs, step
//! every FMU from `t` to `t + h`), recording chosen variables at every communication point.

use super::description::{Causality, ModelDescription, ScalarVariable, Value, VarType};
use super::error::{Error, Result};
use super::input::InputTable;
use super::instance::{FmuState, Instance, InstanceOptions, LogSink};
use super::results::{CsvWriter, Results};
use super::Fmu;
use std::collections::{HashMap, HashSet};
use std::fmt;
use std::path::Path;
use std::sync::Arc;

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

/// Instance names for FMUs given as files: the model identifiers, or, where identifiers
/// clash, the file stems (dots replaced by `_`); remaining clashes get `_2`, `_3`, ...
pub fn instance_names(files: &[(&Path, &ModelDescription)]) -> Vec<String> {
    let mut count: HashMap<&str, usize> = HashMap::new();
    for (_, d) in files {
        *count.entry(d.model_identifier()).or_default() += 1;
    }
    let mut names: Vec<String> = files
        .iter()
        .map(|(p, d)| {
            if count[d.model_identifier()] == 1 {
                d.model_identifier().to_string()
            } else {
                p.file_stem()
                    .map(|s| s.to_string_lossy().replace('.', "_"))
                    .filter(|s| !s.is_empty())
                    .unwrap_or_else(|| d.model_identifier().to_string())
            }
        })
        .collect();
    let mut seen: HashSet<String> = HashSet::new();
    for n in names.iter_mut() {
        if !seen.insert(n.clone()) {
            let mut k = 2;
            while seen.contains(&format!("{n}_{k}")) {
                k += 1;
            }
            *n = format!("{n}_{k}");
            seen.insert(n.clone());
        }
    }
    names
}

/// The default connections: every input of one model not in `explicit` (as a target) to the
/// output of the same name of another model. An input matched by outputs of several models
/// is an error (connect it explicitly).
pub fn connections_by_name(
    models: &[(&str, &ModelDescription)],
    explicit: &[Connection],
) -> Result<Vec<Connection>> {
    let taken: HashSet<&VarRef> = explicit.iter().map(|c| &c.to).collect();
    let mut out = Vec::new();
    for (dst, dd) in models {
        for input in dd.inputs() {
            let to = VarRef {
                instance: dst.to_string(),
                name: input.name.clone(),
            };
            if taken.contains(&to) {
                continue;
            }
            let sources: Vec<&str> = models
                .iter()
                .filter(|(src, sd)| {
                    src != dst
                        && sd
                            .variable(&input.name)
                            .is_some_and(|v| v.causality == Causality::Output)
                })
                .map(|(src, _)| *src)
                .collect();
            match sources.as_slice() {
                [] => {}
                [src] => out.push(Connection {
                    from: VarRef {
                        instance: src.to_string(),
                        name: input.name.clone(),
                    },
                    to,
                }),
                many => {
                    return Err(Error::Config(format!(
                        "input {to} matches the outputs of {} by name: connect it explicitly",
                        many.join(", ")
                    )))
                }
            }
        }
    }
    Ok(out)
}

/// A resolved scalar: instance index, value reference, element (FMI 3.0 arrays), type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Slot {
    inst: usize,
    vr: u32,
    /// Element index and element count of `vr` (0 and 1 for a scalar).
    elem: u32,
    count: u32,
    ty: VarType,
}

/// Batched reads (or writes) of several scalars: one FMI call per instance and type, each
/// value reference once (an FMI 3.0 array with all its elements).
#[derive(Debug, Default, Clone)]
struct Batch {
    groups: Vec<Group>,
}

/// The value references of one instance and type in a [`Batch`].
#[derive(Debug, Clone)]
struct Group {
    inst: usize,
    ty: VarType,
    vrs: Vec<u32>,
    /// Element count of each of `vrs`.
    counts: Vec<u32>,
    /// `(position in the caller's values, offset in the transfer buffer)` per scalar.
    pos: Vec<(usize, usize)>,
    /// The transfer buffer for Reals, reused so that an exchange does not allocate.
    reals: Vec<f64>,
    /// Elements in the transfer (the sum of the element counts of `vrs`).
    len: usize,
    /// Writes of arrays of which only some elements are written start from the current
    /// values, read once before the first write.
    primed: bool,
    /// `Some(p)` when the group's Reals are the caller's values `p..p + len` in transfer
    /// order (scalars, each once): the FMI call then reads or writes them in place.
    direct: Option<usize>,
}

impl Batch {
    fn new(slots: &[Slot]) -> Batch {
        let mut groups: Vec<Group> = Vec::new();
        for (p, s) in slots.iter().enumerate() {
            let ty = match s.ty {
                VarType::Enumeration => VarType::Integer,
                t => t,
            };
            let gi = match groups.iter().position(|g| g.inst == s.inst && g.ty == ty) {
                Some(i) => i,
                None => {
                    groups.push(Group {
                        inst: s.inst,
                        ty,
                        vrs: Vec::new(),
                        counts: Vec::new(),
                        pos: Vec::new(),
                        reals: Vec::new(),
                        len: 0,
                        primed: true,
                        direct: None,
                    });
                    groups.len() - 1
                }
            };
            let g = &mut groups[gi];
            // Offset of the value reference in the transfer: found, or appended.
            let mut base = 0;
            let mut found = false;
            for (&vr, &n) in g.vrs.iter().zip(&g.counts) {
                if vr == s.vr {
                    found = true;
                    break;
                }
                base += n as usize;
            }
            if !found {
                g.vrs.push(s.vr);
                g.counts.push(s.count);
                g.len += s.count as usize;
                g.reals.resize(g.len, 0.0);
                g.primed &= s.count == 1;
            }
            g.pos.push((p, base + s.elem as usize));
        }
        for g in &mut groups {
            let p0 = g.pos.first().map_or(0, |&(p, _)| p);
            let in_order = g
                .pos
                .iter()
                .enumerate()
                .all(|(k, &(p, o))| o == k && p == p0 + k);
            g.direct = (g.ty == VarType::Real && g.len == g.pos.len() && in_order).then_some(p0);
        }
        Batch { groups }
    }

    fn read(&mut self, instances: &mut [Instance], out: &mut [f64]) -> Result<()> {
        for g in &mut self.groups {
            let i = &mut instances[g.inst];
            match g.ty {
                VarType::Real => match g.direct {
                    Some(p) => i.get_real_into(&g.vrs, &mut out[p..p + g.len])?,
                    None => {
                        i.get_real_into(&g.vrs, &mut g.reals)?;
                        for &(p, o) in &g.pos {
                            out[p] = g.reals[o];
                        }
                    }
                },
                VarType::Integer => {
                    let v = i.get_integer(&g.vrs)?;
                    for &(p, o) in &g.pos {
                        out[p] = f64::from(v[o]);
                    }
                }
                VarType::Boolean => {
                    let v = i.get_boolean(&g.vrs)?;
                    for &(p, o) in &g.pos {
                        out[p] = if v[o] { 1.0 } else { 0.0 };
                    }
                }
                VarType::String | VarType::Enumeration | VarType::Unsupported(_) => {
                    unreachable!("checked at resolution")
                }
            }
        }
        Ok(())
    }

    fn write(&mut self, instances: &mut [Instance], values: &[f64]) -> Result<()> {
        for g in &mut self.groups {
            let i = &mut instances[g.inst];
            match g.ty {
                VarType::Real => match g.direct {
                    Some(p) => i.set_real(&g.vrs, &values[p..p + g.len])?,
                    None => {
                        if !g.primed {
                            i.get_real_into(&g.vrs, &mut g.reals)?;
                            g.primed = true;
                        }
                        for &(p, o) in &g.pos {
                            g.reals[o] = values[p];
                        }
                        i.set_real(&g.vrs, &g.reals)?
                    }
                },
                VarType::Integer => {
                    let mut v = if g.primed {
                        vec![0; g.len]
                    } else {
                        i.get_integer(&g.vrs)?
                    };
                    for &(p, o) in &g.pos {
                        v[o] = values[p] as i32;
                    }
                    i.set_integer(&g.vrs, &v)?
                }
                VarType::Boolean => {
                    let mut v = if g.primed {
                        vec![false; g.len]
                    } else {
                        i.get_boolean(&g.vrs)?
                    };
                    for &(p, o) in &g.pos {
                        v[o] = values[p] != 0.0;
                    }
                    i.set_boolean(&g.vrs, &v)?
                }
                VarType::String | VarType::Enumeration | VarType::Unsupported(_) => {
                    unreachable!("checked at resolution")
                }
            }
        }
        Ok(())
    }
}

/// Where a recorded value is taken from.
#[derive(Debug, Clone, Copy)]
enum RecordSource {
    /// The step's exchange read (an output without feedthrough).
    Exchange(usize),
    /// A read after the inputs were set.
    Late(usize),
}

/// Whether values of `ty` travel as numbers (recorded, connected).
fn recordable(ty: VarType) -> bool {
    !matches!(ty, VarType::String | VarType::Unsupported(_))
}

/// Saved states of all instances of a [`Simulation`] at one communication point.
#[derive(Debug)]
pub struct SimulationState {
    states: Vec<FmuState>,
    step: usize,
}

/// A set of coupled FMU instances and the fixed-step Jacobi loop driving them.
pub struct Simulation {
    instances: Vec<Instance>,
    config: CosimConfig,
    steps: usize,
    /// Current communication point index (time `start + step * h`).
    k: usize,
    initialized: bool,
    connections: Vec<Connection>,
    starts: Vec<(VarRef, Value)>,
    /// One read per instance and type per step: the connected outputs, then the recorded
    /// outputs without feedthrough (their values before the inputs are set are the values
    /// after).
    exchange_read: Batch,
    exchange_write: Batch,
    exchange_buf: Vec<f64>,
    /// Number of connections (the first values of `exchange_buf`).
    n_connections: usize,
    input_write: Batch,
    input_buf: Vec<f64>,
    record_labels: Vec<String>,
    /// Where each recorded value comes from.
    record_source: Vec<RecordSource>,
    /// The recorded variables that must be read after the inputs are set.
    record_late: Batch,
    record_late_buf: Vec<f64>,
}

impl fmt::Debug for Simulation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Simulation")
            .field("instances", &self.instances)
            .field("connections", &self.connections)
            .field("recorded", &self.record_labels)
            .field("steps", &self.steps)
            .field("k", &self.k)
            .finish()
    }
}

impl Simulation {
    /// Open the FMU files, name the instances (see [`instance_names`]) and set up the
    /// simulation.
    pub fn from_files(files: &[&Path], config: CosimConfig) -> Result<Simulation> {
        let fmus: Vec<Arc<Fmu>> = files.iter().map(|p| Fmu::open(p)).collect::<Result<_>>()?;
        let named: Vec<(&Path, &ModelDescription)> = files
            .iter()
            .zip(&fmus)
            .map(|(p, f)| (*p, f.description()))
            .collect();
        let names = instance_names(&named);
        Simulation::new(names.into_iter().zip(fmus).collect(), config)
    }

    /// Instantiate the FMUs under the given names and resolve start values, connections and
    /// recorded variables (errors name the offending argument).
    pub fn new(fmus: Vec<(String, Arc<Fmu>)>, config: CosimConfig) -> Result<Simulation> {
        let steps = config.steps()?;
        check_instance_names(&fmus)?;
        let models: Vec<(&str, &ModelDescription)> = fmus
            .iter()
            .map(|(n, f)| (n.as_str(), f.description()))
            .collect();
        let resolver = Resolver { models: &models };
        let starts = resolver.start_values(&config.start_values)?;
        let (driven, input_slots) = resolver.table_inputs(config.input.as_ref())?;
        let mut connections = config.connections.clone();
        if config.connect_by_name {
            let by_name = connections_by_name(&models, &config.connections)?;
            connections.extend(by_name.into_iter().filter(|c| !driven.contains(&c.to)));
        }
        if let Some(c) = connections.iter().find(|c| driven.contains(&c.to)) {
            return Err(Error::Config(format!(
                "input {} is driven by the input file and connected by '{c}': give it one source",
                c.to
            )));
        }
        let (from_slots, to_slots) = resolver.connections(&connections)?;
        let (record_labels, record_slots) = resolver.recorded(config.record.as_deref())?;

        let options = InstanceOptions {
            logging_on: config.logging_on,
            sink: config.log_sink.clone(),
        };
        let mut instances = Vec::with_capacity(fmus.len());
        for (name, fmu) in &fmus {
            instances.push(fmu.instantiate(name, options.clone())?);
        }

        let n_connections = from_slots.len();
        let mut read_slots = from_slots;
        let mut late_slots = Vec::new();
        let record_source = record_slots
            .into_iter()
            .map(|s| {
                let v = &models[s.inst].1.variables;
                let early = v.iter().any(|x| {
                    x.value_reference == s.vr
                        && x.index() == s.elem
                        && x.causality == Causality::Output
                        && !x.feedthrough
                });
                if early {
                    read_slots.push(s);
                    RecordSource::Exchange(read_slots.len() - 1)
                } else {
                    late_slots.push(s);
                    RecordSource::Late(late_slots.len() - 1)
                }
            })
            .collect();
        Ok(Simulation {
            instances,
            steps,
            k: 0,
            initialized: false,
            exchange_buf: vec![0.0; read_slots.len()],
            exchange_read: Batch::new(&read_slots),
            exchange_write: Batch::new(&to_slots),
            n_connections,
            input_buf: vec![0.0; input_slots.len()],
            input_write: Batch::new(&input_slots),
            connections,
            starts,
            record_source,
            record_late_buf: vec![0.0; late_slots.len()],
            record_late: Batch::new(&late_slots),
            record_labels,
            config,
        })
    }

    /// The instances, in the order given.
    pub fn instances(&self) -> &[Instance] {
        &self.instances
    }

    /// Mutable access to the instance called `name` (e.g. to set a tunable parameter).
    pub fn instance_mut(&mut self, name: &str) -> Option<&mut Instance> {
        self.instances.iter_mut().find(|i| i.name() == name)
    }

    /// All connections in use (explicit, then by name).
    pub fn connections(&self) -> &[Connection] {
        &self.connections
    }

    /// Labels of the recorded variables (the CSV columns after `time`).
    pub fn recorded(&self) -> &[String] {
        &self.record_labels
    }

    /// Number of communication steps.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Index of the current communication point.
    pub fn step_index(&self) -> usize {
        self.k
    }

    /// Time of the communication point `k` (computed, not accumulated).
    fn time_at(&self, k: usize) -> f64 {
        if k == self.steps {
            self.config.stop_time
        } else {
            self.config.start_time + k as f64 * self.config.step
        }
    }

    /// Current communication time.
    pub fn time(&self) -> f64 {
        self.time_at(self.k)
    }

    /// setupExperiment, start values, enter/exit initialization for every instance, then
    /// the first exchange at the start time. Called by [`Simulation::run`] if needed.
    pub fn initialize(&mut self) -> Result<()> {
        if self.initialized {
            return Ok(());
        }
        let (t0, t1) = (self.config.start_time, self.config.stop_time);
        for inst in &mut self.instances {
            inst.setup_experiment(None, t0, Some(t1))?;
        }
        for (r, value) in &self.starts {
            let i = self
                .instances
                .iter()
                .position(|x| x.name() == r.instance)
                .expect("resolved");
            self.instances[i].set(&r.name, value)?;
        }
        for inst in &mut self.instances {
            inst.enter_initialization_mode()?;
        }
        for inst in &mut self.instances {
            inst.exit_initialization_mode()?;
        }
        self.initialized = true;
        self.k = 0;
        self.exchange()
    }

    /// Read all connected (and early recorded) outputs and set the inputs, those of the
    /// input table too (at the current time).
    fn exchange(&mut self) -> Result<()> {
        self.exchange_read
            .read(&mut self.instances, &mut self.exchange_buf)?;
        self.exchange_write.write(
            &mut self.instances,
            &self.exchange_buf[..self.n_connections],
        )?;
        if let Some(table) = &self.config.input {
            let t = self.time_at(self.k);
            table.values_at(t, &mut self.input_buf);
            self.input_write
                .write(&mut self.instances, &self.input_buf)?;
        }
        Ok(())
    }

    /// Values of the recorded variables at the current time (after the exchange).
    pub fn record_into(&mut self, row: &mut Vec<f64>) -> Result<()> {
        row.resize(self.record_labels.len(), 0.0);
        self.record_late
            .read(&mut self.instances, &mut self.record_late_buf)?;
        for (r, src) in row.iter_mut().zip(&self.record_source) {
            *r = match *src {
                RecordSource::Exchange(p) => self.exchange_buf[p],
                RecordSource::Late(p) => self.record_late_buf[p],
            };
        }
        Ok(())
    }

    /// One communication step: every instance from `t` to `t + h`, then the exchange at
    /// `t + h`. Returns false (doing nothing) at the stop time.
    pub fn step(&mut self) -> Result<bool> {
        self.initialize()?;
        if self.k >= self.steps {
            return Ok(false);
        }
        let t = self.time();
        let h = self.time_at(self.k + 1) - t;
        let h = if (h - self.config.step).abs() <= 1e-9 * self.config.step {
            self.config.step
        } else {
            h
        };
        for inst in &mut self.instances {
            inst.do_step(t, h)?;
        }
        self.k += 1;
        self.exchange()?;
        Ok(true)
    }

    /// Run to the stop time, calling `on_row(t, values)` at every communication point
    /// (the start time included) and `progress` after every step; terminates the
    /// instances at the end.
    pub fn run(
        &mut self,
        on_row: &mut dyn FnMut(f64, &[f64]) -> Result<()>,
        mut progress: Option<&mut dyn FnMut(Progress)>,
    ) -> Result<()> {
        self.initialize()?;
        let mut row = Vec::new();
        loop {
            self.record_into(&mut row)?;
            on_row(self.time(), &row)?;
            if let Some(p) = progress.as_mut() {
                p(Progress {
                    step: self.k,
                    steps: self.steps,
                    time: self.time(),
                });
            }
            if !self.step()? {
                break;
            }
        }
        for inst in &mut self.instances {
            inst.terminate()?;
        }
        Ok(())
    }

    /// Run and keep the results in memory.
    pub fn run_to_results(&mut self) -> Result<Results> {
        let mut res = Results::new(self.record_labels.clone());
        self.run(
            &mut |t, v| {
                res.push(t, v);
                Ok(())
            },
            None,
        )?;
        Ok(res)
    }

    /// Run and write the results as CSV to `w`.
    pub fn run_to_csv(
        &mut self,
        w: impl std::io::Write + Send,
        progress: Option<&mut dyn FnMut(Progress)>,
    ) -> Result<()> {
        // The rows go to a writer thread in blocks: formatting every output of every step
        // (30 numbers per 1/8192 s) costs about half as much as simulating it, and on a
        // second core it overlaps with the simulation. The bytes are those of CsvWriter on
        // one thread.
        let labels = self.record_labels.clone();
        let width = 1 + labels.len();
        let block_len = (BLOCK_VALUES / width).max(1) * width;
        let io_err = |e: std::io::Error| Error::io("cannot write the results", e);
        std::thread::scope(|scope| {
            let (full_tx, full_rx) = std::sync::mpsc::sync_channel::<Vec<f64>>(2);
            let (empty_tx, empty_rx) = std::sync::mpsc::channel::<Vec<f64>>();
            let writer = scope.spawn(move || -> std::io::Result<()> {
                let mut csv = CsvWriter::new(w, &labels)?;
                for mut block in full_rx {
                    for row in block.chunks_exact(width) {
                        csv.write_row(row[0], &row[1..])?;
                    }
                    block.clear();
                    let _ = empty_tx.send(block);
                }
                csv.finish()
            });
            let mut block = Vec::with_capacity(block_len);
            let stopped = || {
                Error::io(
                    "cannot write the results",
                    std::io::Error::other("the writer stopped"),
                )
            };
            let run = self.run(
                &mut |t, v| {
                    block.push(t);
                    block.extend_from_slice(v);
                    if block.len() >= block_len {
                        let next = empty_rx
                            .try_recv()
                            .unwrap_or_else(|_| Vec::with_capacity(block_len));
                        full_tx
                            .send(std::mem::replace(&mut block, next))
                            .map_err(|_| stopped())?;
                    }
                    Ok(())
                },
                progress,
            );
            if !block.is_empty() {
                let _ = full_tx.send(block);
            }
            drop(full_tx);
            let written = writer
                .join()
                .unwrap_or_else(|_| Err(std::io::Error::other("the writer thread panicked")));
            // A write error is the cause when the run stopped because the writer did.
            written.map_err(io_err)?;
            run
        })
    }

    /// Save the state of every instance at the current communication point (all FMUs must
    /// support `canGetAndSetFMUstate`).
    pub fn save_state(&mut self) -> Result<SimulationState> {
        self.initialize()?;
        let states = self
            .instances
            .iter_mut()
            .map(|i| i.get_state())
            .collect::<Result<_>>()?;
        Ok(SimulationState {
            states,
            step: self.k,
        })
    }

    /// Go back (or forward) to a saved state of this simulation (the inputs are part of
    /// the FMU states; the outputs are read again).
    pub fn restore_state(&mut self, state: &SimulationState) -> Result<()> {
        for (i, s) in self.instances.iter_mut().zip(&state.states) {
            i.set_state(s)?;
        }
        self.k = state.step;
        self.exchange_read
            .read(&mut self.instances, &mut self.exchange_buf)
    }

    /// Free a saved state.
    pub fn free_state(&mut self, state: SimulationState) -> Result<()> {
        for (i, s) in self.instances.iter_mut().zip(state.states) {
            i.free_state(s)?;
        }
        Ok(())
    }
}

/// Values per block handed to the CSV writer thread (512 KiB).
const BLOCK_VALUES: usize = 1 << 16;

/// Instance names must be non-empty, free of '.', and unique.
fn check_instance_names(fmus: &[(String, Arc<Fmu>)]) -> Result<()> {
    if fmus.is_empty() {
        return Err(Error::Config("no FMU to simulate".to_string()));
    }
    let mut seen = HashSet::new();
    for (n, _) in fmus {
        if n.is_empty() || n.contains('.') {
            return Err(Error::Config(format!(
                "instance name '{n}': must be non-empty and contain no '.'"
            )));
        }
        if !seen.insert(n.clone()) {
            return Err(Error::Config(format!("instance name '{n}' is used twice")));
        }
    }
    Ok(())
}

impl Resolver<'_> {
    /// The start values, resolved and parsed by their variables' types.
    fn start_values(&self, list: &[StartValue]) -> Result<Vec<(VarRef, Value)>> {
        let mut starts = Vec::new();
        for sv in list {
            let what = format!("start value '{sv}'");
            let (slot, r) = self.resolve(&sv.variable, &what)?;
            let value = Value::parse(slot.ty, &sv.value).ok_or_else(|| {
                Error::Config(format!(
                    "{what}: '{}' is not a {:?} value",
                    sv.value, slot.ty
                ))
            })?;
            starts.push((r, value));
        }

        Ok(starts)
    }

    /// The inputs an input table drives (its columns resolved) and their slots: inputs of a
    /// numeric type, each once.
    fn table_inputs(&self, table: Option<&InputTable>) -> Result<(HashSet<VarRef>, Vec<Slot>)> {
        let mut driven = HashSet::new();
        let mut slots = Vec::new();
        for n in table.iter().flat_map(|t| &t.names) {
            let what = format!("input file column '{n}'");
            let (slot, r) = self.resolve(n, &what)?;
            let v = self.models[slot.inst]
                .1
                .variable(&r.name)
                .expect("resolved");
            if v.causality != Causality::Input {
                return Err(Error::Config(format!("{what}: {r} is not an input")));
            }
            if !recordable(slot.ty) {
                return Err(Error::Config(format!(
                    "{what}: {:?} inputs cannot be driven from a table",
                    slot.ty
                )));
            }
            if !driven.insert(r.clone()) {
                return Err(Error::Config(format!("{what}: {r} has two columns")));
            }
            slots.push(slot);
        }
        Ok((driven, slots))
    }

    /// The source and target slots of `connections` (output -> input, matching types, one
    /// source per input).
    fn connections(&self, connections: &[Connection]) -> Result<(Vec<Slot>, Vec<Slot>)> {
        let models = self.models;
        let mut from_slots = Vec::new();
        let mut to_slots = Vec::new();
        let mut targets: HashMap<VarRef, &Connection> = HashMap::new();
        for c in connections {
            let what = format!("connection '{c}'");
            let from = self.qualified(&c.from, &what)?;
            let to = self.qualified(&c.to, &what)?;
            let (fv, tv) = (
                models[from.inst]
                    .1
                    .variable(&c.from.name)
                    .expect("resolved"),
                models[to.inst].1.variable(&c.to.name).expect("resolved"),
            );
            if fv.causality != Causality::Output {
                return Err(Error::Config(format!(
                    "{what}: {} is not an output",
                    c.from
                )));
            }
            if tv.causality != Causality::Input {
                return Err(Error::Config(format!("{what}: {} is not an input", c.to)));
            }
            if from.inst == to.inst {
                return Err(Error::Config(format!(
                    "{what}: connects an FMU to itself (not supported by this master)"
                )));
            }
            let num = |t: VarType| match t {
                VarType::Enumeration => VarType::Integer,
                t => t,
            };
            if num(from.ty) != num(to.ty) || !recordable(from.ty) {
                return Err(Error::Config(format!(
                    "{what}: cannot connect a {:?} output to a {:?} input",
                    from.ty, to.ty
                )));
            }
            if let Some(prev) = targets.insert(c.to.clone(), c) {
                return Err(Error::Config(format!(
                    "input {} is connected twice: '{prev}' and '{c}'",
                    c.to
                )));
            }
            from_slots.push(from);
            to_slots.push(to);
        }

        Ok((from_slots, to_slots))
    }

    /// The recorded variables (labels and slots): the given list, or every output.
    fn recorded(&self, record: Option<&[String]>) -> Result<(Vec<String>, Vec<Slot>)> {
        let models = self.models;
        Ok(match record {
            Some(list) => {
                let mut v = Vec::new();
                for r in list {
                    let what = format!("recorded variable '{r}'");
                    let (slot, _) = self.resolve(r, &what)?;
                    if !recordable(slot.ty) {
                        return Err(Error::Config(format!(
                            "{what}: {:?} variables cannot be recorded",
                            slot.ty
                        )));
                    }
                    v.push((r.clone(), slot));
                }
                v.into_iter().unzip()
            }
            None => models
                .iter()
                .enumerate()
                .flat_map(|(i, (n, d))| {
                    d.outputs()
                        .filter(|v| recordable(v.var_type))
                        .map(move |v| (format!("{n}.{}", v.name), Slot::of(i, v)))
                })
                .unzip(),
        })
    }
}

/// Name resolution against the models' descriptions.
struct Resolver<'a> {
    models: &'a [(&'a str, &'a ModelDescription)],
}

impl Slot {
    fn of(inst: usize, v: &ScalarVariable) -> Slot {
        Slot {
            inst,
            vr: v.value_reference,
            elem: v.index(),
            count: v.count(),
            ty: v.var_type,
        }
    }
}

impl Resolver<'_> {
    fn slot(&self, inst: usize, name: &str) -> Option<Slot> {
        self.models[inst]
            .1
            .variable(name)
            .map(|v| Slot::of(inst, v))
    }

    fn instance(&self, name: &str) -> Option<usize> {
        self.models.iter().position(|(n, _)| *n == name)
    }

    fn names(&self) -> String {
        self.models
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// `A.x` with `A` an instance name.
    fn qualified(&self, r: &VarRef, what: &str) -> Result<Slot> {
        let inst = self.instance(&r.instance).ok_or_else(|| {
            Error::Config(format!(
                "{what}: no FMU instance {} (instances: {})",
                r.instance,
                self.names()
            ))
        })?;
        self.slot(inst, &r.name).ok_or_else(|| {
            Error::Config(format!("{what}: {} has no variable {}", r.instance, r.name))
        })
    }

    /// `A.x`, or a variable name unique among the models. Returns the slot and the
    /// qualified reference.
    fn resolve(&self, text: &str, what: &str) -> Result<(Slot, VarRef)> {
        if let Some(r) = VarRef::split(text) {
            if let Some(inst) = self.instance(&r.instance) {
                return match self.slot(inst, &r.name) {
                    Some(s) => Ok((s, r)),
                    None => Err(Error::Config(format!(
                        "{what}: {} has no variable {}",
                        r.instance, r.name
                    ))),
                };
            }
        }
        let hits: Vec<(Slot, &str)> = (0..self.models.len())
            .filter_map(|i| self.slot(i, text).map(|s| (s, self.models[i].0)))
            .collect();
        match hits.as_slice() {
            [(s, inst)] => Ok((
                *s,
                VarRef {
                    instance: inst.to_string(),
                    name: text.to_string(),
                },
            )),
            [] => Err(Error::Config(format!(
                "{what}: no FMU has a variable {text} (instances: {})",
                self.names()
            ))),
            many => Err(Error::Config(format!(
                "{what}: {text} is ambiguous ({}): qualify it as INSTANCE.{text}",
                many.iter()
                    .map(|(_, i)| format!("{i}.{text}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(id: &str, vars: &[(&str, &str)]) -> ModelDescription {
        let mut xml = format!(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="g"><CoSimulation modelIdentifier="{id}"/><ModelVariables>"#
        );
        for (k, (name, causality)) in vars.iter().enumerate() {
            let start = if *causality == "input" {
                r#" start="0""#
            } else {
                ""
            };
            xml += &format!(
                r#"<ScalarVariable name="{name}" valueReference="{k}" causality="{causality}"><Real{start}/></ScalarVariable>"#
            );
        }
        xml += "</ModelVariables></fmiModelDescription>";
        ModelDescription::parse(&xml).unwrap()
    }

    #[test]
    fn parse_connections_and_start_values() {
        let c = Connection::parse("A.x->B.p_mic[3]").unwrap();
        assert_eq!(c.from.to_string(), "A.x");
        assert_eq!(c.to.name, "p_mic[3]");
        assert_eq!(c.to_string(), "A.x->B.p_mic[3]");
        for bad in ["A.x-B.y", "x->B.y", "A.x->", ".x->B.y"] {
            let e = Connection::parse(bad).unwrap_err().to_string();
            assert!(e.contains(bad) && e.contains("A.x->B.y"), "{e}");
        }
        let s = StartValue::parse("B.t_on_m6c=4").unwrap();
        assert_eq!((s.variable.as_str(), s.value.as_str()), ("B.t_on_m6c", "4"));
        assert!(StartValue::parse("B.t_on_m6c").is_err());
    }

    #[test]
    fn by_name_matching() {
        let plant = model(
            "Plant",
            &[
                ("v_act[1]", "input"),
                ("p_mic[1]", "output"),
                ("k", "parameter"),
            ],
        );
        let ctrl = model(
            "Ctrl",
            &[
                ("p_mic[1]", "input"),
                ("v_act[1]", "output"),
                ("x", "output"),
            ],
        );
        let models = [("Plant", &plant), ("Ctrl", &ctrl)];
        let c = connections_by_name(&models, &[]).unwrap();
        let s: Vec<String> = c.iter().map(|c| c.to_string()).collect();
        assert_eq!(
            s,
            [
                "Ctrl.v_act[1]->Plant.v_act[1]",
                "Plant.p_mic[1]->Ctrl.p_mic[1]"
            ]
        );
        // An explicit connection to an input replaces the by-name one.
        let explicit = [Connection::parse("Ctrl.x->Plant.v_act[1]").unwrap()];
        let c = connections_by_name(&models, &explicit).unwrap();
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].to_string(), "Plant.p_mic[1]->Ctrl.p_mic[1]");
        // Two candidate sources: an error naming both.
        let other = model("Other", &[("v_act[1]", "output")]);
        let models = [("Plant", &plant), ("Ctrl", &ctrl), ("Other", &other)];
        let e = connections_by_name(&models, &[]).unwrap_err().to_string();
        assert!(
            e.contains("Plant.v_act[1]") && e.contains("Ctrl, Other"),
            "{e}"
        );
    }

    #[test]
    fn names_from_identifiers_or_stems() {
        let a = model("toy", &[]);
        let b = model("other", &[]);
        let n = instance_names(&[(Path::new("/x/A.fmu"), &a), (Path::new("/y/B.fmu"), &b)]);
        assert_eq!(n, ["toy", "other"]);
        let n = instance_names(&[(Path::new("/x/A.fmu"), &a), (Path::new("/y/B.v1.fmu"), &a)]);
        assert_eq!(n, ["A", "B_v1"]);
        let n = instance_names(&[(Path::new("/x/A.fmu"), &a), (Path::new("/y/A.fmu"), &a)]);
        assert_eq!(n, ["A", "A_2"]);
    }

    #[test]
    fn step_and_stop_validation() {
        assert_eq!(
            CosimConfig::new(15.0, 1.220703125e-4).steps().unwrap(),
            122_880
        );
        assert_eq!(CosimConfig::new(1.0, 0.1).steps().unwrap(), 10);
        for (stop, step, needle) in [
            (1.0, 0.0, "step size 0"),
            (1.0, -0.1, "step size -0.1"),
            (1.0, f64::NAN, "step size NaN"),
            (-1.0, 0.1, "stop time -1"),
            (1.05, 0.1, "stop time 1.05"),
        ] {
            let e = CosimConfig::new(stop, step)
                .steps()
                .unwrap_err()
                .to_string();
            assert!(e.contains(needle), "{e}");
        }
    }
}
