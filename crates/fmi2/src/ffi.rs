//! The FMI 2.0 C functions, generic over the model. [`crate::export_fmi2!`] instantiates
//! each one under its standard symbol name. Every function checks its pointers, catches
//! panics (none may unwind into the importer) and logs why it failed.

use crate::description::BaseType;
use crate::instance::{CallResult, Instance, allowed};
use crate::logging::Logger;
use crate::model::Model;
use crate::snapshot::Snapshot;
use crate::types::*;
use std::any::Any;
use std::ffi::{CStr, CString};
use std::panic::{AssertUnwindSafe, catch_unwind};

fn panic_text(payload: &(dyn Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("unknown panic")
}

/// Runs `f` on the instance behind `c`, turning errors into a logged fmi2Error and a panic
/// into a logged fmi2Fatal that leaves the instance unusable.
///
/// # Safety
/// `c` is NULL or a pointer returned by [`instantiate`] for the same `M` and not yet freed.
unsafe fn with_instance<M: Model>(
    c: Fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Instance<M>) -> CallResult<Fmi2Status>,
) -> Fmi2Status {
    if c.is_null() {
        return Fmi2Status::Error;
    }
    let instance = c.cast::<Instance<M>>();
    // SAFETY: by the contract above; FMI forbids concurrent calls on one instance.
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let instance = unsafe { &mut *instance };
        instance.log_call(function);
        f(instance)
    }));
    let instance = unsafe { &mut *instance };
    match outcome {
        Ok(Ok(status)) => status,
        Ok(Err(message)) => {
            instance.log_error(function, &message);
            Fmi2Status::Error
        }
        Err(payload) => {
            instance.poison();
            instance.log_error(
                function,
                &format!("internal error, the instance is unusable: {}", panic_text(&*payload)),
            );
            Fmi2Status::Fatal
        }
    }
}

/// # Safety
/// `p` is NULL or points to `n` readable elements that live for `'a`.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("{what} is NULL but its length is {n}"))
    } else {
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// # Safety
/// As [`slice`], writable.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> CallResult<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("{what} is NULL but its length is {n}"))
    } else {
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// # Safety
/// `s` is NULL or a NUL-terminated string.
unsafe fn string<'a>(s: Fmi2String, what: &str) -> CallResult<&'a str> {
    if s.is_null() {
        return Err(format!("{what} is NULL"));
    }
    unsafe { CStr::from_ptr(s) }
        .to_str()
        .map_err(|_| format!("{what} is not valid UTF-8"))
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
/// The pointer arguments follow fmi2Instantiate's contract (each may be NULL).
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
    let outcome = catch_unwind(|| {
        let callbacks = unsafe { *functions };
        let name = match unsafe { string(instance_name, "instanceName") } {
            Ok(name) => CString::new(name).unwrap_or_default(),
            Err(message) => {
                Logger::new(&callbacks, CString::default(), true).error(&format!("fmi2Instantiate: {message}"));
                return std::ptr::null_mut();
            }
        };
        let guid = match unsafe { string(guid, "fmuGUID") } {
            Ok(guid) => guid,
            Err(message) => {
                Logger::new(&callbacks, name, true).error(&format!("fmi2Instantiate: {message}"));
                return std::ptr::null_mut();
            }
        };
        match Instance::<M>::new(
            name,
            guid,
            fmu_type == FMI2_CO_SIMULATION,
            &callbacks,
            logging_on != FMI2_FALSE,
        ) {
            Ok(instance) => Box::into_raw(Box::new(instance)).cast(),
            Err((logger, message)) => {
                logger.error(&format!("fmi2Instantiate: {message}"));
                std::ptr::null_mut()
            }
        }
    });
    outcome.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is NULL or a live instance of `M`; it is dangling afterwards.
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    if !c.is_null() {
        let _ = catch_unwind(|| drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) }));
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `categories` holds `n` strings.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetDebugLogging", |inst| {
            let raw = slice(categories, n, "categories")?;
            let names = raw
                .iter()
                .map(|&s| string(s, "a category name"))
                .collect::<CallResult<Vec<_>>>()?;
            ok(inst.set_debug_logging(logging_on != FMI2_FALSE, &names))
        })
    }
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
    unsafe {
        with_instance::<M>(c, "fmi2SetupExperiment", |inst| {
            ok(inst.setup_experiment(start_time, (stop_time_defined != FMI2_FALSE).then_some(stop_time)))
        })
    }
}

macro_rules! simple_call {
    ($(#[$doc:meta])* $name:ident, $c_name:literal, $method:ident) => {
        $(#[$doc])*
        /// # Safety
        /// `c` is NULL or a live instance of `M`.
        pub unsafe fn $name<M: Model>(c: Fmi2Component) -> Fmi2Status {
            unsafe { with_instance::<M>(c, $c_name, |inst| ok(inst.$method())) }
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
    unsafe {
        with_instance::<M>(c, "fmi2DoStep", |inst| {
            ok(inst.do_step(current_communication_point, communication_step_size))
        })
    }
}

macro_rules! getter {
    ($name:ident, $c_name:literal, $fmi_type:ty, $base:expr, |$values:ident, $index:ident| $read:expr) => {
        /// # Safety
        /// `c` as in [`with_instance`]; `vr` and `value` hold `nvr` elements.
        pub unsafe fn $name<M: Model>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *mut $fmi_type,
        ) -> Fmi2Status {
            unsafe {
                with_instance::<M>(c, $c_name, |inst| {
                    inst.require_get()?;
                    let vrs = slice(vr, nvr, "vr")?;
                    let out = slice_mut(value, nvr, "value")?;
                    for (&r, slot) in vrs.iter().zip(out.iter_mut()) {
                        let $index = inst.get_index($base, r)?;
                        let $values = inst.values();
                        *slot = $read;
                    }
                    Ok(Fmi2Status::Ok)
                })
            }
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

/// # Safety
/// `c` as in [`with_instance`]; `vr` and `value` hold `nvr` elements.
pub unsafe fn set_real<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetReal", |inst| {
            ok(inst.set_real(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?))
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `vr` and `value` hold `nvr` elements.
pub unsafe fn set_integer<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetInteger", |inst| {
            ok(inst.set_integer(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?))
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `vr` and `value` hold `nvr` elements.
pub unsafe fn set_boolean<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetBoolean", |inst| {
            ok(inst.set_boolean(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?))
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `vr` and `value` hold `nvr` elements, strings NUL-terminated.
pub unsafe fn set_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetString", |inst| {
            let strings = slice(value, nvr, "value")?
                .iter()
                .map(|&s| string(s, "a String value").map(|s| CString::new(s).unwrap_or_default()))
                .collect::<CallResult<Vec<_>>>()?;
            ok(inst.set_string(slice(vr, nvr, "vr")?, &strings))
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` points to NULL or to a state of this FMU.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetFMUstate", |inst| {
            if state.is_null() {
                return Err("FMUstate is NULL".into());
            }
            if (*state).is_null() {
                *state = Box::into_raw(Box::new(inst.snapshot()?)).cast();
            } else {
                inst.snapshot_into(&mut *(*state).cast::<Snapshot<M>>())?;
            }
            inst.event_log(&format!("FMU state saved (t = {})", inst.time_s()));
            Ok(Fmi2Status::Ok)
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` is NULL or a state of this FMU.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetFMUstate", |inst| {
            if state.is_null() {
                return Err("FMUstate is NULL".into());
            }
            ok(inst.restore(&*state.cast::<Snapshot<M>>()))
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` is NULL or points to NULL or a state of this FMU.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2FreeFMUstate", |_| {
            if !state.is_null() && !(*state).is_null() {
                drop(Box::from_raw((*state).cast::<Snapshot<M>>()));
                *state = std::ptr::null_mut();
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` a state of this FMU; `size` writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SerializedFMUstateSize", |inst| {
            inst.require(allowed::ANY_BUT_FATAL)?;
            if state.is_null() || size.is_null() {
                return Err("FMUstate or size is NULL".into());
            }
            *size = (*state.cast::<Snapshot<M>>()).to_bytes().len();
            Ok(Fmi2Status::Ok)
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `state` a state of this FMU; `bytes` holds `size` bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SerializeFMUstate", |inst| {
            inst.require(allowed::ANY_BUT_FATAL)?;
            if state.is_null() {
                return Err("FMUstate is NULL".into());
            }
            let encoded = (*state.cast::<Snapshot<M>>()).to_bytes();
            if size < encoded.len() {
                return Err(format!(
                    "size = {size} is smaller than the {} bytes fmi2SerializedFMUstateSize reported",
                    encoded.len()
                ));
            }
            let out = slice_mut(bytes.cast::<u8>(), encoded.len(), "serializedState")?;
            out.copy_from_slice(&encoded);
            Ok(Fmi2Status::Ok)
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `bytes` holds `size` bytes; `state` points to NULL or a
/// state of this FMU.
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2DeSerializeFMUstate", |inst| {
            inst.require(allowed::ANY_BUT_FATAL)?;
            if state.is_null() {
                return Err("FMUstate is NULL".into());
            }
            let snapshot = Snapshot::<M>::from_bytes(slice(bytes.cast::<u8>(), size, "serializedState")?)?;
            if (*state).is_null() {
                *state = Box::into_raw(Box::new(snapshot)).cast();
            } else {
                *(*state).cast::<Snapshot<M>>() = snapshot;
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// The functions this FMU declares it does not provide (capability flags false) still
/// exist, and say so.
///
/// # Safety
/// `c` as in [`with_instance`].
pub unsafe fn unsupported<M: Model>(c: Fmi2Component, function: &str, why: &str) -> Fmi2Status {
    unsafe { with_instance::<M>(c, function, |_| Err(format!("not supported: {why}"))) }
}

/// # Safety
/// `c` as in [`with_instance`]; `value` writable.
pub unsafe fn get_real_status<M: Model>(c: Fmi2Component, kind: Fmi2StatusKind, value: *mut f64) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetRealStatus", |inst| {
            inst.require(allowed::STATUS)?;
            if kind != FMI2_LAST_SUCCESSFUL_TIME {
                return Err(format!(
                    "status kind {kind} has no Real value (only fmi2LastSuccessfulTime)"
                ));
            }
            *slice_mut(value, 1, "value")?.first_mut().ok_or("value is NULL")? = inst.time_s();
            Ok(Fmi2Status::Ok)
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `value` writable.
pub unsafe fn get_boolean_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetBooleanStatus", |inst| {
            inst.require(allowed::STATUS)?;
            if kind != FMI2_TERMINATED {
                return Err(format!("status kind {kind} has no Boolean value (only fmi2Terminated)"));
            }
            // The models never ask the master to end the simulation.
            *slice_mut(value, 1, "value")?.first_mut().ok_or("value is NULL")? = FMI2_FALSE;
            Ok(Fmi2Status::Ok)
        })
    }
}

pub const NOT_ASYNC: &str = "this FMU completes every fmi2DoStep before returning (canRunAsynchronuously = false)";
pub const NO_DERIVATIVES: &str = "providesDirectionalDerivative = false";
pub const NO_INPUT_DERIVATIVES: &str = "canInterpolateInputs = false";
pub const NO_OUTPUT_DERIVATIVES: &str = "maxOutputDerivativeOrder = 0";
