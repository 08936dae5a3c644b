//! Wheel positions, slip angles (eq 5-6) and wheel-speed velocities (eq 31, corrected).

use crate::grip::FrictionLoad;
use crate::params::Params;
use crate::stiffness::CorneringStiffness;
use crate::tire::TAN_ALPHA_LIMIT;

/// The length of the vector (a, b). `f64::hypot` guards against overflow and underflow of
/// the squares with a scaled algorithm that costs about 75 instructions a call in glibc, and
/// the observer calls it about 26 times a step (forces of 10^4 N, accelerations of 10 m/s^2
/// and slips below 1, whose squares are far from both ends of f64): the plain form costs 5.
#[inline]
pub fn magnitude(a: f64, b: f64) -> f64 {
    (a * a + b * b).sqrt()
}

/// Wheel positions in the body frame (x forward, y left), fl, fr, rl, rr.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    pub x_m: [f64; 4],
    pub y_m: [f64; 4],
    pub lf_m: f64,
    pub lr_m: f64,
    /// cornering stiffness of each tire at its load
    pub stiffness: CorneringStiffness,
    /// peak friction of each tire at its load
    pub grip: FrictionLoad,
    /// reciprocals the inner loop multiplies by instead of dividing
    pub inv_wheelbase_1pm: f64,
    pub inv_g_s2pm: f64,
    pub inv_velocity_wheels: f64,
}

impl Geometry {
    pub fn new(p: &Params) -> Self {
        let selected = p.velocity_wheels.iter().filter(|&&w| w).count().max(1);
        Geometry {
            x_m: [p.lf_m, p.lf_m, -p.lr_m, -p.lr_m],
            y_m: [p.bf_m / 2.0, -p.bf_m / 2.0, p.br_m / 2.0, -p.br_m / 2.0],
            lf_m: p.lf_m,
            lr_m: p.lr_m,
            stiffness: CorneringStiffness::new(p),
            grip: FrictionLoad::new(p),
            inv_wheelbase_1pm: 1.0 / (p.lf_m + p.lr_m),
            inv_g_s2pm: 1.0 / p.g_mps2,
            inv_velocity_wheels: 1.0 / selected as f64,
        }
    }
}

/// Steering angles are clamped to this magnitude for the models: beyond it the geometry
/// (tan, 1/cos) degenerates, and no road wheel steers that far.
pub const STEER_LIMIT_RAD: f64 = 1.4;

/// sin, cos and tan of the (clamped) steering angles: constant while the inputs are held,
/// so computed once per `step`, not per sub-step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Steering {
    pub sin: [f64; 4],
    pub cos: [f64; 4],
    pub tan: [f64; 4],
    pub inv_cos: [f64; 4],
}

impl Steering {
    pub fn new(delta_rad: &[f64; 4]) -> Self {
        let mut s = Steering::default();
        for i in 0..4 {
            let d = delta_rad[i].clamp(-STEER_LIMIT_RAD, STEER_LIMIT_RAD);
            let (sn, cs) = elementary::sin_cos(d);
            s.sin[i] = sn;
            s.cos[i] = cs;
            s.tan[i] = sn / cs;
            s.inv_cos[i] = 1.0 / cs;
        }
        s
    }
}

/// The tangent of a slip angle and the slip angle's partial derivatives with respect to the
/// body velocities (the tire model needs only tan alpha, which avoids atan and tan).
#[derive(Clone, Copy, Debug, Default)]
pub struct SlipAngle {
    pub tan_alpha: f64,
    pub dalpha_dvx: f64,
    pub dalpha_dvy: f64,
}

/// Eq 6: alpha_i = delta_i - atan((vy + x_i r) / (vx - y_i r)), returned as
/// tan alpha = (tan d - t) / (1 + t tan d) with t = (vy + x_i r)/(vx - y_i r). The wheel's
/// forward speed is floored at `vx_floor_mps` so a vanishing speed never produces a singular
/// angle (the updates that use it are frozen there anyway, see `vx_min_mps`).
pub fn slip_angle(
    geo: &Geometry,
    i: usize,
    vx_mps: f64,
    vy_mps: f64,
    r_radps: f64,
    steer: &Steering,
    vx_floor_mps: f64,
) -> SlipAngle {
    let num = vy_mps + geo.x_m[i] * r_radps;
    let raw_den = vx_mps - geo.y_m[i] * r_radps;
    let floored = raw_den < vx_floor_mps;
    let den = raw_den.max(vx_floor_mps);
    let inv_n2 = 1.0 / (num * num + den * den);
    let td = steer.tan[i];
    // tan(d - atan(num/den)) = (td den - num)/(den + num td): one division, and den > 0
    let (top, bottom) = (td * den - num, den + num * td);
    // bottom <= 0 means |alpha| >= 90 deg: saturate with the sign of delta - atan(t)
    let tan_alpha = if bottom * TAN_ALPHA_LIMIT > top.abs() {
        top / bottom
    } else {
        TAN_ALPHA_LIMIT * top.signum()
    };
    SlipAngle {
        tan_alpha,
        dalpha_dvx: if floored { 0.0 } else { num * inv_n2 },
        dalpha_dvy: -den * inv_n2,
    }
}

/// Eq 31 corrected: v_iw = omega_i Reff cos(delta_i) + y_i r (the print multiplies omega by r).
pub fn wheel_speed_vx_paper_mps(
    geo: &Geometry,
    p: &Params,
    i: usize,
    omega_radps: f64,
    r_radps: f64,
    steer: &Steering,
) -> f64 {
    omega_radps * p.reff_m * steer.cos[i] + geo.y_m[i] * r_radps
}

/// Exact rolling kinematics used by the extended mode: a free-rolling wheel turns with the
/// hub speed along its heading, omega Reff = (vx - y r) cos d + (vy + x r) sin d. Solving for
/// vx removes the cos^2 d bias eq 31 has on steered wheels (about 0.06 m/s at 80 km/h and
/// 3 deg).
pub fn wheel_speed_vx_exact_mps(
    geo: &Geometry,
    p: &Params,
    i: usize,
    omega_radps: f64,
    r_radps: f64,
    steer: &Steering,
    vy_mps: f64,
) -> f64 {
    (omega_radps * p.reff_m - (vy_mps + geo.x_m[i] * r_radps) * steer.sin[i]) / steer.cos[i] + geo.y_m[i] * r_radps
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slip_angle_signs_in_a_left_turn() {
        let p = Params::default();
        let geo = Geometry::new(&p);
        // left turn: r > 0, steer left, body slides to the right at the rear
        let (vx, vy, r, d) = (22.0, -0.3, 0.2, 0.05);
        for i in 0..4 {
            let delta = if i < 2 { d } else { 0.0 };
            let s = slip_angle(&geo, i, vx, vy, r, &Steering::new(&[delta; 4]), 1.0);
            assert!(s.tan_alpha > 0.0, "wheel {i} must push left in a left turn");
            let alpha = delta - elementary::atan((vy + geo.x_m[i] * r) / (vx - geo.y_m[i] * r));
            assert!((s.tan_alpha - elementary::tan(alpha)).abs() < 1e-12);
            assert!(s.dalpha_dvy < 0.0, "Lemma 1: alpha falls as vy rises");
        }
    }

    #[test]
    fn wheel_speed_velocity_equals_vx_on_rolling_wheels_in_a_turn() {
        let p = Params::default();
        let geo = Geometry::new(&p);
        let (vx, vy, r) = (22.0, -0.4, 0.25);
        for i in 0..4 {
            let delta: f64 = if i < 2 { 0.06 } else { 0.0 };
            // hub speed along the wheel heading of a free-rolling wheel
            let u = (vx - geo.y_m[i] * r) * elementary::cos(delta) + (vy + geo.x_m[i] * r) * elementary::sin(delta);
            let omega = u / p.reff_m;
            let steer = Steering::new(&[delta; 4]);
            let exact = wheel_speed_vx_exact_mps(&geo, &p, i, omega, r, &steer, vy);
            assert!((exact - vx).abs() < 1e-9, "wheel {i}: {exact} vs {vx}");
            let paper = wheel_speed_vx_paper_mps(&geo, &p, i, omega, r, &steer);
            if i >= 2 {
                assert!((paper - vx).abs() < 1e-9, "unsteered wheel {i} exact in eq 31");
            } else {
                // eq 31 ignores the hub's lateral speed: a small cos^2 bias on steered wheels
                assert!((paper - vx).abs() < 0.1, "wheel {i}: {paper} vs {vx}");
            }
        }
    }
}
