//! The filter's algebra: a state with its covariance and its cross-covariance with the
//! considered car parameters, predicted through a sparse transition and updated by scalar
//! measurements (plain, or Schmidt-Kalman while parameters are considered, `consider.rs`).

pub(super) use crate::consider::Scalar;
use crate::consider::{self, CrossCov, N_PARAMS, ProcessColumn};

/// States: vx, vy, mu, the accelerometer offset b, the cornering-stiffness factor.
pub(super) const N: usize = consider::N_STATES;
pub(super) type Vector = [f64; N];
pub(super) type Matrix = [[f64; N]; N];

pub(super) fn dot(a: &Vector, b: &Vector) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4]
}

/// The state transition of one step, Phi = I but for the three couplings of eq 1:
/// vx from vy (h r), vy from vx (-h r) and vy from the ay offset (-h); and how the
/// considered lateral acceleration the accelerometer does not feel moves vy (h; 0 where vy
/// is frozen, `Ekf::predict_process`).
#[derive(Clone, Copy, Debug)]
pub(super) struct Transition {
    pub vx_from_vy: f64,
    pub vy_from_vx: f64,
    pub vy_from_bias: f64,
    pub vy_from_accel: f64,
}

impl Transition {
    /// Phi's vx and vy rows applied to a state-indexed column `v` (its other rows are
    /// those of I): (v0 + a v1, b v0 + v1 + c v3). The one place Phi's couplings are written.
    #[inline(always)]
    fn rows(&self, v0: f64, v1: f64, v3: f64) -> (f64, f64) {
        (
            v0 + self.vx_from_vy * v1,
            self.vy_from_vx * v0 + v1 + self.vy_from_bias * v3,
        )
    }
}

/// P -> Phi P Phi' + Q h for Phi = I except Phi[0][1] = a, Phi[1][0] = b, Phi[1][3] = c
/// (written out: the generic products cost a third of the cycle, docs/performance.md).
fn predict_covariance(cov: &mut Matrix, phi: &Transition, q_h: &Vector) {
    let p = *cov;
    // rows of Phi P
    let (mut m0, mut m1) = ([0.0; N], [0.0; N]);
    for k in 0..N {
        (m0[k], m1[k]) = phi.rows(p[0][k], p[1][k], p[3][k]);
    }
    let (m2, m3, m4) = (p[2], p[3], p[4]);
    let (p00, p01) = phi.rows(m0[0], m0[1], m0[3]);
    let p00 = p00 + q_h[0];
    let p11 = phi.rows(m1[0], m1[1], m1[3]).1 + q_h[1];
    let (p02, p03, p04, p12, p13, p14) = (m0[2], m0[3], m0[4], m1[2], m1[3], m1[4]);
    let (p22, p23, p24, p33, p34) = (m2[2] + q_h[2], m2[3], m2[4], m3[3] + q_h[3], m3[4]);
    let p44 = m4[4] + q_h[4];
    *cov = [
        [p00, p01, p02, p03, p04],
        [p01, p11, p12, p13, p14],
        [p02, p12, p22, p23, p24],
        [p03, p13, p23, p33, p34],
        [p04, p14, p24, p34, p44],
    ];
}

/// One scalar measurement update of the first `M` states. A state whose row and column of P
/// are zero (the offset while off or set aside, the stiffness factor while off) has gain 0
/// and adds exactly 0 to every term, so leaving trailing ones out gives the same bits: `M` =
/// 3 with both off saves two thirds of the work of the 5x5 loops (this update was the
/// largest single cost of a sub-step).
pub(super) fn scalar_update<const M: usize>(x: &mut Vector, cov: &mut Matrix, y: &Scalar) {
    let (h, innovation, r_discrete, mask) = (y.h, y.innovation, y.r_discrete, y.mask);
    let mut ph = [0.0; N];
    for i in 0..M {
        ph[i] = consider::dot_first::<M>(&cov[i], h);
    }
    // for a positive semi-definite P the innovation variance is >= r; the floor keeps a
    // covariance damaged by a foreign state from dividing by ~0
    let inv_s = 1.0 / (consider::dot_first::<M>(h, &ph) + r_discrete).max(r_discrete);
    let mut k: Vector = std::array::from_fn(|i| ph[i] * inv_s);
    if mask[..M].iter().all(|&m| m) {
        // optimal gain: P+ = P - P h h' P / s (symmetric by construction)
        for i in 0..M {
            x[i] += k[i] * innovation;
            for j in 0..M {
                cov[i][j] -= k[i] * ph[j];
            }
        }
        return;
    }
    for j in 0..M {
        if !mask[j] {
            k[j] = 0.0;
        }
        x[j] += k[j] * innovation;
    }
    // Joseph form for the masked (suboptimal) gain, (I - k h') P (I - k h')' + k r k', written
    // out: P - k ph' - ph k' + (h'ph + r) k k' (ph = P h)
    let c = consider::dot_first::<M>(h, &ph) + r_discrete;
    consider::masked_covariance_update::<M>(cov, &k, &ph, c);
}

/// The filter during one step: the state with its covariance and its cross-covariance
/// with the considered car parameters (all zero while none is).
pub(super) struct Ekf<'a> {
    pub x: Vector,
    pub cov: Matrix,
    pub cross: CrossCov,
    /// 3, 4 or 5: the states whose rows of P may be non-zero (the offset's and the
    /// factor's stay zero while they are not learned)
    pub m_states: usize,
    /// the considered parameters' variances; None while nothing is considered
    pub considered: Option<&'a [f64; N_PARAMS]>,
    /// cov(x, e) of the considered process quantity and its variance (0: not declared,
    /// and then nothing of it is computed)
    pub process: ProcessColumn,
    pub process_var_m2ps4: f64,
}

impl Ekf<'_> {
    /// The covariance and the cross-covariance through one step's transition, with the
    /// process noise `q_h` (the densities times the step).
    #[inline(always)]
    pub fn predict_covariance(&mut self, phi: &Transition, q_h: &Vector) {
        predict_covariance(&mut self.cov, phi, q_h);
        if self.considered.is_some() {
            let cross = &mut self.cross;
            for k in 0..N_PARAMS {
                (cross[0][k], cross[1][k]) = phi.rows(cross[0][k], cross[1][k], cross[3][k]);
            }
        }
        if self.process_var_m2ps4 > 0.0 {
            self.predict_process(phi);
        }
    }

    /// The considered process quantity e through one step, after the states' own
    /// prediction (`cov` is Phi P Phi' + Q): its column c <- Phi c, then
    /// P += G ((Phi c) e1' + e1 (Phi c)') + G^2 var e1 e1' and c += G var e1, with
    /// G = `phi.vy_from_accel` and e1 vy's unit vector (`consider.rs`).
    #[inline(always)]
    fn predict_process(&mut self, phi: &Transition) {
        let (column, cov) = (&mut self.process, &mut self.cov);
        (column[0], column[1]) = phi.rows(column[0], column[1], column[3]);
        let gain = phi.vy_from_accel;
        for i in 0..N {
            let moved = gain * column[i];
            cov[i][1] += moved;
            if i != 1 {
                cov[1][i] += moved;
            }
        }
        cov[1][1] += gain * column[1] + gain * gain * self.process_var_m2ps4;
        column[1] += gain * self.process_var_m2ps4;
    }

    /// The process quantity's column after a scalar update with the applied gain `k` of a
    /// measurement with state sensitivities `h` that does not depend on e: c <- c - k (c'h),
    /// with c'h taken before the update (`before`).
    #[inline(always)]
    fn update_process(&mut self, k: &Vector, before: f64) {
        for (c, k) in self.process.iter_mut().zip(k) {
            *c -= k * before;
        }
    }

    /// The scalar update over the first `m_states` states: the plain one while nothing is
    /// considered (`Uncertainty::is_none`: `hp`, `cross` and `process` are then all zero and
    /// stay so), the consider update otherwise.
    #[inline(always)]
    pub fn update(&mut self, y: &Scalar) {
        let (x, cov, cross) = (&mut self.x, &mut self.cov, &mut self.cross);
        match (self.considered, self.m_states) {
            (None, 5) => scalar_update::<5>(x, cov, y),
            (None, 4) => scalar_update::<4>(x, cov, y),
            (None, _) => scalar_update::<3>(x, cov, y),
            (Some(var_p), m) => {
                // the process quantity's share of this measurement, before the update
                let before = (self.process_var_m2ps4 > 0.0).then(|| dot(&self.process, y.h));
                let k = match m {
                    5 => consider::scalar_update::<5>(x, cov, cross, var_p, y),
                    4 => consider::scalar_update::<4>(x, cov, cross, var_p, y),
                    _ => consider::scalar_update::<3>(x, cov, cross, var_p, y),
                };
                if let Some(before) = before {
                    self.update_process(&k, before);
                }
            }
        }
    }

    /// mu's variance no larger than `cap`: its row and column of P and its covariances with
    /// the considered quantities scaled down together (mu scaled as a variable), which keeps
    /// the joint matrix a covariance.
    pub fn cap_mu_variance(&mut self, cap: f64) {
        if self.cov[2][2] > cap {
            let scale = (cap / self.cov[2][2]).sqrt();
            for j in 0..N {
                self.cov[2][j] *= scale;
                self.cov[j][2] *= scale;
            }
            for c in &mut self.cross[2] {
                *c *= scale;
            }
            self.process[2] *= scale;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The states, the measured parameters and the process quantity as one vector z =
    /// (x, p, e) = T w, with w independent (unit variance for the states' own part, var_p and
    /// var_e for p and e) and T = [[I + B, B'], [0, I]]: a covariance (T is invertible) whose
    /// (p, e) block is diagonal, as the filter assumes; the filter holds the same numbers.
    const Z: usize = N + N_PARAMS + 1;
    const E: usize = N + N_PARAMS;

    fn joint_example(var_p: &[f64; N_PARAMS], var_e: f64) -> [[f64; Z]; Z] {
        let b = |r: usize, c: usize| ((r * 7 + c * 3) % 11) as f64 * 0.05 - 0.2;
        let t: [[f64; Z]; Z] = std::array::from_fn(|i| {
            std::array::from_fn(|k| f64::from(u8::from(i == k)) + if i < N { b(i, k) } else { 0.0 })
        });
        let mut var_w = [1.0; Z];
        var_w[N..E].copy_from_slice(var_p);
        var_w[E] = var_e;
        std::array::from_fn(|i| std::array::from_fn(|j| (0..Z).map(|k| t[i][k] * var_w[k] * t[j][k]).sum()))
    }

    fn filter_of<'a>(pz: &[[f64; Z]; Z], var_p: &'a [f64; N_PARAMS], var_e: f64) -> Ekf<'a> {
        Ekf {
            x: [0.0; N],
            cov: std::array::from_fn(|i| std::array::from_fn(|j| pz[i][j])),
            cross: std::array::from_fn(|i| std::array::from_fn(|k| pz[i][N + k])),
            m_states: N,
            considered: Some(var_p),
            process: std::array::from_fn(|i| pz[i][E]),
            process_var_m2ps4: var_e,
        }
    }

    fn assert_holds(ekf: &Ekf, pz: &[[f64; Z]; Z]) {
        for i in 0..N {
            for j in 0..N {
                assert!((ekf.cov[i][j] - pz[i][j]).abs() < 1e-12, "P[{i}][{j}]");
            }
            for k in 0..N_PARAMS {
                assert!((ekf.cross[i][k] - pz[i][N + k]).abs() < 1e-12, "C[{i}][{k}]");
            }
            assert!((ekf.process[i] - pz[i][E]).abs() < 1e-12, "c[{i}]");
        }
    }

    fn product(a: &[[f64; Z]; Z], b: &[[f64; Z]; Z], bt: bool) -> [[f64; Z]; Z] {
        let mut out = [[0.0; Z]; Z];
        for i in 0..Z {
            for j in 0..Z {
                for k in 0..Z {
                    out[i][j] += a[i][k] * if bt { b[j][k] } else { b[k][j] };
                }
            }
        }
        out
    }

    /// The prediction is the joint one: [[Phi, 0, G], [0, I, 0], [0, 0, 1]] Pz (the same)' +
    /// diag(Q, 0), G the process quantity's move of vy.
    #[test]
    fn the_prediction_is_the_joint_one_of_states_and_considered_quantities() {
        let var_p: [f64; N_PARAMS] = std::array::from_fn(|k| 0.01 * (1.0 + k as f64));
        let var_e = 0.09;
        let pz = joint_example(&var_p, var_e);
        let phi = Transition {
            vx_from_vy: 0.002,
            vy_from_vx: -0.002,
            vy_from_bias: -0.001,
            vy_from_accel: 0.001,
        };
        let q_h = [1e-4, 2e-5, 3e-6, 4e-7, 5e-8];
        let mut phi_z = [[0.0; Z]; Z];
        for (i, row) in phi_z.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        phi_z[0][1] = phi.vx_from_vy;
        phi_z[1][0] = phi.vy_from_vx;
        phi_z[1][3] = phi.vy_from_bias;
        phi_z[1][E] = phi.vy_from_accel;
        let mut next = product(&product(&phi_z, &pz, false), &phi_z, true);
        for i in 0..N {
            next[i][i] += q_h[i];
        }
        let mut ekf = filter_of(&pz, &var_p, var_e);
        ekf.predict_covariance(&phi, &q_h);
        assert_holds(&ekf, &next);
    }

    /// A measurement y = h'x + hp'p + v that does not depend on e, with the parameters held
    /// (gain zero on p and e): the joint Joseph update, (I - K H) Pz (I - K H)' + K r K', moves
    /// the process quantity's column as `Ekf::update_process` does, masked or not.
    #[test]
    fn an_update_moves_the_process_column_as_the_joint_update_does() {
        let var_p: [f64; N_PARAMS] = std::array::from_fn(|k| 0.02 * (1.0 + k as f64));
        let var_e = 0.04;
        let pz = joint_example(&var_p, var_e);
        let h = [0.4, -1.2, 2.0, 0.3, 0.7];
        let hp: [f64; N_PARAMS] = std::array::from_fn(|k| 0.3 - 0.1 * k as f64);
        let r = 0.3;
        for mask in [[true; N], [false, true, true, true, true]] {
            let mut hz = [0.0; Z];
            hz[..N].copy_from_slice(&h);
            hz[N..E].copy_from_slice(&hp);
            let phz: [f64; Z] = std::array::from_fn(|i| (0..Z).map(|k| pz[i][k] * hz[k]).sum());
            let s: f64 = (0..Z).map(|i| hz[i] * phz[i]).sum::<f64>() + r;
            let kz: [f64; Z] = std::array::from_fn(|i| if i < N && mask[i] { phz[i] / s } else { 0.0 });
            let mut a = [[0.0; Z]; Z];
            for i in 0..Z {
                for j in 0..Z {
                    a[i][j] = f64::from(u8::from(i == j)) - kz[i] * hz[j];
                }
            }
            let mut next = product(&product(&a, &pz, false), &a, true);
            for i in 0..Z {
                for j in 0..Z {
                    next[i][j] += kz[i] * r * kz[j];
                }
            }
            let mut ekf = filter_of(&pz, &var_p, var_e);
            ekf.update(&Scalar {
                h: &h,
                hp: &hp,
                innovation: 1.5,
                r_discrete: r,
                mask: &mask,
            });
            assert_holds(&ekf, &next);
        }
    }

    /// Capping mu's variance scales mu as a variable, z -> D z with D = I but for mu's
    /// entry: the joint covariance becomes D Pz D, the process column included.
    #[test]
    fn capping_mu_scales_it_in_the_joint_covariance() {
        let var_p: [f64; N_PARAMS] = std::array::from_fn(|k| 0.01 * (1.0 + k as f64));
        let pz = joint_example(&var_p, 0.09);
        let cap = 0.25 * pz[2][2];
        let scale = (cap / pz[2][2]).sqrt();
        let d = |i: usize| if i == 2 { scale } else { 1.0 };
        let next: [[f64; Z]; Z] = std::array::from_fn(|i| std::array::from_fn(|j| d(i) * pz[i][j] * d(j)));
        let mut ekf = filter_of(&pz, &var_p, 0.09);
        ekf.cap_mu_variance(cap);
        assert!((ekf.cov[2][2] - cap).abs() < 1e-12);
        assert_holds(&ekf, &next);
    }

    /// With nothing considered the plain update is the consider update (which its own test
    /// checks against the joint Joseph update), masked or not.
    #[test]
    fn the_plain_update_is_the_consider_update_without_parameters() {
        let mut cov = [[0.0; N]; N];
        for i in 0..N {
            for j in 0..N {
                cov[i][j] = 0.2 * (1.0 + (i * j) as f64) / (1.0 + (i + j) as f64);
            }
            cov[i][i] += 1.0 + 0.3 * i as f64;
        }
        let h = [0.4, -1.2, 2.0, 0.3, 0.7];
        for mask in [
            [true; N],
            [false, true, true, true, true],
            [true, true, false, true, false],
        ] {
            let none = [0.0; N_PARAMS];
            let y = Scalar {
                h: &h,
                hp: &none,
                innovation: 1.5,
                r_discrete: 0.3,
                mask: &mask,
            };
            let (mut x, mut c) = ([0.0; N], cov);
            scalar_update::<N>(&mut x, &mut c, &y);
            let (mut x_ref, mut c_ref, mut cross) = ([0.0; N], cov, [[0.0; N_PARAMS]; N]);
            consider::scalar_update::<N>(&mut x_ref, &mut c_ref, &mut cross, &none, &y);
            for i in 0..N {
                assert!((x[i] - x_ref[i]).abs() < 1e-12, "x[{i}] {mask:?}");
                for j in 0..N {
                    assert!((c[i][j] - c_ref[i][j]).abs() < 1e-12, "P[{i}][{j}] {mask:?}");
                    // the masked form is symmetric to the bit, the optimal one to rounding
                    if mask.contains(&false) {
                        assert_eq!(c[i][j], c[j][i], "P symmetric {mask:?}");
                    }
                }
            }
        }
    }
}
