//! The observer's own input conditioning, before anything reads the inertial signals:
//! a low-pass on ax, ay and the yaw rate against the body's vibration, and the gravity
//! that the body's roll and pitch put into a body-mounted accelerometer taken back out
//! (`docs/design/observer.md`, "Input conditioning"). Both are off by default, and off
//! the inputs pass bit for bit.
//!
//! Low-pass: the second-order Butterworth of `filters.rs` on each signal, so the physical
//! bound mu >= |a|/g is taken of the filtered vector (filter before the norm: the norm of a
//! noisy vector is biased upwards by the noise, the filtered vector's is not).
//!
//! Level body: with a roll gradient k_r (rad per g of lateral acceleration) the body rolls
//! by phi = k_r ay/g, and the accelerometer reads `ay_m = ay cos(phi) + g sin(phi)`;
//! likewise `ax_m = ax cos(theta) - g sin(theta)` with `theta = -k_p ax/g` (nose down under
//! braking). The quasi-static angle is taken from the reading (`phi = k_r ay_m / (g (1 +
//! k_r))`, exact to first order) and the reading solved for the acceleration.

use crate::filters::{SecondOrderCoeffs, SecondOrderLowPass};
use crate::inputs::Inputs;

/// What the user declares of the car's inertial sensors.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ConditioningParams {
    /// Cut-off of the low-pass on ax, ay and the yaw rate, Hz (0: none). Below the
    /// vibration band and above the vehicle's motion: a raw body IMU's vibration is at
    /// 70-100 Hz, the car's yaw and roll modes at 1-2 Hz.
    pub cutoff_hz: f64,
    /// Body roll angle per g of lateral acceleration (passenger cars 3-6 deg/g).
    pub roll_gradient_rad_per_g: f64,
    /// Body pitch angle (nose down) per g of braking.
    pub pitch_gradient_rad_per_g: f64,
}

impl ConditioningParams {
    fn filters(&self) -> bool {
        self.cutoff_hz > 0.0
    }

    fn levels(&self) -> bool {
        self.roll_gradient_rad_per_g != 0.0 || self.pitch_gradient_rad_per_g != 0.0
    }
}

/// The low-pass filters' state.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct InputConditioning {
    pub(crate) ax: SecondOrderLowPass,
    pub(crate) ay: SecondOrderLowPass,
    pub(crate) yaw_rate: SecondOrderLowPass,
}

impl InputConditioning {
    /// At rest on `inp`: the first conditioned sample is the input itself.
    pub fn settled(inp: &Inputs) -> Self {
        InputConditioning {
            ax: SecondOrderLowPass::settled(inp.ax_mps2),
            ay: SecondOrderLowPass::settled(inp.ay_mps2),
            yaw_rate: SecondOrderLowPass::settled(inp.yaw_rate_radps),
        }
    }

    /// `inp` conditioned, the filters advanced by `dt_s`.
    pub fn condition(&mut self, p: &ConditioningParams, g_mps2: f64, inp: &Inputs, dt_s: f64) -> Inputs {
        let mut out = *inp;
        if p.filters() {
            let c = SecondOrderCoeffs::new(2.0 * std::f64::consts::PI * p.cutoff_hz, dt_s);
            self.ax.step_with(inp.ax_mps2, &c);
            self.ay.step_with(inp.ay_mps2, &c);
            self.yaw_rate.step_with(inp.yaw_rate_radps, &c);
            out.ax_mps2 = self.ax.y;
            out.ay_mps2 = self.ay.y;
            out.yaw_rate_radps = self.yaw_rate.y;
        }
        if p.levels() {
            out = level_body(p, g_mps2, &out);
        }
        out
    }
}

/// The accelerations of the body levelled with the road: the gravity its roll and pitch
/// put into the readings taken out (module docs).
pub fn level_body(p: &ConditioningParams, g_mps2: f64, inp: &Inputs) -> Inputs {
    let (kr, kp) = (p.roll_gradient_rad_per_g, p.pitch_gradient_rad_per_g);
    let roll_rad = kr * inp.ay_mps2 / (g_mps2 * (1.0 + kr));
    let pitch_rad = -kp * inp.ax_mps2 / (g_mps2 * (1.0 + kp));
    Inputs {
        ax_mps2: (inp.ax_mps2 + g_mps2 * elementary::sin(pitch_rad)) / elementary::cos(pitch_rad),
        ay_mps2: (inp.ay_mps2 - g_mps2 * elementary::sin(roll_rad)) / elementary::cos(roll_rad),
        ..*inp
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    /// What a body rolled and pitched quasi-statically reads of (ax, ay).
    fn tilted_reading(ax: f64, ay: f64, kr: f64, kp: f64) -> (f64, f64) {
        let roll = kr * ay / G;
        let pitch = -kp * ax / G;
        let (sr, cr) = elementary::sin_cos(roll);
        let (sp, cp) = elementary::sin_cos(pitch);
        (ax * cp - G * sp, ax * sp * sr + ay * cr + G * cp * sr)
    }

    #[test]
    fn levelling_takes_the_roll_and_pitch_back_out() {
        let p = ConditioningParams {
            roll_gradient_rad_per_g: 4f64.to_radians(),
            pitch_gradient_rad_per_g: 2f64.to_radians(),
            ..ConditioningParams::default()
        };
        for (ax, ay) in [(0.0, 3.0), (-5.0, 0.0), (-3.0, 6.0), (2.0, -8.0)] {
            let (ax_m, ay_m) = tilted_reading(ax, ay, p.roll_gradient_rad_per_g, p.pitch_gradient_rad_per_g);
            let level = level_body(
                &p,
                G,
                &Inputs {
                    ax_mps2: ax_m,
                    ay_mps2: ay_m,
                    ..Inputs::default()
                },
            );
            // 7 % of ay read too much before; a few thousandths of a m/s^2 left
            assert!(
                (level.ay_mps2 - ay).abs() < 0.005 * (1.0 + ay.abs()),
                "{ay}: {}",
                level.ay_mps2
            );
            assert!(
                (level.ax_mps2 - ax).abs() < 0.005 * (1.0 + ax.abs()),
                "{ax}: {}",
                level.ax_mps2
            );
        }
    }

    #[test]
    fn off_it_passes_the_inputs_bit_for_bit() {
        let inp = Inputs {
            ax_mps2: -0.0,
            ay_mps2: 3.3,
            yaw_rate_radps: 0.2,
            ..Inputs::default()
        };
        let mut c = InputConditioning::settled(&inp);
        let out = c.condition(&ConditioningParams::default(), G, &inp, 1e-3);
        assert_eq!(out, inp);
        assert!(out.ax_mps2.is_sign_negative());
    }

    #[test]
    fn the_low_pass_removes_vibration_and_keeps_the_motion() {
        let p = ConditioningParams {
            cutoff_hz: 10.0,
            ..ConditioningParams::default()
        };
        let h = 1e-3;
        let at = |t: f64| Inputs {
            // a 1 Hz manoeuvre under 4 m/s^2 of 85 Hz vibration
            ay_mps2: 3.0 * elementary::sin(std::f64::consts::TAU * t)
                + 4.0 * elementary::sin(std::f64::consts::TAU * 85.0 * t),
            ..Inputs::default()
        };
        let mut c = InputConditioning::settled(&at(0.0));
        let mut worst: f64 = 0.0;
        for k in 1..3000 {
            let t = k as f64 * h;
            let out = c.condition(&p, G, &at(t), h);
            if t > 0.5 {
                // a 10 Hz filter delays a 1 Hz signal by about 23 ms
                let motion = 3.0 * elementary::sin(std::f64::consts::TAU * (t - 0.023));
                worst = worst.max((out.ay_mps2 - motion).abs());
            }
        }
        assert!(worst < 0.25, "{worst}");
    }
}
