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
//! The scalar measurements (and, while parameters are considered, the wheels' mu) are
//! applied sequentially (their noises are taken as independent), which needs no matrix
//! inverse. While the excitation is below the
//! threshold the mu row of each gain is zeroed (mu held, not informed); the Joseph form
//! keeps the covariance right for such a deliberately suboptimal gain.

//!
//! One cycle (`step`) runs these phases in order: `Cycle::filter` (the state into an
//! `ekf::Ekf`), `Cycle::set_aside_bias` (in a turn), `Cycle::predict`,
//! `Cycle::linearize` (`linearization.rs`, with the lagged model moved along, `lagged.rs`),
//! `Cycle::update_vx` (the wheels, `vx.rs`), `Cycle::update_axles`, `Cycle::update_wheels_mu`
//! (`wheel_mu.rs`) and `Cycle::store`.

mod ax_offset;
mod ekf;
mod lagged;
mod linearization;
mod vx;
mod wheel_mu;

pub use ax_offset::AxOffset;
pub use lagged::{lagged_model, reset_lagged_model, shift_lagged_model};
pub use linearization::MU_SIGNAL_OVER_PARAMETERS;
pub(crate) use wheel_mu::long_mu_std;

use crate::consider::{self, N_PARAMS};
use crate::kinematics::Geometry;
use crate::lateral::{LateralModel, combined_slip_error_n, evaluate_scaled, is_excited, to_axles};
use crate::params::Params;
use crate::state::State;
use crate::step::{Held, INNOVATION_TAU_S, StepSize, project_mu};
use crate::wheel_speed;
use ekf::{Ekf, N, Scalar, Transition, Vector, dot};
use linearization::{Linearization, model_and_mu_evidence};
use wheel_mu::LONG_MU_CORRELATION_S;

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

/// Bounds of the cornering-stiffness factor: a tire off by more than 2x is not a tuning
/// question, and the bound keeps a diverging factor from zeroing the model's slope.
const CY_FACTOR_MIN: f64 = 0.5;
const CY_FACTOR_MAX: f64 = 2.0;

/// What one predict/update cycle reads besides the state: the car, the held inputs, the
/// step, and which of the filter's optional parts are on.
struct Cycle<'a> {
    p: &'a Params,
    geo: &'a Geometry,
    held: &'a Held,
    step: &'a StepSize,
    /// below vx_min: vy, the model and the wheels' mu are left alone
    low_speed: bool,
    /// the ay offset is a state (`ekf_ay_bias_init_std_mps2 > 0`), and it is learned in
    /// this cycle (driving straight)
    bias_on: bool,
    learn_bias: bool,
    /// the Cy factor is a state (`ekf_cy_factor_init_std > 0`)
    cy_on: bool,
    /// the considered parameters' variances; None while nothing is considered
    considered: Option<&'a [f64; N_PARAMS]>,
}

impl<'a> Cycle<'a> {
    /// The offset is learned only while driving straight, where nothing but an offset can
    /// explain a lateral acceleration. In a turn a slowly growing vy looks the same for
    /// seconds (a slide after a road change), and that must stay vy's and mu's: there the
    /// learned offset is applied as known, the filter is the three-state one on ay - b, and
    /// b's own variance is set aside (growing by its random walk) until the next straight.
    fn new(
        p: &'a Params,
        geo: &'a Geometry,
        held: &'a Held,
        step: &'a StepSize,
        vx_mps: f64,
        var_p: &'a [f64; N_PARAMS],
    ) -> Cycle<'a> {
        let inp = &held.inputs;
        let low_speed = vx_mps < p.vx_min_mps;
        let bias_on = p.ekf_ay_bias_init_std_mps2 > 0.0;
        let learn_bias = bias_on
            && !low_speed
            && inp.yaw_rate_radps.abs() < STRAIGHT_YAW_RATE_RADPS
            && inp.delta_rad.iter().all(|d| d.abs() < STRAIGHT_STEER_RAD);
        Cycle {
            p,
            geo,
            held,
            step,
            low_speed,
            bias_on,
            learn_bias,
            cy_on: p.ekf_cy_factor_init_std > 0.0,
            considered: (!p.uncertainty.is_none()).then_some(var_p),
        }
    }

    /// The state as the filter works on it, over the states that are on.
    #[inline(always)]
    fn filter(&self, st: &State) -> Ekf<'a> {
        let f = &st.filter;
        // With the offset state on, the offset is the bank while driving straight, learned,
        // and the considered bank is what a turn adds to it (a bend's superelevation): it
        // starts with each turn and counts for nothing on a straight, where it would only
        // blur what the offset learns.
        let (process, process_var_m2ps4) = if self.learn_bias {
            ([0.0; N], 0.0)
        } else {
            (f.cross_process, self.p.uncertainty.accel_y_mps2.powi(2))
        };
        Ekf {
            x: [f.vx_mps, f.vy_mps, f.mu, f.ay_bias_mps2, f.cy_factor],
            cov: f.cov,
            cross: f.cross_cov,
            m_states: if self.cy_on {
                5
            } else if self.learn_bias {
                4
            } else {
                3
            },
            considered: self.considered,
            process,
            process_var_m2ps4,
        }
    }

    /// In a turn the offset's variance is set aside: returned, to be restored by `store`.
    #[inline(always)]
    fn set_aside_bias(&self, ekf: &mut Ekf) -> Option<f64> {
        if self.bias_on && !self.learn_bias {
            let var = ekf.cov[3][3];
            for j in 0..N {
                ekf.cov[3][j] = 0.0;
                ekf.cov[j][3] = 0.0;
            }
            ekf.cross[3] = [0.0; N_PARAMS];
            ekf.process[3] = 0.0;
            Some(var)
        } else {
            None
        }
    }

    /// Eq 1 one step on (explicit Euler; h r is tiny, so the transition is accurate to
    /// O(h^2)), the ax offset `ax_bias_mps2` taken off as known.
    #[inline(always)]
    fn predict(&self, ekf: &mut Ekf, ax_bias_mps2: f64) {
        let (p, h_s, inp) = (self.p, self.step.h_s, &self.held.inputs);
        let r = inp.yaw_rate_radps;
        let vy_rate = if self.low_speed {
            0.0
        } else {
            -r * ekf.x[0] + (inp.ay_mps2 - ekf.x[3])
        };
        ekf.x[0] += h_s * (r * ekf.x[1] + inp.ax_mps2 - ax_bias_mps2);
        ekf.x[1] += h_s * vy_rate;
        let phi = Transition {
            vx_from_vy: h_s * r,
            vy_from_vx: if self.low_speed { 0.0 } else { -h_s * r },
            vy_from_bias: if self.learn_bias { -h_s } else { 0.0 },
            vy_from_accel: if self.low_speed { 0.0 } else { h_s },
        };
        let q_h = [
            p.ekf_q_vx_m2ps3 * h_s,
            p.ekf_q_vy_m2ps3 * h_s,
            p.ekf_q_mu_1ps * h_s,
            if self.learn_bias {
                p.ekf_q_ay_bias_m2ps5 * h_s
            } else {
                0.0
            },
            if self.cy_on { p.ekf_q_cy_factor_1ps * h_s } else { 0.0 },
        ];
        ekf.predict_covariance(&phi, &q_h);
    }

    /// The tire model at the prediction, once for every update (later ones see the earlier
    /// corrections to first order, and the model stays off the vx update's path), and
    /// whether the data carry mu; None at low speed. With parameters considered it may be
    /// the most linear tire the band allows (`linearization.rs`), and the lagged model
    /// moves with its evaluation point.
    #[inline(always)]
    fn linearize(&self, st: &mut State, ekf: &Ekf, meas: Option<&consider::Measured>) -> Option<Linearization> {
        if self.low_speed {
            return None;
        }
        let (p, held) = (self.p, self.held);
        let evaluate_at = |mu: f64| {
            evaluate_scaled(
                p,
                self.geo,
                &held.fz_n,
                &held.dfz_dcg_npm,
                [ekf.x[0], ekf.x[1], mu],
                held.inputs.yaw_rate_radps,
                &held.steer,
                ekf.x[4],
            )
        };
        Some(match (self.considered, meas) {
            (Some(var_p), Some(meas)) => {
                let mu = (ekf.x[2], ekf.cov[2][2].max(0.0).sqrt());
                let at = model_and_mu_evidence(p, self.geo, st, meas, var_p, mu, &evaluate_at);
                lagged::move_lagged_model_to(st, &at.model, at.mu, &evaluate_at);
                at
            }
            _ => Linearization::at_estimate(evaluate_at(ekf.x[2]), ekf.x[2]),
        })
    }

    /// The wheel-speed vx from the wheels that roll freely enough to measure it; with none,
    /// vx follows the accelerometer alone (no considered parameter enters it).
    #[inline(always)]
    fn update_vx(&self, st: &mut State, ekf: &mut Ekf) {
        let (p, held, step) = (self.p, self.held, self.step);
        let mu_floor = wheel_speed::guaranteed_mu(p, st, self.considered.is_some());
        let forces = wheel_speed::WheelForces::of(p, st, &held.fz_n, mu_floor);
        let wheels = wheel_speed::measure(p, self.geo, &held.inputs, &held.steer, ekf.x[1], &forces);
        let inp = &held.inputs;
        ax_offset::Learner {
            accel_mps2: inp.yaw_rate_radps * ekf.x[1] + inp.ax_mps2,
            yaw_rate_radps: inp.yaw_rate_radps,
            vx_est_mps: ekf.x[0],
            torque_slip: wheel_speed::torque_slip(p, inp, &held.fz_n),
        }
        .step(p, &mut st.filter.ax_offset, step.h_s, || {
            wheel_speed::wheel_speed_vx_mps(p, self.geo, inp, &held.steer, ekf.x[1])
        });
        vx::drift_vx_doubt(p, st, wheels.weight, step.h_s);
        if wheels.weight > 0.0 {
            let vx_innovation = wheels.vx_mps - ekf.x[0];
            st.filter
                .vx_wheel_gap_filter
                .step_gain(vx_innovation, step.innovation_gain);
            ekf.update(&Scalar {
                h: &[1.0, 0.0, 0.0, 0.0, 0.0],
                hp: &[0.0; N_PARAMS],
                innovation: vx_innovation,
                r_discrete: p.ekf_r_vx_m2s * step.inv_h / wheels.weight,
                mask: &self.mask(),
            });
        }
    }

    /// The states a measurement may correct by default: vy and the factor not at low speed,
    /// mu only where an update says so. With b's variance 0 (off, or set aside) its gain is
    /// 0 whatever the mask says; `true` then keeps the optimal-gain path of the three-state
    /// filter.
    fn mask(&self) -> [bool; N] {
        [true, !self.low_speed, false, true, !self.low_speed]
    }

    /// The front and rear axle forces against the lagged model at the linearization `at`
    /// (`x_lin`: the prediction it was taken at), after the consistency monitor has read
    /// their innovations.
    #[inline(always)]
    fn update_axles(
        &self,
        st: &mut State,
        ekf: &mut Ekf,
        at: &Linearization,
        x_lin: &Vector,
        meas: Option<&consider::Measured>,
    ) {
        let (p, geo, held, step) = (self.p, self.geo, self.held, self.step);
        let model = &at.model;
        // The wheels measure vx to a few cm/s; a tire model known to 10 % must not move it:
        // a vx pulled off the wheels to explain a wrong tire is integrated by r into vy
        // (0.2 m/s off the wheels in the low-speed turn on a dispersed car). With nothing
        // considered the filter stays the one the user had.
        let mut mask = self.mask();
        mask[0] = self.considered.is_none();
        mask[2] = at.mu_evidence && is_excited(p, model, x_lin[2]);
        let (m1, m2) = measured_generalized_forces(p, st);
        let (yf_meas, yr_meas) = to_axles(geo, m1, m2);
        let (m1_model, m2_model) = lagged_model(st, model, &step.filter);
        let (yf_model, yr_model) = to_axles(geo, m1_model, m2_model);
        let mut hf = [0.0; N];
        let mut hr = [0.0; N];
        for k in 0..3 {
            let (f, rr) = to_axles(geo, model.dm1[k], model.dm2[k]);
            hf[k] = f;
            hr[k] = rr;
        }
        // the offset enters the measured M1 as m b
        if self.bias_on {
            (hf[3], hr[3]) = to_axles(geo, p.m_kg, 0.0);
        }
        if self.cy_on {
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
        let ambiguity_n = at.ambiguity_n;
        let densities = [
            axle_noise_density(p, yf_pred, combined[0]) + ambiguity_n[0] * ambiguity_n[0] * MODEL_ERROR_CORR_S,
            axle_noise_density(p, yr_pred, combined[1]) + ambiguity_n[1] * ambiguity_n[1] * MODEL_ERROR_CORR_S,
        ];
        let hp = match meas {
            Some(meas) => consider::axle_sensitivities(geo, model, meas),
            None => [[0.0; N_PARAMS]; 2],
        };
        self.monitor_consistency(st, ekf, &innovations, &densities, &hp, mask[2]);
        let moved = |now: &Vector| -> Vector { std::array::from_fn(|k| now[k] - x_lin[k]) };
        // front, then rear: the rear sees the front's correction to first order
        for (a, h) in [&hf, &hr].into_iter().enumerate() {
            ekf.update(&Scalar {
                h,
                hp: &hp[a],
                innovation: innovations[a] - dot(h, &moved(&ekf.x)),
                r_discrete: densities[a] * step.inv_h,
                mask: &mask,
            });
        }
    }

    /// The consistency monitor: each axle's innovation low-passed, against what its noise
    /// `densities` and the considered parameters (`hp`) explain; where the worse exceeds
    /// `INCONSISTENCY_SIGMAS` and mu may move, mu's variance is re-inflated.
    #[inline(always)]
    fn monitor_consistency(
        &self,
        st: &mut State,
        ekf: &mut Ekf,
        innovations: &[f64; 2],
        densities: &[f64; 2],
        hp: &[[f64; N_PARAMS]; 2],
        mu_may_move: bool,
    ) {
        let step = self.step;
        // squared normalized mean innovation: the std of white noise of this density
        // averaged over tau is sqrt(density / tau); a parameter error does not average out
        let mut worst_sq = 0.0f64;
        for a in 0..2 {
            let f = &mut st.filter.innovation_filter[a];
            f.step_gain(innovations[a], step.innovation_gain);
            let expected = match self.considered {
                Some(var_p) => densities[a] + INNOVATION_TAU_S * consider::parameter_variance(&hp[a], var_p),
                None => densities[a],
            };
            worst_sq = worst_sq.max(f.y * f.y * INNOVATION_TAU_S / expected);
        }
        let limit_sq = INCONSISTENCY_SIGMAS * INCONSISTENCY_SIGMAS;
        st.filter.inconsistency = worst_sq / limit_sq;
        if mu_may_move && worst_sq > limit_sq {
            let excess = worst_sq / limit_sq - 1.0;
            ekf.cov[2][2] += step.h_s * self.p.ekf_q_mu_inconsistent_1ps * excess;
        }
    }

    /// The wheels' slip and force (`bounds::wheels::longitudinal_bounds`) measure mu once
    /// they bound it from above: mu at the nominal slip stiffness, with the 2-sigma bounds'
    /// half width (`long_mu_std`) as a 2-sigma error that does not average out within
    /// `LONG_MU_CORRELATION_S` (in a straight stop nothing else measures mu; in a turn it
    /// joins the axles' residuals).
    #[inline(always)]
    fn update_wheels_mu(&self, st: &State, ekf: &mut Ekf) {
        let sigma = long_mu_std(self.p, st).filter(|_| self.considered.is_some() && !self.low_speed);
        if let Some(sigma) = sigma {
            let innovation = st.bounds.wheels_mu_nominal - ekf.x[2];
            ekf.update(&Scalar {
                h: &[0.0, 0.0, 1.0, 0.0, 0.0],
                hp: &[0.0; N_PARAMS],
                innovation,
                r_discrete: sigma * sigma * LONG_MU_CORRELATION_S * self.step.inv_h,
                mask: &[false, false, true, false, false],
            });
        }
    }

    /// The filter back into the state: mu projected into its physical range, the factor
    /// into its bounds, mu's variance no more than its prior, the set-aside offset variance
    /// restored, and the lagged model moved by the update (`lagged::shift_lagged_model`) or
    /// restarted where no model was evaluated.
    #[inline(always)]
    fn store(
        &self,
        st: &mut State,
        ekf: &mut Ekf,
        model: Option<&LateralModel>,
        x_lin: &Vector,
        set_aside_bias_var: Option<f64>,
    ) {
        let (p, step) = (self.p, self.step);
        // the prior is the most the filter may be unsure about mu: never exceed it while gated
        let mu_var_cap = p.mu_init_std * p.mu_init_std;
        ekf.cap_mu_variance(mu_var_cap);
        let f = &mut st.filter;
        f.vx_mps = ekf.x[0];
        f.vy_mps = ekf.x[1];
        f.mu = project_mu(
            p,
            self.geo,
            ekf.x[2],
            st.channels.accel_bound_mps2(self.considered.is_some()),
        );
        f.ay_bias_mps2 = ekf.x[3];
        f.cy_factor = ekf.x[4].clamp(CY_FACTOR_MIN, CY_FACTOR_MAX);
        // the update's effect on the lagged model, with mu and the factor as stored (projected)
        match model {
            Some(model) => {
                let [m1, m2] = &mut st.channels.linear;
                m1.step_with(model.linear_m1_n, &step.filter);
                m2.step_with(model.linear_m2_nm, &step.filter);
                let f = &st.filter;
                let moved_by = [
                    f.vx_mps - x_lin[0],
                    f.vy_mps - x_lin[1],
                    f.mu - x_lin[2],
                    f.cy_factor - x_lin[4],
                ];
                shift_lagged_model(st, model, moved_by);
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
            ekf.cov[3][3] = var + p.ekf_q_ay_bias_m2ps5 * step.h_s;
        }
        st.filter.cov = ekf.cov;
        st.filter.cross_cov = ekf.cross;
        st.filter.cross_process = ekf.process;
    }
}

/// One predict/update cycle of length `step.h_s`, in the phases of `Cycle`.
pub(crate) fn step(p: &Params, geo: &Geometry, st: &mut State, held: &Held, step: &StepSize) {
    let var_p = consider::variances(p);
    let cycle = Cycle::new(p, geo, held, step, st.filter.vx_mps, &var_p);
    let mut ekf = cycle.filter(st);
    let set_aside_bias_var = cycle.set_aside_bias(&mut ekf);
    cycle.predict(&mut ekf, st.filter.ax_offset.offset_mps2);
    let x_lin = ekf.x;
    let meas = cycle.considered.map(|_| {
        consider::Measured::new(
            p,
            held.inputs.ay_mps2,
            st.channels.yaw.dy,
            &st.channels.filtered_fx_n(),
            &held.steer,
        )
    });
    let at = cycle.linearize(st, &ekf, meas.as_ref());
    cycle.update_vx(st, &mut ekf);
    if let Some(at) = &at {
        cycle.update_axles(st, &mut ekf, at, &x_lin, meas.as_ref());
    }
    cycle.update_wheels_mu(st, &mut ekf);
    cycle.store(
        st,
        &mut ekf,
        at.as_ref().map(|at| &at.model),
        &x_lin,
        set_aside_bias_var,
    );
}
