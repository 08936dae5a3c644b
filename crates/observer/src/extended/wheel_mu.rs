//! The wheels' mu as a measurement of the filter: how precise their reading is.

use crate::params::Params;
use crate::state::State;

/// How long an error of the longitudinal mu measurement persists: the saturation hold's
/// release time. Its error is mostly the slip stiffness's, which lasts far longer; a shorter
/// time lets the wheels' biased nominal mu hold mu_est off the truth in a turn at the
/// limit for longer than the floors allow (measurements: docs/design/braking.md).
pub(super) const LONG_MU_CORRELATION_S: f64 = 0.1;
/// Floor of that measurement's standard deviation (bounds that touch are not exact).
const LONG_MU_MIN_STD: f64 = 0.005;

/// The standard deviation of the wheels' mu measurement (`HeldBounds::wheels_mu_nominal`): a
/// quarter of the 2-sigma longitudinal bounds' width, while the held bounds bound mu from
/// above and the wheels give a nominal mu; None otherwise. The width is the narrower of the
/// held and the present bounds': the hold keeps the band honest through a moment of false
/// evidence, while the measurement's guard against one is its correlation time; a cycling
/// ABS wheel's bounds are narrow past the peak and wide near it, and with the held width
/// only its worst moments counted (mu within 0.05 0.60 s into the stop, 0.50 s with the
/// present width).
pub(crate) fn long_mu_std(p: &Params, st: &State) -> Option<f64> {
    let long = &st.bounds.longitudinal;
    let width = (long.upper - long.lower).min(st.bounds.wheels_width_now);
    (st.bounds.wheels_mu_nominal > 0.0 && long.upper < p.mu_max && long.upper > long.lower)
        .then(|| (0.25 * width).max(LONG_MU_MIN_STD))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bounds::hold::SaturationHeld;

    /// The wheels' mu measurement is as precise as the narrower of the held and the present
    /// bounds, and absent while the held bounds say nothing from above.
    #[test]
    fn the_wheels_measure_mu_as_precisely_as_their_narrower_bounds() {
        let p = Params::default();
        let mut st = State::default();
        st.bounds.wheels_mu_nominal = 0.85;
        st.bounds.longitudinal = SaturationHeld {
            lower: 0.7,
            upper: 1.3,
            informed_upper: p.mu_max,
        };
        st.bounds.wheels_width_now = 0.2;
        assert!(
            (long_mu_std(&p, &st).unwrap() - 0.05).abs() < 1e-12,
            "the present bounds"
        );
        st.bounds.wheels_width_now = p.mu_max;
        assert!((long_mu_std(&p, &st).unwrap() - 0.15).abs() < 1e-12, "the held bounds");
        st.bounds.longitudinal.upper = p.mu_max;
        assert_eq!(long_mu_std(&p, &st), None, "nothing bounds mu from above");
    }
}
