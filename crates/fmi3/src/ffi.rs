//! The FMI 3.0 C functions, generic over the model. [`crate::export_fmi3!`] instantiates
//! each one under its standard symbol name. Every function checks its pointers, catches
//! panics (none may unwind into the importer) and logs why it failed; what does not depend
//! on the standard is `fmi_core::boundary`'s, shared with the FMI 2.0 adapter.

use crate::sink::{STANDARD, fmi3_status, sink};
use crate::types::*;
pub use fmi_core::BaseType;
use fmi_core::boundary::{self, guarded, pairs, string};
use fmi_core::instance::{CallResult, Instance, integer_kind_matches};
use fmi_core::logging::Logger;
use fmi_core::{Model, Values, Variable};
use std::ffi::CString;

/// Runs `f` on the instance behind `c`, turning errors into a logged fmi3Error and a panic
/// into a logged fmi3Fatal that leaves the instance unusable.
///
/// # Safety
/// `c` is NULL or a pointer returned by [`instantiate_co_simulation`] for the same `M` and
/// not yet freed. No other call uses that instance until this one returns: FMI 3.0 allows
/// no concurrent calls on one instance, and the importer's logMessage callback must not
/// call back into it.
unsafe fn with_instance<M: Model>(
    c: Fmi3Instance,
    function: &str,
    f: impl FnOnce(&mut Instance<M>) -> CallResult<Fmi3Status>,
) -> Fmi3Status {
    // SAFETY: the contract is the same as `boundary::with_instance`'s.
    unsafe { boundary::with_instance(c, function, f, FMI3_ERROR, FMI3_FATAL) }
}

fn ok(result: CallResult) -> CallResult<Fmi3Status> {
    result.map(|()| FMI3_OK)
}

fn is_true(b: Fmi3Boolean) -> bool {
    b != FMI3_FALSE
}

/// FMI 3.0 passes the number of values beside the number of value references: they differ
/// only for array variables, which these models do not have.
fn same_count(n_value_references: usize, n_values: usize) -> CallResult {
    if n_values == n_value_references {
        Ok(())
    } else {
        Err(format!(
            "nValues = {n_values} differs from nValueReferences = {n_value_references}: this FMU has no array variables"
        ))
    }
}

pub fn get_version() -> Fmi3String {
    FMI3_VERSION.as_ptr()
}

/// # Safety
/// The pointer arguments follow fmi3InstantiateCoSimulation's contract: `instance_name`
/// and `token` are NULL or NUL-terminated strings valid until this call returns;
/// `environment` is whatever the importer wants handed back to `log_message`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: Fmi3String,
    token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    _early_return_allowed: Fmi3Boolean,
    _required_intermediate_variables: *const Fmi3ValueReference,
    _n_required_intermediate_variables: usize,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    _intermediate_update: Option<Fmi3IntermediateUpdateCallback>,
) -> Fmi3Instance {
    // The resource path is unused: the models need no files. The FMU never returns early
    // and updates no intermediate variables, so those arguments ask for nothing it does.
    guarded(std::ptr::null_mut(), || {
        let refusal = is_true(event_mode_used)
            .then(|| "eventModeUsed = true, but this FMU has no event mode (hasEventMode = false)".to_string());
        // SAFETY: `instance_name` and `token` are NULL or NUL-terminated for this call (the
        // contract), which is all `boundary::instantiate` reads of them.
        unsafe {
            boundary::instantiate::<M>(
                &STANDARD,
                instance_name,
                token,
                refusal,
                || sink(log_message, environment),
                is_true(logging_on),
            )
        }
    })
}

/// Model Exchange and Scheduled Execution: not this FMU's interfaces. Says so through the
/// importer's callback and returns NULL.
///
/// # Safety
/// `instance_name` is NULL or a NUL-terminated string valid until this call returns.
pub unsafe fn instantiate_other<M: Model>(
    function: &str,
    instance_name: Fmi3String,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
) -> Fmi3Instance {
    guarded(std::ptr::null_mut(), || {
        // SAFETY: as the contract says; `string` checks NULL and the name is copied.
        let name = unsafe { string(instance_name, "instanceName") }.unwrap_or_default();
        Logger::new(
            sink(log_message, environment),
            CString::new(name).unwrap_or_default(),
            true,
            M::INFO.log_categories,
        )
        .error(&format!(
            "{function}: {} is a Co-Simulation FMU only",
            M::INFO.model_identifier
        ));
        std::ptr::null_mut()
    })
}

/// # Safety
/// `c` is NULL or a pointer returned by [`instantiate_co_simulation`] for the same `M` and
/// not yet freed, and no other call uses it now or later; it is dangling afterwards.
pub unsafe fn free_instance<M: Model>(c: Fmi3Instance) {
    if !c.is_null() {
        // SAFETY: `c` is not NULL (checked above), so it is the `Box<Instance<M>>` that
        // `instantiate_co_simulation` leaked and not yet freed (the contract). No call uses
        // it after fmi3FreeInstance, so the box may take it back.
        guarded((), || drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) }));
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `categories` is NULL or holds `n` pointers, each NULL or a
/// NUL-terminated string, valid until this call returns.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi3Instance,
    logging_on: Fmi3Boolean,
    n: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi3Status> {
        // SAFETY: `categories` is NULL or holds `n` strings for this call (the contract);
        // the names are only read before the call returns.
        let names = unsafe { boundary::strings(categories, n, "categories") }?;
        ok(inst.set_debug_logging(is_true(logging_on), &names))
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi3SetDebugLogging", call) }
}

/// fmi3EnterInitializationMode takes the experiment that FMI 2.0 set with
/// fmi2SetupExperiment.
///
/// # Safety
/// `c` as in [`with_instance`].
pub unsafe fn enter_initialization_mode<M: Model>(
    c: Fmi3Instance,
    _tolerance_defined: Fmi3Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi3Boolean,
    stop_time: f64,
) -> Fmi3Status {
    // The models integrate with their own fixed step, so a tolerance has nothing to act on.
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi3Status> {
        inst.setup_experiment(start_time, is_true(stop_time_defined).then_some(stop_time))?;
        ok(inst.enter_initialization_mode())
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi3EnterInitializationMode", call) }
}

macro_rules! simple_call {
    ($name:ident, $c_name:literal, $method:ident) => {
        /// # Safety
        /// `c` as in [`with_instance`].
        pub unsafe fn $name<M: Model>(c: Fmi3Instance) -> Fmi3Status {
            let call = |inst: &mut Instance<M>| -> CallResult<Fmi3Status> { ok(inst.$method()) };
            // SAFETY: `c` meets `with_instance`'s contract, which is ours.
            unsafe { with_instance::<M>(c, $c_name, call) }
        }
    };
}

simple_call!(
    exit_initialization_mode,
    "fmi3ExitInitializationMode",
    exit_initialization_mode
);
simple_call!(terminate, "fmi3Terminate", terminate);
simple_call!(reset, "fmi3Reset", reset);

/// # Safety
/// `c` as in [`with_instance`]; each out-argument is NULL or points to a writable value of
/// its type.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: Fmi3Instance,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut Fmi3Float64,
) -> Fmi3Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi3Status> {
        if [event_handling_needed, terminate_simulation, early_return]
            .iter()
            .any(|p| p.is_null())
            || last_successful_time.is_null()
        {
            return Err(
                "an out-argument (eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime) is NULL"
                    .into(),
            );
        }
        let status = inst.do_step(current_communication_point, communication_step_size)?;
        // SAFETY: every out-argument is not NULL (checked above) and writable (the
        // contract).
        unsafe {
            *event_handling_needed = FMI3_FALSE;
            *early_return = FMI3_FALSE;
            *terminate_simulation = if inst.terminated() { FMI3_TRUE } else { FMI3_FALSE };
            *last_successful_time = inst.last_successful_time_s();
        }
        Ok(fmi3_status(status))
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi3DoStep", call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `vr` and `value` are NULL or hold `nvr` elements, valid
/// until this call returns, and do not overlap; `value` is writable.
pub unsafe fn get<M: Model, T>(
    c: Fmi3Instance,
    function: &str,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut T,
    n_values: usize,
    read: impl Fn(&Instance<M>, u32) -> CallResult<T>,
) -> Fmi3Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi3Status> {
        same_count(nvr, n_values)?;
        // SAFETY: the arrays' contract is ours.
        ok(unsafe { boundary::get(inst, vr, value, nvr, read) })
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, function, call) }
}

/// The independent variable `time` that FMI 3.0 requires: `fmi3-build` declares it at this
/// value reference, which no variable of the FMI 2.0 source may use. Its value is the
/// instance's time; it cannot be set.
pub const TIME_VR: Fmi3ValueReference = 0;

// What each Get call reads: functions, not pointers to them, so that every one is inlined
// into its loop.
/// `time` is looked for only where no Real has the value reference: the step's reads of
/// the outputs pay nothing for it.
pub fn read_float64<M: Model>(inst: &Instance<M>, vr: u32) -> CallResult<Fmi3Float64> {
    match inst.find(BaseType::Real, vr) {
        Some(v) => Ok(inst.values().real[v.index]),
        None if vr == TIME_VR => Ok(inst.time_s()),
        None => inst.variable(BaseType::Real, vr).map(|_| f64::NAN),
    }
}

pub fn read_int32<M: Model>(inst: &Instance<M>, vr: u32) -> CallResult<Fmi3Int32> {
    boundary::stored(inst, BaseType::Integer, vr, |v: &Variable, values: &Values| {
        integer_kind_matches(v, Some(false))?;
        Ok(values.integer[v.index])
    })
}

pub fn read_int64<M: Model>(inst: &Instance<M>, vr: u32) -> CallResult<Fmi3Int64> {
    boundary::stored(inst, BaseType::Integer, vr, |v: &Variable, values: &Values| {
        integer_kind_matches(v, Some(true))?;
        Ok(i64::from(values.integer[v.index]))
    })
}

pub fn read_boolean<M: Model>(inst: &Instance<M>, vr: u32) -> CallResult<Fmi3Boolean> {
    boundary::stored(inst, BaseType::Boolean, vr, |v: &Variable, values: &Values| {
        Ok(Fmi3Boolean::from(values.boolean[v.index]))
    })
}

/// The pointers stay valid until the next call that changes the instance, as FMI requires.
pub fn read_string<M: Model>(inst: &Instance<M>, vr: u32) -> CallResult<Fmi3String> {
    boundary::stored(inst, BaseType::String, vr, |v: &Variable, values: &Values| {
        Ok(values.string[v.index].as_ptr())
    })
}

/// fmi3SetFloat64: the store's Reals, never `time`. No Real of the store has its value
/// reference, so the store refuses it; only the refusal's sentence is this function's.
pub fn store_float64<M: Model>(inst: &mut Instance<M>, vrs: &[u32], values: &[Fmi3Float64]) -> CallResult {
    inst.set_real(vrs, values).map_err(|e| {
        if vrs.contains(&TIME_VR) {
            format!("time (value reference {TIME_VR}) is the independent variable: it cannot be set")
        } else {
            e
        }
    })
}

/// # Safety
/// `c` as in [`with_instance`]; `vr` and `value` are NULL or hold `nvr` elements, valid
/// until this call returns.
pub unsafe fn set<M: Model, T>(
    c: Fmi3Instance,
    function: &str,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const T,
    n_values: usize,
    store: impl FnOnce(&mut Instance<M>, &[u32], &[T]) -> CallResult,
) -> Fmi3Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi3Status> {
        same_count(nvr, n_values)?;
        // SAFETY: the arrays' contract is ours.
        let (vrs, values) = unsafe { pairs(vr, value, nvr) }?;
        ok(store(inst, vrs, values))
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, function, call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `vr` and `value` are NULL or hold `nvr` elements, valid
/// until this call returns; each `value` entry is NULL or a NUL-terminated string.
pub unsafe fn set_string<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const Fmi3String,
    n_values: usize,
) -> Fmi3Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi3Status> {
        same_count(nvr, n_values)?;
        // SAFETY: `value` is NULL or holds `nvr` strings for this call (the contract); they
        // are copied at once.
        let strings = unsafe { boundary::owned_strings(value, nvr) }?;
        // SAFETY: `vr` is NULL or holds `nvr` elements for this call (the contract).
        let vrs = unsafe { boundary::slice(vr, nvr, "vr") }?;
        ok(inst.set_string(vrs, &strings))
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi3SetString", call) }
}

/// The Get and Set calls of the types no variable of these models has (Float32, the 8-
/// and 16-bit and unsigned integers, Binary, Clock): an empty call succeeds, any value
/// reference is an error that says so.
///
/// # Safety
/// `c` as in [`with_instance`]; `vr` is NULL or holds `nvr` elements, valid until this call
/// returns.
pub unsafe fn no_variables<M: Model>(
    c: Fmi3Instance,
    function: &str,
    type_name: &str,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    let call = |_: &mut Instance<M>| -> CallResult<Fmi3Status> {
        // SAFETY: `vr` is NULL or holds `nvr` elements for this call (the contract).
        match unsafe { boundary::slice(vr, nvr, "valueReferences") }?.first() {
            None => Ok(FMI3_OK),
            Some(r) => Err(format!(
                "no {type_name} variable has value reference {r}: this FMU has none"
            )),
        }
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, function, call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` is NULL or points to the importer's writable
/// fmi3FMUState, which holds NULL or a live state (`boundary::get_state`).
pub unsafe fn get_fmu_state<M: Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    // SAFETY: the state's contract is ours.
    let call = |inst: &mut Instance<M>| ok(unsafe { boundary::get_state(inst, state) });
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi3GetFMUState", call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` is NULL or a live state.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status {
    // SAFETY: the state's contract is ours.
    let call = |inst: &mut Instance<M>| ok(unsafe { boundary::set_state(inst, state) });
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi3SetFMUState", call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` is NULL or points to the importer's writable
/// fmi3FMUState, which holds NULL or a live state, dangling afterwards.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    // SAFETY: the state's contract is ours.
    let call = |_: &mut Instance<M>| ok(unsafe { boundary::free_state::<M>(state) });
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi3FreeFMUState", call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` is NULL or a live state; `size` is NULL or points
/// to a writable size_t.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    size: *mut usize,
) -> Fmi3Status {
    // SAFETY: the state's contract is ours.
    let call = |inst: &mut Instance<M>| ok(unsafe { boundary::state_size(inst, state, size) });
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi3SerializedFMUStateSize", call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` is NULL or a live state; `bytes` is NULL or holds
/// `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    bytes: *mut Fmi3Byte,
    size: usize,
) -> Fmi3Status {
    // SAFETY: the state's and the array's contract is ours.
    let call = |inst: &mut Instance<M>| ok(unsafe { boundary::serialize_state(inst, state, bytes, size) });
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi3SerializeFMUState", call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `bytes` is NULL or holds `size` bytes; `state` is NULL or
/// points to the importer's writable fmi3FMUState, which holds NULL or a live state.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi3Instance,
    bytes: *const Fmi3Byte,
    size: usize,
    state: *mut Fmi3FmuState,
) -> Fmi3Status {
    // SAFETY: the state's and the array's contract is ours.
    let call = |inst: &mut Instance<M>| ok(unsafe { boundary::deserialize_state(inst, bytes, size, state) });
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi3DeserializeFMUState", call) }
}

/// The functions of capabilities this FMU declares it lacks still exist, and say so.
///
/// # Safety
/// `c` as in [`with_instance`].
pub unsafe fn unsupported<M: Model>(c: Fmi3Instance, function: &str, why: &str) -> Fmi3Status {
    let call = |_: &mut Instance<M>| -> CallResult<Fmi3Status> { Err(format!("not supported: {why}")) };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, function, call) }
}

pub const NO_EVENT_MODE: &str = "this Co-Simulation FMU has no event mode (hasEventMode = false)";
pub const NO_CLOCKS: &str = "this FMU has no clocks";
pub const NO_DERIVATIVES: &str = "providesDirectionalDerivatives = false and providesAdjointDerivatives = false";
pub const NO_OUTPUT_DERIVATIVES: &str = "maxOutputDerivativeOrder = 0";
pub const NO_DEPENDENCIES: &str = "the dependencies are in modelDescription.xml's ModelStructure";
pub const NO_CONFIGURATION: &str = "this FMU has no structural parameters";
pub const NOT_MODEL_EXCHANGE: &str = "this is a Co-Simulation FMU only";
pub const NOT_SCHEDULED: &str = "this FMU does not provide Scheduled Execution";
