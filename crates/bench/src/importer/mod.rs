//! An FMI 2.0 Co-Simulation importer: unpacks a `.fmu`, dlopens its linux64 binary and
//! drives it through the standard's C functions only. It knows no model: variables are
//! found by name in the archive's modelDescription.xml.

pub use fmi2_import::fmi2_types::{FMI2_CO_SIMULATION as CO_SIMULATION, FMI2_MODEL_EXCHANGE as MODEL_EXCHANGE};
use fmi2_import::fmi2_types::{Fmi2Component, Fmi2Status, Fmi2Type};
use fmi2_import::{Api, Callbacks, Loaded, LoggerKind, Record, Status, Unpacked};
use fmi2_schema::ModelDescription;
use std::ffi::{CString, c_int, c_void};
use std::path::Path;
use std::sync::Arc;

/// A `.fmu` unpacked into a private directory with its binary loaded.
pub struct Fmu {
    pub description: ModelDescription,
    pub guid: String,
    pub model_identifier: String,
    // Field order: the library is unloaded before its directory is removed.
    loaded: Arc<Loaded>,
    unpacked: Unpacked,
}

/// The error of a failed FMI call: which function, which status, and what the FMU logged.
#[derive(Debug)]
pub struct CallError {
    pub function: &'static str,
    pub status: i32,
    pub log: Vec<String>,
}

impl std::fmt::Display for CallError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} returned status {}", self.function, self.status)?;
        if let Some(last) = self.log.last() {
            write!(f, ": {last}")?;
        }
        Ok(())
    }
}

impl std::error::Error for CallError {}

impl Fmu {
    pub fn load(path: &Path) -> Result<Fmu, String> {
        let unpacked = Unpacked::new(path)?;
        let description = fmi2_schema::parse(&unpacked.model_description)
            .map_err(|e| format!("{}: modelDescription.xml: {e}", path.display()))?;
        let model_identifier = description
            .co_simulation
            .as_ref()
            .and_then(|cs| cs.get("modelIdentifier"))
            .cloned()
            .ok_or(format!("{} declares no Co-Simulation interface", path.display()))?;
        let guid = description.attributes.get("guid").cloned().unwrap_or_default();
        let binary = unpacked.binary(&model_identifier);
        let loaded = Loaded::load(&binary)?;
        Ok(Fmu {
            description,
            guid,
            model_identifier,
            loaded: Arc::new(loaded),
            unpacked,
        })
    }

    /// Value reference and base type of the variable `name`.
    pub fn variable(&self, name: &str) -> Option<(u32, &str)> {
        self.description
            .variables
            .iter()
            .find(|v| v.name == name)
            .and_then(|v| Some((v.value_reference.parse().ok()?, v.kind.as_str())))
    }

    pub fn real_vr(&self, name: &str) -> Result<u32, String> {
        match self.variable(name) {
            Some((vr, "Real")) => Ok(vr),
            Some((_, kind)) => Err(format!(
                "{}: variable \"{name}\" is a {kind}, not a Real",
                self.model_identifier
            )),
            None => Err(format!("{} has no variable \"{name}\"", self.model_identifier)),
        }
    }

    pub fn instantiate(&self, instance_name: &str, logging_on: bool) -> Result<Instance, String> {
        Instance::with_type(self, instance_name, &self.guid, logging_on, CO_SIMULATION).map_err(|log| {
            format!(
                "fmi2Instantiate of \"{instance_name}\" failed: {}",
                log.last().cloned().unwrap_or_else(|| "no message".into())
            )
        })
    }

    /// For tests of the refusal paths: instantiate with any GUID and type.
    pub fn instantiate_raw(
        &self,
        instance_name: &str,
        guid: &str,
        fmu_type: Fmi2Type,
    ) -> Result<Instance, Vec<String>> {
        Instance::with_type(self, instance_name, guid, true, fmu_type)
    }
}

/// One instance; it keeps its FMU's library loaded.
pub struct Instance {
    loaded: Arc<Loaded>,
    component: Fmi2Component,
    callbacks: Box<Callbacks>,
}

// SAFETY: FMI allows an instance to be used from any one thread at a time; `&mut self`
// on every call enforces that.
unsafe impl Send for Instance {}

impl Instance {
    fn with_type(
        fmu: &Fmu,
        name: &str,
        guid: &str,
        logging_on: bool,
        fmu_type: Fmi2Type,
    ) -> Result<Instance, Vec<String>> {
        let callbacks = Callbacks::new(LoggerKind::Recording);
        let name_c = CString::new(name).map_err(|_| vec!["instance name contains NUL".to_string()])?;
        let guid_c = CString::new(guid).map_err(|_| vec!["GUID contains NUL".to_string()])?;
        let location = CString::new(fmu.unpacked.resource_location()).unwrap_or_default();
        // SAFETY: all pointers are valid for the call; the callbacks outlive the instance.
        let component = unsafe {
            (fmu.loaded.api.instantiate)(
                name_c.as_ptr(),
                fmu_type,
                guid_c.as_ptr(),
                location.as_ptr(),
                &callbacks.functions,
                0,
                c_int::from(logging_on),
            )
        };
        if component.is_null() {
            return Err(callbacks.last_messages(usize::MAX));
        }
        Ok(Instance {
            loaded: fmu.loaded.clone(),
            component,
            callbacks,
        })
    }

    fn api(&self) -> &Api {
        &self.loaded.api
    }

    pub fn log(&self) -> Vec<Record> {
        self.callbacks.records()
    }

    /// fmi2OK and fmi2Warning pass; anything else, including a value the standard does not
    /// define (a foreign FMU's bug), is an error carrying the FMU's last messages.
    fn check(&self, function: &'static str, status: Status) -> Result<(), CallError> {
        if matches!(status.known(), Some(Fmi2Status::Ok | Fmi2Status::Warning)) {
            return Ok(());
        }
        let log = self.callbacks.last_messages(3);
        Err(CallError {
            function,
            status: status.0,
            log,
        })
    }

    pub fn setup_experiment(&mut self, start_s: f64, stop_s: Option<f64>) -> Result<(), CallError> {
        let status = unsafe {
            (self.api().setup_experiment)(
                self.component,
                0,
                0.0,
                start_s,
                c_int::from(stop_s.is_some()),
                stop_s.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", status)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), CallError> {
        let status = unsafe { (self.api().enter_initialization_mode)(self.component) };
        self.check("fmi2EnterInitializationMode", status)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), CallError> {
        let status = unsafe { (self.api().exit_initialization_mode)(self.component) };
        self.check("fmi2ExitInitializationMode", status)
    }

    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<(), CallError> {
        let status = unsafe { (self.api().do_step)(self.component, t_s, h_s, 1) };
        self.check("fmi2DoStep", status)
    }

    pub fn terminate(&mut self) -> Result<(), CallError> {
        let status = unsafe { (self.api().terminate)(self.component) };
        self.check("fmi2Terminate", status)
    }

    pub fn reset(&mut self) -> Result<(), CallError> {
        let status = unsafe { (self.api().reset)(self.component) };
        self.check("fmi2Reset", status)
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        let status = unsafe { (self.api().set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetReal", status)
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        let status = unsafe { (self.api().get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.check("fmi2GetReal", status)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        let status = unsafe { (self.api().set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetInteger", status)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        let status = unsafe { (self.api().get_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.check("fmi2GetInteger", status)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        let ints: Vec<c_int> = values.iter().map(|&b| c_int::from(b)).collect();
        let status = unsafe { (self.api().set_boolean)(self.component, vrs.as_ptr(), vrs.len(), ints.as_ptr()) };
        self.check("fmi2SetBoolean", status)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        let mut ints = vec![0 as c_int; vrs.len()];
        let status = unsafe { (self.api().get_boolean)(self.component, vrs.as_ptr(), vrs.len(), ints.as_mut_ptr()) };
        for (b, i) in values.iter_mut().zip(ints) {
            *b = i != 0;
        }
        self.check("fmi2GetBoolean", status)
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&std::ffi::CStr]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        let pointers: Vec<*const std::ffi::c_char> = values.iter().map(|c| c.as_ptr()).collect();
        let status = unsafe { (self.api().set_string)(self.component, vrs.as_ptr(), vrs.len(), pointers.as_ptr()) };
        self.check("fmi2SetString", status)
    }

    /// fmi2GetFMUstate + fmi2SerializeFMUstate + fmi2FreeFMUstate.
    pub fn serialize_state(&mut self) -> Result<Vec<u8>, CallError> {
        let mut state: *mut c_void = std::ptr::null_mut();
        self.check("fmi2GetFMUstate", unsafe {
            (self.api().get_fmu_state)(self.component, &mut state)
        })?;
        let mut size = 0usize;
        let result = self
            .check("fmi2SerializedFMUstateSize", unsafe {
                (self.api().serialized_fmu_state_size)(self.component, state, &mut size)
            })
            .and_then(|()| {
                let mut bytes = vec![0u8; size];
                self.check("fmi2SerializeFMUstate", unsafe {
                    (self.api().serialize_fmu_state)(self.component, state, bytes.as_mut_ptr().cast(), size)
                })
                .map(|()| bytes)
            });
        self.check("fmi2FreeFMUstate", unsafe {
            (self.api().free_fmu_state)(self.component, &mut state)
        })?;
        result
    }

    /// fmi2DeSerializeFMUstate + fmi2SetFMUstate + fmi2FreeFMUstate.
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<(), CallError> {
        let mut state: *mut c_void = std::ptr::null_mut();
        self.check("fmi2DeSerializeFMUstate", unsafe {
            (self.api().de_serialize_fmu_state)(self.component, bytes.as_ptr().cast(), bytes.len(), &mut state)
        })?;
        let result = self.check("fmi2SetFMUstate", unsafe {
            (self.api().set_fmu_state)(self.component, state)
        });
        self.check("fmi2FreeFMUstate", unsafe {
            (self.api().free_fmu_state)(self.component, &mut state)
        })?;
        result
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the component came from this library's fmi2Instantiate and is freed once.
        unsafe { (self.api().free_instance)(self.component) };
    }
}
