//! The VelocityFrictionObserver FMU through its C functions, linked into this test binary
//! as rlib: no heap allocation on the step path, 8 concurrent instances bit-identical to
//! sequential ones, importer quirks, arbitrary FMU-state bytes and random call sequences
//! (a bounded, deterministic version of the fuzz targets in fuzz/).

use fmi2_harness::{CountingAlloc, Spec, checks, linked_api, program, signals};
use proptest::prelude::*;
use velocity_friction_observer as _;

#[global_allocator]
static ALLOC: CountingAlloc = CountingAlloc;

fn spec() -> Spec {
    Spec::new(&velocity_friction_observer::md::INFO, signals::observer)
}

#[test]
fn no_heap_allocation_on_the_step_path() {
    checks::no_heap_allocation_on_the_step_path(&linked_api!(), &spec());
}

#[test]
fn eight_concurrent_instances_are_bit_identical_to_sequential_ones() {
    checks::concurrent_equals_sequential(&linked_api!(), &spec(), 2000);
}

#[test]
fn importer_quirks() {
    checks::importer_quirks(&linked_api!(), &spec());
}

#[test]
fn value_references_resolve_exactly() {
    checks::value_references_resolve_exactly(&linked_api!(), &spec());
}

#[test]
fn instantiate_free_cycles() {
    checks::instantiate_free_cycles(&linked_api!(), &spec(), 200);
}

/// A fixed set of programs: besides the invariants, they must really step, restore and
/// deserialize, or the random-sequence checks would prove little.
#[test]
fn seeded_call_sequences_keep_the_invariants_and_reach_the_interesting_calls() {
    let stats = program::run_seeded(&linked_api!(), &spec(), 0x5eed, 300, 400);
    println!("{stats:?}");
    assert!(stats.steps_ok > 400, "{stats:?}");
    assert!(stats.restores_compared > 50, "{stats:?}");
    assert!(stats.deserialized_ok > 20, "{stats:?}");
    assert!(stats.errors > 1000, "{stats:?}");
}

#[test]
fn fuzz_findings_stay_fixed() {
    for data in fmi2_harness::regressions::CALLS {
        let _ = program::run_program(&linked_api!(), &spec(), data);
    }
    for data in fmi2_harness::regressions::STATE_BYTES {
        checks::deserialize_arbitrary(&linked_api!(), &spec(), data);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, max_shrink_iters: 2000, ..ProptestConfig::default() })]

    #[test]
    fn random_call_sequences_keep_the_invariants(data in proptest::collection::vec(any::<u8>(), 0..600)) {
        let _ = program::run_program(&linked_api!(), &spec(), &data);
    }

    #[test]
    fn arbitrary_state_bytes_are_rejected_or_sane(data in proptest::collection::vec(any::<u8>(), 0..700)) {
        checks::deserialize_arbitrary(&linked_api!(), &spec(), &data);
    }
}
