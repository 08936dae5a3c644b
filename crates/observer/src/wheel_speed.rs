//! vx from the wheel speeds, and which wheels may give it.
//!
//! A wheel measures the speed of its contact point only while it rolls freely: under a
//! longitudinal force Fx its slip ratio kappa = (omega Reff - v_xw) / v_xw is, in the linear
//! range of the tire, Fx / (C_kappa Fz), and beyond the force peak it is anything (an ABS
//! holds every braked wheel there, a spinning driven wheel is there). The EKF therefore
//! takes each selected wheel's speed
//! * corrected by its linear slip, v_xw = omega Reff / (1 + Fx / (C_kappa Fz)), and
//! * weighted by how far its force is from where the slip stops being linear: its force
//!   per load against the friction the data guarantee, use = |Fx| / (mu_lower Fz). Up to
//!   `FULL_TRUST_USE` the wheel counts fully; from `NO_TRUST_USE` on not at all, and vx
//!   follows the accelerometer (vx' = r vy + ax) alone.
//!
//! mu_lower (never above the true mu) makes `use` an upper bound of the wheel's true
//! friction use, so a wheel is never trusted nearer its peak than these constants say.
//! On the Magic Formula with C = 1.65 (the longitudinal shape of the bench's plant) the slip
//! at half the peak force is 1.09 times the linear slip, at 0.8 of it 1.3 times: the
//! correction leaves 0.2 % and 1.3 % of vx at those points. In any braking or traction
//! worth the name |Fx| / Fz is close to |a| / g, i.e. to mu_lower: those wheels are set
//! aside and the accelerometer carries vx. (The linear slip-force relation at small slip
//! is the one slip-slope friction estimation rests on: F. Gustafsson, *Slip-based
//! tire-road friction estimation*, Automatica 33(6), 1997.)

use crate::inputs::Inputs;
use crate::kinematics::{Geometry, Steering, wheel_speed_vx_exact_mps};
use crate::params::Params;
use crate::state::State;

/// Friction use up to which a wheel's (slip-corrected) speed is fully trusted.
pub const FULL_TRUST_USE: f64 = 0.5;
/// Friction use from which a wheel's speed is not used at all.
pub const NO_TRUST_USE: f64 = 0.8;
/// A wheel counts as used (the `vxWheelsUsed` output) above this weight.
const USED_WEIGHT: f64 = 0.5;

/// Mean of the selected wheels' rolling-kinematics vx at lateral velocity `vy_mps`,
/// as if every wheel rolled freely.
pub fn wheel_speed_vx_mps(p: &Params, geo: &Geometry, inp: &Inputs, steer: &Steering, vy_mps: f64) -> f64 {
    let mut sum = 0.0;
    for i in 0..4 {
        if p.velocity_wheels[i] {
            sum += wheel_speed_vx_exact_mps(geo, p, i, inp.omega_radps[i], inp.yaw_rate_radps, steer, vy_mps);
        }
    }
    sum * geo.inv_velocity_wheels
}

/// Slip ratio of wheel i, (omega Reff - v_xw) / |v_xw|, at the estimated body velocity
/// (v_xw: the contact point's speed along the wheel), with |v_xw| floored at `vx_min_mps`.
pub fn slip_ratio(
    p: &Params,
    geo: &Geometry,
    i: usize,
    omega_radps: f64,
    r_radps: f64,
    steer: &Steering,
    v: (f64, f64),
) -> f64 {
    let (vx, vy) = v;
    let v_xw = (vx - geo.y_m[i] * r_radps) * steer.cos[i] + (vy + geo.x_m[i] * r_radps) * steer.sin[i];
    (omega_radps * p.reff_m - v_xw) / v_xw.abs().max(p.vx_min_mps)
}

/// Each wheel's linear-tire Fx, C_kappa Fz kappa, at the estimated slip.
pub fn linear_fx_n(
    p: &Params,
    geo: &Geometry,
    inp: &Inputs,
    steer: &Steering,
    v: (f64, f64),
    fz_n: &[f64; 4],
) -> [f64; 4] {
    std::array::from_fn(|i| {
        let kappa = slip_ratio(p, geo, i, inp.omega_radps[i], inp.yaw_rate_radps, steer, v);
        p.slip_stiffness_per_load * fz_n[i] * kappa
    })
}

/// The friction the data guarantee: the filtered |a| / g, the lower of the slow and the fast
/// filter (right after a road change the slow one still holds the old road, and a wheel
/// judged against it would look free while it slides) and, where car-parameter errors are
/// `considered`, the held saturation lower bound.
pub(crate) fn guaranteed_mu(p: &Params, st: &State, considered: bool) -> f64 {
    let physical = st.accel_bound_mps2(true) / p.g_mps2;
    let saturation = if considered { st.saturation.lower } else { 0.0 };
    physical.max(saturation).max(p.mu_min)
}

/// Wheel i's weight as a vx measurement: 0 unless it is selected, else its `trust`, judged
/// by the larger of its estimated |Fx| and the force its applied torque asks for,
/// |T| / Reff. The torque (drive or brake) is known at once; the force estimate follows it
/// through the force observer and the filter, and for those milliseconds a wheel that a
/// brake has just pushed past its peak would still look free.
fn weight(p: &Params, inp: &Inputs, fx_n: &[f64; 4], fz_n: &[f64; 4], mu_lower: f64, i: usize) -> f64 {
    if !p.velocity_wheels[i] {
        return 0.0;
    }
    let force_n = fx_n[i].abs().max(inp.torque_nm[i].abs() / p.reff_m);
    trust(force_n, fz_n[i], mu_lower)
}

/// Weight in [0, 1] of a wheel carrying `fx_n` at load `fz_n` when mu is at least `mu_lower`.
pub fn trust(fx_n: f64, fz_n: f64, mu_lower: f64) -> f64 {
    if fz_n <= 0.0 {
        return 0.0;
    }
    let friction_use = fx_n.abs() / (mu_lower * fz_n);
    ((NO_TRUST_USE - friction_use) / (NO_TRUST_USE - FULL_TRUST_USE)).clamp(0.0, 1.0)
}

/// The wheels' vx measurement: the weighted mean of the selected wheels' slip-corrected
/// speeds, and the weight of it relative to all selected wheels rolling freely (0: no
/// wheel measures vx now).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    pub vx_mps: f64,
    pub weight: f64,
}

/// What the wheels say about vx (see the module notes); `fx_n` from the force observer,
/// filtered (the raw estimate differentiates the wheel speed and carries its noise).
#[allow(clippy::too_many_arguments)]
pub fn measure(
    p: &Params,
    geo: &Geometry,
    inp: &Inputs,
    steer: &Steering,
    vy_mps: f64,
    fx_n: &[f64; 4],
    fz_n: &[f64; 4],
    mu_lower: f64,
) -> Measurement {
    let (mut sum, mut weights) = (0.0, 0.0);
    for i in 0..4 {
        let w = weight(p, inp, fx_n, fz_n, mu_lower, i);
        if w > 0.0 {
            // |Fx| <= NO_TRUST_USE mu_lower Fz here, so the linear slip stays far from -1
            let slip = fx_n[i] / (p.slip_stiffness_per_load * fz_n[i]);
            let omega_free = inp.omega_radps[i] / (1.0 + slip);
            sum += w * wheel_speed_vx_exact_mps(geo, p, i, omega_free, inp.yaw_rate_radps, steer, vy_mps);
            weights += w;
        }
    }
    Measurement {
        vx_mps: if weights > 0.0 { sum / weights } else { 0.0 },
        weight: weights * geo.inv_velocity_wheels,
    }
}

/// The `vxWheelsUsed` bit mask: bit i (fl, fr, rl, rr) set where wheel i's speed counts
/// more than half.
pub fn used_mask(p: &Params, inp: &Inputs, fx_n: &[f64; 4], fz_n: &[f64; 4], mu_lower: f64) -> u8 {
    let mut mask = 0;
    for i in 0..4 {
        if weight(p, inp, fx_n, fz_n, mu_lower, i) > USED_WEIGHT {
            mask |= 1 << i;
        }
    }
    mask
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_free_rolling_wheel_counts_fully_and_one_at_the_guaranteed_friction_not_at_all() {
        assert_eq!(trust(0.0, 4000.0, 0.05), 1.0);
        assert_eq!(trust(0.5 * 0.3 * 4000.0, 4000.0, 0.3), 1.0);
        assert_eq!(trust(-0.8 * 0.3 * 4000.0, 4000.0, 0.3), 0.0);
        let mid = trust(-0.65 * 0.3 * 4000.0, 4000.0, 0.3);
        assert!((mid - 0.5).abs() < 1e-12, "{mid}");
        assert_eq!(trust(100.0, 0.0, 0.3), 0.0);
    }

    #[test]
    fn the_measurement_undoes_the_linear_slip_and_skips_untrusted_wheels() {
        let p = Params::default();
        let geo = Geometry::new(&p);
        let steer = Steering::new(&[0.0; 4]);
        let vx = 20.0;
        let fz = [4000.0; 4];
        // front wheels braked at 0.2 g on a road known to give at least 0.5: linear slip
        let fx = [-800.0, -800.0, 0.0, 0.0];
        let slip = -800.0 / (p.slip_stiffness_per_load * 4000.0);
        let omega = vx * (1.0 + slip) / p.reff_m;
        let inp = Inputs {
            omega_radps: [omega, omega, vx / p.reff_m, vx / p.reff_m],
            torque_nm: [-800.0 * p.reff_m, -800.0 * p.reff_m, 0.0, 0.0],
            ..Inputs::default()
        };
        let m = measure(&p, &geo, &inp, &steer, 0.0, &fx, &fz, 0.5);
        assert!((m.vx_mps - vx).abs() < 1e-9 && m.weight == 1.0, "{m:?}");
        assert_eq!(used_mask(&p, &inp, &fx, &fz, 0.5), 0b0011);
        // the same force when the data guarantee only 0.2: the wheels may be at their peak
        let m = measure(&p, &geo, &inp, &steer, 0.0, &fx, &fz, 0.2);
        assert_eq!(m.weight, 0.0);
        assert_eq!(used_mask(&p, &inp, &fx, &fz, 0.2), 0);
        // a brake just applied, before the force estimate shows it, sets the wheels aside
        let just_braked = measure(&p, &geo, &inp, &steer, 0.0, &[0.0; 4], &fz, 0.2);
        assert_eq!(just_braked.weight, 0.0);
    }
}
