//! Test, fuzz and benchmark harness for FMI 2.0 Co-Simulation FMUs built on the `fmi2`
//! layer. Everything goes through the C functions of the standard, taken either from an
//! FMU crate linked into the binary ([`linked_api!`]) or from a binary loaded at run time
//! ([`driver::Target`], over `fmi2_import::Fmu`); the importer side (function table,
//! unpacking, the one safe `Instance`, recording logger) is the `fmi2-import` crate, which
//! the bench's master uses too. [`fmi3`] is the FMI 3.0 contract suite, over `fmi3-import`,
//! on the FMI 3.0 archives' binaries ([`fmi3_suite!`]).

pub mod alloc;
pub mod checks;
pub mod driver;
pub mod fmi3;
pub mod program;
pub mod regressions;
pub mod session;
pub mod signals;
mod suite;

pub use alloc::{CountingAlloc, count_allocations};
pub use fmi2_import::{Api, Callbacks, LoggerKind, Record, Vr, linked_api, platform_binary};
/// Re-exported for [`c_abi_suite!`] and [`fmi3_suite!`].
pub use proptest;
pub use session::{Session, Spec};
pub use {fmi_import, fmi3_import};
