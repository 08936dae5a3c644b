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
//! the saturation bounds (`saturation_bounds` below, `saturation.rs`), which do not rest on
//! the linearization (docs/design/honest-band.md).

use crate::kinematics::{Geometry, magnitude};
use crate::lateral::{LateralModel, to_axles};
use crate::params::Params;
use crate::saturation::{AxleEvidence, AxleTires, SaturationTable, ShapeFamily, axle_bounds, nominal_mu, point_bounds};

/// Prior on vy in the identifiability computation (extended mode): a vy error larger than
/// this would show in the wheel-speed channel through vx' = r vy; the EKF's vy is within
/// 0.1 m/s rms in the convergence tests, so this keeps a 3x margin.
const VY_PRIOR_STD_MPS: f64 = 0.3;
/// Force-measurement floor of the band, relative to the vehicle weight (sensor noise).
const FORCE_FLOOR_G: f64 = 0.002;
/// Two standard deviations: about 95 % coverage.
pub const BAND_SIGMAS: f64 = 2.0;
/// How far off in its declared parameters the car may be for `mu_informed` still to hold:
/// a claim a controller acts on must survive more than the band's 2 sigma. At 3 sigma one
/// car of the 200-car campaign (rear Cy -2.1 sigma and the shape C -2.3 sigma, a joint
/// 3.1 sigma) was informed and wrong in 11 % of paper 5.1's samples; at 3.5 none is, for
/// 0.1 s later convergence in 5.3 (docs/bench-results.md, "Dispersion").
pub const INFORMED_SIGMAS: f64 = 3.5;

/// Variance of mu permitted by the tire model's own error, given the residuals of
/// `p.estimator`;
/// `combined_slip_error_n` is each axle's combined-slip error
/// (`lateral::combined_slip_error_n`), weighted as in the EKF so that the band doubts an
/// axle exactly when the filter does. `wheel_mu_std`: the wheels' own measurement of mu
/// (`extended::long_mu_std`), where they give one: its information adds to the axles'.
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
    let floor_n = FORCE_FLOOR_G * p.m_kg * p.g_mps2;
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

/// Inputs of the saturation bounds that the estimator's state holds.
#[derive(Clone, Copy, Debug)]
pub struct Evidence {
    /// measured (M1, M2), filtered
    pub measured: (f64, f64),
    /// linear-tire (M1, M2) at the estimate, equally filtered
    pub linear: (f64, f64),
    pub fz_n: [f64; 4],
    pub fx_n: [f64; 4],
    /// the filtered yaw acceleration, rad/s^2
    pub yaw_accel_radps2: f64,
    /// the estimate's vx and the EKF's standard deviation of vy: a vy error tilts every
    /// slip angle by vy/vx, so it scales the linear force like a Cy error (large at low speed)
    pub vx_mps: f64,
    pub vy_std_mps: f64,
}

/// (lower, upper) on mu from both axles' saturation evidence (`saturation.rs`) under the
/// declared car-parameter errors: each axle bounds the one mu, so the bounds intersect.
/// The stiffness factor's doubt per axle combines, in variance, that axle's Cy error and
/// the share of its Cy that an error of the Cy load law moves at the present loads, the
/// mass error (the measured force scales with m), the tire model's own error
/// (`band_model_error_rel`), the load a CG error moves onto or off the axle, the share
/// of the axle force an Iz error moves between the axles (Iz r' / L), the linear force a
/// vy error moves (each tire's Cy vy/vx), and the force floor. The axle grips mu times its
/// grip load sum k_i Fz_i (`grip.rs`), which an error of the friction's load sensitivity
/// scales: that widens the bounds directly (`load_scaled_bounds`); the declared error of the
/// curve's shape widens them in quadrature (`ShapeFamily::widened`). The upper end is solved
/// per tire, the axle's two at their own loads (`saturation::TireSplit`). One pair of bounds per
/// entry of `sigmas` (the band's and the informed gate's), from one evaluation of the evidence.
pub fn saturation_bounds<const K: usize>(
    p: &Params,
    geo: &Geometry,
    tables: &ShapeFamily<K>,
    e: &Evidence,
    sigmas: [f64; K],
) -> [(f64, f64); K] {
    let u = &p.uncertainty;
    let y = to_axles(geo, e.measured.0, e.measured.1);
    let lin = to_axles(geo, e.linear.0, e.linear.1);
    let floor_n = FORCE_FLOOR_G * p.m_kg * p.g_mps2;
    let weight_shift_n = u.cg_position_m * p.m_kg * p.g_mps2 * geo.inv_wheelbase_1pm;
    let yaw_share_n = u.yaw_inertia_rel * (p.iz_kgm2 * e.yaw_accel_radps2).abs() * geo.inv_wheelbase_1pm;
    let vy_tilt_rad = e.vy_std_mps / e.vx_mps.max(p.vx_min_mps);
    let vy_tilt_n = [
        (geo.stiffness.at(0, e.fz_n[0]).0 + geo.stiffness.at(1, e.fz_n[1]).0) * vy_tilt_rad,
        (geo.stiffness.at(2, e.fz_n[2]).0 + geo.stiffness.at(3, e.fz_n[3]).0) * vy_tilt_rad,
    ];
    let axle = |a: usize, y_n: f64, lin_n: f64, cy_rel: f64| {
        let fz_n = e.fz_n[2 * a] + e.fz_n[2 * a + 1];
        // mu = Y / (grip load g): the grip load's doubt scales mu itself, at any g
        let (grip_n, grip_std) = geo
            .grip
            .grip_load_with_std(&e.fz_n, 2 * a..2 * a + 2, u.friction_load_sensitivity);
        let fx_abs_n = e.fx_n[2 * a].abs() + e.fx_n[2 * a + 1].abs();
        // the axle's stiffness moved by an error of the Cy load law, at these loads
        let (mut cy_n, mut dcy_n) = (0.0, 0.0);
        let mut tires = AxleTires {
            grip_n: [0.0; 2],
            cy_npr: [0.0; 2],
            peak_load_u: [0.0; 2],
            peak_load_rel: u.cy_peak_load_rel,
        };
        for (j, i) in (2 * a..2 * a + 2).enumerate() {
            let fz = e.fz_n[i].max(0.0);
            let cy = geo.stiffness.at(i, e.fz_n[i]).0;
            cy_n += cy;
            dcy_n += cy * geo.stiffness.log_slope_per_peak_factor(i, e.fz_n[i]);
            tires.grip_n[j] = geo.grip.at(i, fz).factor * fz;
            tires.cy_npr[j] = cy;
            tires.peak_load_u[j] = geo.stiffness.peak_load_u(i, fz);
        }
        let rel = |force_n: f64, of_n: f64| if of_n > 0.0 { force_n / of_n } else { 1.0 };
        let cy_load_rel = u.cy_peak_load_rel * rel(dcy_n.abs(), cy_n);
        let var = cy_rel * cy_rel
            + cy_load_rel * cy_load_rel
            + u.mass_rel * u.mass_rel
            + p.band_model_error_rel * p.band_model_error_rel
            + rel(weight_shift_n, fz_n).powi(2)
            + rel(yaw_share_n, y_n.abs()).min(1.0).powi(2)
            + rel(floor_n, lin_n.abs()).min(1.0).powi(2)
            + rel(vy_tilt_n[a], lin_n.abs()).min(1.0).powi(2);
        let evidence = AxleEvidence {
            y_meas_n: y_n,
            linear_n: lin_n,
            fz_n: grip_n,
            fx_abs_n,
            factor_std: var.sqrt(),
            tires: Some(tires),
        };
        (evidence, grip_std)
    };
    let front = axle(0, y.0, lin.0, u.cy_front_rel);
    let rear = axle(1, y.1, lin.1, u.cy_rear_rel);
    let axles = [front, rear];
    let table = tables.nominal();
    // the point the errors spread around, once for every entry of the sigmas
    let center = axles.map(|axle| load_scaled_bounds(table, &axle, 0.0));
    std::array::from_fn(|j| {
        let [(lo_f, up_f), (lo_r, up_r)]: [(f64, f64); 2] = std::array::from_fn(|a| {
            tables.widened(j, load_scaled_bounds(table, &axles[a], sigmas[j]), center[a], |table| {
                point_bounds(table, &axles[a].0)
            })
        });
        (lo_f.max(lo_r), up_f.min(up_r))
    })
}

/// `axle_bounds` of an evidence whose load is known to a relative 1-sigma `load_std`: mu is
/// the force over the load, so the bounds widen by the load's k sigma.
fn load_scaled_bounds(table: &SaturationTable, (evidence, load_std): &(AxleEvidence, f64), sigmas: f64) -> (f64, f64) {
    let (lower, upper) = axle_bounds(table, evidence, sigmas);
    (
        lower / (1.0 + sigmas * load_std),
        upper / (1.0 - sigmas * load_std).max(0.05),
    )
}

/// The smallest slip the wheels resolve (1 sigma): a wheel's effective rolling radius
/// differs from the others' by a few tenths of a percent (load, pressure, wear), and the
/// 5.5 noise (3 % on each wheel speed) leaves about as much after the force filter.
/// Lightly driven or braked wheels slip less than that, and say nothing about mu.
const SLIP_RESOLUTION: f64 = 0.005;

/// Inputs of the longitudinal saturation bounds: per wheel, the force observer's Fx and the
/// linear-tire Fx at the estimated slip, C_kappa Fz kappa, both through the filter of the
/// measured channels.
#[derive(Clone, Copy, Debug)]
pub struct LongitudinalEvidence {
    pub fx_n: [f64; 4],
    pub linear_n: [f64; 4],
    /// their rates, N/s, through the same filter: the lags the observer does not model act on
    /// them (`wheel_evidence`)
    pub fx_rate_nps: [f64; 4],
    pub linear_rate_nps: [f64; 4],
    pub fz_n: [f64; 4],
    /// each wheel's share of its axle's measured lateral force (by load), N: for the upper
    /// bound a tire's side force uses friction too (friction ellipse)
    pub fy_share_n: [f64; 4],
    /// the estimated vx and how far it may be off for a wheel's slip
    /// (`extended::drift_vx_doubt`): a vx error moves every slip by sigma_vx / vx, which is
    /// large against the slip of a lightly braked wheel
    pub vx_mps: f64,
    pub vx_std_mps: f64,
    /// m (ax + drag) in the observer's mass m, N, through the same filter: what the tires
    /// push the car with, measured without the loads (`longitudinal_bounds`)
    pub body_fx_n: f64,
    /// its rate, N/s, through the same filter
    pub body_fx_rate_nps: f64,
    /// each wheel's slip stiffness factor its reading of mu is taken at: its last ramp's
    /// (`slip_slope.rs`) or 1
    pub reading_factor: [f64; 4],
}

/// How far the force observer's Fx lags the wheel's force while it tracks one, s: 1.5 ms
/// on the brake ramp of the cycling ABS stop (`abs-cycling`, plant Fx against Fx_est_fl at
/// 1.01-1.10 s), rounded up. A faster change than its sliding gain follows (an ABS release,
/// 3,500 N in 10 ms) it takes at its rate limit, further behind: the force's rate is then
/// small against the linear force's, and the doubt below large.
const FORCE_OBSERVER_LAG_S: f64 = 0.002;

/// Wheel i's longitudinal saturation evidence and the relative 1-sigma error of its load,
/// None for a wheel without load. The stiffness factor's doubt combines the declared
/// slip-stiffness error, the tire model's own error (`band_model_error_rel`), the slip a vx
/// error fakes, the force floor and the lag that the force and the linear force do not
/// share: the tire's force follows its slip over the relaxation length (a time
/// `relaxation_length_x_m` / vx, 12 ms at 25 m/s for 0.3 m) and the force observer adds
/// its own (`FORCE_OBSERVER_LAG_S`), while the linear force follows the wheel speed at once.
/// Over a lag tau a signal moving at y' is tau y' behind, so rho = Fx / L is off by
/// tau |Fx'/Fx - L'/L| relative: nothing while the forces hold (a wheel past its peak), all
/// of it on a brake ramp or release, where the unshared lag made the wheels look saturated
/// at the wrong mu (the cycling stop's first release and reapply read 0.61 on a road of
/// 0.85 and held mu_est below 0.80 for 0.3 s). The load does not scale rho here (Fx comes from the
/// wheel torques, not from m a), it scales mu = Fx / (k Fz g) instead, so the mass and CG
/// errors and that of the friction's load sensitivity (k, `grip.rs`) are the load's error.
fn wheel_evidence(p: &Params, geo: &Geometry, e: &LongitudinalEvidence, i: usize) -> Option<(AxleEvidence, f64)> {
    let u = &p.uncertainty;
    let (fz, lin) = (e.fz_n[i], e.linear_n[i]);
    if fz <= 0.0 {
        return None;
    }
    let floor_n = FORCE_FLOOR_G * p.m_kg * p.g_mps2;
    // the slip a vx error fakes, and the slip resolution, against this wheel's slip
    // lin / (C_kappa Fz)
    let slip = lin.abs() / (p.slip_stiffness_per_load * fz);
    let fake_slip = magnitude(e.vx_std_mps / e.vx_mps.max(p.vx_min_mps), SLIP_RESOLUTION);
    let rel = |part: f64, of: f64| if of > 0.0 { (part / of).min(1.0) } else { 1.0 };
    // rho = Fx / L is off by the lag its two sides do not share, tau |Fx'/Fx - L'/L|
    let lag_s = p.relaxation_time_x_s(e.vx_mps) + FORCE_OBSERVER_LAG_S;
    let rate_gap = (e.fx_rate_nps[i] * lin - e.linear_rate_nps[i] * e.fx_n[i]).abs();
    let lag_rel = rel(lag_s * rate_gap, (e.fx_n[i] * lin).abs());
    let var = u.slip_stiffness_rel * u.slip_stiffness_rel
        + p.band_model_error_rel * p.band_model_error_rel
        + rel(fake_slip, slip).powi(2)
        + rel(floor_n, lin.abs()).powi(2)
        + lag_rel * lag_rel;
    let weight_shift_n = u.cg_position_m * p.m_kg * p.g_mps2 * geo.inv_wheelbase_1pm;
    let (grip_n, grip_std) = geo
        .grip
        .grip_load_with_std(&e.fz_n, i..i + 1, u.friction_load_sensitivity);
    let load_std = (u.mass_rel * u.mass_rel + (weight_shift_n / fz).powi(2) + grip_std * grip_std).sqrt();
    let evidence = AxleEvidence {
        y_meas_n: e.fx_n[i],
        linear_n: lin,
        fz_n: grip_n,
        fx_abs_n: e.fy_share_n[i].abs(),
        factor_std: var.sqrt(),
        tires: None,
    };
    Some((evidence, load_std))
}

/// The mass ratio m |a| / sum |Fx_i| compares the accelerometer with the wheel torques,
/// which reach the observer by different paths: bus frames and latencies (10-30 ms on a
/// production car), the torque estimates' own lags, the force observer's. Over an unshared
/// lag tau the ratio is off by tau |B'/B - S'/S| (B the body force, S the sum, both
/// through the same filter), so a sample counts only while that is at most
/// `MASS_RATIO_STEADY_ERROR` for a lag of `MASS_RATIO_LAG_S`: not on a brake ramp, where
/// the ratio read 2.5 with a production car's buses (docs/design/braking.md).
const MASS_RATIO_LAG_S: f64 = 0.05;
const MASS_RATIO_STEADY_ERROR: f64 = 0.01;

/// What the wheels' longitudinal slip and force say about mu (`longitudinal_bounds`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelBounds<const K: usize> {
    /// (lower, upper) per entry of the `sigmas` asked for
    pub bounds: [(f64, f64); K],
    /// mu at the nominal slip stiffness and loads: the load-weighted mean over the wheels
    /// whose slip says something (`saturation::nominal_mu`); None where none does
    pub nominal_mu: Option<f64>,
    /// each wheel's own mu at the nominal slip stiffness and load, its side force's share
    /// counted, 0 where its slip says nothing: what a wheel on another road than the
    /// others shows (split mu)
    pub wheel_mu: [f64; 4],
    /// m |a| / sum |Fx_i|, the declared mass over the true one, where every wheel reads a
    /// mu (and so carries force): what `nominal_mu` is to be scaled by, averaged over time
    pub mass_ratio: Option<f64>,
    /// the same bounds and nominal mu per side of the car, [left, right], from the two
    /// wheels on that side only: each bounds the road under it, which on split mu is not
    /// the other side's
    pub sides: [SideBounds<K>; 2],
}

/// What one side's wheels (fl and rl, or fr and rr) say about the friction under them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SideBounds<const K: usize> {
    pub bounds: [(f64, f64); K],
    /// their load-weighted mean of `WheelBounds::wheel_mu`, None where neither reads one
    pub nominal_mu: Option<f64>,
}

impl<const K: usize> SideBounds<K> {
    /// Nothing said: (0, inf) at every sigma.
    pub const OPEN: Self = SideBounds {
        bounds: [(0.0, f64::INFINITY); K],
        nominal_mu: None,
    };
}

/// Largest |Fy| / |Fx| of a wheel whose own mu counts in its side's reading: at 0.25 the
/// side force adds 3 % to it, so a share off by half moves it by 1.5 %. On the nominal
/// split-mu stop the readings without this drifted from 0.85 / 0.30 to 0.71 / 0.44 as the
/// car yawed (`docs/design/braking.md`).
pub const SIDE_READING_FY_SHARE: f64 = 0.25;

/// The wheels on the car's left (fl, rl) and right (fr, rr) side, in wheel order.
pub const SIDE_WHEELS: [[usize; 2]; 2] = [[0, 2], [1, 3]];

/// (lower, upper) on mu from the wheels' longitudinal slip and force (`saturation.rs`, with
/// the longitudinal curve), one pair per entry of `sigmas`: for a wheel as for an axle,
/// rho = Fx / (C_kappa Fz kappa) = g(q) / q with q = C_kappa kappa / mu (`wheel_evidence`
/// for the errors). Every wheel bounds the one mu: the bounds intersect.
pub fn longitudinal_bounds<const K: usize>(
    p: &Params,
    geo: &Geometry,
    table: &SaturationTable,
    e: &LongitudinalEvidence,
    sigmas: [f64; K],
) -> WheelBounds<K> {
    let mut bounds = [(0.0f64, f64::INFINITY); K];
    let (mut sum, mut weight) = (0.0, 0.0);
    let mut reading = 0;
    let mut wheel_mu = [0.0; 4];
    let mut wheel_bounds = [[(0.0f64, f64::INFINITY); K]; 4];
    for i in 0..4 {
        let Some(evidence) = wheel_evidence(p, geo, e, i) else {
            continue;
        };
        for (k, wheel) in sigmas.iter().zip(&mut wheel_bounds[i]) {
            *wheel = load_scaled_bounds(table, &evidence, *k);
        }
        if let Some(mu) = nominal_mu(table, &evidence.0, e.reading_factor[i]) {
            sum += mu * e.fz_n[i];
            weight += e.fz_n[i];
            reading += 1;
            // the friction its side force uses as well: a wheel at its peak carries
            // hypot(Fx, Fy) = mu Fz, and Fx alone would read a turning wheel's mu low
            let fx = e.fx_n[i].abs();
            if fx > 0.0 {
                wheel_mu[i] = mu * magnitude(fx, e.fy_share_n[i]) / fx;
            }
        }
    }
    let intersect = |into: &mut [(f64, f64); K], of: &[(f64, f64); K]| {
        for ((lower, upper), (lo, up)) in into.iter_mut().zip(of) {
            *lower = lower.max(*lo);
            *upper = upper.min(*up);
        }
    };
    for wheel in &wheel_bounds {
        intersect(&mut bounds, wheel);
    }
    let sides = SIDE_WHEELS.map(|[front, rear]| {
        let mut side = SideBounds::OPEN;
        intersect(&mut side.bounds, &wheel_bounds[front]);
        intersect(&mut side.bounds, &wheel_bounds[rear]);
        // Bounds that cross say the two wheels are on different roads (a road change
        // reaches the front wheel first): the side's road is then either's.
        for (k, bounds) in side.bounds.iter_mut().enumerate() {
            let ((lo_f, up_f), (lo_r, up_r)) = (wheel_bounds[front][k], wheel_bounds[rear][k]);
            if bounds.0 > bounds.1 {
                *bounds = (lo_f.min(lo_r), up_f.max(up_r));
            }
        }
        let (mut sum, mut weight) = (0.0, 0.0);
        for i in [front, rear] {
            // the side force in a wheel's own mu is its share of the axle's by load, which
            // on split mu is a guess (the icy wheel, its friction used up by the braking,
            // carries less): its reading counts where that guess can matter little
            let side_force_small = e.fy_share_n[i].abs() <= SIDE_READING_FY_SHARE * e.fx_n[i].abs();
            if wheel_mu[i] > 0.0 && side_force_small {
                sum += wheel_mu[i] * e.fz_n[i];
                weight += e.fz_n[i];
            }
        }
        side.nominal_mu = (weight > 0.0).then(|| sum / weight);
        side
    });
    // Every wheel reads mu = |Fx_i| / (Fz_i g_i) through a load Fz_i that rests on the
    // declared mass: a car 7 % heavier than declared reads 7 % high. The wheels' forces
    // also sum to what the accelerometer measures, m a with the true mass, so where every
    // wheel reads a mu (and carries the force) m |a| / sum |Fx_i| is the declared mass over
    // the true one (and a common scale error of the Fx).
    let fx_sum: f64 = e.fx_n.iter().map(|f| f.abs()).sum();
    let fx_sum_rate: f64 = e
        .fx_n
        .iter()
        .zip(&e.fx_rate_nps)
        .map(|(f, rate)| f.signum() * rate)
        .sum();
    let body_rate = e.body_fx_n.signum() * e.body_fx_rate_nps;
    let steady = fx_sum > 0.0
        && e.body_fx_n != 0.0
        && MASS_RATIO_LAG_S * (body_rate / e.body_fx_n.abs() - fx_sum_rate / fx_sum).abs() <= MASS_RATIO_STEADY_ERROR;
    WheelBounds {
        bounds,
        nominal_mu: (weight > 0.0).then(|| sum / weight),
        wheel_mu,
        mass_ratio: (reading == 4 && steady).then(|| e.body_fx_n.abs() / fx_sum),
        sides,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Uncertainty;
    use crate::tire::TireCurve;

    /// The observer with the bench plant's longitudinal tire shape (C = 1.65, E = 0).
    fn bench_plant_longitudinal_curve() -> Params {
        Params {
            tire_curve_x: TireCurve::MagicFormula {
                shape_c: 1.65,
                curvature_e: 0.0,
            },
            ..Params::default()
        }
    }

    /// Four equal wheels of load `fz` braked at slip `kappa` on a road of `mu`, their true
    /// slip stiffness `c` times the observer's, vx known to `vx_std`.
    fn braked(p: &Params, mu: f64, kappa: f64, c: f64, vx_std: f64) -> LongitudinalEvidence {
        let fz = 4000.0;
        let q = c * p.slip_stiffness_per_load * kappa / mu;
        let fx = mu * fz * p.tire_curve_x.eval(q).0;
        LongitudinalEvidence {
            fx_n: [fx; 4],
            linear_n: [p.slip_stiffness_per_load * fz * kappa; 4],
            fx_rate_nps: [0.0; 4],
            linear_rate_nps: [0.0; 4],
            fz_n: [fz; 4],
            fy_share_n: [0.0; 4],
            vx_mps: 20.0,
            vx_std_mps: vx_std,
            // the car the observer was told: m a is the wheels' force
            body_fx_n: 4.0 * fx,
            body_fx_rate_nps: 0.0,
            reading_factor: [1.0; 4],
        }
    }

    /// `braked` with each wheel on its own road, held just past its peak.
    fn braked_on(p: &Params, roads: [f64; 4]) -> LongitudinalEvidence {
        let mut e = braked(p, 0.85, -0.1, 1.0, 0.05);
        for (i, &mu) in roads.iter().enumerate() {
            let kappa = -1.1 * 0.128 * mu;
            e.fx_n[i] = mu * e.fz_n[i] * p.tire_curve_x.eval(p.slip_stiffness_per_load * kappa / mu).0;
            e.linear_n[i] = p.slip_stiffness_per_load * e.fz_n[i] * kappa;
        }
        e
    }

    #[test]
    fn the_wheels_bound_mu_from_both_sides_past_the_peak_and_hold_the_truth() {
        let p = bench_plant_longitudinal_curve();
        let geo = Geometry::new(&p);
        let table = SaturationTable::new(&p.tire_curve_x);
        // an ABS just past the peak (the plant's kappa_peak = 0.128 mu): on every road and
        // for every slip stiffness within the declared 2 sigma, the band's bounds hold mu;
        // a stiffer tire than the observer's looks less saturated and may leave it open above
        for mu in [0.3, 0.85, 1.0] {
            for c in [0.7, 1.0, 1.3] {
                let kappa = -1.1 * 0.128 * mu / c;
                let [(lo, up)] =
                    longitudinal_bounds(&p, &geo, &table, &braked(&p, mu, kappa, c, 0.05), [BAND_SIGMAS]).bounds;
                assert!(lo <= mu && mu <= up, "mu {mu} c {c}: [{lo}, {up}]");
                assert!(c > 1.0 || up < 2.0 * mu, "mu {mu} c {c}: [{lo}, {up}]");
            }
            let kappa = -1.1 * 0.128 * mu;
            let nominal = longitudinal_bounds(&p, &geo, &table, &braked(&p, mu, kappa, 1.0, 0.05), [BAND_SIGMAS])
                .nominal_mu
                .unwrap();
            assert!((nominal - mu).abs() < 0.01 * mu, "{nominal} vs {mu}");
        }
        // gentle braking (slip 1 %, linear): a lower bound only
        let [(lo, up)] =
            longitudinal_bounds(&p, &geo, &table, &braked(&p, 0.85, -0.01, 1.0, 0.05), [BAND_SIGMAS]).bounds;
        assert!(up.is_infinite() && lo < 0.85, "[{lo}, {up}]");
        // the same ABS slip with vx known only to 2 m/s: it could be fake, no upper bound
        let [(_, up)] = longitudinal_bounds(&p, &geo, &table, &braked(&p, 0.3, -0.042, 1.0, 2.0), [BAND_SIGMAS]).bounds;
        assert!(up.is_infinite(), "{up}");
    }

    /// A tire 30 % softer than declared, held just past its own peak: at the declared slip
    /// stiffness it reads as one far past it, where a lower g means a higher mu; at the
    /// stiffness its brake ramp showed (`slip_slope.rs`) it reads its road. The bounds are
    /// the declared doubt's either way.
    #[test]
    fn a_soft_tire_reads_its_road_at_the_stiffness_its_ramp_showed() {
        let p = bench_plant_longitudinal_curve();
        let (geo, table) = (Geometry::new(&p), SaturationTable::new(&p.tire_curve_x));
        let (mu, c) = (0.85, 0.7);
        let mut e = braked(&p, mu, -1.1 * 0.128 * mu / c, c, 0.05);
        let declared = longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]);
        assert!(declared.nominal_mu.unwrap() > mu + 0.03, "{:?}", declared.nominal_mu);
        e.reading_factor = [c; 4];
        let ramp = longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]);
        let read = ramp.nominal_mu.unwrap();
        assert!((read - mu).abs() < 0.01 * mu, "{read}");
        assert_eq!(ramp.bounds, declared.bounds);
    }

    /// An ABS release: the wheel speed recovers faster than the force follows it (tire
    /// relaxation, the force observer), and for those milliseconds the force stands high
    /// against a falling linear force, which reads as saturation at the wrong mu. The
    /// bounds doubt it in proportion to the rates' gap, and not a lag both sides share.
    #[test]
    fn a_force_that_lags_its_slip_widens_the_wheels_bounds() {
        let p = bench_plant_longitudinal_curve();
        let (geo, table) = (Geometry::new(&p), SaturationTable::new(&p.tire_curve_x));
        let mu = 0.85;
        let holding = braked(&p, mu, -1.1 * 0.128 * mu, 1.0, 0.05);
        let bounds = |e: &LongitudinalEvidence| {
            let [b] = longitudinal_bounds(&p, &geo, &table, e, [BAND_SIGMAS]).bounds;
            b
        };
        let steady = bounds(&holding);
        // the linear force falling at 20 /s relative (the slip halves in 35 ms), the force not yet
        let mut releasing = holding;
        releasing.linear_rate_nps = holding.linear_n.map(|l| -20.0 * l);
        let doubted = bounds(&releasing);
        // (past the peak the lower end is the peak's, which no stiffness moves)
        assert!(
            doubted.0 <= steady.0 && doubted.1 > steady.1,
            "{doubted:?} vs {steady:?}"
        );
        // both falling alike: a lag they share, no doubt
        releasing.fx_rate_nps = holding.fx_n.map(|f| -20.0 * f);
        assert_eq!(bounds(&releasing), steady);
        // no lag declared: only the force observer's own
        let p0 = Params {
            relaxation_length_x_m: 0.0,
            ..p
        };
        releasing.fx_rate_nps = [0.0; 4];
        let [small] = longitudinal_bounds(&p0, &geo, &table, &releasing, [BAND_SIGMAS]).bounds;
        assert!(small.1 < doubted.1, "{small:?} vs {doubted:?}");
    }

    /// A car 10 % heavier than declared: its wheels' loads are 10 % above the observer's,
    /// each reads mu 10 % high, and the accelerometer's m a (in the declared mass, 10 %
    /// below the wheels' summed force) gives the ratio that takes it off.
    #[test]
    fn the_wheels_mean_is_free_of_a_mass_error() {
        let p = bench_plant_longitudinal_curve();
        let (geo, table) = (Geometry::new(&p), SaturationTable::new(&p.tire_curve_x));
        let (mu, heavier) = (0.85, 1.1);
        let kappa = -1.1 * 0.128 * mu;
        let mut e = braked(&p, mu, kappa, 1.0, 0.05);
        e.fx_n = e.fx_n.map(|fx| heavier * fx);
        let wheels_sum: f64 = e.fx_n.iter().sum();
        e.body_fx_n = wheels_sum / heavier;
        let read = longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]);
        let corrected = read.nominal_mu.unwrap() * read.mass_ratio.unwrap();
        assert!((corrected - mu).abs() < 0.01 * mu, "{corrected}");
        // each wheel alone still reads the heavier car's 10 % more
        assert!(
            read.wheel_mu.iter().all(|&m| (m / mu - heavier).abs() < 0.01),
            "{:?}",
            read.wheel_mu
        );
        // with a wheel that reads nothing the forces cannot tell the mass
        e.linear_n[3] = 0.0;
        assert_eq!(
            longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]).mass_ratio,
            None
        );
    }

    /// Split mu: each wheel's own mu is its road's, and a side force (the car yawing on
    /// split mu) counts in it, where Fx alone would read the wheel's friction low.
    #[test]
    fn each_wheel_reads_its_own_road_on_split_mu() {
        let p = bench_plant_longitudinal_curve();
        let (geo, table) = (Geometry::new(&p), SaturationTable::new(&p.tire_curve_x));
        let roads = [0.85, 0.3, 0.85, 0.3];
        let mut e = braked_on(&p, roads);
        let bounds = longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]);
        let read = bounds.wheel_mu;
        for (i, (&got, &mu)) in read.iter().zip(&roads).enumerate() {
            assert!((got - mu).abs() < 0.01 * mu, "wheel {i}: {got} vs {mu}");
        }
        // each side's bounds hold its own road, and the dry side's lower bound is above the
        // icy side's upper: one band for both would have to exclude one of them
        let [left, right] = bounds.sides;
        let [(lo_l, up_l)] = left.bounds;
        let [(lo_r, up_r)] = right.bounds;
        assert!(lo_l <= 0.85 && 0.85 <= up_l, "left [{lo_l}, {up_l}]");
        assert!(lo_r <= 0.3 && 0.3 <= up_r, "right [{lo_r}, {up_r}]");
        assert!(lo_l > up_r, "left [{lo_l}, {up_l}], right [{lo_r}, {up_r}]");
        for (side, mu) in [(left, 0.85), (right, 0.3)] {
            let got = side.nominal_mu.unwrap();
            assert!((got - mu).abs() < 0.01 * mu, "{got} vs {mu}");
        }
        // the same wheels with a side force of half their Fx each read sqrt(1.25) more,
        // and their sides read nothing: the side force's split is a guess there
        e.fy_share_n = e.fx_n.map(|fx| 0.5 * fx);
        let turning = longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]);
        for (got, flat) in turning.wheel_mu.iter().zip(&read) {
            assert!((got / flat - 1.25f64.sqrt()).abs() < 1e-12, "{got} vs {flat}");
        }
        assert!(turning.sides.iter().all(|side| side.nominal_mu.is_none()));
        // a side force of a fifth of Fx: read, 2 % above the road
        e.fy_share_n = e.fx_n.map(|fx| 0.2 * fx);
        let sides = longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]).sides;
        for (side, mu) in sides.iter().zip([0.85, 0.3]) {
            let got = side.nominal_mu.unwrap();
            assert!((got / mu - 1.04f64.sqrt()).abs() < 0.01, "{got} vs {mu}");
        }
        // a wheel rolling freely says nothing
        e.linear_n[0] = 0.0;
        assert_eq!(
            longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]).wheel_mu[0],
            0.0
        );
    }

    /// A road change reaches a side's front wheel first: its two wheels' bounds cross, and
    /// the side's band is then the hull of both, which holds either road.
    #[test]
    fn a_side_on_two_roads_bounds_either() {
        let p = bench_plant_longitudinal_curve();
        let (geo, table) = (Geometry::new(&p), SaturationTable::new(&p.tire_curve_x));
        let e = braked_on(&p, [0.3, 0.3, 0.85, 0.85]);
        for side in longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]).sides {
            let [(lo, up)] = side.bounds;
            assert!(lo <= 0.3 && 0.85 <= up, "[{lo}, {up}]");
        }
    }

    /// Braking at 0.85 g moves load forwards; tires whose peak friction falls with the load
    /// (the truth's p_D -0.2, two declared sigmas from the observer's -0.1 +- 0.05) grip
    /// less per newton on the loaded front wheels: the bounds hold the road's mu there only
    /// when the observer knows the law.
    #[test]
    fn the_wheels_bounds_hold_mu_under_load_transfer_with_the_grip_law_declared() {
        let observer_with = |sensitivity: f64, std: f64| Params {
            friction_load_sensitivity: sensitivity,
            // the other errors at 0: the grip law alone
            uncertainty: Uncertainty {
                friction_load_sensitivity: std,
                ..Uncertainty::NONE
            },
            ..Params::default()
        };
        let (mu, true_sensitivity) = (0.85, -0.2);
        let l = Params::default().lf_m + Params::default().lr_m;
        let p0 = Params::default();
        let static_n = [p0.lr_m, p0.lr_m, p0.lf_m, p0.lf_m].map(|arm| 0.5 * p0.m_kg * p0.g_mps2 * arm / l);
        // 0.85 g with h = 0.46 m moves 2 x 1,230 N onto the front wheels
        let shift_n = 0.5 * p0.m_kg * 0.85 * p0.g_mps2 * p0.h_m / l;
        let fz: [f64; 4] = std::array::from_fn(|i| static_n[i] + if i < 2 { shift_n } else { -shift_n });
        let evidence = |p: &Params| {
            // each wheel just past its peak
            let (mut fx, mut linear) = ([0.0; 4], [0.0; 4]);
            for i in 0..4 {
                let mu_tire = mu * (1.0 + true_sensitivity * (fz[i] / static_n[i] - 1.0));
                let kappa = -1.1 * 0.128 * mu_tire;
                fx[i] = mu_tire * fz[i] * p.tire_curve_x.eval(p.slip_stiffness_per_load * kappa / mu_tire).0;
                linear[i] = p.slip_stiffness_per_load * fz[i] * kappa;
            }
            LongitudinalEvidence {
                fx_n: fx,
                linear_n: linear,
                fx_rate_nps: [0.0; 4],
                linear_rate_nps: [0.0; 4],
                fz_n: fz,
                fy_share_n: [0.0; 4],
                vx_mps: 20.0,
                vx_std_mps: 0.05,
                body_fx_n: fx.iter().sum(),
                body_fx_rate_nps: 0.0,
                reading_factor: [1.0; 4],
            }
        };
        let bounds = |p: &Params| {
            let table = SaturationTable::new(&p.tire_curve_x);
            let [(lo, up)] = longitudinal_bounds(p, &Geometry::new(p), &table, &evidence(p), [BAND_SIGMAS]).bounds;
            (lo, up)
        };
        let (lo, up) = bounds(&observer_with(-0.1, 0.05));
        assert!(lo <= mu && mu <= up, "[{lo}, {up}]");
        assert!(up - lo < 0.5, "past the peak the wheels bound mu: [{lo}, {up}]");
        // friction in proportion to the load, and sure of it: the loaded front wheels read
        // a lower road mu than the rear ones, and the bounds miss the truth (they cross:
        // 0.90 from below, 0.81 from above)
        let (lo, up) = bounds(&observer_with(0.0, 0.0));
        assert!(!(lo <= mu && mu <= up), "[{lo}, {up}]");
    }
}
