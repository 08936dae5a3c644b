//! The ScenarioDriver FMU through its C functions: linked into this test binary as rlib,
//! and as the binary shipped in fmu/ScenarioDriver.fmu for this platform (under Wine: the
//! win64 DLL), loaded at run time as an importer loads it. No heap allocation on the step
//! path, 8 concurrent instances bit-identical to sequential ones, importer quirks,
//! arbitrary FMU-state bytes and random call sequences.

/// Instance k plays its own scenario (they differ within the first 3 s), odd ones mirrored,
/// so that the concurrent-instances check compares instances that really differ.
fn play_scenario_k(s: &mut fmi2_harness::Session, k: usize) {
    // 1-4: 5.1-5.4, 6-9: brake-turn, low-speed, mu-step, sine
    let number = [1, 2, 3, 4, 6, 7, 8, 9][k % 8];
    let st = s.set_integer(&[scenario_driver::md::vr::SCENARIO_NUMBER], &[number]);
    s.expect_ok(st, "fmi2SetInteger(scenarioNumber)");
    let st = s.set_boolean(&[scenario_driver::md::vr::MIRROR], &[i32::from(k % 2 == 1)]);
    s.expect_ok(st, "fmi2SetBoolean(mirror)");
}

mod linked {
    fmi2_harness::c_abi_suite!(
        scenario_driver,
        Spec::new(&scenario_driver::md::INFO, fmi2_harness::signals::driver).configured(super::play_scenario_k),
        3000
    );
}

mod packaged {
    fmi2_harness::c_abi_suite!(
        packaged scenario_driver,
        "ScenarioDriver",
        Spec::new(&scenario_driver::md::INFO, fmi2_harness::signals::driver).configured(super::play_scenario_k),
        3000
    );
}

/// The FMI 3.0 interface of the same binary, from fmu/fmi3/ScenarioDriver.fmu, through our
/// own FMI 3.0 importer. Its instances play the default scenario: the FMI 3.0 suite sets
/// no parameters.
mod fmi3 {
    fmi2_harness::fmi3_suite!(
        "ScenarioDriver",
        fmi2_harness::Spec::new(&scenario_driver::md::INFO, fmi2_harness::signals::driver),
        3000
    );
}
