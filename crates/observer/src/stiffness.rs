//! The cornering stiffness of each tire at its load: real tires stiffen less than in
//! proportion to the load, so an axle whose load moves to its outer wheel in a turn loses
//! stiffness (about 8 % at 0.7 g for the bench car). Pacejka's law (Tire and Vehicle
//! Dynamics, 3rd ed., eq 4.E25 with p_Ky2): Cy(Fz) is proportional to sin(2 atan(Fz /
//! (p_Ky2 Fz0))), normalized here so that Cy(Fz0) is the axle's given Cy at its static
//! wheel load Fz0. sin(2 atan u) = 2u / (1 + u^2) needs no transcendental call.
//! `Params::cy_peak_load_factor` = 0 keeps Cy independent of the load (eq 3 as printed).

use crate::params::Params;

#[derive(Clone, Copy, Debug)]
pub struct CorneringStiffness {
    /// the given Cy per tire, fl fr rl rr, N/rad
    nominal_npr: [f64; 4],
    /// 1 / (p_Ky2 Fz0) per tire, 1/N; 0 when the law is off
    inv_peak_load: [f64; 4],
    /// Cy0 / shape(1 / p_Ky2): turns shape(u) into N/rad
    scale_npr: [f64; 4],
    /// (1 - u0^2) / (1 + u0^2) at the static load, u0 = 1 / p_Ky2 (`log_slope_per_peak_factor`)
    static_term: f64,
}

fn shape(u: f64) -> f64 {
    2.0 * u / (1.0 + u * u)
}

/// d ln shape(u) / d ln u
fn log_shape_slope(u: f64) -> f64 {
    (1.0 - u * u) / (1.0 + u * u)
}

impl CorneringStiffness {
    pub fn new(p: &Params) -> Self {
        let nominal_npr = [p.cy_front_npr, p.cy_front_npr, p.cy_rear_npr, p.cy_rear_npr];
        let l_m = p.lf_m + p.lr_m;
        let static_front_n = 0.5 * p.m_kg * p.g_mps2 * p.lr_m / l_m;
        let static_rear_n = 0.5 * p.m_kg * p.g_mps2 * p.lf_m / l_m;
        let static_n = [static_front_n, static_front_n, static_rear_n, static_rear_n];
        let c = p.cy_peak_load_factor;
        if c == 0.0 {
            return CorneringStiffness {
                nominal_npr,
                inv_peak_load: [0.0; 4],
                scale_npr: [0.0; 4],
                static_term: 0.0,
            };
        }
        CorneringStiffness {
            nominal_npr,
            inv_peak_load: static_n.map(|fz0| 1.0 / (c * fz0)),
            scale_npr: std::array::from_fn(|i| nominal_npr[i] / shape(1.0 / c)),
            static_term: log_shape_slope(1.0 / c),
        }
    }

    /// d ln Cy / d ln p_Ky2 of tire `i` at load `fz_n`: how much of its stiffness a
    /// relative error of the peak load factor moves (0 at the static load, where Cy is the
    /// given one, and 0 with the law off). With u = Fz / (p_Ky2 Fz0), d ln shape(u) / d ln u
    /// = (1 - u^2) / (1 + u^2), and u and the normalization u0 both scale with 1 / p_Ky2.
    pub fn log_slope_per_peak_factor(&self, i: usize, fz_n: f64) -> f64 {
        let k = self.inv_peak_load[i];
        if k == 0.0 {
            return 0.0;
        }
        self.static_term - log_shape_slope(fz_n * k)
    }

    /// The law's argument u = Fz / (p_Ky2 Fz0) of tire `i` at load `fz_n`; 0 with the law off.
    pub fn peak_load_u(&self, i: usize, fz_n: f64) -> f64 {
        fz_n * self.inv_peak_load[i]
    }

    /// (Cy, dCy/dFz) of tire `i` at load `fz_n`.
    pub fn at(&self, i: usize, fz_n: f64) -> (f64, f64) {
        let k = self.inv_peak_load[i];
        if k == 0.0 {
            return (self.nominal_npr[i], 0.0);
        }
        let u = fz_n * k;
        let inv = 1.0 / (1.0 + u * u);
        let cy = self.scale_npr[i] * 2.0 * u * inv;
        // d shape / du = 2 (1 - u^2) / (1 + u^2)^2
        let slope = self.scale_npr[i] * 2.0 * (1.0 - u * u) * inv * inv * k;
        (cy, slope)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_peak_factor_slope_is_the_derivative_of_ln_cy() {
        let with = |c: f64| {
            CorneringStiffness::new(&Params {
                cy_peak_load_factor: c,
                ..Params::default()
            })
        };
        let (c, h) = (2.0, 1e-6);
        let (cs, lo, hi) = (with(c), with(c * (1.0 - h)), with(c * (1.0 + h)));
        for fz in [1500.0, 4600.0, 7000.0] {
            let fd = (elementary::ln(hi.at(0, fz).0) - elementary::ln(lo.at(0, fz).0)) / (2.0 * h);
            let slope = cs.log_slope_per_peak_factor(0, fz);
            assert!((slope - fd).abs() < 1e-6, "{fz}: {slope} vs {fd}");
        }
        // a loaded tire loses stiffness when its peak load factor is smaller
        assert!(cs.log_slope_per_peak_factor(0, 7000.0) > 0.01);
        assert_eq!(with(0.0).log_slope_per_peak_factor(0, 7000.0), 0.0);
    }

    #[test]
    fn the_given_cy_holds_at_the_static_load_and_the_slope_is_the_derivative() {
        let p = Params {
            cy_peak_load_factor: 2.0,
            cy_rear_npr: 25000.0,
            ..Params::default()
        };
        let cs = CorneringStiffness::new(&p);
        let l = p.lf_m + p.lr_m;
        let fz0_rear = 0.5 * p.m_kg * p.g_mps2 * p.lf_m / l;
        let (cy, _) = cs.at(2, fz0_rear);
        assert!((cy - 25000.0).abs() < 1e-9);
        for fz in [2000.0, 4000.0, 7000.0] {
            let (_, slope) = cs.at(2, fz);
            let fd = (cs.at(2, fz + 0.01).0 - cs.at(2, fz - 0.01).0) / 0.02;
            assert!((fd - slope).abs() < 1e-6 * fd.abs().max(1.0), "{fz}: {fd} {slope}");
        }
        // degressive: 44 % more load gives less than 44 % more stiffness, as in the plant
        let (up, _) = cs.at(2, 1.44 * fz0_rear);
        let (down, _) = cs.at(2, 0.56 * fz0_rear);
        assert!(up < 1.44 * 25000.0 && (up + down) / 2.0 < 25000.0);
    }

    #[test]
    fn off_is_the_given_cy_at_any_load() {
        let cs = CorneringStiffness::new(&Params::default());
        assert_eq!(cs.at(0, 1234.0), (19350.0, 0.0));
    }
}
