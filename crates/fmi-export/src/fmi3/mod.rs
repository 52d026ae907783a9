//! The FMI 3.0 Co-Simulation face: [`export_fmi3!`](crate::export_fmi3) exports all 75
//! functions of `fmi3Functions.h` for a [`CoSimModel`](crate::CoSimModel), backed by [`ffi`];
//! [`description`] writes the FMI 3.0 `modelDescription.xml`.
//!
//! * Types: Real -> Float64, Integer -> Int32, Boolean -> Boolean, String -> String; an array
//!   declaration `[Real; N]` is one Float64 variable with `<Dimension start="N"/>`.
//! * Value references: 0 is the independent variable `time`; declaration `k` (0-based) has
//!   value reference `k + 1`, for all its elements (row-major, as the standard says).
//! * Calling sequence: Instantiated, InitializationMode, StepMode, Terminated; no event mode
//!   (`hasEventMode` false: ExitInitializationMode enters StepMode), no configuration mode,
//!   no intermediate update, no early return. As the standard requires, any call returning
//!   fmi3Error enters Terminated (from where Reset, SetFMUState and the getters work).
//!   A discarded step leaves the instance as it was before the call.
//! * Functions of Model Exchange, Scheduled Execution, clocks, derivatives, dependencies and
//!   event mode are exported and return fmi3Error with a log message.

pub mod description;
mod export;
pub mod ffi;

pub use description::{instantiation_token, model_description, model_description_xml};
pub use rijke_fmi_sys::fmi3 as types;

use crate::core::face::{Face, Op};
use crate::core::machine::{mask, Mask, State};
use crate::core::model::Status;
use crate::core::snapshot::MAGIC_FMI3;
use crate::core::vars::{Layout, VarKind};
use std::ops::Range;

/// `(name, description)` of the layer's log categories in an FMI 3.0 description.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Calling sequence and state changes"),
    ("logStatusWarning", "Messages with status fmi3Warning"),
    ("logStatusDiscard", "Messages with status fmi3Discard"),
    ("logStatusError", "Messages with status fmi3Error"),
    ("logStatusFatal", "Messages with status fmi3Fatal"),
    ("logAll", "Enables all categories"),
];

/// Value reference of the independent variable `time`.
pub const TIME_VR: u32 = 0;

/// The FMI 3.0 rules.
pub struct Fmi3;

/// Every state an instance can be in but Fatal.
const SETTABLE: Mask = {
    use State::*;
    mask(&[Instantiated, InitializationMode, StepComplete, Terminated])
};

impl Face for Fmi3 {
    const STATE_MAGIC: &'static [u8; 8] = MAGIC_FMI3;

    fn state_name(s: State) -> &'static str {
        match s {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepMode",
            State::StepInProgress => "IntermediateUpdateMode",
            State::StepFailed | State::StepCanceled => "StepDiscarded",
            State::Terminated | State::Error => "Terminated",
            State::Fatal => "Fatal",
        }
    }

    fn allowed(op: Op) -> Mask {
        use State::*;
        match op {
            Op::SetDebugLogging | Op::Reset | Op::FmuState | Op::SetFmuState => SETTABLE,
            Op::SetupExperiment => 0,
            Op::EnterInitializationMode => mask(&[Instantiated]),
            Op::ExitInitializationMode => mask(&[InitializationMode]),
            Op::Terminate | Op::DoStep => mask(&[StepComplete]),
            Op::Get => mask(&[Instantiated, InitializationMode, StepComplete, Terminated]),
            Op::Set => mask(&[Instantiated, InitializationMode, StepComplete]),
        }
    }

    fn after_rejection(s: State) -> State {
        if s == State::Fatal {
            s
        } else {
            State::Terminated
        }
    }

    fn after_failure() -> State {
        State::Terminated
    }

    fn after_discard(s: State) -> State {
        s
    }

    fn type_name(kind: VarKind) -> &'static str {
        match kind {
            VarKind::Real => "Float64",
            VarKind::Integer => "Int32",
            VarKind::Boolean => "Boolean",
            VarKind::String => "String",
        }
    }

    fn value_reference_of(layout: &Layout, i: u32) -> u32 {
        layout
            .scalars
            .get(i as usize)
            .map_or(i, |&(d, _)| d as u32 + 1)
    }
}

/// The scalar indices of value reference `vr` (`None`: `time` or unknown).
pub(crate) fn scalars_of(layout: &Layout, vr: u32) -> Option<Range<u32>> {
    let d = (vr as usize).checked_sub(1)?;
    let decl = layout.decls.get(d)?;
    let first = layout.first[d];
    Some(first..first + decl.len())
}

/// The C status of a core status.
pub(crate) fn status(s: Status) -> types::fmi3Status {
    use types::fmi3Status::*;
    match s {
        Status::Ok => fmi3OK,
        Status::Warning => fmi3Warning,
        Status::Discard => fmi3Discard,
        Status::Error => fmi3Error,
        Status::Fatal => fmi3Fatal,
    }
}
