//! The co-simulation loop: several FMUs, start values, output -> input connections, a fixed
//! communication step and Jacobi-type exchange (read all outputs at `t`, set all inputs, step
//! every FMU from `t` to `t + h`), recording chosen variables at every communication point.

mod batch;
mod config;
mod names;
mod resolve;
mod simulation;
#[cfg(test)]
mod tests;

pub use config::{Connection, CosimConfig, Progress, StartValue, VarRef};
pub use names::{connections_by_name, instance_names};
pub use simulation::{Simulation, SimulationState};
