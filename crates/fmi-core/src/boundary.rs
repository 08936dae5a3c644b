//! The C boundary both adapters share: checked pointers and strings, panics caught at
//! every entry, and the calls whose logic does not depend on the standard (the values'
//! get and set loops, the FMU state's life cycle). An adapter keeps only its C signatures
//! and its status codes.

use crate::description::{BaseType, Variable};
use crate::instance::{CallResult, Instance, Standard, allowed};
use crate::logging::{Logger, Sink};
use crate::model::Model;
use crate::snapshot::Snapshot;
use crate::values::Values;
use std::any::Any;
use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

fn panic_text(payload: &(dyn Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("unknown panic")
}

/// Runs `f` on the instance behind `c`: an error is logged and answered with `error`, a
/// panic is logged, leaves the instance unusable and is answered with `fatal`. Reporting
/// is guarded too: a panic there (a panic payload whose own drop panics) poisons the
/// instance and answers `fatal`, without a message; nothing unwinds into the importer.
///
/// # Safety
/// `c` is NULL or a pointer the adapter's instantiation returned (a boxed `Instance<M>`
/// for the same `M`) and not yet freed. No other call uses that instance until this one
/// returns: neither standard allows concurrent calls on one instance, and the importer's
/// logger callback must not call back into it.
pub unsafe fn with_instance<M: Model, R: Copy>(
    c: *mut c_void,
    function: &str,
    f: impl FnOnce(&mut Instance<M>) -> CallResult<R>,
    error: R,
    fatal: R,
) -> R {
    if c.is_null() {
        return error;
    }
    let instance = c.cast::<Instance<M>>();
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` is not NULL (checked above), so by the contract it points to a live
        // `Instance<M>` that nothing else uses during this call: this is the only reference.
        let instance = unsafe { &mut *instance };
        instance.log_call(function);
        f(instance)
    }));
    let reported = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: as above. The first closure's reference ended with it, also on a panic,
        // and unwinding leaves every field a valid value (the instance is poisoned below).
        let instance = unsafe { &mut *instance };
        match outcome {
            Ok(Ok(status)) => status,
            Ok(Err(message)) => {
                instance.log_error(function, &message);
                error
            }
            Err(payload) => {
                instance.poison();
                instance.log_error(
                    function,
                    &format!("internal error, the instance is unusable: {}", panic_text(&*payload)),
                );
                fatal
            }
        }
    }));
    reported.unwrap_or_else(|payload| {
        // A second panic's payload is not dropped: its drop could panic once more.
        std::mem::forget(payload);
        // SAFETY: as above; the reporting closure's reference ended with it.
        unsafe { &mut *instance }.poison();
        fatal
    })
}

/// Runs `f`, turning a panic into `fallback` (for the calls that have no instance yet).
/// The panic's payload is not dropped: its drop could panic again, outside any guard.
pub fn guarded<R>(fallback: R, f: impl FnOnce() -> R) -> R {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        std::mem::forget(payload);
        fallback
    })
}

/// Instantiation once the adapter has read its own arguments: the instance name, then
/// `refusal` (why those arguments refuse an instance, if they do), then the token, each
/// failure logged under the standard's instantiate call through a logger on `sink()`
/// (errors are reported whatever `logging_on` says). The boxed instance, or NULL.
///
/// # Safety
/// `instance_name` and `token` are NULL or NUL-terminated strings valid until the call
/// returns.
pub unsafe fn instantiate<M: Model>(
    standard: &'static Standard,
    instance_name: *const c_char,
    token: *const c_char,
    refusal: Option<String>,
    sink: impl Fn() -> Option<Box<dyn Sink>>,
    logging_on: bool,
) -> *mut c_void {
    let refuse = |name: CString, message: &str| {
        Logger::new(sink(), name, true, M::INFO.log_categories)
            .error(&format!("{}: {message}", standard.instantiate_call));
        std::ptr::null_mut()
    };
    // SAFETY: `instance_name` is NULL or NUL-terminated (the contract); `string` checks
    // NULL. The name is copied into a CString before this call returns.
    let name = match unsafe { string(instance_name, "instanceName") } {
        Ok(name) => CString::new(name).unwrap_or_default(),
        Err(message) => return refuse(CString::default(), &message),
    };
    if let Some(message) = refusal {
        return refuse(name, &message);
    }
    // SAFETY: `token` is NULL or NUL-terminated (the contract); `string` checks NULL.
    // `Instance::new` only compares and prints it, so it is not kept past this call.
    let token = match unsafe { string(token, standard.token_argument) } {
        Ok(token) => token,
        Err(message) => return refuse(name, &message),
    };
    match Instance::<M>::new(standard, name, token, sink(), logging_on) {
        Ok(instance) => Box::into_raw(Box::new(instance)).cast(),
        Err((logger, message)) => {
            logger.error(&format!(
                "{}: {} {message}",
                standard.instantiate_call, standard.token_name
            ));
            std::ptr::null_mut()
        }
    }
}

/// # Safety
/// `p` is NULL or points to `n` initialized, aligned elements that stay valid and are not
/// written for `'a`. The callers keep `'a` within the FMI call that passed `p`.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("{what} is NULL but its length is {n}"))
    } else {
        // SAFETY: `p` is not NULL (checked above) and points to `n` valid elements for `'a`
        // (the contract). An array that exists spans at most isize::MAX bytes.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// # Safety
/// As [`slice`], writable, and nothing else reads or writes the elements for `'a`.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> CallResult<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("{what} is NULL but its length is {n}"))
    } else {
        // SAFETY: `p` is not NULL (checked above) and points to `n` valid, writable elements
        // that only this slice accesses for `'a` (the contract).
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// # Safety
/// `s` is NULL or a NUL-terminated string that stays valid and is not written for `'a`.
/// The callers keep `'a` within the FMI call that passed `s`.
pub unsafe fn string<'a>(s: *const c_char, what: &str) -> CallResult<&'a str> {
    if s.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: `s` is not NULL (checked above) and NUL-terminated, valid for `'a` (the
    // contract).
    unsafe { CStr::from_ptr(s) }
        .to_str()
        .map_err(|_| format!("{what} is not valid UTF-8"))
}

/// The names of a SetDebugLogging call.
///
/// # Safety
/// `categories` is NULL or holds `n` pointers, each NULL or a NUL-terminated string, valid
/// for `'a`.
pub unsafe fn strings<'a>(categories: *const *const c_char, n: usize, what: &str) -> CallResult<Vec<&'a str>> {
    // SAFETY: the contract is `slice`'s; it checks NULL.
    let raw = unsafe { slice(categories, n, what) }?;
    raw.iter()
        // SAFETY: each entry is NULL or NUL-terminated for `'a` (the contract); `string`
        // checks NULL.
        .map(|&s| unsafe { string(s, what) })
        .collect()
}

/// The values of a Set call on strings, copied.
///
/// # Safety
/// As [`strings`].
pub unsafe fn owned_strings(value: *const *const c_char, n: usize) -> CallResult<Vec<CString>> {
    // SAFETY: the contract is ours.
    let texts = unsafe { strings(value, n, "value") }?;
    Ok(texts.into_iter().map(|s| CString::new(s).unwrap_or_default()).collect())
}

/// A Get call: for each value reference of `vr`, `read` gives its value now (see
/// [`stored`]).
///
/// # Safety
/// `vr` and `value` are NULL or hold `nvr` elements, valid until the call returns, and do
/// not overlap; `value` is writable and nothing else uses it meanwhile.
pub unsafe fn get<M: Model, T>(
    inst: &mut Instance<M>,
    vr: *const u32,
    value: *mut T,
    nvr: usize,
    read: impl Fn(&Instance<M>, u32) -> CallResult<T>,
) -> CallResult {
    inst.require_get()?;
    // SAFETY: `vr` is NULL or holds `nvr` value references for this call (the contract);
    // `slice` checks NULL.
    let vrs = unsafe { slice(vr, nvr, "vr") }?;
    // SAFETY: `value` is NULL or holds `nvr` writable elements apart from `vr` (the
    // contract), so this is their only reference; `slice_mut` checks NULL.
    let out = unsafe { slice_mut(value, nvr, "value") }?;
    for (&r, slot) in vrs.iter().zip(out.iter_mut()) {
        *slot = read(inst, r)?;
    }
    Ok(())
}

/// The value of the variable `vr` among those of `base_type`, as `read` takes it from the
/// values the importer may read now: what most Get calls read.
#[inline]
pub fn stored<M: Model, T>(
    inst: &Instance<M>,
    base_type: BaseType,
    vr: u32,
    read: impl Fn(&Variable, &Values) -> CallResult<T>,
) -> CallResult<T> {
    read(inst.variable(base_type, vr)?, inst.values())
}

/// A Set call's two arrays, checked.
///
/// # Safety
/// `vr` and `value` are NULL or hold `nvr` elements, valid until the call returns.
pub unsafe fn pairs<'a, T>(vr: *const u32, value: *const T, nvr: usize) -> CallResult<(&'a [u32], &'a [T])> {
    // SAFETY: as the contract says; `slice` checks NULL.
    Ok(unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) })
}

/// GetFMUState. A live state is a pointer that [`get_state`] or [`deserialize_state`]
/// stored for the same `M`, that [`free_state`] has not freed, and that no other call uses
/// meanwhile (a non-NULL `*state` is a state this FMU returned before).
///
/// # Safety
/// `state` is NULL or points to the importer's writable FMU state pointer, which holds
/// NULL or a live state.
pub unsafe fn get_state<M: Model>(inst: &mut Instance<M>, state: *mut *mut c_void) -> CallResult {
    if state.is_null() {
        return Err("FMUstate is NULL".into());
    }
    // SAFETY: `state` is not NULL (checked above) and points to a readable pointer (the
    // contract).
    let current = unsafe { *state };
    if current.is_null() {
        let fresh: *mut c_void = Box::into_raw(Box::new(inst.snapshot()?)).cast();
        // SAFETY: `state` is not NULL (checked above) and writable (the contract).
        unsafe { *state = fresh };
    } else {
        // SAFETY: a non-NULL `*state` is a live state (the contract): a boxed
        // `Snapshot<M>` that nothing else references during this call.
        let target = unsafe { &mut *current.cast::<Snapshot<M>>() };
        inst.snapshot_into(target)?;
    }
    inst.event_log(&format!("FMU state saved (t = {})", inst.time_s()));
    Ok(())
}

/// SetFMUState.
///
/// # Safety
/// `state` is NULL or a live state (see [`get_state`]).
pub unsafe fn set_state<M: Model>(inst: &mut Instance<M>, state: *mut c_void) -> CallResult {
    if state.is_null() {
        return Err("FMUstate is NULL".into());
    }
    // SAFETY: `state` is not NULL (checked above), so it is a live state (the contract):
    // a boxed `Snapshot<M>` that nothing writes during this call.
    let snapshot = unsafe { &*state.cast::<Snapshot<M>>() };
    inst.restore(snapshot)
}

/// FreeFMUState.
///
/// # Safety
/// `state` is NULL or points to the importer's writable FMU state pointer, which holds
/// NULL or a live state (see [`get_state`]). That state is dangling afterwards.
pub unsafe fn free_state<M: Model>(state: *mut *mut c_void) -> CallResult {
    // SAFETY: `*state` is read only if `state` is not NULL (checked first); then it points
    // to a readable pointer (the contract).
    if !state.is_null() && !unsafe { (*state).is_null() } {
        // SAFETY: a non-NULL `*state` is a live state (the contract): the leaked
        // `Box<Snapshot<M>>`, which the importer gives up with this call.
        drop(unsafe { Box::from_raw((*state).cast::<Snapshot<M>>()) });
        // SAFETY: `state` is not NULL (checked above) and writable (the contract).
        unsafe { *state = std::ptr::null_mut() };
    }
    Ok(())
}

/// SerializedFMUStateSize.
///
/// # Safety
/// `state` is NULL or a live state (see [`get_state`]); `size` is NULL or points to a
/// writable size_t.
pub unsafe fn state_size<M: Model>(inst: &mut Instance<M>, state: *mut c_void, size: *mut usize) -> CallResult {
    inst.require(allowed::ANY_BUT_FATAL)?;
    if state.is_null() || size.is_null() {
        return Err("FMUstate or size is NULL".into());
    }
    // SAFETY: `state` is not NULL (checked above), so it is a live state (the contract): a
    // boxed `Snapshot<M>` that nothing writes during this call.
    let snapshot = unsafe { &*state.cast::<Snapshot<M>>() };
    let n = snapshot.to_bytes(inst.standard()).len();
    // SAFETY: `size` is not NULL (checked above) and writable (the contract).
    unsafe { *size = n };
    Ok(())
}

/// SerializeFMUState.
///
/// # Safety
/// `state` is NULL or a live state (see [`get_state`]); `bytes` is NULL or holds `size`
/// writable bytes that nothing else uses during this call.
pub unsafe fn serialize_state<M: Model>(
    inst: &mut Instance<M>,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> CallResult {
    inst.require(allowed::ANY_BUT_FATAL)?;
    if state.is_null() {
        return Err("FMUstate is NULL".into());
    }
    // SAFETY: `state` is not NULL (checked above), so it is a live state (the contract): a
    // boxed `Snapshot<M>` that nothing writes during this call.
    let snapshot = unsafe { &*state.cast::<Snapshot<M>>() };
    let encoded = snapshot.to_bytes(inst.standard());
    if size < encoded.len() {
        return Err(format!(
            "size = {size} is smaller than the {} bytes the serialized state size call reported",
            encoded.len()
        ));
    }
    // SAFETY: `bytes` is NULL or holds `size` writable bytes used by nothing else (the
    // contract), and `encoded.len() <= size` (checked above); `slice_mut` checks NULL.
    let out = unsafe { slice_mut(bytes, encoded.len(), "serializedState") }?;
    out.copy_from_slice(&encoded);
    Ok(())
}

/// DeSerializeFMUState.
///
/// # Safety
/// `bytes` is NULL or holds `size` bytes, valid until the call returns; `state` is NULL or
/// points to the importer's writable FMU state pointer, which holds NULL or a live state
/// (see [`get_state`]).
pub unsafe fn deserialize_state<M: Model>(
    inst: &mut Instance<M>,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> CallResult {
    inst.require(allowed::ANY_BUT_FATAL)?;
    if state.is_null() {
        return Err("FMUstate is NULL".into());
    }
    // SAFETY: `bytes` is NULL or holds `size` bytes for this call (the contract); `slice`
    // checks NULL. `from_bytes` copies what it keeps.
    let serialized = unsafe { slice(bytes, size, "serializedState") }?;
    let snapshot = Snapshot::<M>::from_bytes(inst.standard(), serialized)?;
    // SAFETY: `state` is not NULL (checked above) and points to a readable pointer (the
    // contract).
    let current = unsafe { *state };
    if current.is_null() {
        let fresh: *mut c_void = Box::into_raw(Box::new(snapshot)).cast();
        // SAFETY: `state` is not NULL (checked above) and writable (the contract).
        unsafe { *state = fresh };
    } else {
        // SAFETY: a non-NULL `*state` is a live state (the contract): a boxed
        // `Snapshot<M>` that nothing else references, so it may be replaced in place.
        unsafe { *current.cast::<Snapshot<M>>() = snapshot };
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::description::{ModelInfo, VrTable};
    use crate::instance::MachineState;
    use crate::model::{StepContext, StepFailure};
    use crate::status::Status;
    use std::sync::{Arc, Mutex};

    /// A model without variables: the boundary's guard is what is under test.
    #[derive(Clone)]
    struct Nothing;

    const NO_VARIABLES: VrTable = VrTable {
        value_references: &[],
        variables: &[],
    };

    static INFO: ModelInfo = ModelInfo {
        model_name: "Nothing",
        model_identifier: "Nothing",
        guid: "{nothing}",
        variables: &[],
        log_categories: &["logStatusError", "logEvents", "logCalls"],
        reals: NO_VARIABLES,
        integers: NO_VARIABLES,
        booleans: NO_VARIABLES,
        strings: NO_VARIABLES,
        n_reals: 0,
        n_integers: 0,
        n_booleans: 0,
        n_strings: 0,
    };

    impl Model for Nothing {
        const INFO: &'static ModelInfo = &INFO;
        const STATE_LAYOUT: u32 = 1;

        fn instantiate() -> Self {
            Nothing
        }

        fn exit_initialization(&mut self, _: &mut Values, _: f64) -> Result<(), String> {
            Ok(())
        }

        fn do_step(&mut self, _: &mut StepContext, _: &mut Values, _: f64, _: f64) -> Result<(), StepFailure> {
            Ok(())
        }

        fn serialize(&self, _: &mut Vec<u8>) {}

        fn deserialize(_: &Values, _: &[u8]) -> Result<Self, String> {
            Ok(Nothing)
        }
    }

    static STANDARD: Standard = Standard {
        prefix: "test",
        setup_call: "testSetup",
        instantiate_call: "testInstantiate",
        token_argument: "token",
        token_name: "token",
        state_names: [
            "Instantiated",
            "InitializationMode",
            "StepComplete",
            "StepFailed",
            "StepCanceled",
            "Terminated",
            "Error",
            "Fatal",
        ],
        get_when_instantiated: false,
        discard_keeps_step_mode: false,
        state_magic: b"TESTSTAT",
    };

    #[derive(Clone, Default)]
    struct Recording(Arc<Mutex<Vec<(Status, String)>>>);

    impl Sink for Recording {
        fn emit(&self, _: &CStr, status: Status, _: &CStr, message: &CStr) {
            let text = message.to_string_lossy().into_owned();
            self.0.lock().unwrap().push((status, text));
        }
    }

    fn instance(log: &Recording) -> *mut c_void {
        let sink: Box<dyn Sink> = Box::new(log.clone());
        let instance = Instance::<Nothing>::new(&STANDARD, c"guarded".into(), "{nothing}", Some(sink), false)
            .unwrap_or_else(|_| panic!("the token matches"));
        Box::into_raw(Box::new(instance)).cast()
    }

    /// # Safety
    /// `c` came from `instance` and is freed once.
    unsafe fn machine_and_free(c: *mut c_void) -> MachineState {
        // SAFETY: the caller's contract.
        let instance = unsafe { Box::from_raw(c.cast::<Instance<Nothing>>()) };
        instance.machine_state()
    }

    /// A payload whose drop panics again: reporting the first panic must not unwind.
    struct Bomb;

    impl Drop for Bomb {
        fn drop(&mut self) {
            panic!("a panic payload that panics when dropped");
        }
    }

    #[test]
    fn a_panic_is_answered_with_fatal_logged_and_leaves_the_instance_unusable() {
        let log = Recording::default();
        let c = instance(&log);
        // SAFETY: `c` is a live instance of `Nothing`, used by this call only.
        let status = unsafe { with_instance::<Nothing, i32>(c, "testStep", |_| panic!("the model broke"), 3, 4) };
        assert_eq!(status, 4);
        let messages = log.0.lock().unwrap().clone();
        assert_eq!(
            messages,
            [(
                Status::Error,
                "testStep: internal error, the instance is unusable: the model broke".to_string()
            )]
        );
        // SAFETY: freed once.
        assert_eq!(unsafe { machine_and_free(c) }, MachineState::Fatal);
    }

    #[test]
    fn a_payload_whose_drop_panics_is_still_fatal_and_unwinds_nothing() {
        let log = Recording::default();
        let c = instance(&log);
        // SAFETY: as above.
        let status = unsafe { with_instance::<Nothing, i32>(c, "testStep", |_| std::panic::panic_any(Bomb), 3, 4) };
        assert_eq!(status, 4);
        // the message went out before the payload's drop panicked
        let messages = log.0.lock().unwrap().clone();
        assert_eq!(messages.len(), 1, "{messages:?}");
        assert!(
            messages[0].1.ends_with("the instance is unusable: unknown panic"),
            "{messages:?}"
        );
        // SAFETY: freed once.
        assert_eq!(unsafe { machine_and_free(c) }, MachineState::Fatal);
    }

    #[test]
    fn a_guarded_call_without_an_instance_survives_a_payload_whose_drop_panics() {
        assert_eq!(guarded(7, || std::panic::panic_any(Bomb)), 7);
        assert_eq!(guarded(7, || 1), 1);
    }

    #[test]
    fn an_error_is_logged_and_answered_with_error_and_a_null_instance_with_error_silently() {
        let log = Recording::default();
        let c = instance(&log);
        // SAFETY: as above.
        let status = unsafe { with_instance::<Nothing, i32>(c, "testCall", |_| Err("not now".into()), 3, 4) };
        assert_eq!(status, 3);
        assert_eq!(log.0.lock().unwrap()[0].1, "testCall: not now");
        // SAFETY: NULL is checked before anything is read.
        let null = unsafe { with_instance::<Nothing, i32>(std::ptr::null_mut(), "testCall", |_| Ok(0), 3, 4) };
        assert_eq!(null, 3);
        // SAFETY: freed once.
        assert_eq!(unsafe { machine_and_free(c) }, MachineState::Instantiated);
    }
}
