//! The FMI 2.0 Co-Simulation face: [`export_fmi2!`](crate::export_fmi2) exports every FMI 2.0
//! common and Co-Simulation function for a [`CoSimModel`](crate::CoSimModel), backed by
//! [`ffi`]; [`description`] writes `modelDescription.xml` (FMI 2.0 value references are the
//! core's scalar indices: one per scalar, in declaration order, from 0).
//!
//! Calling sequence: the FMI 2.0 CS state machine (Instantiated, InitializationMode,
//! StepComplete, StepFailed, Terminated, Error, Fatal; StepInProgress and StepCanceled are
//! never entered: steps are synchronous). An illegal call or rejected argument returns
//! fmi2Error and leaves the state as it was; a model failure enters Error.

pub mod description;
mod export;
pub mod ffi;

pub use description::{guid, model_description, model_description_xml};
pub use rijke_fmi_sys::fmi2 as types;

use crate::core::face::{Face, Op};
use crate::core::machine::{mask, Mask, State};
use crate::core::model::Status;
use crate::core::snapshot::MAGIC_FMI2;
use crate::core::vars::{Layout, VarKind};

/// `(name, description)` of the layer's log categories in an FMI 2.0 description.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Calling sequence and state changes"),
    ("logStatusWarning", "Messages with status fmi2Warning"),
    ("logStatusDiscard", "Messages with status fmi2Discard"),
    ("logStatusError", "Messages with status fmi2Error"),
    ("logStatusFatal", "Messages with status fmi2Fatal"),
    ("logAll", "Enables all categories"),
];

/// The FMI 2.0 rules.
pub struct Fmi2;

const RESET: Mask = {
    use State::*;
    mask(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
    ])
};

/// States in which the functions without an [`Op`] of their own may be called.
pub mod allowed {
    use crate::core::machine::{mask, Mask, State::*};
    pub const GET_OUTPUT_DERIVATIVES: Mask =
        mask(&[StepComplete, StepFailed, StepCanceled, Terminated]);
    pub const CANCEL_STEP: Mask = mask(&[StepInProgress]);
    pub const GET_STATUS: Mask = mask(&[StepComplete, StepInProgress, StepFailed, Terminated]);
}

impl Face for Fmi2 {
    const STATE_MAGIC: &'static [u8; 8] = MAGIC_FMI2;

    fn state_name(s: State) -> &'static str {
        match s {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::StepInProgress => "StepInProgress",
            State::StepFailed => "StepFailed",
            State::StepCanceled => "StepCanceled",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }

    fn allowed(op: Op) -> Mask {
        use State::*;
        match op {
            Op::SetDebugLogging | Op::Reset | Op::SetFmuState => RESET,
            Op::SetupExperiment | Op::EnterInitializationMode => mask(&[Instantiated]),
            Op::ExitInitializationMode => mask(&[InitializationMode]),
            Op::Terminate => mask(&[StepComplete, StepFailed]),
            Op::Get => mask(&[
                InitializationMode,
                StepComplete,
                StepFailed,
                StepCanceled,
                Terminated,
            ]),
            Op::Set => mask(&[Instantiated, InitializationMode, StepComplete]),
            Op::DoStep => mask(&[StepComplete]),
            Op::FmuState => mask(&[
                Instantiated,
                InitializationMode,
                StepComplete,
                StepFailed,
                StepCanceled,
                Terminated,
            ]),
        }
    }

    fn after_rejection(s: State) -> State {
        s
    }

    fn after_failure() -> State {
        State::Error
    }

    fn after_discard(_: State) -> State {
        State::StepFailed
    }

    fn type_name(kind: VarKind) -> &'static str {
        kind.name()
    }

    fn value_reference_of(_: &Layout, i: u32) -> u32 {
        i
    }
}

/// The C status of a core status.
pub(crate) fn status(s: Status) -> types::fmi2Status {
    use types::fmi2Status::*;
    match s {
        Status::Ok => fmi2OK,
        Status::Warning => fmi2Warning,
        Status::Discard => fmi2Discard,
        Status::Error => fmi2Error,
        Status::Fatal => fmi2Fatal,
    }
}
