//! The two-track vehicle: body (vx, vy, r), four wheel spins, relaxed tire slips and the
//! driver integrator, integrated with classical RK4 at a fixed internal step.
//!
//! Body on a flat road, in the body frame of `docs/design/observer.md` (x forward, y
//! left, wheels 1 fl, 2 fr, 3 rl, 4 rr, left wheels at y = +b/2):
//! ```text
//! m (vx' - r vy) = sum_i (Fx_i cos d_i - Fy_i sin d_i) - F_drag,x
//! m (vy' + r vx) = sum_i (Fx_i sin d_i + Fy_i cos d_i) - F_drag,y
//! Iz r'          = sum_i (x_i F_y,body,i - y_i F_x,body,i)
//! Iw omega_i'    = T_i - Reff Fx_i - B omega_i
//! ```
//! The accelerometer reading is `ax = vx' - r vy`, `ay = vy' + r vx` (observer eq 1).
//!
//! Tire slip with relaxation lengths (Pacejka, *Tire and Vehicle Dynamics*, ch. 7,
//! first-order "single contact point" transient model), written for the slip ratio and
//! the tangent of the slip angle:
//! ```text
//! sigma_x kappa'     = (omega Reff - v_xw) - |v_xw| kappa
//! sigma_y tan_alpha' =             -v_yw   - |v_xw| tan_alpha
//! ```
//! with `(v_xw, v_yw)` the contact-point velocity in the wheel frame. In steady state
//! these are the usual `kappa = (omega Reff - v_xw)/|v_xw|` and
//! `tan alpha = -v_yw/|v_xw|`, but nothing divides by the speed: at standstill the slips
//! become tire deflections (springs), which is the standard low-speed remedy. The springs
//! get a damping that fades out above `low_speed_threshold_mps` (Pacejka's low-speed
//! damping idea): the force sees `kappa + tau w(v) kappa'`. The slips are bounded
//! (|kappa| <= 1.5, |tan alpha| <= 6), far beyond the force peaks, so a spinning or
//! sliding wheel cannot wind them up without limit.
//!
//! Load transfer follows the body accelerations through a first-order lag by default,
//! `tau a_lt' = a - a_lt` with the loads set by `a_lt` (two more states; tau =
//! `load_transfer_time_constant_s`, 5 ms: far below every vehicle mode, so the transfer is
//! quasi-static to within that lag). Each right-hand side is then one pass of the four tires.
//!
//! With tau = 0 the load transfer is quasi-static: it depends on the accelerations, which
//! depend on the forces, which depend on the loads, and this algebraic loop is solved by
//! fixed-point iteration in every right-hand-side evaluation (a contraction: the gain is
//! about mu h / L < 0.3). The iteration is accelerated (Anderson mixing of depth 1, which
//! is exact for an affine map) and, inside a step, starts from the accelerations of the
//! previous RK4 stage; the stopping rule (a pass that changes the accelerations by less
//! than 1e-7 m/s^2) and what is reported at the fixed point are those of the plain
//! iteration. The solve at the current state (outputs and sensors) always starts from
//! zero, so the outputs are a function of the state and the held inputs alone.

use super::io::{MAX_SUBSTEPS, PlantInputs, PlantOutputs, StepError};
use super::loads::normal_loads;
use super::noise::Rng;
use super::params::{ParamError, PlantParams};
use super::powertrain::{WheelSlip, WheelTorques, brake_commands, cycled_pressure, driver, pi_integral, wheel_torques};
use super::sensors::{Reading, SensorParams, SensorState, Truth};
use super::state::{PlantState, SensorSample};
use super::steering::wheel_angles;
use super::tire::TireParams;

/// Bound of the relaxed slip ratio (a locked wheel is -1).
const KAPPA_LIMIT: f64 = 1.5;
/// Bound of the relaxed tan(alpha) (about 80 deg).
const TAN_ALPHA_LIMIT: f64 = 6.0;
/// Length of the integrated state vector.
const NX: usize = 18;
// Layout of the integrated state vector.
const VX: usize = 0;
const VY: usize = 1;
const R: usize = 2;
const OMEGA: usize = 3;
const KAPPA: usize = 7;
const TAN_ALPHA: usize = 11;
const Z: usize = 15;
const AX_LT: usize = 16;
const AY_LT: usize = 17;

/// Most passes of the load fixed point per right-hand side.
const MAX_LOAD_PASSES: usize = 12;
/// The fixed point stops after a pass that changes |ax| + |ay| by less than this (m/s^2).
const LOAD_TOLERANCE_MPS2: f64 = 1e-7;

/// What the right-hand side needs from the inputs that does not change within a step:
/// the road-wheel angles with their sines and cosines, and gravity in the frame of the
/// road under the car.
#[derive(Clone, Copy, Debug)]
struct Held {
    delta: [f64; 4],
    sin_d: [f64; 4],
    cos_d: [f64; 4],
    gravity: RoadGravity,
}

/// Gravity on a banked and graded road, in the car's road frame (x along the heading,
/// y to the left, z along the road normal): the along and across components accelerate
/// the body, the normal one carries it. Exactly `(0, 0, g)` on a flat road.
#[derive(Clone, Copy, Debug)]
struct RoadGravity {
    along_mps2: f64,
    across_mps2: f64,
    normal_mps2: f64,
}

impl RoadGravity {
    fn new(p: &PlantParams, u: &PlantInputs) -> RoadGravity {
        let g = p.gravity_mps2;
        if u.road_grade_rad == 0.0 && u.road_bank_rad == 0.0 {
            // the formula's own values on a flat road (-g sin 0 is -0), without the trigonometry
            return RoadGravity {
                along_mps2: -0.0,
                across_mps2: -0.0,
                normal_mps2: g,
            };
        }
        let (s_g, c_g) = elementary::sin_cos(u.road_grade_rad);
        let (s_b, c_b) = elementary::sin_cos(u.road_bank_rad);
        RoadGravity {
            along_mps2: -g * s_g,
            across_mps2: -g * c_g * s_b,
            normal_mps2: g * c_g * c_b,
        }
    }
}

impl Held {
    fn new(p: &PlantParams, u: &PlantInputs) -> Held {
        let delta = wheel_angles(p, u.steering_wheel_angle_rad);
        Held {
            delta,
            sin_d: delta.map(elementary::sin),
            cos_d: delta.map(elementary::cos),
            gravity: RoadGravity::new(p, u),
        }
    }
}

/// Where the load fixed points of the next RK4 sub-step start (a prediction only: each is
/// solved to the same tolerance from wherever it starts). Carried across the sub-steps
/// of one step, never across steps, so a step depends on the state alone.
#[derive(Clone, Copy, Debug)]
struct StageGuess {
    /// Accelerations of the last stage (or at the current state).
    end: (f64, f64),
    /// Stage 2 minus stage 1 accelerations of the previous sub-step.
    k2_offset: Option<(f64, f64)>,
}

/// Everything one right-hand-side evaluation produces besides the derivative.
#[derive(Clone, Copy, Debug, Default)]
struct Aux {
    ax_mps2: f64,
    ay_mps2: f64,
    /// gravity along the road's normal (the specific force's third component)
    normal_g_mps2: f64,
    delta_rad: [f64; 4],
    torques: WheelTorques,
    fx_n: [f64; 4],
    fy_n: [f64; 4],
    fz_n: [f64; 4],
    alpha_rad: [f64; 4],
    kappa: [f64; 4],
}

/// The vehicle plant.
#[derive(Clone, Debug)]
pub struct Plant {
    params: PlantParams,
    tires: [TireParams; 2],
    /// Wheel positions relative to the CG.
    pos_x_m: [f64; 4],
    pos_y_m: [f64; 4],
    state: PlantState,
    /// The right-hand side's by-products at `state` with `state.inputs` (a function of
    /// the state alone: recomputed whenever the state changes), for the outputs.
    current: Aux,
}

impl Plant {
    /// Validates the parameters and builds the plant at its initial state: driving straight
    /// at `initial_speed_mps` with freely rolling wheels and the driver trimmed to hold
    /// that speed against the drag.
    pub fn new(params: PlantParams) -> Result<Plant, ParamError> {
        params.validate()?;
        let p = &params;
        let tires = [
            TireParams::new(p.static_load_f_n(), p.cornering_stiffness_f_n_per_rad, p),
            TireParams::new(p.static_load_r_n(), p.cornering_stiffness_r_n_per_rad, p),
        ];
        let (hf, hr) = (0.5 * p.track_f_m, 0.5 * p.track_r_m);
        let mut plant = Plant {
            params,
            tires,
            pos_x_m: [p.lf_m, p.lf_m, -p.lr_m, -p.lr_m],
            pos_y_m: [hf, -hf, hr, -hr],
            state: Plant::initial_state_placeholder(),
            current: Aux::default(),
        };
        plant.reset();
        Ok(plant)
    }

    fn initial_state_placeholder() -> PlantState {
        PlantState {
            time_s: 0.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
            yaw_rate_radps: 0.0,
            omega_radps: [0.0; 4],
            kappa: [0.0; 4],
            tan_alpha: [0.0; 4],
            driver_integral_m: 0.0,
            abs_pressure: [1.0; 4],
            abs_integral_nm: [0.0; 4],
            load_transfer_accel_mps2: [0.0; 2],
            inputs: PlantInputs::default(),
            rng: [0; 4],
            sensor: SensorSample::default(),
            sensors: SensorState::new(&SensorParams::default(), &Truth::at_rest(1.0, 0.0), 0).0,
        }
    }

    /// The parameters the plant was built with.
    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    /// A copy of the complete state.
    pub fn state(&self) -> PlantState {
        self.state
    }

    /// Replaces the complete state (e.g. from [`PlantState::from_bytes`]).
    pub fn set_state(&mut self, s: PlantState) {
        self.state = s;
        self.current = self.evaluate_current();
    }

    /// The right-hand side at the current state with the held inputs, solved from rest.
    fn evaluate_current(&self) -> Aux {
        let held = Held::new(&self.params, &self.state.inputs);
        self.rhs(&self.pack(), &self.state.inputs, &held, (0.0, 0.0)).1
    }

    /// Back to the initial state of [`Plant::new`], including the noise seed.
    pub fn reset(&mut self) {
        let p = &self.params;
        let v0 = p.initial_speed_mps;
        let drag_n = 0.5 * p.air_density_kgpm3 * p.drag_area_m2 * v0 * v0;
        // Trim the integrator so the driver holds v0 from the start instead of first
        // losing speed to the drag.
        let z0 = if p.driver_ki_nm_per_m > 0.0 {
            (drag_n * p.wheel_radius_m).min(p.max_drive_torque_nm) / p.driver_ki_nm_per_m
        } else {
            0.0
        };
        let mut s = Plant::initial_state_placeholder();
        s.vx_mps = v0;
        s.omega_radps = [v0 / p.wheel_radius_m; 4];
        s.driver_integral_m = z0;
        s.inputs = PlantInputs {
            steering_wheel_angle_rad: 0.0,
            mu_road: p.initial_mu_road,
            mu_road_left: p.initial_mu_road_left,
            mu_road_right: p.initial_mu_road_right,
            speed_setpoint_mps: v0,
            road_bank_rad: p.initial_road_bank_rad,
            road_grade_rad: p.initial_road_grade_rad,
            ..PlantInputs::default()
        };
        s.rng = Rng::from_seed(p.noise_seed).s;
        self.state = s;
        self.current = self.evaluate_current();
        let (sensors, reading) = SensorState::new(&self.params.sensors, &self.truth(), self.params.noise_seed);
        self.state.sensors = sensors;
        self.hold_sample(&reading);
    }

    /// Advances by `dt_s` with the inputs held. Sub-steps with RK4 at (at most)
    /// `internal_step_s`, evenly dividing dt. Afterwards one new sensor sample is drawn
    /// (one noise draw per sensor per call). Invalid inputs or step sizes are rejected
    /// before anything changes.
    pub fn step(&mut self, inputs: &PlantInputs, dt_s: f64) -> Result<(), StepError> {
        inputs.validate()?;
        let h_max = self.params.internal_step_s;
        if !(dt_s.is_finite() && dt_s > 0.0 && dt_s / h_max <= MAX_SUBSTEPS) {
            return Err(StepError::StepSize { dt_s });
        }
        // A tiny tolerance so that dt = k h gives k sub-steps despite rounding.
        let n = ((dt_s / h_max) * (1.0 - 1e-12)).ceil().max(1.0) as u64;
        let h = dt_s / n as f64;
        // the sub-steps change only the anti-lock controllers' states before the check below
        let saved = (self.state.abs_pressure, self.state.abs_integral_nm);
        let mut x = self.pack();
        let held = Held::new(&self.params, inputs);
        let mut guess = StageGuess {
            end: (self.current.ax_mps2, self.current.ay_mps2),
            k2_offset: None,
        };
        for _ in 0..n {
            self.rk4(&mut x, inputs, &held, h, &mut guess);
            if self.params.abs_cycle_time_s > 0.0 || self.params.pi_anti_lock() {
                self.update_anti_lock(&x, inputs, &held, h);
            }
        }
        if x.iter().any(|v| !v.is_finite()) {
            (self.state.abs_pressure, self.state.abs_integral_nm) = saved;
            return Err(StepError::NonFinite);
        }
        self.unpack(&x);
        self.state.inputs = *inputs;
        self.state.time_s += dt_s;
        self.sample_sensors();
        Ok(())
    }

    /// The outputs at the current state: sensors from the held sample, truth evaluated
    /// from the state and the held inputs. Valid right after `new()`.
    pub fn outputs(&self) -> PlantOutputs {
        let a = &self.current;
        let s = &self.state;
        let mu = s.inputs.wheel_mu();
        PlantOutputs {
            ax_mps2: s.sensor.ax_mps2,
            ay_mps2: s.sensor.ay_mps2,
            yaw_rate_radps: s.sensor.yaw_rate_radps,
            delta_rad: s.sensor.delta_rad,
            omega_radps: s.sensor.omega_radps,
            torque_nm: s.sensor.torque_nm,
            ax_true_mps2: a.ax_mps2,
            ay_true_mps2: a.ay_mps2,
            roll_rad: s.sensors.tilt.roll_rad,
            pitch_rad: s.sensors.tilt.pitch_rad,
            vx_mps: s.vx_mps,
            vy_mps: s.vy_mps,
            sideslip_rad: elementary::atan2(s.vy_mps, s.vx_mps),
            mu: load_weighted(&mu, &a.fz_n),
            mu_left: mu[0],
            mu_right: mu[1],
            fx_n: a.fx_n,
            fy_n: a.fy_n,
            fz_n: a.fz_n,
            alpha_rad: a.alpha_rad,
            kappa: a.kappa,
        }
    }

    /// What the sensors read of the current state.
    fn truth(&self) -> Truth {
        let a = &self.current;
        let s = &self.state;
        Truth {
            time_s: s.time_s,
            specific_force_mps2: [a.ax_mps2, a.ay_mps2, a.normal_g_mps2],
            yaw_rate_radps: s.yaw_rate_radps,
            delta_rad: a.delta_rad,
            omega_radps: s.omega_radps,
            torques: a.torques,
        }
    }

    /// Takes the sensor sample for the current state.
    fn sample_sensors(&mut self) {
        self.current = self.evaluate_current();
        let truth = self.truth();
        let reading = self.state.sensors.sample(&self.params.sensors, &truth);
        self.hold_sample(&reading);
    }

    /// Holds `reading` with the white noise and the constant offsets on it.
    fn hold_sample(&mut self, reading: &Reading) {
        let p = &self.params;
        let mut rng = Rng { s: self.state.rng };
        // Always seven draws in a fixed order, whatever the noise levels, so the sequence
        // does not depend on which noise is switched on.
        let mut noisy = |v: f64, frac: f64, abs: f64| v + rng.uniform_pm1() * (frac * v.abs() + abs);
        let f = p.noise_peak_fraction;
        let ax = noisy(reading.ax_mps2, f, p.noise_accel_peak_mps2) + p.sensor_bias_ax_mps2;
        let ay = noisy(reading.ay_mps2, f, p.noise_accel_peak_mps2) + p.sensor_bias_ay_mps2;
        let r = noisy(reading.yaw_rate_radps, 0.0, p.noise_yaw_rate_peak_radps) + p.sensor_bias_yaw_rate_radps;
        let mut omega = reading.omega_radps;
        for w in omega.iter_mut() {
            *w = noisy(*w, f, p.noise_omega_peak_radps);
        }
        self.state.rng = rng.s;
        self.state.sensor = SensorSample {
            ax_mps2: ax,
            ay_mps2: ay,
            yaw_rate_radps: r,
            omega_radps: omega,
            delta_rad: reading.delta_rad,
            torque_nm: reading.torque_nm,
        };
    }

    fn pack(&self) -> [f64; NX] {
        let s = &self.state;
        let mut x = [0.0; NX];
        x[VX] = s.vx_mps;
        x[VY] = s.vy_mps;
        x[R] = s.yaw_rate_radps;
        x[OMEGA..OMEGA + 4].copy_from_slice(&s.omega_radps);
        x[KAPPA..KAPPA + 4].copy_from_slice(&s.kappa);
        x[TAN_ALPHA..TAN_ALPHA + 4].copy_from_slice(&s.tan_alpha);
        x[Z] = s.driver_integral_m;
        x[AX_LT] = s.load_transfer_accel_mps2[0];
        x[AY_LT] = s.load_transfer_accel_mps2[1];
        x
    }

    fn unpack(&mut self, x: &[f64; NX]) {
        let s = &mut self.state;
        s.vx_mps = x[VX];
        s.vy_mps = x[VY];
        s.yaw_rate_radps = x[R];
        s.omega_radps.copy_from_slice(&x[OMEGA..OMEGA + 4]);
        s.kappa.copy_from_slice(&x[KAPPA..KAPPA + 4]);
        s.tan_alpha.copy_from_slice(&x[TAN_ALPHA..TAN_ALPHA + 4]);
        s.driver_integral_m = x[Z];
        s.load_transfer_accel_mps2 = [x[AX_LT], x[AY_LT]];
    }

    /// One classical RK4 step; the slip bounds are re-imposed afterwards because the
    /// bounded derivative alone cannot stop an RK4 combination from overshooting them.
    /// `guess` predicts where each stage's load fixed point starts; it is updated for the
    /// next sub-step of the same step.
    fn rk4(&self, x: &mut [f64; NX], u: &PlantInputs, held: &Held, h: f64, guess: &mut StageGuess) {
        let add = |x: &[f64; NX], k: &[f64; NX], c: f64| {
            let mut y = *x;
            for i in 0..NX {
                y[i] += c * k[i];
            }
            y
        };
        let acc = |a: &Aux| (a.ax_mps2, a.ay_mps2);
        let (k1, a1) = self.rhs(x, u, held, guess.end);
        let a1 = acc(&a1);
        // Stage 2 sits where it sat in the previous sub-step relative to stage 1; stage 3
        // is at the same time as stage 2; stage 4 is twice as far from stage 1 as stage 3.
        let g2 = guess.k2_offset.map_or(a1, |d| (a1.0 + d.0, a1.1 + d.1));
        let (k2, a2) = self.rhs(&add(x, &k1, 0.5 * h), u, held, g2);
        let a2 = acc(&a2);
        let (k3, a3) = self.rhs(&add(x, &k2, 0.5 * h), u, held, a2);
        let a3 = acc(&a3);
        let g4 = (2.0 * a3.0 - a1.0, 2.0 * a3.1 - a1.1);
        let (k4, a4) = self.rhs(&add(x, &k3, h), u, held, g4);
        *guess = StageGuess {
            end: acc(&a4),
            k2_offset: Some((a2.0 - a1.0, a2.1 - a1.1)),
        };
        for i in 0..NX {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        for i in 0..4 {
            x[KAPPA + i] = x[KAPPA + i].clamp(-KAPPA_LIMIT, KAPPA_LIMIT);
            x[TAN_ALPHA + i] = x[TAN_ALPHA + i].clamp(-TAN_ALPHA_LIMIT, TAN_ALPHA_LIMIT);
        }
    }

    /// Each contact point's velocity in its wheel's frame (longitudinal, lateral).
    fn contact_velocities(&self, x: &[f64; NX], held: &Held) -> [(f64, f64); 4] {
        let (vx, vy, r) = (x[VX], x[VY], x[R]);
        let (sin_d, cos_d) = (&held.sin_d, &held.cos_d);
        std::array::from_fn(|i| {
            let vcx = vx - r * self.pos_y_m[i];
            let vcy = vy + r * self.pos_x_m[i];
            (vcx * cos_d[i] + vcy * sin_d[i], -vcx * sin_d[i] + vcy * cos_d[i])
        })
    }

    /// What the slip controllers see of each wheel.
    fn wheel_slips(&self, v_wheel: &[(f64, f64); 4], u: &PlantInputs) -> [WheelSlip; 4] {
        let p = &self.params;
        // only the slip controllers read the peak
        let slip_control = p.abs_slip_over_peak > 0.0 || p.traction_slip_over_peak > 0.0;
        let mu = u.wheel_mu();
        std::array::from_fn(|i| WheelSlip {
            speed_mps: v_wheel[i].0,
            peak_slip: if slip_control {
                self.tires[i / 2].peak_slip_ratio(mu[i])
            } else {
                0.0
            },
            abs_pressure: self.state.abs_pressure[i],
            abs_integral_nm: self.state.abs_integral_nm[i],
        })
    }

    /// The cycling or the PI anti-lock controller after a sub-step of `h_s` that ended at
    /// `x`: a discrete controller, as an ECU is, whose pressures or integrals stay put
    /// within a sub-step.
    fn update_anti_lock(&mut self, x: &[f64; NX], u: &PlantInputs, held: &Held, h_s: f64) {
        let p = &self.params;
        let slip = self.wheel_slips(&self.contact_velocities(x, held), u);
        let cmd = driver(p, u.speed_setpoint_mps - x[VX], x[Z]);
        let brake = brake_commands(p, &cmd, u.brake_torque_command_nm);
        if p.pi_anti_lock() {
            self.state.abs_integral_nm = std::array::from_fn(|i| pi_integral(p, brake[i], x[OMEGA + i], &slip[i], h_s));
        } else {
            self.state.abs_pressure =
                std::array::from_fn(|i| cycled_pressure(p, brake[i], x[OMEGA + i], &slip[i], h_s));
        }
    }

    /// The right-hand side: state derivative and the quantities the outputs need.
    /// `accel0` is where the load fixed point starts.
    fn rhs(&self, x: &[f64; NX], u: &PlantInputs, held: &Held, accel0: (f64, f64)) -> ([f64; NX], Aux) {
        let p = &self.params;
        let (vx, vy, r) = (x[VX], x[VY], x[R]);
        let delta = held.delta;
        let mut omega = [0.0; 4];
        omega.copy_from_slice(&x[OMEGA..OMEGA + 4]);

        let v_wheel = self.contact_velocities(x, held);
        let slip = self.wheel_slips(&v_wheel, u);
        let cmd = driver(p, u.speed_setpoint_mps - vx, x[Z]);
        let torques = wheel_torques(p, &cmd, u.brake_torque_command_nm, &omega, &slip);
        let torque = torques.total_nm();

        let mut dx = [0.0; NX];
        let mut aux = Aux {
            delta_rad: delta,
            torques,
            normal_g_mps2: held.gravity.normal_mps2,
            ..Aux::default()
        };

        // Slip dynamics and the effective slips that make the force.
        for i in 0..4 {
            let (vxw, vyw) = v_wheel[i];
            let speed = vxw.abs();
            let k = x[KAPPA + i];
            let t = x[TAN_ALPHA + i];
            let mut dk = (omega[i] * p.wheel_radius_m - vxw - speed * k) / p.relaxation_length_x_m;
            let mut dt = (-vyw - speed * t) / p.relaxation_length_y_m;
            // Bounded slips: stop at the bound instead of winding up.
            if (k >= KAPPA_LIMIT && dk > 0.0) || (k <= -KAPPA_LIMIT && dk < 0.0) {
                dk = 0.0;
            }
            if (t >= TAN_ALPHA_LIMIT && dt > 0.0) || (t <= -TAN_ALPHA_LIMIT && dt < 0.0) {
                dt = 0.0;
            }
            dx[KAPPA + i] = dk;
            dx[TAN_ALPHA + i] = dt;
            let fade = if speed < p.low_speed_threshold_mps {
                0.5 * (1.0 + elementary::cos(std::f64::consts::PI * speed / p.low_speed_threshold_mps))
            } else {
                0.0
            };
            let tau = p.low_speed_damping_s * fade;
            aux.kappa[i] = (k + tau * dk).clamp(-KAPPA_LIMIT, KAPPA_LIMIT);
            aux.alpha_rad[i] = elementary::atan((t + tau * dt).clamp(-TAN_ALPHA_LIMIT, TAN_ALPHA_LIMIT));
        }

        // Aerodynamic drag against the body velocity, at the CG.
        let v = elementary::hypot(vx, vy);
        let c_drag = 0.5 * p.air_density_kgpm3 * p.drag_area_m2 * v;
        let (drag_x, drag_y) = (c_drag * vx, c_drag * vy);

        let mut fb = [(0.0, 0.0); 4];
        let tau = p.load_transfer_time_constant_s;
        let (ax, ay) = if tau > 0.0 {
            let a_lt = (x[AX_LT], x[AY_LT]);
            let a = self.tire_pass(&mut aux, &mut fb, u, held, a_lt, (drag_x, drag_y));
            dx[AX_LT] = (a.0 - a_lt.0) / tau;
            dx[AY_LT] = (a.1 - a_lt.1) / tau;
            a
        } else {
            self.load_fixed_point(&mut aux, &mut fb, u, held, accel0, (drag_x, drag_y))
        };
        aux.ax_mps2 = ax;
        aux.ay_mps2 = ay;

        let yaw_moment: f64 = (0..4)
            .map(|i| self.pos_x_m[i] * fb[i].1 - self.pos_y_m[i] * fb[i].0)
            .sum();
        // the tire and drag forces (the specific force) plus gravity in the road's plane
        let gravity = &held.gravity;
        dx[VX] = r * vy + ax + gravity.along_mps2;
        dx[VY] = -r * vx + ay + gravity.across_mps2;
        dx[R] = yaw_moment / p.yaw_inertia_kgm2;
        for i in 0..4 {
            dx[OMEGA + i] = (torque[i] - p.wheel_radius_m * aux.fx_n[i] - p.bearing_friction_nms_per_rad * omega[i])
                / p.wheel_inertia_kgm2;
        }
        dx[Z] = if cmd.integrate { u.speed_setpoint_mps - vx } else { 0.0 };
        (dx, aux)
    }
}

/// The mean of the wheels' `mu` weighted by their loads `fz_n` (exactly the common value
/// on a uniform road; the plain mean when the car is airborne).
fn load_weighted(mu: &[f64; 4], fz_n: &[f64; 4]) -> f64 {
    let total: f64 = fz_n.iter().sum();
    if mu.iter().all(|&m| m == mu[0]) {
        mu[0]
    } else if total > 0.0 {
        mu.iter().zip(fz_n).map(|(m, f)| m * f).sum::<f64>() / total
    } else {
        mu.iter().sum::<f64>() / 4.0
    }
}

impl Plant {
    /// One pass of the four tires with the loads of body accelerations `accel_lt`: fills
    /// the loads and tire forces of `aux` and the body-frame forces `fb`, and returns the
    /// body accelerations these forces and the drag give.
    fn tire_pass(
        &self,
        aux: &mut Aux,
        fb: &mut [(f64, f64); 4],
        u: &PlantInputs,
        held: &Held,
        accel_lt: (f64, f64),
        drag_n: (f64, f64),
    ) -> (f64, f64) {
        let p = &self.params;
        let (sin_d, cos_d) = (&held.sin_d, &held.cos_d);
        aux.fz_n = normal_loads(p, held.gravity.normal_mps2, accel_lt.0, accel_lt.1);
        let (mut sx, mut sy) = (0.0, 0.0);
        let mu = u.wheel_mu();
        for i in 0..4 {
            let tire = &self.tires[i / 2];
            let f = tire.forces(aux.kappa[i], aux.alpha_rad[i], aux.fz_n[i], mu[i]);
            aux.fx_n[i] = f.fx_n;
            aux.fy_n[i] = f.fy_n;
            fb[i] = (
                f.fx_n * cos_d[i] - f.fy_n * sin_d[i],
                f.fx_n * sin_d[i] + f.fy_n * cos_d[i],
            );
            sx += fb[i].0;
            sy += fb[i].1;
        }
        ((sx - drag_n.0) / p.mass_kg, (sy - drag_n.1) / p.mass_kg)
    }

    /// Quasi-static load transfer: the fixed point `a = F(a)` of loads <-> accelerations
    /// (see the module docs), started at `accel0`.
    fn load_fixed_point(
        &self,
        aux: &mut Aux,
        fb: &mut [(f64, f64); 4],
        u: &PlantInputs,
        held: &Held,
        accel0: (f64, f64),
        drag_n: (f64, f64),
    ) -> (f64, f64) {
        let (mut ax, mut ay) = accel0;
        // The previous pass (a, F(a)), for the Anderson step.
        let mut previous: Option<((f64, f64), (f64, f64))> = None;
        for pass in 1..=MAX_LOAD_PASSES {
            let (ax_new, ay_new) = self.tire_pass(aux, fb, u, held, (ax, ay), drag_n);
            let change = (ax_new - ax).abs() + (ay_new - ay).abs();
            if change < LOAD_TOLERANCE_MPS2 || pass == MAX_LOAD_PASSES {
                // The loads belong to the accelerations this pass started from; the
                // forces are consistent with them, and the remaining mismatch is below
                // 1e-7 m/s^2 (a load error below 1e-4 N).
                return (ax_new, ay_new);
            }
            let next = anderson((ax, ay), (ax_new, ay_new), previous);
            previous = Some(((ax, ay), (ax_new, ay_new)));
            (ax, ay) = next;
        }
        (ax, ay)
    }
}

/// The next point of the fixed-point iteration `a = F(a)` from the current pass
/// `(a, fa = F(a))` and the previous one: Anderson mixing of depth 1,
/// `a+ = fa - theta (fa - fa_prev)` with `theta` minimizing the residual
/// `|r - theta (r - r_prev)|`, `r = F(a) - a`. Exact for an affine map in one dimension,
/// superlinear here; the plain step `a+ = F(a)` when there is no previous pass or the
/// residuals did not change.
fn anderson(a: (f64, f64), fa: (f64, f64), previous: Option<((f64, f64), (f64, f64))>) -> (f64, f64) {
    let Some((a_prev, fa_prev)) = previous else {
        return fa;
    };
    let r = (fa.0 - a.0, fa.1 - a.1);
    let dr = (r.0 - (fa_prev.0 - a_prev.0), r.1 - (fa_prev.1 - a_prev.1));
    let dr2 = dr.0 * dr.0 + dr.1 * dr.1;
    if dr2.is_nan() || dr2 <= 0.0 {
        return fa;
    }
    let theta = (r.0 * dr.0 + r.1 * dr.1) / dr2;
    if !theta.is_finite() {
        return fa;
    }
    (fa.0 - theta * (fa.0 - fa_prev.0), fa.1 - theta * (fa.1 - fa_prev.1))
}
