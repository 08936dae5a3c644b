//! The peak friction of each tire at its load. Real tires grip less per newton as the load
//! grows (Pacejka, Tire and Vehicle Dynamics, 3rd ed., eq 4.E23: mu_y = p_Dy1 + p_Dy2 dfz):
//! a tire at load Fz peaks at mu (1 + p_D dfz), dfz = (Fz - Fz0) / Fz0, with p_D = p_Dy2 /
//! p_Dy1 and Fz0 its static load (as in `stiffness.rs`), so mu is the road's friction for a
//! tire at its static load. An axle
//! whose load moves by dFz to its outer wheel then can use only mu (1 + p_D (dFz/Fz0)^2) of
//! its load: 2.5 % less at dFz/Fz0 = 0.5 with p_D = -0.1, which is what the band's upper
//! end must allow for at the limit. `Params::friction_load_sensitivity` = 0 keeps the
//! friction proportional to the load (eq 3 as printed).

use crate::params::Params;

/// The plant's floor of the factor (a heavily overloaded tire keeps a little grip): the
/// same law on both sides of the interface.
const MIN_FACTOR: f64 = 0.1;

#[derive(Clone, Copy, Debug)]
pub struct FrictionLoad {
    /// 1 / Fz0 per tire, fl fr rl rr, 1/N
    inv_static_n: [f64; 4],
    sensitivity: f64,
}

/// One tire's friction factor k = mu_tire / mu and its derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GripFactor {
    pub factor: f64,
    /// dk / dFz, 1/N
    pub dfactor_dfz: f64,
    /// dk / dp_D = dfz (0 where the floor holds)
    pub dfactor_dsensitivity: f64,
}

impl FrictionLoad {
    pub fn new(p: &Params) -> Self {
        let l_m = p.lf_m + p.lr_m;
        let static_front_n = 0.5 * p.m_kg * p.g_mps2 * p.lr_m / l_m;
        let static_rear_n = 0.5 * p.m_kg * p.g_mps2 * p.lf_m / l_m;
        FrictionLoad {
            inv_static_n: [static_front_n, static_front_n, static_rear_n, static_rear_n].map(|fz0| 1.0 / fz0),
            sensitivity: p.friction_load_sensitivity,
        }
    }

    /// Tire `i` at load `fz_n`.
    pub fn at(&self, i: usize, fz_n: f64) -> GripFactor {
        self.at_sensitivity(i, fz_n, self.sensitivity)
    }

    /// Tire `i` at load `fz_n` if the sensitivity were `sensitivity`.
    pub fn at_sensitivity(&self, i: usize, fz_n: f64, sensitivity: f64) -> GripFactor {
        let dfz = fz_n * self.inv_static_n[i] - 1.0;
        let factor = 1.0 + sensitivity * dfz;
        if factor < MIN_FACTOR {
            return GripFactor {
                factor: MIN_FACTOR,
                dfactor_dfz: 0.0,
                dfactor_dsensitivity: 0.0,
            };
        }
        GripFactor {
            factor,
            dfactor_dfz: sensitivity * self.inv_static_n[i],
            dfactor_dsensitivity: dfz,
        }
    }

    /// The loads friction acts on, k_i Fz_i: each tire's peak force is mu times its entry.
    pub fn grip_loads_n(&self, fz_n: &[f64; 4]) -> [f64; 4] {
        std::array::from_fn(|i| self.at(i, fz_n[i]).factor * fz_n[i].max(0.0))
    }

    /// Wheels `i0..i1`'s grip load sum k_i Fz_i and its relative 1-sigma error for a
    /// sensitivity known to `sensitivity_std` (absolute): |sum Fz_i dfz_i| sigma / sum k_i Fz_i.
    pub fn grip_load_with_std(
        &self,
        fz_n: &[f64; 4],
        wheels: std::ops::Range<usize>,
        sensitivity_std: f64,
    ) -> (f64, f64) {
        let (mut load_n, mut dload_n) = (0.0, 0.0);
        for i in wheels {
            let fz = fz_n[i].max(0.0);
            let g = self.at(i, fz);
            load_n += g.factor * fz;
            dload_n += g.dfactor_dsensitivity * fz;
        }
        let rel_std = if load_n > 0.0 {
            sensitivity_std * dload_n.abs() / load_n
        } else {
            0.0
        };
        (load_n, rel_std)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(sensitivity: f64) -> Params {
        Params {
            friction_load_sensitivity: sensitivity,
            ..Params::default()
        }
    }

    fn static_front_n(p: &Params) -> f64 {
        0.5 * p.m_kg * p.g_mps2 * p.lr_m / (p.lf_m + p.lr_m)
    }

    #[test]
    fn a_tire_at_its_static_load_grips_the_road_mu_and_the_derivatives_are_right() {
        let p = params(-0.1);
        let grip = FrictionLoad::new(&p);
        let fz0 = static_front_n(&p);
        assert!((grip.at(0, fz0).factor - 1.0).abs() < 1e-12);
        for fz in [0.3 * fz0, fz0, 1.7 * fz0] {
            let g = grip.at(1, fz);
            let h = 1e-3;
            let fd = (grip.at(1, fz + h).factor - grip.at(1, fz - h).factor) / (2.0 * h);
            assert!((g.dfactor_dfz - fd).abs() < 1e-9, "{fz}: {} vs {fd}", g.dfactor_dfz);
            let fd_p =
                (grip.at_sensitivity(1, fz, -0.1 + h).factor - grip.at_sensitivity(1, fz, -0.1 - h).factor) / (2.0 * h);
            assert!((g.dfactor_dsensitivity - fd_p).abs() < 1e-9);
        }
    }

    #[test]
    fn load_transfer_across_an_axle_costs_the_axle_p_d_times_the_squared_transfer() {
        // the outer wheel gains what the inner loses: sum k Fz = Fz_axle (1 + p_D d^2)
        let p = params(-0.1);
        let grip = FrictionLoad::new(&p);
        let fz0 = static_front_n(&p);
        let d = 0.5;
        let fz = [fz0 * (1.0 + d), fz0 * (1.0 - d), 0.0, 0.0];
        let (load_n, rel_std) = grip.grip_load_with_std(&fz, 0..2, 0.05);
        assert!((load_n / (2.0 * fz0) - (1.0 - 0.1 * d * d)).abs() < 1e-12);
        // its doubt: sigma d^2 / (1 + p_D d^2)
        assert!((rel_std - 0.05 * d * d / (1.0 - 0.1 * d * d)).abs() < 1e-12);
        // without sensitivity the axle's grip load is its load
        let flat = FrictionLoad::new(&params(0.0));
        assert_eq!(flat.grip_load_with_std(&fz, 0..2, 0.0), (2.0 * fz0, 0.0));
    }

    #[test]
    fn an_overloaded_tire_keeps_the_floor_as_the_plant_does() {
        let p = params(-0.9);
        let grip = FrictionLoad::new(&p);
        let g = grip.at(2, 10.0 * static_front_n(&p));
        assert_eq!(g.factor, MIN_FACTOR);
        assert_eq!((g.dfactor_dfz, g.dfactor_dsensitivity), (0.0, 0.0));
    }
}
