//! Inputs the fuzzers found that once violated an invariant, replayed by both FMUs' tests.

/// `fmi2_harness::program` inputs (calls_* targets).
pub const CALLS: &[&[u8]] = &[
    // The observer in its hold input mode read back a held NaN input: the invariant was
    // too strict (inputs hold what the importer set), now it covers computed Reals only.
    include_bytes!("../regressions/calls-held-nan-input.bin"),
];

/// `checks::deserialize_arbitrary` inputs (state_bytes_* targets).
pub const STATE_BYTES: &[&[u8]] = &[
    // A well-formed envelope whose payload starts with machine-state code 7 (fatal):
    // fmi2SetFMUstate made the instance unusable. The layer now rejects that code.
    include_bytes!("../regressions/state-fatal-machine-code.bin"),
    &[0x00, 0x07],
];
