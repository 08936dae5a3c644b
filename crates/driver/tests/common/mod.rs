//! What the driver's two C-ABI suites (linked and packaged) share.

/// Instance k plays its own scenario (they differ within the first 3 s), odd ones mirrored,
/// so that the concurrent-instances check compares instances that really differ.
pub fn play_scenario_k(s: &mut fmi2_harness::Session, k: usize) {
    // 1-4: 5.1-5.4, 6-9: brake-turn, low-speed, mu-step, sine
    let number = [1, 2, 3, 4, 6, 7, 8, 9][k % 8];
    let st = s.set_integer(&[scenario_driver::md::vr::SCENARIONUMBER], &[number]);
    s.expect_ok(st, "fmi2SetInteger(scenarioNumber)");
    let st = s.set_boolean(&[scenario_driver::md::vr::MIRROR], &[i32::from(k % 2 == 1)]);
    s.expect_ok(st, "fmi2SetBoolean(mirror)");
}
