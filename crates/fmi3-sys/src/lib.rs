//! The C types of the FMI 3.0 standard (fmi3PlatformTypes.h, fmi3FunctionTypes.h), written
//! out by hand, as `fmi2-sys` does for FMI 2.0, so that no build needs bindgen/libclang.
//! The layouts are asserted below and, against the standard's own headers, by
//! `tests/python/fmi3_layouts.c` (`tests/python/test_c_abi.py`).
//!
//! Two choices at the boundary, where the other side may break the contract:
//! - `fmi3Boolean` is a C `bool`, one byte. It is taken as a `u8` (same size and calling
//!   convention on every FMI 3.0 platform) and read as "non-zero is true": a Rust `bool`
//!   holding anything but 0 or 1, which a foreign importer could pass, would be undefined
//!   behaviour.
//! - The enums (`fmi3Status`, `fmi3DependencyKind`, `fmi3IntervalQualifier`) are C ints:
//!   the importer reads a returned status as the int it is, never as a Rust enum.

use std::ffi::{c_char, c_int, c_void};

pub type Fmi3Instance = *mut c_void;
pub type Fmi3InstanceEnvironment = *mut c_void;
pub type Fmi3FmuState = *mut c_void;
pub type Fmi3ValueReference = u32;
pub type Fmi3Float32 = f32;
pub type Fmi3Float64 = f64;
pub type Fmi3Int8 = i8;
pub type Fmi3UInt8 = u8;
pub type Fmi3Int16 = i16;
pub type Fmi3UInt16 = u16;
pub type Fmi3Int32 = i32;
pub type Fmi3UInt32 = u32;
pub type Fmi3Int64 = i64;
pub type Fmi3UInt64 = u64;
/// C `bool`, as a byte (see the module's note).
pub type Fmi3Boolean = u8;
pub type Fmi3Char = c_char;
pub type Fmi3String = *const c_char;
pub type Fmi3Byte = u8;
pub type Fmi3Binary = *const u8;
/// C `bool`, as a byte.
pub type Fmi3Clock = u8;

pub const FMI3_TRUE: Fmi3Boolean = 1;
pub const FMI3_FALSE: Fmi3Boolean = 0;

/// `fmi3Status`, a C enum.
pub type Fmi3Status = c_int;
pub const FMI3_OK: Fmi3Status = 0;
pub const FMI3_WARNING: Fmi3Status = 1;
pub const FMI3_DISCARD: Fmi3Status = 2;
pub const FMI3_ERROR: Fmi3Status = 3;
pub const FMI3_FATAL: Fmi3Status = 4;

/// The name of a status the standard defines; None for any other int.
pub fn status_name(status: Fmi3Status) -> Option<&'static str> {
    ["fmi3OK", "fmi3Warning", "fmi3Discard", "fmi3Error", "fmi3Fatal"]
        .get(usize::try_from(status).ok()?)
        .copied()
}

/// `fmi3DependencyKind`, a C enum.
pub type Fmi3DependencyKind = c_int;
pub const FMI3_INDEPENDENT: Fmi3DependencyKind = 0;
pub const FMI3_CONSTANT: Fmi3DependencyKind = 1;
pub const FMI3_FIXED: Fmi3DependencyKind = 2;
pub const FMI3_TUNABLE: Fmi3DependencyKind = 3;
pub const FMI3_DISCRETE: Fmi3DependencyKind = 4;
pub const FMI3_DEPENDENT: Fmi3DependencyKind = 5;

/// `fmi3IntervalQualifier`, a C enum.
pub type Fmi3IntervalQualifier = c_int;
pub const FMI3_INTERVAL_NOT_YET_KNOWN: Fmi3IntervalQualifier = 0;
pub const FMI3_INTERVAL_UNCHANGED: Fmi3IntervalQualifier = 1;
pub const FMI3_INTERVAL_CHANGED: Fmi3IntervalQualifier = 2;

/// `fmi3LogMessageCallback`. Unlike FMI 2.0's logger it is not variadic: the message is
/// already formatted, so Rust can call and define it without a C shim.
pub type Fmi3LogMessageCallback = unsafe extern "C" fn(Fmi3InstanceEnvironment, Fmi3Status, Fmi3String, Fmi3String);
pub type Fmi3ClockUpdateCallback = unsafe extern "C" fn(Fmi3InstanceEnvironment);
pub type Fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
    Fmi3InstanceEnvironment,
    Fmi3Float64,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Float64,
);
pub type Fmi3LockPreemptionCallback = unsafe extern "C" fn();
pub type Fmi3UnlockPreemptionCallback = unsafe extern "C" fn();

pub const FMI3_VERSION: &std::ffi::CStr = c"3.0";

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::size_of;

    /// The same numbers tests/python/fmi3_layouts.c asserts against the standard's headers.
    #[test]
    fn layouts_match_fmi3_platform_types_h() {
        assert_eq!(size_of::<Fmi3Boolean>(), 1);
        assert_eq!(size_of::<Fmi3Clock>(), 1);
        assert_eq!(size_of::<Fmi3ValueReference>(), 4);
        assert_eq!(size_of::<Fmi3Status>(), 4);
        assert_eq!(size_of::<Fmi3Instance>(), size_of::<usize>());
        assert_eq!((FMI3_OK, FMI3_FATAL), (0, 4));
        assert_eq!((FMI3_INDEPENDENT, FMI3_DEPENDENT), (0, 5));
        assert_eq!((FMI3_INTERVAL_NOT_YET_KNOWN, FMI3_INTERVAL_CHANGED), (0, 2));
        assert_eq!(FMI3_VERSION.to_bytes(), b"3.0");
    }

    #[test]
    fn only_the_five_defined_statuses_have_names() {
        assert_eq!(status_name(FMI3_DISCARD), Some("fmi3Discard"));
        assert_eq!(status_name(5), None);
        assert_eq!(status_name(-1), None);
    }
}
