//! Each side's friction as its own wheels' held bounds give it: on split mu each side has
//! its own road, which neither the axles' lateral forces (they sum both sides) nor the
//! car's |a| (the mean of both) tell apart.

use super::hold::SideHeld;
use crate::params::Params;

/// The friction under one side's two wheels, from their slip and force alone
/// (`wheels::WheelBounds::sides`). Where the side's wheels say nothing (rolling freely, in
/// a turn without braking or drive) its band is the physical range and `mu` the car's
/// estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SideEstimate {
    pub mu: f64,
    pub mu_lower: f64,
    pub mu_upper: f64,
}

impl SideEstimate {
    /// Nothing known of the side: the car's `mu` in the physical range.
    pub(crate) fn open(p: &Params, mu: f64) -> SideEstimate {
        SideEstimate {
            mu,
            mu_lower: p.mu_min,
            mu_upper: p.mu_max,
        }
    }

    /// The side's held bounds as outputs, their lower end scaled by `lower_share` as the
    /// car's (`HeldBounds::widen`; |a| is both sides' mean and bounds neither); `car_mu`
    /// where the wheels have read nothing yet.
    pub(crate) fn held(p: &Params, side: &SideHeld, lower_share: f64, car_mu: f64) -> SideEstimate {
        let lower = (side.held.lower * lower_share).clamp(p.mu_min, p.mu_max);
        // the hold may keep a lower bound of the last road above the upper of this one
        let upper = side.held.upper.clamp(lower, p.mu_max);
        let mu = if side.mu_nominal > 0.0 { side.mu_nominal } else { car_mu };
        SideEstimate {
            mu: mu.clamp(lower, upper),
            mu_lower: lower,
            mu_upper: upper,
        }
    }

    fn holds(&self, mu: f64) -> bool {
        self.mu_lower <= mu && mu <= self.mu_upper
    }
}

/// Whether each side's wheels read a mu that the other side's band excludes: the car is on
/// two roads (split mu), and its one mu, between them, is the friction of neither, so it is
/// not informed whatever bounds it; each side's own outputs say what its wheels show. On
/// one road both bands hold its mu, and a side's reading lies outside the other's band only
/// where one of them is not honest, where `mu_informed` should not hold either
/// (docs/design/braking.md, "Split mu", has what it measured).
pub(crate) fn on_two_roads([left, right]: &[SideEstimate; 2]) -> bool {
    !left.holds(right.mu) && !right.holds(left.mu)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn side(mu: f64, mu_lower: f64, mu_upper: f64) -> SideEstimate {
        SideEstimate { mu, mu_lower, mu_upper }
    }

    #[test]
    fn sides_that_each_exclude_the_others_reading_are_two_roads() {
        // a car of the dispersion campaign on split mu (0.85 left, 0.3 right)
        assert!(on_two_roads(&[side(0.658, 0.516, 1.088), side(0.300, 0.197, 0.524)]));
        // one road: each band holds the other's reading
        assert!(!on_two_roads(&[side(0.84, 0.70, 1.00), side(0.86, 0.75, 0.95)]));
        // open bands (no wheel at its limit) say nothing
        assert!(!on_two_roads(&[side(0.5, 0.05, 1.5), side(0.5, 0.05, 1.5)]));
        // one side's reading outside the other's band is not yet two roads
        assert!(!on_two_roads(&[side(0.70, 0.60, 0.80), side(0.55, 0.30, 0.90)]));
    }
}
