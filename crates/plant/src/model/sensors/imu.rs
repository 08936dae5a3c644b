//! The inertial sensors on the body: what a body-mounted accelerometer and yaw-rate gyro
//! read of the motion, with the body's roll and pitch on its suspension, band-limited
//! vibration and slowly drifting biases.

use super::super::noise::Rng;

/// sqrt(3): scales a uniform draw on [-1, 1) to unit variance.
const SQRT_3: f64 = 1.732_050_807_568_877_2;

/// Body roll and pitch relative to the road: each a first-order lag towards its
/// quasi-static value, gradient times the lateral (or braking) acceleration in g.
/// Positive roll lowers the right side (outward in a left turn), positive pitch the nose
/// (under braking).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BodyTilt {
    pub roll_rad: f64,
    pub pitch_rad: f64,
}

/// How the body rolls and pitches on its suspension.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TiltParams {
    /// Roll angle per g of lateral acceleration (passenger cars 3-6 deg/g).
    pub roll_gradient_rad_per_g: f64,
    /// Pitch angle per g of braking.
    pub pitch_gradient_rad_per_g: f64,
    /// Time constants of the lags (a car's roll mode is at 1-2 Hz); 0 = quasi-static.
    pub roll_time_constant_s: f64,
    pub pitch_time_constant_s: f64,
}

impl TiltParams {
    pub fn is_off(&self) -> bool {
        self.roll_gradient_rad_per_g == 0.0 && self.pitch_gradient_rad_per_g == 0.0
    }
}

/// The fraction of the way a first-order lag of time constant `tau_s` moves towards its
/// input over `dt_s` (exact for an input held over the step; 1 without a lag).
pub fn lag_fraction(dt_s: f64, tau_s: f64) -> f64 {
    if tau_s > 0.0 {
        1.0 - elementary::exp(-dt_s / tau_s)
    } else {
        1.0
    }
}

impl BodyTilt {
    /// The quasi-static tilt under the specific force `f` (road frame, m/s^2).
    pub fn steady(p: &TiltParams, f: &[f64; 3]) -> BodyTilt {
        let g = f[2];
        BodyTilt {
            roll_rad: p.roll_gradient_rad_per_g * f[1] / g,
            pitch_rad: -p.pitch_gradient_rad_per_g * f[0] / g,
        }
    }

    /// Moves the tilt `dt_s` towards its quasi-static value under `f`.
    pub fn advance(&mut self, p: &TiltParams, f: &[f64; 3], dt_s: f64) {
        let target = BodyTilt::steady(p, f);
        self.roll_rad += lag_fraction(dt_s, p.roll_time_constant_s) * (target.roll_rad - self.roll_rad);
        self.pitch_rad += lag_fraction(dt_s, p.pitch_time_constant_s) * (target.pitch_rad - self.pitch_rad);
    }

    /// The specific force `f` (road frame: forward, left, along the road normal) on the
    /// accelerometer's x and y axes. The body is the road frame pitched by `pitch_rad`
    /// about y, then rolled by `roll_rad` about the new x, so its axes in the road frame
    /// are `x_b = (c_p, 0, -s_p)` and `y_b = (s_p s_r, c_r, c_p s_r)`.
    pub fn accelerometer(&self, f: &[f64; 3]) -> (f64, f64) {
        let (s_r, c_r) = elementary::sin_cos(self.roll_rad);
        let (s_p, c_p) = elementary::sin_cos(self.pitch_rad);
        (
            f[0] * c_p - f[2] * s_p,
            f[0] * s_p * s_r + f[1] * c_r + f[2] * c_p * s_r,
        )
    }
}

/// Vibration on one channel: white noise through a second-order band-pass, as engine
/// and road excite the body in a band (the poles of a resonator at the band's geometric
/// centre with damping ratio bandwidth / (2 centre), zeros at DC and at the Nyquist
/// frequency: `x_n = a1 x_{n-1} + a2 x_{n-2} + e_n`, `y_n = x_n - x_{n-2}`). Sampled at
/// the plant's step, a band above the Nyquist frequency aliases, as in an IMU without an
/// anti-aliasing filter.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Vibration {
    /// x_{n-1}, x_{n-2}.
    pub x: [f64; 2],
}

/// The band and its coefficients at one sample interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandPass {
    a1: f64,
    a2: f64,
    /// Standard deviation of y per unit standard deviation of e.
    unit_std: f64,
}

impl BandPass {
    /// The band `[low_hz, high_hz]` sampled every `dt_s`.
    pub fn new(low_hz: f64, high_hz: f64, dt_s: f64) -> BandPass {
        let w0 = 2.0 * std::f64::consts::PI * (low_hz * high_hz).sqrt();
        let zeta = (high_hz - low_hz) / (2.0 * (low_hz * high_hz).sqrt());
        let decay = elementary::exp(-zeta * w0 * dt_s);
        let (a1, a2) = if zeta < 1.0 {
            let wd = w0 * (1.0 - zeta * zeta).sqrt() * dt_s;
            (2.0 * decay * elementary::cos(wd), -decay * decay)
        } else {
            let s = w0 * (zeta * zeta - 1.0).sqrt() * dt_s;
            let (r1, r2) = (decay * elementary::exp(s), decay * elementary::exp(-s));
            (r1 + r2, -r1 * r2)
        };
        // Autocovariances of the AR(2) part for a unit innovation (Box and Jenkins, Time
        // Series Analysis, 3.2.4), then var(y) = 2 (g0 - g2).
        let g0 = (1.0 - a2) / ((1.0 + a2) * ((1.0 - a2) * (1.0 - a2) - a1 * a1));
        let g1 = a1 * g0 / (1.0 - a2);
        let g2 = a1 * g1 + a2 * g0;
        BandPass {
            a1,
            a2,
            unit_std: (2.0 * (g0 - g2)).max(0.0).sqrt(),
        }
    }
}

impl Vibration {
    /// The next sample of vibration with standard deviation `std` in `band`.
    pub fn next(&mut self, band: &BandPass, std: f64, rng: &mut Rng) -> f64 {
        let e = if band.unit_std > 0.0 {
            std / band.unit_std * SQRT_3 * rng.uniform_pm1()
        } else {
            0.0
        };
        let x = band.a1 * self.x[0] + band.a2 * self.x[1] + e;
        let y = x - self.x[1];
        self.x = [x, self.x[0]];
        y
    }
}

/// A bias that wanders: a first-order Gauss-Markov process with stationary standard
/// deviation `std` and correlation time `tau_s`, discretized exactly,
/// `b_n = phi b_{n-1} + std sqrt(1 - phi^2) w_n`, `phi = exp(-dt/tau)`.
pub fn drift(bias: f64, std: f64, tau_s: f64, dt_s: f64, rng: &mut Rng) -> f64 {
    let phi = elementary::exp(-dt_s / tau_s);
    phi * bias + std * (1.0 - phi * phi).sqrt() * SQRT_3 * rng.uniform_pm1()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roll_and_pitch_amplify_the_measured_accelerations_by_their_gradients() {
        let p = TiltParams {
            roll_gradient_rad_per_g: 4f64.to_radians(),
            pitch_gradient_rad_per_g: 2f64.to_radians(),
            ..TiltParams::default()
        };
        // a left turn at 0.5 g while braking at 0.3 g
        let f = [-0.3 * 9.81, 0.5 * 9.81, 9.81];
        let tilt = BodyTilt::steady(&p, &f);
        assert!(tilt.roll_rad > 0.0 && tilt.pitch_rad > 0.0, "rolls outward, dives");
        let (ax, ay) = tilt.accelerometer(&f);
        // to first order ay (1 + roll gradient), ax (1 + pitch gradient)
        assert!((ay / f[1] - (1.0 + 4f64.to_radians())).abs() < 0.005, "{}", ay / f[1]);
        assert!((ax / f[0] - (1.0 + 2f64.to_radians())).abs() < 0.005, "{}", ax / f[0]);
    }

    #[test]
    fn the_tilt_lags_with_its_time_constant() {
        let p = TiltParams {
            roll_gradient_rad_per_g: 0.1,
            roll_time_constant_s: 0.1,
            ..TiltParams::default()
        };
        let f = [0.0, 9.81, 9.81];
        let mut tilt = BodyTilt::default();
        for _ in 0..100 {
            tilt.advance(&p, &f, 0.001);
        }
        // one time constant: 1 - 1/e of the way
        assert!((tilt.roll_rad / 0.1 - (1.0 - elementary::exp(-1.0))).abs() < 1e-12);
    }

    /// The band-pass gives the asked standard deviation and puts its power in the band.
    #[test]
    fn vibration_has_its_standard_deviation_and_its_power_in_the_band() {
        let dt = 0.001;
        let band = BandPass::new(70.0, 100.0, dt);
        let mut v = Vibration::default();
        let mut rng = Rng::from_seed(7);
        let n = 200_000;
        let y: Vec<f64> = (0..n).map(|_| v.next(&band, 4.0, &mut rng)).collect();
        let std = (y.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt();
        assert!((std - 4.0).abs() < 0.1, "std {std}");
        // power at the centre against power at 10 Hz (a discrete Fourier sum)
        let power = |f_hz: f64| {
            let (mut c, mut s) = (0.0, 0.0);
            for (k, x) in y.iter().enumerate() {
                let ph = 2.0 * std::f64::consts::PI * f_hz * k as f64 * dt;
                c += x * elementary::cos(ph);
                s += x * elementary::sin(ph);
            }
            c * c + s * s
        };
        assert!(power(84.0) > 50.0 * power(10.0), "{} vs {}", power(84.0), power(10.0));
        // a 1 Hz low-pass (the mean over 1 s) keeps almost nothing of it
        let mean_1s = y[..1000].iter().sum::<f64>() / 1000.0;
        assert!(mean_1s.abs() < 0.05, "{mean_1s}");
    }

    #[test]
    fn a_wide_band_is_also_a_valid_band_pass() {
        let band = BandPass::new(5.0, 200.0, 0.001);
        let mut v = Vibration::default();
        let mut rng = Rng::from_seed(1);
        let n = 100_000;
        let var = (0..n).map(|_| v.next(&band, 1.0, &mut rng).powi(2)).sum::<f64>() / n as f64;
        assert!((var.sqrt() - 1.0).abs() < 0.03, "{}", var.sqrt());
    }

    #[test]
    fn drift_keeps_its_stationary_spread_and_its_correlation_time() {
        let mut rng = Rng::from_seed(3);
        let (std, tau, dt) = (0.05, 1.0, 0.01);
        let mut b = 0.0;
        let (mut sum2, mut lag_sum, mut prev, n) = (0.0, 0.0, 0.0, 400_000);
        for _ in 0..n {
            b = drift(b, std, tau, dt, &mut rng);
            sum2 += b * b;
            lag_sum += b * prev;
            prev = b;
        }
        let var = sum2 / n as f64;
        assert!((var.sqrt() / std - 1.0).abs() < 0.05, "{}", var.sqrt());
        // one-step correlation exp(-dt/tau)
        assert!((lag_sum / sum2 - elementary::exp(-dt / tau)).abs() < 0.005);
    }
}
