//! How much a reading of mu is doubted: a relative 1-sigma error made of independent
//! parts, added in variance, and the two doubts that the axles and the wheels share.

use crate::kinematics::Geometry;
use crate::params::Params;

/// Force-measurement floor, relative to the vehicle weight (sensor noise).
const FORCE_FLOOR_G: f64 = 0.002;

/// The smallest force the filtered channels resolve, N (`FORCE_FLOOR_G` of the weight).
pub fn force_floor_n(p: &Params) -> f64 {
    FORCE_FLOOR_G * p.m_kg * p.g_mps2
}

/// The load a declared CG-position error moves between the axles, N: m g dx / L.
pub fn weight_shift_n(p: &Params, geo: &Geometry) -> f64 {
    p.uncertainty.cg_position_m * p.m_kg * p.g_mps2 * geo.inv_wheelbase_1pm
}

/// A relative 1-sigma error of independent parts, added in variance in the order given.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Doubt {
    variance: f64,
}

impl Doubt {
    /// Nothing doubted yet.
    pub const NONE: Doubt = Doubt { variance: 0.0 };

    /// Adds a relative error `rel` (a declared parameter's, the tire model's).
    #[must_use]
    pub fn rel(self, rel: f64) -> Doubt {
        Doubt {
            variance: self.variance + rel * rel,
        }
    }

    /// Adds `part` as a share of `of`: an error of `part` in a quantity of size `of`, at
    /// most all of it, and all of it where there is nothing (`of` <= 0) to measure.
    #[must_use]
    pub fn share(self, part: f64, of: f64) -> Doubt {
        self.rel(if of > 0.0 { (part / of).min(1.0) } else { 1.0 })
    }

    /// The combined relative standard deviation.
    pub fn std(self) -> f64 {
        self.variance.sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_add_in_variance_and_a_share_is_at_most_all() {
        let d = Doubt::NONE.rel(0.3).share(4.0, 10.0);
        assert!((d.std() - 0.5).abs() < 1e-15);
        assert_eq!(Doubt::NONE.share(5.0, 1.0).std(), 1.0);
        assert_eq!(Doubt::NONE.share(0.0, 0.0).std(), 1.0);
        assert_eq!(Doubt::NONE.std(), 0.0);
    }
}
