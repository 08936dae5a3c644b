//! Tire forces: Pacejka's Magic Formula with load dependence, road-mu scaling and
//! combined slip.
//!
//! Source: H. B. Pacejka, *Tire and Vehicle Dynamics*, 3rd ed., Butterworth-Heinemann 2012,
//! ch. 4 (the Magic Formula `y = D sin(C atan(B x - E (B x - atan(B x))))`, its load and
//! friction scaling, and combined slip) and ch. 7 (relaxation length, used in
//! [`super::vehicle`]).
//!
//! Pure slip, per direction:
//! * peak `D = mu_road (1 + p_D dfz) Fz`, `dfz = (Fz - Fz0) / Fz0` (load-degressive friction,
//!   scaled by the road mu the way Pacejka's lambda_mu scales it);
//! * slope at zero slip `K = B C D`: lateral `Ky = Cy sin(2 atan(Fz / (p_Ky2 Fz0))) /
//!   sin(2 atan(1 / p_Ky2))` (Pacejka's load law, normalized so that `Ky(Fz0) = Cy`),
//!   longitudinal `Kx = c_x Fz`. K does not depend on mu: like the observer's tire, only
//!   the saturation scales with mu. Hence `B = K / (C D)`.
//!
//! Combined slip: the slips are normalized by their pure-slip peak slips
//! (`kappa_n = kappa / kappa_peak`, `alpha_n = alpha / alpha_peak`), the resultant
//! `s = |(kappa_n, alpha_n)|` enters both pure-slip curves and each force takes its share
//! `kappa_n / s` or `alpha_n / s` (the normalized-slip form of the similarity method of
//! Pacejka ch. 4). It keeps the force inside the friction ellipse `(Fx/Dx)^2 + (Fy/Dy)^2 <= 1`
//! and adapts to the peak slips of any tire, which matters here: the soft default
//! cornering stiffness puts the lateral peak near 28 deg, where weighting functions fitted
//! to ordinary tires would be far off.

/// Magic Formula coefficients of one axle's tires that do not change while driving.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TireParams {
    /// Reference (static) wheel load Fz0.
    pub nominal_load_n: f64,
    /// Cornering stiffness at Fz0.
    pub cornering_stiffness_n_per_rad: f64,
    /// p_Ky2 of the cornering-stiffness load law.
    pub stiffness_peak_load_factor: f64,
    /// Kx / Fz.
    pub slip_stiffness_per_load: f64,
    /// C, E longitudinal.
    pub shape_x: f64,
    pub curvature_x: f64,
    /// C, E lateral.
    pub shape_y: f64,
    pub curvature_y: f64,
    /// p_D (same for both directions).
    pub friction_load_sensitivity: f64,
    /// Argument `B x` at which the longitudinal curve peaks (depends on C, E only).
    pub peak_arg_x: f64,
    /// Argument `B alpha` at which the lateral curve peaks.
    pub peak_arg_y: f64,
}

/// Forces of one tire in its wheel frame (x along the wheel heading, y to its left).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TireForces {
    pub fx_n: f64,
    pub fy_n: f64,
}

impl TireParams {
    /// Builds the coefficients and pre-computes the peak arguments.
    pub fn new(nominal_load_n: f64, cornering_stiffness_n_per_rad: f64, p: &super::params::PlantParams) -> TireParams {
        TireParams {
            nominal_load_n,
            cornering_stiffness_n_per_rad,
            stiffness_peak_load_factor: p.cornering_stiffness_peak_load_factor,
            slip_stiffness_per_load: p.slip_stiffness_per_load,
            shape_x: p.mf_shape_x,
            curvature_x: p.mf_curvature_x,
            shape_y: p.mf_shape_y,
            curvature_y: p.mf_curvature_y,
            friction_load_sensitivity: p.friction_load_sensitivity,
            peak_arg_x: peak_argument(p.mf_shape_x, p.mf_curvature_x),
            peak_arg_y: peak_argument(p.mf_shape_y, p.mf_curvature_y),
        }
    }

    /// Cornering stiffness dFy/dalpha at zero slip for the load `fz_n`.
    pub fn cornering_stiffness(&self, fz_n: f64) -> f64 {
        // sin(2 atan(u)) = 2u / (1 + u^2): the same law without transcendental calls.
        let c = self.stiffness_peak_load_factor;
        let shape = |z: f64| {
            let u = z / c;
            2.0 * u / (1.0 + u * u)
        };
        self.cornering_stiffness_n_per_rad * shape(fz_n / self.nominal_load_n) / shape(1.0)
    }

    /// Longitudinal slip stiffness dFx/dkappa at zero slip for the load `fz_n`.
    pub fn slip_stiffness(&self, fz_n: f64) -> f64 {
        self.slip_stiffness_per_load * fz_n
    }

    /// Slip ratio at which the pure longitudinal force peaks, at the static load on a road
    /// of `mu_road`: `B kappa` = the peak argument with `B = Kx / (C D)`, so it grows with
    /// mu (Kx does not depend on mu).
    pub fn peak_slip_ratio(&self, mu_road: f64) -> f64 {
        let fz0 = self.nominal_load_n;
        self.peak_arg_x * self.shape_x * self.peak_mu(fz0, mu_road) * fz0 / self.slip_stiffness(fz0)
    }

    /// Peak friction coefficient of the tire at load `fz_n` on a road of `mu_road`.
    pub fn peak_mu(&self, fz_n: f64, mu_road: f64) -> f64 {
        let dfz = (fz_n - self.nominal_load_n) / self.nominal_load_n;
        // Floor the load factor: a heavily overloaded tire keeps a little grip instead of
        // a negative one (dfz is at most about 1 with a 1 m track, so this rarely acts).
        mu_road * (1.0 + self.friction_load_sensitivity * dfz).max(0.1)
    }

    /// Tire forces for slip ratio `kappa` (positive when driving), slip angle `alpha_rad`
    /// (positive gives a positive, leftward Fy), load `fz_n` (>= 0) and road `mu_road`.
    pub fn forces(&self, kappa: f64, alpha_rad: f64, fz_n: f64, mu_road: f64) -> TireForces {
        let fz = fz_n.max(0.0);
        let mu = self.peak_mu(fz, mu_road);
        let d_x = mu * fz;
        let d_y = mu * fz;
        // B = K / (C D); the floor on D only matters for a lifted wheel or mu = 0, where
        // the force is D times a bounded number, i.e. zero.
        let b_x = self.slip_stiffness(fz) / (self.shape_x * d_x.max(1e-9));
        let b_y = self.cornering_stiffness(fz) / (self.shape_y * d_y.max(1e-9));
        // Normalized slips: 1 at the pure-slip peak.
        let kn = kappa * b_x / self.peak_arg_x;
        let an = alpha_rad * b_y / self.peak_arg_y;
        // Not hypot(): both are far below the overflow range (|kn|, |an| < 1e20 even for a
        // lifted wheel, where D is floored), and sqrt is one instruction.
        let s = (kn * kn + an * an).sqrt();
        let fx = d_x * mf_ratio(self.shape_x, self.curvature_x, s * self.peak_arg_x) * self.peak_arg_x * kn;
        let fy = d_y * mf_ratio(self.shape_y, self.curvature_y, s * self.peak_arg_y) * self.peak_arg_y * an;
        TireForces { fx_n: fx, fy_n: fy }
    }
}

/// `sin(C atan(x - E (x - atan x)))`, the normalized Magic Formula (D = 1, B = 1).
pub fn magic_formula(c: f64, e: f64, x: f64) -> f64 {
    // E = 0 (the default longitudinal curve) needs no inner atan: the same value, one
    // libm call fewer per tire and right-hand side.
    let y = if e == 0.0 { x } else { x - e * (x - elementary::atan(x)) };
    elementary::sin(c * elementary::atan(y))
}

/// `magic_formula(x) / x` for `x >= 0`, continued by its limit C at 0, so that the
/// combined-slip split `F = D mf(s x_p) kn / s` stays smooth through zero slip.
fn mf_ratio(c: f64, e: f64, x: f64) -> f64 {
    if x < 1e-6 {
        // Series: sin(C atan(x)) = C x + O(x^3); the E term enters at O(x^3) too.
        c
    } else {
        magic_formula(c, e, x) / x
    }
}

/// The argument x at which `magic_formula(c, e, x)` peaks: `C atan(y) = pi/2` with
/// `y = (1 - E) x + E atan x`, which is strictly increasing in x for E < 1, so Newton
/// from `x = y` converges to the unique root.
pub fn peak_argument(c: f64, e: f64) -> f64 {
    let y = elementary::tan(std::f64::consts::FRAC_PI_2 / c);
    let mut x = y;
    for _ in 0..60 {
        let f = (1.0 - e) * x + e * elementary::atan(x) - y;
        let df = (1.0 - e) + e / (1.0 + x * x);
        let step = f / df;
        x -= step;
        if x <= 0.0 {
            x = 1e-3;
        }
        if step.abs() < 1e-14 * x.max(1.0) {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::super::params::PlantParams;
    use super::*;

    fn front() -> TireParams {
        let p = PlantParams::default();
        TireParams::new(p.static_load_f_n(), p.cornering_stiffness_f_n_per_rad, &p)
    }

    #[test]
    fn peak_argument_is_the_maximum() {
        for (c, e) in [(1.3, -1.0), (1.65, 0.0), (1.5, 0.5), (1.2, -3.0)] {
            let xp = peak_argument(c, e);
            let yp = magic_formula(c, e, xp);
            assert!((yp - 1.0).abs() < 1e-12, "c {c} e {e}: {yp}");
            assert!(magic_formula(c, e, 0.9 * xp) < yp);
            assert!(magic_formula(c, e, 1.1 * xp) < yp);
        }
    }

    #[test]
    fn cornering_stiffness_at_static_load_is_cy_for_every_mu() {
        let t = front();
        let fz = t.nominal_load_n;
        for mu in [0.1, 0.3, 0.85, 1.2] {
            let da = 1e-6;
            let slope = (t.forces(0.0, da, fz, mu).fy_n - t.forces(0.0, -da, fz, mu).fy_n) / (2.0 * da);
            assert!((slope - 19350.0).abs() < 1.0, "mu {mu}: {slope}");
        }
    }

    #[test]
    fn slip_stiffness_at_zero_slip() {
        let t = front();
        let fz = t.nominal_load_n;
        let dk = 1e-7;
        let slope = (t.forces(dk, 0.0, fz, 0.85).fx_n - t.forces(-dk, 0.0, fz, 0.85).fx_n) / (2.0 * dk);
        assert!((slope / (18.0 * fz) - 1.0).abs() < 1e-4, "{slope}");
    }

    #[test]
    fn pure_slip_peak_is_mu_times_load() {
        let t = front();
        let fz = t.nominal_load_n;
        let mu = 0.85;
        let peak_y = (1..2000)
            .map(|i| t.forces(0.0, i as f64 * 1e-3, fz, mu).fy_n)
            .fold(0.0, f64::max);
        assert!((peak_y / (mu * fz) - 1.0).abs() < 1e-4, "{peak_y}");
        let peak_x = (1..2000)
            .map(|i| t.forces(i as f64 * 1e-3, 0.0, fz, mu).fx_n)
            .fold(0.0, f64::max);
        assert!((peak_x / (mu * fz) - 1.0).abs() < 1e-4, "{peak_x}");
    }

    #[test]
    fn combined_slip_stays_inside_the_friction_ellipse_and_keeps_signs() {
        let t = front();
        let fz = t.nominal_load_n;
        let mu = 0.85;
        for i in -20..=20 {
            for j in -20..=20 {
                let k = i as f64 * 0.05;
                let a = j as f64 * 0.05;
                let f = t.forces(k, a, fz, mu);
                let d = mu * fz;
                assert!((f.fx_n / d).powi(2) + (f.fy_n / d).powi(2) <= 1.0 + 1e-12);
                assert!(f.fx_n * k >= 0.0 && f.fy_n * a >= 0.0);
            }
        }
        // Longitudinal slip costs lateral force.
        let pure = t.forces(0.0, 0.1, fz, mu).fy_n;
        let comb = t.forces(0.1, 0.1, fz, mu).fy_n;
        assert!(comb < pure);
    }

    #[test]
    fn lifted_wheel_and_zero_mu_give_zero_finite_force() {
        let t = front();
        for (fz, mu) in [(0.0, 0.85), (4000.0, 0.0), (0.0, 0.0)] {
            let f = t.forces(0.3, 0.4, fz, mu);
            assert_eq!((f.fx_n, f.fy_n), (0.0, 0.0));
        }
    }

    #[test]
    fn cornering_stiffness_is_degressive_in_load() {
        let t = front();
        let fz0 = t.nominal_load_n;
        let k1 = t.cornering_stiffness(fz0);
        let k2 = t.cornering_stiffness(2.0 * fz0);
        assert!(k2 > k1 && k2 < 2.0 * k1);
    }
}
