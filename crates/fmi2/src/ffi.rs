//! The FMI 2.0 C functions, generic over the model. [`crate::export_fmi2!`] instantiates
//! each one under its standard symbol name. Every function checks its pointers, catches
//! panics (none may unwind into the importer) and logs why it failed; what does not depend
//! on the standard is `fmi_core::boundary`'s.

use crate::description::BaseType;
use crate::instance::{CallResult, Instance, allowed};
use crate::model::Model;
use crate::sink::{STANDARD, fmi2_status, sink};
use crate::types::*;
use fmi_core::boundary::{self, guarded, pairs};

/// Runs `f` on the instance behind `c`, turning errors into a logged fmi2Error and a panic
/// into a logged fmi2Fatal that leaves the instance unusable.
///
/// # Safety
/// `c` is NULL or a pointer returned by [`instantiate`] for the same `M` and not yet freed.
/// No other call uses that instance until this one returns: FMI 2.0 allows no concurrent
/// calls on one instance, and the importer's logger callback must not call back into it.
unsafe fn with_instance<M: Model>(
    c: Fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Instance<M>) -> CallResult<Fmi2Status>,
) -> Fmi2Status {
    // SAFETY: the contract is the same as `boundary::with_instance`'s.
    unsafe { boundary::with_instance(c, function, f, Fmi2Status::Error, Fmi2Status::Fatal) }
}

fn ok(result: CallResult) -> CallResult<Fmi2Status> {
    result.map(|()| Fmi2Status::Ok)
}

pub fn get_types_platform() -> Fmi2String {
    FMI2_TYPES_PLATFORM.as_ptr()
}

pub fn get_version() -> Fmi2String {
    FMI2_VERSION.as_ptr()
}

/// # Safety
/// The pointer arguments follow fmi2Instantiate's contract: `instance_name` and `guid` are
/// NULL or NUL-terminated strings, `functions` is NULL or points to an
/// fmi2CallbackFunctions, all valid until this call returns.
pub unsafe fn instantiate<M: Model>(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    guid: Fmi2String,
    _resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    // Without the callbacks struct there is nobody to tell why; the standard makes it
    // mandatory, so refuse. The resource location is unused: the models need no files.
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    guarded(std::ptr::null_mut(), || {
        // SAFETY: `functions` is not NULL (checked above) and points to the importer's
        // fmi2CallbackFunctions (the contract), whose layout `fmi2-sys` matches. Any
        // pointer-sized value is valid for its `Option<fn>` and pointer members. The copy
        // is taken now, so the struct need not outlive this call.
        let callbacks = unsafe { *functions };
        let refusal = (fmu_type != FMI2_CO_SIMULATION).then(|| {
            format!(
                "{} is a Co-Simulation FMU only; fmuType ModelExchange is not supported",
                M::INFO.model_identifier
            )
        });
        // SAFETY: `instance_name` and `guid` are NULL or NUL-terminated for this call (the
        // contract), which is all `boundary::instantiate` reads of them.
        unsafe {
            boundary::instantiate::<M>(
                &STANDARD,
                instance_name,
                guid,
                refusal,
                || sink(&callbacks),
                logging_on != FMI2_FALSE,
            )
        }
    })
}

/// # Safety
/// `c` is NULL or a pointer returned by [`instantiate`] for the same `M` and not yet freed,
/// and no other call uses it now or later; it is dangling afterwards.
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    if !c.is_null() {
        // SAFETY: `c` is not NULL (checked above), so it is the `Box<Instance<M>>` that
        // `instantiate` leaked and not yet freed (the contract). No call uses it after
        // fmi2FreeInstance, so the box may take it back.
        guarded((), || drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) }));
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `categories` is NULL or holds `n` pointers, each NULL or a
/// NUL-terminated string, valid until this call returns.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> {
        // SAFETY: `categories` is NULL or holds `n` strings for this call (the contract);
        // the names are only read before the call returns.
        let names = unsafe { boundary::strings(categories, n, "categories") }?;
        ok(inst.set_debug_logging(logging_on != FMI2_FALSE, &names))
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi2SetDebugLogging", call) }
}

/// # Safety
/// `c` as in [`with_instance`].
pub unsafe fn setup_experiment<M: Model>(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> Fmi2Status {
    // The models integrate with their own fixed step, so a tolerance has nothing to act on.
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> {
        ok(inst.setup_experiment(start_time, (stop_time_defined != FMI2_FALSE).then_some(stop_time)))
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi2SetupExperiment", call) }
}

macro_rules! simple_call {
    ($(#[$doc:meta])* $name:ident, $c_name:literal, $method:ident) => {
        $(#[$doc])*
        /// # Safety
        /// `c` as in [`with_instance`].
        pub unsafe fn $name<M: Model>(c: Fmi2Component) -> Fmi2Status {
            let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> { ok(inst.$method()) };
            // SAFETY: `c` meets `with_instance`'s contract, which is ours.
            unsafe { with_instance::<M>(c, $c_name, call) }
        }
    };
}

simple_call!(
    enter_initialization_mode,
    "fmi2EnterInitializationMode",
    enter_initialization_mode
);
simple_call!(
    exit_initialization_mode,
    "fmi2ExitInitializationMode",
    exit_initialization_mode
);
simple_call!(terminate, "fmi2Terminate", terminate);
simple_call!(reset, "fmi2Reset", reset);

/// # Safety
/// `c` as in [`with_instance`].
pub unsafe fn do_step<M: Model>(
    c: Fmi2Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> {
        inst.do_step(current_communication_point, communication_step_size)
            .map(fmi2_status)
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi2DoStep", call) }
}

macro_rules! getter {
    ($name:ident, $c_name:literal, $fmi_type:ty, $base:expr, |$values:ident, $index:ident| $read:expr) => {
        /// # Safety
        /// `c` as in [`with_instance`]; `vr` and `value` are NULL or hold `nvr` elements,
        /// valid until this call returns, and do not overlap; `value` is writable.
        pub unsafe fn $name<M: Model>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *mut $fmi_type,
        ) -> Fmi2Status {
            let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> {
                let read = |inst: &Instance<M>, r: u32| {
                    boundary::stored(inst, $base, r, |v: &crate::Variable, $values: &crate::Values| {
                        let $index = v.index;
                        Ok($read)
                    })
                };
                // SAFETY: the arrays' contract is ours.
                ok(unsafe { boundary::get(inst, vr, value, nvr, read) })
            };
            // SAFETY: `c` meets `with_instance`'s contract, which is ours.
            unsafe { with_instance::<M>(c, $c_name, call) }
        }
    };
}

getter!(get_real, "fmi2GetReal", Fmi2Real, BaseType::Real, |v, i| v.real[i]);
getter!(get_integer, "fmi2GetInteger", Fmi2Integer, BaseType::Integer, |v, i| v
    .integer[i]);
getter!(get_boolean, "fmi2GetBoolean", Fmi2Boolean, BaseType::Boolean, |v, i| {
    Fmi2Boolean::from(v.boolean[i])
});
// The pointers stay valid until the next call that changes the instance, as FMI requires.
getter!(get_string, "fmi2GetString", Fmi2String, BaseType::String, |v, i| v
    .string[i]
    .as_ptr());

macro_rules! setter {
    ($name:ident, $c_name:literal, $fmi_type:ty, $method:ident) => {
        /// # Safety
        /// `c` as in [`with_instance`]; `vr` and `value` are NULL or hold `nvr` elements,
        /// valid until this call returns.
        pub unsafe fn $name<M: Model>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *const $fmi_type,
        ) -> Fmi2Status {
            let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> {
                // SAFETY: the arrays' contract is ours.
                let (vrs, values) = unsafe { pairs(vr, value, nvr) }?;
                ok(inst.$method(vrs, values))
            };
            // SAFETY: `c` meets `with_instance`'s contract, which is ours.
            unsafe { with_instance::<M>(c, $c_name, call) }
        }
    };
}

setter!(set_real, "fmi2SetReal", Fmi2Real, set_real);
setter!(set_integer, "fmi2SetInteger", Fmi2Integer, set_integer);
setter!(set_boolean, "fmi2SetBoolean", Fmi2Boolean, set_boolean);

/// # Safety
/// `c` as in [`with_instance`]; `vr` and `value` are NULL or hold `nvr` elements, valid
/// until this call returns; each `value` entry is NULL or a NUL-terminated string.
pub unsafe fn set_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> {
        // SAFETY: `value` is NULL or holds `nvr` strings for this call (the contract); they
        // are copied at once.
        let strings = unsafe { boundary::owned_strings(value, nvr) }?;
        // SAFETY: `vr` is NULL or holds `nvr` elements for this call (the contract).
        let vrs = unsafe { boundary::slice(vr, nvr, "vr") }?;
        ok(inst.set_string(vrs, &strings))
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi2SetString", call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` is NULL or points to the importer's writable
/// fmi2FMUstate, which holds NULL or a live state. A live state is a pointer that this
/// function or [`de_serialize_fmu_state`] stored for the same `M`, that [`free_fmu_state`]
/// has not freed, and that no other call uses meanwhile (FMI 2.0: a non-NULL `*FMUstate`
/// is a state this FMU returned before).
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> {
        // SAFETY: the state's and the arrays' contract is ours.
        ok(unsafe { boundary::get_state(inst, state) })
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi2GetFMUstate", call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` is NULL or a live state (see [`get_fmu_state`]).
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> {
        // SAFETY: the state's and the arrays' contract is ours.
        ok(unsafe { boundary::set_state(inst, state) })
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi2SetFMUstate", call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` is NULL or points to the importer's writable
/// fmi2FMUstate, which holds NULL or a live state (see [`get_fmu_state`]). That state is
/// dangling afterwards.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    let call = |_: &mut Instance<M>| -> CallResult<Fmi2Status> {
        // SAFETY: the state's contract is ours.
        ok(unsafe { boundary::free_state::<M>(state) })
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi2FreeFMUstate", call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` is NULL or a live state (see [`get_fmu_state`]);
/// `size` is NULL or points to a writable size_t.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> {
        // SAFETY: the state's and the arrays' contract is ours.
        ok(unsafe { boundary::state_size(inst, state, size) })
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi2SerializedFMUstateSize", call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` is NULL or a live state (see [`get_fmu_state`]);
/// `bytes` is NULL or holds `size` writable bytes that nothing else uses during this call.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> {
        // SAFETY: the state's and the arrays' contract is ours.
        ok(unsafe { boundary::serialize_state(inst, state, bytes.cast::<u8>(), size) })
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi2SerializeFMUstate", call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `bytes` is NULL or holds `size` bytes, valid until this call
/// returns; `state` is NULL or points to the importer's writable fmi2FMUstate, which holds
/// NULL or a live state (see [`get_fmu_state`]).
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> {
        // SAFETY: the state's and the arrays' contract is ours.
        ok(unsafe { boundary::deserialize_state(inst, bytes.cast::<u8>(), size, state) })
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi2DeSerializeFMUstate", call) }
}

/// The functions this FMU declares it does not provide (capability flags false) still
/// exist, and say so.
///
/// # Safety
/// `c` as in [`with_instance`].
pub unsafe fn unsupported<M: Model>(c: Fmi2Component, function: &str, why: &str) -> Fmi2Status {
    let call = |_: &mut Instance<M>| -> CallResult<Fmi2Status> { Err(format!("not supported: {why}")) };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, function, call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `value` is NULL or points to a writable fmi2Real.
pub unsafe fn get_real_status<M: Model>(c: Fmi2Component, kind: Fmi2StatusKind, value: *mut f64) -> Fmi2Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> {
        inst.require(allowed::STATUS)?;
        if kind != FMI2_LAST_SUCCESSFUL_TIME {
            return Err(format!(
                "status kind {kind} has no Real value (only fmi2LastSuccessfulTime)"
            ));
        }
        // SAFETY: `value` is NULL or points to one writable fmi2Real (the contract);
        // `slice_mut` checks NULL.
        let out = unsafe { boundary::slice_mut(value, 1, "value") }?;
        *out.first_mut().ok_or("value is NULL")? = inst.last_successful_time_s();
        Ok(Fmi2Status::Ok)
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi2GetRealStatus", call) }
}

/// # Safety
/// `c` as in [`with_instance`]; `value` is NULL or points to a writable fmi2Boolean.
pub unsafe fn get_boolean_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    let call = |inst: &mut Instance<M>| -> CallResult<Fmi2Status> {
        inst.require(allowed::STATUS)?;
        if kind != FMI2_TERMINATED {
            return Err(format!("status kind {kind} has no Boolean value (only fmi2Terminated)"));
        }
        // SAFETY: `value` is NULL or points to one writable fmi2Boolean (the contract);
        // `slice_mut` checks NULL.
        let out = unsafe { boundary::slice_mut(value, 1, "value") }?;
        *out.first_mut().ok_or("value is NULL")? = if inst.terminated() { FMI2_TRUE } else { FMI2_FALSE };
        Ok(Fmi2Status::Ok)
    };
    // SAFETY: `c` meets `with_instance`'s contract, which is ours.
    unsafe { with_instance::<M>(c, "fmi2GetBooleanStatus", call) }
}

pub const NOT_ASYNC: &str = "this FMU completes every fmi2DoStep before returning (canRunAsynchronuously = false)";
pub const NO_DERIVATIVES: &str = "providesDirectionalDerivative = false";
pub const NO_INPUT_DERIVATIVES: &str = "canInterpolateInputs = false";
pub const NO_OUTPUT_DERIVATIVES: &str = "maxOutputDerivativeOrder = 0";
