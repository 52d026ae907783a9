//! The `export_fmi3!` macro: thin `#[no_mangle]` C wrappers around [`crate::fmi3::ffi`].

/// Export all 75 FMI 3.0 functions for the model type `$model` (which implements
/// [`CoSimModel`](crate::CoSimModel)). Use once, in a `cdylib` crate, beside
/// [`export_fmi2!`](crate::export_fmi2) if the binary serves both versions:
///
/// ```ignore
/// rijke_fmi_export::export_fmi3!(MyModel);
/// ```
///
/// Supported functions forward to [`crate::fmi3::ffi`]; the others (Model Exchange,
/// Scheduled Execution, event and configuration mode, clocks, derivatives, dependencies)
/// return fmi3Error with a log message.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        mod __rijke_fmi3_exports {
            #[allow(unused_imports)]
            use super::*;
            use ::std::ffi::c_char;
            use $crate::fmi3::ffi;
            use $crate::fmi3::types::*;
            type M = $model;
            type I = fmi3Instance;
            type Vr = *const fmi3ValueReference;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                ffi::get_version()
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: I,
                logging_on: u8,
                n_categories: usize,
                categories: *const fmi3String,
            ) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe { ffi::set_debug_logging::<M>(c, logging_on, n_categories, categories) }
            }

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3InstantiateModelExchange(
                _instance_name: fmi3String,
                _instantiation_token: fmi3String,
                _resource_path: fmi3String,
                _visible: u8,
                _logging_on: u8,
                instance_environment: fmi3InstanceEnvironment,
                log_message: Option<fmi3LogMessageCallback>,
            ) -> I {
                ffi::instantiate_other(
                    "fmi3InstantiateModelExchange",
                    instance_environment,
                    log_message,
                )
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instance_name: fmi3String,
                instantiation_token: fmi3String,
                resource_path: fmi3String,
                visible: u8,
                logging_on: u8,
                event_mode_used: u8,
                early_return_allowed: u8,
                required_intermediate_variables: Vr,
                n_required_intermediate_variables: usize,
                instance_environment: fmi3InstanceEnvironment,
                log_message: Option<fmi3LogMessageCallback>,
                intermediate_update: Option<fmi3IntermediateUpdateCallback>,
            ) -> I {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe {
                    ffi::instantiate_co_simulation::<M>(
                        instance_name,
                        instantiation_token,
                        resource_path,
                        visible,
                        logging_on,
                        event_mode_used,
                        early_return_allowed,
                        required_intermediate_variables,
                        n_required_intermediate_variables,
                        instance_environment,
                        log_message,
                        intermediate_update,
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3InstantiateScheduledExecution(
                _instance_name: fmi3String,
                _instantiation_token: fmi3String,
                _resource_path: fmi3String,
                _visible: u8,
                _logging_on: u8,
                instance_environment: fmi3InstanceEnvironment,
                log_message: Option<fmi3LogMessageCallback>,
                _clock_update: Option<fmi3ClockUpdateCallback>,
                _lock_preemption: Option<fmi3LockPreemptionCallback>,
                _unlock_preemption: Option<fmi3UnlockPreemptionCallback>,
            ) -> I {
                ffi::instantiate_other(
                    "fmi3InstantiateScheduledExecution",
                    instance_environment,
                    log_message,
                )
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(c: I) {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe { ffi::free_instance::<M>(c) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: I,
                tolerance_defined: u8,
                tolerance: fmi3Float64,
                start_time: fmi3Float64,
                stop_time_defined: u8,
                stop_time: fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe {
                    ffi::enter_initialization_mode::<M>(
                        c,
                        tolerance_defined,
                        tolerance,
                        start_time,
                        stop_time_defined,
                        stop_time,
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: I) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe { ffi::exit_initialization_mode::<M>(c) }
            }

            $crate::__rijke_fmi3_unsupported!(fmi3EnterEventMode(), None, "hasEventMode=\"false\"");

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Terminate(c: I) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe { ffi::terminate::<M>(c) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Reset(c: I) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe { ffi::reset::<M>(c) }
            }

            $crate::__rijke_fmi3_get_set!(fmi3GetFloat32, get_float32, fmi3SetFloat32, set_float32, fmi3Float32, fmi3Float32);
            $crate::__rijke_fmi3_get_set!(fmi3GetFloat64, get_float64, fmi3SetFloat64, set_float64, fmi3Float64, fmi3Float64);
            $crate::__rijke_fmi3_get_set!(fmi3GetInt8, get_int8, fmi3SetInt8, set_int8, fmi3Int8, fmi3Int8);
            $crate::__rijke_fmi3_get_set!(fmi3GetUInt8, get_uint8, fmi3SetUInt8, set_uint8, fmi3UInt8, fmi3UInt8);
            $crate::__rijke_fmi3_get_set!(fmi3GetInt16, get_int16, fmi3SetInt16, set_int16, fmi3Int16, fmi3Int16);
            $crate::__rijke_fmi3_get_set!(fmi3GetUInt16, get_uint16, fmi3SetUInt16, set_uint16, fmi3UInt16, fmi3UInt16);
            $crate::__rijke_fmi3_get_set!(fmi3GetInt32, get_int32, fmi3SetInt32, set_int32, fmi3Int32, fmi3Int32);
            $crate::__rijke_fmi3_get_set!(fmi3GetUInt32, get_uint32, fmi3SetUInt32, set_uint32, fmi3UInt32, fmi3UInt32);
            $crate::__rijke_fmi3_get_set!(fmi3GetInt64, get_int64, fmi3SetInt64, set_int64, fmi3Int64, fmi3Int64);
            $crate::__rijke_fmi3_get_set!(fmi3GetUInt64, get_uint64, fmi3SetUInt64, set_uint64, fmi3UInt64, fmi3UInt64);
            $crate::__rijke_fmi3_get_set!(fmi3GetBoolean, get_boolean, fmi3SetBoolean, set_boolean, u8, u8);
            $crate::__rijke_fmi3_get_set!(fmi3GetString, get_string, fmi3SetString, set_string, fmi3String, fmi3String);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: I,
                vr: Vr,
                n_vr: usize,
                value_sizes: *mut usize,
                values: *mut fmi3Binary,
                n_values: usize,
            ) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe { ffi::get_binary::<M>(c, vr, n_vr, value_sizes, values, n_values) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: I,
                vr: Vr,
                n_vr: usize,
                value_sizes: *const usize,
                values: *const fmi3Binary,
                n_values: usize,
            ) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe { ffi::set_binary::<M>(c, vr, n_vr, value_sizes, values, n_values) }
            }

            $crate::__rijke_fmi3_unsupported!(fmi3GetClock(vr: Vr, n_vr: usize, values: *mut u8), None, "no clocks");
            $crate::__rijke_fmi3_unsupported!(fmi3SetClock(vr: Vr, n_vr: usize, values: *const u8), None, "no clocks");
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetNumberOfVariableDependencies(vr: fmi3ValueReference, n: *mut usize),
                None,
                "the dependencies are in the model description's ModelStructure"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetVariableDependencies(
                    dependent: fmi3ValueReference,
                    element_indices_of_dependent: *mut usize,
                    independents: *mut fmi3ValueReference,
                    element_indices_of_independents: *mut usize,
                    dependency_kinds: *mut fmi3DependencyKind,
                    n_dependencies: usize
                ),
                None,
                "the dependencies are in the model description's ModelStructure"
            );

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFMUState(c: I, state: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe { ffi::get_fmu_state::<M>(c, state) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFMUState(c: I, state: fmi3FMUState) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe { ffi::set_fmu_state::<M>(c, state) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: I, state: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe { ffi::free_fmu_state::<M>(c, state) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: I,
                state: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe { ffi::serialized_fmu_state_size::<M>(c, state, size) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: I,
                state: fmi3FMUState,
                data: *mut fmi3Byte,
                size: usize,
            ) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe { ffi::serialize_fmu_state::<M>(c, state, data, size) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: I,
                data: *const fmi3Byte,
                size: usize,
                state: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe { ffi::deserialize_fmu_state::<M>(c, data, size, state) }
            }

            $crate::__rijke_fmi3_unsupported!(
                fmi3GetDirectionalDerivative(
                    unknowns: Vr,
                    n_unknowns: usize,
                    knowns: Vr,
                    n_knowns: usize,
                    seed: *const fmi3Float64,
                    n_seed: usize,
                    sensitivity: *mut fmi3Float64,
                    n_sensitivity: usize
                ),
                None,
                "providesDirectionalDerivatives=\"false\""
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetAdjointDerivative(
                    unknowns: Vr,
                    n_unknowns: usize,
                    knowns: Vr,
                    n_knowns: usize,
                    seed: *const fmi3Float64,
                    n_seed: usize,
                    sensitivity: *mut fmi3Float64,
                    n_sensitivity: usize
                ),
                None,
                "providesAdjointDerivatives=\"false\""
            );
            $crate::__rijke_fmi3_unsupported!(fmi3EnterConfigurationMode(), None, "no structural parameters");
            $crate::__rijke_fmi3_unsupported!(fmi3ExitConfigurationMode(), None, "no structural parameters");
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetIntervalDecimal(
                    vr: Vr,
                    n_vr: usize,
                    intervals: *mut fmi3Float64,
                    qualifiers: *mut fmi3IntervalQualifier
                ),
                None,
                "no clocks"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetIntervalFraction(
                    vr: Vr,
                    n_vr: usize,
                    counters: *mut fmi3UInt64,
                    resolutions: *mut fmi3UInt64,
                    qualifiers: *mut fmi3IntervalQualifier
                ),
                None,
                "no clocks"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetShiftDecimal(vr: Vr, n_vr: usize, shifts: *mut fmi3Float64),
                None,
                "no clocks"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetShiftFraction(
                    vr: Vr,
                    n_vr: usize,
                    counters: *mut fmi3UInt64,
                    resolutions: *mut fmi3UInt64
                ),
                None,
                "no clocks"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3SetIntervalDecimal(vr: Vr, n_vr: usize, intervals: *const fmi3Float64),
                None,
                "no clocks"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3SetIntervalFraction(
                    vr: Vr,
                    n_vr: usize,
                    counters: *const fmi3UInt64,
                    resolutions: *const fmi3UInt64
                ),
                None,
                "no clocks"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3SetShiftDecimal(vr: Vr, n_vr: usize, shifts: *const fmi3Float64),
                None,
                "no clocks"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3SetShiftFraction(
                    vr: Vr,
                    n_vr: usize,
                    counters: *const fmi3UInt64,
                    resolutions: *const fmi3UInt64
                ),
                None,
                "no clocks"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3EvaluateDiscreteStates(),
                None,
                "providesEvaluateDiscreteStates=\"false\""
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3UpdateDiscreteStates(
                    discrete_states_need_update: *mut u8,
                    terminate_simulation: *mut u8,
                    nominals_changed: *mut u8,
                    values_changed: *mut u8,
                    next_event_time_defined: *mut u8,
                    next_event_time: *mut fmi3Float64
                ),
                None,
                "no event mode (hasEventMode=\"false\")"
            );
            $crate::__rijke_fmi3_unsupported!(fmi3EnterContinuousTimeMode(), None, "Co-Simulation only");
            $crate::__rijke_fmi3_unsupported!(
                fmi3CompletedIntegratorStep(
                    no_set_prior: u8,
                    enter_event_mode: *mut u8,
                    terminate_simulation: *mut u8
                ),
                None,
                "Co-Simulation only"
            );
            $crate::__rijke_fmi3_unsupported!(fmi3SetTime(time: fmi3Float64), None, "Co-Simulation only");
            $crate::__rijke_fmi3_unsupported!(
                fmi3SetContinuousStates(x: *const fmi3Float64, n: usize),
                None,
                "Co-Simulation only"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetContinuousStateDerivatives(dx: *mut fmi3Float64, n: usize),
                None,
                "Co-Simulation only"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetEventIndicators(z: *mut fmi3Float64, n: usize),
                None,
                "Co-Simulation only"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetContinuousStates(x: *mut fmi3Float64, n: usize),
                None,
                "Co-Simulation only"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetNominalsOfContinuousStates(x: *mut fmi3Float64, n: usize),
                None,
                "Co-Simulation only"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetNumberOfEventIndicators(n: *mut usize),
                None,
                "Co-Simulation only"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetNumberOfContinuousStates(n: *mut usize),
                None,
                "Co-Simulation only"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3EnterStepMode(),
                None,
                "no event mode: ExitInitializationMode enters Step Mode"
            );
            $crate::__rijke_fmi3_unsupported!(
                fmi3GetOutputDerivatives(
                    vr: Vr,
                    n_vr: usize,
                    orders: *const fmi3Int32,
                    values: *mut fmi3Float64,
                    n_values: usize
                ),
                None,
                "maxOutputDerivativeOrder=\"0\""
            );

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                c: I,
                current_communication_point: fmi3Float64,
                communication_step_size: fmi3Float64,
                no_set_fmu_state_prior_to_current_point: u8,
                event_handling_needed: *mut u8,
                terminate_simulation: *mut u8,
                early_return: *mut u8,
                last_successful_time: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
                unsafe {
                    ffi::do_step::<M>(
                        c,
                        current_communication_point,
                        communication_step_size,
                        no_set_fmu_state_prior_to_current_point,
                        event_handling_needed,
                        terminate_simulation,
                        early_return,
                        last_successful_time,
                    )
                }
            }

            $crate::__rijke_fmi3_unsupported!(
                fmi3ActivateModelPartition(clock: fmi3ValueReference, time: fmi3Float64),
                None,
                "Scheduled Execution only"
            );
        }
    };
}

/// An exported function without support: the state check of an operation, then fmi3Error
/// with the reason (used by [`export_fmi3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __rijke_fmi3_unsupported {
    ($name:ident ( $($arg:ident : $t:ty),* ) , $op:expr, $why:literal) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: I, $($arg: $t),*) -> fmi3Status {
            $(let _ = $arg;)*
            // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
            unsafe { ffi::unsupported::<M>(c, stringify!($name), $op, $why) }
        }
    };
}

/// A typed getter and setter forwarding to `ffi` (used by [`export_fmi3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __rijke_fmi3_get_set {
    ($gname:ident, $gfn:ident, $sname:ident, $sfn:ident, $t:ty, $st:ty) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $gname(
            c: I,
            vr: Vr,
            n_vr: usize,
            values: *mut $t,
            n_values: usize,
        ) -> fmi3Status {
            // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
            unsafe { ffi::$gfn::<M>(c, vr, n_vr, values, n_values) }
        }

        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $sname(
            c: I,
            vr: Vr,
            n_vr: usize,
            values: *const $st,
            n_values: usize,
        ) -> fmi3Status {
            // SAFETY: forwarded unchanged; the master upholds the FMI C API contract.
            unsafe { ffi::$sfn::<M>(c, vr, n_vr, values, n_values) }
        }
    };
}
