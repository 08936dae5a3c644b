//! What every estimator's sub-step reads: the step size and what the held inputs give
//! (computed once per `Observer::step`), and the physical range of mu. Below the
//! estimators (`paper.rs`, `extended/mod.rs`, `gauss_newton.rs`), which the observer drives.

use crate::filters::{SecondOrderCoeffs, first_order_gain};
use crate::inputs::Inputs;
use crate::kinematics::{Geometry, Steering};
use crate::loads::{load_shift_per_cg_npm, normal_loads_n};
use crate::params::Params;

/// Time constant of the low-pass on mu_hat's rate that widens the band while mu_hat moves:
/// short enough that its memory of a fast drop does not outlast the drop (from mu_hat(0) =
/// 1.0 in 5.3, 0.3 s still added 0.018 to the band 1.2 s after the estimate had settled),
/// long enough to smooth the rate's noise. 0.1 and 0.2 s meet every floor and differ by
/// < 0.02 elsewhere (docs/experiments.md); 0.2 keeps twice the smoothing.
pub const MU_RATE_TAU_S: f64 = 0.2;

/// How fast a held saturation bound may narrow (`bounds::hold`): a few
/// times the tires' relaxation lag (0.25 m at 20 m/s is 12 ms). Measured against 0.3 s on
/// 50 dispersed cars: the same share of runs with >= 95 % coverage in every scenario, a
/// lower 5th-percentile coverage (5.1: 69 % against 82 %), and the mu step's band 2 s
/// after the change 0.11-0.13 wide against 0.16-0.22 (`bench floors`).
pub const SATURATION_RELEASE_TAU_S: f64 = 0.1;
/// Time constant of the average of the declared over the true mass that the wheels' mean mu
/// is scaled by (`bounds::wheels::WheelBounds::mass_ratio`): the mass does not change within a stop,
/// while the ratio of the filtered forces swings with each cycle of an ABS, against the
/// wheels' readings (unaveraged, it put the cycling stop 0.2 s later within 0.05).
pub const MASS_RATIO_TAU_S: f64 = 0.3;

/// Time constant of the fast |a| filter (`Channels::accel_bound_mps2`): 20 ms follows a road
/// change within the force filters' own lag and still averages 5.5's sensor noise down by 6.
pub const ACCEL_FAST_TAU_S: f64 = 0.02;

/// The consistency monitor (`extended/mod.rs`) low-passes the axle innovations with this time
/// constant.
pub const INNOVATION_TAU_S: f64 = 0.2;

/// The Fx terms of the lateral-force and yaw-moment balances, with Fx eliminated through
/// the wheel dynamics (eq 11), Fx_i = (T_i - B omega_i)/Reff - (Iw/Reff) omega_i':
/// weights s_i = sin d_i (lateral) and c_i = x_i sin d_i - y_i cos d_i (moment); returned are
/// the static parts sum w_i (T_i - B omega_i)/Reff and the speed sums sum w_i omega_i whose
/// filtered derivatives give the inertial parts.
///
/// Why not the super-twisting Fx_hat here: with 3 % wheel-speed noise its estimate carries
/// about 190 N rms per wheel, concentrated at low frequency (the sign term makes z a
/// random walk), and b/2 (Fx_r - Fx_l) in the yaw moment then drives mu along its weak
/// direction. The linear form has a known noise transfer and shares the yaw-acceleration
/// filter, hence its lag. The paper mode keeps eq 28's Fx_hat as published.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FxTerms {
    pub lateral_static_n: f64,
    pub lateral_speed_radps: f64,
    pub moment_static_nm: f64,
    pub moment_speed_mradps: f64,
}

fn fx_terms(p: &Params, geo: &Geometry, inp: &Inputs, steer: &Steering) -> FxTerms {
    let mut t = FxTerms {
        lateral_static_n: 0.0,
        lateral_speed_radps: 0.0,
        moment_static_nm: 0.0,
        moment_speed_mradps: 0.0,
    };
    for i in 0..4 {
        let (s, c) = (steer.sin[i], steer.cos[i]);
        let arm_m = geo.x_m[i] * s - geo.y_m[i] * c;
        let omega = inp.omega_radps[i];
        let static_n = (inp.torque_nm[i] - p.b_nms * omega) / p.reff_m;
        t.lateral_static_n += s * static_n;
        t.lateral_speed_radps += s * omega;
        t.moment_static_nm += arm_m * static_n;
        t.moment_speed_mradps += arm_m * omega;
    }
    t
}

/// Everything that depends on the step size only: divisions done once per `step`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StepSize {
    pub h_s: f64,
    pub inv_h: f64,
    pub filter: SecondOrderCoeffs,
    pub accel_gain: f64,
    pub accel_fast_gain: f64,
    pub mu_rate_gain: f64,
    pub innovation_gain: f64,
    pub saturation_release_gain: f64,
    pub mass_ratio_gain: f64,
}

impl StepSize {
    pub fn new(p: &Params, h_s: f64) -> Self {
        let wc = 2.0 * std::f64::consts::PI * p.yaw_accel_cutoff_hz;
        StepSize {
            h_s,
            inv_h: 1.0 / h_s,
            filter: SecondOrderCoeffs::new(wc, h_s),
            accel_gain: first_order_gain(p.accel_filter_tau_s, h_s),
            accel_fast_gain: first_order_gain(ACCEL_FAST_TAU_S, h_s),
            mu_rate_gain: first_order_gain(MU_RATE_TAU_S, h_s),
            innovation_gain: first_order_gain(INNOVATION_TAU_S, h_s),
            saturation_release_gain: first_order_gain(SATURATION_RELEASE_TAU_S, h_s),
            mass_ratio_gain: first_order_gain(MASS_RATIO_TAU_S, h_s),
        }
    }
}

/// Everything that depends on the inputs only: computed once per `step` and shared by its
/// sub-steps (the inputs are held), which keeps trigonometry out of the inner loop.
/// Crate-internal: `Observer::step` builds it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Held {
    pub inputs: Inputs,
    pub steer: Steering,
    pub fz_n: [f64; 4],
    /// the loads friction acts on (`grip.rs`)
    pub grip_loads_n: [f64; 4],
    /// the loads' shift per metre of CG error (the consider filter's CG sensitivity)
    pub dfz_dcg_npm: [f64; 4],
    pub fx: FxTerms,
}

impl Held {
    pub fn new(p: &Params, geo: &Geometry, inputs: &Inputs) -> Self {
        let steer = Steering::new(&inputs.delta_rad);
        let fz_n = normal_loads_n(p, inputs.ax_mps2, inputs.ay_mps2);
        Held {
            inputs: *inputs,
            steer,
            fz_n,
            grip_loads_n: geo.grip.grip_loads_n(&fz_n),
            dfz_dcg_npm: load_shift_per_cg_npm(p, inputs.ay_mps2),
            fx: fx_terms(p, geo, inputs, &steer),
        }
    }
}

/// Physical range of mu: [mu_min, mu_max] and never below the filtered |a|/g.
pub fn project_mu(p: &Params, geo: &Geometry, mu: f64, accel_mag_mps2: f64) -> f64 {
    let lower = (accel_mag_mps2 * geo.inv_g_s2pm).clamp(p.mu_min, p.mu_max);
    mu.clamp(lower, p.mu_max)
}
