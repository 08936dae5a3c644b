//! Steering: steering-wheel angle to road-wheel angles.
//!
//! `delta = swa / ratio`, limited to the rack end stop. With Ackermann fraction k the
//! inner wheel turns more, from `cot(d_outer) - cot(d_inner) = k b / L` written about the
//! mean angle: `tan d_inner,outer = tan d / (1 -+ k b/(2L) tan d)`. The rear wheels do not
//! steer.

use super::params::PlantParams;

/// Road-wheel angles `[fl, fr, rl, rr]` for a steering-wheel angle (positive = left).
pub fn wheel_angles(p: &PlantParams, steering_wheel_angle_rad: f64) -> [f64; 4] {
    let d =
        (steering_wheel_angle_rad / p.steering_ratio).clamp(-p.max_road_wheel_angle_rad, p.max_road_wheel_angle_rad);
    if p.ackermann_fraction == 0.0 {
        return [d, d, 0.0, 0.0];
    }
    let t = elementary::tan(d);
    let k = p.ackermann_fraction * p.track_f_m / (2.0 * p.wheelbase_m());
    // validate() keeps k |t| < 0.9, so neither denominator vanishes.
    let left = elementary::atan(t / (1.0 - k * t));
    let right = elementary::atan(t / (1.0 + k * t));
    [left, right, 0.0, 0.0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratio_and_end_stop() {
        let p = PlantParams::default();
        let d = wheel_angles(&p, 80f64.to_radians());
        assert!((d[0] - 5f64.to_radians()).abs() < 1e-12 && d[0] == d[1]);
        assert_eq!((d[2], d[3]), (0.0, 0.0));
        let d = wheel_angles(&p, -100.0);
        assert_eq!(d[0], -p.max_road_wheel_angle_rad);
    }

    #[test]
    fn ackermann_turns_the_inner_wheel_more() {
        let p = PlantParams {
            ackermann_fraction: 1.0,
            ..PlantParams::default()
        };
        let d = wheel_angles(&p, 3.0);
        assert!(d[0] > d[1] && d[1] > 0.0, "{d:?}");
        let l = p.wheelbase_m();
        let gap = 1.0 / elementary::tan(d[1]) - 1.0 / elementary::tan(d[0]);
        assert!((gap - p.track_f_m / l).abs() < 1e-9, "{gap}");
        let d = wheel_angles(&p, -3.0);
        assert!(d[1] < d[0] && d[0] < 0.0);
    }
}
