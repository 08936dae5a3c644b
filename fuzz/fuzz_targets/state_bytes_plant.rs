//! fmi2DeSerializeFMUstate on the plant FMU with arbitrary bytes: as they are, spliced
//! into a valid state, and as the payload of a well-formed envelope (right GUID
//! fingerprint and checksum), so that the value and model decoders see them too.
#![no_main]

use fmi2_harness::{Spec, checks, linked_api, signals};
use libfuzzer_sys::fuzz_target;
use plant as _;
use std::sync::OnceLock;

static SPEC: OnceLock<Spec> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let spec = SPEC.get_or_init(|| Spec::new(&plant::md::INFO, signals::plant));
    checks::deserialize_arbitrary(&linked_api!(), spec, data);
});
