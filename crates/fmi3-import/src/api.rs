//! The FMI 3.0 Co-Simulation C API as a table of function pointers, filled from a shared
//! library loaded at run time ([`Loaded`], the binary of a packaged `.fmu`). Only the
//! functions a Co-Simulation importer calls are in it, plus the two a contract test needs
//! to see refused (Model Exchange instantiation, event mode); an FMU must export all 75 of
//! the standard's header, which fmpy's loading checks.

use fmi3_sys::*;
use libloading::Library;
use std::ffi::c_int;
use std::path::Path;

pub type Vr = Fmi3ValueReference;

/// What an FMU returned as `fmi3Status`: the C int as it came, not trusted to be one of
/// the five values.
#[repr(transparent)]
#[derive(Clone, Copy, PartialEq, Eq)]
#[must_use = "an FMU's status says whether the call did anything"]
pub struct Status(pub c_int);

impl Status {
    pub const OK: Status = Status(FMI3_OK);
    pub const WARNING: Status = Status(FMI3_WARNING);
    pub const DISCARD: Status = Status(FMI3_DISCARD);
    pub const ERROR: Status = Status(FMI3_ERROR);
    pub const FATAL: Status = Status(FMI3_FATAL);

    /// fmi3OK and fmi3Warning let a sequence of calls go on.
    pub fn passed(self) -> bool {
        self == Status::OK || self == Status::WARNING
    }
}

impl std::fmt::Debug for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match status_name(self.0) {
            Some(name) => f.write_str(name),
            None => write!(f, "invalid fmi3Status {}", self.0),
        }
    }
}

pub(crate) type Get<T> = unsafe extern "C" fn(Fmi3Instance, *const Vr, usize, *mut T, usize) -> Status;
pub(crate) type Set<T> = unsafe extern "C" fn(Fmi3Instance, *const Vr, usize, *const T, usize) -> Status;

#[derive(Clone, Copy)]
pub struct Api {
    pub get_version: unsafe extern "C" fn() -> Fmi3String,
    pub set_debug_logging: unsafe extern "C" fn(Fmi3Instance, Fmi3Boolean, usize, *const Fmi3String) -> Status,
    pub instantiate_co_simulation: unsafe extern "C" fn(
        Fmi3String,
        Fmi3String,
        Fmi3String,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        *const Vr,
        usize,
        Fmi3InstanceEnvironment,
        Option<Fmi3LogMessageCallback>,
        Option<Fmi3IntermediateUpdateCallback>,
    ) -> Fmi3Instance,
    pub instantiate_model_exchange: unsafe extern "C" fn(
        Fmi3String,
        Fmi3String,
        Fmi3String,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3InstanceEnvironment,
        Option<Fmi3LogMessageCallback>,
    ) -> Fmi3Instance,
    pub free_instance: unsafe extern "C" fn(Fmi3Instance),
    pub enter_initialization_mode:
        unsafe extern "C" fn(Fmi3Instance, Fmi3Boolean, f64, f64, Fmi3Boolean, f64) -> Status,
    pub exit_initialization_mode: unsafe extern "C" fn(Fmi3Instance) -> Status,
    pub enter_event_mode: unsafe extern "C" fn(Fmi3Instance) -> Status,
    pub enter_step_mode: unsafe extern "C" fn(Fmi3Instance) -> Status,
    pub terminate: unsafe extern "C" fn(Fmi3Instance) -> Status,
    pub reset: unsafe extern "C" fn(Fmi3Instance) -> Status,
    pub get_float64: Get<f64>,
    pub get_int32: Get<i32>,
    pub get_int64: Get<i64>,
    pub get_boolean: Get<Fmi3Boolean>,
    pub get_string: Get<Fmi3String>,
    pub set_float64: Set<f64>,
    pub set_int32: Set<i32>,
    pub set_int64: Set<i64>,
    pub set_boolean: Set<Fmi3Boolean>,
    pub set_string: Set<Fmi3String>,
    pub get_fmu_state: unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Status,
    pub set_fmu_state: unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState) -> Status,
    pub free_fmu_state: unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Status,
    pub serialized_fmu_state_size: unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut usize) -> Status,
    pub serialize_fmu_state: unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut Fmi3Byte, usize) -> Status,
    pub deserialize_fmu_state: unsafe extern "C" fn(Fmi3Instance, *const Fmi3Byte, usize, *mut Fmi3FmuState) -> Status,
    /// (instance, currentCommunicationPoint, communicationStepSize,
    /// noSetFMUStatePriorToCurrentPoint, eventHandlingNeeded, terminateSimulation,
    /// earlyReturn, lastSuccessfulTime)
    pub do_step: unsafe extern "C" fn(
        Fmi3Instance,
        f64,
        f64,
        Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut f64,
    ) -> Status,
}

/// A shared library loaded at run time and its function table. The table's pointers are
/// valid while this value lives.
pub struct Loaded {
    pub api: Api,
    _library: Library,
}

macro_rules! symbol {
    ($lib:expr, $name:literal) => {
        // SAFETY: the pointer type is the one fmi3FunctionTypes.h gives this symbol.
        *unsafe { $lib.get($name) }.map_err(|e| format!("missing {}: {e}", String::from_utf8_lossy($name)))?
    };
}

impl Loaded {
    pub fn load(path: &Path) -> Result<Loaded, String> {
        // SAFETY: loading an FMU binary runs its initializers; that is what importing means.
        let lib = unsafe { Library::new(path) }.map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        let api = Api {
            get_version: symbol!(lib, b"fmi3GetVersion"),
            set_debug_logging: symbol!(lib, b"fmi3SetDebugLogging"),
            instantiate_co_simulation: symbol!(lib, b"fmi3InstantiateCoSimulation"),
            instantiate_model_exchange: symbol!(lib, b"fmi3InstantiateModelExchange"),
            free_instance: symbol!(lib, b"fmi3FreeInstance"),
            enter_initialization_mode: symbol!(lib, b"fmi3EnterInitializationMode"),
            exit_initialization_mode: symbol!(lib, b"fmi3ExitInitializationMode"),
            enter_event_mode: symbol!(lib, b"fmi3EnterEventMode"),
            enter_step_mode: symbol!(lib, b"fmi3EnterStepMode"),
            terminate: symbol!(lib, b"fmi3Terminate"),
            reset: symbol!(lib, b"fmi3Reset"),
            get_float64: symbol!(lib, b"fmi3GetFloat64"),
            get_int32: symbol!(lib, b"fmi3GetInt32"),
            get_int64: symbol!(lib, b"fmi3GetInt64"),
            get_boolean: symbol!(lib, b"fmi3GetBoolean"),
            get_string: symbol!(lib, b"fmi3GetString"),
            set_float64: symbol!(lib, b"fmi3SetFloat64"),
            set_int32: symbol!(lib, b"fmi3SetInt32"),
            set_int64: symbol!(lib, b"fmi3SetInt64"),
            set_boolean: symbol!(lib, b"fmi3SetBoolean"),
            set_string: symbol!(lib, b"fmi3SetString"),
            get_fmu_state: symbol!(lib, b"fmi3GetFMUState"),
            set_fmu_state: symbol!(lib, b"fmi3SetFMUState"),
            free_fmu_state: symbol!(lib, b"fmi3FreeFMUState"),
            serialized_fmu_state_size: symbol!(lib, b"fmi3SerializedFMUStateSize"),
            serialize_fmu_state: symbol!(lib, b"fmi3SerializeFMUState"),
            deserialize_fmu_state: symbol!(lib, b"fmi3DeserializeFMUState"),
            do_step: symbol!(lib, b"fmi3DoStep"),
        };
        Ok(Loaded { api, _library: lib })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_five_defined_statuses_pass_or_have_names() {
        assert!(Status::OK.passed() && Status::WARNING.passed());
        assert!(!Status::DISCARD.passed() && !Status::ERROR.passed() && !Status(7).passed());
        assert_eq!(format!("{:?}", Status::DISCARD), "fmi3Discard");
        assert_eq!(format!("{:?}", Status(-1)), "invalid fmi3Status -1");
    }
}
