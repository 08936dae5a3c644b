//! Random sequences of FMI calls with random arguments on the observer FMU (see
//! fmi2_harness::program for the call set and the invariants checked after every call).
#![no_main]

use fmi2_harness::{Spec, linked_api, program, signals};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;
use velocity_friction_observer as _;

static SPEC: OnceLock<Spec> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let spec = SPEC.get_or_init(|| Spec::new(&velocity_friction_observer::md::INFO, signals::observer));
    let _ = program::run_program(&linked_api!(), spec, data);
});
