//! The ScenarioDriver FMU through its C functions, linked into this test binary as rlib:
//! no heap allocation on the step path, 8 concurrent instances bit-identical to sequential
//! ones, importer quirks, arbitrary FMU-state bytes and random call sequences.

mod common;

fmi2_harness::c_abi_suite!(
    scenario_driver,
    Spec::new(&scenario_driver::md::INFO, fmi2_harness::signals::driver).configured(common::play_scenario_k),
    3000
);
