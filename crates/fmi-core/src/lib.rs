//! The version-neutral part of the FMU layer: what the generated code says about a model
//! ([`description`]), the value store ([`values`]), the little-endian codec of the FMU
//! state ([`codec`]) and the wording of a rejected parameter ([`rejection`]). It knows no
//! C API: `fmi2` exports FMI 2.0 over it and re-exports it under its own paths.

pub mod codec;
pub mod description;
pub mod rejection;
pub mod values;

pub use description::{BaseType, Causality, ModelInfo, Start, Variability, Variable, VrTable};
pub use values::Values;
