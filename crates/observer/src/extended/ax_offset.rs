//! The longitudinal accelerometer's offset b, learned from the free wheels: a Kalman filter
//! of its own on x = [v, b] with v' = r vy + ax - b (eq 1's vx row) and the wheels' vx as
//! its measurement (docs/design/observer.md, "A road bank and grade").
//!
//! b is the sensor's offset and the road's grade (gravity along the road, which the
//! accelerometer does not feel: 0.78 m/s^2 on 8 %). The filter learns it as fast as the
//! wheels allow while it knows little and slows as its doubt falls; its doubt sqrt(P_bb)
//! is what the offset taken off ax may still be wrong by, and it grows by the offset's
//! random walk while no wheel measures (a stop), where the EKF integrates ax - b alone.
//! It runs beside the EKF rather than in it: no axle force depends on b, and two states
//! of their own cost a few dozen instructions where a sixth EKF state would cost every
//! update.

use crate::params::Params;

/// White noise density of the learner's vx model, m^2/s^3: what the accelerometer's noise
/// and vibration leave after the input low-pass (a raw IMU's 0.3 m/s^2 at 70-100 Hz through
/// a 30 Hz second-order low-pass is about 4e-5, its white noise of 0.02 m/s^2 at 1 kHz
/// about 4e-7), with margin for the r vy term the wheels' vx measurement shares.
const VX_MODEL_DENSITY_M2PS3: f64 = 1e-3;
/// White noise density of the wheels' vx measurement, m^2 s: tooth timing, tire
/// uniformity and the bench's 3 % wheel-speed noise (0.34 m/s at 1 kHz over two wheels is
/// 1.2e-4).
const WHEEL_VX_DENSITY_M2S: f64 = 1e-4;
/// Largest linear slip the selected wheels' torques may ask for (`Learner::torque_slip`):
/// 0.02 %, 5 N.m on a wheel carrying 4 kN, the drag of a free wheel. Only a wheel without
/// torque rolls freely: a braked or driven one slips by its force for as long as the force
/// lasts (under a steady brake the slip times the deceleration looks like an offset), and
/// in a brake ramp's first milliseconds the torque decelerates the wheel before its force
/// shows (a gate on the force's slip at 0.2 % let them teach the gentle brake an offset of
/// 0.005 m/s^2).
const LEARN_TORQUE_SLIP: f64 = 0.0002;
/// Largest |yaw rate| the offset is learned at, rad/s: in a turn the wheels' vx and the
/// learner's model share vy, and a vy error of 0.5 m/s at 0.05 rad/s fakes 0.025 m/s^2.
const LEARN_YAW_RATE_RADPS: f64 = 0.05;
/// A gap in the learning longer than this restarts the learner's vx from the wheels, s: a
/// stop, a turn; shorter ones are bridged by the prediction, whose doubt grows over them.
const RESTART_AFTER_S: f64 = 0.1;
/// An innovation beyond this many of its standard deviations is a transient (a master's
/// first step with every input 0, a wheel's spike), not evidence: it is not learned from.
const INNOVATION_GATE_SIGMAS: f64 = 5.0;

/// The learner's state: its vx, the offset and their covariance.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct AxOffset {
    /// the wheels' vx as the learner predicts it, m/s
    pub(crate) vx_mps: f64,
    /// b in v' = r vy + ax - b, m/s^2
    pub(crate) offset_mps2: f64,
    /// covariance of (v, b)
    pub(crate) cov: [[f64; 2]; 2],
    /// time since the wheels last measured, s (f64::MAX before they first did): after
    /// `RESTART_AFTER_S` the learner's vx restarts from the wheels, so that a stop's dead
    /// reckoning (its pitch, its slip) teaches nothing of the offset
    pub(crate) unmeasured_s: f64,
}

impl AxOffset {
    /// Nothing learned yet: the offset 0 with the declared prior.
    pub fn seeded(p: &Params) -> Self {
        AxOffset {
            vx_mps: 0.0,
            offset_mps2: 0.0,
            cov: [[0.0, 0.0], [0.0, p.ax_offset_init_std_mps2.powi(2)]],
            unmeasured_s: f64::MAX,
        }
    }

    /// The offset's standard deviation, m/s^2.
    pub fn std_mps2(&self) -> f64 {
        self.cov[1][1].max(0.0).sqrt()
    }

    /// One step of `h_s` with the measured acceleration `accel_mps2` = r vy + ax: v
    /// integrates it less the offset, and the offset's doubt grows by its random walk, to no
    /// more than its prior.
    fn predict(&mut self, p: &Params, accel_mps2: f64, h_s: f64) {
        self.vx_mps += h_s * (accel_mps2 - self.offset_mps2);
        // P <- F P F' + Q with F = [[1, -h], [0, 1]]
        let [[pvv, pvb], [_, pbb]] = self.cov;
        let pvb_next = pvb - h_s * pbb;
        let pvv_next = pvv - 2.0 * h_s * pvb + h_s * h_s * pbb + VX_MODEL_DENSITY_M2PS3 * h_s;
        let pbb_next = (pbb + p.ekf_q_ax_offset_m2ps5 * h_s).min(p.ax_offset_init_std_mps2.powi(2));
        self.cov = [[pvv_next, pvb_next], [pvb_next, pbb_next]];
    }

    /// The wheels' vx `vx_mps` with variance `r_m2ps2`: the scalar Kalman update; false
    /// (nothing updated) where the innovation is beyond the gate.
    fn update(&mut self, vx_mps: f64, r_m2ps2: f64) -> bool {
        let innovation = vx_mps - self.vx_mps;
        let [[pvv, pvb], [_, pbb]] = self.cov;
        let s = pvv + r_m2ps2;
        if innovation * innovation > INNOVATION_GATE_SIGMAS * INNOVATION_GATE_SIGMAS * s {
            return false;
        }
        let (kv, kb) = (pvv / s, pvb / s);
        self.vx_mps += kv * innovation;
        self.offset_mps2 += kb * innovation;
        self.cov = [[pvv - kv * pvv, pvb - kv * pvb], [pvb - kv * pvb, pbb - kb * pvb]];
        true
    }

    /// Follow the wheels again from `vx_mps` (variance `r_m2ps2`), the offset's doubt kept.
    fn restart(&mut self, vx_mps: f64, r_m2ps2: f64) {
        self.vx_mps = vx_mps;
        self.cov[0] = [r_m2ps2, 0.0];
        self.cov[1][0] = 0.0;
    }
}

/// What one step offers the learner: the measured acceleration and the wheels.
pub(super) struct Learner {
    /// r vy + ax, m/s^2 (ax as measured, the offset not taken off)
    pub accel_mps2: f64,
    pub yaw_rate_radps: f64,
    /// the filter's vx, m/s (below `vx_min_mps` nothing is learned)
    pub vx_est_mps: f64,
    /// the largest linear slip the selected wheels' torques ask for
    /// (`wheel_speed::torque_slip`)
    pub torque_slip: f64,
}

impl Learner {
    /// Learn from this step: predict, then update while the selected wheels roll without
    /// torque (nearly) straight; otherwise the offset is held, and after
    /// `RESTART_AFTER_S` the learner restarts from the wheels. `free_vx_mps` gives the
    /// selected wheels' speed as they turn, by rolling kinematics
    /// (`wheel_speed::wheel_speed_vx_mps`), evaluated only when learned from: free wheels
    /// measure vx without the slip correction, whose force estimate carries the wheel-speed
    /// noise at low frequency, and without the weights the noisy forces move (on the
    /// bench's 3 % wheel-speed noise the weighted, corrected speed taught -0.65 m/s^2 of a
    /// zero offset in 0.45 s).
    pub(super) fn step(&self, p: &Params, offset: &mut AxOffset, h_s: f64, free_vx_mps: impl FnOnce() -> f64) {
        if p.ax_offset_init_std_mps2 <= 0.0 {
            return;
        }
        offset.predict(p, self.accel_mps2, h_s);
        let measures = self.torque_slip <= LEARN_TORQUE_SLIP
            && self.vx_est_mps >= p.vx_min_mps
            && self.yaw_rate_radps.abs() <= LEARN_YAW_RATE_RADPS;
        if !measures {
            offset.unmeasured_s = (offset.unmeasured_s + h_s).min(f64::MAX);
            return;
        }
        let (vx_mps, r) = (free_vx_mps(), WHEEL_VX_DENSITY_M2S / h_s);
        if offset.unmeasured_s > RESTART_AFTER_S || !offset.update(vx_mps, r) {
            offset.restart(vx_mps, r);
        }
        offset.unmeasured_s = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn learner(vx_mps: f64, accel_mps2: f64) -> Learner {
        Learner {
            accel_mps2,
            yaw_rate_radps: 0.0,
            vx_est_mps: vx_mps,
            torque_slip: 0.0,
        }
    }

    /// `steps` steps of `h_s` from a seeded learner, or from `from`, the wheels at the
    /// learner's `vx_est_mps`.
    fn learned(p: &Params, l: &Learner, steps: usize, h_s: f64, from: Option<AxOffset>) -> AxOffset {
        let mut b = from.unwrap_or_else(|| AxOffset::seeded(p));
        for _ in 0..steps {
            l.step(p, &mut b, h_s, || l.vx_est_mps);
        }
        b
    }

    /// At constant speed an accelerometer reading 0.78 m/s^2 (an 8 % grade) is an offset:
    /// learned to within its doubt in 1 s, and the doubt below 0.15 m/s^2.
    #[test]
    fn a_grade_is_learned_within_a_second_and_its_doubt_covers_the_error() {
        let p = Params::default();
        let b = learned(&p, &learner(25.0, 0.78), 1000, 1e-3, None);
        let (err, std) = (b.offset_mps2 - 0.78, b.std_mps2());
        assert!(err.abs() < 3.0 * std && std < 0.15, "error {err}, std {std}");
    }

    /// Without free wheels the offset is held and its doubt grows to no more than the
    /// prior; a wheel whose torque asks for 0.1 % of slip (a brake just applied) teaches
    /// nothing, nor does a turn.
    #[test]
    fn the_offset_is_held_without_free_wheels() {
        let p = Params::default();
        let before = learned(&p, &learner(25.0, 0.5), 1000, 1e-3, None);
        let mut braked = learner(25.0, 3.0);
        braked.torque_slip = 0.001;
        let b = learned(&p, &braked, 300_000, 1e-2, Some(before));
        assert_eq!(b.offset_mps2, before.offset_mps2);
        assert!(
            (b.std_mps2() - p.ax_offset_init_std_mps2).abs() < 1e-12,
            "{}",
            b.std_mps2()
        );
        let mut turning = learner(25.0, 0.5);
        turning.yaw_rate_radps = 0.2;
        assert_eq!(learned(&p, &turning, 1000, 1e-3, None).offset_mps2, 0.0);
    }

    /// Off (a prior of 0) nothing moves.
    #[test]
    fn a_zero_prior_learns_nothing() {
        let p = Params {
            ax_offset_init_std_mps2: 0.0,
            ..Params::default()
        };
        assert_eq!(learned(&p, &learner(25.0, 0.5), 1000, 1e-3, None), AxOffset::seeded(&p));
    }
}
