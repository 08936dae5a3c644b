//! Where the axle updates linearize the tire model, and whether the data carry mu there.

use crate::band::BAND_SIGMAS;
use crate::consider::{self, N_PARAMS};
use crate::kinematics::Geometry;
use crate::lateral::{LateralModel, to_axles};
use crate::params::Params;
use crate::state::State;

/// How far mu's signal in an axle force must exceed what the considered parameter errors
/// can produce there (`mu_signal_exceeds_parameters`).
pub const MU_SIGNAL_OVER_PARAMETERS: f64 = 3.0;

/// Whether either axle's force says more about mu than the declared parameter errors can
/// explain, with the model evaluated at `mu`: mu |dY/dmu| (the force a 100 % change of mu
/// makes) against the standard deviation of the force the parameter errors make, at
/// `MU_SIGNAL_OVER_PARAMETERS` of them.
fn mu_signal_exceeds_parameters(
    geo: &Geometry,
    model: &LateralModel,
    meas: &consider::Measured,
    var_p: &[f64; N_PARAMS],
    mu: f64,
) -> bool {
    let hp = consider::axle_sensitivities(geo, model, meas);
    let (front, rear) = to_axles(geo, model.dm1[2], model.dm2[2]);
    [front, rear].iter().zip(&hp).any(|(h_mu, hp)| {
        let signal = mu * h_mu;
        signal * signal
            >= MU_SIGNAL_OVER_PARAMETERS * MU_SIGNAL_OVER_PARAMETERS * consider::parameter_variance(hp, var_p)
    })
}

/// The tire model the update linearizes, and whether mu may move (consider mode).
///
/// Below the limit the data cannot tell a lower mu from a car whose tires differ from the
/// declared ones, but a model at a mu_hat below the truth is near saturation there: it
/// reads a Cy error as saturation, and vy follows into the saturated solution (a dispersed
/// car in the low-speed turn: vy_est drifted from 0.22 to -0.50 m/s over 8 s, and the band
/// closed on |a|/g = 0.38 with the truth at 0.85). So without evidence about mu the states
/// are fitted to the most linear tire the band allows (mu_hat + `BAND_SIGMAS` sigma) and mu is
/// held. Evidence is any of: the saturation bound behind `mu_informed` is finite (the tires
/// are past their linear range even for a car `bounds::INFORMED_SIGMAS` off in what it declared:
/// mu moves on what it would claim, and at the band's 2 sigma 7-8 % of the dispersed cars
/// learned a wrong mu), the consistency monitor fired on the last step (the data contradict
/// the model beyond those errors), |a| is falling faster than the filters follow (a road
/// change or a slide), or the model at that most linear mu still carries a mu signal above
/// what the parameter errors explain.
///
/// Held, mu may still be anywhere down to |a|/g, where the tires would be saturated: half
/// the axle forces' difference between the two ends is returned as a model error of the
/// axle residuals, so that vy does not follow the linear tire either (a dispersed car at 0.95
/// of a 0.3 road, mu_hat held at 1.0: vy RMSE 0.36 m/s without it, 0.25 with).
pub(super) fn model_and_mu_evidence(
    p: &Params,
    geo: &Geometry,
    st: &State,
    meas: &consider::Measured,
    var_p: &[f64; N_PARAMS],
    (mu_hat, mu_std): (f64, f64),
    evaluate_at: &impl Fn(f64) -> LateralModel,
) -> Linearization {
    // the state's evidence first: it spares the evaluation at the most linear mu
    let informed = st.bounds.inform_mu(p.mu_max);
    if informed || st.filter.inconsistency > 1.0 || st.channels.accel_falling() {
        return Linearization::at_estimate(evaluate_at(mu_hat), mu_hat);
    }
    let mu_linear = (mu_hat + BAND_SIGMAS * mu_std).min(p.mu_max);
    let model_linear = evaluate_at(mu_linear);
    if mu_signal_exceeds_parameters(geo, &model_linear, meas, var_p, mu_linear) {
        return Linearization::at_estimate(evaluate_at(mu_hat), mu_hat);
    }
    // The most saturated tire physics allows (mu = |a|/g) may be the true one: the axle
    // forces the two models disagree on are not a measurement of vy either.
    // (a restored FMU state may hold a mu below mu_min: the bounds must not cross)
    let mu_floor = (st.channels.accel_bound_mps2(true) / p.g_mps2).clamp(p.mu_min, mu_linear.max(p.mu_min));
    let model_floor = evaluate_at(mu_floor);
    let linear = to_axles(geo, model_linear.m1_n, model_linear.m2_nm);
    let floor = to_axles(geo, model_floor.m1_n, model_floor.m2_nm);
    let ambiguity_n = [0.5 * (linear.0 - floor.0), 0.5 * (linear.1 - floor.1)];
    Linearization {
        model: model_linear,
        mu_evidence: false,
        mu: mu_linear,
        ambiguity_n,
    }
}

/// The tire model the axle updates linearize at, and what the data say of mu there.
pub(super) struct Linearization {
    pub model: LateralModel,
    /// whether the data carry mu: only then may the axle updates move it
    pub mu_evidence: bool,
    /// the mu the model is evaluated at: the estimate, or the most linear mu while held
    pub mu: f64,
    /// per axle, half the force the held mu's range leaves open: a model error of its residual
    pub ambiguity_n: [f64; 2],
}

impl Linearization {
    pub(super) fn at_estimate(model: LateralModel, mu_hat: f64) -> Linearization {
        Linearization {
            model,
            mu_evidence: true,
            mu: mu_hat,
            ambiguity_n: [0.0; 2],
        }
    }
}
