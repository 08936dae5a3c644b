// the standard library's functions check the models here, not run them
#![allow(clippy::disallowed_methods)]
//! The sensor model and the sloped road through the whole plant: what each effect does to
//! the signals the observer reads, against the truth the plant reports beside them.

mod common;

use common::{inputs, plant_with, run};
use plant::model::sensors::bus::BusTiming;
use plant::model::sensors::{Inertial, TorqueEstimate};
use plant::model::{PlantInputs, PlantOutputs};

const G: f64 = 9.81;

/// A steady left turn: 40 deg of steering wheel at 80 km/h for `t_s` seconds, on `road`.
fn turn(plant: &mut plant::model::Plant, t_s: f64, road: PlantInputs, mut each: impl FnMut(f64, &PlantOutputs)) {
    let swa = 40f64.to_radians();
    run(
        plant,
        t_s,
        0.001,
        |_| PlantInputs {
            steering_wheel_angle_rad: swa,
            ..road
        },
        |t, o| each(t, o),
    );
}

#[test]
fn body_roll_puts_gravity_into_the_measured_lateral_acceleration() {
    let gradient = 4f64.to_radians();
    let mut plant = plant_with(|p| {
        p.sensors.tilt.roll_gradient_rad_per_g = gradient;
        p.sensors.tilt.roll_time_constant_s = 0.1;
    });
    let mut last = None;
    turn(&mut plant, 6.0, inputs(0.0, 0.85, 80.0 / 3.6), |_, o| last = Some(*o));
    let o = last.unwrap();
    assert!(o.ay_true_mps2 > 3.0, "a real turn: {}", o.ay_true_mps2);
    // steady: roll = gradient ay/g, outward; the accelerometer reads ay cos + g sin
    assert!(
        (o.roll_rad - gradient * o.ay_true_mps2 / G).abs() < 2e-4,
        "{}",
        o.roll_rad
    );
    let expected = o.ay_true_mps2 * o.roll_rad.cos() + G * o.roll_rad.sin();
    assert!((o.ay_mps2 - expected).abs() < 1e-9, "{} vs {expected}", o.ay_mps2);
    assert!(
        o.ay_mps2 > 1.06 * o.ay_true_mps2,
        "4 deg/g reads 7 % high: {}",
        o.ay_mps2 / o.ay_true_mps2
    );
}

#[test]
fn braking_pitch_makes_the_accelerometer_overstate_the_deceleration() {
    let gradient = 2f64.to_radians();
    let mut plant = plant_with(|p| {
        p.sensors.tilt.pitch_gradient_rad_per_g = gradient;
    });
    let braking = PlantInputs {
        brake_torque_command_nm: 600.0,
        speed_setpoint_mps: 0.0,
        ..inputs(0.0, 0.85, 0.0)
    };
    let mut last = None;
    run(&mut plant, 1.0, 0.001, |_| braking, |_, o| last = Some(*o));
    let o = last.unwrap();
    assert!(o.ax_true_mps2 < -3.0 && o.pitch_rad > 0.0, "nose down: {}", o.pitch_rad);
    let ratio = o.ax_mps2 / o.ax_true_mps2;
    assert!((ratio - (1.0 + gradient)).abs() < 2e-3, "{ratio}");
}

#[test]
fn on_a_grade_the_accelerometer_misses_gravity_but_the_speed_does_not() {
    // coasting (no drive, no drag) on 8 % downhill: the car speeds up by g sin(grade)
    // while the accelerometer reads only the rolling losses
    let grade = -0.08f64.atan();
    let mut plant = plant_with(|p| {
        p.max_drive_torque_nm = 0.0;
        p.drag_area_m2 = 0.0;
        p.initial_road_grade_rad = grade;
    });
    let road = PlantInputs {
        road_grade_rad: grade,
        ..inputs(0.0, 0.85, 0.0)
    };
    let v0 = plant.outputs().vx_mps;
    let mut last = None;
    run(&mut plant, 2.0, 0.001, |_| road, |_, o| last = Some(*o));
    let o = last.unwrap();
    let gained = (o.vx_mps - v0) / 2.0;
    // the accelerometer feels the rolling losses only (bearings, tires: a few 0.01 m/s^2)
    assert!(o.ax_mps2 < 0.0 && o.ax_mps2 > -0.1, "{}", o.ax_mps2);
    let downhill = G * (-grade).sin();
    assert!(
        (gained - (downhill + o.ax_mps2)).abs() < 0.01,
        "{gained} vs {}",
        downhill + o.ax_mps2
    );
    // the normal loads carry g cos(grade), less than on the flat
    let total: f64 = o.fz_n.iter().sum();
    assert!(
        (total - plant.params().mass_kg * G * grade.cos()).abs() < 1.0,
        "{total}"
    );
}

#[test]
fn on_a_bank_the_car_drifts_down_unless_steered_and_ay_misses_the_drift() {
    let bank = 0.05f64.atan();
    let mut plant = plant_with(|p| p.initial_road_bank_rad = bank);
    let road = PlantInputs {
        road_bank_rad: bank,
        ..inputs(0.0, 0.85, 80.0 / 3.6)
    };
    let (mut a, mut b) = (None, None);
    run(&mut plant, 3.0, 0.001, |_| road, |_, o| a = Some(*o));
    plant.step(&road, 1e-5).unwrap();
    b = b.or(Some(plant.outputs()));
    let (a, b) = (a.unwrap(), b.unwrap());
    // the left edge is up: gravity pulls the car to the right
    assert!(
        a.vy_mps < 0.0 || a.yaw_rate_radps < 0.0,
        "vy {} r {}",
        a.vy_mps,
        a.yaw_rate_radps
    );
    // vy' + r vx is the specific force plus gravity's cross component
    let r = 0.5 * (a.yaw_rate_radps + b.yaw_rate_radps);
    let ay_kinematic = (b.vy_mps - a.vy_mps) / 1e-5 + r * 0.5 * (a.vx_mps + b.vx_mps);
    let gravity = -G * bank.sin();
    assert!(
        (ay_kinematic - (a.ay_mps2 + gravity)).abs() < 2e-3,
        "{ay_kinematic} vs {}",
        a.ay_mps2 + gravity
    );
}

#[test]
fn mirrored_bank_mirrors_the_car() {
    let bank = 0.05;
    let drive = |sign: f64| {
        let mut plant = plant_with(|p| p.initial_road_bank_rad = sign * bank);
        let road = PlantInputs {
            road_bank_rad: sign * bank,
            ..inputs(sign * 0.3, 0.85, 80.0 / 3.6)
        };
        let mut last = None;
        run(&mut plant, 2.0, 0.001, |_| road, |_, o| last = Some(*o));
        last.unwrap()
    };
    let (left, right) = (drive(1.0), drive(-1.0));
    assert!((left.vy_mps + right.vy_mps).abs() < 1e-9);
    assert!((left.ay_mps2 + right.ay_mps2).abs() < 1e-9);
    assert!((left.vx_mps - right.vx_mps).abs() < 1e-9);
}

#[test]
fn vibration_shows_in_the_signal_with_its_spread_and_leaves_the_truth_alone() {
    let quiet = {
        let mut p = plant_with(|_| {});
        let mut v = Vec::new();
        turn(&mut p, 3.0, inputs(0.0, 0.85, 80.0 / 3.6), |_, o| v.push(*o));
        v
    };
    let mut noisy = plant_with(|p| {
        p.sensors.vibration_std = Inertial {
            ax: 0.3,
            ay: 4.0,
            yaw_rate: 0.007,
        };
        p.noise_seed = 9;
    });
    let mut v = Vec::new();
    turn(&mut noisy, 3.0, inputs(0.0, 0.85, 80.0 / 3.6), |_, o| v.push(*o));
    let n = v.len() as f64;
    let spread = |f: fn(&PlantOutputs) -> f64| {
        (v.iter().zip(&quiet).map(|(a, b)| (f(a) - f(b)).powi(2)).sum::<f64>() / n).sqrt()
    };
    assert!(
        (spread(|o| o.ay_mps2) / 4.0 - 1.0).abs() < 0.06,
        "{}",
        spread(|o| o.ay_mps2)
    );
    assert!((spread(|o| o.ax_mps2) / 0.3 - 1.0).abs() < 0.06);
    assert!((spread(|o| o.yaw_rate_radps) / 0.007 - 1.0).abs() < 0.06);
    // noise never feeds back: the truth is bit-identical
    assert!(
        v.iter()
            .zip(&quiet)
            .all(|(a, b)| a.vx_mps == b.vx_mps && a.ay_true_mps2 == b.ay_true_mps2)
    );
}

#[test]
fn torque_estimates_carry_their_gain_and_the_bus_its_frames() {
    // 2 s on a 20 ms torque bus with 10 ms latency, the drive torque read with `gain`; the
    // PI driver eases the car from 22.2 to 22.4 m/s: a varying drive torque, at the rear
    let drive = |gain: f64| {
        let mut plant = plant_with(|p| {
            p.sensors.drive_torque = TorqueEstimate { gain, lag_s: 0.0 };
            p.sensors.torque_bus = BusTiming {
                period_s: 0.02,
                latency_s: 0.01,
            };
        });
        let mut out = Vec::new();
        run(
            &mut plant,
            2.0,
            0.001,
            |_| inputs(0.0, 0.85, 22.4),
            |t, o| out.push((t, *o)),
        );
        out
    };
    let out = drive(1.1);
    let o = out[1500].1;
    assert!(o.torque_nm[2] > 10.0 && o.torque_nm[0] == 0.0, "{:?}", o.torque_nm);
    // against the same car with an exact estimate (the estimate never feeds back)
    let reference: Vec<PlantOutputs> = drive(1.0).into_iter().map(|(_, o)| o).collect();
    assert!((o.torque_nm[2] / reference[1500].torque_nm[2] - 1.1).abs() < 1e-12);
    // the delivered torque is a frame taken at a multiple of 20 ms, at least 10 ms ago:
    // it changes only every 20 ms, always 10 ms after a frame instant
    let changes: Vec<f64> = out
        .windows(2)
        .filter(|w| w[1].1.torque_nm[2] != w[0].1.torque_nm[2])
        .map(|w| w[1].0)
        .collect();
    assert!(changes.len() > 50, "{}", changes.len());
    for c in &changes {
        let phase = (c - 0.01) / 0.02;
        assert!((phase - phase.round()).abs() < 1e-6, "a change at {c} s");
    }
}

#[test]
fn tone_wheels_read_a_steady_wheel_to_the_timer_tick_every_period() {
    let mut plant = plant_with(|p| {
        p.sensors.wheel_teeth = 48;
        p.sensors.wheel_edge_resolution_s = 1e-6;
        p.sensors.wheel_speed_bus = BusTiming {
            period_s: 0.01,
            latency_s: 0.0,
        };
    });
    let mut worst: f64 = 0.0;
    let mut true_omega = 0.0;
    run(
        &mut plant,
        2.0,
        0.001,
        |_| inputs(0.0, 0.85, 80.0 / 3.6),
        |t, o| {
            if t > 0.1 {
                let truth = o.vx_mps / 0.353;
                worst = worst.max((o.omega_radps[0] / truth - 1.0).abs());
                true_omega = truth;
            }
        },
    );
    assert!(true_omega > 60.0);
    // a window of 4-5 teeth timed to 1 us, and the wheel's own slip against the rolling
    // radius (drag at the front: a few 1e-5)
    assert!(worst < 5e-4, "{worst}");
}

#[test]
fn a_sensor_parameter_out_of_range_is_named() {
    let p = plant::model::PlantParams {
        sensors: plant::model::SensorParams {
            imu_bus: BusTiming {
                period_s: 0.0,
                latency_s: 0.01,
            },
            ..Default::default()
        },
        ..Default::default()
    };
    let e = p.validate().unwrap_err();
    assert_eq!(e.name, "imu_latency_s");
    assert!(e.to_string().contains("needs a period"), "{e}");
}
