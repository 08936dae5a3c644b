//! The observer: validated inputs, fixed internal sub-steps, seeding and outputs.

use crate::band::{
    BAND_SIGMAS, INFORMED_SIGMAS, SideBounds, WheelBounds, band, identifiability_variance, longitudinal_bounds,
    saturation_bounds,
};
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
use crate::saturation::{SaturationTable, ShapeFamily};
use crate::slip_slope::{RampSample, STRAIGHT_LATERAL_G, SlipSlope};
use crate::state::{SaturationHeld, SideHeld, State};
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

/// The friction under one side's two wheels, from their slip and force alone (`band::
/// WheelBounds::sides`): on split mu each side has its own road, which neither the axles'
/// lateral forces (they sum both sides) nor the car's |a| (the mean of both) tell apart.
/// Where the side's wheels say nothing (rolling freely, in a turn without braking or drive)
/// its band is the physical range and `mu` the car's estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SideEstimate {
    pub mu: f64,
    pub mu_lower: f64,
    pub mu_upper: f64,
}

impl SideEstimate {
    fn holds(&self, mu: f64) -> bool {
        self.mu_lower <= mu && mu <= self.mu_upper
    }
}

/// Whether each side's wheels read a mu that the other side's band excludes: the car is on
/// two roads (split mu), and its one mu, between them, is the friction of neither, so it is
/// not informed whatever bounds it; each side's own outputs say what its wheels show. On
/// one road both bands hold its mu, and a side's reading lies outside the other's band only
/// where one of them is not honest, where `mu_informed` should not hold either
/// (docs/design/braking.md, "Split mu", has what it measured).
fn on_two_roads([left, right]: &[SideEstimate; 2]) -> bool {
    !left.holds(right.mu) && !right.holds(left.mu)
}

/// Velocity and friction observer (one of the two modes of `Params::mode`).
#[derive(Clone, Debug)]
pub struct Observer {
    params: Params,
    geo: Geometry,
    /// the tire curve's inverses behind the saturation bounds, over its declared shape
    /// error (`saturation.rs`), for the band's and the informed gate's sigmas
    tables: ShapeFamily<2>,
    /// the same for the longitudinal curve (`band::longitudinal_bounds`)
    long_table: SaturationTable,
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

/// Bounds no higher than mu_max, which stands for "unbounded" from above.
fn capped(bounds: [(f64, f64); 2], mu_max: f64) -> [(f64, f64); 2] {
    bounds.map(|(lower, upper)| (lower.min(mu_max), upper.min(mu_max)))
}

/// One set of saturation bounds, [(lower, upper) at the band's sigmas, (_, informed upper)
/// at the informed gate's], through the fast-attack, slow-release hold of
/// `Observer::hold_saturation_bounds`; `settling` withdraws the
/// informed bound and the lower one: both rest on the filtered forces, which after a road
/// change still hold the old road's for a moment (the lower bound stood up to 0.38 above
/// the new mu for 0.1 s after the drop of `abs-mu-drop`), while the physical bound on |a|
/// follows it through the fast filter.
fn hold(
    h: &mut SaturationHeld,
    [(lower, upper), (_, informed_upper)]: [(f64, f64); 2],
    settling: bool,
    gain: f64,
    mu_max: f64,
) {
    let widen_up = |held: f64, now: f64| if now >= held { now } else { held + gain * (now - held) };
    let widen_down = |held: f64, now: f64| if now <= held { now } else { held + gain * (now - held) };
    h.upper = widen_up(h.upper, upper);
    h.informed_upper = if settling {
        mu_max
    } else {
        widen_up(h.informed_upper, informed_upper)
    };
    h.lower = if settling { 0.0 } else { widen_down(h.lower, lower) };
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
            tables: ShapeFamily::new(
                &params.tire_curve,
                params.uncertainty.tire_shape_rel,
                [BAND_SIGMAS, INFORMED_SIGMAS],
            ),
            long_table: SaturationTable::new(&params.tire_curve_x),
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
        st.bounds.lateral = SaturationHeld::open(p);
        st.bounds.longitudinal = SaturationHeld::open(p);
        st.bounds.sides = [SideHeld {
            held: SaturationHeld::open(p),
            mu_nominal: 0.0,
        }; 2];
        st.bounds.wheels_width_now = p.mu_max;
        st.bounds.mass_ratio_filter = FirstOrderLowPass { y: 1.0 };
        st.filter.ay_bias_mps2 = 0.0;
        st.filter.ax_bias_mps2 = 0.0;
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
                // the accelerometer as the EKF integrates it, its learned offset off
                let ax_mps2 = inp.ax_mps2 - st.filter.ax_bias_mps2;
                st.channels.body_fx.step_with(p.m_kg * (ax_mps2 + drag), c);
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

    /// The saturation bounds once per sub-step, through a fast-attack, slow-release hold: a
    /// bound widens at once and narrows with `step::SATURATION_RELEASE_TAU_S`. On a rising force
    /// the measured one lags the linear-tire force by the tire's relaxation (which the
    /// observer does not know), and for that moment the axle looks saturated.
    fn hold_saturation_bounds(&mut self, fz_n: &[f64; 4], step: &StepSize) {
        let (axles, wheels) = self.saturation_now(fz_n);
        // |a| falling faster than the slow filter follows means the forces are changing (a
        // road change, a slide): until the filtered forces show it, nothing is pinned down
        let settling = self.state.accel_falling();
        if settling {
            // the road may have changed under the wheels, and its slip stiffness with it
            for slope in &mut self.state.wheels.slip_slopes {
                slope.forget();
            }
        }
        let mass_ratio = self.read_wheels_mu(&wheels, step);
        let (gain, mu_max) = (step.saturation_release_gain, self.params.mu_max);
        let clamp = |bounds| capped(bounds, mu_max);
        hold(&mut self.state.bounds.lateral, clamp(axles), settling, gain, mu_max);
        hold(
            &mut self.state.bounds.longitudinal,
            clamp(wheels.bounds),
            settling,
            gain,
            mu_max,
        );
        let p = &self.params;
        for (side, SideHeld { held, mu_nominal }) in wheels.sides.iter().zip(&mut self.state.bounds.sides) {
            let bounds = clamp(side.bounds);
            let [(side_lower, side_upper), _] = bounds;
            // the wheels' reading counts where they bound mu from above, as the car's does
            // (`extended::long_mu_std`; near the linear range, in a turn, it says little),
            // within what they bound it to then, and is kept until they do again
            if let Some(mu) = side.nominal_mu.filter(|_| side_upper < mu_max) {
                // (max/min, not clamp: bounds that cross must not panic)
                let lowest = side_lower.max(p.mu_min);
                *mu_nominal = (mu * mass_ratio).min(side_upper).max(lowest);
            }
            hold(held, bounds, settling, gain, mu_max);
        }
    }

    /// The axles' and the wheels' saturation bounds of this sub-step, at the band's and the
    /// informed gate's sigmas; open at a standstill, where nothing bounds mu.
    #[inline(always)]
    fn saturation_now(&self, fz_n: &[f64; 4]) -> ([(f64, f64); 2], WheelBounds<2>) {
        let p = &self.params;
        let st = &self.state;
        let sigmas = [BAND_SIGMAS, INFORMED_SIGMAS];
        if st.filter.vx_mps >= p.vx_min_mps {
            let evidence = extended::saturation_evidence(p, st, fz_n);
            let long_evidence = extended::longitudinal_evidence(p, &self.geo, st, fz_n, evidence.measured);
            (
                saturation_bounds(p, &self.geo, &self.tables, &evidence, sigmas),
                longitudinal_bounds(p, &self.geo, &self.long_table, &long_evidence, sigmas),
            )
        } else {
            let open = [(0.0, f64::INFINITY); 2];
            let none = WheelBounds {
                bounds: open,
                nominal_mu: None,
                wheel_mu: [0.0; 4],
                mass_ratio: None,
                sides: [SideBounds::OPEN; 2],
            };
            (open, none)
        }
    }

    /// What the wheels read of mu this sub-step, into the state: the mass ratio's filter,
    /// the car's mu at the nominal slip stiffness, each wheel's, and the width of their
    /// present bounds. Returns the filtered mass ratio.
    #[inline(always)]
    fn read_wheels_mu(&mut self, wheels: &WheelBounds<2>, step: &StepSize) -> f64 {
        let p = &self.params;
        let mu_max = p.mu_max;
        let st = &mut self.state;
        if let Some(ratio) = wheels.mass_ratio {
            st.bounds.mass_ratio_filter.step_gain(ratio, step.mass_ratio_gain);
        }
        let mass_ratio = st.bounds.mass_ratio_filter.y;
        st.bounds.wheels_mu_nominal = wheels
            .nominal_mu
            .map_or(0.0, |mu| (mu * mass_ratio).clamp(p.mu_min, mu_max));
        // 0 stays 0 (nothing said); clamped like the mean, so a restored state stays in range
        st.bounds.wheel_mu = wheels
            .wheel_mu
            .map(|mu| if mu > 0.0 { mu.clamp(p.mu_min, mu_max) } else { 0.0 });
        let [(long_lower, long_upper), _] = capped(wheels.bounds, mu_max);
        st.bounds.wheels_width_now = if long_upper < mu_max {
            long_upper - long_lower
        } else {
            mu_max
        };
        mass_ratio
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
                sides: [SideEstimate {
                    mu: p.mu_init,
                    mu_lower: p.mu_min,
                    mu_upper: p.mu_max,
                }; 2],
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
                &st.filtered_fx_n(),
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
        let accel_bound = st.accel_bound_mps2(self.considers_parameters());
        let (mut mu_lower, mut mu_upper) = band(p, st.filter.mu, var, st.filter.mu_rate_filter.y, accel_bound);
        let moving = st.filter.vx_mps >= p.vx_min_mps;
        let mut sides = [SideEstimate {
            mu: st.filter.mu,
            mu_lower: p.mu_min,
            mu_upper: p.mu_max,
        }; 2];
        if self.considers_parameters() {
            // The band is the union of the consider covariance's interval and the
            // saturation bounds: the first is local and fails where a wrong mu makes the
            // model believe it saturates, the second rests on approximations of its own
            // (`saturation.rs`). mu counts as informed once the data bound it from above
            // even for a car INFORMED_SIGMAS off in what it declared: a claim a controller may
            // act on, where the band is the 2-sigma statement.
            // the axles' and the wheels' bounds bound the one mu
            let (lateral, long) = (&st.bounds.lateral, &st.bounds.longitudinal);
            // |a| falling below its slow filter (a road change, a slide): the filtered
            // forces behind the held lower bounds and the filtered |a| still hold the old
            // road's, and until they show the new one only the present |a| bounds mu from
            // below. Before the drop is clear of the noise, the held bounds follow the
            // present |a| down in proportion: they rest on forces a filter behind, and a
            // force that falls with |a| takes its bound with it (5 % of |a| is more than the
            // margin the bounds keep below a road that changes within 50 ms, `abs-mu-drop`)
            let accel_now = friction_accel_mps2(p, inp, drag_mps2(p, st.filter.vx_mps));
            let floor_mps2 = accel_bound.min(accel_now);
            let lower_share = if st.accel_falling_at(accel_now) {
                0.0
            } else {
                present_share(accel_now, st.channels.accel.y)
            };
            let held_lower = lateral.lower.max(long.lower) * lower_share;
            let held_upper = lateral.upper.min(long.upper);
            let physical = (floor_mps2 / p.g_mps2).clamp(p.mu_min, p.mu_max);
            // clamped: a restored FMU state is finite, not necessarily in range
            mu_lower = mu_lower.min(held_lower.max(physical));
            mu_upper = mu_upper.max(held_upper.min(p.mu_max));
            // a side's own wheels only: |a| is both sides' mean and bounds neither
            for (
                side,
                &SideHeld {
                    held,
                    mu_nominal: nominal,
                },
            ) in sides.iter_mut().zip(&st.bounds.sides)
            {
                let lower = (held.lower * lower_share).clamp(p.mu_min, p.mu_max);
                // the hold may keep a lower bound of the last road above the upper of this one
                let upper = held.upper.clamp(lower, p.mu_max);
                let mu = if nominal > 0.0 { nominal } else { st.filter.mu };
                *side = SideEstimate {
                    mu: mu.clamp(lower, upper),
                    mu_lower: lower,
                    mu_upper: upper,
                };
            }
        }
        // Considering the car's errors, mu is informed once the data bound it from above
        // (and one mu describes the road); paper mode and the plain EKF have only the
        // excitation measure.
        let informed = if self.considers_parameters() {
            moving && st.bounds_inform_mu(p.mu_max) && !on_two_roads(&sides)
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
            ax_bias_mps2: st.filter.ax_bias_mps2,
            cy_factor: st.filter.cy_factor,
            vx_wheels_used: self.vx_wheels_used(&held.fz_n),
            sides,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn side(mu: f64, mu_lower: f64, mu_upper: f64) -> SideEstimate {
        SideEstimate { mu, mu_lower, mu_upper }
    }

    #[test]
    fn sides_that_each_exclude_the_others_reading_are_two_roads() {
        // car 92 of the campaign on split mu (0.85 left, 0.3 right)
        assert!(on_two_roads(&[side(0.658, 0.516, 1.088), side(0.300, 0.197, 0.524)]));
        // one road: each band holds the other's reading
        assert!(!on_two_roads(&[side(0.84, 0.70, 1.00), side(0.86, 0.75, 0.95)]));
        // open bands (no wheel at its limit) say nothing
        assert!(!on_two_roads(&[side(0.5, 0.05, 1.5), side(0.5, 0.05, 1.5)]));
        // one side's reading outside the other's band is not yet two roads
        assert!(!on_two_roads(&[side(0.70, 0.60, 0.80), side(0.55, 0.30, 0.90)]));
    }
}
