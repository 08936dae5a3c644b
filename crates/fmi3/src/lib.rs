//! The FMI 3.0 Co-Simulation adapter. A model that implements `fmi_core::Model` (the same
//! trait the FMI 2.0 adapter exports) gets the complete FMI 3.0 C API from
//! [`export_fmi3!`]: the state machine, value checks, logging and FMU state are
//! `fmi-core`'s, shared with `fmi2`; this crate turns FMI 3.0's C arguments into them.
//!
//! What the models do not have (events, clocks, arrays, the 8-, 16- and unsigned integer
//! and Float32 and Binary types, directional and adjoint derivatives, early return, Model
//! Exchange and Scheduled Execution) still has its function, which logs why and returns
//! fmi3Error (a Get or Set of such a type with no value reference succeeds: there is
//! nothing to read or write). It knows nothing of any particular model.

pub mod ffi;
mod sink;
/// The C types, from their own crate.
pub use fmi3_sys as types;
pub use sink::STANDARD;

/// Exports every function of fmi3Functions.h, unprefixed, for `$model`. Use it once per
/// cdylib; it may stand beside `fmi2::export_fmi2!` (the two standards' symbols differ).
///
/// The exported functions rely on what FMI 3.0 makes the importer guarantee. In their
/// `# Safety` sections a *live instance* is a pointer that this FMU's
/// fmi3InstantiateCoSimulation returned, that fmi3FreeInstance has not freed, and that no
/// other call uses meanwhile: FMI 3.0 allows no concurrent calls on one instance, and the
/// importer's logMessage callback must not call back into it. A *live state* is one that
/// this FMU's fmi3GetFMUState or fmi3DeserializeFMUState returned, that fmi3FreeFMUState
/// has not freed, and that no other call uses meanwhile. An array holds as many elements
/// as its length argument says; a string is NUL-terminated; both stay valid and unchanged
/// until the call returns. Wherever an instance, a state, an array or a string is expected,
/// NULL is accepted too: the functions check for it (and refuse it with fmi3Error where a
/// value must be written, as fmi3DoStep's out-arguments).
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        const _: () = {
            use $crate::ffi;
            use $crate::types::*;
            type M = $model;

            // The `no_mangle` names below are the standard's. The macro runs once per cdylib,
            // so no other symbol of the library has them.
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> Fmi3String {
                ffi::get_version()
            }
            /// # Safety
            /// `instance` is a live instance; `categories` holds `n` strings.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                instance: Fmi3Instance,
                on: Fmi3Boolean,
                n: usize,
                categories: *const Fmi3String,
            ) -> Fmi3Status {
                // SAFETY: the guarantees above are the ones `ffi::set_debug_logging` requires.
                unsafe { ffi::set_debug_logging::<M>(instance, on, n, categories) }
            }
            /// # Safety
            /// `name` and `token` are strings; the other pointers are not read.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: Fmi3String,
                token: Fmi3String,
                resource_path: Fmi3String,
                visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                event_mode_used: Fmi3Boolean,
                early_return_allowed: Fmi3Boolean,
                required_intermediate_variables: *const Fmi3ValueReference,
                n_required_intermediate_variables: usize,
                environment: Fmi3InstanceEnvironment,
                log_message: Option<Fmi3LogMessageCallback>,
                intermediate_update: Option<Fmi3IntermediateUpdateCallback>,
            ) -> Fmi3Instance {
                // SAFETY: the guarantees above are the ones `ffi::instantiate_co_simulation` requires.
                unsafe {
                    ffi::instantiate_co_simulation::<M>(
                        name,
                        token,
                        resource_path,
                        visible,
                        logging_on,
                        event_mode_used,
                        early_return_allowed,
                        required_intermediate_variables,
                        n_required_intermediate_variables,
                        environment,
                        log_message,
                        intermediate_update,
                    )
                }
            }
            /// # Safety
            /// `name` is a string; the other pointers are not read.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                name: Fmi3String,
                _token: Fmi3String,
                _resource_path: Fmi3String,
                _visible: Fmi3Boolean,
                _logging_on: Fmi3Boolean,
                environment: Fmi3InstanceEnvironment,
                log_message: Option<Fmi3LogMessageCallback>,
            ) -> Fmi3Instance {
                // SAFETY: `name` is a string (above), which is all `ffi::instantiate_other` reads.
                unsafe { ffi::instantiate_other::<M>("fmi3InstantiateModelExchange", name, environment, log_message) }
            }
            /// # Safety
            /// `name` is a string; the other pointers are not read.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: Fmi3String,
                _token: Fmi3String,
                _resource_path: Fmi3String,
                _visible: Fmi3Boolean,
                _logging_on: Fmi3Boolean,
                environment: Fmi3InstanceEnvironment,
                log_message: Option<Fmi3LogMessageCallback>,
                _clock_update: Option<Fmi3ClockUpdateCallback>,
                _lock_preemption: Option<Fmi3LockPreemptionCallback>,
                _unlock_preemption: Option<Fmi3UnlockPreemptionCallback>,
            ) -> Fmi3Instance {
                // SAFETY: `name` is a string (above), which is all `ffi::instantiate_other` reads.
                unsafe {
                    ffi::instantiate_other::<M>("fmi3InstantiateScheduledExecution", name, environment, log_message)
                }
            }
            /// # Safety
            /// `instance` is a live instance; no call uses it afterwards.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(instance: Fmi3Instance) {
                // SAFETY: the guarantees above are the ones `ffi::free_instance` requires.
                unsafe { ffi::free_instance::<M>(instance) }
            }
            /// # Safety
            /// `instance` is a live instance.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                instance: Fmi3Instance,
                tolerance_defined: Fmi3Boolean,
                tolerance: Fmi3Float64,
                start_time: Fmi3Float64,
                stop_time_defined: Fmi3Boolean,
                stop_time: Fmi3Float64,
            ) -> Fmi3Status {
                // SAFETY: the guarantees above are the ones `ffi::enter_initialization_mode` requires.
                unsafe {
                    ffi::enter_initialization_mode::<M>(
                        instance,
                        tolerance_defined,
                        tolerance,
                        start_time,
                        stop_time_defined,
                        stop_time,
                    )
                }
            }
            /// # Safety
            /// `instance` is a live instance.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: Fmi3Instance) -> Fmi3Status {
                // SAFETY: the guarantees above are the ones `ffi::exit_initialization_mode` requires.
                unsafe { ffi::exit_initialization_mode::<M>(instance) }
            }
            /// # Safety
            /// `instance` is a live instance.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Terminate(instance: Fmi3Instance) -> Fmi3Status {
                // SAFETY: the guarantees above are the ones `ffi::terminate` requires.
                unsafe { ffi::terminate::<M>(instance) }
            }
            /// # Safety
            /// `instance` is a live instance.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Reset(instance: Fmi3Instance) -> Fmi3Status {
                // SAFETY: the guarantees above are the ones `ffi::reset` requires.
                unsafe { ffi::reset::<M>(instance) }
            }
            /// # Safety
            /// `instance` is a live instance; each out-argument points to a writable value.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                instance: Fmi3Instance,
                t: Fmi3Float64,
                h: Fmi3Float64,
                no_prior: Fmi3Boolean,
                event_handling_needed: *mut Fmi3Boolean,
                terminate_simulation: *mut Fmi3Boolean,
                early_return: *mut Fmi3Boolean,
                last_successful_time: *mut Fmi3Float64,
            ) -> Fmi3Status {
                // SAFETY: the guarantees above are the ones `ffi::do_step` requires.
                unsafe {
                    ffi::do_step::<M>(
                        instance,
                        t,
                        h,
                        no_prior,
                        event_handling_needed,
                        terminate_simulation,
                        early_return,
                        last_successful_time,
                    )
                }
            }

            $crate::__fmi3_get!(M, fmi3GetFloat64, Fmi3Float64, ffi::read_float64::<M>);
            $crate::__fmi3_get!(M, fmi3GetInt32, Fmi3Int32, ffi::read_int32::<M>);
            $crate::__fmi3_get!(M, fmi3GetInt64, Fmi3Int64, ffi::read_int64::<M>);
            $crate::__fmi3_get!(M, fmi3GetBoolean, Fmi3Boolean, ffi::read_boolean::<M>);
            $crate::__fmi3_get!(M, fmi3GetString, Fmi3String, ffi::read_string::<M>);
            $crate::__fmi3_set!(M, fmi3SetFloat64, Fmi3Float64, ffi::store_float64::<M>);
            $crate::__fmi3_set!(M, fmi3SetInt32, Fmi3Int32, |i: &mut _, r: &[u32], v: &[Fmi3Int32]| i.set_integer_as(r, v, Some(false)));
            $crate::__fmi3_set!(M, fmi3SetInt64, Fmi3Int64, |i: &mut _, r: &[u32], v: &[Fmi3Int64]| i.set_integer_as(r, v, Some(true)));
            $crate::__fmi3_set!(M, fmi3SetBoolean, Fmi3Boolean, |i: &mut _, r: &[u32], v: &[Fmi3Boolean]| i.set_boolean(r, v));
            /// # Safety
            /// `instance` is a live instance; `vr` and `values` hold `nvr` elements; each
            /// `values` entry is a string.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetString(
                instance: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *const Fmi3String,
                n_values: usize,
            ) -> Fmi3Status {
                // SAFETY: the guarantees above are the ones `ffi::set_string` requires.
                unsafe { ffi::set_string::<M>(instance, vr, nvr, values, n_values) }
            }

            $crate::__fmi3_none!(M, fmi3GetFloat32, "Float32", _values: *mut Fmi3Float32, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3GetInt8, "Int8", _values: *mut Fmi3Int8, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3GetUInt8, "UInt8", _values: *mut Fmi3UInt8, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3GetInt16, "Int16", _values: *mut Fmi3Int16, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3GetUInt16, "UInt16", _values: *mut Fmi3UInt16, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3GetUInt32, "UInt32", _values: *mut Fmi3UInt32, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3GetUInt64, "UInt64", _values: *mut Fmi3UInt64, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3GetBinary, "Binary", _sizes: *mut usize, _values: *mut Fmi3Binary, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3GetClock, "Clock", _values: *mut Fmi3Clock);
            $crate::__fmi3_none!(M, fmi3SetFloat32, "Float32", _values: *const Fmi3Float32, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3SetInt8, "Int8", _values: *const Fmi3Int8, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3SetUInt8, "UInt8", _values: *const Fmi3UInt8, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3SetInt16, "Int16", _values: *const Fmi3Int16, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3SetUInt16, "UInt16", _values: *const Fmi3UInt16, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3SetUInt32, "UInt32", _values: *const Fmi3UInt32, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3SetUInt64, "UInt64", _values: *const Fmi3UInt64, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3SetBinary, "Binary", _sizes: *const usize, _values: *const Fmi3Binary, _n_values: usize);
            $crate::__fmi3_none!(M, fmi3SetClock, "Clock", _values: *const Fmi3Clock);

            /// # Safety
            /// `instance` is a live instance; `state` points to a writable fmi3FMUState that
            /// holds NULL or a live state.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFMUState(instance: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
                // SAFETY: the guarantees above are the ones `ffi::get_fmu_state` requires.
                unsafe { ffi::get_fmu_state::<M>(instance, state) }
            }
            /// # Safety
            /// `instance` is a live instance; `state` is a live state.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFMUState(instance: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status {
                // SAFETY: the guarantees above are the ones `ffi::set_fmu_state` requires.
                unsafe { ffi::set_fmu_state::<M>(instance, state) }
            }
            /// # Safety
            /// `instance` is a live instance; `state` points to a writable fmi3FMUState that
            /// holds NULL or a live state, which is dangling afterwards.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeFMUState(instance: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
                // SAFETY: the guarantees above are the ones `ffi::free_fmu_state` requires.
                unsafe { ffi::free_fmu_state::<M>(instance, state) }
            }
            /// # Safety
            /// `instance` is a live instance; `state` is a live state; `size` is writable.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                instance: Fmi3Instance,
                state: Fmi3FmuState,
                size: *mut usize,
            ) -> Fmi3Status {
                // SAFETY: the guarantees above are the ones `ffi::serialized_fmu_state_size` requires.
                unsafe { ffi::serialized_fmu_state_size::<M>(instance, state, size) }
            }
            /// # Safety
            /// `instance` is a live instance; `state` is a live state; `bytes` holds `size`
            /// writable bytes.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                instance: Fmi3Instance,
                state: Fmi3FmuState,
                bytes: *mut Fmi3Byte,
                size: usize,
            ) -> Fmi3Status {
                // SAFETY: the guarantees above are the ones `ffi::serialize_fmu_state` requires.
                unsafe { ffi::serialize_fmu_state::<M>(instance, state, bytes, size) }
            }
            /// # Safety
            /// `instance` is a live instance; `bytes` holds `size` bytes; `state` points to a
            /// writable fmi3FMUState that holds NULL or a live state.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                instance: Fmi3Instance,
                bytes: *const Fmi3Byte,
                size: usize,
                state: *mut Fmi3FmuState,
            ) -> Fmi3Status {
                // SAFETY: the guarantees above are the ones `ffi::deserialize_fmu_state` requires.
                unsafe { ffi::deserialize_fmu_state::<M>(instance, bytes, size, state) }
            }

            $crate::__fmi3_unsupported!(M, fmi3EnterEventMode, ffi::NO_EVENT_MODE);
            $crate::__fmi3_unsupported!(M, fmi3EnterStepMode, ffi::NO_EVENT_MODE);
            $crate::__fmi3_unsupported!(M, fmi3EvaluateDiscreteStates, ffi::NO_EVENT_MODE);
            $crate::__fmi3_unsupported!(M, fmi3UpdateDiscreteStates, ffi::NO_EVENT_MODE,
                _needs_update: *mut Fmi3Boolean, _terminate: *mut Fmi3Boolean, _nominals_changed: *mut Fmi3Boolean,
                _values_changed: *mut Fmi3Boolean, _next_defined: *mut Fmi3Boolean, _next_time: *mut Fmi3Float64);
            $crate::__fmi3_unsupported!(M, fmi3GetNumberOfVariableDependencies, ffi::NO_DEPENDENCIES,
                _vr: Fmi3ValueReference, _n: *mut usize);
            $crate::__fmi3_unsupported!(M, fmi3GetVariableDependencies, ffi::NO_DEPENDENCIES,
                _dependent: Fmi3ValueReference, _element_of_dependent: *mut usize, _independents: *mut Fmi3ValueReference,
                _element_of_independents: *mut usize, _kinds: *mut Fmi3DependencyKind, _n: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetDirectionalDerivative, ffi::NO_DERIVATIVES,
                _unknowns: *const Fmi3ValueReference, _n_unknowns: usize, _knowns: *const Fmi3ValueReference,
                _n_knowns: usize, _seed: *const Fmi3Float64, _n_seed: usize, _sensitivity: *mut Fmi3Float64,
                _n_sensitivity: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetAdjointDerivative, ffi::NO_DERIVATIVES,
                _unknowns: *const Fmi3ValueReference, _n_unknowns: usize, _knowns: *const Fmi3ValueReference,
                _n_knowns: usize, _seed: *const Fmi3Float64, _n_seed: usize, _sensitivity: *mut Fmi3Float64,
                _n_sensitivity: usize);
            $crate::__fmi3_unsupported!(M, fmi3EnterConfigurationMode, ffi::NO_CONFIGURATION);
            $crate::__fmi3_unsupported!(M, fmi3ExitConfigurationMode, ffi::NO_CONFIGURATION);
            $crate::__fmi3_unsupported!(M, fmi3GetIntervalDecimal, ffi::NO_CLOCKS,
                _vr: *const Fmi3ValueReference, _nvr: usize, _intervals: *mut Fmi3Float64,
                _qualifiers: *mut Fmi3IntervalQualifier);
            $crate::__fmi3_unsupported!(M, fmi3GetIntervalFraction, ffi::NO_CLOCKS,
                _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *mut Fmi3UInt64, _resolutions: *mut Fmi3UInt64,
                _qualifiers: *mut Fmi3IntervalQualifier);
            $crate::__fmi3_unsupported!(M, fmi3GetShiftDecimal, ffi::NO_CLOCKS,
                _vr: *const Fmi3ValueReference, _nvr: usize, _shifts: *mut Fmi3Float64);
            $crate::__fmi3_unsupported!(M, fmi3GetShiftFraction, ffi::NO_CLOCKS,
                _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *mut Fmi3UInt64, _resolutions: *mut Fmi3UInt64);
            $crate::__fmi3_unsupported!(M, fmi3SetIntervalDecimal, ffi::NO_CLOCKS,
                _vr: *const Fmi3ValueReference, _nvr: usize, _intervals: *const Fmi3Float64);
            $crate::__fmi3_unsupported!(M, fmi3SetIntervalFraction, ffi::NO_CLOCKS,
                _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *const Fmi3UInt64,
                _resolutions: *const Fmi3UInt64);
            $crate::__fmi3_unsupported!(M, fmi3SetShiftDecimal, ffi::NO_CLOCKS,
                _vr: *const Fmi3ValueReference, _nvr: usize, _shifts: *const Fmi3Float64);
            $crate::__fmi3_unsupported!(M, fmi3SetShiftFraction, ffi::NO_CLOCKS,
                _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *const Fmi3UInt64,
                _resolutions: *const Fmi3UInt64);
            $crate::__fmi3_unsupported!(M, fmi3EnterContinuousTimeMode, ffi::NOT_MODEL_EXCHANGE);
            $crate::__fmi3_unsupported!(M, fmi3CompletedIntegratorStep, ffi::NOT_MODEL_EXCHANGE,
                _no_prior: Fmi3Boolean, _enter_event_mode: *mut Fmi3Boolean, _terminate: *mut Fmi3Boolean);
            $crate::__fmi3_unsupported!(M, fmi3SetTime, ffi::NOT_MODEL_EXCHANGE, _time: Fmi3Float64);
            $crate::__fmi3_unsupported!(M, fmi3SetContinuousStates, ffi::NOT_MODEL_EXCHANGE,
                _states: *const Fmi3Float64, _n: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetContinuousStateDerivatives, ffi::NOT_MODEL_EXCHANGE,
                _derivatives: *mut Fmi3Float64, _n: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetEventIndicators, ffi::NOT_MODEL_EXCHANGE,
                _indicators: *mut Fmi3Float64, _n: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetContinuousStates, ffi::NOT_MODEL_EXCHANGE,
                _states: *mut Fmi3Float64, _n: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetNominalsOfContinuousStates, ffi::NOT_MODEL_EXCHANGE,
                _nominals: *mut Fmi3Float64, _n: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetNumberOfEventIndicators, ffi::NOT_MODEL_EXCHANGE, _n: *mut usize);
            $crate::__fmi3_unsupported!(M, fmi3GetNumberOfContinuousStates, ffi::NOT_MODEL_EXCHANGE, _n: *mut usize);
            $crate::__fmi3_unsupported!(M, fmi3GetOutputDerivatives, ffi::NO_OUTPUT_DERIVATIVES,
                _vr: *const Fmi3ValueReference, _nvr: usize, _orders: *const Fmi3Int32, _values: *mut Fmi3Float64,
                _n_values: usize);
            $crate::__fmi3_unsupported!(M, fmi3ActivateModelPartition, ffi::NOT_SCHEDULED,
                _clock: Fmi3ValueReference, _activation_time: Fmi3Float64);
        };
    };
}

/// One Get function of `export_fmi3!` (not for direct use).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_get {
    ($model:ty, $name:ident, $t:ty, $read:expr) => {
        /// # Safety
        /// `instance` is a live instance; `vr` and `values` hold `nvr` elements and do not
        /// overlap; `values` is writable.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            instance: $crate::types::Fmi3Instance,
            vr: *const $crate::types::Fmi3ValueReference,
            nvr: usize,
            values: *mut $t,
            n_values: usize,
        ) -> $crate::types::Fmi3Status {
            // SAFETY: the guarantees above are the ones `ffi::get` requires.
            unsafe { $crate::ffi::get::<$model, $t>(instance, stringify!($name), vr, nvr, values, n_values, $read) }
        }
    };
}

/// One Set function of `export_fmi3!` (not for direct use).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_set {
    ($model:ty, $name:ident, $t:ty, $store:expr) => {
        /// # Safety
        /// `instance` is a live instance; `vr` and `values` hold `nvr` elements.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            instance: $crate::types::Fmi3Instance,
            vr: *const $crate::types::Fmi3ValueReference,
            nvr: usize,
            values: *const $t,
            n_values: usize,
        ) -> $crate::types::Fmi3Status {
            // SAFETY: the guarantees above are the ones `ffi::set` requires.
            unsafe { $crate::ffi::set::<$model, $t>(instance, stringify!($name), vr, nvr, values, n_values, $store) }
        }
    };
}

/// A Get or Set function of `export_fmi3!` for a type no variable has (not for direct use).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_none {
    ($model:ty, $name:ident, $type_name:literal $(, $arg:ident : $t:ty)*) => {
        /// # Safety
        /// `instance` is a live instance; `vr` holds `nvr` elements. The other arguments
        /// are not read.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            instance: $crate::types::Fmi3Instance,
            vr: *const $crate::types::Fmi3ValueReference,
            nvr: usize
            $(, $arg: $t)*
        ) -> $crate::types::Fmi3Status {
            // SAFETY: the guarantees above are the ones `ffi::no_variables` requires.
            unsafe { $crate::ffi::no_variables::<$model>(instance, stringify!($name), $type_name, vr, nvr) }
        }
    };
}

/// A function of `export_fmi3!` for a capability the FMU lacks (not for direct use).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_unsupported {
    ($model:ty, $name:ident, $why:expr $(, $arg:ident : $t:ty)*) => {
        /// # Safety
        /// `instance` is a live instance. The other arguments are not read.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(instance: $crate::types::Fmi3Instance $(, $arg: $t)*) -> $crate::types::Fmi3Status {
            // SAFETY: `instance` is a live instance (above), which is all `ffi::unsupported` needs.
            unsafe { $crate::ffi::unsupported::<$model>(instance, stringify!($name), $why) }
        }
    };
}
