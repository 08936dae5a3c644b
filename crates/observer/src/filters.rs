//! Causal low-pass filters, discretized by backward Euler so they are stable for any step.

/// Second-order low-pass y'' = wc^2 (u - y) - 2 zeta wc y'. Its state derivative `dy` is the
/// causal filtered derivative of u (used for the yaw acceleration).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SecondOrderLowPass {
    pub y: f64,
    pub dy: f64,
}

/// Damping of the second-order filters: Butterworth, flat pass band with little overshoot.
pub const FILTER_ZETA: f64 = std::f64::consts::FRAC_1_SQRT_2;

impl SecondOrderLowPass {
    /// At rest on a constant input.
    pub fn settled(u: f64) -> Self {
        SecondOrderLowPass { y: u, dy: 0.0 }
    }

    pub fn step(&mut self, u: f64, wc_radps: f64, h_s: f64) {
        self.step_with(u, &SecondOrderCoeffs::new(wc_radps, h_s));
    }

    /// One step with coefficients precomputed for this step size (no division).
    pub fn step_with(&mut self, u: f64, c: &SecondOrderCoeffs) {
        self.dy = (self.dy + c.h_wc2 * (u - self.y)) * c.inv_den;
        self.y += c.h_s * self.dy;
    }
}

/// Backward-Euler coefficients of `SecondOrderLowPass` for one cut-off and step size.
#[derive(Clone, Copy, Debug)]
pub struct SecondOrderCoeffs {
    h_s: f64,
    h_wc2: f64,
    inv_den: f64,
}

impl SecondOrderCoeffs {
    pub fn new(wc_radps: f64, h_s: f64) -> Self {
        let wc2 = wc_radps * wc_radps;
        SecondOrderCoeffs {
            h_s,
            h_wc2: h_s * wc2,
            inv_den: 1.0 / (1.0 + h_s * h_s * wc2 + 2.0 * FILTER_ZETA * wc_radps * h_s),
        }
    }
}

/// Backward-Euler gain h/(tau + h) of a first-order low-pass.
pub fn first_order_gain(tau_s: f64, h_s: f64) -> f64 {
    h_s / (tau_s + h_s)
}

/// First-order low-pass tau y' = u - y.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FirstOrderLowPass {
    pub y: f64,
}

impl FirstOrderLowPass {
    pub fn step(&mut self, u: f64, tau_s: f64, h_s: f64) {
        self.step_gain(u, first_order_gain(tau_s, h_s));
    }

    pub fn step_gain(&mut self, u: f64, gain: f64) {
        self.y += gain * (u - self.y);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_of_a_ramp_settles_to_its_slope() {
        let mut f = SecondOrderLowPass::settled(0.0);
        let wc = 2.0 * std::f64::consts::PI * 5.0;
        let h = 1e-3;
        for k in 1..=2000 {
            f.step(0.3 * k as f64 * h, wc, h);
        }
        assert!((f.dy - 0.3).abs() < 1e-3, "dy = {}", f.dy);
    }

    #[test]
    fn first_order_tracks_a_constant() {
        let mut f = FirstOrderLowPass::default();
        for _ in 0..5000 {
            f.step(2.0, 0.2, 1e-3);
        }
        assert!((f.y - 2.0).abs() < 1e-9);
    }
}
