//! Plant parameters: the vehicle, its tires, powertrain, driver, sensors and integrator.
//!
//! Every physical quantity carries its unit in its name. Defaults are the Table 1 vehicle
//! of `docs/design/observer.md` (a rear-driven B-class hatchback) with the product's
//! 1.5 m track width; the printed 1 m track is one parameter away.

use super::io::MAX_ROAD_SLOPE_RAD;
use super::sensors::SensorParams;
use std::error::Error;
use std::fmt;

/// All parameters of the plant.
///
/// The tire parameters are chosen so that the plant agrees with the observer's tire model
/// where both are linear: at the *static* wheel load of its axle each tire's cornering
/// stiffness `dFy/dalpha` at `alpha = 0` equals `cornering_stiffness_f_n_per_rad` (front)
/// or `cornering_stiffness_r_n_per_rad` (rear), whatever the road mu. The observer's
/// `Fy = mu Fz g(Cy tan(alpha) / (mu Fz))` has the slope `Cy` at zero slip for every mu, so
/// the defaults (19350 N/rad, the observer's Cy) make the two models agree in the linear
/// range and differ beyond it (shape, load sensitivity, combined slip), which is what an
/// independent plant should do. Change these two to show what a stiffness error does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantParams {
    // --- body ---
    /// Vehicle mass.
    pub mass_kg: f64,
    /// Yaw moment of inertia about the vertical axis through the centre of gravity.
    pub yaw_inertia_kgm2: f64,
    /// Distance from the centre of gravity to the front axle.
    pub lf_m: f64,
    /// Distance from the centre of gravity to the rear axle.
    pub lr_m: f64,
    /// Front track width (bf).
    pub track_f_m: f64,
    /// Rear track width (br).
    pub track_r_m: f64,
    /// Height of the centre of gravity above the road.
    pub cg_height_m: f64,
    /// Gravitational acceleration.
    pub gravity_mps2: f64,
    /// Air density for the aerodynamic drag.
    pub air_density_kgpm3: f64,
    /// Drag coefficient times frontal area (Cd A); 0 disables drag.
    pub drag_area_m2: f64,

    // --- wheels ---
    /// Effective rolling radius (Reff), used both for the slip and for the wheel torque balance.
    pub wheel_radius_m: f64,
    /// Spin inertia of one wheel (Iw).
    pub wheel_inertia_kgm2: f64,
    /// Bearing friction B in `Iw omega' = T - Reff Fx - B omega` (the observer's wheel equation).
    pub bearing_friction_nms_per_rad: f64,

    // --- steering ---
    /// Steering-wheel angle divided by road-wheel angle.
    pub steering_ratio: f64,
    /// 0 = parallel steering (both front wheels at swa/ratio), 1 = full Ackermann geometry.
    pub ackermann_fraction: f64,
    /// The road-wheel angle is limited to +- this (steering rack end stop).
    pub max_road_wheel_angle_rad: f64,

    // --- tires (Magic Formula) ---
    /// Front tire cornering stiffness dFy/dalpha at zero slip and the front static wheel load.
    pub cornering_stiffness_f_n_per_rad: f64,
    /// Rear tire cornering stiffness dFy/dalpha at zero slip and the rear static wheel load.
    pub cornering_stiffness_r_n_per_rad: f64,
    /// Load, as a multiple of the static wheel load, at which the cornering stiffness peaks
    /// (Pacejka's p_Ky2): `Ky(Fz) ~ sin(2 atan(Fz / (p_Ky2 Fz0)))`, degressive in load.
    pub cornering_stiffness_peak_load_factor: f64,
    /// Longitudinal slip stiffness dFx/dkappa at zero slip divided by the wheel load (1/1).
    pub slip_stiffness_per_load: f64,
    /// Magic Formula shape factor C of the longitudinal force (1 < C < 2).
    pub mf_shape_x: f64,
    /// Magic Formula curvature factor E of the longitudinal force (E < 1).
    pub mf_curvature_x: f64,
    /// Magic Formula shape factor C of the lateral force (1 < C < 2).
    pub mf_shape_y: f64,
    /// Magic Formula curvature factor E of the lateral force (E < 1).
    pub mf_curvature_y: f64,
    /// Load sensitivity of the peak friction (Pacejka's p_Dx2 = p_Dy2):
    /// `mu_tire = mu_road (1 + p dfz)`, `dfz = (Fz - Fz0) / Fz0`; negative = degressive.
    pub friction_load_sensitivity: f64,
    /// Longitudinal relaxation length of the slip ratio.
    pub relaxation_length_x_m: f64,
    /// Lateral relaxation length of the slip angle.
    pub relaxation_length_y_m: f64,
    /// Time constant of the low-speed slip damping (Pacejka's k_Vlow idea); it fades out
    /// between 0 and `low_speed_threshold_mps`. 0 disables it.
    pub low_speed_damping_s: f64,
    /// Speed below which the low-speed slip damping acts.
    pub low_speed_threshold_mps: f64,

    // --- powertrain, driver, brakes ---
    /// Largest total drive torque at the rear axle (split equally by an open differential);
    /// the default is a B-class car in third gear near 80 km/h.
    pub max_drive_torque_nm: f64,
    /// Proportional gain of the speed-holding driver: total torque per speed error.
    pub driver_kp_nms_per_m: f64,
    /// Integral gain of the speed-holding driver: total torque per integrated speed error.
    pub driver_ki_nm_per_m: f64,
    /// Largest total brake torque the driver applies when too fast; 0 = throttle-only driver.
    pub driver_max_brake_torque_nm: f64,
    /// Locking ratio of the rear differential's clutch pack (a power-type limited-slip
    /// differential): under drive it can move up to this fraction of the drive torque from
    /// the faster rear wheel to the slower one, a torque bias ratio of (1 + r) / (1 - r).
    /// 0 is an open differential, values near 1 approach a locked one.
    pub differential_lock_ratio: f64,
    /// Share of the driver's brake torque on the front axle.
    pub brake_balance_front: f64,
    /// Wheel speed over which a brake torque builds up from 0 to its full value, so that a
    /// brake holds a wheel at standstill instead of chattering (raised automatically so the
    /// fixed-step integration stays stable for large brake torques).
    pub brake_smoothing_radps: f64,
    /// Anti-lock braking: the braking slip each wheel is held at, as a multiple of its
    /// tire's peak slip on the current road (1.1: just past the peak). 0 = no ABS.
    pub abs_slip_over_peak: f64,
    /// Below this wheel speed the anti-lock controller lets the brake lock; the traction
    /// control divides its slip by at least this speed.
    pub abs_min_speed_mps: f64,
    /// 0: the anti-lock controller holds the slip (ideal); > 0: it cycles as a production
    /// system does, the brake pressure rising over this time below the target slip and
    /// falling `ABS_RELEASE_SPEEDUP` times faster past it.
    pub abs_cycle_time_s: f64,
    /// Positive: the anti-lock controller is a PI on each wheel's slip
    /// (`powertrain::pi_brake_nm`), and this is the brake torque per unit of slip below the target.
    pub abs_pi_proportional_nm: f64,
    /// The PI anti-lock controller's integral gain: torque per second per unit of slip error.
    pub abs_pi_integral_nm_per_s: f64,
    /// The PI anti-lock controller's largest brake torque per wheel (its integral clamps to
    /// the same range).
    pub abs_pi_torque_limit_nm: f64,
    /// Traction control: the drive slip each driven wheel is held at, as a multiple of
    /// its tire's peak slip on its road (1.1: just past the peak). 0 = none.
    pub traction_slip_over_peak: f64,

    // --- sensors ---
    /// Uniform white noise with this peak as a fraction of the value on ax, ay and omega_i
    /// (the paper's scenario 5.5 uses 0.03). 0 = off.
    pub noise_peak_fraction: f64,
    /// Additional absolute uniform noise peak on ax and ay.
    pub noise_accel_peak_mps2: f64,
    /// Absolute uniform noise peak on the yaw rate.
    pub noise_yaw_rate_peak_radps: f64,
    /// Additional absolute uniform noise peak on the wheel speeds.
    pub noise_omega_peak_radps: f64,
    /// Constant offsets on the ax, ay and yaw-rate signals: an uncalibrated sensor, or the
    /// gravity a body roll or road bank would put into a body-fixed accelerometer (the
    /// plant itself has neither). 0 = none.
    pub sensor_bias_ax_mps2: f64,
    pub sensor_bias_ay_mps2: f64,
    pub sensor_bias_yaw_rate_radps: f64,
    /// Seed of the noise generator; the same seed gives the same run bit for bit.
    pub noise_seed: u64,
    /// The car's sensors and bus: body tilt, vibration, drift, torque estimates, tone
    /// wheels, frame timing (`sensors`; ideal by default).
    pub sensors: SensorParams,

    // --- initial condition and integration ---
    /// Initial forward speed; the wheels start rolling freely at this speed.
    pub initial_speed_mps: f64,
    /// Road mu assumed before the first `step()` (for the t = 0 outputs), and the
    /// per-side values (negative: `initial_mu_road`).
    pub initial_mu_road: f64,
    pub initial_mu_road_left: f64,
    pub initial_mu_road_right: f64,
    /// Road bank and grade before the first `step()` (`PlantInputs::road_bank_rad`,
    /// `road_grade_rad`).
    pub initial_road_bank_rad: f64,
    pub initial_road_grade_rad: f64,
    /// Fixed internal RK4 step; `step(dt)` sub-steps to it.
    pub internal_step_s: f64,
    /// Time constant of the load transfer: the loads follow the body accelerations
    /// through a first-order lag. The default 5 ms only breaks the algebraic loop (far
    /// below any vehicle mode); larger values mimic a suspension's response. 0 makes the
    /// load transfer exactly quasi-static, an algebraic loop solved by iteration in every
    /// right-hand side (about 2x the cost per step).
    pub load_transfer_time_constant_s: f64,
}

impl Default for PlantParams {
    fn default() -> Self {
        PlantParams {
            mass_kg: 1723.0,
            yaw_inertia_kgm2: 2800.0,
            lf_m: 1.232,
            lr_m: 1.468,
            track_f_m: 1.5,
            track_r_m: 1.5,
            cg_height_m: 0.46,
            gravity_mps2: 9.81,
            air_density_kgpm3: 1.2,
            drag_area_m2: 0.7,
            wheel_radius_m: 0.353,
            wheel_inertia_kgm2: 1.5,
            bearing_friction_nms_per_rad: 0.05,
            steering_ratio: 16.0,
            ackermann_fraction: 0.0,
            max_road_wheel_angle_rad: 0.7,
            cornering_stiffness_f_n_per_rad: 19350.0,
            cornering_stiffness_r_n_per_rad: 19350.0,
            cornering_stiffness_peak_load_factor: 2.0,
            slip_stiffness_per_load: 18.0,
            mf_shape_x: 1.65,
            mf_curvature_x: 0.0,
            mf_shape_y: 1.3,
            mf_curvature_y: -1.0,
            friction_load_sensitivity: -0.1,
            relaxation_length_x_m: 0.25,
            relaxation_length_y_m: 0.25,
            low_speed_damping_s: 0.04,
            low_speed_threshold_mps: 3.0,
            max_drive_torque_nm: 600.0,
            driver_kp_nms_per_m: 400.0,
            driver_ki_nm_per_m: 100.0,
            driver_max_brake_torque_nm: 0.0,
            differential_lock_ratio: 0.0,
            brake_balance_front: 0.6,
            brake_smoothing_radps: 0.1,
            abs_slip_over_peak: 0.0,
            abs_min_speed_mps: 2.0,
            abs_cycle_time_s: 0.0,
            abs_pi_proportional_nm: 0.0,
            abs_pi_integral_nm_per_s: 0.0,
            abs_pi_torque_limit_nm: 4000.0,
            traction_slip_over_peak: 0.0,
            noise_peak_fraction: 0.0,
            noise_accel_peak_mps2: 0.0,
            noise_yaw_rate_peak_radps: 0.0,
            noise_omega_peak_radps: 0.0,
            sensor_bias_ax_mps2: 0.0,
            sensor_bias_ay_mps2: 0.0,
            sensor_bias_yaw_rate_radps: 0.0,
            noise_seed: 0,
            sensors: SensorParams::default(),
            initial_speed_mps: 80.0 / 3.6,
            initial_mu_road: 0.85,
            initial_mu_road_left: -1.0,
            initial_mu_road_right: -1.0,
            initial_road_bank_rad: 0.0,
            initial_road_grade_rad: 0.0,
            internal_step_s: 1.0e-3,
            load_transfer_time_constant_s: 0.005,
        }
    }
}

/// A parameter value that the plant cannot run with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamError {
    /// Field name in [`PlantParams`].
    pub name: &'static str,
    /// The offending value.
    pub value: f64,
    /// The rule it breaks, e.g. "must be > 0".
    pub rule: &'static str,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter {} = {} is invalid: {}", self.name, self.value, self.rule)
    }
}

impl Error for ParamError {}

fn check(name: &'static str, value: f64, ok: bool, rule: &'static str) -> Result<(), ParamError> {
    // NaN fails every comparison, so `ok` is false for it; infinities are caught here.
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(ParamError { name, value, rule })
    }
}

impl PlantParams {
    /// Checks every parameter; the first violation is returned.
    pub fn validate(&self) -> Result<(), ParamError> {
        const POS: &str = "must be > 0";
        const NONNEG: &str = "must be >= 0";
        let positive = [
            ("mass_kg", self.mass_kg),
            ("yaw_inertia_kgm2", self.yaw_inertia_kgm2),
            ("lf_m", self.lf_m),
            ("lr_m", self.lr_m),
            ("track_f_m", self.track_f_m),
            ("track_r_m", self.track_r_m),
            ("wheel_radius_m", self.wheel_radius_m),
            ("wheel_inertia_kgm2", self.wheel_inertia_kgm2),
            ("steering_ratio", self.steering_ratio),
            ("cornering_stiffness_f_n_per_rad", self.cornering_stiffness_f_n_per_rad),
            ("cornering_stiffness_r_n_per_rad", self.cornering_stiffness_r_n_per_rad),
            (
                "cornering_stiffness_peak_load_factor",
                self.cornering_stiffness_peak_load_factor,
            ),
            ("slip_stiffness_per_load", self.slip_stiffness_per_load),
            ("relaxation_length_x_m", self.relaxation_length_x_m),
            ("relaxation_length_y_m", self.relaxation_length_y_m),
            ("low_speed_threshold_mps", self.low_speed_threshold_mps),
            ("brake_smoothing_radps", self.brake_smoothing_radps),
        ];
        for (name, v) in positive {
            check(name, v, v > 0.0, POS)?;
        }
        // A vanishing peak load makes sin(2 atan(Fz / (p Fz0))) a step: every force NaN
        // (a fuzzer found 5e-324). Car tires have p_Ky2 of about 1.5-3.
        check(
            "cornering_stiffness_peak_load_factor",
            self.cornering_stiffness_peak_load_factor,
            self.cornering_stiffness_peak_load_factor >= 0.5,
            "must be >= 0.5",
        )?;
        let nonneg = [
            ("cg_height_m", self.cg_height_m),
            ("air_density_kgpm3", self.air_density_kgpm3),
            ("drag_area_m2", self.drag_area_m2),
            ("bearing_friction_nms_per_rad", self.bearing_friction_nms_per_rad),
            ("low_speed_damping_s", self.low_speed_damping_s),
            ("max_drive_torque_nm", self.max_drive_torque_nm),
            ("driver_kp_nms_per_m", self.driver_kp_nms_per_m),
            ("driver_ki_nm_per_m", self.driver_ki_nm_per_m),
            ("driver_max_brake_torque_nm", self.driver_max_brake_torque_nm),
            ("abs_slip_over_peak", self.abs_slip_over_peak),
            ("abs_min_speed_mps", self.abs_min_speed_mps),
            ("traction_slip_over_peak", self.traction_slip_over_peak),
            ("abs_cycle_time_s", self.abs_cycle_time_s),
            ("abs_pi_proportional_nm", self.abs_pi_proportional_nm),
            ("abs_pi_integral_nm_per_s", self.abs_pi_integral_nm_per_s),
            ("abs_pi_torque_limit_nm", self.abs_pi_torque_limit_nm),
            ("noise_peak_fraction", self.noise_peak_fraction),
            ("noise_accel_peak_mps2", self.noise_accel_peak_mps2),
            ("noise_yaw_rate_peak_radps", self.noise_yaw_rate_peak_radps),
            ("noise_omega_peak_radps", self.noise_omega_peak_radps),
            ("initial_speed_mps", self.initial_speed_mps),
            ("initial_mu_road", self.initial_mu_road),
        ];
        for (name, v) in nonneg {
            check(name, v, v >= 0.0, NONNEG)?;
        }
        check(
            "abs_pi_proportional_nm",
            self.abs_pi_proportional_nm,
            !(self.pi_anti_lock() && self.abs_cycle_time_s > 0.0),
            "must be 0 while abs_cycle_time_s > 0 (one anti-lock controller at a time)",
        )?;
        // negative means "the common road value", so any finite value is one
        check(
            "initial_mu_road_left",
            self.initial_mu_road_left,
            true,
            "must be finite",
        )?;
        check(
            "initial_mu_road_right",
            self.initial_mu_road_right,
            true,
            "must be finite",
        )?;
        let slopes = [
            ("initial_road_bank_rad", self.initial_road_bank_rad),
            ("initial_road_grade_rad", self.initial_road_grade_rad),
        ];
        for (name, v) in slopes {
            check(
                name,
                v,
                v.abs() <= MAX_ROAD_SLOPE_RAD,
                "must be at most 0.35 rad (20 deg) either way",
            )?;
        }
        // the same range as the observer's: a vanishing g is no car's world
        check(
            "gravity_mps2",
            self.gravity_mps2,
            (1.0..=100.0).contains(&self.gravity_mps2),
            "must be in [1, 100] m/s^2",
        )?;
        let unit = [
            ("ackermann_fraction", self.ackermann_fraction),
            ("brake_balance_front", self.brake_balance_front),
        ];
        for (name, v) in unit {
            check(name, v, (0.0..=1.0).contains(&v), "must be in [0, 1]")?;
        }
        check(
            "differential_lock_ratio",
            self.differential_lock_ratio,
            (0.0..=0.95).contains(&self.differential_lock_ratio),
            "must be in [0, 0.95]",
        )?;
        check(
            "max_road_wheel_angle_rad",
            self.max_road_wheel_angle_rad,
            self.max_road_wheel_angle_rad > 0.0 && self.max_road_wheel_angle_rad <= 1.2,
            "must be in (0, 1.2]",
        )?;
        // Ackermann: the inner wheel angle atan(tan d / (1 - k b/(2L) tan d)) must stay
        // below 90 deg up to the rack end stop.
        let ack = self.ackermann_fraction * self.track_f_m / (2.0 * (self.lf_m + self.lr_m))
            * elementary::tan(self.max_road_wheel_angle_rad);
        check(
            "ackermann_fraction",
            self.ackermann_fraction,
            ack < 0.9,
            "must keep the inner wheel below 90 deg at max_road_wheel_angle_rad",
        )?;
        // C in (1, 2): the sine of the Magic Formula then has a peak (C > 1) and does not
        // turn negative at large slip (C < 2).
        let shapes = [("mf_shape_x", self.mf_shape_x), ("mf_shape_y", self.mf_shape_y)];
        for (name, v) in shapes {
            check(name, v, v > 1.0 && v < 2.0, "must be in (1, 2)")?;
        }
        // E < 1 keeps the Magic Formula's argument monotonic in slip.
        let curv = [
            ("mf_curvature_x", self.mf_curvature_x),
            ("mf_curvature_y", self.mf_curvature_y),
        ];
        for (name, v) in curv {
            check(name, v, v < 1.0 && v > -10.0, "must be in (-10, 1)")?;
        }
        check(
            "friction_load_sensitivity",
            self.friction_load_sensitivity,
            self.friction_load_sensitivity.abs() < 1.0,
            "must be in (-1, 1)",
        )?;
        check(
            "internal_step_s",
            self.internal_step_s,
            self.internal_step_s > 0.0 && self.internal_step_s <= 0.01,
            "must be in (0, 0.01]",
        )?;
        // The lag's own eigenvalue -1/tau must stay well inside RK4's stability region
        // (h/tau <= 2.78 on the real axis): tau >= h leaves room for the loop gain.
        let tau = self.load_transfer_time_constant_s;
        check(
            "load_transfer_time_constant_s",
            tau,
            tau == 0.0 || (tau >= self.internal_step_s && tau <= 1.0),
            "must be 0 (quasi-static) or in [internal_step_s, 1]",
        )?;
        self.sensors.check()
    }

    /// Whether the anti-lock controller is the PI one (either gain set).
    pub fn pi_anti_lock(&self) -> bool {
        self.abs_pi_proportional_nm > 0.0 || self.abs_pi_integral_nm_per_s > 0.0
    }

    /// Wheelbase L = lf + lr.
    pub fn wheelbase_m(&self) -> f64 {
        self.lf_m + self.lr_m
    }

    /// Static load of one front wheel, the reference load Fz0 of the front tires.
    pub fn static_load_f_n(&self) -> f64 {
        self.mass_kg * self.gravity_mps2 * self.lr_m / (2.0 * self.wheelbase_m())
    }

    /// Static load of one rear wheel, the reference load Fz0 of the rear tires.
    pub fn static_load_r_n(&self) -> f64 {
        self.mass_kg * self.gravity_mps2 * self.lf_m / (2.0 * self.wheelbase_m())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        assert_eq!(PlantParams::default().validate(), Ok(()));
    }

    #[test]
    fn error_message_names_parameter_value_and_rule() {
        let p = PlantParams {
            mass_kg: -1.0,
            ..PlantParams::default()
        };
        let e = p.validate().unwrap_err();
        assert_eq!(e.to_string(), "parameter mass_kg = -1 is invalid: must be > 0");
    }

    #[test]
    fn a_degenerate_peak_load_factor_is_rejected() {
        let p = PlantParams {
            cornering_stiffness_peak_load_factor: 5e-324,
            ..PlantParams::default()
        };
        assert_eq!(p.validate().unwrap_err().name, "cornering_stiffness_peak_load_factor");
    }

    #[test]
    fn nan_and_infinity_are_rejected() {
        let p = PlantParams {
            cg_height_m: f64::NAN,
            ..PlantParams::default()
        };
        assert_eq!(p.validate().unwrap_err().name, "cg_height_m");
        let p = PlantParams {
            internal_step_s: f64::INFINITY,
            ..PlantParams::default()
        };
        assert_eq!(p.validate().unwrap_err().name, "internal_step_s");
    }

    #[test]
    fn printed_one_metre_track_is_valid() {
        let p = PlantParams {
            track_f_m: 1.0,
            track_r_m: 1.0,
            ..PlantParams::default()
        };
        assert_eq!(p.validate(), Ok(()));
    }
}
