//! The C-ABI suite on the binary shipped in fmu/ScenarioDriver.fmu for this platform (under
//! Wine: the win64 DLL), loaded at run time as an importer loads it.

mod common;

fmi2_harness::c_abi_suite!(
    packaged scenario_driver,
    "ScenarioDriver",
    Spec::new(&scenario_driver::md::INFO, fmi2_harness::signals::driver).configured(common::play_scenario_k),
    3000
);
