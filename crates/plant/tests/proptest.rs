// the standard library's functions check the models here, not run them
#![allow(clippy::disallowed_methods)]
//! Random finite inputs inside a physical envelope never make the state non-finite and
//! never break the basic bounds (loads non-negative, slips bounded, forces within the
//! friction ellipse of the applied mu).

mod common;

use common::all_finite;
use plant::model::{Plant, PlantInputs, PlantParams};
use proptest::prelude::*;

fn input() -> impl Strategy<Value = PlantInputs> {
    (-12.0..12.0f64, 0.0..1.5f64, 0.0..50.0f64, 0.0..4000.0f64).prop_map(|(swa, mu, v, brake)| PlantInputs {
        steering_wheel_angle_rad: swa,
        mu_road: mu,
        speed_setpoint_mps: v,
        // Braking in a third of the segments, hard or soft.
        brake_torque_command_nm: if brake > 2700.0 { brake - 2700.0 } else { 0.0 },
        ..PlantInputs::default()
    })
}

fn params() -> impl Strategy<Value = PlantParams> {
    (0.0..45.0f64, 1.0..1.6f64, 0.0..3000.0f64, any::<u64>(), 0.0..0.05f64).prop_map(
        |(v0, track, torque, seed, noise)| PlantParams {
            initial_speed_mps: v0,
            track_f_m: track,
            track_r_m: track,
            max_drive_torque_nm: torque,
            noise_seed: seed,
            noise_peak_fraction: noise,
            ..PlantParams::default()
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_driving_stays_finite_and_physical(
        p in params(),
        segments in prop::collection::vec((input(), 1e-4..0.05f64, 1usize..40), 1..8),
    ) {
        let mut plant = Plant::new(p).unwrap();
        for (u, dt, n) in segments {
            for _ in 0..n {
                plant.step(&u, dt).unwrap();
                let o = plant.outputs();
                prop_assert!(all_finite(&o), "{o:?}");
                prop_assert!(o.fz_n.iter().all(|&f| f >= 0.0));
                prop_assert!(o.kappa.iter().all(|k| k.abs() <= 1.5));
                prop_assert!(o.alpha_rad.iter().all(|a| a.abs() < 1.5));
                for i in 0..4 {
                    // Load sensitivity can raise a lightly loaded tire's mu above mu_road.
                    let cap = 1.2 * o.mu * o.fz_n[i] + 1e-6;
                    prop_assert!(o.fx_n[i].hypot(o.fy_n[i]) <= cap, "wheel {i}: {o:?}");
                }
                let s = plant.state();
                prop_assert!(s.driver_integral_m.is_finite() && s.time_s.is_finite());
            }
        }
    }
}
