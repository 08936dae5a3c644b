//! What the car's control unit reads of the truth: the sensor cluster on the body, the
//! torque estimates, the wheel-speed sensors and the bus between them (`docs/plant.md`,
//! "Sensors"). Every effect is off by default, and off it passes the truth through bit
//! for bit, so a plant without a sensor model gives the same run as before one existed.
//!
//! Order per sample: the accelerometer reads the specific force (tire and drag forces
//! over the mass, road frame) through the body's roll and pitch, plus vibration and
//! drifting biases; the torques are the engine's estimate and the brake pressure's, each
//! with a gain error and a lag; the wheel speeds come from the tone wheels; each group is
//! then framed, delayed and held by the bus. The plant's older white noise and constant
//! offsets (`vehicle.rs`) go on the delivered values.

pub mod bus;
pub mod imu;
pub mod tone_wheel;

use super::noise::Rng;
use super::params::ParamError;
use super::powertrain::WheelTorques;
/// The signals the control unit holds (before the plant's white noise and offsets, which
/// `vehicle.rs` puts on them into the held sample of the same type).
pub use super::state::SensorSample as Reading;
use bus::{BusChannel, BusTiming};
use imu::{BandPass, BodyTilt, TiltParams, Vibration, drift, lag_fraction};
use tone_wheel::{ToneWheel, ToothGeometry};

/// The three inertial channels: longitudinal and lateral acceleration, yaw rate.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Inertial<T> {
    pub ax: T,
    pub ay: T,
    pub yaw_rate: T,
}

/// A torque as the car knows it: the true torque through a first-order lag, times a gain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueEstimate {
    /// Estimate over truth (1 = exact; 1.1 reads 10 % high).
    pub gain: f64,
    /// Lag time constant (0 = none).
    pub lag_s: f64,
}

impl Default for TorqueEstimate {
    fn default() -> Self {
        TorqueEstimate { gain: 1.0, lag_s: 0.0 }
    }
}

impl TorqueEstimate {
    fn is_exact(&self) -> bool {
        self.gain == 1.0 && self.lag_s == 0.0
    }
}

/// The sensor model's parameters (all off by default).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorParams {
    pub tilt: TiltParams,
    /// Vibration standard deviation per channel (m/s^2, m/s^2, rad/s), in one band.
    pub vibration_std: Inertial<f64>,
    pub vibration_band_low_hz: f64,
    pub vibration_band_high_hz: f64,
    /// Stationary standard deviation of each channel's drifting bias.
    pub bias_drift_std: Inertial<f64>,
    /// Correlation time of the drift.
    pub bias_drift_time_constant_s: f64,
    /// The engine's torque estimate (the drive part of each wheel torque).
    pub drive_torque: TorqueEstimate,
    /// The brake torque from the brake pressure (the brake part).
    pub brake_torque: TorqueEstimate,
    /// Teeth of each tone wheel (0 = the speed is read exactly).
    pub wheel_teeth: u32,
    /// Tick of the ECU's edge timer.
    pub wheel_edge_resolution_s: f64,
    /// Bus timing of the inertial signals, the road-wheel angles, the wheel torques and
    /// the wheel speeds (whose period is also the tone wheels' measurement period).
    pub imu_bus: BusTiming,
    pub steering_bus: BusTiming,
    pub torque_bus: BusTiming,
    pub wheel_speed_bus: BusTiming,
}

impl Default for SensorParams {
    /// Ideal sensors; the band and the drift's time constant are those of the raw-IMU
    /// preset, so switching a level on alone gives a sensible signal.
    fn default() -> Self {
        SensorParams {
            tilt: TiltParams::default(),
            vibration_std: Inertial::default(),
            vibration_band_low_hz: 70.0,
            vibration_band_high_hz: 100.0,
            bias_drift_std: Inertial::default(),
            bias_drift_time_constant_s: 100.0,
            drive_torque: TorqueEstimate::default(),
            brake_torque: TorqueEstimate::default(),
            wheel_teeth: 0,
            wheel_edge_resolution_s: 0.0,
            imu_bus: BusTiming::default(),
            steering_bus: BusTiming::default(),
            torque_bus: BusTiming::default(),
            wheel_speed_bus: BusTiming::default(),
        }
    }
}

impl SensorParams {
    fn vibrates(&self) -> bool {
        let v = &self.vibration_std;
        v.ax > 0.0 || v.ay > 0.0 || v.yaw_rate > 0.0
    }

    fn drifts(&self) -> bool {
        let d = &self.bias_drift_std;
        d.ax > 0.0 || d.ay > 0.0 || d.yaw_rate > 0.0
    }

    fn tooth_geometry(&self) -> Option<ToothGeometry> {
        (self.wheel_teeth > 0).then_some(ToothGeometry {
            teeth: f64::from(self.wheel_teeth),
            resolution_s: self.wheel_edge_resolution_s,
        })
    }

    /// The first rule a parameter breaks, named as in [`super::PlantParams`].
    pub fn check(&self) -> Result<(), ParamError> {
        let err = |name, value, rule| Err(ParamError { name, value, rule });
        let t = &self.tilt;
        let nonneg = [
            ("roll_time_constant_s", t.roll_time_constant_s),
            ("pitch_time_constant_s", t.pitch_time_constant_s),
            ("vibration_ax_mps2", self.vibration_std.ax),
            ("vibration_ay_mps2", self.vibration_std.ay),
            ("vibration_yaw_rate_radps", self.vibration_std.yaw_rate),
            ("bias_drift_ax_mps2", self.bias_drift_std.ax),
            ("bias_drift_ay_mps2", self.bias_drift_std.ay),
            ("bias_drift_yaw_rate_radps", self.bias_drift_std.yaw_rate),
            ("drive_torque_lag_s", self.drive_torque.lag_s),
            ("brake_torque_lag_s", self.brake_torque.lag_s),
            ("wheel_edge_resolution_s", self.wheel_edge_resolution_s),
        ];
        for (name, v) in nonneg {
            if !(v.is_finite() && v >= 0.0) {
                return err(name, v, "must be >= 0");
            }
        }
        let gradients = [
            ("roll_gradient_rad_per_g", t.roll_gradient_rad_per_g),
            ("pitch_gradient_rad_per_g", t.pitch_gradient_rad_per_g),
        ];
        for (name, v) in gradients {
            if !(v.is_finite() && v.abs() <= 0.5) {
                return err(name, v, "must be in [-0.5, 0.5] rad per g");
            }
        }
        let gains = [
            ("drive_torque_gain", self.drive_torque.gain),
            ("brake_torque_gain", self.brake_torque.gain),
        ];
        for (name, v) in gains {
            if !(v.is_finite() && (0.0..=2.0).contains(&v)) {
                return err(name, v, "must be in [0, 2]");
            }
        }
        let (lo, hi) = (self.vibration_band_low_hz, self.vibration_band_high_hz);
        if !(lo.is_finite() && lo > 0.0) {
            return err("vibration_band_low_hz", lo, "must be > 0");
        }
        if !(hi.is_finite() && hi > lo) {
            return err("vibration_band_high_hz", hi, "must be above vibration_band_low_hz");
        }
        let drift_tau = self.bias_drift_time_constant_s;
        if !(drift_tau.is_finite() && drift_tau > 0.0) {
            return err("bias_drift_time_constant_s", drift_tau, "must be > 0");
        }
        let buses = [
            ("imu_period_s", "imu_latency_s", self.imu_bus),
            ("steering_period_s", "steering_latency_s", self.steering_bus),
            ("torque_period_s", "torque_latency_s", self.torque_bus),
            ("wheel_speed_period_s", "wheel_speed_latency_s", self.wheel_speed_bus),
        ];
        for (period, latency, timing) in buses {
            if let Err(rule) = timing.check_period() {
                return err(period, timing.period_s, rule);
            }
            if let Err(rule) = timing.check_latency() {
                return err(latency, timing.latency_s, rule);
            }
        }
        Ok(())
    }
}

/// What the sensors read at one instant of the truth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Truth {
    pub time_s: f64,
    /// Specific force at the CG (tire and drag forces over the mass) in the road frame:
    /// forward, left, along the road normal.
    pub specific_force_mps2: [f64; 3],
    pub yaw_rate_radps: f64,
    pub delta_rad: [f64; 4],
    pub omega_radps: [f64; 4],
    /// The applied torques, drive and brake apart (the car estimates them apart).
    pub torques: WheelTorques,
}

impl Truth {
    /// A car at rest on a flat road (`g_mps2` along the normal), wheels turning at `omega_radps`.
    pub fn at_rest(g_mps2: f64, omega_radps: f64) -> Truth {
        Truth {
            time_s: 0.0,
            specific_force_mps2: [0.0, 0.0, g_mps2],
            yaw_rate_radps: 0.0,
            delta_rad: [0.0; 4],
            omega_radps: [omega_radps; 4],
            torques: WheelTorques::default(),
        }
    }
}

/// Everything the sensor model carries from sample to sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorState {
    pub last_sample_s: f64,
    /// The truth's wheel speeds at the last sample (where the tone wheels turned from).
    pub last_omega_radps: [f64; 4],
    pub tilt: BodyTilt,
    pub vibration: Inertial<Vibration>,
    pub drift: Inertial<f64>,
    /// The drive and brake torques through their lags (before the gains).
    pub lagged: WheelTorques,
    pub wheels: [ToneWheel; 4],
    pub imu_bus: BusChannel,
    pub steering_bus: BusChannel,
    pub torque_bus: BusChannel,
    pub wheel_speed_bus: BusChannel,
    /// The vibration's and drift's generator, apart from the white noise's, so switching
    /// them on leaves that sequence as it was.
    pub rng: [u64; 4],
}

/// Seed offset of the sensor model's generator against the white noise's.
const SENSOR_STREAM: u64 = 0x5E45_0B5E_4A11_0001;

impl SensorState {
    /// f64 values in the state encoding (the generator's 4 words come apart).
    pub const FIELDS_F64: usize = 1 + 4 + 2 + 6 + 3 + 8 + 4 * ToneWheel::FIELDS_F64 + 4 * BusChannel::FIELDS_F64;

    /// The sensors at rest on `truth`: the body at its steady tilt, the lags settled, the
    /// buses full of the current values; returns the first reading too.
    pub fn new(p: &SensorParams, truth: &Truth, seed: u64) -> (SensorState, Reading) {
        let t = truth.time_s;
        let tilt = BodyTilt::steady(&p.tilt, &truth.specific_force_mps2);
        let reading = Reading {
            ax_mps2: truth.specific_force_mps2[0],
            ay_mps2: truth.specific_force_mps2[1],
            yaw_rate_radps: truth.yaw_rate_radps,
            delta_rad: truth.delta_rad,
            // a tone wheel reads the magnitude
            omega_radps: if p.wheel_teeth > 0 {
                truth.omega_radps.map(f64::abs)
            } else {
                truth.omega_radps
            },
            torque_nm: estimated(p, &truth.torques),
        };
        let reading = if p.tilt.is_off() {
            reading
        } else {
            let (ax, ay) = tilt.accelerometer(&truth.specific_force_mps2);
            Reading {
                ax_mps2: ax,
                ay_mps2: ay,
                ..reading
            }
        };
        let state = SensorState {
            last_sample_s: t,
            last_omega_radps: truth.omega_radps,
            tilt,
            vibration: Inertial::default(),
            drift: Inertial::default(),
            lagged: truth.torques,
            wheels: truth.omega_radps.map(|w| ToneWheel::new(t, w)),
            imu_bus: BusChannel::new(t, imu_values(&reading), &p.imu_bus),
            steering_bus: BusChannel::new(t, reading.delta_rad, &p.steering_bus),
            torque_bus: BusChannel::new(t, reading.torque_nm, &p.torque_bus),
            wheel_speed_bus: BusChannel::new(t, reading.omega_radps, &p.wheel_speed_bus),
            rng: Rng::from_seed(seed ^ SENSOR_STREAM).s,
        };
        (state, reading)
    }

    /// The reading at `truth`, the sensors having run since the last sample.
    pub fn sample(&mut self, p: &SensorParams, truth: &Truth) -> Reading {
        let t = truth.time_s;
        let dt = t - self.last_sample_s;
        let f = &truth.specific_force_mps2;
        let (mut ax, mut ay) = (f[0], f[1]);
        let mut yaw_rate = truth.yaw_rate_radps;
        if !p.tilt.is_off() {
            self.tilt.advance(&p.tilt, f, dt);
            (ax, ay) = self.tilt.accelerometer(f);
        }
        if p.vibrates() && dt > 0.0 {
            let band = BandPass::new(p.vibration_band_low_hz, p.vibration_band_high_hz, dt);
            let mut rng = Rng { s: self.rng };
            let v = &mut self.vibration;
            let s = &p.vibration_std;
            ax += v.ax.next(&band, s.ax, &mut rng);
            ay += v.ay.next(&band, s.ay, &mut rng);
            yaw_rate += v.yaw_rate.next(&band, s.yaw_rate, &mut rng);
            self.rng = rng.s;
        }
        if p.drifts() && dt > 0.0 {
            let mut rng = Rng { s: self.rng };
            let (d, s, tau) = (&mut self.drift, &p.bias_drift_std, p.bias_drift_time_constant_s);
            d.ax = drift(d.ax, s.ax, tau, dt, &mut rng);
            d.ay = drift(d.ay, s.ay, tau, dt, &mut rng);
            d.yaw_rate = drift(d.yaw_rate, s.yaw_rate, tau, dt, &mut rng);
            self.rng = rng.s;
            ax += d.ax;
            ay += d.ay;
            yaw_rate += d.yaw_rate;
        }
        let torque = self.torque_estimate(p, truth, dt);
        if let Some(g) = p.tooth_geometry() {
            for (i, w) in self.wheels.iter_mut().enumerate() {
                w.turn(&g, self.last_omega_radps[i], truth.omega_radps[i], t, dt);
            }
        }
        self.last_omega_radps = truth.omega_radps;
        self.last_sample_s = t;

        let imu = [ax, ay, yaw_rate, 0.0];
        let imu = framed(&mut self.imu_bus, &p.imu_bus, t, || imu);
        let delta = framed(&mut self.steering_bus, &p.steering_bus, t, || truth.delta_rad);
        let torque = framed(&mut self.torque_bus, &p.torque_bus, t, || torque);
        let wheels = &mut self.wheels;
        let omega = framed(&mut self.wheel_speed_bus, &p.wheel_speed_bus, t, || {
            match p.tooth_geometry() {
                Some(g) => std::array::from_fn(|i| wheels[i].measure(&g, t)),
                None => truth.omega_radps,
            }
        });
        Reading {
            ax_mps2: imu[0],
            ay_mps2: imu[1],
            yaw_rate_radps: imu[2],
            delta_rad: delta,
            omega_radps: omega,
            torque_nm: torque,
        }
    }

    /// The wheel torques as the car knows them, the lags advanced by `dt_s`.
    fn torque_estimate(&mut self, p: &SensorParams, truth: &Truth, dt_s: f64) -> [f64; 4] {
        if p.drive_torque.is_exact() && p.brake_torque.is_exact() {
            return truth.torques.total_nm();
        }
        let (kd, kb) = (
            lag_fraction(dt_s, p.drive_torque.lag_s),
            lag_fraction(dt_s, p.brake_torque.lag_s),
        );
        let (lagged, t) = (&mut self.lagged, &truth.torques);
        for i in 0..4 {
            lagged.drive_nm[i] += kd * (t.drive_nm[i] - lagged.drive_nm[i]);
            lagged.brake_nm[i] += kb * (t.brake_nm[i] - lagged.brake_nm[i]);
        }
        estimated(p, &self.lagged)
    }

    /// Appends the encoding's f64 values.
    pub fn write(&self, push: &mut impl FnMut(f64)) {
        push(self.last_sample_s);
        self.last_omega_radps.iter().for_each(|&v| push(v));
        push(self.tilt.roll_rad);
        push(self.tilt.pitch_rad);
        for v in [self.vibration.ax, self.vibration.ay, self.vibration.yaw_rate] {
            v.x.iter().for_each(|&x| push(x));
        }
        [self.drift.ax, self.drift.ay, self.drift.yaw_rate]
            .iter()
            .for_each(|&v| push(v));
        self.lagged.drive_nm.iter().for_each(|&v| push(v));
        self.lagged.brake_nm.iter().for_each(|&v| push(v));
        self.wheels.iter().for_each(|w| w.write(push));
        for bus in [
            &self.imu_bus,
            &self.steering_bus,
            &self.torque_bus,
            &self.wheel_speed_bus,
        ] {
            bus.write(push);
        }
    }

    /// Reads what [`SensorState::write`] wrote from `f(k)` on, with the generator `rng`.
    pub fn read(f: &impl Fn(usize) -> f64, k: usize, rng: [u64; 4]) -> SensorState {
        let four = |at: usize| [f(at), f(at + 1), f(at + 2), f(at + 3)];
        let vib = |at: usize| Vibration { x: [f(at), f(at + 1)] };
        let wheels_at = k + 24;
        let bus_at = |i: usize| wheels_at + 4 * ToneWheel::FIELDS_F64 + i * BusChannel::FIELDS_F64;
        SensorState {
            last_sample_s: f(k),
            last_omega_radps: four(k + 1),
            tilt: BodyTilt {
                roll_rad: f(k + 5),
                pitch_rad: f(k + 6),
            },
            vibration: Inertial {
                ax: vib(k + 7),
                ay: vib(k + 9),
                yaw_rate: vib(k + 11),
            },
            drift: Inertial {
                ax: f(k + 13),
                ay: f(k + 14),
                yaw_rate: f(k + 15),
            },
            lagged: WheelTorques {
                drive_nm: four(k + 16),
                brake_nm: four(k + 20),
            },
            wheels: std::array::from_fn(|i| ToneWheel::read(f, wheels_at + i * ToneWheel::FIELDS_F64)),
            imu_bus: BusChannel::read(f, bus_at(0)),
            steering_bus: BusChannel::read(f, bus_at(1)),
            torque_bus: BusChannel::read(f, bus_at(2)),
            wheel_speed_bus: BusChannel::read(f, bus_at(3)),
            rng,
        }
    }
}

/// Drive plus brake torque, each times its estimate's gain (exactly the total when both
/// are exact).
fn estimated(p: &SensorParams, t: &WheelTorques) -> [f64; 4] {
    if p.drive_torque.is_exact() && p.brake_torque.is_exact() {
        return t.total_nm();
    }
    std::array::from_fn(|i| p.drive_torque.gain * t.drive_nm[i] + p.brake_torque.gain * t.brake_nm[i])
}

fn imu_values(r: &Reading) -> [f64; 4] {
    [r.ax_mps2, r.ay_mps2, r.yaw_rate_radps, 0.0]
}

/// What a bus channel delivers at `t_s`, taking a frame of `values()` if one is due (the
/// values of an ideal bus pass straight through).
fn framed(bus: &mut BusChannel, timing: &BusTiming, t_s: f64, values: impl FnOnce() -> [f64; 4]) -> [f64; 4] {
    if timing.is_ideal() {
        return values();
    }
    if bus.due(t_s) {
        bus.push(t_s, values(), timing);
    }
    bus.delivered(t_s, timing)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn truth(t: f64) -> Truth {
        Truth {
            time_s: t,
            specific_force_mps2: [-1.0 - t, 4.0 + t, 9.81],
            yaw_rate_radps: 0.3,
            delta_rad: [0.05, 0.05, 0.0, 0.0],
            omega_radps: [60.0, 60.5, 61.0, 61.5],
            torques: WheelTorques {
                drive_nm: [0.0, 0.0, 100.0, 100.0],
                brake_nm: [-300.0 * t; 4],
            },
        }
    }

    #[test]
    fn with_everything_off_the_truth_passes_bit_for_bit() {
        let p = SensorParams {
            vibration_band_low_hz: 70.0,
            vibration_band_high_hz: 100.0,
            bias_drift_time_constant_s: 100.0,
            ..SensorParams::default()
        };
        let (mut s, first) = SensorState::new(&p, &truth(0.0), 1);
        assert_eq!(first.ax_mps2, -1.0);
        for k in 1..50 {
            let tr = truth(k as f64 * 0.001);
            let r = s.sample(&p, &tr);
            assert_eq!(r.ax_mps2.to_bits(), tr.specific_force_mps2[0].to_bits());
            assert_eq!(r.ay_mps2.to_bits(), tr.specific_force_mps2[1].to_bits());
            assert_eq!(r.omega_radps, tr.omega_radps);
            assert_eq!(r.delta_rad, tr.delta_rad);
            assert_eq!(r.torque_nm, tr.torques.total_nm());
        }
    }

    #[test]
    fn torque_estimates_carry_their_gains_and_lags() {
        let p = SensorParams {
            drive_torque: TorqueEstimate { gain: 1.1, lag_s: 0.0 },
            brake_torque: TorqueEstimate {
                gain: 0.85,
                lag_s: 0.05,
            },
            vibration_band_low_hz: 70.0,
            vibration_band_high_hz: 100.0,
            bias_drift_time_constant_s: 100.0,
            ..SensorParams::default()
        };
        let mut tr = truth(0.0);
        tr.torques.brake_nm = [0.0; 4];
        let (mut s, _) = SensorState::new(&p, &tr, 1);
        // a brake step of -1000 N.m held for one lag time constant
        tr.torques.brake_nm = [-1000.0; 4];
        let mut r = Reading::default();
        for k in 1..=50 {
            tr.time_s = k as f64 * 0.001;
            r = s.sample(&p, &tr);
        }
        let lagged = -1000.0 * (1.0 - elementary::exp(-1.0));
        assert!((r.torque_nm[2] - (1.1 * 100.0 + 0.85 * lagged)).abs() < 1e-9);
        assert!((r.torque_nm[0] - 0.85 * lagged).abs() < 1e-9);
    }

    #[test]
    fn the_encoding_round_trips_and_has_its_declared_size() {
        let p = SensorParams {
            tilt: TiltParams {
                roll_gradient_rad_per_g: 0.07,
                roll_time_constant_s: 0.1,
                ..TiltParams::default()
            },
            vibration_std: Inertial {
                ax: 0.3,
                ay: 4.0,
                yaw_rate: 0.007,
            },
            vibration_band_low_hz: 70.0,
            vibration_band_high_hz: 100.0,
            bias_drift_std: Inertial {
                ax: 0.05,
                ay: 0.05,
                yaw_rate: 0.001,
            },
            bias_drift_time_constant_s: 100.0,
            wheel_teeth: 48,
            wheel_speed_bus: BusTiming {
                period_s: 0.01,
                latency_s: 0.01,
            },
            ..SensorParams::default()
        };
        let (mut s, _) = SensorState::new(&p, &truth(0.0), 5);
        for k in 1..30 {
            s.sample(&p, &truth(k as f64 * 0.001));
        }
        let mut v = Vec::new();
        s.write(&mut |x| v.push(x));
        assert_eq!(v.len(), SensorState::FIELDS_F64);
        assert_eq!(SensorState::read(&|k| v[k], 0, s.rng), s);
    }
}
