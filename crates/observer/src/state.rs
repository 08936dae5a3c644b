//! Everything that evolves in the observer, and its versioned byte encoding.
//!
//! Layout (all little endian): magic `VFOS`, version u16, payload length u32, then the
//! payload: `seeded` as one byte (0 or 1) followed by every f64 as `to_le_bytes` in the
//! fixed order of `State::fields`. Bit-exact round trip; anything else is a `DecodeError`.

use std::fmt;

use crate::filters::{FirstOrderLowPass, SecondOrderLowPass};
use crate::force_observer::WheelObserverState;
use crate::inputs::Inputs;

/// The complete observer state. Fields are crate-private so a `State` can only come from an
/// observer or from `from_bytes`, which both keep it finite.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct State {
    /// false until the first step seeded the estimates from the measurements
    pub(crate) seeded: bool,
    pub(crate) vx_mps: f64,
    pub(crate) vy_mps: f64,
    pub(crate) mu: f64,
    /// EKF covariance of (vx, vy, mu); extended mode only, kept (unused) in paper mode
    pub(crate) cov: [[f64; 3]; 3],
    pub(crate) wheels: [WheelObserverState; 4],
    /// yaw rate; its `dy` is the filtered yaw acceleration
    pub(crate) yaw_filter: SecondOrderLowPass,
    /// m ay - sum Fx sin d (measured M1)
    pub(crate) lateral_filter: SecondOrderLowPass,
    /// sum (x sin d - y cos d) Fx (the Fx part of the yaw moment)
    pub(crate) fx_moment_filter: SecondOrderLowPass,
    /// |a| = sqrt(ax^2 + ay^2), behind mu >= |a|/g
    pub(crate) accel_filter: FirstOrderLowPass,
    /// the inputs of the last step, so `estimate()` can evaluate the model
    pub(crate) last_inputs: Inputs,
}

const MAGIC: [u8; 4] = *b"VFOS";
const VERSION: u16 = 1;
const HEADER_LEN: usize = 4 + 2 + 4;
const N_F64: usize = 3 + 9 + 8 + 6 + 1 + 15;
const PAYLOAD_LEN: usize = 1 + 8 * N_F64;

/// Why bytes are not a `State`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DecodeError {
    /// fewer bytes than the header or than the payload length requires
    Truncated {
        len: usize,
    },
    BadMagic,
    UnsupportedVersion {
        version: u16,
    },
    /// the header's or the buffer's payload length is not this version's
    BadLength {
        expected: usize,
        found: usize,
    },
    /// a field that must be finite (or a 0/1 flag) holds something else
    InvalidValue {
        index: usize,
    },
}

impl fmt::Display for DecodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DecodeError::Truncated { len } => write!(f, "observer state truncated: {len} bytes"),
            DecodeError::BadMagic => write!(f, "not an observer state (bad magic)"),
            DecodeError::UnsupportedVersion { version } => {
                write!(f, "observer state version {version} is not supported (want {VERSION})")
            }
            DecodeError::BadLength { expected, found } => {
                write!(f, "observer state payload is {found} bytes, expected {expected}")
            }
            DecodeError::InvalidValue { index } => {
                write!(f, "observer state field {index} holds an invalid value")
            }
        }
    }
}

impl std::error::Error for DecodeError {}

impl State {
    fn fields(&self) -> [f64; N_F64] {
        let c = &self.cov;
        let w = &self.wheels;
        let i = &self.last_inputs;
        [
            self.vx_mps,
            self.vy_mps,
            self.mu,
            c[0][0],
            c[0][1],
            c[0][2],
            c[1][0],
            c[1][1],
            c[1][2],
            c[2][0],
            c[2][1],
            c[2][2],
            w[0].omega_hat_radps,
            w[0].z_radps2,
            w[1].omega_hat_radps,
            w[1].z_radps2,
            w[2].omega_hat_radps,
            w[2].z_radps2,
            w[3].omega_hat_radps,
            w[3].z_radps2,
            self.yaw_filter.y,
            self.yaw_filter.dy,
            self.lateral_filter.y,
            self.lateral_filter.dy,
            self.fx_moment_filter.y,
            self.fx_moment_filter.dy,
            self.accel_filter.y,
            i.ax_mps2,
            i.ay_mps2,
            i.yaw_rate_radps,
            i.delta_rad[0],
            i.delta_rad[1],
            i.delta_rad[2],
            i.delta_rad[3],
            i.omega_radps[0],
            i.omega_radps[1],
            i.omega_radps[2],
            i.omega_radps[3],
            i.torque_nm[0],
            i.torque_nm[1],
            i.torque_nm[2],
            i.torque_nm[3],
        ]
    }

    fn from_fields(seeded: bool, f: &[f64; N_F64]) -> State {
        let wheel = |k: usize| WheelObserverState {
            omega_hat_radps: f[12 + 2 * k],
            z_radps2: f[13 + 2 * k],
        };
        State {
            seeded,
            vx_mps: f[0],
            vy_mps: f[1],
            mu: f[2],
            cov: [[f[3], f[4], f[5]], [f[6], f[7], f[8]], [f[9], f[10], f[11]]],
            wheels: [wheel(0), wheel(1), wheel(2), wheel(3)],
            yaw_filter: SecondOrderLowPass { y: f[20], dy: f[21] },
            lateral_filter: SecondOrderLowPass { y: f[22], dy: f[23] },
            fx_moment_filter: SecondOrderLowPass { y: f[24], dy: f[25] },
            accel_filter: FirstOrderLowPass { y: f[26] },
            last_inputs: Inputs {
                ax_mps2: f[27],
                ay_mps2: f[28],
                yaw_rate_radps: f[29],
                delta_rad: [f[30], f[31], f[32], f[33]],
                omega_radps: [f[34], f[35], f[36], f[37]],
                torque_nm: [f[38], f[39], f[40], f[41]],
            },
        }
    }

    /// Versioned encoding; `from_bytes(&s.to_bytes()) == Ok(s)` bit for bit.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(HEADER_LEN + PAYLOAD_LEN);
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&(PAYLOAD_LEN as u32).to_le_bytes());
        out.push(u8::from(self.seeded));
        for v in self.fields() {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out
    }

    /// Decodes `to_bytes` output. Never panics; foreign, truncated or overlong bytes and
    /// non-finite values are errors.
    pub fn from_bytes(bytes: &[u8]) -> Result<State, DecodeError> {
        if bytes.len() < HEADER_LEN {
            return Err(DecodeError::Truncated { len: bytes.len() });
        }
        let (header, payload) = bytes.split_at(HEADER_LEN);
        if header[0..4] != MAGIC {
            return Err(DecodeError::BadMagic);
        }
        let version = u16::from_le_bytes([header[4], header[5]]);
        if version != VERSION {
            return Err(DecodeError::UnsupportedVersion { version });
        }
        let declared = u32::from_le_bytes([header[6], header[7], header[8], header[9]]) as usize;
        if declared != PAYLOAD_LEN {
            return Err(DecodeError::BadLength {
                expected: PAYLOAD_LEN,
                found: declared,
            });
        }
        if payload.len() < PAYLOAD_LEN {
            return Err(DecodeError::Truncated { len: bytes.len() });
        }
        if payload.len() > PAYLOAD_LEN {
            return Err(DecodeError::BadLength {
                expected: PAYLOAD_LEN,
                found: payload.len(),
            });
        }
        let seeded = match payload[0] {
            0 => false,
            1 => true,
            _ => return Err(DecodeError::InvalidValue { index: 0 }),
        };
        let mut f = [0.0; N_F64];
        for (k, chunk) in payload[1..].chunks_exact(8).enumerate() {
            let mut b = [0u8; 8];
            b.copy_from_slice(chunk);
            let v = f64::from_le_bytes(b);
            if !v.is_finite() {
                return Err(DecodeError::InvalidValue { index: k + 1 });
            }
            f[k] = v;
        }
        Ok(State::from_fields(seeded, &f))
    }

    /// Whether the first step has seeded the estimates yet.
    pub fn is_seeded(&self) -> bool {
        self.seeded
    }
}
