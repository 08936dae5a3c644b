//! The uncertainty band [mu_lower, mu_upper] around mu_est.
//!
//! Two parts add in variance:
//! * what the estimator itself still does not know (the EKF's P_mu; 0 in paper mode, which
//!   keeps no covariance);
//! * identifiability: how far mu can move, with vy free to compensate, before the tire
//!   model's fit worsens by more than the assumed relative model error `band_model_error_rel`
//!   plus, on an axle whose tires carry longitudinal force, its combined-slip error.
//!   That is the mu entry of the inverse Fisher information of the two axle residuals,
//!   with a weak prior on vy (extended mode). Paper mode has one residual for two unknowns:
//!   its band is the physical range [|a|/g, mu_max]. In
//!   the linear tire region dF/dmu -> 0 and the band opens to [|a|/g, mu_max]; near
//!   saturation it narrows. docs/design/observer.md explains why this matters: at 0.4-0.8 of the limit a
//!   few percent of model error moves a fit 0.2-0.35 along the weak direction.
//!
//! The half width is two standard deviations (about 95 %), plus a term while mu_hat is
//! still moving. mu_lower never falls below the
//! filtered |a|/g, the bound physics always gives.
//!
//! With car-parameter errors declared, the observer widens this interval to its union with
//! the saturation bounds (`bounds/`), which do not rest on the linearization
//! (docs/design/honest-band.md).

use crate::bounds::doubt::force_floor_n;
use crate::kinematics::Geometry;
use crate::lateral::{LateralModel, to_axles};
use crate::params::Params;

/// Prior on vy in the identifiability computation (extended mode): a vy error larger than
/// this would show in the wheel-speed channel through vx' = r vy; the EKF's vy is within
/// 0.1 m/s rms in the convergence tests, so this keeps a 3x margin.
const VY_PRIOR_STD_MPS: f64 = 0.3;
/// Two standard deviations: about 95 % coverage.
pub const BAND_SIGMAS: f64 = 2.0;
/// Variance of mu permitted by the tire model's own error, given the residuals of
/// `p.estimator`;
/// `combined_slip_error_n` is each axle's combined-slip error
/// (`lateral::combined_slip_error_n`), weighted as in the EKF so that the band doubts an
/// axle exactly when the filter does. `wheel_mu_std`: the wheels' own measurement of mu
/// (`wheel_mu::long_mu_std`), where they give one: its information adds to the axles'.
pub fn identifiability_variance(
    p: &Params,
    geo: &Geometry,
    model: &LateralModel,
    combined_slip_error_n: [f64; 2],
    wheel_mu_std: Option<f64>,
) -> f64 {
    if !p.estimator.is_extended() {
        // One scalar residual for two unknowns: any mu fits with a compensating vy
        // (docs/design/observer.md, defect 2), and paper mode's vy is not otherwise pinned down, so
        // the data bound mu by physics only.
        return f64::INFINITY;
    }
    let floor_n = force_floor_n(p);
    // information matrix on (vy, mu)
    let mut i00 = 1.0 / (VY_PRIOR_STD_MPS * VY_PRIOR_STD_MPS);
    let mut i01 = 0.0;
    let mut i11 = 0.0;
    let mut add = |force_n: f64, combined_n: f64, d_vy: f64, d_mu: f64| {
        let sigma_n = p.band_model_error_rel * force_n.abs() + floor_n + combined_n;
        let w = 1.0 / (sigma_n * sigma_n);
        i00 += w * d_vy * d_vy;
        i01 += w * d_vy * d_mu;
        i11 += w * d_mu * d_mu;
    };
    let (yf, yr) = to_axles(geo, model.m1_n, model.m2_nm);
    let (yf_vy, yr_vy) = to_axles(geo, model.dm1[1], model.dm2[1]);
    let (yf_mu, yr_mu) = to_axles(geo, model.dm1[2], model.dm2[2]);
    let [combined_f, combined_r] = combined_slip_error_n.map(|e| p.combined_slip_error_weight * e);
    add(yf, combined_f, yf_vy, yf_mu);
    add(yr, combined_r, yr_vy, yr_mu);
    if let Some(std) = wheel_mu_std {
        i11 += 1.0 / (std * std);
    }
    let det = i00 * i11 - i01 * i01;
    if det <= f64::MIN_POSITIVE || !det.is_finite() {
        f64::INFINITY
    } else {
        i00 / det
    }
}

/// While mu_hat still moves it has not converged, whatever the covariance says (an EKF
/// started far off is overconfident on the way): the band also spans the distance mu_hat
/// would travel in this time at its current (filtered) rate.
const MU_RATE_HORIZON_S: f64 = 1.0;

/// (mu_lower, mu_upper): contains `mu_hat`, within [mu_min, mu_max], lower >= |a|/g.
pub fn band(p: &Params, mu_hat: f64, variance: f64, mu_rate_1ps: f64, accel_mag_mps2: f64) -> (f64, f64) {
    let half = BAND_SIGMAS * variance.max(0.0).sqrt() + MU_RATE_HORIZON_S * mu_rate_1ps.abs();
    let physical = (accel_mag_mps2 / p.g_mps2).clamp(p.mu_min, p.mu_max);
    let lower = (mu_hat - half).max(physical).max(p.mu_min).min(mu_hat);
    let upper = (mu_hat + half).min(p.mu_max).max(mu_hat);
    (lower, upper)
}
