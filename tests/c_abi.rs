//! The VelocityFrictionObserver FMU through its C functions, linked into this test binary
//! as rlib: no heap allocation on the step path, 8 concurrent instances bit-identical to
//! sequential ones, importer quirks, arbitrary FMU-state bytes and random call sequences
//! (a bounded, deterministic version of the fuzz targets in fuzz/).

use fmi2_harness::{CountingAlloc, Spec, checks, linked_api, program};
use proptest::prelude::*;
use velocity_friction_observer as _;

#[global_allocator]
static ALLOC: CountingAlloc = CountingAlloc;

/// Sensor signals of a left turn from rigid-body kinematics, ramped in over 0.5 s; each
/// instance `k` drives a little faster and turns a little harder.
fn drive(name: &str, t_s: f64, k: usize) -> f64 {
    let k = k as f64;
    let ramp = (t_s / 0.5).min(1.0);
    let (vx, vy) = (20.0 + 0.5 * k, -0.3);
    let ay = (3.0 + 0.3 * k) * ramp;
    let r = ay / vx;
    let (lf, lr, b, reff) = (1.232, 1.468, 1.5, 0.353);
    let delta = 0.05 * ramp * (1.0 + 0.05 * k);
    let wheel = |side: f64, front: bool| {
        let d = if front { delta } else { 0.0 };
        let vxw = vx - side * b / 2.0 * r;
        let vyw = vy + if front { lf * r } else { -lr * r };
        (vxw * d.cos() + vyw * d.sin()) / reff
    };
    match name {
        "ax" => 0.1 * (t_s * 3.0).sin(),
        "ay" => ay,
        "yawRate" => r,
        "delta_fl" | "delta_fr" => delta,
        "delta_rl" | "delta_rr" => 0.0,
        "omega_fl" => wheel(1.0, true),
        "omega_fr" => wheel(-1.0, true),
        "omega_rl" => wheel(1.0, false),
        "omega_rr" => wheel(-1.0, false),
        "torque_fl" | "torque_fr" => 0.0,
        "torque_rl" | "torque_rr" => 60.0 + 5.0 * k,
        other => panic!("unexpected input {other}"),
    }
}

fn spec() -> Spec {
    Spec::new(&velocity_friction_observer::md::INFO, drive)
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
