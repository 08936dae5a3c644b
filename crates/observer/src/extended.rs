//! Extended mode: an EKF on x = [vx, vy, mu] whose measurements are the wheel-speed vx and
//! the front- and rear-axle lateral forces (observer.md, defect 3).
//!
//! Process (eq 1, mu' = 0 + random walk):  vx' = r vy + ax,  vy' = -r vx + ay.
//! Measurements:
//!   * vx from the selected wheels by exact rolling kinematics (`wheel_speed_vx_exact_mps`);
//!   * M1 = m ay - sum Fx sin d and M2 = Iz r' - sum (x sin d - y cos d) Fx, with r'
//!     the causal filtered yaw acceleration and Fx from the wheel dynamics (eq 11); mapped to axle forces (Yf, Yr) and compared with
//!     the tire model at the estimate (`lateral.rs`). Two residuals separate vy from mu
//!     wherever the axles are not equally saturated, which one residual (paper) cannot.
//!
//! The measured M1/M2 pass through the same second-order filter, so they share one lag.
//! The three scalar measurements are applied sequentially (their noises are taken as
//! independent), which needs no matrix inverse. While the excitation is below the
//! threshold the mu row of each gain is zeroed (mu held, not informed); the Joseph form
//! keeps the covariance right for such a deliberately suboptimal gain.

use nalgebra::{Matrix3, Vector3};

use crate::inputs::Inputs;
use crate::kinematics::{Geometry, Steering, wheel_speed_vx_exact_mps};
use crate::lateral::{evaluate, excitation, to_axles};
use crate::observer::{Held, StepSize};
use crate::paper::project_mu;
use crate::params::Params;
use crate::state::State;

/// The tire-model error is not white: it persists for as long as the manoeuvre does. Its
/// variance is converted to a noise density with this correlation time so that averaging
/// over many samples cannot make the filter trust the model beyond what it is worth.
pub const MODEL_ERROR_CORR_S: f64 = 0.1;

/// Initial standard deviations of vx and vy after seeding.
pub const VX_INIT_STD_MPS: f64 = 0.5;
pub const VY_INIT_STD_MPS: f64 = 0.5;

/// Consistency monitor: the axle innovations are low-passed with this time constant ...
pub const INNOVATION_TAU_S: f64 = 0.2;
/// ... and when one exceeds this many of its expected standard deviations, the data
/// contradict the model at the current mu: typically mu_hat is far off in a region where
/// the linearization is flat (e.g. mu_hat = 1 on a 0.3 road: the model thinks the tires are
/// linear and dF/dmu is tiny), and the EKF would otherwise become confident at the wrong
/// value. The mu variance is then re-inflated (`ekf_q_mu_inconsistent_1ps`).
pub const INCONSISTENCY_SIGMAS: f64 = 3.0;

/// Continuous noise density of one axle-force measurement, N^2 s.
pub fn axle_noise_density(p: &Params, axle_force_n: f64) -> f64 {
    let model_n = p.model_error_rel * axle_force_n;
    p.ekf_r_fy_n2s + model_n * model_n * MODEL_ERROR_CORR_S
}

/// Measured (M1, M2) from the filtered channels; Fx enters through the wheel dynamics,
/// Fx = (T - B omega)/Reff - (Iw/Reff) omega' (see `observer.rs`, `fx_terms`).
pub fn measured_generalized_forces(p: &Params, st: &State) -> (f64, f64) {
    let inertia = p.iw_kgm2 / p.reff_m;
    let m1 = st.lateral_filter.y + inertia * st.lateral_speed_filter.dy;
    let fx_moment = st.fx_moment_filter.y - inertia * st.moment_speed_filter.dy;
    let m2 = p.iz_kgm2 * st.yaw_filter.dy - fx_moment;
    (m1, m2)
}

/// Mean of the selected wheels' rolling-kinematics vx at lateral velocity `vy_mps`.
pub fn wheel_speed_vx_mps(p: &Params, geo: &Geometry, inp: &Inputs, steer: &Steering, vy_mps: f64) -> f64 {
    let mut sum = 0.0;
    let mut n = 0.0;
    for i in 0..4 {
        if p.velocity_wheels[i] {
            sum += wheel_speed_vx_exact_mps(geo, p, i, inp.omega_radps[i], inp.yaw_rate_radps, steer, vy_mps);
            n += 1.0;
        }
    }
    sum / n
}

fn scalar_update(
    x: &mut Vector3<f64>,
    cov: &mut Matrix3<f64>,
    h: &Vector3<f64>,
    innovation: f64,
    r_discrete: f64,
    mask: &[bool; 3],
) {
    let ph = *cov * h;
    let s = h.dot(&ph) + r_discrete;
    let mut k = ph / s;
    if mask.iter().all(|&m| m) {
        // optimal gain: P+ = P - P h h' P / s (symmetric by construction, 9 products)
        *x += k * innovation;
        *cov -= k * ph.transpose();
        return;
    }
    for j in 0..3 {
        if !mask[j] {
            k[j] = 0.0;
        }
    }
    *x += k * innovation;
    let a = Matrix3::identity() - k * h.transpose();
    let joseph = a * *cov * a.transpose() + k * k.transpose() * r_discrete;
    *cov = (joseph + joseph.transpose()) * 0.5;
}

/// One predict/update cycle of length `h_s`.
pub(crate) fn step(p: &Params, geo: &Geometry, st: &mut State, held: &Held, step: &StepSize) {
    let h_s = step.h_s;
    let inp = &held.inputs;
    let fz_n = &held.fz_n;
    let r = inp.yaw_rate_radps;
    let low_speed = st.vx_mps < p.vx_min_mps;
    let mut x = Vector3::new(st.vx_mps, st.vy_mps, st.mu);
    let mut cov = Matrix3::from(st.cov);

    // predict (explicit Euler; h r is tiny, so the transition is accurate to O(h^2))
    let vy_rate = if low_speed { 0.0 } else { -r * x[0] + inp.ay_mps2 };
    x[0] += h_s * (r * x[1] + inp.ax_mps2);
    x[1] += h_s * vy_rate;
    let vy_coupling = if low_speed { 0.0 } else { -h_s * r };
    let phi = Matrix3::new(1.0, h_s * r, 0.0, vy_coupling, 1.0, 0.0, 0.0, 0.0, 1.0);
    let q = Matrix3::from_diagonal(&Vector3::new(p.ekf_q_vx_m2ps3, p.ekf_q_vy_m2ps3, p.ekf_q_mu_1ps));
    cov = phi * cov * phi.transpose() + q * h_s;

    let mut mask = [true, !low_speed, false];
    // One linearization at the prediction serves all three updates; later ones see the
    // earlier corrections to first order. This also keeps the tire model off the
    // critical path of the vx update.
    let x_lin = x;
    let model = (!low_speed).then(|| evaluate(p, geo, fz_n, [x[0], x[1], x[2]], r, &held.steer));

    // wheel-speed vx
    let vx_innovation = wheel_speed_vx_mps(p, geo, inp, &held.steer, x[1]) - x[0];
    scalar_update(
        &mut x,
        &mut cov,
        &Vector3::new(1.0, 0.0, 0.0),
        vx_innovation,
        p.ekf_r_vx_m2s * step.inv_h,
        &mask,
    );

    if let Some(model) = model {
        mask[2] = excitation(p, &model, x_lin[2]) >= p.excitation_threshold;
        let (m1, m2) = measured_generalized_forces(p, st);
        let (yf_meas, yr_meas) = to_axles(p, m1, m2);
        let (yf_pred, yr_pred) = to_axles(p, model.m1_n, model.m2_nm);
        let mut hf = Vector3::zeros();
        let mut hr = Vector3::zeros();
        for k in 0..3 {
            let (f, rr) = to_axles(p, model.dm1[k], model.dm2[k]);
            hf[k] = f;
            hr[k] = rr;
        }
        let innovations = [yf_meas - yf_pred, yr_meas - yr_pred];
        let densities = [axle_noise_density(p, yf_pred), axle_noise_density(p, yr_pred)];
        let mut worst = 0.0f64;
        for a in 0..2 {
            let f = &mut st.innovation_filter[a];
            f.step_gain(innovations[a], step.innovation_gain);
            // std of white noise of this density averaged over tau
            worst = worst.max(f.y.abs() / (densities[a] / INNOVATION_TAU_S).sqrt());
        }
        if mask[2] && worst > INCONSISTENCY_SIGMAS {
            let excess = (worst / INCONSISTENCY_SIGMAS).powi(2) - 1.0;
            cov[(2, 2)] += h_s * p.ekf_q_mu_inconsistent_1ps * excess;
        }
        let yf_now = innovations[0] - hf.dot(&(x - x_lin));
        scalar_update(&mut x, &mut cov, &hf, yf_now, densities[0] * step.inv_h, &mask);
        let yr_now = innovations[1] - hr.dot(&(x - x_lin));
        scalar_update(&mut x, &mut cov, &hr, yr_now, densities[1] * step.inv_h, &mask);
    }

    // the prior is the most the filter may be unsure about mu: never exceed it while gated
    let mu_var_cap = p.mu_init_std * p.mu_init_std;
    if cov[(2, 2)] > mu_var_cap {
        let scale = (mu_var_cap / cov[(2, 2)]).sqrt();
        for j in 0..3 {
            cov[(2, j)] *= scale;
            cov[(j, 2)] *= scale;
        }
    }
    st.vx_mps = x[0];
    st.vy_mps = x[1];
    st.mu = project_mu(p, x[2], st.accel_filter.y);
    st.cov = cov.into();
}
