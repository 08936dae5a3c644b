//! Random sequences of FMI calls with random arguments on the plant FMU (see
//! fmi2_harness::program for the call set and the invariants checked after every call).
#![no_main]

use fmi2_harness::{Spec, linked_api, program, signals};
use libfuzzer_sys::fuzz_target;
use plant as _;
use std::sync::OnceLock;

static SPEC: OnceLock<Spec> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let spec = SPEC.get_or_init(|| Spec::new(&plant::md::INFO, signals::plant));
    let _ = program::run_program(&linked_api!(), spec, data);
});
