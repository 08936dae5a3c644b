//! Test, fuzz and benchmark harness for FMI 2.0 Co-Simulation FMUs built on the `fmi2`
//! layer. Everything goes through the C functions of the standard, taken either from an
//! FMU crate linked into the binary ([`linked_api!`]) or from a `.so` loaded at run time
//! ([`Loaded`]).

pub mod alloc;
pub mod api;
pub mod checks;
pub mod driver;
pub mod program;
pub mod regressions;
pub mod session;
pub mod signals;
mod suite;

pub use alloc::{CountingAlloc, count_allocations};
pub use api::{Api, Loaded, Unpacked, Vr};
pub use session::{Callbacks, LoggerKind, Record, Session, Spec};

/// For [`linked_api!`].
pub use fmi2::types as fmi2_types;
/// Re-exported for [`c_abi_suite!`].
pub use proptest;
