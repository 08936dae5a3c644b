//! The ScenarioDriver FMU through its C functions, linked into this test binary as rlib:
//! no heap allocation on the step path, 8 concurrent instances bit-identical to sequential
//! ones, importer quirks, arbitrary FMU-state bytes and random call sequences.

fmi2_harness::c_abi_suite!(
    scenario_driver,
    Spec::new(&scenario_driver::md::INFO, fmi2_harness::signals::driver).configured(play_scenario_k),
    3000
);

/// Instance k plays its own scenario (they differ within the first 3 s), odd ones mirrored.
fn play_scenario_k(s: &mut fmi2_harness::Session, k: usize) {
    const IDS: [&str; 8] = ["5.1", "5.2", "5.3", "5.4", "brake-turn", "low-speed", "mu-step", "sine"];
    let st = s.set_string(&[scenario_driver::md::vr::SCENARIO], &[IDS[k % IDS.len()]]);
    s.expect_ok(st, "fmi2SetString(scenario)");
    let st = s.set_boolean(&[scenario_driver::md::vr::MIRROR], &[i32::from(k % 2 == 1)]);
    s.expect_ok(st, "fmi2SetBoolean(mirror)");
}
