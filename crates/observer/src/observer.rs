//! The observer: validated inputs, fixed internal sub-steps, seeding and outputs.

use crate::band::{band, identifiability_variance};
use crate::bounds::hold::HeldBounds;
use crate::bounds::sides::{SideEstimate, on_two_roads};
use crate::bounds::{Now, Tables};
use crate::conditioning::InputConditioning;
use crate::extended;
use crate::filters::{FirstOrderLowPass, SecondOrderLowPass, first_order_gain};
use crate::force_observer::WheelObserverState;
use crate::gauss_newton;
use crate::inputs::{InputError, Inputs, StepError};
use crate::kinematics::{Geometry, magnitude};
use crate::lateral::{combined_slip_error_n, evaluate_scaled, excitation};
use crate::paper;
use crate::params::{Estimator, ParamError, Params};
use crate::slip_slope::{RampSample, STRAIGHT_LATERAL_G, SlipSlope};
use crate::state::State;
use crate::step::{Held, StepSize};
use crate::wheel_speed;

/// Sub-steps shorter than this fraction of the internal step are skipped.
const MIN_SUBSTEP_FRACTION: f64 = 1e-9;

/// A `step` may sub-step at most this many times; beyond it dt is refused rather than
/// stalling the caller for minutes.
pub const MAX_SUBSTEPS: f64 = 1.0e7;

/// The estimator outputs (docs/variables.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    pub vx_mps: f64,
    pub vy_mps: f64,
    pub mu: f64,
    pub sideslip_rad: f64,
    pub fx_n: [f64; 4],
    pub fy_n: [f64; 4],
    pub mu_lower: f64,
    pub mu_upper: f64,
    pub mu_informed: bool,
    pub excitation: f64,
    /// Estimated lateral-accelerometer offset (0 unless the EKF estimates it).
    pub ay_bias_mps2: f64,
    /// Learned longitudinal-accelerometer offset (extended mode with the EKF).
    pub ax_bias_mps2: f64,
    /// Estimated factor on the cornering stiffness (1 unless the EKF estimates it).
    pub cy_factor: f64,
    /// Wheels whose speed corrects vx (bit i for wheel i, fl fr rl rr; `wheel_speed.rs`).
    pub vx_wheels_used: u8,
    /// The friction under each side's wheels, [left, right] (`SideEstimate`).
    pub sides: [SideEstimate; 2],
}

/// Velocity and friction observer (one of the two modes of `Params::mode`).
#[derive(Clone, Debug)]
pub struct Observer {
    params: Params,
    geo: Geometry,
    /// the tire curves' inverses behind the saturation bounds (`bounds::Tables`)
    tables: Tables,
    state: State,
    /// What the inputs of `state.last_inputs` give (steering, loads), kept beside the state
    /// so that `estimate` does not compute it again; rebuilt wherever the state is replaced
    held: Held,
}

/// Air density behind the drag the friction bound removes (sea level, 20 deg C).
const AIR_DENSITY_KGPM3: f64 = 1.2;

/// The part of the measured acceleration that the tires' friction must carry, |a| less what
/// the air drag (`drag_mps2`, from `drag_mps2()` at the present vx) and the rolling
/// resistance (an allowance of `rolling_resistance` g) give: the bound mu >= |a| / g that
/// physics guarantees. An accelerometer measures specific force, so a road grade does not
/// enter it.
fn friction_accel_mps2(p: &Params, inp: &Inputs, drag_mps2: f64) -> f64 {
    let tires = magnitude(inp.ax_mps2 + drag_mps2, inp.ay_mps2);
    (tires - p.rolling_resistance * p.g_mps2).max(0.0)
}

/// The deceleration the air drag gives at `vx_mps`, m/s^2 (positive forwards for a car
/// moving backwards): what the accelerometer feels beyond the tires' forces.
fn drag_mps2(p: &Params, vx_mps: f64) -> f64 {
    0.5 * AIR_DENSITY_KGPM3 * p.drag_area_m2 * vx_mps * vx_mps.abs() / p.m_kg
}

/// The present |a| as a share of its filtered value, at most 1: how far the forces behind
/// the filtered evidence have fallen since (`accel_now_mps2`, `accel_filtered_mps2` from
/// `friction_accel_mps2`).
fn present_share(accel_now_mps2: f64, accel_filtered_mps2: f64) -> f64 {
    if accel_now_mps2 < accel_filtered_mps2 {
        accel_now_mps2 / accel_filtered_mps2
    } else {
        1.0
    }
}

impl Observer {
    pub fn new(params: Params) -> Result<Observer, ParamError> {
        params.validate()?;
        let geo = Geometry::new(&params);
        let state = Self::initial_state(&params);
        Ok(Observer {
            params,
            held: Held::new(&params, &geo, &state.last_inputs),
            geo,
            tables: Tables::new(&params),
            state,
        })
    }

    fn initial_state(p: &Params) -> State {
        let mut state = State::default();
        state.filter.mu = p.mu_init;
        state.filter.cy_factor = 1.0;
        state
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn state(&self) -> State {
        self.state
    }

    pub fn set_state(&mut self, state: State) {
        self.state = state;
        self.held = Held::new(&self.params, &self.geo, &state.last_inputs);
    }

    /// Back to the state right after `new()`: unseeded.
    pub fn reset(&mut self) {
        self.set_state(Self::initial_state(&self.params));
    }

    /// The inputs as the estimator reads them (`conditioning.rs`), the input filters
    /// advanced by `dt_s` (0 leaves them where they are).
    fn condition(&mut self, inputs: &Inputs, dt_s: f64) -> Inputs {
        let p = &self.params;
        self.state
            .conditioning
            .condition(&p.conditioning, p.g_mps2, inputs, dt_s)
    }

    /// First-step seeding: vx from the selected wheels' speeds (vy taken as 0), vy = 0,
    /// mu = mu_init, omega_hat = omega and Fx from the quasi-steady torque balance, filters
    /// at rest on the current signals (no start-up transient in the yaw derivative).
    fn seed(&mut self, held: &Held) {
        let p = &self.params;
        let inp = &held.inputs;
        let st = &mut self.state;
        for i in 0..4 {
            st.wheels.observers[i] = WheelObserverState::seeded(p, inp.omega_radps[i], inp.torque_nm[i]);
        }
        st.filter.vx_mps = match p.estimator {
            Estimator::Paper => paper::wheel_speed_vx_mps(p, &self.geo, inp, &held.steer),
            Estimator::Ekf | Estimator::GaussNewton => {
                wheel_speed::wheel_speed_vx_mps(p, &self.geo, inp, &held.steer, 0.0)
            }
        };
        st.filter.vy_mps = 0.0;
        st.filter.mu = p.mu_init;
        st.filter.cov = [
            [extended::VX_INIT_STD_MPS.powi(2), 0.0, 0.0, 0.0, 0.0],
            [0.0, extended::VY_INIT_STD_MPS.powi(2), 0.0, 0.0, 0.0],
            [0.0, 0.0, p.mu_init_std * p.mu_init_std, 0.0, 0.0],
            [0.0, 0.0, 0.0, p.ekf_ay_bias_init_std_mps2.powi(2), 0.0],
            [0.0, 0.0, 0.0, 0.0, p.ekf_cy_factor_init_std.powi(2)],
        ];
        st.filter.cross_cov = Default::default();
        st.filter.cross_process = Default::default();
        st.bounds = HeldBounds::open(p);
        st.filter.ay_bias_mps2 = 0.0;
        st.filter.ax_offset = extended::AxOffset::seeded(p);
        st.filter.cy_factor = 1.0;
        let fx = &held.fx;
        st.channels.yaw = SecondOrderLowPass::settled(inp.yaw_rate_radps);
        st.channels.lateral = SecondOrderLowPass::settled(p.m_kg * inp.ay_mps2 - fx.lateral_static_n);
        st.channels.lateral_speed = SecondOrderLowPass::settled(fx.lateral_speed_radps);
        st.channels.fx_moment = SecondOrderLowPass::settled(fx.moment_static_nm);
        st.channels.moment_speed = SecondOrderLowPass::settled(fx.moment_speed_mradps);
        let drag = drag_mps2(p, st.filter.vx_mps);
        let accel_mps2 = friction_accel_mps2(p, inp, drag);
        st.channels.accel = FirstOrderLowPass { y: accel_mps2 };
        st.channels.accel_fast = FirstOrderLowPass { y: accel_mps2 };
        st.channels.fx = st.wheels.observers.map(|w| SecondOrderLowPass::settled(w.fx_n(p)));
        let linear_fx = wheel_speed::linear_fx_n(p, &self.geo, inp, &held.steer, (st.filter.vx_mps, 0.0), &held.fz_n);
        st.channels.long_linear = linear_fx.map(SecondOrderLowPass::settled);
        st.wheels.slip_slopes = linear_fx.map(SlipSlope::seeded);
        // the slips just seeded come from one noisy sample each: until the gap filter has
        // seen the wheels, vx is as uncertain for them as the EKF's start says
        st.filter.vx_wheel_gap_filter = FirstOrderLowPass {
            y: extended::VX_INIT_STD_MPS,
        };
        st.filter.vx_doubt_mps = extended::VX_INIT_STD_MPS;
        extended::reset_lagged_model(p, st);
        st.last_inputs = *inp;
        st.seeded = true;
        self.held = *held;
    }

    /// Seeds the estimator from inputs sampled before the first step (an FMU's inputs at the
    /// end of initialization), so that the very first outputs are already an estimate and
    /// not vx = 0. Does nothing, and returns false, when already seeded or when the
    /// wheel-speed velocity is below `vx_min_mps` (inputs not set yet, or a car at rest):
    /// the first `step` seeds then, as it always does.
    pub fn seed_from(&mut self, inputs: &Inputs) -> Result<bool, InputError> {
        inputs.validate()?;
        if self.state.seeded {
            return Ok(false);
        }
        let before = self.state;
        self.state.conditioning = InputConditioning::settled(inputs);
        let inputs = self.condition(inputs, 0.0);
        self.seed(&Held::new(&self.params, &self.geo, &inputs));
        if self.state.filter.vx_mps < self.params.vx_min_mps {
            self.set_state(before);
            return Ok(false);
        }
        Ok(true)
    }

    /// Advance by `dt_s` with `inputs` held, in sub-steps of `internal_step_s` (the last one
    /// shorter when dt is not a multiple). All inputs and dt are checked before anything
    /// changes.
    pub fn step(&mut self, inputs: &Inputs, dt_s: f64) -> Result<(), StepError> {
        inputs.validate()?;
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(StepError::Step {
                dt_s,
                rule: "must be finite and > 0",
            });
        }
        let h = self.params.internal_step_s;
        // tolerance so that dt = 10 h computed in floating point is 10 steps, not 9 + a sliver
        let ratio = dt_s / h;
        if ratio > MAX_SUBSTEPS {
            return Err(StepError::Step {
                dt_s,
                rule: "needs more than 1e7 internal steps",
            });
        }
        let n_full = (ratio + 1e-9).floor();
        let rest_s = dt_s - n_full * h;
        if !self.state.seeded {
            self.state.conditioning = InputConditioning::settled(inputs);
        }
        let inputs = &self.condition(inputs, dt_s);
        let held = Held::new(&self.params, &self.geo, inputs);
        if !self.state.seeded {
            self.seed(&held);
        }
        // a wheel speed held from the last step is no new sample (a bus frame's hold);
        // sub-steps after the first see the same one again
        let last = self.state.last_inputs.omega_radps;
        let mut fresh: [bool; 4] = std::array::from_fn(|i| inputs.omega_radps[i] != last[i]);
        let full = StepSize::new(&self.params, h);
        for _ in 0..n_full as u64 {
            self.substep(&held, &full, std::mem::take(&mut fresh));
        }
        // A sliver below 1e-9 internal steps is not integrated: the filters divide by the
        // step, and a master's rounding step (even 1e-300 s, which fuzzing sent) would turn
        // the yaw-acceleration derivative into inf and the state into NaN.
        if rest_s > MIN_SUBSTEP_FRACTION * h {
            self.substep(&held, &StepSize::new(&self.params, rest_s), fresh);
        } else if n_full == 0.0 && dt_s > MIN_SUBSTEP_FRACTION * h {
            self.substep(&held, &StepSize::new(&self.params, dt_s), fresh);
        }
        self.state.last_inputs = *inputs;
        self.held = held;
        Ok(())
    }

    /// One internal step; `fresh`: which wheel speeds are new samples.
    fn substep(&mut self, held: &Held, step: &StepSize, fresh: [bool; 4]) {
        let h_s = step.h_s;
        let p = &self.params;
        let inp = &held.inputs;
        let st = &mut self.state;
        for i in 0..4 {
            st.wheels.observers[i].step(p, inp.omega_radps[i], inp.torque_nm[i], h_s);
        }
        let fx = st.wheels.observers.map(|w| w.fx_n(p));
        let terms = &held.fx;
        let c = &step.filter;
        st.channels.yaw.step_with(inp.yaw_rate_radps, c);
        st.channels
            .lateral
            .step_with(p.m_kg * inp.ay_mps2 - terms.lateral_static_n, c);
        st.channels.lateral_speed.step_with(terms.lateral_speed_radps, c);
        st.channels.fx_moment.step_with(terms.moment_static_nm, c);
        st.channels.moment_speed.step_with(terms.moment_speed_mradps, c);
        // per sub-step, with the vx it starts from: a step is its sub-steps
        let drag = drag_mps2(p, st.filter.vx_mps);
        let accel_mps2 = friction_accel_mps2(p, inp, drag);
        st.channels.accel.step_gain(accel_mps2, step.accel_gain);
        st.channels.accel_fast.step_gain(accel_mps2, step.accel_fast_gain);
        let mu_before = st.filter.mu;
        match p.estimator {
            Estimator::Paper => paper::step(p, &self.geo, st, held, &fx, h_s),
            extended_estimator => {
                // only the extended residuals weigh combined slip
                for (filt, &fx_n) in st.channels.fx.iter_mut().zip(&fx) {
                    filt.step_with(fx_n, c);
                }
                // the accelerometer as measured: it feels what the tires' forces do, and
                // the learned offset is mostly a road's grade, which is no tire force (a
                // sensor's own offset of 7 mg is 1 % of a stop's 8 m/s^2)
                st.channels.body_fx.step_with(p.m_kg * (inp.ax_mps2 + drag), c);
                let linear_fx = wheel_speed::linear_fx_n(
                    p,
                    &self.geo,
                    inp,
                    &held.steer,
                    (st.filter.vx_mps, st.filter.vy_mps),
                    &held.fz_n,
                );
                for (filt, &fx_n) in st.channels.long_linear.iter_mut().zip(&linear_fx) {
                    filt.step_with(fx_n, c);
                }
                let relax_gain = if p.relaxation_length_x_m > 0.0 {
                    first_order_gain(p.relaxation_time_x_s(st.filter.vx_mps), h_s)
                } else {
                    1.0
                };
                let straight = inp.ay_mps2.abs() <= STRAIGHT_LATERAL_G * p.g_mps2;
                for i in 0..4 {
                    let fz_n = held.fz_n[i];
                    let sample = RampSample {
                        linear_n: linear_fx[i],
                        fx_n: fx[i],
                        c_kappa_fz_n: p.slip_stiffness_per_load * fz_n,
                        fz_n,
                        fresh: fresh[i],
                    };
                    st.wheels.slip_slopes[i].step(&sample, relax_gain, p.uncertainty.slip_stiffness_rel, straight, h_s);
                }
                if extended_estimator == Estimator::GaussNewton {
                    gauss_newton::step(p, &self.geo, st, held, step);
                } else {
                    extended::step(p, &self.geo, st, held, step);
                }
            }
        }
        st.filter
            .mu_rate_filter
            .step_gain((st.filter.mu - mu_before) * step.inv_h, step.mu_rate_gain);
        // per sub-step, so that a step is its sub-steps (at the default 1 ms step that is
        // once per step anyway)
        if self.considers_parameters() {
            self.hold_saturation_bounds(&held.fz_n, step);
        }
    }

    /// The saturation bounds of this sub-step into their hold (`bounds::hold`).
    fn hold_saturation_bounds(&mut self, fz_n: &[f64; 4], step: &StepSize) {
        let now = Now::of(&self.params, &self.geo, &self.tables, &self.state, fz_n);
        let settling = self.state.channels.accel_falling();
        if settling {
            // the road may have changed under the wheels, and its slip stiffness with it
            for slope in &mut self.state.wheels.slip_slopes {
                slope.forget();
            }
        }
        self.state.bounds.hold(&self.params, &now, settling, step);
    }

    /// The wheels whose speed corrects vx now: the EKF weighs each wheel by how freely it
    /// rolls (`wheel_speed.rs`); paper mode and the GN law use every selected wheel.
    fn vx_wheels_used(&self, fz_n: &[f64; 4]) -> u8 {
        let p = &self.params;
        if p.estimator == Estimator::Ekf {
            let mu_floor = wheel_speed::guaranteed_mu(p, &self.state, self.considers_parameters());
            let forces = wheel_speed::WheelForces::of(p, &self.state, fz_n, mu_floor);
            wheel_speed::used_mask(p, &self.state.last_inputs, &forces)
        } else {
            (0..4).filter(|&i| p.velocity_wheels[i]).map(|i| 1u8 << i).sum()
        }
    }

    /// Whether the declared car-parameter errors are considered: extended mode's EKF with
    /// any uncertainty above 0 (the EKF alone keeps the consider covariance).
    fn considers_parameters(&self) -> bool {
        let p = &self.params;
        p.estimator == Estimator::Ekf && !p.uncertainty.is_none()
    }

    /// The band widened to its union with the held saturation bounds, and each side's
    /// outputs from its own wheels' (with the car's errors considered). The band of the
    /// consider covariance is local and fails where a wrong mu makes the model believe it
    /// saturates; the saturation bounds rest on approximations of their own
    /// (`saturation.rs`): the union holds where either does. `accel_bound_mps2`: the
    /// filtered |a| behind the band's lower end.
    fn widened_by_held_bounds(&self, band: (f64, f64), accel_bound_mps2: f64) -> ((f64, f64), [SideEstimate; 2]) {
        let p = &self.params;
        let st = &self.state;
        // |a| falling below its slow filter (a road change, a slide): the filtered forces
        // behind the held lower bounds and the filtered |a| still hold the old road's, and
        // until they show the new one only the present |a| bounds mu from below. Before the
        // drop is clear of the noise, the held bounds follow the present |a| down in
        // proportion: they rest on forces a filter behind, and a force that falls with |a|
        // takes its bound with it (5 % of |a| is more than the margin the bounds keep below
        // a road that changes within 50 ms, `abs-mu-drop`)
        let accel_now = friction_accel_mps2(p, &st.last_inputs, drag_mps2(p, st.filter.vx_mps));
        let lower_share = if st.channels.accel_falling_at(accel_now) {
            0.0
        } else {
            present_share(accel_now, st.channels.accel.y)
        };
        // clamped: a restored FMU state is finite, not necessarily in range
        let physical = (accel_bound_mps2.min(accel_now) / p.g_mps2).clamp(p.mu_min, p.mu_max);
        let widened = st.bounds.widen(band, lower_share, physical, p.mu_max);
        // a side's own wheels only: |a| is both sides' mean and bounds neither
        let sides = st
            .bounds
            .sides
            .map(|side| SideEstimate::held(p, &side, lower_share, st.filter.mu));
        (widened, sides)
    }

    /// Outputs at the current state and the last inputs. Before the first step: vx = 0,
    /// mu = mu_init, not informed, band [mu_min, mu_max].
    pub fn estimate(&self) -> Estimate {
        let p = &self.params;
        let st = &self.state;
        if !st.seeded {
            return Estimate {
                vx_mps: 0.0,
                vy_mps: 0.0,
                mu: p.mu_init,
                sideslip_rad: 0.0,
                fx_n: [0.0; 4],
                fy_n: [0.0; 4],
                mu_lower: p.mu_min,
                mu_upper: p.mu_max,
                mu_informed: false,
                excitation: 0.0,
                ay_bias_mps2: 0.0,
                ax_bias_mps2: 0.0,
                cy_factor: 1.0,
                vx_wheels_used: 0,
                sides: [SideEstimate::open(p, p.mu_init); 2],
            };
        }
        let inp = &st.last_inputs;
        let held = &self.held;
        let x = [st.filter.vx_mps, st.filter.vy_mps, st.filter.mu];
        let model = evaluate_scaled(
            p,
            &self.geo,
            &held.fz_n,
            &[0.0; 4],
            x,
            inp.yaw_rate_radps,
            &held.steer,
            st.filter.cy_factor,
        );
        let exc = excitation(p, &model, st.filter.mu);
        let estimator_var = match p.estimator {
            Estimator::Paper => 0.0,
            Estimator::Ekf => st.filter.cov[2][2],
            // the GN law keeps no covariance: identifiability and the rate term only
            Estimator::GaussNewton => 0.0,
        };
        let combined = if p.estimator.is_extended() {
            combined_slip_error_n(
                &held.grip_loads_n,
                st.filter.mu.max(p.mu_min),
                &st.channels.filtered_fx_n(),
                &st.bounds.wheel_mu,
            )
        } else {
            // paper mode's band is the physical range and never weighs an axle
            [0.0; 2]
        };
        let wheel_mu_std = if self.considers_parameters() {
            extended::long_mu_std(p, st)
        } else {
            None
        };
        let var = estimator_var + identifiability_variance(p, &self.geo, &model, combined, wheel_mu_std);
        let accel_bound = st.channels.accel_bound_mps2(self.considers_parameters());
        let band = band(p, st.filter.mu, var, st.filter.mu_rate_filter.y, accel_bound);
        let ((mu_lower, mu_upper), sides) = if self.considers_parameters() {
            self.widened_by_held_bounds(band, accel_bound)
        } else {
            (band, [SideEstimate::open(p, st.filter.mu); 2])
        };
        let moving = st.filter.vx_mps >= p.vx_min_mps;
        // Considering the car's errors, mu is informed once the data bound it from above
        // (and one mu describes the road); paper mode and the plain EKF have only the
        // excitation measure.
        let informed = if self.considers_parameters() {
            moving && st.bounds.inform_mu(p.mu_max) && !on_two_roads(&sides)
        } else {
            moving && exc >= p.excitation_threshold
        };
        Estimate {
            vx_mps: st.filter.vx_mps,
            vy_mps: st.filter.vy_mps,
            mu: st.filter.mu,
            sideslip_rad: elementary::atan2(st.filter.vy_mps, st.filter.vx_mps),
            fx_n: st.wheels.observers.map(|w| w.fx_n(p)),
            fy_n: model.fy_n,
            mu_lower,
            mu_upper,
            mu_informed: informed,
            excitation: exc,
            ay_bias_mps2: st.filter.ay_bias_mps2,
            ax_bias_mps2: st.filter.ax_offset.offset_mps2,
            cy_factor: st.filter.cy_factor,
            vx_wheels_used: self.vx_wheels_used(&held.fz_n),
            sides,
        }
    }
}
