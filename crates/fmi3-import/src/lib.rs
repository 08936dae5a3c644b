//! The importer side of FMI 3.0 Co-Simulation, beside `fmi2-import` and sharing its
//! version-neutral parts (`fmi-import`: the unpacked archive, the log, the call error):
//! the C API as a function table loaded from an FMU's binary ([`Api`], [`Loaded`]), the
//! FMI 3.0 model description ([`description`]), an FMU ready to instantiate ([`Fmu`]) and
//! one safe [`Instance`] whose logMessage callback records what the FMU says. It knows no
//! model.

pub mod api;
pub mod description;
pub mod fmu;
pub mod instance;

pub use api::{Api, Loaded, Status, Vr};
pub use fmi_import::{Log, Record};
pub use fmu::Fmu;
pub use instance::{CallError, Instance, Instantiation, StepResult, log_message};
