//! Lateral tire model, eq 3-4 of observer.md, with its partial derivatives.

const THIRD: f64 = 1.0 / 3.0;

/// |q| beyond which the tire is saturated (g(3) = 1).
pub const Q_SATURATION: f64 = 3.0;

use crate::kinematics::TAN_ALPHA_LIMIT;

/// Normalized force curve g(q) of eq 4 (odd, g(3) = 1, flat beyond).
pub fn g(q: f64) -> f64 {
    let a = q.abs();
    if a >= Q_SATURATION {
        q.signum()
    } else {
        // multiplications by 1/3 and 1/27: divisions by constants stall the model
        (a * (1.0 - a * THIRD + a * a * (THIRD * THIRD * THIRD))) * q.signum()
    }
}

/// dg/dq = (1 - |q|/3)^2, zero in saturation.
pub fn dg_dq(q: f64) -> f64 {
    let a = q.abs();
    if a >= Q_SATURATION {
        0.0
    } else {
        let s = 1.0 - a * THIRD;
        s * s
    }
}

/// One tire's lateral force and its sensitivities.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LateralForce {
    pub fy_n: f64,
    pub dfy_dalpha_npr: f64,
    pub dfy_dmu_n: f64,
}

/// Eq 3-4 for a slip angle in radians (see `lateral_force_tan`).
pub fn lateral_force(alpha_rad: f64, fz_n: f64, mu: f64, cy_npr: f64) -> LateralForce {
    lateral_force_tan(alpha_rad.tan(), fz_n, mu, cy_npr)
}

/// Eq 3-4 with the sign the paper drops in saturation, from tan(alpha). `fz_n` must be
/// positive and `mu` > 0 (callers clamp both).
pub fn lateral_force_tan(tan_alpha: f64, fz_n: f64, mu: f64, cy_npr: f64) -> LateralForce {
    let tan_a = tan_alpha.clamp(-TAN_ALPHA_LIMIT, TAN_ALPHA_LIMIT);
    let cap_n = mu * fz_n;
    // the reciprocal does not depend on the slip angle, so it is off the critical path
    let inv_cap = 1.0 / cap_n;
    let q = cy_npr * tan_a * inv_cap;
    if q.abs() > Q_SATURATION {
        LateralForce {
            fy_n: cap_n * tan_a.signum(),
            dfy_dalpha_npr: 0.0,
            dfy_dmu_n: fz_n * tan_a.signum(),
        }
    } else {
        let gq = g(q);
        let dg = dg_dq(q);
        let sec2 = 1.0 + tan_a * tan_a;
        LateralForce {
            fy_n: cap_n * gq,
            // d(mu Fz g(q))/d alpha = mu Fz g'(q) Cy sec^2 / (mu Fz)
            dfy_dalpha_npr: cy_npr * sec2 * dg,
            // dq/dmu = -q/mu, so d(mu Fz g)/dmu = Fz (g - q g')
            dfy_dmu_n: fz_n * (gq - q * dg),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g_is_continuous_and_monotone_at_saturation() {
        let eps = 1e-9;
        assert!((g(3.0 - eps) - 1.0).abs() < 1e-8);
        assert!((g(3.0 + eps) - 1.0).abs() < 1e-12);
        assert!((g(-3.0 + eps) + 1.0).abs() < 1e-8);
        let mut prev = g(-5.0);
        let mut q = -5.0;
        while q < 5.0 {
            q += 1e-3;
            let now = g(q);
            assert!(now >= prev - 1e-15, "g not monotone at q = {q}");
            prev = now;
        }
        assert!(dg_dq(3.0 - 1e-6) < 1e-12);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let (fz, cy) = (4000.0, 19350.0);
        for &(alpha, mu) in &[(0.01, 0.85), (0.05, 0.85), (-0.04, 0.3), (0.03, 0.3)] {
            let f = lateral_force(alpha, fz, mu, cy);
            let h = 1e-7;
            let da =
                (lateral_force(alpha + h, fz, mu, cy).fy_n - lateral_force(alpha - h, fz, mu, cy).fy_n) / (2.0 * h);
            let dm =
                (lateral_force(alpha, fz, mu + h, cy).fy_n - lateral_force(alpha, fz, mu - h, cy).fy_n) / (2.0 * h);
            assert!((da - f.dfy_dalpha_npr).abs() < 1e-3 * da.abs().max(1.0));
            assert!((dm - f.dfy_dmu_n).abs() < 1e-3 * dm.abs().max(1.0));
        }
    }

    #[test]
    fn force_sign_follows_slip_angle_even_saturated() {
        assert!(lateral_force(0.02, 4000.0, 0.85, 19350.0).fy_n > 0.0);
        assert!(lateral_force(-0.02, 4000.0, 0.85, 19350.0).fy_n < 0.0);
        let sat = lateral_force(-0.5, 4000.0, 0.3, 19350.0);
        assert_eq!(sat.fy_n, -0.3 * 4000.0);
        assert!(sat.dfy_dmu_n < 0.0, "right-turn sensitivity to mu is negative");
    }
}
