//! The public API contract the FMU wrapper relies on: construction, t = 0 outputs,
//! input and step-size rejection without side effects, noise reproducibility, state
//! round trips and reset.

mod common;

use common::{all_finite, inputs, plant_with};
use plant::model::{DecodeError, InputError, Plant, PlantInputs, PlantParams, PlantState, StepError};

const V80: f64 = 80.0 / 3.6;

fn assert_send_clone<T: Send + Clone>() {}

#[test]
fn plant_is_send_and_clone() {
    assert_send_clone::<Plant>();
}

#[test]
fn outputs_at_t0_are_free_rolling_straight_ahead() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    let o = plant.outputs();
    assert!(all_finite(&o));
    assert_eq!(o.vx_mps, V80);
    assert_eq!((o.vy_mps, o.yaw_rate_radps, o.sideslip_rad), (0.0, 0.0, 0.0));
    let p = plant.params();
    for w in o.omega_radps {
        assert!((w * p.wheel_radius_m - V80).abs() < 1e-12);
    }
    assert_eq!(o.mu, 0.85);
    assert_eq!(o.fx_n, [0.0; 4]);
    let total: f64 = o.fz_n.iter().sum();
    assert!((total - p.mass_kg * p.gravity_mps2).abs() < 1e-9);
    // Only aerodynamic drag acts: the accelerometer reads a small deceleration.
    assert!(o.ax_mps2 < 0.0 && o.ax_mps2 > -0.2);
    // The driver is trimmed: rear drive torque balances the drag from the start.
    assert!(o.torque_nm[2] > 0.0 && o.torque_nm[0] == 0.0);
    assert_eq!(plant.state().time_s, 0.0);
}

#[test]
fn invalid_parameters_are_rejected_by_new() {
    let e = Plant::new(PlantParams {
        wheel_radius_m: 0.0,
        ..PlantParams::default()
    })
    .unwrap_err();
    assert_eq!(e.name, "wheel_radius_m");
    assert_eq!(e.to_string(), "parameter wheel_radius_m = 0 is invalid: must be > 0");
    let e = Plant::new(PlantParams {
        mf_shape_y: 2.5,
        ..PlantParams::default()
    })
    .unwrap_err();
    assert_eq!((e.name, e.rule), ("mf_shape_y", "must be in (1, 2)"));
}

#[test]
fn invalid_inputs_and_step_sizes_leave_the_state_untouched() {
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    plant.step(&inputs(0.5, 0.85, V80), 0.1).unwrap();
    let before = plant.state().to_bytes();
    let good = inputs(0.5, 0.85, V80);
    let bad_inputs = [
        (
            PlantInputs {
                steering_wheel_angle_rad: f64::NAN,
                ..good
            },
            "steering_wheel_angle_rad",
        ),
        (PlantInputs { mu_road: -0.1, ..good }, "mu_road"),
        (
            PlantInputs {
                mu_road: f64::INFINITY,
                ..good
            },
            "mu_road",
        ),
        (
            PlantInputs {
                speed_setpoint_mps: f64::NEG_INFINITY,
                ..good
            },
            "speed_setpoint_mps",
        ),
        (
            PlantInputs {
                brake_torque_command_nm: -1.0,
                ..good
            },
            "brake_torque_command_nm",
        ),
        (
            PlantInputs {
                mu_road_right: f64::NAN,
                ..good
            },
            "mu_road_right",
        ),
    ];
    for (inp, name) in bad_inputs {
        match plant.step(&inp, 0.01) {
            Err(StepError::Input(InputError { name: n, .. })) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
        assert_eq!(plant.state().to_bytes(), before);
    }
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY, 1e9] {
        assert!(matches!(plant.step(&good, dt), Err(StepError::StepSize { .. })));
        assert_eq!(plant.state().to_bytes(), before);
    }
    let msg = plant
        .step(&PlantInputs { mu_road: -0.1, ..good }, 0.01)
        .unwrap_err()
        .to_string();
    assert_eq!(msg, "input mu_road = -0.1 is invalid: must be finite and >= 0");
}

#[test]
fn any_step_size_is_split_into_equal_substeps() {
    // 1 ms in one call or as 10 calls of 0.1 ms: the same physics to rounding.
    let mut a = Plant::new(PlantParams::default()).unwrap();
    let mut b = a.clone();
    let u = inputs(1.0, 0.85, V80);
    for _ in 0..200 {
        a.step(&u, 1e-3).unwrap();
        for _ in 0..10 {
            b.step(&u, 1e-4).unwrap();
        }
    }
    let (oa, ob) = (a.outputs(), b.outputs());
    assert!((oa.yaw_rate_radps - ob.yaw_rate_radps).abs() < 1e-9);
    assert!((oa.vy_mps - ob.vy_mps).abs() < 1e-9);
    // An awkward step (not a multiple of the internal step) and a long one work too.
    a.step(&u, 0.000_733).unwrap();
    a.step(&u, 0.5).unwrap();
    assert!(all_finite(&a.outputs()));
    assert!((a.state().time_s - (0.2 + 0.000_733 + 0.5)).abs() < 1e-12);
}

fn noisy_params(seed: u64) -> PlantParams {
    PlantParams {
        noise_peak_fraction: 0.03,
        noise_accel_peak_mps2: 0.05,
        noise_yaw_rate_peak_radps: 0.002,
        noise_seed: seed,
        ..PlantParams::default()
    }
}

fn sensor_trace(plant: &mut Plant, steps: usize) -> Vec<u64> {
    let mut bits = Vec::new();
    for k in 0..steps {
        let swa = if k > 100 { 1.0 } else { 0.0 };
        plant.step(&inputs(swa, 0.85, V80), 1e-3).unwrap();
        let o = plant.outputs();
        bits.extend([o.ax_mps2, o.ay_mps2, o.yaw_rate_radps].map(f64::to_bits));
        bits.extend(o.omega_radps.map(f64::to_bits));
    }
    bits
}

#[test]
fn noise_is_reproducible_from_the_seed() {
    let mut a = Plant::new(noisy_params(7)).unwrap();
    let mut b = Plant::new(noisy_params(7)).unwrap();
    let mut c = Plant::new(noisy_params(8)).unwrap();
    assert_eq!(a.outputs().ax_mps2.to_bits(), b.outputs().ax_mps2.to_bits());
    let ta = sensor_trace(&mut a, 500);
    assert_eq!(ta, sensor_trace(&mut b, 500));
    assert_ne!(ta, sensor_trace(&mut c, 500));
    // reset() restarts the same sequence.
    a.reset();
    assert_eq!(sensor_trace(&mut a, 500), ta);
}

#[test]
fn noise_has_the_configured_peak_and_does_not_touch_the_truth() {
    let mut noisy = Plant::new(noisy_params(3)).unwrap();
    let mut clean = Plant::new(PlantParams::default()).unwrap();
    let mut max_rel_omega: f64 = 0.0;
    let mut max_ay_dev: f64 = 0.0;
    for k in 0..3000 {
        let u = inputs(if k > 200 { 1.0 } else { 0.0 }, 0.85, V80);
        noisy.step(&u, 1e-3).unwrap();
        clean.step(&u, 1e-3).unwrap();
        let (n, c) = (noisy.outputs(), clean.outputs());
        // Noise is on the sensors only: the truth evolves bit for bit the same.
        assert_eq!(n.vx_mps.to_bits(), c.vx_mps.to_bits());
        assert_eq!(n.fy_n, c.fy_n);
        assert_eq!(n.torque_nm, c.torque_nm);
        assert_eq!(n.delta_rad, c.delta_rad);
        for i in 0..4 {
            let rel = (n.omega_radps[i] - c.omega_radps[i]).abs() / c.omega_radps[i].abs();
            assert!(rel <= 0.03 + 1e-12);
            max_rel_omega = max_rel_omega.max(rel);
        }
        let dev = (n.ay_mps2 - c.ay_mps2).abs();
        assert!(dev <= 0.03 * c.ay_mps2.abs() + 0.05 + 1e-12);
        max_ay_dev = max_ay_dev.max(dev);
        assert!((n.yaw_rate_radps - c.yaw_rate_radps).abs() <= 0.002 + 1e-15);
    }
    // And it is really there, using most of its range.
    assert!(max_rel_omega > 0.029, "{max_rel_omega}");
    assert!(max_ay_dev > 0.1, "{max_ay_dev}");
}

#[test]
fn sensor_bias_offsets_the_signals_and_not_the_truth() {
    let mut biased = Plant::new(PlantParams {
        sensor_bias_ax_mps2: -0.2,
        sensor_bias_ay_mps2: 0.5,
        sensor_bias_yaw_rate_radps: 0.01,
        ..PlantParams::default()
    })
    .unwrap();
    let mut clean = Plant::new(PlantParams::default()).unwrap();
    for k in 0..1000 {
        let u = inputs(if k > 200 { 1.0 } else { 0.0 }, 0.85, V80);
        biased.step(&u, 1e-3).unwrap();
        clean.step(&u, 1e-3).unwrap();
        let (b, c) = (biased.outputs(), clean.outputs());
        assert_eq!(b.vy_mps.to_bits(), c.vy_mps.to_bits());
        assert_eq!(b.fy_n, c.fy_n);
        assert_eq!(b.omega_radps, c.omega_radps);
        assert!((b.ax_mps2 - c.ax_mps2 + 0.2).abs() < 1e-12);
        assert!((b.ay_mps2 - c.ay_mps2 - 0.5).abs() < 1e-12);
        assert!((b.yaw_rate_radps - c.yaw_rate_radps - 0.01).abs() < 1e-15);
    }
}

#[test]
fn state_round_trip_continues_bit_identically() {
    let mut a = Plant::new(noisy_params(11)).unwrap();
    sensor_trace(&mut a, 700);
    let bytes = a.state().to_bytes();
    let restored = PlantState::from_bytes(&bytes).unwrap();
    assert_eq!(restored, a.state());
    // A fresh plant (other seed, other state) takes the saved state over completely.
    let mut b = Plant::new(noisy_params(99)).unwrap();
    b.set_state(restored);
    assert_eq!(b.outputs().ax_mps2.to_bits(), a.outputs().ax_mps2.to_bits());
    let ta = sensor_trace(&mut a, 800);
    let tb = sensor_trace(&mut b, 800);
    assert_eq!(ta, tb);
    assert_eq!(a.state().to_bytes(), b.state().to_bytes());
}

#[test]
fn garbage_state_bytes_are_rejected() {
    assert_eq!(
        PlantState::from_bytes(b"nonsense"),
        Err(DecodeError::TooShort { len: 8 })
    );
    let mut b = Plant::new(PlantParams::default()).unwrap().state().to_bytes();
    b[1] ^= 0xFF;
    assert_eq!(PlantState::from_bytes(&b), Err(DecodeError::BadMagic));
}

#[test]
fn reset_returns_to_the_initial_state() {
    let mut plant = plant_with(|p| p.initial_speed_mps = 10.0);
    let initial = plant.state();
    plant.step(&inputs(2.0, 0.5, 15.0), 2.0).unwrap();
    assert_ne!(plant.state(), initial);
    plant.reset();
    assert_eq!(plant.state(), initial);
    assert_eq!(plant.state().vx_mps, 10.0);
}
