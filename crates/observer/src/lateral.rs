//! The lateral tire model summed over the wheels at an estimate (vx, vy, mu): the two
//! generalized forces the observers compare with measurements, and their Jacobians.
//!
//! With body forces Fbx = Fx cos d - Fy sin d, Fby = Fx sin d + Fy cos d (eq 2) and the yaw
//! moment Mz = sum x_i Fby_i - y_i Fbx_i, the parts carried by the lateral tire forces are
//!   M1 = sum Fy_i cos d_i                       (= h_y of eq 29: m ay - sum Fx sin d)
//!   M2 = sum (x_i cos d_i + y_i sin d_i) Fy_i  (= Iz r' - sum (x_i sin d_i - y_i cos d_i) Fx_i)
//! and the front/rear axle forces follow from them exactly by a 2x2 change of basis.

use crate::considered::{CG, CY_FRONT, CY_REAR, FRICTION_LOAD, MASS, N_PARAMS, SHAPE};
use crate::kinematics::{Geometry, Steering, slip_angle};
use crate::params::Params;
use crate::tire::lateral_force_tan;

/// Model outputs at one estimate; derivatives are ordered (vx, vy, mu).
#[derive(Clone, Copy, Debug, Default)]
pub struct LateralModel {
    pub fy_n: [f64; 4],
    pub m1_n: f64,
    pub m2_nm: f64,
    pub dm1: [f64; 3],
    pub dm2: [f64; 3],
    /// derivatives of M1 and M2 by the cornering-stiffness factor (Cy = factor * Params::cy_npr)
    pub dm1_cy: f64,
    pub dm2_cy: f64,
    /// sum |Fy_i cos d_i|, the scale of the excitation measure
    pub abs_m1_n: f64,
    /// derivatives of the model's M1 and M2 by the considered car parameters
    /// (`consider`'s order; the measured side's share is added there)
    pub dm1_p: [f64; N_PARAMS],
    pub dm2_p: [f64; N_PARAMS],
    /// M1 and M2 of linear tires with the nominal Cy at the same slip angles,
    /// sum Cy tan(alpha) (cos d, arm): what `saturation` compares the measurement with
    pub linear_m1_n: f64,
    pub linear_m2_nm: f64,
}

/// Evaluate eq 3-6 at `x` = (vx_mps, vy_mps, mu) with the measured yaw rate and steering,
/// and loads `fz_n`.
pub fn evaluate(
    p: &Params,
    geo: &Geometry,
    fz_n: &[f64; 4],
    x: [f64; 3],
    r_radps: f64,
    steer: &Steering,
) -> LateralModel {
    evaluate_scaled(p, geo, fz_n, &[0.0; 4], x, r_radps, steer, 1.0)
}

/// `evaluate` with the cornering stiffnesses scaled by `cy_factor` (the extended mode's
/// optional stiffness state) and the loads' shift per metre of CG error `dfz_dcg_npm`
/// (`loads::load_shift_per_cg_npm`), which the CG-position sensitivity needs.
#[allow(clippy::too_many_arguments)]
pub fn evaluate_scaled(
    p: &Params,
    geo: &Geometry,
    fz_n: &[f64; 4],
    dfz_dcg_npm: &[f64; 4],
    x: [f64; 3],
    r_radps: f64,
    steer: &Steering,
    cy_factor: f64,
) -> LateralModel {
    let mut out = LateralModel::default();
    let [vx_mps, vy_mps, mu] = x;
    let mu = mu.max(p.mu_min);
    for i in 0..4 {
        let s = slip_angle(geo, i, vx_mps, vy_mps, r_radps, steer, p.vx_min_mps);
        let (cy_at_load_npr, dcy_dfz_rad) = geo.stiffness.at(i, fz_n[i]);
        let cy_npr = cy_factor * cy_at_load_npr;
        // the tire grips mu k at its load (`grip.rs`): f's mu derivative is by mu k
        let grip = geo.grip.at(i, fz_n[i]);
        let f = lateral_force_tan(s.tan_alpha, fz_n[i], mu * grip.factor, cy_npr, &p.tire_curve);
        let (sd, cd) = (steer.sin[i], steer.cos[i]);
        let arm_m = geo.x_m[i] * cd + geo.y_m[i] * sd;
        let grad = [
            f.dfy_dalpha_npr * s.dalpha_dvx,
            f.dfy_dalpha_npr * s.dalpha_dvy,
            f.dfy_dmu_n * grip.factor,
        ];
        out.fy_n[i] = f.fy_n;
        out.m1_n += f.fy_n * cd;
        out.m2_nm += f.fy_n * arm_m;
        out.abs_m1_n += (f.fy_n * cd).abs();
        for k in 0..3 {
            out.dm1[k] += grad[k] * cd;
            out.dm2[k] += grad[k] * arm_m;
        }
        let dfy_dfactor = cy_at_load_npr * f.dfy_dcy_rad;
        out.dm1_cy += dfy_dfactor * cd;
        out.dm2_cy += dfy_dfactor * arm_m;
        let dfy_dcy_rel = cy_factor * dfy_dfactor;
        // Consider sensitivities, d Fy_i / d p_k, for the relative errors of Cy (this
        // wheel's axle), of the curve's shape and of the mass (every load scales with it,
        // at fixed Cy: Fz dFy/dFz), and for a CG 1 m further back (lf + 1, lr - 1): the loads
        // move (dfz_dcg), every wheel sits 1 m further forward of it, so its slip angle sees
        // vy + (x_i + 1) r (hence r dFy/dvy) and its lever arm x_i grows by 1 (M2 gains
        // Fy cos d).
        let cy_axle = if i < 2 { CY_FRONT } else { CY_REAR };
        let mut dfy_dp = [0.0; N_PARAMS];
        dfy_dp[cy_axle] = dfy_dcy_rel;
        dfy_dp[SHAPE] = f.dfy_dshape_n;
        // a load also moves Cy when it follows the load (`stiffness.rs`), and the grip
        // (`grip.rs`)
        let dfy_dfz = f.dfy_dfz + f.dfy_dcy_rad * cy_factor * dcy_dfz_rad + f.dfy_dmu_n * mu * grip.dfactor_dfz;
        dfy_dp[MASS] = fz_n[i] * dfy_dfz;
        dfy_dp[CG] = dfy_dfz * dfz_dcg_npm[i] + grad[1] * r_radps;
        dfy_dp[FRICTION_LOAD] = f.dfy_dmu_n * mu * grip.dfactor_dsensitivity;
        for k in 0..N_PARAMS {
            out.dm1_p[k] += dfy_dp[k] * cd;
            out.dm2_p[k] += dfy_dp[k] * arm_m;
        }
        out.dm2_p[CG] += f.fy_n * cd;
        let linear_n = cy_at_load_npr * s.tan_alpha;
        out.linear_m1_n += linear_n * cd;
        out.linear_m2_nm += linear_n * arm_m;
    }
    out
}

/// (front, rear) axle forces from (M1, M2): Yf = (M2 + lr M1)/L, Yr = (lf M1 - M2)/L.
pub fn to_axles(geo: &Geometry, m1: f64, m2: f64) -> (f64, f64) {
    let inv_l = geo.inv_wheelbase_1pm;
    ((m2 + geo.lr_m * m1) * inv_l, (geo.lf_m * m1 - m2) * inv_l)
}

/// The lateral-force error of the pure-slip tire model (eq 3-4) on the (front, rear) axle
/// while its tires also carry longitudinal force. A tire's force stays inside its friction
/// ellipse (Fx/D)^2 + (Fy/D)^2 <= 1 with D = mu Fz (Pacejka, Tire and Vehicle Dynamics,
/// ch. 4; the plant's combined slip keeps it there too), so with Fx it can give at most
/// sqrt(D^2 - Fx^2) sideways where the pure-slip curve allows D. That gap, summed over the
/// axle's wheels (their errors share a sign), is taken as the size of the model's error,
/// not as a correction of the model: measured as a correction it overshot under braking
/// (docs/bench-results.md). `grip_loads_n` are the loads friction acts on
/// (`grip::FrictionLoad::grip_loads_n`), `fx_n` the force observer's, filtered; `mu` the
/// estimate. `wheel_mu` is each wheel's own friction where its slip and force tell it
/// (`bounds::wheels::WheelBounds::wheel_mu`, 0 elsewhere): on split mu a wheel on the low side has an
/// ellipse smaller than the car's, which the model gives it, and errs by the difference.
/// Only the wheels' difference counts, each against the grippiest of them: after a road
/// change every wheel reads the new road before mu_est does, and the error of mu_est is
/// the filter's to learn, not a model error to discount (judged against mu_est, the
/// dispersed mu step's runs within 0.05 in 1 s fell from 100 % to 92 %).
pub fn combined_slip_error_n(grip_loads_n: &[f64; 4], mu: f64, fx_n: &[f64; 4], wheel_mu: &[f64; 4]) -> [f64; 2] {
    let grippiest = wheel_mu.iter().fold(0.0f64, |a, &b| a.max(b));
    let gap = |i: usize| {
        let peak_n = mu * grip_loads_n[i].max(0.0);
        if peak_n <= 0.0 {
            return 0.0;
        }
        // the wheel's own ellipse as a share of the car's
        let own = if wheel_mu[i] > 0.0 && wheel_mu[i] < grippiest {
            wheel_mu[i] / grippiest
        } else {
            1.0
        };
        let use_x = fx_n[i].abs() / peak_n;
        peak_n * (1.0 - (own * own - use_x * use_x).max(0.0).sqrt())
    };
    [gap(0) + gap(1), gap(2) + gap(3)]
}

/// Below this total lateral force the excitation is measured against it instead, so
/// straight driving reads as unexcited rather than as 0/0.
const EXCITATION_FLOOR_G: f64 = 0.01;

/// Excitation measure: the share of the lateral force that mu explains,
/// mu |dM1/dmu| / sum |Fy cos d|. 0 in the linear tire region (Fy independent of mu),
/// 1 when all tires are saturated (Fy = mu Fz).
pub fn excitation(p: &Params, model: &LateralModel, mu: f64) -> f64 {
    (mu * model.dm1[2].abs() / excitation_scale_n(p, model)).clamp(0.0, 1.0)
}

fn excitation_scale_n(p: &Params, model: &LateralModel) -> f64 {
    model.abs_m1_n.max(EXCITATION_FLOOR_G * p.m_kg * p.g_mps2)
}

/// `excitation(..) >= excitation_threshold`, without the division (inner loop).
pub fn is_excited(p: &Params, model: &LateralModel, mu: f64) -> bool {
    mu * model.dm1[2].abs() >= p.excitation_threshold * excitation_scale_n(p, model)
}

#[cfg(test)]
mod tests {
    use super::combined_slip_error_n;

    const FZ_N: [f64; 4] = [4000.0, 4000.0, 4500.0, 4500.0];
    const NO_WHEEL_MU: [f64; 4] = [0.0; 4];

    #[test]
    fn free_rolling_tires_have_no_combined_slip_error() {
        assert_eq!(combined_slip_error_n(&FZ_N, 0.85, &[0.0; 4], &NO_WHEEL_MU), [0.0, 0.0]);
    }

    #[test]
    fn the_error_is_the_friction_ellipse_gap_of_the_axle_that_carries_fx() {
        // rear tires at 0.6 of their peak longitudinally: sideways at most 0.8 of it
        let peak_r = 0.3 * 4500.0;
        let fx = [0.0, 0.0, 0.6 * peak_r, -0.6 * peak_r];
        let [front, rear] = combined_slip_error_n(&FZ_N, 0.3, &fx, &NO_WHEEL_MU);
        assert_eq!(front, 0.0);
        assert!((rear - 2.0 * 0.2 * peak_r).abs() < 1e-9, "{rear}");
    }

    #[test]
    fn a_tire_using_all_its_friction_longitudinally_has_nothing_left_sideways() {
        let peak_f = 0.85 * 4000.0;
        let fx = [-2.0 * peak_f, 0.0, 0.0, 0.0];
        let [front, rear] = combined_slip_error_n(&FZ_N, 0.85, &fx, &NO_WHEEL_MU);
        assert!((front - peak_f).abs() < 1e-9 && rear == 0.0, "{front} {rear}");
    }

    #[test]
    fn a_wheel_on_ice_beside_dry_ones_errs_by_its_whole_ellipse() {
        // split mu, the select-low rear braked lightly on the dry side: the car's mu 0.45,
        // the front wheels at their peaks of 0.85 and 0.3, the icy rear one at its peak
        let fx = [-0.85 * 4000.0, -0.3 * 4000.0, -0.2 * 4500.0, -0.3 * 4500.0];
        let own = [0.85, 0.3, 0.0, 0.3];
        let [front, rear] = combined_slip_error_n(&FZ_N, 0.45, &fx, &own);
        // both front wheels use all of their friction: the model's whole 0.45 Fz each
        assert!((front - 2.0 * 0.45 * 4000.0).abs() < 1e-9, "{front}");
        // rear left (no peak shown): the car's ellipse, 0.2 of 0.45 used; rear right all
        let u: f64 = 0.2 / 0.45;
        let rl = 0.45 * 4500.0 * (1.0 - (1.0 - u * u).sqrt());
        assert!((rear - (rl + 0.45 * 4500.0)).abs() < 1e-9, "{rear}");
        // the same wheels judged by the car's mu alone: the icy front wheel's gap a quarter
        let [alone, _] = combined_slip_error_n(&FZ_N, 0.45, &fx, &NO_WHEEL_MU);
        assert!(alone < 0.7 * front, "{alone} vs {front}");
        // a road change: every wheel at 0.3 before mu_est follows, no wheel differs
        let dropped = [-0.3 * 4000.0, -0.3 * 4000.0, -0.3 * 4500.0, -0.3 * 4500.0];
        assert_eq!(
            combined_slip_error_n(&FZ_N, 0.85, &dropped, &[0.3; 4]),
            combined_slip_error_n(&FZ_N, 0.85, &dropped, &NO_WHEEL_MU)
        );
    }

    /// The model's derivatives by mu, by the loads (the mass sensitivity) and by the
    /// friction's load sensitivity, with the grip law on, against central differences.
    #[test]
    fn the_derivatives_by_mu_load_and_load_sensitivity_are_the_model_s() {
        use super::evaluate_scaled;
        use crate::considered::{FRICTION_LOAD, MASS};
        use crate::kinematics::{Geometry, Steering};
        use crate::params::Params;
        use crate::tire::TireCurve;
        let p = Params {
            friction_load_sensitivity: -0.15,
            cy_peak_load_factor: 2.0,
            tire_curve: TireCurve::MagicFormula {
                shape_c: 1.3,
                curvature_e: -1.0,
            },
            ..Params::default()
        };
        // a turn at 0.8 g: loads moved outwards, tires near their peak
        let fz = [2600.0, 6500.0, 2300.0, 5500.0];
        let steer = Steering::new(&[0.06, 0.055, 0.0, 0.0]);
        let at = |p: &Params, fz: &[f64; 4], mu: f64| {
            let geo = Geometry::new(p);
            evaluate_scaled(p, &geo, fz, &[0.0; 4], [20.0, -0.4, mu], 0.35, &steer, 1.0)
        };
        let model = at(&p, &fz, 0.85);
        let h = 1e-5;
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-5 * a.abs().max(b.abs()).max(1.0);
        let d_mu = (at(&p, &fz, 0.85 + h).m1_n - at(&p, &fz, 0.85 - h).m1_n) / (2.0 * h);
        assert!(close(model.dm1[2], d_mu), "{} vs {d_mu}", model.dm1[2]);
        let scaled = |k: f64| fz.map(|f| f * k);
        let d_mass = (at(&p, &scaled(1.0 + h), 0.85).m2_nm - at(&p, &scaled(1.0 - h), 0.85).m2_nm) / (2.0 * h);
        assert!(close(model.dm2_p[MASS], d_mass), "{} vs {d_mass}", model.dm2_p[MASS]);
        let with = |sensitivity: f64| Params {
            friction_load_sensitivity: sensitivity,
            ..p
        };
        let d_load = (at(&with(-0.15 + h), &fz, 0.85).m1_n - at(&with(-0.15 - h), &fz, 0.85).m1_n) / (2.0 * h);
        assert!(d_load.abs() > 1.0, "the grip law must matter here: {d_load}");
        assert!(
            close(model.dm1_p[FRICTION_LOAD], d_load),
            "{} vs {d_load}",
            model.dm1_p[FRICTION_LOAD]
        );
    }

    #[test]
    fn a_lifted_wheel_contributes_nothing() {
        let fz = [0.0, 4000.0, -10.0, 4500.0];
        let [front, rear] = combined_slip_error_n(&fz, 0.85, &[500.0, 0.0, 500.0, 0.0], &NO_WHEEL_MU);
        assert_eq!((front, rear), (0.0, 0.0));
    }
}
