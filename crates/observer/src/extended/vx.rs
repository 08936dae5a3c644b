//! What the wheels' vx leaves of the filter's vx: how far it may be off for the wheels'
//! slip.

use crate::params::Params;
use crate::state::State;

/// How far vx_est may be off for the wheels' slip, m/s, after a step of `h_s` in which the share `weight` of the
/// wheels measured vx. Where free-rolling wheels measure vx, a wheel's slip is known
/// against theirs: to the low-passed gap between their speed and vx_est (the rolling
/// radii's spread is `bounds::wheels::SLIP_RESOLUTION`'s). Where none does, vx is the accelerometer's
/// integral from there on and drifts by at most the error of the acceleration it
/// integrates each second: the declared one (`Uncertainty::accel_x_mps2`, which counts
/// what is left after learning), or the learned offset's doubt (`ax_offset::AxOffset`)
/// while the learner knows less than that (a stop soon after the start); in between,
/// weighted by the
/// share that measures. Not the EKF's standard deviation: its process noise is a white
/// density that stands for every error of its vx model, 0.15 m/s in steady state and
/// 0.3-0.5 m/s after 1-4 s of a stop, where the bench's vx is off by 0.002 m/s with ideal
/// sensors and by 0.14 m/s at most with a production ESC's (docs/design/braking.md).
pub(super) fn drift_vx_doubt(p: &Params, st: &mut State, weight: f64, h_s: f64) {
    let anchored = weight.clamp(0.0, 1.0);
    let gap = st.filter.vx_wheel_gap_filter.y.abs();
    let accel_error_mps2 = p.uncertainty.accel_x_mps2.max(st.filter.ax_offset.std_mps2());
    let drifted = (st.filter.vx_doubt_mps + accel_error_mps2 * h_s).min(MAX_VX_DOUBT_MPS);
    st.filter.vx_doubt_mps = anchored * gap + (1.0 - anchored) * drifted;
}

/// A vx doubt beyond this says nothing more of any wheel's slip (the faked slip's share is
/// capped at 1), and keeps the state finite for any declared `uncertaintyAx`.
const MAX_VX_DOUBT_MPS: f64 = 100.0;

#[cfg(test)]
mod tests {
    use super::*;

    /// vx's doubt grows by the declared ax error while no wheel measures, takes the wheels'
    /// gap where they all do, mixes by their share between, and stays finite for any
    /// declared error.
    #[test]
    fn the_vx_doubt_drifts_by_the_declared_ax_error_and_the_wheels_take_it_off() {
        let mut p = Params::default();
        let mut st = State::default();
        st.filter.vx_wheel_gap_filter.y = -0.01;
        for _ in 0..1000 {
            drift_vx_doubt(&p, &mut st, 0.0, 1e-3);
        }
        assert!(
            (st.filter.vx_doubt_mps - 0.05).abs() < 1e-12,
            "{}",
            st.filter.vx_doubt_mps
        );
        drift_vx_doubt(&p, &mut st, 0.5, 1e-3);
        assert!(
            (st.filter.vx_doubt_mps - (0.005 + 0.5 * 0.05005)).abs() < 1e-12,
            "{}",
            st.filter.vx_doubt_mps
        );
        drift_vx_doubt(&p, &mut st, 1.0, 1e-3);
        assert_eq!(st.filter.vx_doubt_mps, 0.01);
        p.uncertainty.accel_x_mps2 = 1e308;
        for weight in [0.0, 0.0, 0.5] {
            drift_vx_doubt(&p, &mut st, weight, 10.0);
            assert!(st.filter.vx_doubt_mps.is_finite() && st.filter.vx_doubt_mps <= MAX_VX_DOUBT_MPS);
        }
    }
}
