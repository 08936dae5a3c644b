//! Car parameters the extended EKF considers but does not estimate: a Schmidt-Kalman
//! ("consider") filter; docs/design/honest-band.md derives it.
//!
//! A friction residual at moderate excitation is small, and a cornering stiffness 10 % off
//! makes one of the same size. The filter keeps, beside its covariance P of the states x, the
//! cross-covariance C = cov(x, p) with a vector p of parameter errors whose covariance
//! Ppp = diag(sigma^2) comes from `Params::uncertainty` and never shrinks (p is not
//! estimated). A measurement y = h'dx + hp'dp + v then has the variance
//! s = h'Ph + 2 h'C hp + hp'Ppp hp + r, the gain k = (P h + C hp)/s is small wherever a
//! parameter error could explain the residual, and P keeps the parameters' share of the
//! uncertainty, so the band built from it stays honest. At saturation dFy/dCy -> 0 and the
//! band still narrows. The measured parameters p do not enter the process model (eq 1), so
//! the prediction only carries C along: C <- Phi C (`extended::ekf::Ekf::predict_covariance`).
//!
//! One considered quantity enters the process model and no measurement: a lateral
//! acceleration e the kinematics integrate that the accelerometer does not feel (gravity on
//! a banked road, `Uncertainty::accel_y_mps2`), vy+ = vy + ... + h e with h the step. With
//! x+ = Phi x + G e its column c = cov(x, e) predicts as c <- Phi c + G var_e, and P gains
//! (Phi c) G' + G (Phi c)' + G var_e G' (`extended::ekf::Ekf::predict_process`). No
//! measurement depends on e, so an update moves P and x by their own gain only and moves c by
//! c <- c - k (c'h) (`extended::ekf::Ekf::update_process`).

use crate::kinematics::{Geometry, Steering};
use crate::lateral::{LateralModel, to_axles};
use crate::params::Params;

pub use crate::considered::{CG, CY_FRONT, CY_REAR, FRICTION_LOAD, MASS, N_PARAMS, SHAPE, YAW_INERTIA};

/// The EKF's states (vx, vy, mu, ay offset, Cy factor).
pub const N_STATES: usize = 5;

/// cov(x, p): one row per EKF state.
pub type CrossCov = [[f64; N_PARAMS]; N_STATES];

/// cov(x, e) of the considered process quantity (the module's doc): one entry per state.
pub type ProcessColumn = [f64; N_STATES];

/// The measured channels' share of the axle residuals' parameter sensitivity.
#[derive(Clone, Copy, Debug)]
pub struct Measured {
    /// m ay, N: the measured M1 is m ay - sum Fx sin d, so d M1 / d ln m = m ay
    pub mass_accel_n: f64,
    /// Iz r', N m: the measured M2 starts with Iz r'
    pub yaw_torque_nm: f64,
    /// sum Fx_i sin d_i, N: the measured M2's Fx moment has lever arms x_i, which a CG
    /// error shifts
    pub fx_lateral_n: f64,
}

impl Measured {
    pub fn new(p: &Params, ay_mps2: f64, yaw_accel_radps2: f64, fx_n: &[f64; 4], steer: &Steering) -> Self {
        let mut fx_lateral_n = 0.0;
        for i in 0..4 {
            fx_lateral_n += fx_n[i] * steer.sin[i];
        }
        Measured {
            mass_accel_n: p.m_kg * ay_mps2,
            yaw_torque_nm: p.iz_kgm2 * yaw_accel_radps2,
            fx_lateral_n,
        }
    }
}

/// hp of the (front, rear) axle residuals: d(model - measured)/dp in the axle basis. The
/// basis itself (lf, lr in `to_axles`) moves with the CG too, but it multiplies the
/// residual, which is small: a second-order term, left out.
pub fn axle_sensitivities(geo: &Geometry, model: &LateralModel, meas: &Measured) -> [[f64; N_PARAMS]; 2] {
    let mut d1 = model.dm1_p;
    let mut d2 = model.dm2_p;
    d1[MASS] -= meas.mass_accel_n;
    d2[YAW_INERTIA] -= meas.yaw_torque_nm;
    // measured M2 = Iz r' - sum (x_i sin d_i - y_i cos d_i) Fx_i, and d x_i / d delta = 1
    d2[CG] += meas.fx_lateral_n;
    let mut out = [[0.0; N_PARAMS]; 2];
    for k in 0..N_PARAMS {
        (out[0][k], out[1][k]) = to_axles(geo, d1[k], d2[k]);
    }
    out
}

/// `a . b` over the first `M` entries, summed in index order.
pub(crate) fn dot_first<const M: usize>(a: &[f64; N_STATES], b: &[f64; N_STATES]) -> f64 {
    let mut sum = a[0] * b[0];
    for j in 1..M {
        sum += a[j] * b[j];
    }
    sum
}

/// P <- P - k u' - u k' + c k k' over the first `M` states: the covariance after a scalar
/// update with a gain `k` that is not the optimal one (a state held), written out
/// (`scalar_update` derives `u` and `c`), symmetric by construction: k_i k_j is exact in
/// either order.
pub(crate) fn masked_covariance_update<const M: usize>(
    cov: &mut [[f64; N_STATES]; N_STATES],
    k: &[f64; N_STATES],
    u: &[f64; N_STATES],
    c: f64,
) {
    for i in 0..M {
        for j in i..M {
            let next = cov[i][j] - (k[i] * u[j] + u[i] * k[j]) + c * (k[i] * k[j]);
            cov[i][j] = next;
            cov[j][i] = next;
        }
    }
}

/// Ppp's diagonal.
pub fn variances(p: &Params) -> [f64; N_PARAMS] {
    p.uncertainty.std_devs().map(|s| s * s)
}

/// hp' Ppp hp: the variance a residual gets from the parameters alone.
pub fn parameter_variance(hp: &[f64; N_PARAMS], var_p: &[f64; N_PARAMS]) -> f64 {
    let mut sum = 0.0;
    for k in 0..N_PARAMS {
        sum += hp[k] * hp[k] * var_p[k];
    }
    sum
}

/// One scalar measurement y = h'x + hp'p + v: its innovation, the variance of v at this
/// step, and the states it may correct (`mask` false: a held state, gain 0).
pub struct Scalar<'a> {
    pub h: &'a [f64; N_STATES],
    pub hp: &'a [f64; N_PARAMS],
    pub innovation: f64,
    pub r_discrete: f64,
    pub mask: &'a [bool; N_STATES],
}

/// The consider update of the first `M` states by one scalar measurement `y`, with the
/// parameters' variances `var_p`: updates x, P and C; returns the gain applied.
pub fn scalar_update<const M: usize>(
    x: &mut [f64; N_STATES],
    cov: &mut [[f64; N_STATES]; N_STATES],
    cross: &mut CrossCov,
    var_p: &[f64; N_PARAMS],
    y: &Scalar,
) -> [f64; N_STATES] {
    let (h, hp, innovation, r, mask) = (y.h, y.hp, y.innovation, y.r_discrete, y.mask);
    // w = C hp, g = P h, ph = g + w (= cov(x, y)), q = C'h + Ppp hp (= cov(p, y))
    let mut w = [0.0; N_STATES];
    let mut g = [0.0; N_STATES];
    let mut ph = [0.0; N_STATES];
    for i in 0..M {
        let mut wi = 0.0;
        for k in 0..N_PARAMS {
            wi += cross[i][k] * hp[k];
        }
        w[i] = wi;
        g[i] = dot_first::<M>(&cov[i], h);
        ph[i] = g[i] + wi;
    }
    let mut q = [0.0; N_PARAMS];
    for k in 0..N_PARAMS {
        let mut sum = var_p[k] * hp[k];
        for i in 0..M {
            sum += cross[i][k] * h[i];
        }
        q[k] = sum;
    }
    let mut s = r + dot_first::<M>(h, &ph);
    for k in 0..N_PARAMS {
        s += hp[k] * q[k];
    }
    // s >= r for a consistent (P, C, Ppp); the floor keeps a damaged one from dividing by ~0
    let inv_s = 1.0 / s.max(r);
    let mut k_gain = [0.0; N_STATES];
    for i in 0..M {
        k_gain[i] = if mask[i] { ph[i] * inv_s } else { 0.0 };
        x[i] += k_gain[i] * innovation;
    }
    if mask[..M].iter().all(|&m| m) {
        // optimal gain: P -= k ph', C -= k q'
        for i in 0..M {
            for j in 0..M {
                cov[i][j] -= k_gain[i] * ph[j];
            }
            for k in 0..N_PARAMS {
                cross[i][k] -= k_gain[i] * q[k];
            }
        }
        return k_gain;
    }
    // Any gain k, with A = I - k h': P <- A P A' - (A w) k' - k (A w)' + (hp'Ppp hp + r) k k',
    // C <- A C - k (Ppp hp)' (the joint Joseph update's x rows, the test below). Written
    // out with g = P h: A P A' = P - k g' - g k' + (h'g) k k', and A w = w - k (h'w), so
    // P <- P - k u' - u k' + c k k' with u = g + A w = ph - k (h'w), c = h'g + hp'Ppp hp + r;
    // and A C - k (Ppp hp)' = C - k q'. O(M^2) where the matrix products are O(M^3), and
    // symmetric by construction (k_i k_j is exact in either order).
    let hg = dot_first::<M>(h, &g);
    let hw = dot_first::<M>(h, &w);
    let u: [f64; N_STATES] = std::array::from_fn(|i| ph[i] - k_gain[i] * hw);
    let c = hg + parameter_variance(hp, var_p) + r;
    masked_covariance_update::<M>(cov, &k_gain, &u, c);
    for i in 0..M {
        for k in 0..N_PARAMS {
            cross[i][k] -= k_gain[i] * q[k];
        }
    }
    k_gain
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The consider update against the augmented-state Kalman update it reduces to: with
    /// z = [x; p] and joint covariance [[P, C], [C', Ppp]], an update that leaves p's gain
    /// at 0 (Schmidt) must give exactly the x-rows of the joint Joseph update.
    fn joint_reference(
        cov: &[[f64; N_STATES]; N_STATES],
        cross: &CrossCov,
        var_p: &[f64; N_PARAMS],
        h: &[f64; N_STATES],
        hp: &[f64; N_PARAMS],
        r: f64,
        mask: &[bool; N_STATES],
    ) -> ([[f64; N_STATES]; N_STATES], CrossCov, [f64; N_STATES]) {
        const Z: usize = N_STATES + N_PARAMS;
        let mut pz = [[0.0; Z]; Z];
        for i in 0..N_STATES {
            for j in 0..N_STATES {
                pz[i][j] = cov[i][j];
            }
            for k in 0..N_PARAMS {
                pz[i][N_STATES + k] = cross[i][k];
                pz[N_STATES + k][i] = cross[i][k];
            }
        }
        for k in 0..N_PARAMS {
            pz[N_STATES + k][N_STATES + k] = var_p[k];
        }
        let hz: [f64; Z] = std::array::from_fn(|i| if i < N_STATES { h[i] } else { hp[i - N_STATES] });
        let pzh: [f64; Z] = std::array::from_fn(|i| (0..Z).map(|j| pz[i][j] * hz[j]).sum());
        let s: f64 = (0..Z).map(|i| hz[i] * pzh[i]).sum::<f64>() + r;
        let k: [f64; Z] = std::array::from_fn(|i| if i < N_STATES && mask[i] { pzh[i] / s } else { 0.0 });
        // Joseph: (I - k h') Pz (I - k h')' + k r k'
        let a = |i: usize, j: usize| f64::from(u8::from(i == j)) - k[i] * hz[j];
        let mut ap = [[0.0; Z]; Z];
        for i in 0..Z {
            for j in 0..Z {
                ap[i][j] = (0..Z).map(|l| a(i, l) * pz[l][j]).sum();
            }
        }
        let mut next = [[0.0; Z]; Z];
        for i in 0..Z {
            for j in 0..Z {
                next[i][j] = (0..Z).map(|l| ap[i][l] * a(j, l)).sum::<f64>() + k[i] * k[j] * r;
            }
        }
        let cov_out = std::array::from_fn(|i| std::array::from_fn(|j| next[i][j]));
        let cross_out = std::array::from_fn(|i| std::array::from_fn(|kk| next[i][N_STATES + kk]));
        (cov_out, cross_out, std::array::from_fn(|i| k[i]))
    }

    fn example() -> ([[f64; N_STATES]; N_STATES], CrossCov, [f64; N_PARAMS]) {
        // a positive definite joint covariance: Lz Lz' for a lower-triangular Lz
        const Z: usize = N_STATES + N_PARAMS;
        let mut l = [[0.0; Z]; Z];
        for i in 0..Z {
            for j in 0..=i {
                l[i][j] = if i == j {
                    1.0 + 0.1 * i as f64
                } else {
                    0.3 * ((i * 7 + j * 3) % 5) as f64 - 0.6
                };
            }
        }
        let pz: [[f64; Z]; Z] =
            std::array::from_fn(|i| std::array::from_fn(|j| (0..Z).map(|k| l[i][k] * l[j][k]).sum()));
        let cov = std::array::from_fn(|i| std::array::from_fn(|j| pz[i][j]));
        let cross = std::array::from_fn(|i| std::array::from_fn(|k| pz[i][N_STATES + k]));
        let var_p = std::array::from_fn(|k| pz[N_STATES + k][N_STATES + k]);
        (cov, cross, var_p)
    }

    #[test]
    fn the_consider_update_is_the_joint_update_with_the_parameters_held() {
        let (cov0, cross0, var_p) = example();
        let h = [0.4, -1.2, 2.0, 0.0, 0.7];
        let hp = [0.5, -0.3, 0.2, 1.1, -0.8, 0.05, 0.6];
        for mask in [[true; N_STATES], [true, true, false, true, true]] {
            let (cov_ref, cross_ref, k_ref) = joint_reference(&cov0, &cross0, &var_p, &h, &hp, 0.3, &mask);
            let (mut cov, mut cross, mut x) = (cov0, cross0, [0.0; N_STATES]);
            let y = Scalar {
                h: &h,
                hp: &hp,
                innovation: 1.0,
                r_discrete: 0.3,
                mask: &mask,
            };
            scalar_update::<N_STATES>(&mut x, &mut cov, &mut cross, &var_p, &y);
            for i in 0..N_STATES {
                assert!((x[i] - k_ref[i]).abs() < 1e-12, "gain {i}: {} {}", x[i], k_ref[i]);
                for j in 0..N_STATES {
                    assert!((cov[i][j] - cov_ref[i][j]).abs() < 1e-10, "P[{i}][{j}] {mask:?}");
                }
                for k in 0..N_PARAMS {
                    assert!((cross[i][k] - cross_ref[i][k]).abs() < 1e-10, "C[{i}][{k}] {mask:?}");
                }
            }
        }
    }

    #[test]
    fn a_residual_a_parameter_explains_moves_the_state_less() {
        // mu (state 2) and a Cy error (parameter 0) move the residual alike
        let mut cov = [[0.0; N_STATES]; N_STATES];
        cov[2][2] = 0.25;
        let h = [0.0, 0.0, 1000.0, 0.0, 0.0];
        let mut hp = [0.0; N_PARAMS];
        hp[CY_FRONT] = 1000.0;
        let gain = |sigma_cy: f64| {
            let (mut c, mut cross, mut x) = (cov, [[0.0; N_PARAMS]; N_STATES], [0.0; N_STATES]);
            let mut var_p = [0.0; N_PARAMS];
            var_p[CY_FRONT] = sigma_cy * sigma_cy;
            let y = Scalar {
                h: &h,
                hp: &hp,
                innovation: 100.0,
                r_discrete: 1.0,
                mask: &[true; N_STATES],
            };
            scalar_update::<3>(&mut x, &mut c, &mut cross, &var_p, &y);
            (x[2], c[2][2])
        };
        let (dmu_known, var_known) = gain(0.0);
        let (dmu_doubted, var_doubted) = gain(0.5);
        assert!(dmu_doubted < 0.6 * dmu_known, "{dmu_doubted} vs {dmu_known}");
        assert!(var_doubted > 2.0 * var_known, "{var_doubted} vs {var_known}");
    }
}
