//! Powertrain, driver and brakes.
//!
//! * Driver: a PI speed controller on the true forward speed,
//!   `u = Kp (v_set - vx) + Ki z`, `z' = v_set - vx`, with conditional integration as
//!   anti-windup (z stops when u is saturated and the error pushes further out).
//!   `u > 0` is drive torque, `u < 0` driver braking (only if
//!   `driver_max_brake_torque_nm > 0`; the default driver only lifts off).
//! * Rear-wheel drive through a differential without inertia. An open one gives both rear
//!   wheels half the drive torque. With `differential_lock_ratio` r > 0 it is a power-type
//!   (ramp and clutch pack) limited-slip differential: the clutch moves torque from the
//!   faster wheel to the slower one, `T_l - T_r = -r T_drive sat((omega_l - omega_r) / eps)`,
//!   so that `|T_l - T_r| <= r (T_l + T_r)` (torque bias ratio (1 + r) / (1 - r); Milliken
//!   and Milliken, *Race Car Vehicle Dynamics*, ch. 20). The saturation band `eps` is the
//!   brakes' one below, for the same reason.
//! * Brakes on all four wheels: per wheel the external command plus the driver's share
//!   (`brake_balance_front` on the front axle). A brake torque opposes the wheel's
//!   rotation; it builds up linearly over `|omega| < omega_eps`, so that it holds a wheel at
//!   standstill like static friction instead of chattering. `omega_eps` is raised to
//!   `Tb h / Iw` for large torques so the explicit integrator stays stable
//!   (the brake's own eigenvalue is then at most 1/h).
//! * Anti-lock braking (`abs_slip_over_peak` > 0): an ideal per-wheel slip controller, no
//!   hydraulics. A wheel's brake torque passes in full while its braking slip
//!   `s = (v_xw - omega Reff) / |v_xw|` is below the target `s* = k kappa_peak` (k the
//!   parameter, kappa_peak the tire's pure-slip peak on the current road) and fades
//!   linearly to nothing over the band `ABS_BAND_FRACTION s*` above it, so a wheel settles
//!   just past its friction peak, as the slip-controlled brakes of the literature do
//!   (e.g. Savaresi and Tanelli, *Active Braking Control Systems Design for Vehicles*,
//!   Springer 2010). The band is widened so that `dT/domega <= 2 Iw / h` (a
//!   proportional slip loop around the wheel's inertia, stable in the fixed-step
//!   integration), which at low speed and a large command holds the slip further past
//!   the peak; below `abs_min_speed_mps` the controller
//!   lets the brake lock, as production systems do near standstill. The rear axle is
//!   controlled select-low (the wheel with less grip sets both rear brakes), the front
//!   wheels individually: the standard layout (Bosch, *Automotive Handbook*, "Antilock
//!   braking system"), which keeps the rear side forces, and the car stable, on split mu.
//!   With `abs_cycle_time_s` > 0 the controller cycles as a production one does instead
//!   of holding the slip (`cycled_pressure`): each wheel's brake pressure is a state that
//!   falls fast past the target, rises slowly below it and holds between.
//!   With `abs_pi_proportional_nm` or `abs_pi_integral_nm_per_s` > 0 it is a PI on each
//!   wheel's slip that holds the wheel at the target without release cycles (`pi_brake_nm`):
//!   `T = clamp(I + Kp e, 0, T_max)`, `I' = Ki e`, `e = s* - s` (braking slip positive),
//!   `I` clamped to `[0, T_max]` and `T_max` the pedal's torque or the controller's limit,
//!   whichever is less; the slip controllers of Savaresi and Tanelli (2010), ch. 5, in
//!   their plainest form. The integral is an ECU's: updated once per internal step.
//! * Traction control (`traction_slip_over_peak` > 0): the same ideal controller on the
//!   drive torque of each driven wheel, on the drive slip `(omega Reff - v_xw) / v_ref`
//!   with `v_ref = max(|v_xw|, abs_min_speed_mps, 0.5 m/s)`, so that it also holds a
//!   launch from standstill (production systems likewise switch to a slip speed
//!   threshold near standstill).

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

/// Width of the anti-lock controller's fade band, relative to its target slip.
pub const ABS_BAND_FRACTION: f64 = 0.25;

/// How much faster the cycling anti-lock controller releases the pressure than it builds it.
pub const ABS_RELEASE_SPEEDUP: f64 = 5.0;

/// What the anti-lock controller sees of one wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelSlip {
    /// Longitudinal speed of the wheel centre in the wheel frame.
    pub speed_mps: f64,
    /// The tire's pure-slip peak slip ratio on the current road.
    pub peak_slip: f64,
    /// The cycling controller's brake pressure, as a fraction of the command (1 with the
    /// ideal controller).
    pub abs_pressure: f64,
    /// The PI controller's integral torque (0 with the other controllers).
    pub abs_integral_nm: f64,
}

/// The traction control's least reference speed for the drive slip.
const TRACTION_MIN_REFERENCE_MPS: f64 = 0.5;

/// Share in [0, 1] of the brake torque `brake_nm` the anti-lock controller passes to a
/// wheel spinning at `omega_radps` (1 with ABS off, at low speed or without brake).
pub fn anti_lock_share(p: &PlantParams, brake_nm: f64, omega_radps: f64, w: &WheelSlip) -> f64 {
    let speed = w.speed_mps.abs();
    if p.abs_slip_over_peak <= 0.0 || brake_nm <= 0.0 || speed < p.abs_min_speed_mps {
        return 1.0;
    }
    if p.abs_cycle_time_s > 0.0 {
        return w.abs_pressure;
    }
    if p.pi_anti_lock() {
        return pi_brake_nm(p, brake_nm, omega_radps, w) / brake_nm;
    }
    slip_limit_share(
        p,
        p.abs_slip_over_peak * w.peak_slip,
        brake_nm,
        braking_slip(p, omega_radps, w),
        speed,
    )
}

/// The braking slip `(v_xw - omega Reff) / |v_xw|` of a wheel that is not at rest.
fn braking_slip(p: &PlantParams, omega_radps: f64, w: &WheelSlip) -> f64 {
    (w.speed_mps - omega_radps * p.wheel_radius_m) * w.speed_mps.signum() / w.speed_mps.abs()
}

/// The cycling anti-lock controller's pressure fraction of one wheel after `h_s`: it
/// falls over `abs_cycle_time_s / ABS_RELEASE_SPEEDUP` once the braking slip is past the
/// target by the band, rises over `abs_cycle_time_s` once it is below the target by the
/// band, and holds between (the three phases of a production ABS cycle, Bosch,
/// *Automotive Handbook*, "Antilock braking system"). Without a brake, at low speed or
/// with the ideal controller it is 1.
pub fn cycled_pressure(p: &PlantParams, brake_nm: f64, omega_radps: f64, w: &WheelSlip, h_s: f64) -> f64 {
    let speed = w.speed_mps.abs();
    if p.abs_slip_over_peak <= 0.0 || p.abs_cycle_time_s <= 0.0 || brake_nm <= 0.0 || speed < p.abs_min_speed_mps {
        return 1.0;
    }
    let target = p.abs_slip_over_peak * w.peak_slip;
    let slip = braking_slip(p, omega_radps, w);
    let rise = h_s / p.abs_cycle_time_s;
    if slip > (1.0 + ABS_BAND_FRACTION) * target {
        (w.abs_pressure - ABS_RELEASE_SPEEDUP * rise).max(0.0)
    } else if slip < (1.0 - ABS_BAND_FRACTION) * target {
        (w.abs_pressure + rise).min(1.0)
    } else {
        w.abs_pressure
    }
}

/// The PI anti-lock controller's torque on a wheel spinning at `omega_radps` under a brake
/// torque `brake_nm` from the pedal (the controller active: `anti_lock_share`). Its
/// proportional part reads the slip as it is, so the loop gain `Kp Reff / (|v| Iw)` is
/// capped at `2 / h` for the fixed-step integration, as the ideal controller's band is.
fn pi_brake_nm(p: &PlantParams, brake_nm: f64, omega_radps: f64, w: &WheelSlip) -> f64 {
    let stable_kp = 2.0 * p.wheel_inertia_kgm2 * w.speed_mps.abs() / (p.wheel_radius_m * p.internal_step_s);
    let kp = p.abs_pi_proportional_nm.min(stable_kp);
    (w.abs_integral_nm + kp * pi_slip_error(p, omega_radps, w)).clamp(0.0, pi_torque_cap_nm(p, brake_nm))
}

/// The PI anti-lock controller's integral after an internal step of `h_s`: `I' = Ki e`,
/// clamped to `[0, T_max]`, and back to 0 without a brake and below `abs_min_speed_mps`
/// (where it lets the wheel lock, as the other controllers do).
pub fn pi_integral(p: &PlantParams, brake_nm: f64, omega_radps: f64, w: &WheelSlip, h_s: f64) -> f64 {
    if brake_nm <= 0.0 || w.speed_mps.abs() < p.abs_min_speed_mps {
        return 0.0;
    }
    let rate = p.abs_pi_integral_nm_per_s * pi_slip_error(p, omega_radps, w);
    (w.abs_integral_nm + rate * h_s).clamp(0.0, pi_torque_cap_nm(p, brake_nm))
}

/// The PI controller's error `e = s* - s`: the target braking slip less the wheel's.
fn pi_slip_error(p: &PlantParams, omega_radps: f64, w: &WheelSlip) -> f64 {
    p.abs_slip_over_peak * w.peak_slip - braking_slip(p, omega_radps, w)
}

/// T_max: the pedal's torque or the controller's limit, whichever is less.
fn pi_torque_cap_nm(p: &PlantParams, brake_nm: f64) -> f64 {
    brake_nm.min(p.abs_pi_torque_limit_nm)
}

/// Each wheel's brake torque before the anti-lock controller: the external command plus
/// the driver's share.
pub fn brake_commands(p: &PlantParams, cmd: &DriverCommand, brake_command_nm: f64) -> [f64; 4] {
    let front = 0.5 * p.brake_balance_front * cmd.brake_torque_nm;
    let rear = 0.5 * (1.0 - p.brake_balance_front) * cmd.brake_torque_nm;
    [front, front, rear, rear].map(|b| b + brake_command_nm)
}

/// Share in [0, 1] of the drive torque `drive_nm` the traction control passes to a
/// wheel spinning at `omega_radps` (1 with it off or without drive).
pub fn traction_share(p: &PlantParams, drive_nm: f64, omega_radps: f64, w: &WheelSlip) -> f64 {
    if p.traction_slip_over_peak <= 0.0 || drive_nm <= 0.0 {
        return 1.0;
    }
    let reference = w
        .speed_mps
        .abs()
        .max(p.abs_min_speed_mps)
        .max(TRACTION_MIN_REFERENCE_MPS);
    let slip = (omega_radps * p.wheel_radius_m - w.speed_mps) / reference;
    slip_limit_share(p, p.traction_slip_over_peak * w.peak_slip, drive_nm, slip, reference)
}

/// The ideal slip controller: full torque up to the `target` slip, none from the end of
/// the fade band above it. `slip = s / reference_mps` of the wheel's slip speed.
fn slip_limit_share(p: &PlantParams, target: f64, torque_nm: f64, slip: f64, reference_mps: f64) -> f64 {
    // d share / d omega = Reff / (band v_ref): the wheel's eigenvalue is T Reff / (band
    // v_ref Iw), kept at most 2 / h (RK4 is stable to 2.78 / h on the real axis)
    let stable_band = 0.5 * torque_nm * p.wheel_radius_m * p.internal_step_s / (p.wheel_inertia_kgm2 * reference_mps);
    let band = (ABS_BAND_FRACTION * target).max(stable_band);
    (1.0 - (slip - target) / band).clamp(0.0, 1.0)
}

/// The torques on the four wheels (N m, positive accelerating the wheel forward), the
/// drive and the brake part apart: the car knows them by different estimates.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WheelTorques {
    pub drive_nm: [f64; 4],
    /// Signed: against the wheel's rotation.
    pub brake_nm: [f64; 4],
}

impl WheelTorques {
    /// The applied torques `T_i = T_drive,i + T_brake,i`.
    pub fn total_nm(&self) -> [f64; 4] {
        std::array::from_fn(|i| self.drive_nm[i] + self.brake_nm[i])
    }
}

/// Wheel torques for wheel speeds `omega_radps`, the driver command, the external
/// per-wheel brake command and what the anti-lock controller sees of each wheel.
pub fn wheel_torques(
    p: &PlantParams,
    cmd: &DriverCommand,
    brake_command_nm: f64,
    omega_radps: &[f64; 4],
    slip: &[WheelSlip; 4],
) -> WheelTorques {
    let mut brake = brake_commands(p, cmd, brake_command_nm);
    let mut share: [f64; 4] = std::array::from_fn(|i| anti_lock_share(p, brake[i], omega_radps[i], &slip[i]));
    // select-low on the rear axle, as production systems do: the wheel with less grip sets
    // both rear brakes, so on a split-mu road the rear brakes add no yaw moment and keep
    // their side force (the car stays stable)
    let rear_share = share[2].min(share[3]);
    share[2] = rear_share;
    share[3] = rear_share;
    for i in 0..4 {
        brake[i] *= share[i];
    }
    let clutch_nm = p.differential_lock_ratio * cmd.drive_torque_nm;
    let transfer_nm = clutch_nm * saturated(p, clutch_nm, omega_radps[2] - omega_radps[3]);
    let half = 0.5 * cmd.drive_torque_nm;
    let mut drive = [0.0, 0.0, half - 0.5 * transfer_nm, half + 0.5 * transfer_nm];
    for i in 2..4 {
        drive[i] *= traction_share(p, drive[i], omega_radps[i], &slip[i]);
    }
    WheelTorques {
        drive_nm: drive,
        brake_nm: std::array::from_fn(|i| -(brake[i] * saturated(p, brake[i], omega_radps[i]))),
    }
}

/// `sat(omega / eps)` in [-1, 1] for a friction torque `torque_nm` that opposes the slip
/// speed `omega_radps`. The band `eps` grows to `T h / Iw` for large torques: the
/// torque's own eigenvalue on the wheel is then at most 1/h, so the explicit integrator
/// stays stable instead of chattering across zero slip.
fn saturated(p: &PlantParams, torque_nm: f64, omega_radps: f64) -> f64 {
    let eps = p
        .brake_smoothing_radps
        .max(torque_nm * p.internal_step_s / p.wheel_inertia_kgm2);
    (omega_radps / eps).clamp(-1.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Wheels at 60 rad/s rolling freely (0.353 m radius) on a dry road.
    const ROLLING: [WheelSlip; 4] = [WheelSlip {
        speed_mps: 21.18,
        peak_slip: 0.11,
        abs_pressure: 1.0,
        abs_integral_nm: 0.0,
    }; 4];

    #[test]
    fn anti_lock_passes_the_brake_below_the_target_slip_and_releases_it_past_the_band() {
        let p = PlantParams {
            abs_slip_over_peak: 1.1,
            ..PlantParams::default()
        };
        let w = WheelSlip {
            speed_mps: 25.0,
            peak_slip: 0.1,
            abs_pressure: 1.0,
            abs_integral_nm: 0.0,
        };
        // omega for a braking slip s at 25 m/s
        let omega = |s: f64| 25.0 * (1.0 - s) / p.wheel_radius_m;
        let brake = 500.0;
        assert_eq!(anti_lock_share(&p, brake, omega(0.05), &w), 1.0);
        assert_eq!(anti_lock_share(&p, brake, omega(0.11), &w), 1.0);
        let mid = anti_lock_share(&p, brake, omega(0.11 + 0.5 * ABS_BAND_FRACTION * 0.11), &w);
        assert!((mid - 0.5).abs() < 1e-9, "{mid}");
        assert_eq!(
            anti_lock_share(&p, brake, omega(0.11 * (1.0 + ABS_BAND_FRACTION) + 1e-9), &w),
            0.0
        );
        // a locked wheel driving backwards in reverse is the same slip with the signs turned
        let back = WheelSlip { speed_mps: -25.0, ..w };
        assert_eq!(anti_lock_share(&p, brake, -omega(0.5), &back), 0.0);
        // off, below its speed, without brake: the brake passes
        let off = PlantParams::default();
        assert_eq!(anti_lock_share(&off, brake, omega(0.5), &w), 1.0);
        let slow = WheelSlip { speed_mps: 1.0, ..w };
        assert_eq!(anti_lock_share(&p, brake, 0.0, &slow), 1.0);
        assert_eq!(anti_lock_share(&p, 0.0, omega(0.5), &w), 1.0);
    }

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
        let t = wheel_torques(&p, &c, 0.0, &[60.0; 4], &ROLLING).total_nm();
        assert!((t[0] + 0.3 * 400.0).abs() < 1e-12 && (t[3] + 0.2 * 400.0).abs() < 1e-12);
    }

    #[test]
    fn limited_slip_differential_biases_torque_to_the_slower_wheel_within_its_ratio() {
        let p = PlantParams {
            differential_lock_ratio: 0.5,
            ..PlantParams::default()
        };
        let c = DriverCommand {
            drive_torque_nm: 400.0,
            brake_torque_nm: 0.0,
            integrate: true,
        };
        // Inner (left) rear wheel spinning: the slower right one gets (1 + r) / 2 of it.
        let t = wheel_torques(&p, &c, 0.0, &[60.0, 60.0, 70.0, 60.0], &ROLLING).total_nm();
        assert_eq!([t[2], t[3]], [100.0, 300.0]);
        let t = wheel_torques(&p, &c, 0.0, &[60.0, 60.0, 60.0, 70.0], &ROLLING).total_nm();
        assert_eq!([t[2], t[3]], [300.0, 100.0]);
        // Equal speeds: an even split, as the open differential; total torque kept always.
        assert_eq!(
            wheel_torques(&p, &c, 0.0, &[60.0; 4], &ROLLING).total_nm(),
            [0.0, 0.0, 200.0, 200.0]
        );
        let t = wheel_torques(&p, &c, 0.0, &[60.0, 60.0, 60.01, 60.0], &ROLLING).total_nm();
        assert!(t[2] < 200.0 && t[3] > 200.0 && (t[2] + t[3] - 400.0).abs() < 1e-12);
        // No drive, no locking torque (a power-type differential).
        let coast = DriverCommand {
            drive_torque_nm: 0.0,
            ..c
        };
        assert_eq!(
            wheel_torques(&p, &coast, 0.0, &[60.0, 60.0, 70.0, 60.0], &ROLLING).total_nm(),
            [0.0; 4]
        );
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
        let t = wheel_torques(&p, &c, 0.0, &[60.0; 4], &ROLLING).total_nm();
        assert_eq!(t, [0.0, 0.0, 200.0, 200.0]);
        let none = DriverCommand {
            drive_torque_nm: 0.0,
            ..c
        };
        let t = wheel_torques(&p, &none, 300.0, &[60.0, -60.0, 0.0, 0.05], &ROLLING).total_nm();
        assert_eq!(t[0], -300.0);
        assert_eq!(t[1], 300.0);
        assert_eq!(t[2], 0.0);
        assert!((t[3] + 150.0).abs() < 1e-12);
    }
}
