//! The axles' bounds on mu: how far along its lateral force curve each axle works
//! (`saturation.rs`), from the measured side forces against a linear tire's.

use super::Reading;
use super::doubt::{Doubt, force_floor_n, weight_shift_n};
use crate::extended::measured_generalized_forces;
use crate::kinematics::Geometry;
use crate::lateral::to_axles;
use crate::params::Params;
use crate::saturation::{AxleTires, CurvePoint, ShapeFamily, point_bounds};
use crate::state::State;

/// What the axles' bounds read from the estimator's state.
#[derive(Clone, Copy, Debug)]
pub struct LateralEvidence {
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

impl LateralEvidence {
    /// The evidence the state holds at the loads `fz_n`.
    pub fn of(p: &Params, st: &State, fz_n: &[f64; 4]) -> LateralEvidence {
        LateralEvidence {
            measured: measured_generalized_forces(p, st),
            linear: (st.channels.linear[0].y, st.channels.linear[1].y),
            fz_n: *fz_n,
            fx_n: st.channels.filtered_fx_n(),
            yaw_accel_radps2: st.channels.yaw.dy,
            vx_mps: st.filter.vx_mps,
            vy_std_mps: st.filter.cov[1][1].max(0.0).sqrt(),
        }
    }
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
/// scales: that widens the bounds directly (`Reading::bounds`); the declared error of the
/// curve's shape widens them in quadrature (`ShapeFamily::widened`). The upper end is solved
/// per tire, the axle's two at their own loads (`saturation::TireSplit`). One pair of bounds
/// per entry of `sigmas` (the band's and the informed gate's), from one evaluation of the
/// evidence.
pub fn lateral_bounds<const K: usize>(
    p: &Params,
    geo: &Geometry,
    tables: &ShapeFamily<K>,
    e: &LateralEvidence,
    sigmas: [f64; K],
) -> [(f64, f64); K] {
    let u = &p.uncertainty;
    let y = to_axles(geo, e.measured.0, e.measured.1);
    let lin = to_axles(geo, e.linear.0, e.linear.1);
    let floor_n = force_floor_n(p);
    let weight_shift_n = weight_shift_n(p, geo);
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
        // the declared error of the law times the share of the axle's Cy it moves
        let cy_load_share = if cy_n > 0.0 { dcy_n.abs() / cy_n } else { 1.0 };
        let doubt = Doubt::NONE
            .rel(cy_rel)
            .rel(u.cy_peak_load_rel * cy_load_share)
            .rel(u.mass_rel)
            .rel(p.band_model_error_rel)
            .share(weight_shift_n, fz_n)
            .share(yaw_share_n, y_n.abs())
            .share(floor_n, lin_n.abs())
            .share(vy_tilt_n[a], lin_n.abs());
        Reading {
            point: CurvePoint {
                force_n: y_n,
                linear_n: lin_n,
                grip_load_n: grip_n,
                cross_force_n: fx_abs_n,
                factor_std: doubt.std(),
                tires: Some(tires),
            },
            load_std: grip_std,
        }
    };
    let front = axle(0, y.0, lin.0, u.cy_front_rel);
    let rear = axle(1, y.1, lin.1, u.cy_rear_rel);
    let axles = [front, rear];
    let table = tables.nominal();
    // the point the errors spread around, once for every entry of the sigmas
    let center = axles.map(|axle| axle.bounds(table, 0.0));
    std::array::from_fn(|j| {
        let [(lo_f, up_f), (lo_r, up_r)]: [(f64, f64); 2] = std::array::from_fn(|a| {
            tables.widened(j, axles[a].bounds(table, sigmas[j]), center[a], |table| {
                point_bounds(table, &axles[a].point)
            })
        });
        (lo_f.max(lo_r), up_f.min(up_r))
    })
}
