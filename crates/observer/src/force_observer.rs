//! Longitudinal tire force: the per-wheel generalized super-twisting filter observer of
//! eq 11-14 and 28, discretized implicitly so it does not chatter.
//!
//! Continuous law (docs/design/observer.md): with e = omega - omega_hat,
//!   omega_hat' = -(B/Iw) omega_hat + T/Iw + phi1(e) + z - (B/Iw) e,   z' = phi2(e),
//!   phi1(e) = k1 |e|^1/2 sign(e) + k2 e,   phi2(e) = k3 sign(e) + k4 e,
//!   Fx_hat = -(Iw/Reff) z   (eq 28; traction force, positive when driving).
//!
//! Explicit Euler makes the sign() term ring at about k3 h. Here both sign terms are taken
//! at the *new* error e+ (backward Euler), which turns one step into the scalar inclusion
//!   a e+ + h k1 |e+|^1/2 sign(e+) + h^2 k3 Sign(e+) = s,   a = 1 + h k2 + h^2 k4 - h B/Iw,
//! with s known. It has a unique solution in closed form: e+ = 0 whenever |s| <= h^2 k3 (the
//! set-valued Sign absorbs it), else a quadratic in |e+|^1/2. Once the error is captured it
//! stays exactly zero and z then follows the force without ripple.

use crate::params::Params;

/// State of one wheel's force observer.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelObserverState {
    pub omega_hat_radps: f64,
    /// Integral of phi2: the estimate of the unknown wheel acceleration term -(Reff/Iw) Fx.
    pub z_radps2: f64,
}

impl WheelObserverState {
    /// Quasi-steady seed: omega_hat = omega and z from the torque balance with omega' = 0,
    /// i.e. Fx = (T - B omega)/Reff. Without it the first 50 ms would report Fx = 0.
    pub fn seeded(p: &Params, omega_radps: f64, torque_nm: f64) -> Self {
        WheelObserverState {
            omega_hat_radps: omega_radps,
            z_radps2: (p.b_nms * omega_radps - torque_nm) / p.iw_kgm2,
        }
    }

    /// Eq 28: Fx_hat = -(Iw/Reff) z.
    pub fn fx_n(&self, p: &Params) -> f64 {
        -(p.iw_kgm2 / p.reff_m) * self.z_radps2
    }

    /// One implicit step of length `h_s` with the measured speed and torque held.
    pub fn step(&mut self, p: &Params, omega_radps: f64, torque_nm: f64, h_s: f64) {
        let b_iw = p.b_nms / p.iw_kgm2;
        // everything known at the start of the step
        let drift = -b_iw * self.omega_hat_radps + torque_nm / p.iw_kgm2;
        let s = omega_radps - self.omega_hat_radps - h_s * (drift + self.z_radps2);
        let a = 1.0 + h_s * p.k2 + h_s * h_s * p.k4 - h_s * b_iw;
        let dead = h_s * h_s * p.k3;
        let (e_new, sign_val) = if s.abs() <= dead {
            (0.0, s / dead)
        } else {
            // a x^2 + h k1 x - (|s| - h^2 k3) = 0 with x = |e+|^1/2 >= 0
            let bq = h_s * p.k1;
            let c = s.abs() - dead;
            let x = 2.0 * c / (bq + (bq * bq + 4.0 * a * c).sqrt());
            (x * x * s.signum(), s.signum())
        };
        self.z_radps2 += h_s * (p.k3 * sign_val + p.k4 * e_new);
        self.omega_hat_radps = omega_radps - e_new;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form root must satisfy the implicit step equation it came from.
    #[test]
    fn implicit_step_solves_its_equation() {
        let p = Params::default();
        let h = 1e-3;
        for &(omega, omega_hat, z, t) in &[
            (60.0, 59.0, 10.0, 300.0),
            (60.0, 60.5, -40.0, -800.0),
            (60.0, 60.0 + 1e-9, 0.0, 0.0),
        ] {
            let mut st = WheelObserverState {
                omega_hat_radps: omega_hat,
                z_radps2: z,
            };
            st.step(&p, omega, t, h);
            let e = omega - st.omega_hat_radps;
            let b_iw = p.b_nms / p.iw_kgm2;
            let phi1 = p.k1 * e.abs().sqrt() * e.signum() + p.k2 * e;
            // omega_hat+ = omega_hat + h (drift + phi1(e+) + z+ - (B/Iw) e+)
            let rhs = omega_hat + h * (-b_iw * omega_hat + t / p.iw_kgm2 + phi1 + st.z_radps2 - b_iw * e);
            assert!(
                (st.omega_hat_radps - rhs).abs() < 1e-9,
                "{} vs {rhs}",
                st.omega_hat_radps
            );
        }
    }

    /// Sign check of docs/design/observer.md: a constant driving force on a wheel gives Fx_hat > 0.
    #[test]
    fn traction_force_is_positive_when_driving() {
        let p = Params::default();
        let (fx_true, torque) = (1500.0, 600.0);
        let h = 1e-3;
        let mut omega = 60.0;
        let mut st = WheelObserverState {
            omega_hat_radps: omega,
            z_radps2: 0.0,
        };
        for _ in 0..300 {
            // exact wheel dynamics, eq 11, integrated finely
            for _ in 0..10 {
                omega += h / 10.0 * (torque - p.reff_m * fx_true - p.b_nms * omega) / p.iw_kgm2;
            }
            st.step(&p, omega, torque, h);
        }
        assert!((st.fx_n(&p) - fx_true).abs() < 5.0, "Fx_hat = {}", st.fx_n(&p));
    }
}
