//! The version-neutral part of the FMU layer, below the FMI 2.0 and FMI 3.0 adapters:
//! what the generated code says about a model ([`description`]), the value store
//! ([`values`]), what a model provides ([`model`]), the Co-Simulation state machine around
//! it ([`instance`]), the saved FMU state and its byte form ([`snapshot`], on [`codec`]),
//! logging by category ([`logging`], through each adapter's [`logging::Sink`]) and the
//! wording of a rejected parameter ([`rejection`]), and the pointer checks at the C
//! boundary ([`boundary`]). It knows neither standard's C API.

pub mod boundary;
pub mod codec;
pub mod description;
pub mod instance;
pub mod logging;
pub mod model;
pub mod rejection;
pub mod snapshot;
pub mod status;
pub mod values;

pub use description::{BaseType, Causality, ModelInfo, Start, Variability, Variable, VrTable};
pub use instance::{Instance, MachineState, Standard};
pub use logging::{CATEGORIES as LOG_CATEGORIES, LogCategory};
pub use model::{Model, StepContext, StepFailure};
pub use snapshot::Snapshot;
pub use status::Status;
pub use values::Values;
