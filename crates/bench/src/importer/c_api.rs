//! The FMI 2.0 CS function table of one loaded binary, resolved by the standard's names.

use libloading::Library;
use std::ffi::{c_char, c_int, c_uint, c_void};
use std::path::Path;

pub type Status = c_int;
pub const CO_SIMULATION: c_int = 1;
pub const MODEL_EXCHANGE: c_int = 0;

type Component = *mut c_void;
type Vr = c_uint;

#[repr(C)]
pub struct LogEnv {
    pub sink: Option<extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char)>,
    pub user: *mut c_void,
}

/// fmi2CallbackFunctions with our C logger shim (src/importer/logger.c).
#[repr(C)]
pub struct CallbackFunctions {
    logger: Option<unsafe extern "C" fn()>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    component_environment: *mut c_void,
}

unsafe extern "C" {
    fn bench_fmi2_logger();
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

impl CallbackFunctions {
    pub fn with_logger(env: *mut c_void) -> Self {
        CallbackFunctions {
            logger: Some(bench_fmi2_logger),
            allocate_memory: Some(calloc),
            free_memory: Some(free),
            step_finished: None,
            component_environment: env,
        }
    }
}

pub struct Api {
    _library: Library,
    pub instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const CallbackFunctions,
        c_int,
        c_int,
    ) -> Component,
    pub free_instance: unsafe extern "C" fn(Component),
    pub setup_experiment: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status,
    pub enter_initialization_mode: unsafe extern "C" fn(Component) -> Status,
    pub exit_initialization_mode: unsafe extern "C" fn(Component) -> Status,
    pub terminate: unsafe extern "C" fn(Component) -> Status,
    pub reset: unsafe extern "C" fn(Component) -> Status,
    pub do_step: unsafe extern "C" fn(Component, f64, f64, c_int) -> Status,
    pub get_real: unsafe extern "C" fn(Component, *const Vr, usize, *mut f64) -> Status,
    pub set_real: unsafe extern "C" fn(Component, *const Vr, usize, *const f64) -> Status,
    pub get_integer: unsafe extern "C" fn(Component, *const Vr, usize, *mut c_int) -> Status,
    pub set_integer: unsafe extern "C" fn(Component, *const Vr, usize, *const c_int) -> Status,
    pub get_boolean: unsafe extern "C" fn(Component, *const Vr, usize, *mut c_int) -> Status,
    pub set_boolean: unsafe extern "C" fn(Component, *const Vr, usize, *const c_int) -> Status,
    pub get_fmu_state: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status,
    pub set_fmu_state: unsafe extern "C" fn(Component, *mut c_void) -> Status,
    pub free_fmu_state: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status,
    pub serialized_fmu_state_size: unsafe extern "C" fn(Component, *mut c_void, *mut usize) -> Status,
    pub serialize_fmu_state: unsafe extern "C" fn(Component, *mut c_void, *mut c_char, usize) -> Status,
    pub de_serialize_fmu_state: unsafe extern "C" fn(Component, *const c_char, usize, *mut *mut c_void) -> Status,
}

macro_rules! symbol {
    ($lib:expr, $name:literal) => {
        // SAFETY: the type is the one fmi2FunctionTypes.h gives this symbol.
        *unsafe { $lib.get($name) }
            .map_err(|e| format!("missing {}: {e}", String::from_utf8_lossy(&$name[..$name.len() - 1])))?
    };
}

impl Api {
    pub fn load(path: &Path) -> Result<Api, String> {
        // SAFETY: loading an FMU runs its initializers; that is what importing an FMU means.
        let lib = unsafe { Library::new(path) }.map_err(|e| format!("cannot load: {e}"))?;
        Ok(Api {
            instantiate: symbol!(lib, b"fmi2Instantiate\0"),
            free_instance: symbol!(lib, b"fmi2FreeInstance\0"),
            setup_experiment: symbol!(lib, b"fmi2SetupExperiment\0"),
            enter_initialization_mode: symbol!(lib, b"fmi2EnterInitializationMode\0"),
            exit_initialization_mode: symbol!(lib, b"fmi2ExitInitializationMode\0"),
            terminate: symbol!(lib, b"fmi2Terminate\0"),
            reset: symbol!(lib, b"fmi2Reset\0"),
            do_step: symbol!(lib, b"fmi2DoStep\0"),
            get_real: symbol!(lib, b"fmi2GetReal\0"),
            set_real: symbol!(lib, b"fmi2SetReal\0"),
            get_integer: symbol!(lib, b"fmi2GetInteger\0"),
            set_integer: symbol!(lib, b"fmi2SetInteger\0"),
            get_boolean: symbol!(lib, b"fmi2GetBoolean\0"),
            set_boolean: symbol!(lib, b"fmi2SetBoolean\0"),
            get_fmu_state: symbol!(lib, b"fmi2GetFMUstate\0"),
            set_fmu_state: symbol!(lib, b"fmi2SetFMUstate\0"),
            free_fmu_state: symbol!(lib, b"fmi2FreeFMUstate\0"),
            serialized_fmu_state_size: symbol!(lib, b"fmi2SerializedFMUstateSize\0"),
            serialize_fmu_state: symbol!(lib, b"fmi2SerializeFMUstate\0"),
            de_serialize_fmu_state: symbol!(lib, b"fmi2DeSerializeFMUstate\0"),
            _library: lib,
        })
    }
}
