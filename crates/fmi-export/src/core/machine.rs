//! The calling-sequence states both faces share, state sets as bit masks, and the rules for
//! which variables may be set in which state.
//!
//! The states are the union of what the faces use: FMI 2.0 calls the stepping state
//! `StepComplete`, FMI 3.0 `StepMode` (each face names the states in its messages); the
//! numeric codes are part of the serialized FMU state and never change.

use super::vars::{Causality, Initial, VarDecl, Variability};

/// Calling-sequence state of an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    Instantiated = 0,
    InitializationMode = 1,
    /// FMI 2.0 StepComplete, FMI 3.0 StepMode.
    StepComplete = 2,
    StepInProgress = 3,
    StepFailed = 4,
    StepCanceled = 5,
    Terminated = 6,
    /// FMI 2.0 only (FMI 3.0 enters Terminated after an error).
    Error = 7,
    Fatal = 8,
}

impl State {
    pub const ALL: [State; 9] = [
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

    /// The state's bit in a [`Mask`].
    pub const fn bit(self) -> Mask {
        1 << (self as u8)
    }

    pub fn from_u8(v: u8) -> Option<State> {
        State::ALL.get(v as usize).copied()
    }
}

/// A set of states (one bit per [`State`]).
pub type Mask = u16;

/// The mask of `states`.
pub const fn mask(states: &[State]) -> Mask {
    let mut r = 0;
    let mut i = 0;
    while i < states.len() {
        r |= states[i].bit();
        i += 1;
    }
    r
}

/// Whether `d` may be set in `state` (the same rules in FMI 2.0 and 3.0): in Instantiated
/// variables with `initial` exact or approx and inputs (which carry a required start value),
/// in InitializationMode `initial = exact` and inputs, while stepping inputs and tunable
/// parameters; constants never.
pub fn settable(d: &VarDecl, state: State) -> bool {
    let var = d.effective_variability();
    if var == Variability::Constant {
        return false;
    }
    let init = d.effective_initial();
    let input = d.causality == Causality::Input;
    match state {
        State::Instantiated => {
            input || matches!(init, Some(Initial::Exact) | Some(Initial::Approx))
        }
        State::InitializationMode => input || init == Some(Initial::Exact),
        State::StepComplete => {
            input || (d.causality == Causality::Parameter && var == Variability::Tunable)
        }
        _ => false,
    }
}

/// Whether setting `d` in `state` is a change of a tunable parameter while stepping (the
/// model is then told, see `CoSimModel::tunable_changed`).
pub fn is_tunable_change(d: &VarDecl, state: State) -> bool {
    state == State::StepComplete
        && d.causality == Causality::Parameter
        && d.effective_variability() == Variability::Tunable
}
