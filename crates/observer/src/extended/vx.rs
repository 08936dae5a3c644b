//! What the wheels' vx leaves of the filter's vx: how far it may be off for the wheels'
//! slip, and the longitudinal accelerometer's offset learned from it.

use crate::params::Params;
use crate::state::State;

/// How far vx_est may be off for the wheels' slip, m/s, after a step of `h_s` in which the share `weight` of the
/// wheels measured vx. Where free-rolling wheels measure vx, a wheel's slip is known
/// against theirs: to the low-passed gap between their speed and vx_est (the rolling
/// radii's spread is `bounds::wheels::SLIP_RESOLUTION`'s). Where none does, vx is the accelerometer's
/// integral from there on and drifts by at most the declared error of the acceleration it
/// integrates (`Uncertainty::accel_x_mps2`) each second; in between, weighted by the
/// share that measures. Not the EKF's standard deviation: its process noise is a white
/// density that stands for every error of its vx model, 0.15 m/s in steady state and
/// 0.3-0.5 m/s after 1-4 s of a stop, where the bench's vx is off by 0.002 m/s with ideal
/// sensors and by 0.14 m/s at most with a production ESC's (docs/design/braking.md).
pub(super) fn drift_vx_doubt(p: &Params, st: &mut State, weight: f64, h_s: f64) {
    let anchored = weight.clamp(0.0, 1.0);
    let gap = st.filter.vx_wheel_gap_filter.y.abs();
    let drifted = (st.filter.vx_doubt_mps + p.uncertainty.accel_x_mps2 * h_s).min(MAX_VX_DOUBT_MPS);
    st.filter.vx_doubt_mps = anchored * gap + (1.0 - anchored) * drifted;
}

/// A vx doubt beyond this says nothing more of any wheel's slip (the faked slip's share is
/// capped at 1), and keeps the state finite for any declared `uncertaintyAx`.
const MAX_VX_DOUBT_MPS: f64 = 100.0;

/// Share of the selected wheels that must measure vx (free rolling) for the ax offset to be
/// learned from them.
const AX_OFFSET_LEARN_WEIGHT: f64 = 0.9;
/// Largest wheel-speed innovation the ax offset learns from, m/s: an offset of 1 m/s^2
/// holds the prediction 0.45 m/s ahead; a larger innovation is a transient (a master's
/// first step with every input 0, a wheel's spike) that must not teach an offset.
const AX_OFFSET_MAX_INNOVATION_MPS: f64 = 0.5;

/// The longitudinal accelerometer's offset as the integral of the wheel-speed innovation.
/// With an offset b the prediction vx' = r vy + ax runs ahead of the free wheels until the
/// EKF's correction, K = h / tau per step with tau = sqrt(r_vx / q_vx) its steady vx loop's
/// time constant, holds it b tau ahead; so b_hat' = -innovation / (tau T) turns that loop
/// into a proportional-integral one whose offset error decays with T =
/// `ax_offset_learn_time_s` (overdamped for T >> tau: 10 s against 0.45 s). Learned only
/// while the wheels roll freely and measure vx (weight >= `AX_OFFSET_LEARN_WEIGHT`) and
/// held otherwise: in a stop, where the accelerometer alone carries vx, it is taken off ax
/// as known. The offset it learns is the sensor's and a constant road grade's; the pitch
/// of a braking car adds one it cannot see beforehand.
pub(super) fn learn_ax_offset(p: &Params, st: &mut State, innovation_mps: f64, weight: f64, h_s: f64) {
    if p.ax_offset_learn_time_s <= 0.0 || weight < AX_OFFSET_LEARN_WEIGHT || st.filter.vx_mps < p.vx_min_mps {
        return;
    }
    let tau_s = (p.ekf_r_vx_m2s / p.ekf_q_vx_m2ps3.max(f64::MIN_POSITIVE)).sqrt();
    let innovation_mps = innovation_mps.clamp(-AX_OFFSET_MAX_INNOVATION_MPS, AX_OFFSET_MAX_INNOVATION_MPS);
    st.filter.ax_bias_mps2 -= h_s * innovation_mps / (tau_s * p.ax_offset_learn_time_s);
}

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
