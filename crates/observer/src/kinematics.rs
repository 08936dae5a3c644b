//! Wheel positions, slip angles (eq 5-6) and wheel-speed velocities (eq 31, corrected).

use crate::params::Params;

/// Wheel positions in the body frame (x forward, y left), fl, fr, rl, rr.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    pub x_m: [f64; 4],
    pub y_m: [f64; 4],
}

impl Geometry {
    pub fn new(p: &Params) -> Self {
        Geometry {
            x_m: [p.lf_m, p.lf_m, -p.lr_m, -p.lr_m],
            y_m: [p.bf_m / 2.0, -p.bf_m / 2.0, p.br_m / 2.0, -p.br_m / 2.0],
        }
    }
}

/// A slip angle and its partial derivatives with respect to the body velocities.
#[derive(Clone, Copy, Debug, Default)]
pub struct SlipAngle {
    pub alpha_rad: f64,
    pub dalpha_dvx: f64,
    pub dalpha_dvy: f64,
}

/// Eq 6: alpha_i = delta_i - atan((vy + x_i r) / (vx - y_i r)). The wheel's forward speed is
/// floored at `vx_floor_mps` so a vanishing speed never produces a singular angle (the
/// updates that use it are frozen there anyway, see `vx_min_mps`).
pub fn slip_angle(
    geo: &Geometry,
    i: usize,
    vx_mps: f64,
    vy_mps: f64,
    r_radps: f64,
    delta_rad: f64,
    vx_floor_mps: f64,
) -> SlipAngle {
    let num = vy_mps + geo.x_m[i] * r_radps;
    let raw_den = vx_mps - geo.y_m[i] * r_radps;
    let floored = raw_den < vx_floor_mps;
    let den = raw_den.max(vx_floor_mps);
    let n2 = num * num + den * den;
    SlipAngle {
        alpha_rad: delta_rad - (num / den).atan(),
        dalpha_dvx: if floored { 0.0 } else { num / n2 },
        dalpha_dvy: -den / n2,
    }
}

/// Eq 31 corrected: v_iw = omega_i Reff cos(delta_i) + y_i r (the print multiplies omega by r).
pub fn wheel_speed_vx_paper_mps(
    geo: &Geometry,
    p: &Params,
    i: usize,
    omega_radps: f64,
    r_radps: f64,
    delta_rad: f64,
) -> f64 {
    omega_radps * p.reff_m * delta_rad.cos() + geo.y_m[i] * r_radps
}

/// Exact rolling kinematics used by the extended mode: a free-rolling wheel turns with the
/// hub speed along its heading, omega Reff = (vx - y r) cos d + (vy + x r) sin d. Solving for
/// vx removes the cos^2 d bias eq 31 has on steered wheels (about 0.06 m/s at 80 km/h and
/// 3 deg). cos d is floored for absurd steering angles.
pub fn wheel_speed_vx_exact_mps(
    geo: &Geometry,
    p: &Params,
    i: usize,
    omega_radps: f64,
    r_radps: f64,
    delta_rad: f64,
    vy_mps: f64,
) -> f64 {
    let c = delta_rad.cos().max(0.1);
    (omega_radps * p.reff_m - (vy_mps + geo.x_m[i] * r_radps) * delta_rad.sin()) / c + geo.y_m[i] * r_radps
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
            let s = slip_angle(&geo, i, vx, vy, r, delta, 1.0);
            assert!(s.alpha_rad > 0.0, "wheel {i} must push left in a left turn");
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
            let u = (vx - geo.y_m[i] * r) * delta.cos() + (vy + geo.x_m[i] * r) * delta.sin();
            let omega = u / p.reff_m;
            let exact = wheel_speed_vx_exact_mps(&geo, &p, i, omega, r, delta, vy);
            assert!((exact - vx).abs() < 1e-9, "wheel {i}: {exact} vs {vx}");
            let paper = wheel_speed_vx_paper_mps(&geo, &p, i, omega, r, delta);
            if i >= 2 {
                assert!((paper - vx).abs() < 1e-9, "unsteered wheel {i} exact in eq 31");
            } else {
                // eq 31 ignores the hub's lateral speed: a small cos^2 bias on steered wheels
                assert!((paper - vx).abs() < 0.1, "wheel {i}: {paper} vs {vx}");
            }
        }
    }
}
