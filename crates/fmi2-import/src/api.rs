//! The FMI 2.0 Co-Simulation C API as a table of function pointers, filled either from the
//! symbols linked into this process ([`crate::linked_api!`], an FMU crate linked as rlib)
//! or from a shared library loaded at run time ([`Loaded`], e.g. the `.so` of a packaged
//! `.fmu`). The test harness runs every check against such a table, so the same code
//! exercises the in-process symbols and the shipped binary; the bench's master drives the
//! FMUs of a system through it.

use fmi2_sys::*;
use libloading::Library;
use std::ffi::c_int;
use std::path::Path;

pub type Vr = Fmi2ValueReference;

/// What an FMU returned as `fmi2Status`: the C int as it came, not trusted to be one of
/// the six values (a Rust enum holding anything else would be undefined behaviour).
#[repr(transparent)]
#[derive(Clone, Copy, PartialEq, Eq)]
#[must_use = "an FMU's status says whether the call did anything"]
pub struct Status(pub c_int);

impl Status {
    /// The status, if it is one the standard defines.
    pub fn known(self) -> Option<Fmi2Status> {
        match self.0 {
            0 => Some(Fmi2Status::Ok),
            1 => Some(Fmi2Status::Warning),
            2 => Some(Fmi2Status::Discard),
            3 => Some(Fmi2Status::Error),
            4 => Some(Fmi2Status::Fatal),
            5 => Some(Fmi2Status::Pending),
            _ => None,
        }
    }

    /// For tests of our own FMUs, which must only return defined statuses.
    #[track_caller]
    pub fn expect_known(self) -> Fmi2Status {
        self.known().unwrap_or_else(|| {
            panic!(
                "the FMU returned {} as fmi2Status, which the standard does not define",
                self.0
            )
        })
    }
}

impl PartialEq<Fmi2Status> for Status {
    fn eq(&self, other: &Fmi2Status) -> bool {
        self.0 == *other as c_int
    }
}

impl std::fmt::Debug for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.known() {
            Some(s) => write!(f, "{}", s.name()),
            None => write!(f, "invalid fmi2Status {}", self.0),
        }
    }
}

#[derive(Clone, Copy)]
pub struct Api {
    pub get_types_platform: unsafe extern "C" fn() -> Fmi2String,
    pub get_version: unsafe extern "C" fn() -> Fmi2String,
    pub set_debug_logging: unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, usize, *const Fmi2String) -> Status,
    pub instantiate: unsafe extern "C" fn(
        Fmi2String,
        Fmi2Type,
        Fmi2String,
        Fmi2String,
        *const Fmi2CallbackFunctions,
        Fmi2Boolean,
        Fmi2Boolean,
    ) -> Fmi2Component,
    pub free_instance: unsafe extern "C" fn(Fmi2Component),
    pub setup_experiment: unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, f64, f64, Fmi2Boolean, f64) -> Status,
    pub enter_initialization_mode: unsafe extern "C" fn(Fmi2Component) -> Status,
    pub exit_initialization_mode: unsafe extern "C" fn(Fmi2Component) -> Status,
    pub terminate: unsafe extern "C" fn(Fmi2Component) -> Status,
    pub reset: unsafe extern "C" fn(Fmi2Component) -> Status,
    pub get_real: unsafe extern "C" fn(Fmi2Component, *const Vr, usize, *mut f64) -> Status,
    pub get_integer: unsafe extern "C" fn(Fmi2Component, *const Vr, usize, *mut Fmi2Integer) -> Status,
    pub get_boolean: unsafe extern "C" fn(Fmi2Component, *const Vr, usize, *mut Fmi2Boolean) -> Status,
    pub get_string: unsafe extern "C" fn(Fmi2Component, *const Vr, usize, *mut Fmi2String) -> Status,
    pub set_real: unsafe extern "C" fn(Fmi2Component, *const Vr, usize, *const f64) -> Status,
    pub set_integer: unsafe extern "C" fn(Fmi2Component, *const Vr, usize, *const Fmi2Integer) -> Status,
    pub set_boolean: unsafe extern "C" fn(Fmi2Component, *const Vr, usize, *const Fmi2Boolean) -> Status,
    pub set_string: unsafe extern "C" fn(Fmi2Component, *const Vr, usize, *const Fmi2String) -> Status,
    pub get_fmu_state: unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Status,
    pub set_fmu_state: unsafe extern "C" fn(Fmi2Component, Fmi2FmuState) -> Status,
    pub free_fmu_state: unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Status,
    pub serialized_fmu_state_size: unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut usize) -> Status,
    pub serialize_fmu_state: unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut Fmi2Byte, usize) -> Status,
    pub de_serialize_fmu_state:
        unsafe extern "C" fn(Fmi2Component, *const Fmi2Byte, usize, *mut Fmi2FmuState) -> Status,
    pub do_step: unsafe extern "C" fn(Fmi2Component, f64, f64, Fmi2Boolean) -> Status,
    pub cancel_step: unsafe extern "C" fn(Fmi2Component) -> Status,
    /// the out-parameter is read as the C int it is, like every returned status
    pub get_status: unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Status) -> Status,
    pub get_real_status: unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut f64) -> Status,
    pub get_integer_status: unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Integer) -> Status,
    pub get_boolean_status: unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Boolean) -> Status,
    pub get_string_status: unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2String) -> Status,
    pub get_directional_derivative:
        unsafe extern "C" fn(Fmi2Component, *const Vr, usize, *const Vr, usize, *const f64, *mut f64) -> Status,
}

/// The function table of the FMU crate linked into the calling binary (as rlib, e.g. a
/// dev-dependency named with `use plant as _;`). Expands to `extern` declarations in the
/// caller, so the linker resolves them against that crate's `#[no_mangle]` functions.
#[macro_export]
macro_rules! linked_api {
    () => {{
        use $crate::fmi2_types::*;
        use $crate::{Status, Vr};
        #[allow(clashing_extern_declarations)]
        unsafe extern "C" {
            fn fmi2GetTypesPlatform() -> Fmi2String;
            fn fmi2GetVersion() -> Fmi2String;
            fn fmi2SetDebugLogging(c: Fmi2Component, on: Fmi2Boolean, n: usize, cats: *const Fmi2String) -> Status;
            fn fmi2Instantiate(
                name: Fmi2String,
                kind: Fmi2Type,
                guid: Fmi2String,
                location: Fmi2String,
                functions: *const Fmi2CallbackFunctions,
                visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Fmi2Component;
            fn fmi2FreeInstance(c: Fmi2Component);
            fn fmi2SetupExperiment(
                c: Fmi2Component,
                td: Fmi2Boolean,
                tol: f64,
                t0: f64,
                sd: Fmi2Boolean,
                t1: f64,
            ) -> Status;
            fn fmi2EnterInitializationMode(c: Fmi2Component) -> Status;
            fn fmi2ExitInitializationMode(c: Fmi2Component) -> Status;
            fn fmi2Terminate(c: Fmi2Component) -> Status;
            fn fmi2Reset(c: Fmi2Component) -> Status;
            fn fmi2GetReal(c: Fmi2Component, vr: *const Vr, n: usize, v: *mut f64) -> Status;
            fn fmi2GetInteger(c: Fmi2Component, vr: *const Vr, n: usize, v: *mut Fmi2Integer) -> Status;
            fn fmi2GetBoolean(c: Fmi2Component, vr: *const Vr, n: usize, v: *mut Fmi2Boolean) -> Status;
            fn fmi2GetString(c: Fmi2Component, vr: *const Vr, n: usize, v: *mut Fmi2String) -> Status;
            fn fmi2SetReal(c: Fmi2Component, vr: *const Vr, n: usize, v: *const f64) -> Status;
            fn fmi2SetInteger(c: Fmi2Component, vr: *const Vr, n: usize, v: *const Fmi2Integer) -> Status;
            fn fmi2SetBoolean(c: Fmi2Component, vr: *const Vr, n: usize, v: *const Fmi2Boolean) -> Status;
            fn fmi2SetString(c: Fmi2Component, vr: *const Vr, n: usize, v: *const Fmi2String) -> Status;
            fn fmi2GetFMUstate(c: Fmi2Component, s: *mut Fmi2FmuState) -> Status;
            fn fmi2SetFMUstate(c: Fmi2Component, s: Fmi2FmuState) -> Status;
            fn fmi2FreeFMUstate(c: Fmi2Component, s: *mut Fmi2FmuState) -> Status;
            fn fmi2SerializedFMUstateSize(c: Fmi2Component, s: Fmi2FmuState, n: *mut usize) -> Status;
            fn fmi2SerializeFMUstate(c: Fmi2Component, s: Fmi2FmuState, b: *mut Fmi2Byte, n: usize) -> Status;
            fn fmi2DeSerializeFMUstate(c: Fmi2Component, b: *const Fmi2Byte, n: usize, s: *mut Fmi2FmuState) -> Status;
            fn fmi2DoStep(c: Fmi2Component, t: f64, h: f64, no_prior: Fmi2Boolean) -> Status;
            fn fmi2CancelStep(c: Fmi2Component) -> Status;
            fn fmi2GetStatus(c: Fmi2Component, k: Fmi2StatusKind, v: *mut Status) -> Status;
            fn fmi2GetRealStatus(c: Fmi2Component, k: Fmi2StatusKind, v: *mut f64) -> Status;
            fn fmi2GetIntegerStatus(c: Fmi2Component, k: Fmi2StatusKind, v: *mut Fmi2Integer) -> Status;
            fn fmi2GetBooleanStatus(c: Fmi2Component, k: Fmi2StatusKind, v: *mut Fmi2Boolean) -> Status;
            fn fmi2GetStringStatus(c: Fmi2Component, k: Fmi2StatusKind, v: *mut Fmi2String) -> Status;
            fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                u: *const Vr,
                nu: usize,
                z: *const Vr,
                nz: usize,
                dz: *const f64,
                du: *mut f64,
            ) -> Status;
        }
        $crate::Api {
            get_types_platform: fmi2GetTypesPlatform,
            get_version: fmi2GetVersion,
            set_debug_logging: fmi2SetDebugLogging,
            instantiate: fmi2Instantiate,
            free_instance: fmi2FreeInstance,
            setup_experiment: fmi2SetupExperiment,
            enter_initialization_mode: fmi2EnterInitializationMode,
            exit_initialization_mode: fmi2ExitInitializationMode,
            terminate: fmi2Terminate,
            reset: fmi2Reset,
            get_real: fmi2GetReal,
            get_integer: fmi2GetInteger,
            get_boolean: fmi2GetBoolean,
            get_string: fmi2GetString,
            set_real: fmi2SetReal,
            set_integer: fmi2SetInteger,
            set_boolean: fmi2SetBoolean,
            set_string: fmi2SetString,
            get_fmu_state: fmi2GetFMUstate,
            set_fmu_state: fmi2SetFMUstate,
            free_fmu_state: fmi2FreeFMUstate,
            serialized_fmu_state_size: fmi2SerializedFMUstateSize,
            serialize_fmu_state: fmi2SerializeFMUstate,
            de_serialize_fmu_state: fmi2DeSerializeFMUstate,
            do_step: fmi2DoStep,
            cancel_step: fmi2CancelStep,
            get_status: fmi2GetStatus,
            get_real_status: fmi2GetRealStatus,
            get_integer_status: fmi2GetIntegerStatus,
            get_boolean_status: fmi2GetBooleanStatus,
            get_string_status: fmi2GetStringStatus,
            get_directional_derivative: fmi2GetDirectionalDerivative,
        }
    }};
}

/// A shared library loaded at run time and its function table. The table's pointers are
/// valid while this value lives.
pub struct Loaded {
    pub api: Api,
    _library: Library,
}

macro_rules! symbol {
    ($lib:expr, $name:literal) => {
        // SAFETY: the pointer type is the one fmi2FunctionTypes.h gives this symbol.
        *unsafe { $lib.get($name) }.map_err(|e| format!("missing {}: {e}", String::from_utf8_lossy($name)))?
    };
}

impl Loaded {
    pub fn load(path: &Path) -> Result<Loaded, String> {
        // SAFETY: loading an FMU binary runs its initializers; that is what importing means.
        let lib = unsafe { Library::new(path) }.map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        let api = Api {
            get_types_platform: symbol!(lib, b"fmi2GetTypesPlatform"),
            get_version: symbol!(lib, b"fmi2GetVersion"),
            set_debug_logging: symbol!(lib, b"fmi2SetDebugLogging"),
            instantiate: symbol!(lib, b"fmi2Instantiate"),
            free_instance: symbol!(lib, b"fmi2FreeInstance"),
            setup_experiment: symbol!(lib, b"fmi2SetupExperiment"),
            enter_initialization_mode: symbol!(lib, b"fmi2EnterInitializationMode"),
            exit_initialization_mode: symbol!(lib, b"fmi2ExitInitializationMode"),
            terminate: symbol!(lib, b"fmi2Terminate"),
            reset: symbol!(lib, b"fmi2Reset"),
            get_real: symbol!(lib, b"fmi2GetReal"),
            get_integer: symbol!(lib, b"fmi2GetInteger"),
            get_boolean: symbol!(lib, b"fmi2GetBoolean"),
            get_string: symbol!(lib, b"fmi2GetString"),
            set_real: symbol!(lib, b"fmi2SetReal"),
            set_integer: symbol!(lib, b"fmi2SetInteger"),
            set_boolean: symbol!(lib, b"fmi2SetBoolean"),
            set_string: symbol!(lib, b"fmi2SetString"),
            get_fmu_state: symbol!(lib, b"fmi2GetFMUstate"),
            set_fmu_state: symbol!(lib, b"fmi2SetFMUstate"),
            free_fmu_state: symbol!(lib, b"fmi2FreeFMUstate"),
            serialized_fmu_state_size: symbol!(lib, b"fmi2SerializedFMUstateSize"),
            serialize_fmu_state: symbol!(lib, b"fmi2SerializeFMUstate"),
            de_serialize_fmu_state: symbol!(lib, b"fmi2DeSerializeFMUstate"),
            do_step: symbol!(lib, b"fmi2DoStep"),
            cancel_step: symbol!(lib, b"fmi2CancelStep"),
            get_status: symbol!(lib, b"fmi2GetStatus"),
            get_real_status: symbol!(lib, b"fmi2GetRealStatus"),
            get_integer_status: symbol!(lib, b"fmi2GetIntegerStatus"),
            get_boolean_status: symbol!(lib, b"fmi2GetBooleanStatus"),
            get_string_status: symbol!(lib, b"fmi2GetStringStatus"),
            get_directional_derivative: symbol!(lib, b"fmi2GetDirectionalDerivative"),
        };
        Ok(Loaded { api, _library: lib })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_six_defined_statuses_are_known() {
        for (raw, name) in [
            "fmi2OK",
            "fmi2Warning",
            "fmi2Discard",
            "fmi2Error",
            "fmi2Fatal",
            "fmi2Pending",
        ]
        .into_iter()
        .enumerate()
        {
            let s = Status(raw as c_int);
            assert_eq!(s.known().map(Fmi2Status::name), Some(name));
            assert_eq!(format!("{s:?}"), name);
        }
        for raw in [-1, 6, 42, c_int::MAX] {
            assert_eq!(Status(raw).known(), None);
            assert_eq!(format!("{:?}", Status(raw)), format!("invalid fmi2Status {raw}"));
        }
        assert!(Status(3) == Fmi2Status::Error && Status(3) != Fmi2Status::Ok);
    }
}
