//! Helpers shared by the integration tests.
#![allow(dead_code)]

use plant::model::{Plant, PlantInputs, PlantOutputs, PlantParams};

/// Inputs at steering-wheel angle `swa_rad`, road `mu`, set speed `speed_mps`, no brake.
pub fn inputs(swa_rad: f64, mu: f64, speed_mps: f64) -> PlantInputs {
    PlantInputs {
        steering_wheel_angle_rad: swa_rad,
        mu_road: mu,
        speed_setpoint_mps: speed_mps,
        brake_torque_command_nm: 0.0,
        ..PlantInputs::default()
    }
}

/// Runs `t_s` seconds at communication step `dt_s` with inputs `input_at(t)`, calling
/// `each(t_end_of_step, outputs)` after every step.
pub fn run(
    plant: &mut Plant,
    t_s: f64,
    dt_s: f64,
    mut input_at: impl FnMut(f64) -> PlantInputs,
    mut each: impl FnMut(f64, &PlantOutputs),
) {
    let n = (t_s / dt_s).round() as usize;
    for k in 0..n {
        let t = k as f64 * dt_s;
        plant.step(&input_at(t), dt_s).expect("step");
        each(t + dt_s, &plant.outputs());
    }
}

/// Every number in the outputs is finite.
pub fn all_finite(o: &PlantOutputs) -> bool {
    let scalars = [
        o.ax_mps2,
        o.ay_mps2,
        o.yaw_rate_radps,
        o.vx_mps,
        o.vy_mps,
        o.sideslip_rad,
        o.mu,
    ];
    let arrays = [
        o.delta_rad,
        o.omega_radps,
        o.torque_nm,
        o.fx_n,
        o.fy_n,
        o.fz_n,
        o.alpha_rad,
        o.kappa,
    ];
    scalars.iter().all(|x| x.is_finite()) && arrays.iter().flatten().all(|x| x.is_finite())
}

/// The plant with default parameters changed by `f`.
pub fn plant_with(f: impl FnOnce(&mut PlantParams)) -> Plant {
    let mut p = PlantParams::default();
    f(&mut p);
    Plant::new(p).expect("valid parameters")
}
