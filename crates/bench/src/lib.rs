//! The co-simulation bench: a master that couples FMI 2.0 Co-Simulation FMUs through their
//! C API only, so any plant whose variables match the connections can be swapped in.
//!
//! Layers, each with one job: `ssp` reads the system, `fmi2_import` (a crate of its own,
//! shared with the test harness) drives one FMU, `master`
//! steps the coupled system and records it, `variant` turns a scenario into an experiment, `metrics` scores a recording,
//! `plot` and `report` show it, `runner` ties one run together.

pub mod digest;
pub mod dispersion;
pub mod floors;
pub mod instructions;
pub mod latency;
pub mod master;
pub mod metrics;
pub mod plot;
pub mod record;
pub mod report;
pub mod runner;
pub mod shortfalls;
pub mod ssp;
pub mod sweep;
pub mod variant;
