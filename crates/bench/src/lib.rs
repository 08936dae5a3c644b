//! The co-simulation bench: a master that couples FMI 2.0 Co-Simulation FMUs through their
//! C API only, so any plant whose variables match the connections can be swapped in.

pub mod importer;
