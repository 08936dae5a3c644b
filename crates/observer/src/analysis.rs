//! Linearized error dynamics of either observer mode at an operating point, and the gain
//! conditions of Theorem 1. This replaces the paper's Theorem 2 check, whose Q matrix is
//! never positive definite (docs/design/observer.md, defect 2).
//!
//! Error dynamics: the truth x* = (vx, vy, mu) produces the measurements y(x*); the observer
//! runs x_hat' = f(x_hat, y). At x_hat = x* the observer reproduces the truth's own
//! dynamics, so the error e = x_hat - x* obeys e' = A e + O(e^2) with A = df/dx_hat.
//! * paper mode: A is the Jacobian of eq 30 (with the right-turn fix), by central
//!   differences of `paper::derivatives`;
//! * extended mode (its default EKF estimator; the Gauss-Newton alternative is not
//!   analysed here): the EKF's covariance is iterated to its steady state at the operating
//!   point, and the error transition of one internal step,
//!   M = (I - K3 H3)(I - K2 H2)(I - K1 H1) Phi, gives continuous rates ln(eig M)/h.
//!
//! Eigenvalues are in 1/s; the slowest (largest real part) decides how long an initial error
//! lingers and its eigenvector says which combination of (vx, vy, mu) errors it is.

use nalgebra::{Complex, Matrix3, Vector3};

use crate::extended;
use crate::inputs::Inputs;
use crate::kinematics::{Geometry, Steering};
use crate::lateral::{evaluate, excitation, to_axles};
use crate::loads::normal_loads_n;
use crate::paper;
use crate::params::{Estimator, Params};

/// A steady operating point: speed, yaw rate, front steering and road mu, with the lateral
/// velocity and sensor signals that the tire model makes consistent with them.
#[derive(Clone, Copy, Debug)]
pub struct OperatingPoint {
    pub vx_mps: f64,
    pub vy_mps: f64,
    pub yaw_rate_radps: f64,
    pub delta_front_rad: f64,
    pub mu: f64,
    /// sensors at the truth: free-rolling wheels, no torque
    pub inputs: Inputs,
    /// yaw acceleration the model's forces give at this point
    pub yaw_accel_radps2: f64,
}

impl OperatingPoint {
    /// Finds vy such that the lateral forces carry the centripetal acceleration ay = r vx
    /// (vy' = 0), by bisection (the force falls monotonically in vy, Lemma 1). Returns
    /// `Err` if the tires cannot carry it at this mu.
    pub fn try_steady(
        p: &Params,
        vx_mps: f64,
        yaw_rate_radps: f64,
        delta_front_rad: f64,
        mu: f64,
    ) -> Result<OperatingPoint, &'static str> {
        if !vx_mps.is_finite() || vx_mps <= p.vx_min_mps {
            return Err("speed must exceed vx_min_mps");
        }
        if !(p.mu_min..=p.mu_max).contains(&mu) {
            return Err("mu must lie in [mu_min, mu_max]");
        }
        if !(yaw_rate_radps.is_finite() && delta_front_rad.is_finite()) {
            return Err("yaw rate and steering must be finite");
        }
        let geo = Geometry::new(p);
        let delta = [delta_front_rad, delta_front_rad, 0.0, 0.0];
        let steer = Steering::new(&delta);
        let ay = yaw_rate_radps * vx_mps;
        let target_n = p.m_kg * ay;
        let lateral = |vy: f64| {
            let model_at = |ax: f64| {
                let fz = normal_loads_n(p, ax, ay);
                evaluate(p, &geo, &fz, [vx_mps, vy, mu], yaw_rate_radps, &steer)
            };
            // ax from the same forces; two passes settle the load transfer
            let mut ax = 0.0;
            for _ in 0..2 {
                let m = model_at(ax);
                ax = -(0..4).map(|i| m.fy_n[i] * steer.sin[i]).sum::<f64>() / p.m_kg;
            }
            (model_at(ax), ax)
        };
        let (mut lo, mut hi) = (-0.5 * vx_mps, 0.5 * vx_mps);
        let (f_lo, _) = lateral(lo);
        let (f_hi, _) = lateral(hi);
        if !(f_hi.m1_n <= target_n && target_n <= f_lo.m1_n) {
            return Err("the tires cannot carry ay = r vx at this mu and steering");
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if lateral(mid).0.m1_n > target_n {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let vy = 0.5 * (lo + hi);
        let (model, ax) = lateral(vy);
        let mut omega = [0.0; 4];
        for i in 0..4 {
            let (s, c) = (steer.sin[i], steer.cos[i]);
            let hub_mps = (vx_mps - geo.y_m[i] * yaw_rate_radps) * c + (vy + geo.x_m[i] * yaw_rate_radps) * s;
            omega[i] = hub_mps / p.reff_m;
        }
        Ok(OperatingPoint {
            vx_mps,
            vy_mps: vy,
            yaw_rate_radps,
            delta_front_rad,
            mu,
            inputs: Inputs {
                ax_mps2: ax,
                ay_mps2: ay,
                yaw_rate_radps,
                delta_rad: delta,
                omega_radps: omega,
                torque_nm: [0.0; 4],
            },
            yaw_accel_radps2: model.m2_nm / p.iz_kgm2,
        })
    }

    /// `try_steady` for points known to be feasible; panics otherwise (tests, examples).
    pub fn steady(p: &Params, vx_mps: f64, yaw_rate_radps: f64, delta_front_rad: f64, mu: f64) -> Self {
        Self::try_steady(p, vx_mps, yaw_rate_radps, delta_front_rad, mu).expect("feasible operating point")
    }
}

/// The linearized error dynamics of one mode at one operating point.
#[derive(Clone, Copy, Debug)]
pub struct Linearization {
    pub estimator: Estimator,
    /// continuous-time eigenvalues (re, im), 1/s, slowest first
    pub eigenvalues: [(f64, f64); 3],
    pub slowest: (f64, f64),
    /// unit eigenvector of the slowest eigenvalue in (vx m/s, vy m/s, mu) coordinates
    pub slowest_direction: [f64; 3],
    /// the excitation measure and whether the mu update is active there
    pub excitation: f64,
    pub mu_informed: bool,
}

impl Linearization {
    /// Decay rate of the slowest error direction, 1/s (<= 0: it does not decay).
    pub fn slowest_rate_1ps(&self) -> f64 {
        -self.slowest.0
    }
}

fn paper_jacobian(p: &Params, geo: &Geometry, op: &OperatingPoint, fz: &[f64; 4]) -> Matrix3<f64> {
    let x0 = [op.vx_mps, op.vy_mps, op.mu];
    let fx = [0.0; 4];
    let steer = Steering::new(&op.inputs.delta_rad);
    let mut a = Matrix3::zeros();
    for j in 0..3 {
        let step = 1e-6 * x0[j].abs().max(1.0);
        let mut xp = x0;
        let mut xm = x0;
        xp[j] += step;
        xm[j] -= step;
        let dp = paper::derivatives(p, geo, &op.inputs, &steer, &fx, fz, xp);
        let dm = paper::derivatives(p, geo, &op.inputs, &steer, &fx, fz, xm);
        for i in 0..3 {
            a[(i, j)] = (dp[i] - dm[i]) / (2.0 * step);
        }
    }
    a
}

/// One step's error transition of the EKF at its steady-state covariance.
fn extended_transition(p: &Params, geo: &Geometry, op: &OperatingPoint, fz: &[f64; 4], informed: bool) -> Matrix3<f64> {
    let h = p.internal_step_s;
    let r = op.yaw_rate_radps;
    let steer = Steering::new(&op.inputs.delta_rad);
    let model = evaluate(p, geo, fz, [op.vx_mps, op.vy_mps, op.mu], r, &steer);
    // rows: wheel-speed vx (its innovation also depends on vy_hat through sin d), axles
    let mut tan_mean = 0.0;
    let mut n = 0.0;
    for i in 0..4 {
        if p.velocity_wheels[i] {
            tan_mean += steer.tan[i];
            n += 1.0;
        }
    }
    let mut rows = [Vector3::new(1.0, tan_mean / n, 0.0), Vector3::zeros(), Vector3::zeros()];
    for k in 0..3 {
        let (f, rr) = to_axles(geo, model.dm1[k], model.dm2[k]);
        rows[1][k] = f;
        rows[2][k] = rr;
    }
    let (yf, yr) = to_axles(geo, model.m1_n, model.m2_nm);
    let noise = [
        p.ekf_r_vx_m2s / h,
        // free-rolling wheels (Fx = 0, as in `paper_jacobian`): no combined-slip error
        extended::axle_noise_density(p, yf, 0.0) / h,
        extended::axle_noise_density(p, yr, 0.0) / h,
    ];
    let mask = [true, true, informed];
    let phi = Matrix3::new(1.0, h * r, 0.0, -h * r, 1.0, 0.0, 0.0, 0.0, 1.0);
    let q = Matrix3::from_diagonal(&Vector3::new(p.ekf_q_vx_m2ps3, p.ekf_q_vy_m2ps3, p.ekf_q_mu_1ps)) * h;
    let mut cov = Matrix3::from_diagonal(&Vector3::new(
        extended::VX_INIT_STD_MPS.powi(2),
        extended::VY_INIT_STD_MPS.powi(2),
        p.mu_init_std.powi(2),
    ));
    let mut transition = Matrix3::identity();
    // 60 s of filter time is ample for the covariance to settle at any sensible tuning
    let iterations = (60.0 / h) as usize;
    for it in 0..iterations {
        cov = phi * cov * phi.transpose() + q;
        let mut m = phi;
        for (row, &rd) in rows.iter().zip(&noise) {
            let ph = cov * row;
            let mut k = ph / (row.dot(&ph) + rd);
            for j in 0..3 {
                if !mask[j] {
                    k[j] = 0.0;
                }
            }
            let a = Matrix3::identity() - k * row.transpose();
            cov = a * cov * a.transpose() + k * k.transpose() * rd;
            m = a * m;
        }
        if it + 1 == iterations {
            transition = m;
        }
    }
    transition
}

fn slowest_eigenvector(a: &Matrix3<f64>, lambda: Complex<f64>) -> [f64; 3] {
    let ac: Matrix3<Complex<f64>> = a.map(|v| Complex::new(v, 0.0)) - Matrix3::identity() * lambda;
    let svd = ac.svd(false, true);
    let vt = svd.v_t.expect("requested v_t");
    // the right singular vector of the smallest singular value spans the null space
    let (imin, _) =
        svd.singular_values.iter().enumerate().fold(
            (0, f64::INFINITY),
            |best, (i, &s)| if s < best.1 { (i, s) } else { best },
        );
    let v: Vec<Complex<f64>> = (0..3).map(|j| vt[(imin, j)].conj()).collect();
    // rotate the phase so the largest component is real, then keep the real part
    let big = v
        .iter()
        .copied()
        .fold(Complex::new(0.0, 0.0), |b, c| if c.norm() > b.norm() { c } else { b });
    let phase = if big.norm() > 0.0 {
        big.conj() / big.norm()
    } else {
        Complex::new(1.0, 0.0)
    };
    let re: Vec<f64> = v.iter().map(|c| (c * phase).re).collect();
    let norm = re.iter().map(|x| x * x).sum::<f64>().sqrt().max(f64::MIN_POSITIVE);
    [re[0] / norm, re[1] / norm, re[2] / norm]
}

/// Linearize the estimator `p.estimator` at `op`.
pub fn linearize(p: &Params, op: &OperatingPoint) -> Linearization {
    let geo = Geometry::new(p);
    let fz = normal_loads_n(p, op.inputs.ax_mps2, op.inputs.ay_mps2);
    let model = evaluate(
        p,
        &geo,
        &fz,
        [op.vx_mps, op.vy_mps, op.mu],
        op.yaw_rate_radps,
        &Steering::new(&op.inputs.delta_rad),
    );
    let exc = excitation(p, &model, op.mu);
    let informed = exc >= p.excitation_threshold;
    let (matrix, eig_c): (Matrix3<f64>, Vec<Complex<f64>>) = match p.estimator {
        Estimator::Paper => {
            let a = paper_jacobian(p, &geo, op, &fz);
            (a, a.complex_eigenvalues().iter().copied().collect())
        }
        Estimator::Ekf | Estimator::GaussNewton => {
            let m = extended_transition(p, &geo, op, &fz, informed);
            let h = p.internal_step_s;
            let eig = m
                .complex_eigenvalues()
                .iter()
                .map(|l| Complex::new(elementary::ln(l.norm().max(f64::MIN_POSITIVE)) / h, l.arg() / h))
                .collect();
            (m, eig)
        }
    };
    let mut eig: Vec<(Complex<f64>, Complex<f64>)> = eig_c
        .iter()
        .map(|&l| {
            // the discrete eigenvalue belonging to a continuous rate, for the eigenvector
            let native = match p.estimator {
                Estimator::Paper => l,
                Estimator::Ekf | Estimator::GaussNewton => (l * p.internal_step_s).exp(),
            };
            (l, native)
        })
        .collect();
    eig.sort_by(|a, b| b.0.re.total_cmp(&a.0.re));
    let slowest = eig[0];
    Linearization {
        estimator: p.estimator,
        eigenvalues: [
            (eig[0].0.re, eig[0].0.im),
            (eig[1].0.re, eig[1].0.im),
            (eig[2].0.re, eig[2].0.im),
        ],
        slowest: (slowest.0.re, slowest.0.im),
        slowest_direction: slowest_eigenvector(&matrix, slowest.1),
        excitation: exc,
        mu_informed: informed,
    }
}

/// Theorem 1 (force observer) checked for a bound on the force rate.
#[derive(Clone, Copy, Debug)]
pub struct Theorem1 {
    /// |rho'| <= b1 + b2 |e| with rho = -(Reff/Iw) Fx: b1 = (Reff/Iw) max |Fx'|
    pub b1: f64,
    pub b2: f64,
    pub k1_min: f64,
    pub k2_min: f64,
    pub satisfied: bool,
    /// largest |Fx'| (N/s) for which k1 > 2 sqrt(b1) holds with these gains
    pub max_force_rate_nps: f64,
    /// largest |Fx'| (N/s) for which the sliding set persists (|rho'| < k3, standard STA)
    pub sliding_force_rate_nps: f64,
}

pub fn theorem1(p: &Params, max_force_rate_nps: f64, b2: f64) -> Theorem1 {
    let b1 = p.reff_m / p.iw_kgm2 * max_force_rate_nps.abs();
    let k1_min = 2.0 * b1.sqrt();
    let k2_min = b2.max(0.0).sqrt();
    Theorem1 {
        b1,
        b2,
        k1_min,
        k2_min,
        satisfied: p.k1 > k1_min && p.k2 > k2_min && p.k3 > 0.0 && p.k4 > 0.0,
        max_force_rate_nps: (p.k1 / 2.0).powi(2) * p.iw_kgm2 / p.reff_m,
        sliding_force_rate_nps: p.k3 * p.iw_kgm2 / p.reff_m,
    }
}
