//! An FMI 2.0 Co-Simulation importer: unpacks a `.fmu`, dlopens its linux64 binary and
//! drives it through the standard's C functions only. It knows no model: variables are
//! found by name in the archive's modelDescription.xml.

mod c_api;

use c_api::{Api, CallbackFunctions, LogEnv, Status};
pub use c_api::{CO_SIMULATION, MODEL_EXCHANGE};
use fmi2_build::ModelDescription;
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// One log line: (status, category, message).
pub type LogRecord = (i32, String, String);

/// A `.fmu` unpacked into a private directory with its binary loaded.
pub struct Fmu {
    pub description: ModelDescription,
    pub guid: String,
    pub model_identifier: String,
    dir: PathBuf,
    api: Arc<Api>,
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

fn unique_dir(stem: &str) -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    std::env::temp_dir().join(format!("fmu-{stem}-{}-{n}", std::process::id()))
}

impl Fmu {
    pub fn load(path: &Path) -> Result<Fmu, String> {
        let file = std::fs::File::open(path).map_err(|e| format!("cannot open FMU {}: {e}", path.display()))?;
        let mut archive =
            zip::ZipArchive::new(file).map_err(|e| format!("{} is not a zip archive: {e}", path.display()))?;
        let mut xml = String::new();
        archive
            .by_name("modelDescription.xml")
            .map_err(|_| format!("{} has no modelDescription.xml", path.display()))?
            .read_to_string(&mut xml)
            .map_err(|e| format!("{}: modelDescription.xml: {e}", path.display()))?;
        let description =
            fmi2_build::parse(&xml).map_err(|e| format!("{}: modelDescription.xml: {e}", path.display()))?;
        let model_identifier = description
            .co_simulation
            .as_ref()
            .and_then(|cs| cs.get("modelIdentifier"))
            .cloned()
            .ok_or(format!("{} declares no Co-Simulation interface", path.display()))?;
        let guid = description.attributes.get("guid").cloned().unwrap_or_default();
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("fmu");
        let dir = unique_dir(stem);
        archive
            .extract(&dir)
            .map_err(|e| format!("cannot unpack {}: {e}", path.display()))?;
        let binary = dir.join("binaries/linux64").join(format!("{model_identifier}.so"));
        let api = Api::load(&binary).map_err(|e| {
            let _ = std::fs::remove_dir_all(&dir);
            format!("{}: {e}", binary.display())
        })?;
        Ok(Fmu {
            description,
            guid,
            model_identifier,
            dir,
            api: Arc::new(api),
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
        Instance::new(self.api.clone(), instance_name, &self.guid, &self.dir, logging_on)
    }

    /// For tests of the refusal paths: instantiate with any GUID and type.
    pub fn instantiate_raw(&self, instance_name: &str, guid: &str, fmu_type: c_int) -> Result<Instance, Vec<String>> {
        Instance::with_type(self.api.clone(), instance_name, guid, &self.dir, true, fmu_type)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// One instance. The log sink and callbacks live in boxes so their addresses stay fixed
/// for the FMU, which keeps the pointers.
pub struct Instance {
    api: Arc<Api>,
    component: *mut c_void,
    _callbacks: Box<CallbackFunctions>,
    _env: Box<LogEnv>,
    log: Arc<Mutex<Vec<LogRecord>>>,
}

// SAFETY: FMI allows an instance to be used from any one thread at a time; `&mut self`
// on every call enforces that.
unsafe impl Send for Instance {}

extern "C" fn log_sink(
    user: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: `user` is the Arc'd log of a live Instance; the strings are NUL-terminated.
    let log = unsafe { &*(user as *const Mutex<Vec<LogRecord>>) };
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    if let Ok(mut log) = log.lock() {
        log.push((status, text(category), text(message)));
    }
}

impl Instance {
    fn new(api: Arc<Api>, name: &str, guid: &str, dir: &Path, logging_on: bool) -> Result<Instance, String> {
        Self::with_type(api, name, guid, dir, logging_on, c_api::CO_SIMULATION).map_err(|log| {
            format!(
                "fmi2Instantiate of \"{name}\" failed: {}",
                log.last().cloned().unwrap_or_else(|| "no message".into())
            )
        })
    }

    fn with_type(
        api: Arc<Api>,
        name: &str,
        guid: &str,
        dir: &Path,
        logging_on: bool,
        fmu_type: c_int,
    ) -> Result<Instance, Vec<String>> {
        let log: Arc<Mutex<Vec<LogRecord>>> = Arc::default();
        let env = Box::new(LogEnv {
            sink: Some(log_sink),
            user: Arc::as_ptr(&log) as *mut c_void,
        });
        let callbacks = Box::new(CallbackFunctions::with_logger(&*env as *const LogEnv as *mut c_void));
        let name_c = CString::new(name).map_err(|_| vec!["instance name contains NUL".to_string()])?;
        let guid_c = CString::new(guid).map_err(|_| vec!["GUID contains NUL".to_string()])?;
        let location = CString::new(format!("file://{}/resources", dir.display())).unwrap_or_default();
        // SAFETY: all pointers are valid for the call; callbacks and env outlive the instance.
        let component = unsafe {
            (api.instantiate)(
                name_c.as_ptr(),
                fmu_type,
                guid_c.as_ptr(),
                location.as_ptr(),
                &*callbacks,
                0,
                c_int::from(logging_on),
            )
        };
        if component.is_null() {
            let messages = log
                .lock()
                .map(|l| l.iter().map(|r| r.2.clone()).collect())
                .unwrap_or_default();
            return Err(messages);
        }
        Ok(Instance {
            api,
            component,
            _callbacks: callbacks,
            _env: env,
            log,
        })
    }

    pub fn log(&self) -> Vec<LogRecord> {
        self.log.lock().map(|l| l.clone()).unwrap_or_default()
    }

    fn check(&self, function: &'static str, status: Status) -> Result<(), CallError> {
        if status <= 1 {
            return Ok(());
        }
        let log = self
            .log
            .lock()
            .map(|l| l.iter().rev().take(3).rev().map(|r| r.2.clone()).collect())
            .unwrap_or_default();
        Err(CallError { function, status, log })
    }

    pub fn setup_experiment(&mut self, start_s: f64, stop_s: Option<f64>) -> Result<(), CallError> {
        let status = unsafe {
            (self.api.setup_experiment)(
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
        let status = unsafe { (self.api.enter_initialization_mode)(self.component) };
        self.check("fmi2EnterInitializationMode", status)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), CallError> {
        let status = unsafe { (self.api.exit_initialization_mode)(self.component) };
        self.check("fmi2ExitInitializationMode", status)
    }

    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<(), CallError> {
        let status = unsafe { (self.api.do_step)(self.component, t_s, h_s, 1) };
        self.check("fmi2DoStep", status)
    }

    pub fn terminate(&mut self) -> Result<(), CallError> {
        let status = unsafe { (self.api.terminate)(self.component) };
        self.check("fmi2Terminate", status)
    }

    pub fn reset(&mut self) -> Result<(), CallError> {
        let status = unsafe { (self.api.reset)(self.component) };
        self.check("fmi2Reset", status)
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        let status = unsafe { (self.api.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetReal", status)
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        let status = unsafe { (self.api.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.check("fmi2GetReal", status)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        let status = unsafe { (self.api.set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetInteger", status)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        let status = unsafe { (self.api.get_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.check("fmi2GetInteger", status)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        let ints: Vec<c_int> = values.iter().map(|&b| c_int::from(b)).collect();
        let status = unsafe { (self.api.set_boolean)(self.component, vrs.as_ptr(), vrs.len(), ints.as_ptr()) };
        self.check("fmi2SetBoolean", status)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        let mut ints = vec![0 as c_int; vrs.len()];
        let status = unsafe { (self.api.get_boolean)(self.component, vrs.as_ptr(), vrs.len(), ints.as_mut_ptr()) };
        for (b, i) in values.iter_mut().zip(ints) {
            *b = i != 0;
        }
        self.check("fmi2GetBoolean", status)
    }

    /// fmi2GetFMUstate + fmi2SerializeFMUstate + fmi2FreeFMUstate.
    pub fn serialize_state(&mut self) -> Result<Vec<u8>, CallError> {
        let mut state: *mut c_void = std::ptr::null_mut();
        self.check("fmi2GetFMUstate", unsafe {
            (self.api.get_fmu_state)(self.component, &mut state)
        })?;
        let mut size = 0usize;
        let result = self
            .check("fmi2SerializedFMUstateSize", unsafe {
                (self.api.serialized_fmu_state_size)(self.component, state, &mut size)
            })
            .and_then(|()| {
                let mut bytes = vec![0u8; size];
                self.check("fmi2SerializeFMUstate", unsafe {
                    (self.api.serialize_fmu_state)(self.component, state, bytes.as_mut_ptr().cast(), size)
                })
                .map(|()| bytes)
            });
        self.check("fmi2FreeFMUstate", unsafe {
            (self.api.free_fmu_state)(self.component, &mut state)
        })?;
        result
    }

    /// fmi2DeSerializeFMUstate + fmi2SetFMUstate + fmi2FreeFMUstate.
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<(), CallError> {
        let mut state: *mut c_void = std::ptr::null_mut();
        self.check("fmi2DeSerializeFMUstate", unsafe {
            (self.api.de_serialize_fmu_state)(self.component, bytes.as_ptr().cast(), bytes.len(), &mut state)
        })?;
        let result = self.check("fmi2SetFMUstate", unsafe {
            (self.api.set_fmu_state)(self.component, state)
        });
        self.check("fmi2FreeFMUstate", unsafe {
            (self.api.free_fmu_state)(self.component, &mut state)
        })?;
        result
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the component came from this library's fmi2Instantiate and is freed once.
        unsafe { (self.api.free_instance)(self.component) };
    }
}
