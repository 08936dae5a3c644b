//! The importer side of FMI 2.0 Co-Simulation, written once for the bench's master and the
//! test harness: the C API as a function table ([`Api`], dlopened by [`Loaded`] or linked
//! in by [`linked_api!`]), an FMU ready to instantiate ([`Fmu`], from a `.fmu` unpacked
//! into a temporary directory by `fmi-import`, or a bare library), one safe [`Instance`] over the table,
//! and callbacks whose logger records what the FMU says ([`Callbacks`]). It knows no model.

pub mod api;
pub mod fmu;
pub mod instance;
pub mod logger;

pub use api::{Api, Loaded, Status, Vr};
pub use fmi_import::{Unpacked, platform_binary};
pub use fmu::Fmu;
pub use instance::{CallError, Instance, Instantiation};
pub use logger::{Callbacks, LoggerKind, Record};

/// For [`linked_api!`].
pub use fmi2_sys as fmi2_types;
