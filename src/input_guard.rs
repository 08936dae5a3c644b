//! Sensor-fault handling for a bench that must not stop on one glitch
//! (inputFaultMode = hold): an input that is not finite, outside its range in the XML, or
//! a wheel speed that jumped faster than any wheel can accelerate, is replaced by its last
//! valid value and counted. In the default mode (error) the FMI layer refuses such values
//! before they get here, and this guard passes inputs through unchanged.

use observer::Inputs;

pub const CHANNELS: usize = 15;
/// Positions of the four wheel speeds in the flattened input vector.
const OMEGA: std::ops::Range<usize> = 7..11;

/// The inputs as one vector in the XML's order: ax, ay, yawRate, delta x4, omega x4, torque x4.
pub fn flatten(i: &Inputs) -> [f64; CHANNELS] {
    let mut v = [0.0; CHANNELS];
    v[0] = i.ax_mps2;
    v[1] = i.ay_mps2;
    v[2] = i.yaw_rate_radps;
    v[3..7].copy_from_slice(&i.delta_rad);
    v[7..11].copy_from_slice(&i.omega_radps);
    v[11..15].copy_from_slice(&i.torque_nm);
    v
}

pub fn unflatten(v: &[f64; CHANNELS]) -> Inputs {
    let four = |at: usize| [v[at], v[at + 1], v[at + 2], v[at + 3]];
    Inputs {
        ax_mps2: v[0],
        ay_mps2: v[1],
        yaw_rate_radps: v[2],
        delta_rad: four(3),
        omega_radps: four(7),
        torque_nm: four(11),
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputGuard {
    /// The last value of each channel that passed every check (start values at first).
    pub last_valid: [f64; CHANNELS],
    /// Time since each wheel speed was last valid: a longer gap allows a larger change.
    pub wheel_age_s: [f64; 4],
    /// Whether `last_valid` holds measured wheel speeds yet (no rate check before that).
    pub seeded: bool,
}

impl InputGuard {
    pub fn new(start: &Inputs) -> Self {
        InputGuard {
            last_valid: flatten(start),
            wheel_age_s: [0.0; 4],
            seeded: false,
        }
    }

    /// The inputs to use for a step of `h_s`, and which channels were held (bit k: channel
    /// k of [`flatten`]).
    pub fn condition(
        &mut self,
        raw: &Inputs,
        ranges: &[(f64, f64); CHANNELS],
        max_wheel_accel_radps2: f64,
        h_s: f64,
    ) -> (Inputs, u16) {
        let raw = flatten(raw);
        let mut used = self.last_valid;
        let mut held = 0u16;
        for k in 0..CHANNELS {
            let x = raw[k];
            let (lo, hi) = ranges[k];
            let mut valid = x.is_finite() && x >= lo && x <= hi;
            if valid && self.seeded && OMEGA.contains(&k) {
                let age_s = self.wheel_age_s[k - OMEGA.start] + h_s;
                valid = (x - self.last_valid[k]).abs() <= max_wheel_accel_radps2 * age_s;
            }
            if valid {
                used[k] = x;
                self.last_valid[k] = x;
                if OMEGA.contains(&k) {
                    self.wheel_age_s[k - OMEGA.start] = 0.0;
                }
            } else {
                held |= 1 << k;
                if OMEGA.contains(&k) {
                    self.wheel_age_s[k - OMEGA.start] += h_s;
                }
            }
        }
        // Wheel speeds are seeded once all four have been seen valid.
        self.seeded = self.seeded || self.wheel_age_s.iter().all(|&a| a == 0.0);
        (unflatten(&used), held)
    }

    pub fn write(&self, w: &mut fmi2::codec::Writer) {
        self.last_valid.iter().chain(&self.wheel_age_s).for_each(|&x| w.f64(x));
        w.u8(u8::from(self.seeded));
    }

    pub fn read(r: &mut fmi2::codec::Reader) -> Result<Self, String> {
        let mut g = InputGuard {
            last_valid: [0.0; CHANNELS],
            wheel_age_s: [0.0; 4],
            seeded: false,
        };
        for x in g.last_valid.iter_mut().chain(g.wheel_age_s.iter_mut()) {
            *x = r.f64()?;
        }
        g.seeded = match r.u8()? {
            0 => false,
            1 => true,
            b => return Err(format!("invalid input-guard flag {b}")),
        };
        Ok(g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WIDE: [(f64, f64); CHANNELS] = [(-1e3, 1e3); CHANNELS];

    fn rolling(omega: f64) -> Inputs {
        Inputs {
            omega_radps: [omega; 4],
            ..Inputs::default()
        }
    }

    #[test]
    fn flatten_round_trips() {
        let i = Inputs {
            ax_mps2: 1.0,
            ay_mps2: 2.0,
            yaw_rate_radps: 3.0,
            delta_rad: [4.0, 5.0, 6.0, 7.0],
            omega_radps: [8.0, 9.0, 10.0, 11.0],
            torque_nm: [12.0, 13.0, 14.0, 15.0],
        };
        assert_eq!(unflatten(&flatten(&i)), i);
        assert_eq!(flatten(&i), std::array::from_fn(|k| k as f64 + 1.0));
    }

    #[test]
    fn valid_inputs_pass_unchanged() {
        let mut g = InputGuard::new(&Inputs::default());
        let (used, held) = g.condition(&rolling(60.0), &WIDE, 5000.0, 1e-3);
        assert_eq!((used, held.count_ones()), (rolling(60.0), 0));
        let (used, held) = g.condition(&rolling(60.004), &WIDE, 5000.0, 1e-3);
        assert_eq!((used, held.count_ones()), (rolling(60.004), 0));
    }

    #[test]
    fn nan_and_out_of_range_are_held_and_counted() {
        let mut g = InputGuard::new(&Inputs::default());
        g.condition(&rolling(60.0), &WIDE, 5000.0, 1e-3);
        let mut bad = rolling(60.0);
        bad.ax_mps2 = f64::NAN;
        bad.ay_mps2 = 5e3;
        let (used, held) = g.condition(&bad, &WIDE, 5000.0, 1e-3);
        assert_eq!(held, 0b11, "ax and ay");
        assert_eq!((used.ax_mps2, used.ay_mps2), (0.0, 0.0));
    }

    #[test]
    fn a_wheel_speed_spike_is_held_and_recovery_follows_the_rate_limit() {
        let mut g = InputGuard::new(&Inputs::default());
        g.condition(&rolling(60.0), &WIDE, 5000.0, 1e-3);
        let mut spike = rolling(60.0);
        spike.omega_radps[2] = 600.0;
        let (used, held) = g.condition(&spike, &WIDE, 5000.0, 1e-3);
        assert_eq!((used.omega_radps[2], held), (60.0, 1 << 9));
        // A locking wheel (-4 rad/s per ms, within 5000 rad/s^2) is not a fault.
        let mut braking = rolling(60.0);
        braking.omega_radps[0] = 56.0;
        assert_eq!(g.condition(&braking, &WIDE, 5000.0, 1e-3).1, 0);
    }
}
