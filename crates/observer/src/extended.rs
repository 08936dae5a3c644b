//! Extended mode: an EKF on x = [vx, vy, mu, b, c] whose measurements are the wheel-speed vx
//! and the front- and rear-axle lateral forces (docs/design/observer.md, defect 3). b is a constant
//! offset of the lateral accelerometer; it is estimated only when
//! `ekf_ay_bias_init_std_mps2 > 0` (otherwise its variance is 0 and it stays 0). c scales
//! the declared cornering stiffness; it is estimated only when `ekf_cy_factor_init_std > 0`
//! (otherwise it stays 1). With both off the filter is exactly the three-state one.
//!
//! Process (eq 1, mu' = 0 + random walk, b' = 0 + random walk):
//! vx' = r vy + ax,  vy' = -r vx + (ay - b).
//! The measured M1 contains m ay, hence m b: the model side of the M1 residual is
//! M1(vx, vy, mu) + m b. b is learned only while driving straight and held as known in
//! turns (see `step`).
//! Measurements:
//!   * vx from the selected wheels by exact rolling kinematics (`wheel_speed_vx_exact_mps`);
//!   * M1 = m ay - sum Fx sin d and M2 = Iz r' - sum (x sin d - y cos d) Fx, with r'
//!     the causal filtered yaw acceleration and Fx from the wheel dynamics (eq 11); mapped to axle forces (Yf, Yr) and compared with
//!     the tire model at the estimate (`lateral.rs`). Two residuals separate vy from mu
//!     wherever the axles are not equally saturated, which one residual (paper) cannot.
//!
//! The measured M1/M2 pass through the same second-order filter, so they share one lag,
//! and so does the model they are compared with (`lagged_model`).
//! The three scalar measurements are applied sequentially (their noises are taken as
//! independent), which needs no matrix inverse. While the excitation is below the
//! threshold the mu row of each gain is zeroed (mu held, not informed); the Joseph form
//! keeps the covariance right for such a deliberately suboptimal gain.

use crate::band::BAND_SIGMAS;
use crate::consider::{self, CrossCov, N_PARAMS};
use crate::filters::{SecondOrderCoeffs, SecondOrderLowPass};
use crate::kinematics::Geometry;
use crate::lateral::{LateralModel, combined_slip_error_n, evaluate_scaled, is_excited, to_axles};
use crate::params::Params;
use crate::state::State;
use crate::step::{Held, INNOVATION_TAU_S, StepSize, project_mu};
use crate::wheel_speed;

/// The tire-model error is not white: it persists for as long as the manoeuvre does. Its
/// variance is converted to a noise density with this correlation time so that averaging
/// over many samples cannot make the filter trust the model beyond what it is worth.
pub const MODEL_ERROR_CORR_S: f64 = 0.1;

/// Driving straight, for learning the accelerometer offset: |yaw rate| and every steering
/// angle below these.
const STRAIGHT_YAW_RATE_RADPS: f64 = 0.01;
const STRAIGHT_STEER_RAD: f64 = 0.005;

/// Initial standard deviations of vx and vy after seeding.
pub const VX_INIT_STD_MPS: f64 = 0.5;
pub const VY_INIT_STD_MPS: f64 = 0.5;

/// When an axle innovation, low-passed with `step::INNOVATION_TAU_S`, exceeds this many
/// of its expected standard deviations, the data
/// contradict the model at the current mu: typically mu_hat is far off in a region where
/// the linearization is flat (e.g. mu_hat = 1 on a 0.3 road: the model thinks the tires are
/// linear and dF/dmu is tiny), and the EKF would otherwise become confident at the wrong
/// value. The mu variance is then re-inflated (`ekf_q_mu_inconsistent_1ps`).
pub const INCONSISTENCY_SIGMAS: f64 = 3.0;

/// Continuous noise density of one axle-force measurement, N^2 s: the floor, the relative
/// tire-model error and the axle's combined-slip error (`lateral::combined_slip_error_n`).
pub fn axle_noise_density(p: &Params, axle_force_n: f64, combined_slip_error_n: f64) -> f64 {
    let model_n = p.model_error_rel * axle_force_n;
    let combined_n = p.combined_slip_error_weight * combined_slip_error_n;
    p.ekf_r_fy_n2s + (model_n * model_n + combined_n * combined_n) * MODEL_ERROR_CORR_S
}

/// Measured (M1, M2) from the filtered channels; Fx enters through the wheel dynamics,
/// Fx = (T - B omega)/Reff - (Iw/Reff) omega' (`step.rs`, `fx_terms`).
pub fn measured_generalized_forces(p: &Params, st: &State) -> (f64, f64) {
    let inertia = p.iw_kgm2 / p.reff_m;
    let m1 = st.channels.lateral.y + inertia * st.channels.lateral_speed.dy;
    let fx_moment = st.channels.fx_moment.y - inertia * st.channels.moment_speed.dy;
    let m2 = p.iz_kgm2 * st.channels.yaw.dy - fx_moment;
    (m1, m2)
}

/// The model's (M1, M2) at the estimate through the filter of the measured channels, one
/// step on. Both sides of an innovation then carry the same lag: compared unfiltered, while
/// the forces rise (a steering ramp or step) the lagged measurement reads as less force than
/// the model gives, and the filter answered with a lower mu (5.4's dip to 0.30 at the first
/// excitation) and a vy that lagged the slide. After an update `shift_lagged_model` moves the
/// filtered model at once by the update's linear effect, as if the corrected estimate had
/// been the trajectory, so the lag acts on what the inputs drive and stays out of the
/// correction loop (inside it, mu oscillated by +-0.04 at 5 Hz in 5.3).
pub fn lagged_model(st: &mut State, model: &LateralModel, c: &SecondOrderCoeffs) -> (f64, f64) {
    let [m1, m2] = &mut st.channels.model;
    m1.step_with(model.m1_n, c);
    m2.step_with(model.m2_nm, c);
    (m1.y, m2.y)
}

/// See `lagged_model`: the estimate moved by `dx` (vx, vy, mu, Cy factor) in an update.
pub fn shift_lagged_model(st: &mut State, model: &LateralModel, dx: [f64; 4]) {
    let effect = |d: &[f64; 3], d_cy: f64| d[0] * dx[0] + d[1] * dx[1] + d[2] * dx[2] + d_cy * dx[3];
    st.channels.model[0].y += effect(&model.dm1, model.dm1_cy);
    st.channels.model[1].y += effect(&model.dm2, model.dm2_cy);
}

/// Restarts the lagged model on the measured channels (zero innovation): at seeding, and
/// while the low-speed guard keeps the model unevaluated.
pub fn reset_lagged_model(p: &Params, st: &mut State) {
    st.channels.model_mu = 0.0;
    let (m1, m2) = measured_generalized_forces(p, st);
    st.channels.model = [SecondOrderLowPass::settled(m1), SecondOrderLowPass::settled(m2)];
}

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
fn drift_vx_doubt(p: &Params, st: &mut State, weight: f64, h_s: f64) {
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
fn learn_ax_offset(p: &Params, st: &mut State, innovation_mps: f64, weight: f64, h_s: f64) {
    if p.ax_offset_learn_time_s <= 0.0 || weight < AX_OFFSET_LEARN_WEIGHT || st.filter.vx_mps < p.vx_min_mps {
        return;
    }
    let tau_s = (p.ekf_r_vx_m2s / p.ekf_q_vx_m2ps3.max(f64::MIN_POSITIVE)).sqrt();
    let innovation_mps = innovation_mps.clamp(-AX_OFFSET_MAX_INNOVATION_MPS, AX_OFFSET_MAX_INNOVATION_MPS);
    st.filter.ax_bias_mps2 -= h_s * innovation_mps / (tau_s * p.ax_offset_learn_time_s);
}

/// How long an error of the longitudinal mu measurement persists: the saturation hold's
/// release time. Its error is mostly the slip stiffness's, which lasts far longer; a shorter
/// time lets the wheels' biased nominal mu hold mu_est off the truth in a turn at the
/// limit for longer than the floors allow (measurements: docs/design/braking.md).
const LONG_MU_CORRELATION_S: f64 = 0.1;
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

/// States: vx, vy, mu, the accelerometer offset b, the cornering-stiffness factor.
const N: usize = consider::N_STATES;
type Vector = [f64; N];
type Matrix = [[f64; N]; N];

/// Bounds of the cornering-stiffness factor: a tire off by more than 2x is not a tuning
/// question, and the bound keeps a diverging factor from zeroing the model's slope.
const CY_FACTOR_MIN: f64 = 0.5;
const CY_FACTOR_MAX: f64 = 2.0;

fn dot(a: &Vector, b: &Vector) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4]
}

/// P -> Phi P Phi' + Q h for Phi = I except Phi[0][1] = a, Phi[1][0] = b, Phi[1][3] = c
/// (written out: the generic products were a third of the cycle's cost).
fn predict_covariance(cov: &mut Matrix, a: f64, b: f64, c: f64, q_h: &Vector) {
    let p = *cov;
    // rows of Phi P
    let m0: Vector = std::array::from_fn(|k| p[0][k] + a * p[1][k]);
    let m1: Vector = std::array::from_fn(|k| b * p[0][k] + p[1][k] + c * p[3][k]);
    let (m2, m3, m4) = (p[2], p[3], p[4]);
    let p00 = m0[0] + a * m0[1] + q_h[0];
    let p01 = b * m0[0] + m0[1] + c * m0[3];
    let p11 = b * m1[0] + m1[1] + c * m1[3] + q_h[1];
    let (p02, p03, p04, p12, p13, p14) = (m0[2], m0[3], m0[4], m1[2], m1[3], m1[4]);
    let (p22, p23, p24, p33, p34) = (m2[2] + q_h[2], m2[3], m2[4], m3[3] + q_h[3], m3[4]);
    let p44 = m4[4] + q_h[4];
    *cov = [
        [p00, p01, p02, p03, p04],
        [p01, p11, p12, p13, p14],
        [p02, p12, p22, p23, p24],
        [p03, p13, p23, p33, p34],
        [p04, p14, p24, p34, p44],
    ];
}

/// One scalar measurement update of the first `M` states. A state whose row and column of P
/// are zero (the offset while off or set aside, the stiffness factor while off) has gain 0
/// and adds exactly 0 to every term, so leaving trailing ones out gives the same bits: `M` =
/// 3 with both off saves two thirds of the work of the 5x5 loops (this update was the
/// largest single cost of a sub-step).
fn scalar_update<const M: usize>(
    x: &mut Vector,
    cov: &mut Matrix,
    h: &Vector,
    innovation: f64,
    r_discrete: f64,
    mask: &[bool; N],
) {
    let mut ph = [0.0; N];
    for i in 0..M {
        ph[i] = consider::dot_first::<M>(&cov[i], h);
    }
    // for a positive semi-definite P the innovation variance is >= r; the floor keeps a
    // covariance damaged by a foreign state from dividing by ~0
    let inv_s = 1.0 / (consider::dot_first::<M>(h, &ph) + r_discrete).max(r_discrete);
    let mut k: Vector = std::array::from_fn(|i| ph[i] * inv_s);
    if mask[..M].iter().all(|&m| m) {
        // optimal gain: P+ = P - P h h' P / s (symmetric by construction)
        for i in 0..M {
            x[i] += k[i] * innovation;
            for j in 0..M {
                cov[i][j] -= k[i] * ph[j];
            }
        }
        return;
    }
    for j in 0..M {
        if !mask[j] {
            k[j] = 0.0;
        }
        x[j] += k[j] * innovation;
    }
    // Joseph form for the masked (suboptimal) gain, (I - k h') P (I - k h')' + k r k', written
    // out: P - k ph' - ph k' + (h'ph + r) k k' (ph = P h)
    let c = consider::dot_first::<M>(h, &ph) + r_discrete;
    consider::masked_covariance_update::<M>(cov, &k, &ph, c);
}

/// The filter during one step: the state with its covariance and its cross-covariance
/// with the considered car parameters (all zero while none is).
struct Ekf<'a> {
    x: Vector,
    cov: Matrix,
    cross: CrossCov,
    /// 3, 4 or 5: the states whose rows of P may be non-zero (the offset's and the
    /// factor's stay zero while they are not learned)
    m_states: usize,
    /// the considered parameters' variances; None while nothing is considered
    considered: Option<&'a [f64; N_PARAMS]>,
}

/// One scalar measurement y = h'x + hp'p + v: its innovation, the variance of v at this
/// step, and the states it may correct.
struct Scalar<'a> {
    h: &'a Vector,
    hp: &'a [f64; N_PARAMS],
    innovation: f64,
    r_discrete: f64,
    mask: &'a [bool; N],
}

impl Ekf<'_> {
    /// The scalar update over the first `m_states` states: the plain one while no car
    /// parameter is considered (`hp` and `cross` are then all zero and stay so), the
    /// consider update otherwise.
    #[inline(always)]
    fn update(&mut self, y: &Scalar) {
        let (x, cov, cross) = (&mut self.x, &mut self.cov, &mut self.cross);
        let (h, hp, innovation, r, mask) = (y.h, y.hp, y.innovation, y.r_discrete, y.mask);
        match (self.considered, self.m_states) {
            (None, 5) => scalar_update::<5>(x, cov, h, innovation, r, mask),
            (None, 4) => scalar_update::<4>(x, cov, h, innovation, r, mask),
            (None, _) => scalar_update::<3>(x, cov, h, innovation, r, mask),
            (Some(var_p), 5) => consider::scalar_update::<5>(x, cov, cross, h, hp, var_p, innovation, r, mask),
            (Some(var_p), 4) => consider::scalar_update::<4>(x, cov, cross, h, hp, var_p, innovation, r, mask),
            (Some(var_p), _) => consider::scalar_update::<3>(x, cov, cross, h, hp, var_p, innovation, r, mask),
        }
    }

    /// mu's variance no larger than `cap`: its row and column of P and its cross-covariance
    /// scaled down together, which keeps P a covariance.
    fn cap_mu_variance(&mut self, cap: f64) {
        if self.cov[2][2] > cap {
            let scale = (cap / self.cov[2][2]).sqrt();
            for j in 0..N {
                self.cov[2][j] *= scale;
                self.cov[j][2] *= scale;
            }
            for c in &mut self.cross[2] {
                *c *= scale;
            }
        }
    }
}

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

/// The lagged model follows one evaluation point; when that point moves by more than this
/// (the switch between the most linear mu and mu_hat), the filter is moved with it.
const MODEL_MU_SHIFT: f64 = 0.01;

/// Moves the lagged model to the model at `mu_eval` when the evaluation point jumped, by the
/// exact difference of the two models now, as if it had always been evaluated there: left
/// to the filter, the switch read as a force deficit and dragged mu_hat 0.3 below the truth
/// in a fast steering step.
fn move_lagged_model_to(
    st: &mut State,
    model: &LateralModel,
    mu_eval: f64,
    evaluate_at: &impl Fn(f64) -> LateralModel,
) {
    if st.channels.model_mu == 0.0 {
        st.channels.model_mu = mu_eval;
    } else if (mu_eval - st.channels.model_mu).abs() > MODEL_MU_SHIFT {
        let before = evaluate_at(st.channels.model_mu);
        st.channels.model[0].y += model.m1_n - before.m1_n;
        st.channels.model[1].y += model.m2_nm - before.m2_nm;
        st.channels.model_mu = mu_eval;
    }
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
fn model_and_mu_evidence(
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
struct Linearization {
    model: LateralModel,
    /// whether the data carry mu: only then may the axle updates move it
    mu_evidence: bool,
    /// the mu the model is evaluated at: the estimate, or the most linear mu while held
    mu: f64,
    /// per axle, half the force the held mu's range leaves open: a model error of its residual
    ambiguity_n: [f64; 2],
}

impl Linearization {
    fn at_estimate(model: LateralModel, mu_hat: f64) -> Linearization {
        Linearization {
            model,
            mu_evidence: true,
            mu: mu_hat,
            ambiguity_n: [0.0; 2],
        }
    }
}

/// One predict/update cycle of length `h_s`.
pub(crate) fn step(p: &Params, geo: &Geometry, st: &mut State, held: &Held, step: &StepSize) {
    let h_s = step.h_s;
    let inp = &held.inputs;
    let fz_n = &held.fz_n;
    let r = inp.yaw_rate_radps;
    let low_speed = st.filter.vx_mps < p.vx_min_mps;
    let bias_on = p.ekf_ay_bias_init_std_mps2 > 0.0;
    let cy_on = p.ekf_cy_factor_init_std > 0.0;
    let var_p = consider::variances(p);
    let considered = (!p.uncertainty.is_none()).then_some(&var_p);
    // The offset is learned only while driving straight, where nothing but an offset can
    // explain a lateral acceleration. In a turn a slowly growing vy looks the same for
    // seconds (a slide after a road change), and that must stay vy's and mu's: there the
    // learned offset is applied as known, the filter is the three-state one on ay - b, and
    // b's own variance is set aside (growing by its random walk) until the next straight.
    let learn_bias = bias_on
        && !low_speed
        && r.abs() < STRAIGHT_YAW_RATE_RADPS
        && inp.delta_rad.iter().all(|d| d.abs() < STRAIGHT_STEER_RAD);
    let mut ekf = Ekf {
        x: [
            st.filter.vx_mps,
            st.filter.vy_mps,
            st.filter.mu,
            st.filter.ay_bias_mps2,
            st.filter.cy_factor,
        ],
        cov: st.filter.cov,
        cross: st.filter.cross_cov,
        m_states: if cy_on {
            5
        } else if learn_bias {
            4
        } else {
            3
        },
        considered,
    };
    let set_aside_bias_var = if bias_on && !learn_bias {
        let var = ekf.cov[3][3];
        for j in 0..N {
            ekf.cov[3][j] = 0.0;
            ekf.cov[j][3] = 0.0;
        }
        ekf.cross[3] = [0.0; N_PARAMS];
        Some(var)
    } else {
        None
    };

    // predict (explicit Euler; h r is tiny, so the transition is accurate to O(h^2))
    let vy_rate = if low_speed {
        0.0
    } else {
        -r * ekf.x[0] + (inp.ay_mps2 - ekf.x[3])
    };
    ekf.x[0] += h_s * (r * ekf.x[1] + inp.ax_mps2 - st.filter.ax_bias_mps2);
    ekf.x[1] += h_s * vy_rate;
    let vy_coupling = if low_speed { 0.0 } else { -h_s * r };
    let bias_coupling = if learn_bias { -h_s } else { 0.0 };
    let q_bias = if learn_bias { p.ekf_q_ay_bias_m2ps5 * h_s } else { 0.0 };
    let q_cy = if cy_on { p.ekf_q_cy_factor_1ps * h_s } else { 0.0 };
    let q_h = [
        p.ekf_q_vx_m2ps3 * h_s,
        p.ekf_q_vy_m2ps3 * h_s,
        p.ekf_q_mu_1ps * h_s,
        q_bias,
        q_cy,
    ];
    predict_covariance(&mut ekf.cov, h_s * r, vy_coupling, bias_coupling, &q_h);
    if considered.is_some() {
        consider::predict(&mut ekf.cross, h_s * r, vy_coupling, bias_coupling);
    }

    // With b's variance 0 (off, or set aside) its gain is 0 whatever the mask says; `true`
    // then keeps the optimal-gain path of the three-state filter.
    let mut mask = [true, !low_speed, false, true, !low_speed];
    // One linearization at the prediction serves all three updates; later ones see the
    // earlier corrections to first order. This also keeps the tire model off the
    // critical path of the vx update.
    let x_lin = ekf.x;
    let evaluate_at = |mu: f64| {
        evaluate_scaled(
            p,
            geo,
            fz_n,
            &held.dfz_dcg_npm,
            [ekf.x[0], ekf.x[1], mu],
            r,
            &held.steer,
            ekf.x[4],
        )
    };
    let meas = considered.map(|_| {
        consider::Measured::new(
            p,
            inp.ay_mps2,
            st.channels.yaw.dy,
            &st.channels.filtered_fx_n(),
            &held.steer,
        )
    });
    let (model, mu_evidence, ambiguity_n) = if low_speed {
        (None, false, [0.0; 2])
    } else {
        match (considered, &meas) {
            (Some(var_p), Some(meas)) => {
                let mu = (ekf.x[2], ekf.cov[2][2].max(0.0).sqrt());
                let at = model_and_mu_evidence(p, geo, st, meas, var_p, mu, &evaluate_at);
                move_lagged_model_to(st, &at.model, at.mu, &evaluate_at);
                (Some(at.model), at.mu_evidence, at.ambiguity_n)
            }
            _ => (Some(evaluate_at(ekf.x[2])), true, [0.0; 2]),
        }
    };

    // wheel-speed vx from the wheels that roll freely enough to measure it; with none,
    // vx follows the accelerometer alone (no considered parameter enters it)
    let mu_floor = wheel_speed::guaranteed_mu(p, st, considered.is_some());
    let forces = wheel_speed::WheelForces::of(p, st, fz_n, mu_floor);
    let wheels = wheel_speed::measure(p, geo, inp, &held.steer, ekf.x[1], &forces);
    drift_vx_doubt(p, st, wheels.weight, h_s);
    if wheels.weight > 0.0 {
        let vx_innovation = wheels.vx_mps - ekf.x[0];
        st.filter
            .vx_wheel_gap_filter
            .step_gain(vx_innovation, step.innovation_gain);
        learn_ax_offset(p, st, vx_innovation, wheels.weight, h_s);
        ekf.update(&Scalar {
            h: &[1.0, 0.0, 0.0, 0.0, 0.0],
            hp: &[0.0; N_PARAMS],
            innovation: vx_innovation,
            r_discrete: p.ekf_r_vx_m2s * step.inv_h / wheels.weight,
            mask: &mask,
        });
    }

    if let Some(model) = model {
        // The wheels measure vx to a few cm/s; a tire model known to 10 % must not move it:
        // a vx pulled off the wheels to explain a wrong tire is integrated by r into vy
        // (0.2 m/s off the wheels in the low-speed turn on a dispersed car). With nothing
        // considered the filter stays the one the user had.
        mask[0] = considered.is_none();
        mask[2] = mu_evidence && is_excited(p, &model, x_lin[2]);
        let (m1, m2) = measured_generalized_forces(p, st);
        let (yf_meas, yr_meas) = to_axles(geo, m1, m2);
        let (m1_model, m2_model) = lagged_model(st, &model, &step.filter);
        let (yf_model, yr_model) = to_axles(geo, m1_model, m2_model);
        let mut hf = [0.0; N];
        let mut hr = [0.0; N];
        for k in 0..3 {
            let (f, rr) = to_axles(geo, model.dm1[k], model.dm2[k]);
            hf[k] = f;
            hr[k] = rr;
        }
        // the offset enters the measured M1 as m b
        if bias_on {
            (hf[3], hr[3]) = to_axles(geo, p.m_kg, 0.0);
        }
        if cy_on {
            (hf[4], hr[4]) = to_axles(geo, model.dm1_cy, model.dm2_cy);
        }
        let (yf_pred, yr_pred) = (yf_model + hf[3] * x_lin[3], yr_model + hr[3] * x_lin[3]);
        let innovations = [yf_meas - yf_pred, yr_meas - yr_pred];
        let combined = combined_slip_error_n(
            &held.grip_loads_n,
            x_lin[2].max(p.mu_min),
            &st.channels.filtered_fx_n(),
            &st.bounds.wheel_mu,
        );
        let densities = [
            axle_noise_density(p, yf_pred, combined[0]) + ambiguity_n[0] * ambiguity_n[0] * MODEL_ERROR_CORR_S,
            axle_noise_density(p, yr_pred, combined[1]) + ambiguity_n[1] * ambiguity_n[1] * MODEL_ERROR_CORR_S,
        ];
        let hp = match &meas {
            Some(meas) => consider::axle_sensitivities(geo, &model, meas),
            None => [[0.0; N_PARAMS]; 2],
        };
        // squared normalized mean innovation: the std of white noise of this density
        // averaged over tau is sqrt(density / tau); a parameter error does not average out
        let mut worst_sq = 0.0f64;
        for a in 0..2 {
            let f = &mut st.filter.innovation_filter[a];
            f.step_gain(innovations[a], step.innovation_gain);
            let expected = match considered {
                Some(var_p) => densities[a] + INNOVATION_TAU_S * consider::parameter_variance(&hp[a], var_p),
                None => densities[a],
            };
            worst_sq = worst_sq.max(f.y * f.y * INNOVATION_TAU_S / expected);
        }
        let limit_sq = INCONSISTENCY_SIGMAS * INCONSISTENCY_SIGMAS;
        st.filter.inconsistency = worst_sq / limit_sq;
        if mask[2] && worst_sq > limit_sq {
            let excess = worst_sq / limit_sq - 1.0;
            ekf.cov[2][2] += h_s * p.ekf_q_mu_inconsistent_1ps * excess;
        }
        let moved = |now: &Vector| -> Vector { std::array::from_fn(|k| now[k] - x_lin[k]) };
        let yf_now = innovations[0] - dot(&hf, &moved(&ekf.x));
        let r_front = densities[0] * step.inv_h;
        ekf.update(&Scalar {
            h: &hf,
            hp: &hp[0],
            innovation: yf_now,
            r_discrete: r_front,
            mask: &mask,
        });
        let yr_now = innovations[1] - dot(&hr, &moved(&ekf.x));
        let r_rear = densities[1] * step.inv_h;
        ekf.update(&Scalar {
            h: &hr,
            hp: &hp[1],
            innovation: yr_now,
            r_discrete: r_rear,
            mask: &mask,
        });
    }

    // The wheels' slip and force (`bounds::wheels::longitudinal_bounds`) measure mu once they bound it
    // from above: mu at the nominal slip stiffness, with the 2-sigma bounds' half width
    // (`long_mu_std`) as a 2-sigma error that does not average out within
    // `LONG_MU_CORRELATION_S` (in a straight stop nothing else measures mu; in a turn it
    // joins the axles' residuals).
    if let Some(sigma) = long_mu_std(p, st).filter(|_| considered.is_some() && !low_speed) {
        let innovation = st.bounds.wheels_mu_nominal - ekf.x[2];
        ekf.update(&Scalar {
            h: &[0.0, 0.0, 1.0, 0.0, 0.0],
            hp: &[0.0; N_PARAMS],
            innovation,
            r_discrete: sigma * sigma * LONG_MU_CORRELATION_S * step.inv_h,
            mask: &[false, false, true, false, false],
        });
    }

    // the prior is the most the filter may be unsure about mu: never exceed it while gated
    let mu_var_cap = p.mu_init_std * p.mu_init_std;
    ekf.cap_mu_variance(mu_var_cap);
    st.filter.vx_mps = ekf.x[0];
    st.filter.vy_mps = ekf.x[1];
    st.filter.mu = project_mu(p, geo, ekf.x[2], st.channels.accel_bound_mps2(considered.is_some()));
    st.filter.ay_bias_mps2 = ekf.x[3];
    st.filter.cy_factor = ekf.x[4].clamp(CY_FACTOR_MIN, CY_FACTOR_MAX);
    // the update's effect on the lagged model, with mu and the factor as stored (projected)
    match model {
        Some(model) => {
            let [m1, m2] = &mut st.channels.linear;
            m1.step_with(model.linear_m1_n, &step.filter);
            m2.step_with(model.linear_m2_nm, &step.filter);
            let moved_by = [
                st.filter.vx_mps - x_lin[0],
                st.filter.vy_mps - x_lin[1],
                st.filter.mu - x_lin[2],
                st.filter.cy_factor - x_lin[4],
            ];
            shift_lagged_model(st, &model, moved_by);
            // that shift moved the lagged model's mu with mu_hat
            if st.channels.model_mu != 0.0 {
                st.channels.model_mu += moved_by[2];
            }
        }
        None => {
            reset_lagged_model(p, st);
            st.channels.linear = Default::default();
        }
    }
    if let Some(var) = set_aside_bias_var {
        ekf.cov[3][3] = var + p.ekf_q_ay_bias_m2ps5 * h_s;
    }
    st.filter.cov = ekf.cov;
    st.filter.cross_cov = ekf.cross;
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

    /// With nothing considered the plain update is the consider update (which its own test
    /// checks against the joint Joseph update), masked or not.
    #[test]
    fn the_plain_update_is_the_consider_update_without_parameters() {
        let mut cov = [[0.0; N]; N];
        for i in 0..N {
            for j in 0..N {
                cov[i][j] = 0.2 * (1.0 + (i * j) as f64) / (1.0 + (i + j) as f64);
            }
            cov[i][i] += 1.0 + 0.3 * i as f64;
        }
        let h = [0.4, -1.2, 2.0, 0.3, 0.7];
        for mask in [
            [true; N],
            [false, true, true, true, true],
            [true, true, false, true, false],
        ] {
            let (mut x, mut c) = ([0.0; N], cov);
            scalar_update::<N>(&mut x, &mut c, &h, 1.5, 0.3, &mask);
            let (mut x_ref, mut c_ref, mut cross) = ([0.0; N], cov, [[0.0; N_PARAMS]; N]);
            let none = [0.0; N_PARAMS];
            consider::scalar_update::<N>(&mut x_ref, &mut c_ref, &mut cross, &h, &none, &none, 1.5, 0.3, &mask);
            for i in 0..N {
                assert!((x[i] - x_ref[i]).abs() < 1e-12, "x[{i}] {mask:?}");
                for j in 0..N {
                    assert!((c[i][j] - c_ref[i][j]).abs() < 1e-12, "P[{i}][{j}] {mask:?}");
                    // the masked form is symmetric to the bit, the optimal one to rounding
                    if mask.contains(&false) {
                        assert_eq!(c[i][j], c[j][i], "P symmetric {mask:?}");
                    }
                }
            }
        }
    }
}
