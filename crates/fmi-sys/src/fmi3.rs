//! FMI 3.0 C types (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`, v3.0.2) and the importer's
//! function table with all 75 functions of `fmi3Functions.h`.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use crate::table::function_table;
use crate::RawStatus;
use std::ffi::{c_char, c_void};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
/// C `bool` (one byte). Read through a `u8` by the importer so that a byte other than 0/1
/// from a foreign FMU is not undefined behaviour; the exporter receives it as `u8` too.
pub type fmi3Boolean = bool;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = bool;

pub const fmi3True: fmi3Boolean = true;
pub const fmi3False: fmi3Boolean = false;

/// `fmi3Version` string returned by `fmi3GetVersion`.
pub const FMI3_VERSION: &[u8] = b"3.0\0";

/// Return status of every FMI 3.0 function.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi3Status {
    fmi3OK = 0,
    fmi3Warning = 1,
    fmi3Discard = 2,
    fmi3Error = 3,
    fmi3Fatal = 4,
}

impl fmi3Status {
    /// Name as in the standard, e.g. `"fmi3Error"`.
    pub fn name(self) -> &'static str {
        match self {
            fmi3Status::fmi3OK => "fmi3OK",
            fmi3Status::fmi3Warning => "fmi3Warning",
            fmi3Status::fmi3Discard => "fmi3Discard",
            fmi3Status::fmi3Error => "fmi3Error",
            fmi3Status::fmi3Fatal => "fmi3Fatal",
        }
    }

    /// The status of a raw value (`None`: not a valid `fmi3Status`).
    pub fn from_raw(s: RawStatus) -> Option<fmi3Status> {
        use fmi3Status::*;
        Some(match s {
            0 => fmi3OK,
            1 => fmi3Warning,
            2 => fmi3Discard,
            3 => fmi3Error,
            4 => fmi3Fatal,
            _ => return None,
        })
    }
}

#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum fmi3DependencyKind {
    fmi3Independent,
    fmi3Constant,
    fmi3Fixed,
    fmi3Tunable,
    fmi3Discrete,
    fmi3Dependent,
}

#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum fmi3IntervalQualifier {
    fmi3IntervalNotYetKnown,
    fmi3IntervalUnchanged,
    fmi3IntervalChanged,
}

/// `logMessage` (not variadic in FMI 3.0). The status arrives as a C enum (`int`).
pub type fmi3LogMessageCallback = unsafe extern "C" fn(
    env: fmi3InstanceEnvironment,
    status: RawStatus,
    category: fmi3String,
    message: fmi3String,
);
pub type fmi3ClockUpdateCallback = unsafe extern "C" fn(env: fmi3InstanceEnvironment);
pub type fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
    env: fmi3InstanceEnvironment,
    intermediate_update_time: fmi3Float64,
    intermediate_variable_set_requested: fmi3Boolean,
    intermediate_variable_get_allowed: fmi3Boolean,
    intermediate_step_finished: fmi3Boolean,
    can_return_early: fmi3Boolean,
    early_return_requested: *mut fmi3Boolean,
    early_return_time: *mut fmi3Float64,
);
pub type fmi3LockPreemptionCallback = unsafe extern "C" fn();
pub type fmi3UnlockPreemptionCallback = unsafe extern "C" fn();

/// Function types as the importer calls them (statuses read as `int`; C `bool` arguments
/// written as `bool`, C `bool` results read as `u8`).
pub mod fns {
    use super::*;
    type I = fmi3Instance;
    type Vr = *const fmi3ValueReference;
    pub type GetVersion = unsafe extern "C" fn() -> *const c_char;
    pub type SetDebugLogging = unsafe extern "C" fn(I, bool, usize, *const fmi3String) -> RawStatus;
    pub type InstantiateModelExchange = unsafe extern "C" fn(
        fmi3String,
        fmi3String,
        fmi3String,
        bool,
        bool,
        fmi3InstanceEnvironment,
        Option<fmi3LogMessageCallback>,
    ) -> I;
    pub type InstantiateCoSimulation = unsafe extern "C" fn(
        fmi3String,
        fmi3String,
        fmi3String,
        bool,
        bool,
        bool,
        bool,
        Vr,
        usize,
        fmi3InstanceEnvironment,
        Option<fmi3LogMessageCallback>,
        Option<fmi3IntermediateUpdateCallback>,
    ) -> I;
    pub type InstantiateScheduledExecution = unsafe extern "C" fn(
        fmi3String,
        fmi3String,
        fmi3String,
        bool,
        bool,
        fmi3InstanceEnvironment,
        Option<fmi3LogMessageCallback>,
        Option<fmi3ClockUpdateCallback>,
        Option<fmi3LockPreemptionCallback>,
        Option<fmi3UnlockPreemptionCallback>,
    ) -> I;
    pub type FreeInstance = unsafe extern "C" fn(I);
    pub type Instance = unsafe extern "C" fn(I) -> RawStatus;
    pub type EnterInitializationMode =
        unsafe extern "C" fn(I, bool, fmi3Float64, fmi3Float64, bool, fmi3Float64) -> RawStatus;
    pub type Get<T> = unsafe extern "C" fn(I, Vr, usize, *mut T, usize) -> RawStatus;
    pub type Set<T> = unsafe extern "C" fn(I, Vr, usize, *const T, usize) -> RawStatus;
    pub type GetBinary =
        unsafe extern "C" fn(I, Vr, usize, *mut usize, *mut fmi3Binary, usize) -> RawStatus;
    pub type SetBinary =
        unsafe extern "C" fn(I, Vr, usize, *const usize, *const fmi3Binary, usize) -> RawStatus;
    pub type GetClock = unsafe extern "C" fn(I, Vr, usize, *mut u8) -> RawStatus;
    pub type SetClock = unsafe extern "C" fn(I, Vr, usize, *const bool) -> RawStatus;
    pub type GetNumberOfVariableDependencies =
        unsafe extern "C" fn(I, fmi3ValueReference, *mut usize) -> RawStatus;
    pub type GetVariableDependencies = unsafe extern "C" fn(
        I,
        fmi3ValueReference,
        *mut usize,
        *mut fmi3ValueReference,
        *mut usize,
        *mut fmi3DependencyKind,
        usize,
    ) -> RawStatus;
    pub type GetState = unsafe extern "C" fn(I, *mut fmi3FMUState) -> RawStatus;
    pub type SetState = unsafe extern "C" fn(I, fmi3FMUState) -> RawStatus;
    pub type StateSize = unsafe extern "C" fn(I, fmi3FMUState, *mut usize) -> RawStatus;
    pub type Serialize = unsafe extern "C" fn(I, fmi3FMUState, *mut fmi3Byte, usize) -> RawStatus;
    pub type Deserialize =
        unsafe extern "C" fn(I, *const fmi3Byte, usize, *mut fmi3FMUState) -> RawStatus;
    pub type Derivative = unsafe extern "C" fn(
        I,
        Vr,
        usize,
        Vr,
        usize,
        *const fmi3Float64,
        usize,
        *mut fmi3Float64,
        usize,
    ) -> RawStatus;
    pub type GetIntervalDecimal = unsafe extern "C" fn(
        I,
        Vr,
        usize,
        *mut fmi3Float64,
        *mut fmi3IntervalQualifier,
    ) -> RawStatus;
    pub type GetIntervalFraction = unsafe extern "C" fn(
        I,
        Vr,
        usize,
        *mut fmi3UInt64,
        *mut fmi3UInt64,
        *mut fmi3IntervalQualifier,
    ) -> RawStatus;
    pub type GetShiftDecimal = unsafe extern "C" fn(I, Vr, usize, *mut fmi3Float64) -> RawStatus;
    pub type GetShiftFraction =
        unsafe extern "C" fn(I, Vr, usize, *mut fmi3UInt64, *mut fmi3UInt64) -> RawStatus;
    pub type SetIntervalDecimal =
        unsafe extern "C" fn(I, Vr, usize, *const fmi3Float64) -> RawStatus;
    pub type SetIntervalFraction =
        unsafe extern "C" fn(I, Vr, usize, *const fmi3UInt64, *const fmi3UInt64) -> RawStatus;
    pub type UpdateDiscreteStates = unsafe extern "C" fn(
        I,
        *mut u8,
        *mut u8,
        *mut u8,
        *mut u8,
        *mut u8,
        *mut fmi3Float64,
    ) -> RawStatus;
    pub type CompletedIntegratorStep = unsafe extern "C" fn(I, bool, *mut u8, *mut u8) -> RawStatus;
    pub type SetTime = unsafe extern "C" fn(I, fmi3Float64) -> RawStatus;
    pub type SetContinuousStates = unsafe extern "C" fn(I, *const fmi3Float64, usize) -> RawStatus;
    pub type GetFloats = unsafe extern "C" fn(I, *mut fmi3Float64, usize) -> RawStatus;
    pub type GetCount = unsafe extern "C" fn(I, *mut usize) -> RawStatus;
    pub type GetOutputDerivatives =
        unsafe extern "C" fn(I, Vr, usize, *const fmi3Int32, *mut fmi3Float64, usize) -> RawStatus;
    pub type DoStep = unsafe extern "C" fn(
        I,
        fmi3Float64,
        fmi3Float64,
        bool,
        *mut u8,
        *mut u8,
        *mut u8,
        *mut fmi3Float64,
    ) -> RawStatus;
    pub type ActivateModelPartition =
        unsafe extern "C" fn(I, fmi3ValueReference, fmi3Float64) -> RawStatus;
}

function_table!(
    /// All 75 functions of `fmi3Functions.h` (FMI 3.0 requires every FMU to export all of
    /// them; unsupported ones return fmi3Error).
    Functions {
        get_version: "fmi3GetVersion" => fns::GetVersion,
        set_debug_logging: "fmi3SetDebugLogging" => fns::SetDebugLogging,
        instantiate_model_exchange: "fmi3InstantiateModelExchange" => fns::InstantiateModelExchange,
        instantiate_co_simulation: "fmi3InstantiateCoSimulation" => fns::InstantiateCoSimulation,
        instantiate_scheduled_execution: "fmi3InstantiateScheduledExecution" => fns::InstantiateScheduledExecution,
        free_instance: "fmi3FreeInstance" => fns::FreeInstance,
        enter_initialization_mode: "fmi3EnterInitializationMode" => fns::EnterInitializationMode,
        exit_initialization_mode: "fmi3ExitInitializationMode" => fns::Instance,
        enter_event_mode: "fmi3EnterEventMode" => fns::Instance,
        terminate: "fmi3Terminate" => fns::Instance,
        reset: "fmi3Reset" => fns::Instance,
        get_float32: "fmi3GetFloat32" => fns::Get<fmi3Float32>,
        get_float64: "fmi3GetFloat64" => fns::Get<fmi3Float64>,
        get_int8: "fmi3GetInt8" => fns::Get<fmi3Int8>,
        get_uint8: "fmi3GetUInt8" => fns::Get<fmi3UInt8>,
        get_int16: "fmi3GetInt16" => fns::Get<fmi3Int16>,
        get_uint16: "fmi3GetUInt16" => fns::Get<fmi3UInt16>,
        get_int32: "fmi3GetInt32" => fns::Get<fmi3Int32>,
        get_uint32: "fmi3GetUInt32" => fns::Get<fmi3UInt32>,
        get_int64: "fmi3GetInt64" => fns::Get<fmi3Int64>,
        get_uint64: "fmi3GetUInt64" => fns::Get<fmi3UInt64>,
        get_boolean: "fmi3GetBoolean" => fns::Get<u8>,
        get_string: "fmi3GetString" => fns::Get<fmi3String>,
        get_binary: "fmi3GetBinary" => fns::GetBinary,
        get_clock: "fmi3GetClock" => fns::GetClock,
        set_float32: "fmi3SetFloat32" => fns::Set<fmi3Float32>,
        set_float64: "fmi3SetFloat64" => fns::Set<fmi3Float64>,
        set_int8: "fmi3SetInt8" => fns::Set<fmi3Int8>,
        set_uint8: "fmi3SetUInt8" => fns::Set<fmi3UInt8>,
        set_int16: "fmi3SetInt16" => fns::Set<fmi3Int16>,
        set_uint16: "fmi3SetUInt16" => fns::Set<fmi3UInt16>,
        set_int32: "fmi3SetInt32" => fns::Set<fmi3Int32>,
        set_uint32: "fmi3SetUInt32" => fns::Set<fmi3UInt32>,
        set_int64: "fmi3SetInt64" => fns::Set<fmi3Int64>,
        set_uint64: "fmi3SetUInt64" => fns::Set<fmi3UInt64>,
        set_boolean: "fmi3SetBoolean" => fns::Set<bool>,
        set_string: "fmi3SetString" => fns::Set<fmi3String>,
        set_binary: "fmi3SetBinary" => fns::SetBinary,
        set_clock: "fmi3SetClock" => fns::SetClock,
        get_number_of_variable_dependencies: "fmi3GetNumberOfVariableDependencies" => fns::GetNumberOfVariableDependencies,
        get_variable_dependencies: "fmi3GetVariableDependencies" => fns::GetVariableDependencies,
        get_fmu_state: "fmi3GetFMUState" => fns::GetState,
        set_fmu_state: "fmi3SetFMUState" => fns::SetState,
        free_fmu_state: "fmi3FreeFMUState" => fns::GetState,
        serialized_fmu_state_size: "fmi3SerializedFMUStateSize" => fns::StateSize,
        serialize_fmu_state: "fmi3SerializeFMUState" => fns::Serialize,
        deserialize_fmu_state: "fmi3DeserializeFMUState" => fns::Deserialize,
        get_directional_derivative: "fmi3GetDirectionalDerivative" => fns::Derivative,
        get_adjoint_derivative: "fmi3GetAdjointDerivative" => fns::Derivative,
        enter_configuration_mode: "fmi3EnterConfigurationMode" => fns::Instance,
        exit_configuration_mode: "fmi3ExitConfigurationMode" => fns::Instance,
        get_interval_decimal: "fmi3GetIntervalDecimal" => fns::GetIntervalDecimal,
        get_interval_fraction: "fmi3GetIntervalFraction" => fns::GetIntervalFraction,
        get_shift_decimal: "fmi3GetShiftDecimal" => fns::GetShiftDecimal,
        get_shift_fraction: "fmi3GetShiftFraction" => fns::GetShiftFraction,
        set_interval_decimal: "fmi3SetIntervalDecimal" => fns::SetIntervalDecimal,
        set_interval_fraction: "fmi3SetIntervalFraction" => fns::SetIntervalFraction,
        set_shift_decimal: "fmi3SetShiftDecimal" => fns::SetIntervalDecimal,
        set_shift_fraction: "fmi3SetShiftFraction" => fns::SetIntervalFraction,
        evaluate_discrete_states: "fmi3EvaluateDiscreteStates" => fns::Instance,
        update_discrete_states: "fmi3UpdateDiscreteStates" => fns::UpdateDiscreteStates,
        enter_continuous_time_mode: "fmi3EnterContinuousTimeMode" => fns::Instance,
        completed_integrator_step: "fmi3CompletedIntegratorStep" => fns::CompletedIntegratorStep,
        set_time: "fmi3SetTime" => fns::SetTime,
        set_continuous_states: "fmi3SetContinuousStates" => fns::SetContinuousStates,
        get_continuous_state_derivatives: "fmi3GetContinuousStateDerivatives" => fns::GetFloats,
        get_event_indicators: "fmi3GetEventIndicators" => fns::GetFloats,
        get_continuous_states: "fmi3GetContinuousStates" => fns::GetFloats,
        get_nominals_of_continuous_states: "fmi3GetNominalsOfContinuousStates" => fns::GetFloats,
        get_number_of_event_indicators: "fmi3GetNumberOfEventIndicators" => fns::GetCount,
        get_number_of_continuous_states: "fmi3GetNumberOfContinuousStates" => fns::GetCount,
        enter_step_mode: "fmi3EnterStepMode" => fns::Instance,
        get_output_derivatives: "fmi3GetOutputDerivatives" => fns::GetOutputDerivatives,
        do_step: "fmi3DoStep" => fns::DoStep,
        activate_model_partition: "fmi3ActivateModelPartition" => fns::ActivateModelPartition,
    }
);

#[cfg(test)]
mod tests {
    #[test]
    fn table_lists_the_75_functions_of_the_header() {
        assert_eq!(super::Functions::SYMBOLS.len(), 75);
        assert_eq!(super::super::fmi2::Functions::SYMBOLS.len(), 34);
    }
}
