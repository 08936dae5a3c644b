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
//!
//! The friction the data guarantee is one for the whole car; a wheel on ice beside wheels
//! on asphalt (split mu) sits at its peak at a use that looks moderate. Such a wheel slips
//! more than its force says: a tire's slip is never less than the linear slip of its
//! force (the curve is concave). So each wheel's measured slip less the linear slip of its
//! force is compared with the other wheels' (`agreement`): a braked wheel's with the
//! largest among the wheels not driven, a driven wheel's with the least among those not
//! braked. A common vx error moves them all alike and cancels; a wheel `AGREEMENT_SLIP`
//! beyond the reference loses its weight gradually, and at twice that is set aside.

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
/// Slip beyond the linear slip of a wheel's force, more than the reference wheel's
/// (`agreement`), from which its weight fades (none at twice it): above the rolling
/// radii's spread between wheels (load, pressure and wear: a few tenths of a percent) and
/// the filtered 5.5 noise.
pub const AGREEMENT_SLIP: f64 = 0.015;
/// Force per load below which a wheel counts as rolling freely: its slip says nothing
/// about a direction.
const FREE_ROLLING_USE: f64 = 0.05;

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
    let physical = st.channels.accel_bound_mps2(true) / p.g_mps2;
    let saturation = if considered { st.bounds.lateral.lower } else { 0.0 };
    physical.max(saturation).max(p.mu_min)
}

/// Wheel i's weight as a vx measurement: 0 unless it is selected, else its `trust`, judged
/// by the larger of its estimated |Fx| and the force its applied torque asks for,
/// |T| / Reff. The torque (drive or brake) is known at once; the force estimate follows it
/// through the force observer and the filter, and for those milliseconds a wheel that a
/// brake has just pushed past its peak would still look free.
fn weight(p: &Params, inp: &Inputs, wheels: &WheelForces, i: usize) -> f64 {
    if !p.velocity_wheels[i] {
        return 0.0;
    }
    let force_n = wheels.fx_n[i].abs().max(inp.torque_nm[i].abs() / p.reff_m);
    trust(force_n, wheels.fz_n[i], wheels.mu_floor) * wheels.agreement[i]
}

/// What the wheels' weights are judged by: their filtered forces and loads, the friction
/// the data guarantee and each wheel's `agreement`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelForces {
    pub fx_n: [f64; 4],
    pub fz_n: [f64; 4],
    pub mu_floor: f64,
    pub agreement: [f64; 4],
}

impl WheelForces {
    /// From the observer's state: its filtered forces and, per wheel, the filtered
    /// linear-tire force at the estimated slip (`Channels::long_linear`).
    pub(crate) fn of(p: &Params, st: &State, fz_n: &[f64; 4], mu_floor: f64) -> WheelForces {
        let fx_n = st.channels.filtered_fx_n();
        let linear_n = st.channels.long_linear.map(|f| f.y);
        let beyond = slip_beyond_linear(p, &linear_n, &fx_n, fz_n);
        WheelForces {
            fx_n,
            fz_n: *fz_n,
            mu_floor,
            agreement: agreement(&beyond, &fx_n, fz_n),
        }
    }
}

/// Each wheel's measured slip less the linear slip of its force,
/// (C_kappa Fz kappa - Fx) / (C_kappa Fz), from the linear-tire force `linear_n` at the
/// estimated slip and the force `fx_n`, both through the same filter: about the common
/// slip a vx error fakes for a wheel in its linear range, below it for a braked wheel past
/// it, above it for a driven one.
pub fn slip_beyond_linear(p: &Params, linear_n: &[f64; 4], fx_n: &[f64; 4], fz_n: &[f64; 4]) -> [f64; 4] {
    std::array::from_fn(|i| {
        if fz_n[i] <= 0.0 {
            0.0
        } else {
            (linear_n[i] - fx_n[i]) / (p.slip_stiffness_per_load * fz_n[i])
        }
    })
}

/// Weight factor in [0, 1] per wheel from its `slip_beyond_linear` against the other
/// wheels' (module notes): 1 up to `AGREEMENT_SLIP` beyond the reference, 0 from twice
/// that. How far a wheel brakes or drives fades in over `FREE_ROLLING_USE`, so that a
/// free-rolling wheel always agrees.
pub fn agreement(beyond: &[f64; 4], fx_n: &[f64; 4], fz_n: &[f64; 4]) -> [f64; 4] {
    let free_n: [f64; 4] = std::array::from_fn(|i| FREE_ROLLING_USE * fz_n[i].max(0.0));
    let (mut brake_ref, mut drive_ref) = (f64::NEG_INFINITY, f64::INFINITY);
    for i in 0..4 {
        if fx_n[i] <= free_n[i] {
            brake_ref = brake_ref.max(beyond[i]);
        }
        if fx_n[i] >= -free_n[i] {
            drive_ref = drive_ref.min(beyond[i]);
        }
    }
    std::array::from_fn(|i| {
        // a braked wheel is among the not-driven ones, so brake_ref is finite for it (and
        // drive_ref for a driven one)
        let part = |f: f64, gap: f64| {
            if f > 0.0 && free_n[i] > 0.0 {
                (f / free_n[i]).min(1.0) * gap
            } else {
                0.0
            }
        };
        let excess = part(-fx_n[i], brake_ref - beyond[i]) + part(fx_n[i], beyond[i] - drive_ref);
        (2.0 - excess / AGREEMENT_SLIP).clamp(0.0, 1.0)
    })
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

/// What the wheels say about vx (see the module notes), judged by `wheels`
/// (`WheelForces::of`: the force observer's Fx filtered, since the raw estimate
/// differentiates the wheel speed and carries its noise).
pub fn measure(
    p: &Params,
    geo: &Geometry,
    inp: &Inputs,
    steer: &Steering,
    vy_mps: f64,
    wheels: &WheelForces,
) -> Measurement {
    let (mut sum, mut weights) = (0.0, 0.0);
    for i in 0..4 {
        let w = weight(p, inp, wheels, i);
        if w > 0.0 {
            // |Fx| <= NO_TRUST_USE mu_lower Fz here, so the linear slip stays far from -1
            let slip = wheels.fx_n[i] / (p.slip_stiffness_per_load * wheels.fz_n[i]);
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

/// The largest linear slip the selected wheels' torques ask for, |T| / (Reff C_kappa Fz)
/// (0 for a wheel without load): what a wheel's speed is off by once its force follows.
pub fn torque_slip(p: &Params, inp: &Inputs, fz_n: &[f64; 4]) -> f64 {
    let mut slip = 0.0f64;
    for i in 0..4 {
        if p.velocity_wheels[i] && fz_n[i] > 0.0 {
            slip = slip.max(inp.torque_nm[i].abs() / (p.reff_m * p.slip_stiffness_per_load * fz_n[i]));
        }
    }
    slip
}

/// The `vxWheelsUsed` bit mask: bit i (fl, fr, rl, rr) set where wheel i's speed counts
/// more than half.
pub fn used_mask(p: &Params, inp: &Inputs, wheels: &WheelForces) -> u8 {
    let mut mask = 0;
    for i in 0..4 {
        if weight(p, inp, wheels, i) > USED_WEIGHT {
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
        let forces = |fx_n: [f64; 4], mu_floor: f64| WheelForces {
            fx_n,
            fz_n: fz,
            mu_floor,
            agreement: [1.0; 4],
        };
        let m = measure(&p, &geo, &inp, &steer, 0.0, &forces(fx, 0.5));
        assert!((m.vx_mps - vx).abs() < 1e-9 && m.weight == 1.0, "{m:?}");
        assert_eq!(used_mask(&p, &inp, &forces(fx, 0.5)), 0b0011);
        // the same force when the data guarantee only 0.2: the wheels may be at their peak
        let m = measure(&p, &geo, &inp, &steer, 0.0, &forces(fx, 0.2));
        assert_eq!(m.weight, 0.0);
        assert_eq!(used_mask(&p, &inp, &forces(fx, 0.2)), 0);
        // a brake just applied, before the force estimate shows it, sets the wheels aside
        let just_braked = measure(&p, &geo, &inp, &steer, 0.0, &forces([0.0; 4], 0.2));
        assert_eq!(just_braked.weight, 0.0);
        // a wheel that slips 3 % more than the others beyond its force's linear slip
        // counts for nothing, whatever its use
        let slipping = WheelForces {
            agreement: [1.0, 0.0, 1.0, 1.0],
            ..forces(fx, 0.5)
        };
        let m = measure(&p, &geo, &inp, &steer, 0.0, &slipping);
        assert!((m.weight - 0.5).abs() < 1e-12 && (m.vx_mps - vx).abs() < 1e-9, "{m:?}");
        assert_eq!(used_mask(&p, &inp, &slipping), 0b0001);
    }

    /// Split mu: the icy front wheel brakes at its peak (5 % slip for a linear 1.7 %), the
    /// dry rear one lightly and linearly, the free wheels not at all, and vx is 2 % low:
    /// the icy wheel's excess stands out against the others' whatever the vx error.
    #[test]
    fn a_wheel_slipping_beyond_its_force_stands_out_against_the_others() {
        let p = Params::default();
        let fz = [4000.0; 4];
        let per_slip = p.slip_stiffness_per_load * 4000.0;
        let fx = [0.0, -0.3 * 4000.0, -0.3 * 4000.0, 0.0];
        for vx_error in [0.0, -0.02, 0.02] {
            // linear-tire force at the slip measured against the (wrong) vx
            let slip = [0.0, -0.05, -0.3 / 18.0, 0.0].map(|s: f64| s - vx_error);
            let linear = slip.map(|s| per_slip * s);
            let beyond = slip_beyond_linear(&p, &linear, &fx, &fz);
            let a = agreement(&beyond, &fx, &fz);
            assert_eq!(a[1], 0.0, "{vx_error}: {beyond:?}");
            assert_eq!([a[0], a[2], a[3]], [1.0; 3], "{vx_error}: {beyond:?}");
        }
        // all four braked past their peak alike (a uniform ABS stop): none stands out
        let braked = [-0.8 * 4000.0; 4];
        assert_eq!(agreement(&[-0.04, -0.045, -0.05, -0.041], &braked, &fz), [1.0; 4]);
        // a launch: the spinning driven rear wheels stand out against the free front ones
        let driven = [0.0, 0.0, 0.3 * 4000.0, 0.3 * 4000.0];
        let a = agreement(&[0.002, 0.002, 0.035, 0.036], &driven, &fz);
        assert_eq!(a, [1.0, 1.0, 0.0, 0.0]);
    }
}
