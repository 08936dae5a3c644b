//! Powertrain, driver and brakes.
//!
//! * Driver: a PI speed controller on the true forward speed,
//!   `u = Kp (v_set - vx) + Ki z`, `z' = v_set - vx`, with conditional integration as
//!   anti-windup (z stops when u is saturated and the error pushes further out).
//!   `u > 0` is drive torque, `u < 0` driver braking (only if
//!   `driver_max_brake_torque_nm > 0`; the default driver only lifts off).
//! * Rear-wheel drive through an open differential without inertia: both rear wheels get
//!   half the drive torque (an open differential transmits equal torques).
//! * Brakes on all four wheels: per wheel the external command plus the driver's share
//!   (`brake_balance_front` on the front axle). A brake torque opposes the wheel's
//!   rotation; it builds up linearly over `|omega| < omega_eps`, so that it holds a wheel at
//!   standstill like static friction instead of chattering. `omega_eps` is raised to
//!   `Tb h / Iw` for large torques so the explicit integrator stays stable
//!   (the brake's own eigenvalue is then at most 1/h).

use super::params::PlantParams;

/// Driver command: total drive torque (>= 0) and total driver brake torque (>= 0), plus
/// whether the integrator may integrate (anti-windup).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriverCommand {
    pub drive_torque_nm: f64,
    pub brake_torque_nm: f64,
    pub integrate: bool,
}

/// The PI driver for speed error `error_mps` and integrator state `integral_m`.
pub fn driver(p: &PlantParams, error_mps: f64, integral_m: f64) -> DriverCommand {
    let u = p.driver_kp_nms_per_m * error_mps + p.driver_ki_nm_per_m * integral_m;
    let hi = p.max_drive_torque_nm;
    let lo = -p.driver_max_brake_torque_nm;
    let saturated_out = (u >= hi && error_mps > 0.0) || (u <= lo && error_mps < 0.0);
    let u = u.clamp(lo, hi);
    DriverCommand {
        drive_torque_nm: u.max(0.0),
        brake_torque_nm: (-u).max(0.0),
        integrate: !saturated_out,
    }
}

/// Applied wheel torques `T_i = T_drive,i + T_brake,i` (N m, positive accelerating the
/// wheel forward) for wheel speeds `omega_radps`, the driver command and the external
/// per-wheel brake command.
pub fn wheel_torques(p: &PlantParams, cmd: &DriverCommand, brake_command_nm: f64, omega_radps: &[f64; 4]) -> [f64; 4] {
    let front = 0.5 * p.brake_balance_front * cmd.brake_torque_nm;
    let rear = 0.5 * (1.0 - p.brake_balance_front) * cmd.brake_torque_nm;
    let brake = [front, front, rear, rear].map(|b| b + brake_command_nm);
    let drive = [0.0, 0.0, 0.5 * cmd.drive_torque_nm, 0.5 * cmd.drive_torque_nm];
    let mut t = [0.0; 4];
    for i in 0..4 {
        let eps = p
            .brake_smoothing_radps
            .max(brake[i] * p.internal_step_s / p.wheel_inertia_kgm2);
        let direction = (omega_radps[i] / eps).clamp(-1.0, 1.0);
        t[i] = drive[i] - brake[i] * direction;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn driver_saturates_and_stops_integrating_outward() {
        let p = PlantParams::default();
        let c = driver(&p, 100.0, 0.0);
        assert_eq!(c.drive_torque_nm, p.max_drive_torque_nm);
        assert!(!c.integrate);
        // Too fast with a throttle-only driver: no torque, no negative windup.
        let c = driver(&p, -1.0, 0.0);
        assert_eq!((c.drive_torque_nm, c.brake_torque_nm), (0.0, 0.0));
        assert!(!c.integrate);
        let c = driver(&p, 0.5, 1.0);
        assert!((c.drive_torque_nm - (400.0 * 0.5 + 100.0)).abs() < 1e-12);
        assert!(c.integrate);
    }

    #[test]
    fn driver_brakes_when_allowed() {
        let p = PlantParams {
            driver_max_brake_torque_nm: 2000.0,
            ..PlantParams::default()
        };
        let c = driver(&p, -1.0, 0.0);
        assert_eq!(c.brake_torque_nm, 400.0);
        let t = wheel_torques(&p, &c, 0.0, &[60.0; 4]);
        assert!((t[0] + 0.3 * 400.0).abs() < 1e-12 && (t[3] + 0.2 * 400.0).abs() < 1e-12);
    }

    #[test]
    fn rear_drive_and_brakes_oppose_rotation() {
        // the smoothing band grows with the internal step (stability); pin the step so the
        // 0.1 rad/s band of the parameter is the one in force
        let p = PlantParams {
            internal_step_s: 0.5e-3,
            ..PlantParams::default()
        };
        let c = DriverCommand {
            drive_torque_nm: 400.0,
            brake_torque_nm: 0.0,
            integrate: true,
        };
        let t = wheel_torques(&p, &c, 0.0, &[60.0; 4]);
        assert_eq!(t, [0.0, 0.0, 200.0, 200.0]);
        let none = DriverCommand {
            drive_torque_nm: 0.0,
            ..c
        };
        let t = wheel_torques(&p, &none, 300.0, &[60.0, -60.0, 0.0, 0.05]);
        assert_eq!(t[0], -300.0);
        assert_eq!(t[1], 300.0);
        assert_eq!(t[2], 0.0);
        assert!((t[3] + 150.0).abs() < 1e-12);
    }
}
