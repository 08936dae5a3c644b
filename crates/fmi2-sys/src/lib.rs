//! The C types of the FMI 2.0 standard (fmi2TypesPlatform.h, fmi2FunctionTypes.h), written
//! out by hand so that the shipped crates need no bindgen/libclang at build time. The
//! exporter layer (`fmi2`) and the importer (`fmi2-import`) both use them, and neither
//! depends on the other. The layouts are checked below; `tests/python/c_importer.c`
//! checks the same numbers against the standard's own headers.

use std::ffi::{c_char, c_int, c_uint, c_void};

pub type Fmi2Component = *mut c_void;
pub type Fmi2ComponentEnvironment = *mut c_void;
pub type Fmi2FmuState = *mut c_void;
pub type Fmi2ValueReference = c_uint;
pub type Fmi2Real = f64;
pub type Fmi2Integer = c_int;
/// `fmi2Boolean` is an `int` in fmi2TypesPlatform.h, not a C `bool`.
pub type Fmi2Boolean = c_int;
pub type Fmi2Char = c_char;
pub type Fmi2String = *const c_char;
pub type Fmi2Byte = c_char;

pub const FMI2_TRUE: Fmi2Boolean = 1;
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2Status`. Returned as a C enum, i.e. an `int`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi2Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

impl Fmi2Status {
    pub fn name(self) -> &'static str {
        match self {
            Self::Ok => "fmi2OK",
            Self::Warning => "fmi2Warning",
            Self::Discard => "fmi2Discard",
            Self::Error => "fmi2Error",
            Self::Fatal => "fmi2Fatal",
            Self::Pending => "fmi2Pending",
        }
    }
}

/// `fmi2Type` (fmi2ModelExchange = 0, fmi2CoSimulation = 1). Kept as a plain int at the
/// boundary: an importer may pass any value and we must reject it, not trust it.
pub type Fmi2Type = c_int;
pub const FMI2_MODEL_EXCHANGE: Fmi2Type = 0;
pub const FMI2_CO_SIMULATION: Fmi2Type = 1;

/// `fmi2StatusKind`, also taken as a plain int for the same reason.
pub type Fmi2StatusKind = c_int;
pub const FMI2_DO_STEP_STATUS: Fmi2StatusKind = 0;
pub const FMI2_PENDING_STATUS: Fmi2StatusKind = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
pub const FMI2_TERMINATED: Fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: a C variadic function; we always call it with a "%s" format so
/// that a '%' in a message can never be read as a conversion.
pub type Fmi2CallbackLogger =
    unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...);
pub type Fmi2CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
pub type Fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
pub type Fmi2StepFinished = unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status);

/// `fmi2CallbackFunctions`. Every member may be NULL in practice, so all are `Option`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct Fmi2CallbackFunctions {
    pub logger: Option<Fmi2CallbackLogger>,
    pub allocate_memory: Option<Fmi2CallbackAllocateMemory>,
    pub free_memory: Option<Fmi2CallbackFreeMemory>,
    pub step_finished: Option<Fmi2StepFinished>,
    pub component_environment: Fmi2ComponentEnvironment,
}

pub const FMI2_TYPES_PLATFORM: &std::ffi::CStr = c"default";
pub const FMI2_VERSION: &std::ffi::CStr = c"2.0";

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{offset_of, size_of};

    /// The same numbers tests/python/c_importer.c asserts against the standard's headers.
    #[test]
    fn layouts_match_fmi2_function_types_h() {
        assert_eq!(size_of::<Fmi2Boolean>(), 4);
        assert_eq!(size_of::<Fmi2ValueReference>(), 4);
        assert_eq!(size_of::<Fmi2Status>(), 4);
        assert_eq!(size_of::<Fmi2CallbackFunctions>(), 40);
        assert_eq!(offset_of!(Fmi2CallbackFunctions, logger), 0);
        assert_eq!(offset_of!(Fmi2CallbackFunctions, allocate_memory), 8);
        assert_eq!(offset_of!(Fmi2CallbackFunctions, free_memory), 16);
        assert_eq!(offset_of!(Fmi2CallbackFunctions, step_finished), 24);
        assert_eq!(offset_of!(Fmi2CallbackFunctions, component_environment), 32);
        assert_eq!(Fmi2Status::Pending as i32, 5);
        assert_eq!((FMI2_MODEL_EXCHANGE, FMI2_CO_SIMULATION), (0, 1));
        assert_eq!(
            (
                FMI2_DO_STEP_STATUS,
                FMI2_PENDING_STATUS,
                FMI2_LAST_SUCCESSFUL_TIME,
                FMI2_TERMINATED
            ),
            (0, 1, 2, 3)
        );
    }
}
