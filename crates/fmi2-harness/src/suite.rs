//! The C-ABI suite every FMU of the workspace runs, as one macro: each FMU crate's
//! `tests/c_abi.rs` is then a single invocation naming its description and input signals.

/// Expands to the suite's tests for the FMU crate linked into the calling test binary
/// (`$fmu` names that crate, `$spec` builds its [`crate::Spec`], `$concurrent_steps` is the
/// length of the 8-thread run). Also installs the counting allocator the allocation test
/// needs, so use it once per test binary.
///
/// `c_abi_suite!(packaged $fmu, "ModelIdentifier", $spec, $steps)` runs the same checks on
/// the binary shipped in `fmu/<ModelIdentifier>.fmu` for the platform the test runs on
/// (linux64, or win64 under Wine), loaded at run time, except the allocation check: a
/// loaded library allocates with its own allocator, which the test binary cannot count.
#[macro_export]
macro_rules! c_abi_suite {
    ($fmu:ident, $spec:expr, $concurrent_steps:expr) => {
        use $fmu as _;

        #[global_allocator]
        static ALLOC: $crate::CountingAlloc = $crate::CountingAlloc;

        fn api() -> $crate::Api {
            $crate::linked_api!()
        }

        #[test]
        fn no_heap_allocation_on_the_step_path() {
            $crate::checks::no_heap_allocation_on_the_step_path(&api(), &spec());
        }

        $crate::c_abi_suite!(@checks $spec, $concurrent_steps);
    };
    (packaged $fmu:ident, $model_identifier:expr, $spec:expr, $concurrent_steps:expr) => {
        fn api() -> &'static $crate::Api {
            static PACKAGED: std::sync::OnceLock<$crate::driver::Target> = std::sync::OnceLock::new();
            &PACKAGED
                .get_or_init(|| {
                    $crate::driver::Target::fmu(&$crate::driver::packaged($model_identifier))
                        .unwrap_or_else(|e| panic!("{e}"))
                })
                .api()
        }

        #[test]
        fn the_packaged_binary_is_the_one_for_this_platform() {
            let target = $crate::driver::Target::fmu(&$crate::driver::packaged($model_identifier)).unwrap();
            assert!(target.fmu.binary.ends_with($crate::platform_binary($model_identifier)));
        }

        $crate::c_abi_suite!(@checks $spec, $concurrent_steps);
    };
    (@checks $spec:expr, $concurrent_steps:expr) => {
        use $crate::proptest::prelude::*;
        use $crate::{Spec, checks, program};

        fn spec() -> Spec {
            $spec
        }

        #[test]
        fn eight_concurrent_instances_are_bit_identical_to_sequential_ones() {
            checks::concurrent_equals_sequential(&api(), &spec(), $concurrent_steps);
        }

        #[test]
        fn importer_quirks() {
            checks::importer_quirks(&api(), &spec());
        }

        #[test]
        fn value_references_resolve_exactly() {
            checks::value_references_resolve_exactly(&api(), &spec());
        }

        #[test]
        fn instantiate_free_cycles() {
            checks::instantiate_free_cycles(&api(), &spec(), 200);
        }

        /// A fixed set of programs: besides the invariants, they must really step, restore
        /// and deserialize, or the random-sequence checks would prove little.
        #[test]
        fn seeded_call_sequences_keep_the_invariants_and_reach_the_interesting_calls() {
            let stats = program::run_seeded(&api(), &spec(), 0x5eed, 300, 400);
            println!("{stats:?}");
            assert!(stats.steps_ok > 400, "{stats:?}");
            assert!(stats.restores_compared > 50, "{stats:?}");
            assert!(stats.deserialized_ok > 20, "{stats:?}");
            assert!(stats.errors > 1000, "{stats:?}");
        }

        #[test]
        fn fuzz_findings_stay_fixed() {
            for data in $crate::regressions::CALLS {
                let _ = program::run_program(&api(), &spec(), data);
            }
            for data in $crate::regressions::STATE_BYTES {
                checks::deserialize_arbitrary(&api(), &spec(), data);
            }
        }

        proptest! {
            #![proptest_config(ProptestConfig { cases: 200, max_shrink_iters: 2000, ..ProptestConfig::default() })]

            #[test]
            fn random_call_sequences_keep_the_invariants(data in $crate::proptest::collection::vec(any::<u8>(), 0..600)) {
                let _ = program::run_program(&api(), &spec(), &data);
            }

            #[test]
            fn arbitrary_state_bytes_are_rejected_or_sane(data in $crate::proptest::collection::vec(any::<u8>(), 0..700)) {
                checks::deserialize_arbitrary(&api(), &spec(), &data);
            }
        }
    };
}
