//! Lateral tire model, eq 3-4 of docs/design/observer.md, with its partial derivatives.
//!
//! Eq 3 writes the force as `Fy = mu Fz g(q)` with `q = Cy tan(alpha) / (mu Fz)`: the slope
//! at zero slip is Cy for every mu, only the saturation scales with mu. Eq 4's cubic is one
//! choice of the normalized curve g; [`TireCurve::MagicFormula`] puts Pacejka's curve in the
//! same place, for a tire whose force peaks earlier and falls off beyond the peak.

const THIRD: f64 = 1.0 / 3.0;

/// |tan alpha| limit (alpha = 1.4 rad): keeps the tire model finite for nonsense estimates.
pub const TAN_ALPHA_LIMIT: f64 = 5.8;

/// The normalized lateral force curve g(q): odd, g'(0) = 1, peak value 1.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum TireCurve {
    /// Eq 4: the paper's cubic, saturated (flat at 1) from |q| = 3 on.
    #[default]
    Paper,
    /// Pacejka's Magic Formula (Tire and Vehicle Dynamics, 3rd ed. 2012, eq 4.49) with
    /// B = Cy / (C mu Fz), D = mu Fz: `g = sin(C atan(u))`, `u = q/C - E (q/C - atan(q/C))`.
    /// It peaks at 1 where `C atan(u) = pi/2` and falls to `sin(C pi/2)` in full sliding.
    /// Needs 1 <= C < 2 (a peak, and a positive sliding force) and E < 1 (u increasing).
    MagicFormula { shape_c: f64, curvature_e: f64 },
}

impl TireCurve {
    /// (g(q), dg/dq).
    pub fn eval(&self, q: f64) -> (f64, f64) {
        let (gq, dg, _) = self.eval_with_shape(q);
        (gq, dg)
    }

    /// (g(q), dg/dq, C dg/dC): the last is the curve's sensitivity to a relative change of
    /// its shape factor at fixed q, 0 for eq 4 (whose shape is fixed). With x = q/C and
    /// phi = C atan(u): C dg/dC = cos(phi) (phi + C^2 atan'(u) du/dC) = cos(phi) phi - q dg/dq.
    pub fn eval_with_shape(&self, q: f64) -> (f64, f64, f64) {
        match *self {
            TireCurve::Paper => (g(q), dg_dq(q), 0.0),
            TireCurve::MagicFormula { shape_c, curvature_e } => {
                let x = q / shape_c;
                let inv_1px2 = 1.0 / (1.0 + x * x);
                let u = x - curvature_e * (x - elementary::atan(x));
                let du_dq = (1.0 - curvature_e + curvature_e * inv_1px2) / shape_c;
                let phi = shape_c * elementary::atan(u);
                let (sin_phi, cos_phi) = elementary::sin_cos(phi);
                let dg = cos_phi * shape_c / (1.0 + u * u) * du_dq;
                (sin_phi, dg, cos_phi * phi - q * dg)
            }
        }
    }
}

/// |q| beyond which the tire is saturated (g(3) = 1).
pub const Q_SATURATION: f64 = 3.0;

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
    /// d Fy / d Cy = g'(q) tan(alpha): newtons per N/rad of cornering stiffness, i.e. rad
    pub dfy_dcy_rad: f64,
    /// d Fy / d Fz at fixed Cy = mu (g - q g'): how a load error moves the force
    pub dfy_dfz: f64,
    /// d Fy / d ln C: the force's sensitivity to a relative error of the curve's shape
    pub dfy_dshape_n: f64,
}

/// Eq 3-4 for a slip angle in radians (see `lateral_force_tan`).
pub fn lateral_force(alpha_rad: f64, fz_n: f64, mu: f64, cy_npr: f64, curve: &TireCurve) -> LateralForce {
    lateral_force_tan(elementary::tan(alpha_rad), fz_n, mu, cy_npr, curve)
}

/// Eq 3 with the normalized curve `curve`, from tan(alpha); for eq 4 with the sign the
/// paper drops in saturation. `fz_n` must be positive and `mu` > 0 (callers clamp both).
pub fn lateral_force_tan(tan_alpha: f64, fz_n: f64, mu: f64, cy_npr: f64, curve: &TireCurve) -> LateralForce {
    let tan_a = tan_alpha.clamp(-TAN_ALPHA_LIMIT, TAN_ALPHA_LIMIT);
    let cap_n = mu * fz_n;
    // the reciprocal does not depend on the slip angle, so it is off the critical path
    let inv_cap = 1.0 / cap_n;
    let q = cy_npr * tan_a * inv_cap;
    let (gq, dg, dg_dshape) = curve.eval_with_shape(q);
    let g_minus_qdg = gq - q * dg;
    LateralForce {
        fy_n: cap_n * gq,
        // d(mu Fz g(q))/d alpha = mu Fz g'(q) Cy sec^2 / (mu Fz)
        dfy_dalpha_npr: cy_npr * (1.0 + tan_a * tan_a) * dg,
        // dq/dmu = -q/mu, so d(mu Fz g)/dmu = Fz (g - q g'); Fz sign(alpha) in saturation
        dfy_dmu_n: fz_n * g_minus_qdg,
        // dq/dCy = q/Cy, so d(mu Fz g)/dCy = g'(q) tan(alpha)
        dfy_dcy_rad: tan_a * dg,
        // dq/dFz = -q/Fz: the same form as mu's
        dfy_dfz: mu * g_minus_qdg,
        dfy_dshape_n: cap_n * dg_dshape,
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

    /// Pacejka's typical lateral shape (and the plant's default).
    const MF: TireCurve = TireCurve::MagicFormula {
        shape_c: 1.3,
        curvature_e: -1.0,
    };

    #[test]
    fn derivatives_match_finite_differences() {
        let (fz, cy) = (4000.0, 19350.0);
        // the last two are far beyond the Magic Formula's peak (q = 5 and 9)
        for curve in [TireCurve::Paper, MF] {
            for &(alpha, mu) in &[
                (0.01, 0.85),
                (0.05, 0.85),
                (-0.04, 0.3),
                (0.03, 0.3),
                (0.3, 0.3),
                (-0.5, 0.3),
            ] {
                let f = |alpha: f64, mu: f64| lateral_force(alpha, fz, mu, cy, &curve);
                let h = 1e-7;
                let da = (f(alpha + h, mu).fy_n - f(alpha - h, mu).fy_n) / (2.0 * h);
                let dm = (f(alpha, mu + h).fy_n - f(alpha, mu - h).fy_n) / (2.0 * h);
                let at = f(alpha, mu);
                let hc = 1e-3;
                let dc = (lateral_force(alpha, fz, mu, cy + hc, &curve).fy_n
                    - lateral_force(alpha, fz, mu, cy - hc, &curve).fy_n)
                    / (2.0 * hc);
                let dz = (lateral_force(alpha, fz + 1e-3, mu, cy, &curve).fy_n
                    - lateral_force(alpha, fz - 1e-3, mu, cy, &curve).fy_n)
                    / 2e-3;
                assert!(
                    (dz - at.dfy_dfz).abs() < 1e-5,
                    "{curve:?} {alpha} {mu}: {dz} {}",
                    at.dfy_dfz
                );
                if let TireCurve::MagicFormula { shape_c, curvature_e } = curve {
                    let with_c = |c: f64| {
                        let curve = TireCurve::MagicFormula {
                            shape_c: c,
                            curvature_e,
                        };
                        lateral_force(alpha, fz, mu, cy, &curve).fy_n
                    };
                    let ds = (with_c(shape_c * (1.0 + 1e-6)) - with_c(shape_c * (1.0 - 1e-6))) / 2e-6;
                    assert!(
                        (ds - at.dfy_dshape_n).abs() < 1e-4 * ds.abs().max(1.0),
                        "{curve:?} {alpha} {mu}: {ds} {}",
                        at.dfy_dshape_n
                    );
                } else {
                    assert_eq!(at.dfy_dshape_n, 0.0, "eq 4 has no shape to be wrong");
                }
                assert!(
                    (dc - at.dfy_dcy_rad).abs() < 1e-3 * dc.abs().max(1e-3),
                    "{curve:?} {alpha} {mu}: {dc} {}",
                    at.dfy_dcy_rad
                );
                assert!(
                    (da - at.dfy_dalpha_npr).abs() < 1e-3 * da.abs().max(1.0),
                    "{curve:?} {alpha} {mu}"
                );
                assert!(
                    (dm - at.dfy_dmu_n).abs() < 1e-3 * dm.abs().max(1.0),
                    "{curve:?} {alpha} {mu}"
                );
            }
        }
    }

    #[test]
    fn every_curve_has_slope_cy_at_zero_slip_for_any_mu() {
        for curve in [TireCurve::Paper, MF] {
            for mu in [0.3, 0.85] {
                let f = lateral_force(0.0, 4000.0, mu, 19350.0, &curve);
                assert_eq!(f.fy_n, 0.0);
                assert!((f.dfy_dalpha_npr - 19350.0).abs() < 1e-9, "{curve:?}");
                assert_eq!(f.dfy_dmu_n, 0.0, "mu does not act in the linear region");
            }
        }
    }

    #[test]
    fn the_magic_formula_peaks_at_mu_fz_and_slides_below_it() {
        let (c, e) = (1.3, -1.0);
        // peak where C atan(u) = pi/2, i.e. u = tan(pi / (2C)); u(q) is increasing, so bisect
        let u_peak = elementary::tan(std::f64::consts::FRAC_PI_2 / c);
        let u = |q: f64| q / c - e * (q / c - elementary::atan(q / c));
        let (mut lo, mut hi) = (0.0, 20.0);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if u(mid) < u_peak { lo = mid } else { hi = mid }
        }
        let (g_peak, slope_peak) = MF.eval(lo);
        assert!((g_peak - 1.0).abs() < 1e-12 && slope_peak.abs() < 1e-9);
        // it peaks before eq 4 saturates (q = 3): this tire is "sharper" than the paper's
        assert!(lo > 2.0 && lo < Q_SATURATION, "peak at q = {lo}");
        let (g_slide, _) = MF.eval(1e9);
        assert!((g_slide - elementary::sin(c * std::f64::consts::FRAC_PI_2)).abs() < 1e-6);
        let (g_neg, slope_neg) = MF.eval(-lo);
        assert_eq!((g_neg, slope_neg), (-g_peak, slope_peak), "odd curve");
    }

    #[test]
    fn force_sign_follows_slip_angle_even_saturated() {
        assert!(lateral_force(0.02, 4000.0, 0.85, 19350.0, &TireCurve::Paper).fy_n > 0.0);
        assert!(lateral_force(-0.02, 4000.0, 0.85, 19350.0, &TireCurve::Paper).fy_n < 0.0);
        let sat = lateral_force(-0.5, 4000.0, 0.3, 19350.0, &TireCurve::Paper);
        assert_eq!(sat.fy_n, -0.3 * 4000.0);
        assert!(sat.dfy_dmu_n < 0.0, "right-turn sensitivity to mu is negative");
    }
}
