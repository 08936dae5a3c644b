//! One FMU instance, driven through an [`Api`] table: the safe wrapper the bench's master
//! and the test harness share. Every call returns the [`Status`] the FMU gave, as the C
//! int it is; [`Instance::checked`] turns one into a `Result` that carries what the FMU
//! logged, for a master that stops on the first failure.

use crate::api::{Api, Loaded, Status, Vr};
use crate::logger::{Callbacks, LoggerKind, Record};
use fmi2_sys::*;
use std::ffi::{CStr, CString, c_char, c_int};
use std::sync::Arc;

/// The function table an instance calls: borrowed (a table linked into the process, or a
/// library its owner keeps loaded) or shared (an instance that keeps its library loaded).
enum Table<'a> {
    Borrowed(&'a Api),
    Shared(Arc<dyn AsRef<Loaded> + Send + Sync>),
}

impl Table<'_> {
    fn api(&self) -> &Api {
        match self {
            Table::Borrowed(api) => api,
            Table::Shared(loaded) => &loaded.as_ref().as_ref().api,
        }
    }
}

/// The arguments of fmi2Instantiate.
#[derive(Clone, Copy, Debug)]
pub struct Instantiation<'s> {
    pub name: &'s str,
    pub guid: &'s str,
    pub fmu_type: Fmi2Type,
    /// `None` passes NULL (an importer quirk the FMU must survive).
    pub resource_location: Option<&'s str>,
    pub logger: LoggerKind,
    pub logging_on: bool,
}

impl<'s> Instantiation<'s> {
    /// A Co-Simulation instance with a recording logger and debug logging off.
    pub fn co_simulation(name: &'s str, guid: &'s str, resource_location: Option<&'s str>) -> Self {
        Instantiation {
            name,
            guid,
            fmu_type: FMI2_CO_SIMULATION,
            resource_location,
            logger: LoggerKind::Recording,
            logging_on: false,
        }
    }
}

/// An instance of an FMU. Dropping it calls fmi2FreeInstance.
pub struct Instance<'a> {
    table: Table<'a>,
    component: Fmi2Component,
    callbacks: Box<Callbacks>,
}

// SAFETY: FMI lets an instance be used from any one thread at a time; `&mut self` on every
// call enforces that, and the callbacks' log is behind a mutex.
unsafe impl Send for Instance<'_> {}

/// A failed call: which function, the status it returned, and what the FMU logged last.
pub type CallError = fmi_import::CallError<Status>;

impl Instance<'static> {
    /// fmi2Instantiate on a loaded library that the instance keeps loaded (with whatever
    /// else `loaded` owns, e.g. the directory it was unpacked into).
    pub fn shared(loaded: Arc<dyn AsRef<Loaded> + Send + Sync>, args: &Instantiation) -> Result<Self, Vec<String>> {
        Instance::new(Table::Shared(loaded), args)
    }
}

impl<'a> Instance<'a> {
    /// fmi2Instantiate; on NULL, the messages the FMU logged.
    ///
    /// # Safety
    /// Every function of `api` must stay callable for `'a`: the table of the FMU linked
    /// into this process ([`crate::linked_api!`]), or that of a [`Loaded`] library kept
    /// loaded for `'a` (an `Api` is a plain copy of its pointers).
    pub unsafe fn instantiate(api: &'a Api, args: &Instantiation) -> Result<Self, Vec<String>> {
        Instance::new(Table::Borrowed(api), args)
    }

    fn new(table: Table<'a>, args: &Instantiation) -> Result<Self, Vec<String>> {
        let callbacks = Callbacks::new(args.logger);
        let name = CString::new(args.name).map_err(|_| vec!["the instance name contains a NUL byte".to_string()])?;
        let guid = CString::new(args.guid).map_err(|_| vec!["the GUID contains a NUL byte".to_string()])?;
        let location = args
            .resource_location
            .map(CString::new)
            .transpose()
            .map_err(|_| vec!["the resource location contains a NUL byte".to_string()])?;
        let api = table.api();
        // SAFETY: every pointer is valid for the call; the callbacks are boxed and outlive
        // the instance, which keeps a pointer to them.
        let component = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                args.fmu_type,
                guid.as_ptr(),
                location.as_ref().map_or(std::ptr::null(), |l| l.as_ptr()),
                &callbacks.functions,
                FMI2_FALSE,
                c_int::from(args.logging_on),
            )
        };
        if component.is_null() {
            return Err(callbacks.last_messages(usize::MAX));
        }
        Ok(Instance {
            table,
            component,
            callbacks,
        })
    }

    pub fn api(&self) -> &Api {
        self.table.api()
    }

    /// The fmi2Component, for a caller that calls the table directly (a test of the C
    /// boundary with arguments no safe method would pass).
    pub fn component(&self) -> Fmi2Component {
        self.component
    }

    pub fn callbacks(&self) -> &Callbacks {
        &self.callbacks
    }

    pub fn log(&self) -> Vec<Record> {
        self.callbacks.records()
    }

    /// `call`'s status as a Result: fmi2OK and fmi2Warning pass; anything else, including
    /// an int the standard does not define (a foreign FMU's bug), is an error carrying the
    /// FMU's last messages.
    pub fn checked(&mut self, function: &'static str, call: impl FnOnce(&mut Self) -> Status) -> Result<(), CallError> {
        passed(call(self)).map_err(|status| CallError {
            function,
            status,
            log: self.callbacks.last_messages(3),
        })
    }

    /// For tests of our own FMUs: panics with the log unless `status` is fmi2OK.
    #[track_caller]
    pub fn expect_ok(&self, status: Status, what: &str) {
        assert_eq!(status, Fmi2Status::Ok, "{what}: {:?}", self.callbacks.records());
    }

    pub fn setup_experiment(&mut self, start_s: f64, stop_s: Option<f64>) -> Status {
        let defined = c_int::from(stop_s.is_some());
        // SAFETY: the component is live; the arguments are plain values.
        unsafe {
            (self.api().setup_experiment)(self.component, FMI2_FALSE, 0.0, start_s, defined, stop_s.unwrap_or(0.0))
        }
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        // SAFETY: the component is live.
        unsafe { (self.api().enter_initialization_mode)(self.component) }
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        // SAFETY: the component is live.
        unsafe { (self.api().exit_initialization_mode)(self.component) }
    }

    pub fn terminate(&mut self) -> Status {
        // SAFETY: the component is live.
        unsafe { (self.api().terminate)(self.component) }
    }

    pub fn reset(&mut self) -> Status {
        // SAFETY: the component is live.
        unsafe { (self.api().reset)(self.component) }
    }

    /// fmi2DoStep with noSetFMUStatePriorToCurrentPoint = true, as a master that never
    /// rolls back passes.
    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> Status {
        self.do_step_as(t_s, h_s, true)
    }

    /// fmi2DoStep with the caller's noSetFMUStatePriorToCurrentPoint: false for an importer
    /// that may restore an earlier FMU state afterwards.
    pub fn do_step_as(&mut self, t_s: f64, h_s: f64, no_set_fmu_state_prior: bool) -> Status {
        let flag = c_int::from(no_set_fmu_state_prior);
        // SAFETY: the component is live; the arguments are plain values.
        unsafe { (self.api().do_step)(self.component, t_s, h_s, flag) }
    }

    /// A category name with a NUL byte is passed as the empty name (which the FMU refuses).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap_or_default())
            .collect();
        let pointers: Vec<Fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        let p = if pointers.is_empty() {
            std::ptr::null()
        } else {
            pointers.as_ptr()
        };
        // SAFETY: `p` points to `pointers.len()` NUL-terminated strings that outlive the call.
        unsafe { (self.api().set_debug_logging)(self.component, c_int::from(on), pointers.len(), p) }
    }

    pub fn set_real(&mut self, vrs: &[Vr], values: &[f64]) -> Status {
        assert_eq!(vrs.len(), values.len(), "one value per value reference");
        // SAFETY: both arrays hold `vrs.len()` elements.
        unsafe { (self.api().set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_real(&mut self, vrs: &[Vr], values: &mut [f64]) -> Status {
        assert_eq!(vrs.len(), values.len(), "one value per value reference");
        // SAFETY: both arrays hold `vrs.len()` elements; the FMU writes only `values`.
        unsafe { (self.api().get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) }
    }

    pub fn set_integer(&mut self, vrs: &[Vr], values: &[i32]) -> Status {
        assert_eq!(vrs.len(), values.len(), "one value per value reference");
        // SAFETY: both arrays hold `vrs.len()` elements.
        unsafe { (self.api().set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_integer(&mut self, vrs: &[Vr], values: &mut [i32]) -> Status {
        assert_eq!(vrs.len(), values.len(), "one value per value reference");
        // SAFETY: both arrays hold `vrs.len()` elements; the FMU writes only `values`.
        unsafe { (self.api().get_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) }
    }

    /// fmi2Boolean is a C int: any int can be passed, as a test of the FMU's reading may.
    pub fn set_boolean(&mut self, vrs: &[Vr], values: &[Fmi2Boolean]) -> Status {
        assert_eq!(vrs.len(), values.len(), "one value per value reference");
        // SAFETY: both arrays hold `vrs.len()` elements.
        unsafe { (self.api().set_boolean)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_boolean(&mut self, vrs: &[Vr], values: &mut [Fmi2Boolean]) -> Status {
        assert_eq!(vrs.len(), values.len(), "one value per value reference");
        // SAFETY: both arrays hold `vrs.len()` elements; the FMU writes only `values`.
        unsafe { (self.api().get_boolean)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) }
    }

    pub fn set_string(&mut self, vrs: &[Vr], values: &[&CStr]) -> Status {
        assert_eq!(vrs.len(), values.len(), "one value per value reference");
        let pointers: Vec<*const c_char> = values.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: both arrays hold `vrs.len()` elements; the strings outlive the call (the
        // FMU copies them).
        unsafe { (self.api().set_string)(self.component, vrs.as_ptr(), vrs.len(), pointers.as_ptr()) }
    }

    /// fmi2GetFMUstate + fmi2SerializedFMUstateSize + fmi2SerializeFMUstate +
    /// fmi2FreeFMUstate; on failure, the first status that was neither fmi2OK nor
    /// fmi2Warning. A state the FMU handed out is freed on every path.
    pub fn serialize_state(&mut self) -> Result<Vec<u8>, Status> {
        let c = self.component;
        let mut state: Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: `state` is a valid out-pointer.
        let got = unsafe { (self.api().get_fmu_state)(c, &mut state) };
        let result = passed(got).and_then(|()| {
            let mut size = 0;
            // SAFETY: `state` came from this instance; `size` is a valid out-pointer.
            passed(unsafe { (self.api().serialized_fmu_state_size)(c, state, &mut size) })?;
            let mut bytes = vec![0u8; size];
            // SAFETY: `bytes` holds the `size` bytes the FMU asked for.
            passed(unsafe { (self.api().serialize_fmu_state)(c, state, bytes.as_mut_ptr().cast(), size) })?;
            Ok(bytes)
        });
        let freed = self.free_state(&mut state);
        result.and_then(|bytes| freed.map(|()| bytes))
    }

    /// fmi2DeSerializeFMUstate + fmi2SetFMUstate + fmi2FreeFMUstate: the first status
    /// that was neither fmi2OK nor fmi2Warning, or the worst of the three.
    pub fn restore_state(&mut self, bytes: &[u8]) -> Status {
        let c = self.component;
        let mut state: Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: `bytes` is readable for its length; `state` is a valid out-pointer.
        let made = unsafe { (self.api().de_serialize_fmu_state)(c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
        let set = passed(made).and_then(|()| {
            // SAFETY: `state` came from this instance.
            passed(unsafe { (self.api().set_fmu_state)(c, state) })
        });
        let freed = self.free_state(&mut state);
        match (set, freed) {
            (Err(s), _) | (Ok(()), Err(s)) => s,
            (Ok(()), Ok(())) => made,
        }
    }

    /// fmi2FreeFMUstate of a state this instance handed out; nothing for NULL.
    fn free_state(&mut self, state: &mut Fmi2FmuState) -> Result<(), Status> {
        if state.is_null() {
            return Ok(());
        }
        // SAFETY: `state` came from this instance and is freed once (the FMU sets it NULL).
        passed(unsafe { (self.api().free_fmu_state)(self.component, state) })
    }
}

/// fmi2OK and fmi2Warning let a sequence of calls go on.
fn passed(status: Status) -> Result<(), Status> {
    if matches!(status.known(), Some(Fmi2Status::Ok | Fmi2Status::Warning)) {
        Ok(())
    } else {
        Err(status)
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the component came from this table's fmi2Instantiate and is freed once.
        unsafe { (self.api().free_instance)(self.component) };
    }
}
