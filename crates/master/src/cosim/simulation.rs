//! The simulation: instances, the fixed-step Jacobi loop, recording, saved states.

use super::batch::Batch;
use super::config::{Connection, CosimConfig, Progress, VarRef};
use super::names::{check_instance_names, connections_by_name, instance_names};
use super::resolve::Resolver;
use crate::description::{Causality, ModelDescription, Value};
use crate::error::{Error, Result};
use crate::instance::{FmuState, Instance, InstanceOptions};
use crate::results::{CsvWriter, Results};
use crate::Fmu;
use std::fmt;
use std::path::Path;
use std::sync::Arc;

/// Where a recorded value is taken from.
#[derive(Debug, Clone, Copy)]
enum RecordSource {
    /// The step's exchange read (an output without feedthrough).
    Exchange(usize),
    /// A read after the inputs were set.
    Late(usize),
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
