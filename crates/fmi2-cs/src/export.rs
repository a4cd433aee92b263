//! The [`export_fmi2!`](crate::export_fmi2) macro: the 44 exported C functions of an FMU.

/// Exports all 25 common, 10 Model Exchange and 9 Co-Simulation functions of FMI 2.0 for a
/// model type.
///
/// All 44 are exported whatever interfaces the model implements: `fmi2Instantiate` refuses a
/// type the model does not implement, so the functions of that type can never be reached with
/// a live instance (an importer's `dlsym` of them still succeeds, which some importers need).
///
/// Invoke it once, at the top level of the FMU's `cdylib` crate:
///
/// ```ignore
/// fmi2_cs::export_fmi2!(my_fmu::MyModel);
/// ```
///
/// It expands to `#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2...` wrappers, each of
/// which only calls the generic function of the same name in [`crate::boundary`], and to a
/// compile-time check of every wrapper's signature against the header typedef of fmi-sys
/// (`fmi2DoStepTYPE` and so on): a wrong signature does not compile. The function names are
/// the plain FMI names (a binary FMU, no `MODEL_IDENTIFIER_` prefix).
///
/// The FMU crate must keep `panic = "unwind"` (the default) so that panics can be caught. To
/// export nothing but `fmi2*` symbols, its `build.rs` should print
/// `cargo:rustc-cdylib-link-arg=-Wl,--exclude-libs,ALL` (fmi-sys links a small C logger
/// otherwise visible).
#[macro_export]
macro_rules! export_fmi2 {
    // Internal: each row `name(arguments) -> return = function as typedef;` becomes the export
    // `name`, which forwards its arguments to `boundary::function::<$model>`, and a compile-time
    // check of its signature against the header's `typedef`.
    (@forward $model:ty; $(
        $(#[$doc:meta])*
        $name:ident($($arg:ident: $(*$ptr:tt)? $t:ident),* $(,)?) $(-> $ret:ident)?
            = $target:ident as $typedef:ident;
    )*) => {
        $(
            $(#[$doc])*
            ///
            /// # Safety
            /// Arguments as the FMI 2.0 standard requires.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name(
                $($arg: $(*$ptr)? $crate::export_fmi2!(@type $t)),*
            ) $(-> $crate::sys::$ret)? {
                // SAFETY: the importer's arguments are forwarded under the same contract.
                unsafe { $crate::boundary::$target::<$model>($($arg),*) }
            }
        )*

        // Every export has exactly the signature of the FMI 2.0 header typedef.
        const _: () = {
            $(let _: $crate::sys::$typedef = Some($name);)*
        };
    };
    // Internal: an argument type of the rows, `usize` or a type of the FMI 2.0 header.
    (@type usize) => { usize };
    (@type $t:ident) => { $crate::sys::$t };
    ($model:ty) => {
        /// FMI 2.0 `fmi2GetTypesPlatform`: `"default"`.
        ///
        /// # Safety
        /// Always safe; `unsafe` only to match the other exports.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::boundary::get_types_platform()
        }

        /// FMI 2.0 `fmi2GetVersion`: `"2.0"`.
        ///
        /// # Safety
        /// Always safe; `unsafe` only to match the other exports.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::boundary::get_version()
        }

        const _: () = {
            let _: $crate::sys::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
            let _: $crate::sys::fmi2GetVersionTYPE = Some(fmi2GetVersion);
        };

        $crate::export_fmi2! {
            @forward $model;
            /// FMI 2.0 `fmi2SetDebugLogging`.
            fmi2SetDebugLogging(
                c: fmi2Component,
                logging_on: fmi2Boolean,
                n_categories: usize,
                categories: *const fmi2String,
            ) -> fmi2Status = set_debug_logging as fmi2SetDebugLoggingTYPE;
            /// FMI 2.0 `fmi2Instantiate` (the types the model implements).
            fmi2Instantiate(
                instance_name: fmi2String,
                fmu_type: fmi2Type,
                fmu_guid: fmi2String,
                fmu_resource_location: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component = instantiate as fmi2InstantiateTYPE;
            /// FMI 2.0 `fmi2FreeInstance`.
            fmi2FreeInstance(c: fmi2Component) = free_instance as fmi2FreeInstanceTYPE;
            /// FMI 2.0 `fmi2SetupExperiment`.
            fmi2SetupExperiment(
                c: fmi2Component,
                tolerance_defined: fmi2Boolean,
                tolerance: fmi2Real,
                start_time: fmi2Real,
                stop_time_defined: fmi2Boolean,
                stop_time: fmi2Real,
            ) -> fmi2Status = setup_experiment as fmi2SetupExperimentTYPE;
            /// FMI 2.0 `fmi2EnterInitializationMode`.
            fmi2EnterInitializationMode(c: fmi2Component)
                -> fmi2Status = enter_initialization_mode as fmi2EnterInitializationModeTYPE;
            /// FMI 2.0 `fmi2ExitInitializationMode`.
            fmi2ExitInitializationMode(c: fmi2Component)
                -> fmi2Status = exit_initialization_mode as fmi2ExitInitializationModeTYPE;
            /// FMI 2.0 `fmi2Terminate`.
            fmi2Terminate(c: fmi2Component) -> fmi2Status = terminate as fmi2TerminateTYPE;
            /// FMI 2.0 `fmi2Reset`.
            fmi2Reset(c: fmi2Component) -> fmi2Status = reset as fmi2ResetTYPE;
            /// FMI 2.0 `fmi2GetReal`.
            fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status = get_real as fmi2GetRealTYPE;
            /// FMI 2.0 `fmi2GetInteger`.
            fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status = get_integer as fmi2GetIntegerTYPE;
            /// FMI 2.0 `fmi2GetBoolean`.
            fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status = get_boolean as fmi2GetBooleanTYPE;
            /// FMI 2.0 `fmi2GetString`.
            fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2String,
            ) -> fmi2Status = get_string as fmi2GetStringTYPE;
            /// FMI 2.0 `fmi2SetReal`.
            fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Real,
            ) -> fmi2Status = set_real as fmi2SetRealTYPE;
            /// FMI 2.0 `fmi2SetInteger`.
            fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status = set_integer as fmi2SetIntegerTYPE;
            /// FMI 2.0 `fmi2SetBoolean`.
            fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status = set_boolean as fmi2SetBooleanTYPE;
            /// FMI 2.0 `fmi2SetString`.
            fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2String,
            ) -> fmi2Status = set_string as fmi2SetStringTYPE;
            /// FMI 2.0 `fmi2GetFMUstate`.
            fmi2GetFMUstate(c: fmi2Component, fmu_state: *mut fmi2FMUstate)
                -> fmi2Status = get_fmu_state as fmi2GetFMUstateTYPE;
            /// FMI 2.0 `fmi2SetFMUstate`.
            fmi2SetFMUstate(c: fmi2Component, fmu_state: fmi2FMUstate)
                -> fmi2Status = set_fmu_state as fmi2SetFMUstateTYPE;
            /// FMI 2.0 `fmi2FreeFMUstate`.
            fmi2FreeFMUstate(c: fmi2Component, fmu_state: *mut fmi2FMUstate)
                -> fmi2Status = free_fmu_state as fmi2FreeFMUstateTYPE;
            /// FMI 2.0 `fmi2SerializedFMUstateSize`.
            fmi2SerializedFMUstateSize(c: fmi2Component, fmu_state: fmi2FMUstate, size: *mut usize)
                -> fmi2Status = serialized_fmu_state_size as fmi2SerializedFMUstateSizeTYPE;
            /// FMI 2.0 `fmi2SerializeFMUstate`.
            fmi2SerializeFMUstate(
                c: fmi2Component,
                fmu_state: fmi2FMUstate,
                serialized_state: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status = serialize_fmu_state as fmi2SerializeFMUstateTYPE;
            /// FMI 2.0 `fmi2DeSerializeFMUstate`.
            fmi2DeSerializeFMUstate(
                c: fmi2Component,
                serialized_state: *const fmi2Byte,
                size: usize,
                fmu_state: *mut fmi2FMUstate,
            ) -> fmi2Status = deserialize_fmu_state as fmi2DeSerializeFMUstateTYPE;
            /// FMI 2.0 `fmi2GetDirectionalDerivative` (finite differences).
            fmi2GetDirectionalDerivative(
                c: fmi2Component,
                v_unknown_ref: *const fmi2ValueReference,
                n_unknown: usize,
                v_known_ref: *const fmi2ValueReference,
                n_known: usize,
                dv_known: *const fmi2Real,
                dv_unknown: *mut fmi2Real,
            ) -> fmi2Status = get_directional_derivative as fmi2GetDirectionalDerivativeTYPE;
            /// FMI 2.0 `fmi2SetRealInputDerivatives`.
            fmi2SetRealInputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                order: *const fmi2Integer,
                value: *const fmi2Real,
            ) -> fmi2Status = set_real_input_derivatives as fmi2SetRealInputDerivativesTYPE;
            /// FMI 2.0 `fmi2GetRealOutputDerivatives`.
            fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                order: *const fmi2Integer,
                value: *mut fmi2Real,
            ) -> fmi2Status = get_real_output_derivatives as fmi2GetRealOutputDerivativesTYPE;
            /// FMI 2.0 `fmi2DoStep` (synchronous).
            fmi2DoStep(
                c: fmi2Component,
                current_communication_point: fmi2Real,
                communication_step_size: fmi2Real,
                no_set_fmu_state_prior_to_current_point: fmi2Boolean,
            ) -> fmi2Status = do_step as fmi2DoStepTYPE;
            /// FMI 2.0 `fmi2CancelStep`: always `fmi2Error` (no asynchronous steps).
            fmi2CancelStep(c: fmi2Component) -> fmi2Status = cancel_step as fmi2CancelStepTYPE;
            /// FMI 2.0 `fmi2GetStatus`.
            fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status)
                -> fmi2Status = get_status as fmi2GetStatusTYPE;
            /// FMI 2.0 `fmi2GetRealStatus`.
            fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real)
                -> fmi2Status = get_real_status as fmi2GetRealStatusTYPE;
            /// FMI 2.0 `fmi2GetIntegerStatus`.
            fmi2GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer)
                -> fmi2Status = get_integer_status as fmi2GetIntegerStatusTYPE;
            /// FMI 2.0 `fmi2GetBooleanStatus`.
            fmi2GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean)
                -> fmi2Status = get_boolean_status as fmi2GetBooleanStatusTYPE;
            /// FMI 2.0 `fmi2GetStringStatus`.
            fmi2GetStringStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String)
                -> fmi2Status = get_string_status as fmi2GetStringStatusTYPE;
            /// FMI 2.0 `fmi2EnterEventMode` (Model Exchange).
            fmi2EnterEventMode(c: fmi2Component)
                -> fmi2Status = enter_event_mode as fmi2EnterEventModeTYPE;
            /// FMI 2.0 `fmi2NewDiscreteStates` (Model Exchange).
            fmi2NewDiscreteStates(c: fmi2Component, event_info: *mut fmi2EventInfo)
                -> fmi2Status = new_discrete_states as fmi2NewDiscreteStatesTYPE;
            /// FMI 2.0 `fmi2EnterContinuousTimeMode` (Model Exchange).
            fmi2EnterContinuousTimeMode(c: fmi2Component)
                -> fmi2Status = enter_continuous_time_mode as fmi2EnterContinuousTimeModeTYPE;
            /// FMI 2.0 `fmi2CompletedIntegratorStep` (Model Exchange).
            fmi2CompletedIntegratorStep(
                c: fmi2Component,
                no_set_fmu_state_prior_to_current_point: fmi2Boolean,
                enter_event_mode: *mut fmi2Boolean,
                terminate_simulation: *mut fmi2Boolean,
            ) -> fmi2Status = completed_integrator_step as fmi2CompletedIntegratorStepTYPE;
            /// FMI 2.0 `fmi2SetTime` (Model Exchange).
            fmi2SetTime(c: fmi2Component, time: fmi2Real)
                -> fmi2Status = set_time as fmi2SetTimeTYPE;
            /// FMI 2.0 `fmi2SetContinuousStates` (Model Exchange).
            fmi2SetContinuousStates(c: fmi2Component, x: *const fmi2Real, nx: usize)
                -> fmi2Status = set_continuous_states as fmi2SetContinuousStatesTYPE;
            /// FMI 2.0 `fmi2GetDerivatives` (Model Exchange).
            fmi2GetDerivatives(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize)
                -> fmi2Status = get_derivatives as fmi2GetDerivativesTYPE;
            /// FMI 2.0 `fmi2GetEventIndicators` (Model Exchange).
            fmi2GetEventIndicators(c: fmi2Component, event_indicators: *mut fmi2Real, ni: usize)
                -> fmi2Status = get_event_indicators as fmi2GetEventIndicatorsTYPE;
            /// FMI 2.0 `fmi2GetContinuousStates` (Model Exchange).
            fmi2GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, nx: usize)
                -> fmi2Status = get_continuous_states as fmi2GetContinuousStatesTYPE;
            /// FMI 2.0 `fmi2GetNominalsOfContinuousStates` (Model Exchange).
            fmi2GetNominalsOfContinuousStates(c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize)
                -> fmi2Status = get_nominals_of_continuous_states as fmi2GetNominalsOfContinuousStatesTYPE;
        }
    };
}
