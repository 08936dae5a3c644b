//! One FMI 3.0 Co-Simulation instance over a loaded [`Api`]: the safe wrapper the bench's
//! master and the FMI 3.0 contract suite share. Every call returns the [`Status`] the FMU
//! gave, as the C int it is; [`Instance::checked`] turns one into a `Result` that carries
//! what the FMU logged. The logMessage callback is plain Rust: FMI 3.0's is not variadic.

use crate::api::{Api, Loaded, Status, Vr};
use fmi_import::{Log, Record};
use fmi3_sys::*;
use std::ffi::{CStr, CString, c_char};
use std::sync::Arc;

/// The arguments of fmi3InstantiateCoSimulation that a test may vary.
#[derive(Clone, Copy, Debug)]
pub struct Instantiation<'s> {
    pub name: &'s str,
    pub instantiation_token: &'s str,
    /// `None` passes NULL.
    pub resource_path: Option<&'s str>,
    pub logging_on: bool,
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
    /// false passes a NULL logMessage callback.
    pub log_message: bool,
}

impl<'s> Instantiation<'s> {
    /// Co-Simulation without event mode or early return, as a fixed-step master runs it,
    /// with a recording logger and debug logging off.
    pub fn co_simulation(name: &'s str, instantiation_token: &'s str, resource_path: Option<&'s str>) -> Self {
        Instantiation {
            name,
            instantiation_token,
            resource_path,
            logging_on: false,
            event_mode_used: false,
            early_return_allowed: false,
            log_message: true,
        }
    }
}

/// What fmi3DoStep wrote into its out-arguments.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepResult {
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time_s: f64,
}

/// An instance of an FMU. Dropping it calls fmi3FreeInstance.
pub struct Instance {
    loaded: Arc<dyn AsRef<Loaded> + Send + Sync>,
    instance: Fmi3Instance,
    /// The FMU keeps its address as the instance environment: shared, so that moving the
    /// instance leaves the pointee where it is (and the pointer valid).
    log: Arc<Log>,
}

// SAFETY: FMI 3.0 lets an instance be used from one thread at a time; `&mut self` on every
// call enforces that, and the log is behind a mutex.
unsafe impl Send for Instance {}

pub type CallError = fmi_import::CallError<Status>;

/// A logMessage callback that records into the [`Log`] the instance environment points to
/// (NULL arguments are ignored or read as empty).
///
/// # Safety
/// `environment` is NULL or points to a live [`Log`]; `category` and `message` are NULL or
/// NUL-terminated strings valid for the call.
pub unsafe extern "C" fn log_message(
    environment: Fmi3InstanceEnvironment,
    status: Fmi3Status,
    category: Fmi3String,
    message: Fmi3String,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: the contract above.
    let log = unsafe { &*(environment as *const Log) };
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: FMI 3.0 passes NUL-terminated strings valid for the call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    log.push(Record {
        status,
        category: text(category),
        message: text(message),
    });
}

fn c_string(text: &str, what: &str) -> Result<CString, Vec<String>> {
    CString::new(text).map_err(|_| vec![format!("the {what} contains a NUL byte")])
}

impl Instance {
    /// fmi3InstantiateCoSimulation on a loaded library that the instance keeps loaded
    /// (with whatever else `loaded` owns, e.g. the directory it was unpacked into); on
    /// NULL, the messages the FMU logged.
    pub fn new(loaded: Arc<dyn AsRef<Loaded> + Send + Sync>, args: &Instantiation) -> Result<Self, Vec<String>> {
        let log = Arc::new(Log::default());
        let name = c_string(args.name, "instance name")?;
        let token = c_string(args.instantiation_token, "instantiation token")?;
        let path = args.resource_path.map(|p| c_string(p, "resource path")).transpose()?;
        let api = &(*loaded).as_ref().api;
        // SAFETY: every pointer is valid for the call; the log outlives the instance, which
        // keeps its address as the environment.
        let instance = unsafe {
            (api.instantiate_co_simulation)(
                name.as_ptr(),
                token.as_ptr(),
                path.as_ref().map_or(std::ptr::null(), |p| p.as_ptr()),
                FMI3_FALSE,
                u8::from(args.logging_on),
                u8::from(args.event_mode_used),
                u8::from(args.early_return_allowed),
                std::ptr::null(),
                0,
                Arc::as_ptr(&log).cast_mut().cast(),
                args.log_message.then_some(log_message as Fmi3LogMessageCallback),
                None,
            )
        };
        if instance.is_null() {
            return Err(log.last_messages(usize::MAX));
        }
        Ok(Instance { loaded, instance, log })
    }

    pub fn api(&self) -> &Api {
        &(*self.loaded).as_ref().api
    }

    /// The fmi3Instance, for a caller that calls the table directly (a test of the C
    /// boundary with arguments no safe method would pass).
    pub fn raw(&self) -> Fmi3Instance {
        self.instance
    }

    pub fn log(&self) -> &Log {
        &self.log
    }

    /// `call`'s status as a Result: fmi3OK and fmi3Warning pass; anything else, including
    /// an int the standard does not define, is an error carrying the FMU's last messages.
    pub fn checked(&mut self, function: &'static str, call: impl FnOnce(&mut Self) -> Status) -> Result<(), CallError> {
        let status = call(self);
        if status.passed() {
            return Ok(());
        }
        Err(CallError {
            function,
            status,
            log: self.log.last_messages(3),
        })
    }

    /// For tests of our own FMUs: panics with the log unless `status` is fmi3OK.
    #[track_caller]
    pub fn expect_ok(&self, status: Status, what: &str) {
        assert_eq!(status, Status::OK, "{what}: {:?}", self.log.records());
    }

    /// fmi3EnterInitializationMode with FMI 2.0's fmi2SetupExperiment folded in: no
    /// tolerance, the start time, and the stop time if there is one.
    pub fn enter_initialization_mode(&mut self, start_s: f64, stop_s: Option<f64>) -> Status {
        let defined = u8::from(stop_s.is_some());
        // SAFETY: the instance is live; the arguments are plain values.
        unsafe {
            (self.api().enter_initialization_mode)(
                self.instance,
                FMI3_FALSE,
                0.0,
                start_s,
                defined,
                stop_s.unwrap_or(0.0),
            )
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        // SAFETY: the instance is live.
        unsafe { (self.api().exit_initialization_mode)(self.instance) }
    }

    pub fn enter_event_mode(&mut self) -> Status {
        // SAFETY: the instance is live.
        unsafe { (self.api().enter_event_mode)(self.instance) }
    }

    pub fn terminate(&mut self) -> Status {
        // SAFETY: the instance is live.
        unsafe { (self.api().terminate)(self.instance) }
    }

    pub fn reset(&mut self) -> Status {
        // SAFETY: the instance is live.
        unsafe { (self.api().reset)(self.instance) }
    }

    /// fmi3DoStep with noSetFMUStatePriorToCurrentPoint = true, as a master that never
    /// rolls back passes; the out-arguments as the FMU left them.
    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> (Status, StepResult) {
        self.do_step_as(t_s, h_s, true)
    }

    /// fmi3DoStep with the caller's noSetFMUStatePriorToCurrentPoint: false for an importer
    /// that may restore an earlier FMU state afterwards.
    pub fn do_step_as(&mut self, t_s: f64, h_s: f64, no_set_fmu_state_prior: bool) -> (Status, StepResult) {
        let (mut event, mut terminate, mut early) = (FMI3_TRUE, FMI3_TRUE, FMI3_TRUE);
        let mut last = f64::NAN;
        // SAFETY: the instance is live; the four out-pointers are valid for the call.
        let status = unsafe {
            (self.api().do_step)(
                self.instance,
                t_s,
                h_s,
                u8::from(no_set_fmu_state_prior),
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        let result = StepResult {
            event_handling_needed: event != 0,
            terminate_simulation: terminate != 0,
            early_return: early != 0,
            last_successful_time_s: last,
        };
        (status, result)
    }

    /// A category name with a NUL byte is passed as the empty name (which the FMU refuses).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap_or_default())
            .collect();
        let pointers: Vec<Fmi3String> = owned.iter().map(|c| c.as_ptr()).collect();
        let p = if pointers.is_empty() {
            std::ptr::null()
        } else {
            pointers.as_ptr()
        };
        // SAFETY: `p` points to `pointers.len()` NUL-terminated strings that outlive the call.
        unsafe { (self.api().set_debug_logging)(self.instance, u8::from(on), pointers.len(), p) }
    }

    pub fn get_float64(&mut self, vrs: &[Vr], values: &mut [f64]) -> Status {
        let get = self.api().get_float64;
        self.get(get, vrs, values)
    }

    pub fn set_float64(&mut self, vrs: &[Vr], values: &[f64]) -> Status {
        let set = self.api().set_float64;
        self.set(set, vrs, values)
    }

    pub fn get_int32(&mut self, vrs: &[Vr], values: &mut [i32]) -> Status {
        let get = self.api().get_int32;
        self.get(get, vrs, values)
    }

    pub fn set_int32(&mut self, vrs: &[Vr], values: &[i32]) -> Status {
        let set = self.api().set_int32;
        self.set(set, vrs, values)
    }

    pub fn get_int64(&mut self, vrs: &[Vr], values: &mut [i64]) -> Status {
        let get = self.api().get_int64;
        self.get(get, vrs, values)
    }

    pub fn set_int64(&mut self, vrs: &[Vr], values: &[i64]) -> Status {
        let set = self.api().set_int64;
        self.set(set, vrs, values)
    }

    /// fmi3Boolean is a C bool: a byte, any of which a test may pass.
    pub fn get_boolean(&mut self, vrs: &[Vr], values: &mut [Fmi3Boolean]) -> Status {
        let get = self.api().get_boolean;
        self.get(get, vrs, values)
    }

    pub fn set_boolean(&mut self, vrs: &[Vr], values: &[Fmi3Boolean]) -> Status {
        let set = self.api().set_boolean;
        self.set(set, vrs, values)
    }

    /// The strings copied out at once: the FMU's pointers are valid only until its next call.
    pub fn get_string(&mut self, vrs: &[Vr]) -> Result<Vec<String>, Status> {
        let mut pointers: Vec<Fmi3String> = vec![std::ptr::null(); vrs.len()];
        let get = self.api().get_string;
        let status = self.get(get, vrs, &mut pointers);
        if !status.passed() {
            return Err(status);
        }
        let text = |p: Fmi3String| {
            // SAFETY: a passed fmi3GetString leaves a NUL-terminated string in each slot.
            (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
        };
        Ok(pointers.into_iter().map(|p| text(p).unwrap_or_default()).collect())
    }

    pub fn set_string(&mut self, vrs: &[Vr], values: &[&CStr]) -> Status {
        let pointers: Vec<Fmi3String> = values.iter().map(|c| c.as_ptr()).collect();
        let set = self.api().set_string;
        self.set(set, vrs, &pointers)
    }

    fn get<T>(&mut self, get: crate::api::Get<T>, vrs: &[Vr], values: &mut [T]) -> Status {
        assert_eq!(vrs.len(), values.len(), "one value per value reference (scalars only)");
        // SAFETY: both arrays hold `vrs.len()` elements; the FMU writes only `values`.
        unsafe {
            get(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        }
    }

    fn set<T>(&mut self, set: crate::api::Set<T>, vrs: &[Vr], values: &[T]) -> Status {
        assert_eq!(vrs.len(), values.len(), "one value per value reference (scalars only)");
        // SAFETY: both arrays hold `vrs.len()` elements.
        unsafe { set(self.instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
    }

    /// fmi3GetFMUState + fmi3SerializedFMUStateSize + fmi3SerializeFMUState +
    /// fmi3FreeFMUState; on failure, the first status that did not pass. A state the FMU
    /// handed out is freed on every path.
    pub fn serialize_state(&mut self) -> Result<Vec<u8>, Status> {
        let i = self.instance;
        let mut state: Fmi3FmuState = std::ptr::null_mut();
        // SAFETY: `state` is a valid out-pointer.
        let got = unsafe { (self.api().get_fmu_state)(i, &mut state) };
        let result = passed(got).and_then(|()| {
            let mut size = 0;
            // SAFETY: `state` came from this instance; `size` is a valid out-pointer.
            passed(unsafe { (self.api().serialized_fmu_state_size)(i, state, &mut size) })?;
            let mut bytes = vec![0u8; size];
            // SAFETY: `bytes` holds the `size` bytes the FMU asked for.
            passed(unsafe { (self.api().serialize_fmu_state)(i, state, bytes.as_mut_ptr(), size) })?;
            Ok(bytes)
        });
        let freed = self.free_state(&mut state);
        result.and_then(|bytes| freed.map(|_| bytes))
    }

    /// fmi3DeserializeFMUState + fmi3SetFMUState + fmi3FreeFMUState: the first status
    /// that did not pass, else fmi3Warning if any call warned, else fmi3OK.
    pub fn restore_state(&mut self, bytes: &[u8]) -> Status {
        let i = self.instance;
        let mut state: Fmi3FmuState = std::ptr::null_mut();
        let mut warned = false;
        let mut pass = |status: Status| {
            warned |= status == Status::WARNING;
            passed(status)
        };
        // SAFETY: `bytes` is readable for its length; `state` is a valid out-pointer.
        let made = unsafe { (self.api().deserialize_fmu_state)(i, bytes.as_ptr(), bytes.len(), &mut state) };
        // SAFETY: `state` came from this instance.
        let set = pass(made).and_then(|()| pass(unsafe { (self.api().set_fmu_state)(i, state) }));
        let freed = self.free_state(&mut state).map(|warning| warned |= warning);
        match (set, freed) {
            (Err(s), _) | (Ok(()), Err(s)) => s,
            (Ok(()), Ok(())) if warned => Status::WARNING,
            (Ok(()), Ok(())) => Status::OK,
        }
    }

    /// fmi3FreeFMUState of a state this instance handed out; nothing for NULL. Ok(true)
    /// when it warned.
    fn free_state(&mut self, state: &mut Fmi3FmuState) -> Result<bool, Status> {
        if state.is_null() {
            return Ok(false);
        }
        // SAFETY: `state` came from this instance and is freed once (the FMU sets it NULL).
        let status = unsafe { (self.api().free_fmu_state)(self.instance, state) };
        passed(status).map(|()| status == Status::WARNING)
    }
}

fn passed(status: Status) -> Result<(), Status> {
    if status.passed() { Ok(()) } else { Err(status) }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the instance came from this table's fmi3InstantiateCoSimulation and is
        // freed once.
        unsafe { (self.api().free_instance)(self.instance) };
    }
}
