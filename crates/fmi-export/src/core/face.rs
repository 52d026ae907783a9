//! What distinguishes one FMI version's face from another inside the shared instance logic:
//! state names, the states each operation is allowed in, where an error leads, type names
//! and how value references map onto scalar indices.

use super::machine::{Mask, State};
use super::vars::{Layout, VarKind};

/// The operations whose calling-sequence rules differ between the versions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    SetDebugLogging,
    /// FMI 2.0 SetupExperiment (FMI 3.0 passes the experiment to EnterInitializationMode).
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    Set,
    DoStep,
    /// GetFMUstate, SerializedFMUstateSize, SerializeFMUstate, DeSerializeFMUstate.
    FmuState,
    /// SetFMUstate, FreeFMUstate (also after an error).
    SetFmuState,
}

/// One FMI version's rules (implemented by `fmi2::Fmi2` and `fmi3::Fmi3`).
pub trait Face: 'static {
    /// Magic of this face's serialized FMU states.
    const STATE_MAGIC: &'static [u8; 8];
    /// The state as this version's standard names it.
    fn state_name(s: State) -> &'static str;
    /// The states in which `op` may be called.
    fn allowed(op: Op) -> Mask;
    /// The state after a call rejected with Error (illegal in this state, bad arguments):
    /// FMI 2.0 keeps the state, FMI 3.0 enters Terminated.
    fn after_rejection(s: State) -> State;
    /// The state after the model itself failed.
    fn after_failure() -> State;
    /// The state after a discarded step.
    fn after_discard(s: State) -> State;
    /// The type name of `kind` (`Real` / `Float64`).
    fn type_name(kind: VarKind) -> &'static str;
    /// The value reference a message names for scalar index `i`.
    fn value_reference_of(layout: &Layout, i: u32) -> u32;
}
