//! The C-ABI suite every FMU of the workspace runs, as one macro: each FMU crate's
//! `tests/c_abi.rs` is then a single invocation naming its description and input signals.

/// Expands to the suite's tests for the FMU crate linked into the calling test binary
/// (`$fmu` names that crate, `$spec` builds its [`crate::Spec`], `$concurrent_steps` is the
/// length of the 8-thread run). Also installs the counting allocator the allocation test
/// needs, so use it once per test binary.
#[macro_export]
macro_rules! c_abi_suite {
    ($fmu:ident, $spec:expr, $concurrent_steps:expr) => {
        use $fmu as _;
        use $crate::proptest::prelude::*;
        use $crate::{CountingAlloc, Spec, checks, linked_api, program};

        #[global_allocator]
        static ALLOC: CountingAlloc = CountingAlloc;

        fn spec() -> Spec {
            $spec
        }

        #[test]
        fn no_heap_allocation_on_the_step_path() {
            checks::no_heap_allocation_on_the_step_path(&linked_api!(), &spec());
        }

        #[test]
        fn eight_concurrent_instances_are_bit_identical_to_sequential_ones() {
            checks::concurrent_equals_sequential(&linked_api!(), &spec(), $concurrent_steps);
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

        /// A fixed set of programs: besides the invariants, they must really step, restore
        /// and deserialize, or the random-sequence checks would prove little.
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
            for data in $crate::regressions::CALLS {
                let _ = program::run_program(&linked_api!(), &spec(), data);
            }
            for data in $crate::regressions::STATE_BYTES {
                checks::deserialize_arbitrary(&linked_api!(), &spec(), data);
            }
        }

        proptest! {
            #![proptest_config(ProptestConfig { cases: 200, max_shrink_iters: 2000, ..ProptestConfig::default() })]

            #[test]
            fn random_call_sequences_keep_the_invariants(data in $crate::proptest::collection::vec(any::<u8>(), 0..600)) {
                let _ = program::run_program(&linked_api!(), &spec(), &data);
            }

            #[test]
            fn arbitrary_state_bytes_are_rejected_or_sane(data in $crate::proptest::collection::vec(any::<u8>(), 0..700)) {
                checks::deserialize_arbitrary(&linked_api!(), &spec(), &data);
            }
        }
    };
}
