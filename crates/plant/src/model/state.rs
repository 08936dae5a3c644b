//! The plant's complete evolving state and its byte encoding (for FMU get/set state and
//! serialization).
//!
//! Encoding: magic `b"VPLT"`, format version (u32 LE), payload length in bytes (u32 LE),
//! then every f64 as its IEEE-754 bits in little endian and every u64 in little endian, in
//! the fixed order of [`PlantState::FIELDS_F64`] then the four RNG words. Decoding checks
//! all three header fields and the exact length and never panics; values round-trip bit
//! for bit, so a restored plant continues bit-identically.

use super::io::PlantInputs;
use super::sensors::SensorState;
use std::error::Error;
use std::fmt;

/// The last sensor sample (noise included), held until the next `step()`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SensorSample {
    pub ax_mps2: f64,
    pub ay_mps2: f64,
    pub yaw_rate_radps: f64,
    pub omega_radps: [f64; 4],
    pub delta_rad: [f64; 4],
    pub torque_nm: [f64; 4],
}

/// Everything that evolves: integrator states, driver integrator, held inputs, noise
/// generator and the current noisy sensor sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantState {
    /// Simulated time since construction or reset.
    pub time_s: f64,
    /// Body-frame velocity of the CG.
    pub vx_mps: f64,
    pub vy_mps: f64,
    pub yaw_rate_radps: f64,
    /// Wheel spin speeds.
    pub omega_radps: [f64; 4],
    /// Relaxed slip ratios (first-order lag of the kinematic slip, length sigma_x).
    pub kappa: [f64; 4],
    /// Tangent of the relaxed slip angles (lag length sigma_y).
    pub tan_alpha: [f64; 4],
    /// Integral of the driver's speed error.
    pub driver_integral_m: f64,
    /// The cycling anti-lock controller's brake pressure per wheel, as a fraction of the
    /// command (1: none released; `powertrain::cycled_pressure`).
    pub abs_pressure: [f64; 4],
    /// The PI anti-lock controller's integral torque per wheel (`powertrain::pi_integral`).
    pub abs_integral_nm: [f64; 4],
    /// Body accelerations (ax, ay) that set the load transfer when it lags
    /// (`load_transfer_time_constant_s > 0`); unused, and kept at 0, when it is quasi-static.
    pub load_transfer_accel_mps2: [f64; 2],
    /// Inputs of the last step (or the initial ones): the outputs are evaluated with them.
    pub inputs: PlantInputs,
    /// xoshiro256** state of the sensor noise.
    pub rng: [u64; 4],
    /// The sensor values reported until the next step.
    pub sensor: SensorSample,
    /// The sensor model's filters, tone wheels and bus frames.
    pub sensors: SensorState,
}

/// Why bytes could not be decoded into a [`PlantState`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DecodeError {
    /// Shorter than the 12-byte header.
    TooShort { len: usize },
    /// The magic is not `VPLT`.
    BadMagic,
    /// A format version this code does not read.
    UnsupportedVersion { version: u32 },
    /// The header's length or the buffer's length is not the expected one.
    BadLength { expected: usize, found: usize },
}

impl fmt::Display for DecodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DecodeError::TooShort { len } => {
                write!(f, "plant state: {len} bytes is shorter than the header")
            }
            DecodeError::BadMagic => write!(f, "plant state: bad magic (not a VPLT state)"),
            DecodeError::UnsupportedVersion { version } => {
                write!(f, "plant state: unsupported format version {version}")
            }
            DecodeError::BadLength { expected, found } => {
                write!(f, "plant state: expected {expected} bytes, found {found}")
            }
        }
    }
}

impl Error for DecodeError {}

const MAGIC: [u8; 4] = *b"VPLT";
const VERSION: u32 = 6;
const HEADER: usize = 12;
/// Where the sensor model's values start.
const SENSORS_AT: usize = 1 + 3 + 4 + 4 + 4 + 1 + 4 + 4 + 2 + 8 + 3 + 4 + 4 + 4;
const N_F64: usize = SENSORS_AT + SensorState::FIELDS_F64;
/// The two generators' words.
const N_U64: usize = 8;
const PAYLOAD: usize = N_F64 * 8 + N_U64 * 8;

impl PlantState {
    /// Number of f64 values in the encoding.
    pub const FIELDS_F64: usize = N_F64;

    fn floats(&self) -> [f64; N_F64] {
        let mut v = [0.0; N_F64];
        let mut i = 0;
        let mut push = |x: f64| {
            v[i] = x;
            i += 1;
        };
        push(self.time_s);
        push(self.vx_mps);
        push(self.vy_mps);
        push(self.yaw_rate_radps);
        self.omega_radps.iter().for_each(|&x| push(x));
        self.kappa.iter().for_each(|&x| push(x));
        self.tan_alpha.iter().for_each(|&x| push(x));
        push(self.driver_integral_m);
        self.abs_pressure.iter().for_each(|&x| push(x));
        self.abs_integral_nm.iter().for_each(|&x| push(x));
        self.load_transfer_accel_mps2.iter().for_each(|&x| push(x));
        push(self.inputs.steering_wheel_angle_rad);
        push(self.inputs.mu_road);
        push(self.inputs.mu_road_left);
        push(self.inputs.mu_road_right);
        push(self.inputs.speed_setpoint_mps);
        push(self.inputs.brake_torque_command_nm);
        push(self.inputs.road_bank_rad);
        push(self.inputs.road_grade_rad);
        push(self.sensor.ax_mps2);
        push(self.sensor.ay_mps2);
        push(self.sensor.yaw_rate_radps);
        self.sensor.omega_radps.iter().for_each(|&x| push(x));
        self.sensor.delta_rad.iter().for_each(|&x| push(x));
        self.sensor.torque_nm.iter().for_each(|&x| push(x));
        self.sensors.write(&mut push);
        v
    }

    /// Encodes the state (header + bit-exact little-endian payload).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut b = Vec::with_capacity(HEADER + PAYLOAD);
        b.extend_from_slice(&MAGIC);
        b.extend_from_slice(&VERSION.to_le_bytes());
        b.extend_from_slice(&(PAYLOAD as u32).to_le_bytes());
        for x in self.floats() {
            b.extend_from_slice(&x.to_bits().to_le_bytes());
        }
        for w in self.rng.iter().chain(&self.sensors.rng) {
            b.extend_from_slice(&w.to_le_bytes());
        }
        b
    }

    /// Decodes bytes written by [`PlantState::to_bytes`]; never panics.
    pub fn from_bytes(b: &[u8]) -> Result<PlantState, DecodeError> {
        if b.len() < HEADER {
            return Err(DecodeError::TooShort { len: b.len() });
        }
        if b[0..4] != MAGIC {
            return Err(DecodeError::BadMagic);
        }
        let word = |at: usize| u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]]);
        let version = word(4);
        if version != VERSION {
            return Err(DecodeError::UnsupportedVersion { version });
        }
        let declared = word(8) as usize;
        if declared != PAYLOAD {
            return Err(DecodeError::BadLength {
                expected: PAYLOAD,
                found: declared,
            });
        }
        if b.len() != HEADER + PAYLOAD {
            return Err(DecodeError::BadLength {
                expected: HEADER + PAYLOAD,
                found: b.len(),
            });
        }
        let u64_at = |k: usize| {
            let at = HEADER + 8 * k;
            let mut w = [0u8; 8];
            w.copy_from_slice(&b[at..at + 8]);
            u64::from_le_bytes(w)
        };
        let f = |k: usize| f64::from_bits(u64_at(k));
        let four = |k: usize| [f(k), f(k + 1), f(k + 2), f(k + 3)];
        let words = |k: usize| [u64_at(k), u64_at(k + 1), u64_at(k + 2), u64_at(k + 3)];
        Ok(PlantState {
            time_s: f(0),
            vx_mps: f(1),
            vy_mps: f(2),
            yaw_rate_radps: f(3),
            omega_radps: four(4),
            kappa: four(8),
            tan_alpha: four(12),
            driver_integral_m: f(16),
            abs_pressure: four(17),
            abs_integral_nm: four(21),
            load_transfer_accel_mps2: [f(25), f(26)],
            inputs: PlantInputs {
                steering_wheel_angle_rad: f(27),
                mu_road: f(28),
                mu_road_left: f(29),
                mu_road_right: f(30),
                speed_setpoint_mps: f(31),
                brake_torque_command_nm: f(32),
                road_bank_rad: f(33),
                road_grade_rad: f(34),
            },
            sensor: SensorSample {
                ax_mps2: f(35),
                ay_mps2: f(36),
                yaw_rate_radps: f(37),
                omega_radps: four(38),
                delta_rad: four(42),
                torque_nm: four(46),
            },
            rng: words(N_F64),
            sensors: SensorState::read(&f, SENSORS_AT, words(N_F64 + 4)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> PlantState {
        // Distinct, awkward values in every slot so a swapped field would show.
        let mut k = 0.0;
        let mut next = || {
            k += 1.0;
            k * 1.000_000_1 + 1e-300
        };
        PlantState {
            time_s: next(),
            vx_mps: next(),
            vy_mps: -next(),
            yaw_rate_radps: next(),
            omega_radps: [next(), next(), next(), next()],
            kappa: [next(), -0.0, next(), next()],
            tan_alpha: [next(), next(), f64::MIN_POSITIVE, next()],
            driver_integral_m: next(),
            abs_pressure: [next(), next(), next(), next()],
            abs_integral_nm: [next(), -next(), next(), next()],
            load_transfer_accel_mps2: [-next(), next()],
            inputs: PlantInputs {
                steering_wheel_angle_rad: next(),
                mu_road: next(),
                mu_road_left: next(),
                mu_road_right: -next(),
                speed_setpoint_mps: next(),
                brake_torque_command_nm: next(),
                road_bank_rad: next(),
                road_grade_rad: -next(),
            },
            rng: [1, u64::MAX, 3, 0x0123_4567_89AB_CDEF],
            sensor: SensorSample {
                ax_mps2: next(),
                ay_mps2: next(),
                yaw_rate_radps: next(),
                omega_radps: [next(), next(), next(), next()],
                delta_rad: [next(), next(), next(), next()],
                torque_nm: [next(), next(), next(), next()],
            },
            sensors: {
                // every slot distinct, through the encoding's own order
                let mut v = Vec::new();
                let truth = super::super::sensors::Truth::at_rest(9.81, 1.0);
                let (s, _) = SensorState::new(&Default::default(), &truth, 1);
                s.write(&mut |_| v.push(next()));
                SensorState::read(&|k| v[k], 0, [5, 6, 7, 8])
            },
        }
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let s = sample();
        let b = s.to_bytes();
        assert_eq!(b.len(), HEADER + PAYLOAD);
        let t = PlantState::from_bytes(&b).unwrap();
        assert_eq!(t.to_bytes(), b);
        assert_eq!(t, s);
        assert!(t.kappa[1].is_sign_negative());
    }

    #[test]
    fn header_errors_are_reported() {
        let b = sample().to_bytes();
        assert_eq!(PlantState::from_bytes(&b[..5]), Err(DecodeError::TooShort { len: 5 }));
        let mut m = b.clone();
        m[0] = b'X';
        assert_eq!(PlantState::from_bytes(&m), Err(DecodeError::BadMagic));
        let mut v = b.clone();
        v[4] = 9;
        assert_eq!(
            PlantState::from_bytes(&v),
            Err(DecodeError::UnsupportedVersion { version: 9 })
        );
        let mut l = b.clone();
        l[8] = l[8].wrapping_add(1);
        assert!(matches!(PlantState::from_bytes(&l), Err(DecodeError::BadLength { .. })));
        assert!(matches!(
            PlantState::from_bytes(&b[..b.len() - 1]),
            Err(DecodeError::BadLength { .. })
        ));
        let mut long = b.clone();
        long.push(0);
        assert!(matches!(
            PlantState::from_bytes(&long),
            Err(DecodeError::BadLength { .. })
        ));
    }

    #[test]
    fn garbage_never_panics() {
        // Every prefix of a valid encoding, and a pseudo-random byte soup.
        let b = sample().to_bytes();
        for n in 0..b.len() {
            assert!(PlantState::from_bytes(&b[..n]).is_err());
        }
        let mut x = 0x1234_5678u32;
        let soup: Vec<u8> = (0..4096)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 17;
                x ^= x << 5;
                x as u8
            })
            .collect();
        for n in (0..soup.len()).step_by(7) {
            let _ = PlantState::from_bytes(&soup[..n]);
        }
    }
}
