//! FMI 2.0 C types (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`) and the importer's function
//! table.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use crate::table::function_table;
use crate::RawStatus;
use std::ffi::{c_char, c_int, c_uint, c_void};

/// Opaque pointer to an FMU instance.
pub type fmi2Component = *mut c_void;
/// Opaque pointer to the master's environment, handed back to the callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// Opaque pointer to a saved FMU state.
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

/// `fmi2TypesPlatform` string returned by `fmi2GetTypesPlatform`.
pub const FMI2_TYPES_PLATFORM: &[u8] = b"default\0";
/// `fmi2Version` string returned by `fmi2GetVersion`.
pub const FMI2_VERSION: &[u8] = b"2.0\0";

/// Return status of every FMI function.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi2Status {
    fmi2OK = 0,
    fmi2Warning = 1,
    fmi2Discard = 2,
    fmi2Error = 3,
    fmi2Fatal = 4,
    fmi2Pending = 5,
}

impl fmi2Status {
    /// Name as in the standard, e.g. `"fmi2Error"`.
    pub fn name(self) -> &'static str {
        match self {
            fmi2Status::fmi2OK => "fmi2OK",
            fmi2Status::fmi2Warning => "fmi2Warning",
            fmi2Status::fmi2Discard => "fmi2Discard",
            fmi2Status::fmi2Error => "fmi2Error",
            fmi2Status::fmi2Fatal => "fmi2Fatal",
            fmi2Status::fmi2Pending => "fmi2Pending",
        }
    }

    /// The status of a raw value (`None`: not a valid `fmi2Status`).
    pub fn from_raw(s: RawStatus) -> Option<fmi2Status> {
        use fmi2Status::*;
        Some(match s {
            0 => fmi2OK,
            1 => fmi2Warning,
            2 => fmi2Discard,
            3 => fmi2Error,
            4 => fmi2Fatal,
            5 => fmi2Pending,
            _ => return None,
        })
    }
}

/// Kind of FMU requested by `fmi2Instantiate`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum fmi2Type {
    fmi2ModelExchange = 0,
    fmi2CoSimulation = 1,
}

/// Argument of the `fmi2Get*Status` functions.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum fmi2StatusKind {
    fmi2DoStepStatus = 0,
    fmi2PendingStatus = 1,
    fmi2LastSuccessfulTime = 2,
    fmi2Terminated = 3,
}

/// The (variadic, printf-like) logger callback.
pub type fmi2CallbackLogger = unsafe extern "C" fn(
    env: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
    ...
);
pub type fmi2CallbackAllocateMemory = unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void;
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(obj: *mut c_void);
pub type fmi2StepFinished = unsafe extern "C" fn(env: fmi2ComponentEnvironment, status: fmi2Status);

/// Callback functions handed to `fmi2Instantiate`. Function pointers are `Option`s so that a
/// NULL pointer from C is representable (and detected) without undefined behaviour.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2CallbackFunctions {
    pub logger: Option<fmi2CallbackLogger>,
    pub allocateMemory: Option<fmi2CallbackAllocateMemory>,
    pub freeMemory: Option<fmi2CallbackFreeMemory>,
    pub stepFinished: Option<fmi2StepFinished>,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// Function types as the importer calls them (statuses read as `int`).
pub mod fns {
    use super::*;
    pub type Instantiate = unsafe extern "C" fn(
        fmi2String,
        c_int,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component;
    pub type FreeInstance = unsafe extern "C" fn(fmi2Component);
    pub type Component = unsafe extern "C" fn(fmi2Component) -> RawStatus;
    pub type StaticString = unsafe extern "C" fn() -> *const c_char;
    pub type SetDebugLogging =
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> RawStatus;
    pub type SetupExperiment =
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, f64, f64, fmi2Boolean, f64) -> RawStatus;
    pub type Get<T> =
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut T) -> RawStatus;
    pub type Set<T> = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const T,
    ) -> RawStatus;
    pub type GetState = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> RawStatus;
    pub type SetState = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> RawStatus;
    pub type StateSize = unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> RawStatus;
    pub type Serialize =
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> RawStatus;
    pub type Deserialize =
        unsafe extern "C" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> RawStatus;
    pub type DirectionalDerivative = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
        *mut fmi2Real,
    ) -> RawStatus;
    pub type InputDerivatives = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *const fmi2Real,
    ) -> RawStatus;
    pub type OutputDerivatives = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *mut fmi2Real,
    ) -> RawStatus;
    pub type DoStep = unsafe extern "C" fn(fmi2Component, f64, f64, fmi2Boolean) -> RawStatus;
    pub type StatusOf<T> = unsafe extern "C" fn(fmi2Component, c_int, *mut T) -> RawStatus;
}

function_table!(
    /// Every FMI 2.0 common and Co-Simulation function (an FMU must export all of them, see
    /// fmi2-notes pitfall 1).
    Functions {
        get_types_platform: "fmi2GetTypesPlatform" => fns::StaticString,
        get_version: "fmi2GetVersion" => fns::StaticString,
        set_debug_logging: "fmi2SetDebugLogging" => fns::SetDebugLogging,
        instantiate: "fmi2Instantiate" => fns::Instantiate,
        free_instance: "fmi2FreeInstance" => fns::FreeInstance,
        setup_experiment: "fmi2SetupExperiment" => fns::SetupExperiment,
        enter_initialization_mode: "fmi2EnterInitializationMode" => fns::Component,
        exit_initialization_mode: "fmi2ExitInitializationMode" => fns::Component,
        terminate: "fmi2Terminate" => fns::Component,
        reset: "fmi2Reset" => fns::Component,
        get_real: "fmi2GetReal" => fns::Get<fmi2Real>,
        get_integer: "fmi2GetInteger" => fns::Get<fmi2Integer>,
        get_boolean: "fmi2GetBoolean" => fns::Get<fmi2Boolean>,
        get_string: "fmi2GetString" => fns::Get<fmi2String>,
        set_real: "fmi2SetReal" => fns::Set<fmi2Real>,
        set_integer: "fmi2SetInteger" => fns::Set<fmi2Integer>,
        set_boolean: "fmi2SetBoolean" => fns::Set<fmi2Boolean>,
        set_string: "fmi2SetString" => fns::Set<fmi2String>,
        get_fmu_state: "fmi2GetFMUstate" => fns::GetState,
        set_fmu_state: "fmi2SetFMUstate" => fns::SetState,
        free_fmu_state: "fmi2FreeFMUstate" => fns::GetState,
        serialized_fmu_state_size: "fmi2SerializedFMUstateSize" => fns::StateSize,
        serialize_fmu_state: "fmi2SerializeFMUstate" => fns::Serialize,
        deserialize_fmu_state: "fmi2DeSerializeFMUstate" => fns::Deserialize,
        get_directional_derivative: "fmi2GetDirectionalDerivative" => fns::DirectionalDerivative,
        set_real_input_derivatives: "fmi2SetRealInputDerivatives" => fns::InputDerivatives,
        get_real_output_derivatives: "fmi2GetRealOutputDerivatives" => fns::OutputDerivatives,
        do_step: "fmi2DoStep" => fns::DoStep,
        cancel_step: "fmi2CancelStep" => fns::Component,
        get_status: "fmi2GetStatus" => fns::StatusOf<c_int>,
        get_real_status: "fmi2GetRealStatus" => fns::StatusOf<fmi2Real>,
        get_integer_status: "fmi2GetIntegerStatus" => fns::StatusOf<fmi2Integer>,
        get_boolean_status: "fmi2GetBooleanStatus" => fns::StatusOf<fmi2Boolean>,
        get_string_status: "fmi2GetStringStatus" => fns::StatusOf<fmi2String>,
    }
);
