//! The saturation bounds as held between steps, and the rule by which they inform mu.
//!
//! A bound widens at once and narrows with `step::SATURATION_RELEASE_TAU_S`: on a rising
//! force the measured one lags the linear-tire force by the tire's relaxation (which the
//! observer does not know), and for that moment the tire looks saturated.

use super::Now;
use super::wheels::WheelBounds;
use crate::params::Params;
use crate::step::StepSize;

/// One set of saturation bounds on mu after the hold: the band's (2 sigma) and the upper
/// end at `bounds::INFORMED_SIGMAS` behind `mu_informed`. mu_max stands for "unbounded".
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SaturationHeld {
    pub(crate) lower: f64,
    pub(crate) upper: f64,
    pub(crate) informed_upper: f64,
}

impl SaturationHeld {
    /// Nothing known yet: [0, mu_max].
    pub(crate) fn open(p: &Params) -> Self {
        SaturationHeld {
            lower: 0.0,
            upper: p.mu_max,
            informed_upper: p.mu_max,
        }
    }

    /// This sub-step's bounds, [(lower, upper) at the band's sigmas, (_, informed upper) at
    /// the informed gate's], through the fast-attack, slow-release hold (`gain`: the
    /// release's per sub-step). `settling` withdraws the informed bound and the lower one:
    /// both rest on the filtered forces, which after a road change still hold the old
    /// road's for a moment (the lower bound stood up to 0.38 above the new mu for 0.1 s
    /// after the drop of `abs-mu-drop`), while the physical bound on |a| follows it through
    /// the fast filter.
    fn hold(&mut self, [(lower, upper), (_, informed_upper)]: [(f64, f64); 2], settling: bool, gain: f64, mu_max: f64) {
        let widen_up = |held: f64, now: f64| if now >= held { now } else { held + gain * (now - held) };
        let widen_down = |held: f64, now: f64| if now <= held { now } else { held + gain * (now - held) };
        self.upper = widen_up(self.upper, upper);
        self.informed_upper = if settling {
            mu_max
        } else {
            widen_up(self.informed_upper, informed_upper)
        };
        self.lower = if settling { 0.0 } else { widen_down(self.lower, lower) };
    }
}

/// One side's wheels' bounds as held, and their reading of mu.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SideHeld {
    pub(crate) held: SaturationHeld,
    /// the wheels' mean mu at the nominal slip stiffness, mass-corrected, as last read while
    /// they bounded it from above (0: not yet)
    pub(crate) mu_nominal: f64,
}

/// The saturation bounds on mu as held between steps, and what the wheels last read of mu.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct HeldBounds {
    /// the axles' lateral saturation bounds
    pub(crate) lateral: SaturationHeld,
    /// the wheels' longitudinal saturation bounds
    pub(crate) longitudinal: SaturationHeld,
    /// each side's two wheels' longitudinal bounds and reading, [left, right]
    /// (`wheels::WheelBounds::sides`)
    pub(crate) sides: [SideHeld; 2],
    /// mu at the nominal slip stiffness from the wheels' slip and force, of the last step
    /// (0: the wheels say nothing; `wheels::WheelBounds::nominal_mu`)
    pub(crate) wheels_mu_nominal: f64,
    /// each wheel's own mu at the nominal slip stiffness, of the last step (0: its slip and
    /// force say nothing; `wheels::WheelBounds::wheel_mu`)
    pub(crate) wheel_mu: [f64; 4],
    /// the width of the wheels' 2-sigma bounds on mu of the last step, before the hold
    /// (mu_max: they do not bound it from above)
    pub(crate) wheels_width_now: f64,
    /// the declared over the true mass, averaged while every wheel reads a mu
    /// (`step::MASS_RATIO_TAU_S`); 1 until then
    pub(crate) mass_ratio_filter: crate::filters::FirstOrderLowPass,
}

/// Bounds no higher than mu_max, which stands for "unbounded" from above.
fn capped(bounds: [(f64, f64); 2], mu_max: f64) -> [(f64, f64); 2] {
    bounds.map(|(lower, upper)| (lower.min(mu_max), upper.min(mu_max)))
}

impl HeldBounds {
    /// Nothing known yet: every bound open, the mass ratio 1.
    pub(crate) fn open(p: &Params) -> HeldBounds {
        HeldBounds {
            lateral: SaturationHeld::open(p),
            longitudinal: SaturationHeld::open(p),
            sides: [SideHeld {
                held: SaturationHeld::open(p),
                mu_nominal: 0.0,
            }; 2],
            wheels_mu_nominal: 0.0,
            wheel_mu: [0.0; 4],
            wheels_width_now: p.mu_max,
            mass_ratio_filter: crate::filters::FirstOrderLowPass { y: 1.0 },
        }
    }

    /// The held bounds inform mu: the axles' or the wheels' bound at the informed gate's
    /// sigmas has come below mu_max, so the data bound mu from above even for a car
    /// `bounds::INFORMED_SIGMAS` off in what it declared. The one rule behind `mu_informed`
    /// and behind the EKF's moving mu (`extended/mod.rs`).
    pub(crate) fn inform_mu(&self, mu_max: f64) -> bool {
        self.lateral.informed_upper.min(self.longitudinal.informed_upper) < mu_max
    }

    /// This sub-step's bounds `now` into the hold; `settling`: |a| is falling faster than
    /// its slow filter follows (`state::Channels::accel_falling`), so the forces are
    /// changing faster than the filtered channels show and nothing is pinned down.
    pub(crate) fn hold(&mut self, p: &Params, now: &Now, settling: bool, step: &StepSize) {
        let (gain, mu_max) = (step.saturation_release_gain, p.mu_max);
        let wheels_bounds = capped(now.wheels.bounds, mu_max);
        let mass_ratio = self.read_wheels(p, &now.wheels, &wheels_bounds, step.mass_ratio_gain);
        self.lateral.hold(capped(now.axles, mu_max), settling, gain, mu_max);
        self.longitudinal.hold(wheels_bounds, settling, gain, mu_max);
        for (side, SideHeld { held, mu_nominal }) in now.wheels.sides.iter().zip(&mut self.sides) {
            let bounds = capped(side.bounds, mu_max);
            let [(side_lower, side_upper), _] = bounds;
            // the wheels' reading counts where they bound mu from above, as the car's does
            // (`wheel_mu::long_mu_std`; near the linear range, in a turn, it says little),
            // within what they bound it to then, and is kept until they do again
            if let Some(mu) = side.nominal_mu.filter(|_| side_upper < mu_max) {
                // (max/min, not clamp: bounds that cross must not panic)
                let lowest = side_lower.max(p.mu_min);
                *mu_nominal = (mu * mass_ratio).min(side_upper).max(lowest);
            }
            held.hold(bounds, settling, gain, mu_max);
        }
    }

    /// What the wheels read of mu this sub-step: the mass ratio's filter (`gain` per
    /// sub-step), the car's mu at the nominal slip stiffness, each wheel's, and the width of
    /// their present bounds (`capped`: those bounds no higher than mu_max). Returns the
    /// filtered mass ratio.
    #[inline(always)]
    fn read_wheels(&mut self, p: &Params, wheels: &WheelBounds<2>, capped: &[(f64, f64); 2], gain: f64) -> f64 {
        let mu_max = p.mu_max;
        if let Some(ratio) = wheels.mass_ratio {
            self.mass_ratio_filter.step_gain(ratio, gain);
        }
        let mass_ratio = self.mass_ratio_filter.y;
        self.wheels_mu_nominal = wheels
            .nominal_mu
            .map_or(0.0, |mu| (mu * mass_ratio).clamp(p.mu_min, mu_max));
        // 0 stays 0 (nothing said); clamped like the mean, so a restored state stays in range
        self.wheel_mu = wheels
            .wheel_mu
            .map(|mu| if mu > 0.0 { mu.clamp(p.mu_min, mu_max) } else { 0.0 });
        let [(long_lower, long_upper), _] = *capped;
        self.wheels_width_now = if long_upper < mu_max {
            long_upper - long_lower
        } else {
            mu_max
        };
        mass_ratio
    }

    /// The band `(lower, upper)` widened to its union with the held bounds: their lower
    /// ends scaled by `lower_share` (the present |a| against the filtered, the forces behind
    /// them may have fallen since), never below `physical_mu` (mu >= |a|/g).
    pub(crate) fn widen(
        &self,
        (lower, upper): (f64, f64),
        lower_share: f64,
        physical_mu: f64,
        mu_max: f64,
    ) -> (f64, f64) {
        let held_lower = self.lateral.lower.max(self.longitudinal.lower) * lower_share;
        let held_upper = self.lateral.upper.min(self.longitudinal.upper);
        (
            lower.min(held_lower.max(physical_mu)),
            upper.max(held_upper.min(mu_max)),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bound_widens_at_once_narrows_slowly_and_settling_withdraws_it() {
        let p = Params::default();
        let mut h = SaturationHeld {
            lower: 0.6,
            upper: 0.9,
            informed_upper: 1.0,
        };
        // wider now: taken at once
        h.hold([(0.5, 1.1), (0.4, 1.2)], false, 0.1, p.mu_max);
        assert_eq!((h.lower, h.upper, h.informed_upper), (0.5, 1.1, 1.2));
        // narrower now: a tenth of the way per sub-step
        h.hold([(0.7, 0.9), (0.6, 1.0)], false, 0.1, p.mu_max);
        assert!(
            (h.lower - 0.52).abs() < 1e-12 && (h.upper - 1.08).abs() < 1e-12,
            "{h:?}"
        );
        assert!((h.informed_upper - 1.18).abs() < 1e-12, "{h:?}");
        // the forces changing faster than the filters show: nothing pinned down
        h.hold([(0.7, 0.9), (0.6, 1.0)], true, 0.1, p.mu_max);
        assert_eq!((h.lower, h.informed_upper), (0.0, p.mu_max));
        assert!((h.upper - 1.062).abs() < 1e-12, "{h:?}");
    }

    #[test]
    fn mu_is_informed_once_either_bound_at_the_gates_sigmas_is_below_mu_max() {
        let p = Params::default();
        let mut bounds = HeldBounds::open(&p);
        assert!(!bounds.inform_mu(p.mu_max));
        bounds.longitudinal.informed_upper = 0.9;
        assert!(bounds.inform_mu(p.mu_max));
        bounds.longitudinal.informed_upper = p.mu_max;
        bounds.lateral.informed_upper = 1.2;
        assert!(bounds.inform_mu(p.mu_max));
    }
}
