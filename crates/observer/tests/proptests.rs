//! Property tests: random finite inputs in a physical envelope never make the state
//! non-finite; decoding arbitrary or corrupted bytes never panics.

use observer::{Estimator, Inputs, Observer, Params, State};
use proptest::prelude::*;

fn inputs() -> impl Strategy<Value = Inputs> {
    (
        -12.0..12.0f64,
        -12.0..12.0f64,
        -1.5..1.5f64,
        -0.6..0.6f64,
        -0.05..0.05f64,
        prop::array::uniform4(-20.0..160.0f64),
        prop::array::uniform4(-3000.0..3000.0f64),
    )
        .prop_map(|(ax, ay, r, df, dr, omega, torque)| Inputs {
            ax_mps2: ax,
            ay_mps2: ay,
            yaw_rate_radps: r,
            delta_rad: [df, df * 0.95, dr, dr],
            omega_radps: omega,
            torque_nm: torque,
        })
}

fn all_finite(obs: &Observer) -> bool {
    let e = obs.estimate();
    let scalars = [
        e.vx_mps,
        e.vy_mps,
        e.mu,
        e.sideslip_rad,
        e.mu_lower,
        e.mu_upper,
        e.excitation,
    ];
    scalars.iter().chain(&e.fx_n).chain(&e.fy_n).all(|v| v.is_finite())
        && State::from_bytes(&obs.state().to_bytes()).is_ok()
        && e.mu_lower <= e.mu
        && e.mu <= e.mu_upper
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_inputs_keep_the_state_finite(
        seq in prop::collection::vec((inputs(), 1e-4..0.03f64), 1..25),
        paper in any::<bool>(),
    ) {
        let mode = if paper { Estimator::Paper } else { Estimator::Ekf };
        let mut obs = Observer::new(Params { estimator: mode, ..Params::default() }).unwrap();
        for (inp, dt) in &seq {
            obs.step(inp, *dt).unwrap();
            prop_assert!(all_finite(&obs), "non-finite after {:?}", inp);
        }
    }

    #[test]
    fn decoding_random_bytes_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        let _ = State::from_bytes(&bytes);
    }

    #[test]
    fn decoding_corrupted_state_never_panics(pos in 0usize..400, val in any::<u8>(), cut in 0usize..400) {
        let mut obs = Observer::new(Params::default()).unwrap();
        obs.step(&Inputs { omega_radps: [60.0; 4], ..Inputs::default() }, 0.01).unwrap();
        let mut bytes = obs.state().to_bytes();
        let n = bytes.len();
        bytes[pos % n] = val;
        if let Ok(s) = State::from_bytes(&bytes) {
            // whatever decodes is usable
            let mut o = Observer::new(Params::default()).unwrap();
            o.set_state(s);
            let _ = o.estimate();
        }
        let _ = State::from_bytes(&bytes[..cut.min(n)]);
    }
}
