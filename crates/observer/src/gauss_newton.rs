//! Alternative extended-mode update (`Estimator::GaussNewton`): a damped
//! Gauss-Newton law on (vy, mu) over the same two axle residuals the EKF uses.
//!
//!   vx' =  r vy + ax + l1 (v_w - vx)                         (eq 30, exact rolling v_w)
//!   (vy, mu)' = (-r vx + ay, 0) + lambda (J' W J + D)^-1 J' W res
//! with J the 2x2 Jacobian of the axle forces in (vy, mu), W the inverse axle noise, D a
//! small Levenberg damping (the vy prior of the band, and the mu prior), lambda =
//! `gn_rate_1ps`. Gated like the EKF: below the excitation threshold only vy moves.
//! Kept so that the choice of the EKF stays measured (docs/observer-core.md).

use crate::extended::{
    axle_noise_density, lagged_model, measured_generalized_forces, reset_lagged_model, shift_lagged_model,
};
use crate::kinematics::Geometry;
use crate::lateral::{combined_slip_error_n, evaluate, is_excited, to_axles};
use crate::params::Params;
use crate::state::State;
use crate::step::{Held, StepSize, project_mu};
use crate::wheel_speed::wheel_speed_vx_mps;

/// Levenberg damping priors: a step of this size costs as much as one unit of weighted
/// residual, which keeps the law finite where J is singular (straight driving).
const VY_DAMPING_MPS: f64 = 0.3;
const MU_DAMPING: f64 = 0.5;

pub(crate) fn step(p: &Params, geo: &Geometry, st: &mut State, held: &Held, step: &StepSize) {
    let h_s = step.h_s;
    let inp = &held.inputs;
    let r = inp.yaw_rate_radps;
    let (vx, vy, mu) = (st.filter.vx_mps, st.filter.vy_mps, st.filter.mu);
    let vw = wheel_speed_vx_mps(p, geo, inp, &held.steer, vy);
    st.filter.vx_mps = vx + h_s * (r * vy + inp.ax_mps2 + p.l1 * (vw - vx));
    if vx < p.vx_min_mps {
        reset_lagged_model(p, st);
        return;
    }
    let model = evaluate(p, geo, &held.fz_n, [vx, vy, mu], r, &held.steer);
    let (m1, m2) = measured_generalized_forces(p, st);
    let (yf_m, yr_m) = to_axles(geo, m1, m2);
    let (m1_lagged, m2_lagged) = lagged_model(st, &model, &step.filter);
    let (yf_p, yr_p) = to_axles(geo, m1_lagged, m2_lagged);
    let (f_vy, r_vy) = to_axles(geo, model.dm1[1], model.dm2[1]);
    let (f_mu, r_mu) = to_axles(geo, model.dm1[2], model.dm2[2]);
    let combined = combined_slip_error_n(
        &held.grip_loads_n,
        mu.max(p.mu_min),
        &st.channels.filtered_fx_n(),
        &st.bounds.wheel_mu,
    );
    let wf = 1.0 / axle_noise_density(p, yf_p, combined[0]);
    let wr = 1.0 / axle_noise_density(p, yr_p, combined[1]);
    let (ef, er) = (yf_m - yf_p, yr_m - yr_p);
    // normal equations (J' W J + D) d = J' W e
    let a00 = wf * f_vy * f_vy + wr * r_vy * r_vy + 1.0 / (VY_DAMPING_MPS * VY_DAMPING_MPS);
    let a01 = wf * f_vy * f_mu + wr * r_vy * r_mu;
    let a11 = wf * f_mu * f_mu + wr * r_mu * r_mu + 1.0 / (MU_DAMPING * MU_DAMPING);
    let b0 = wf * f_vy * ef + wr * r_vy * er;
    let b1 = wf * f_mu * ef + wr * r_mu * er;
    let (d_vy, d_mu) = if is_excited(p, &model, mu) {
        let det = a00 * a11 - a01 * a01;
        ((a11 * b0 - a01 * b1) / det, (a00 * b1 - a01 * b0) / det)
    } else {
        (b0 / a00, 0.0)
    };
    st.filter.vy_mps = vy + h_s * (-r * vx + inp.ay_mps2 + p.gn_rate_1ps * d_vy);
    st.filter.mu = project_mu(p, geo, mu + h_s * p.gn_rate_1ps * d_mu, st.channels.accel.y);
    // the corrections, not the kinematics, move the lagged model at once
    let corrections = [
        h_s * p.l1 * (vw - vx),
        h_s * p.gn_rate_1ps * d_vy,
        st.filter.mu - mu,
        0.0,
    ];
    shift_lagged_model(st, &model, corrections);
}
