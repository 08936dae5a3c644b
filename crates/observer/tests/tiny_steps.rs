//! A master's rounding step (found by fuzzing the FMU: 1e-300 s) must not corrupt the state.

use observer::{Inputs, Observer, Params, State};

fn turn(r: f64) -> Inputs {
    Inputs {
        ay_mps2: 5.0,
        yaw_rate_radps: r,
        delta_rad: [0.06, 0.06, 0.0, 0.0],
        omega_radps: [63.0; 4],
        ..Inputs::default()
    }
}

#[test]
fn slivers_of_a_step_leave_the_state_finite_and_decodable() {
    let mut o = Observer::new(Params::default()).unwrap();
    o.step(&turn(0.2), 1e-3).unwrap();
    for (k, dt) in [1e-300, 5e-324, 1e-15, 1e-12, 1e-9, 1e-3].into_iter().enumerate() {
        // the yaw rate changes with every call, the worst case for a derivative
        o.step(&turn(0.2 + 0.01 * k as f64), dt).unwrap();
        let e = o.estimate();
        assert!(
            e.vx_mps.is_finite() && e.mu.is_finite() && e.fx_n.iter().all(|f| f.is_finite()),
            "dt {dt}: {e:?}"
        );
        assert_eq!(State::from_bytes(&o.state().to_bytes()), Ok(o.state()), "dt {dt}");
    }
}

#[test]
fn seeding_from_initial_inputs_gives_an_estimate_before_the_first_step() {
    let mut at_rest = Observer::new(Params::default()).unwrap();
    assert_eq!(at_rest.seed_from(&Inputs::default()), Ok(false));
    assert!(!at_rest.state().is_seeded());

    let mut o = Observer::new(Params::default()).unwrap();
    assert_eq!(o.seed_from(&turn(0.2)), Ok(true));
    assert!((o.estimate().vx_mps - 63.0 * 0.353).abs() < 0.3);
    // seeding once more changes nothing; the first step continues from the seed
    let seeded = o.state();
    assert_eq!(o.seed_from(&turn(0.3)), Ok(false));
    assert_eq!(o.state(), seeded);
    let mut nan = turn(0.2);
    nan.ay_mps2 = f64::NAN;
    assert!(Observer::new(Params::default()).unwrap().seed_from(&nan).is_err());
}
