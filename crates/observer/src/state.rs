//! Everything that evolves in the observer, and its versioned byte encoding.
//!
//! Layout (all little endian): magic `VFOS`, version u16, payload length u32, then the
//! payload: `seeded` as one byte (0 or 1) followed by every f64 as `to_le_bytes` in the
//! fixed order of `State::for_each_f64`. Bit-exact round trip; anything else is a `DecodeError`.

use std::fmt;

use crate::bounds::hold::HeldBounds;
use crate::conditioning::InputConditioning;
use crate::consider::{CrossCov, ProcessColumn};
use crate::extended::AxOffset;
use crate::filters::{FirstOrderLowPass, SecondOrderLowPass};
use crate::force_observer::WheelObserverState;
use crate::inputs::Inputs;
use crate::slip_slope::SlipSlope;

/// The fast |a| below the slow one by this fraction: the acceleration is dropping faster
/// than the force filters follow, and `mu_informed` is withdrawn (`bounds::hold`).
pub const ACCEL_DROP_FRACTION: f64 = 0.1;
/// The present |a| below the slow one by this fraction: the same, seen a few milliseconds
/// earlier (the bench's road change takes 50 ms, and 0.1 of |a| is 10 ms of it). Above the
/// 3 % peak noise of the paper's 5.5; a noise spike that crosses it only lowers the band's
/// lower end for that sample.
pub const ACCEL_PRESENT_DROP_FRACTION: f64 = 0.05;

/// The complete observer state, in four groups: the filter's estimate, the channels its
/// measurements pass through, the saturation bounds as held, and the wheels. Fields are
/// crate-private so a `State` can only come from an observer or from `from_bytes`, which
/// both keep it finite.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct State {
    /// false until the first step seeded the estimates from the measurements
    pub(crate) seeded: bool,
    pub(crate) filter: Filter,
    pub(crate) channels: Channels,
    pub(crate) bounds: HeldBounds,
    pub(crate) wheels: Wheels,
    /// the inputs of the last step, so `estimate()` can evaluate the model
    pub(crate) last_inputs: Inputs,
    /// the input low-pass filters (`conditioning.rs`)
    pub(crate) conditioning: InputConditioning,
}

/// The estimate with its covariance, and what the filter keeps about its own trust in it.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Filter {
    pub(crate) vx_mps: f64,
    pub(crate) vy_mps: f64,
    pub(crate) mu: f64,
    /// estimated constant offset of the lateral accelerometer, m/s^2 (extended mode with
    /// `ekf_ay_bias_init_std_mps2 > 0`; stays 0 otherwise)
    pub(crate) ay_bias_mps2: f64,
    /// estimated factor on the cornering stiffness (extended mode with
    /// `ekf_cy_factor_init_std > 0`; stays 1 otherwise)
    pub(crate) cy_factor: f64,
    /// EKF covariance of (vx, vy, mu, ay offset, Cy factor); extended mode only, unused in
    /// paper mode
    pub(crate) cov: [[f64; 5]; 5],
    /// cov(x, p) of the EKF's states with the considered car parameters (`consider.rs`);
    /// zero while nothing is considered
    pub(crate) cross_cov: CrossCov,
    /// cov(x, e) with the considered lateral acceleration the accelerometer does not feel
    /// (`extended::ekf::Ekf::predict_process`); zero while it is not declared
    pub(crate) cross_process: ProcessColumn,
    /// the longitudinal accelerometer's offset with its doubt (`extended::ax_offset`)
    pub(crate) ax_offset: AxOffset,
    /// low-passed rate of mu_hat, 1/s: a band term while mu_hat is still moving
    pub(crate) mu_rate_filter: FirstOrderLowPass,
    /// low-passed front/rear axle innovations of the extended mode (consistency monitor)
    pub(crate) innovation_filter: [FirstOrderLowPass; 2],
    /// the axle innovations' worst normalized square over what the declared uncertainties
    /// explain, of the last extended step (> 1: the data contradict the model at mu_hat)
    pub(crate) inconsistency: f64,
    /// the gap between the wheels' vx measurement and vx_est, low-passed: what the slip of
    /// a wheel is known to against the free-rolling ones (`vx::drift_vx_doubt`)
    pub(crate) vx_wheel_gap_filter: FirstOrderLowPass,
    /// how far vx_est may be off for the wheels' slip (`vx::drift_vx_doubt`)
    pub(crate) vx_doubt_mps: f64,
}

/// The measured channels and the model's counterparts, each through the same low-pass so
/// that an innovation or a force ratio compares equal lags (`extended/mod.rs`, `saturation.rs`).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Channels {
    /// yaw rate; its `dy` is the filtered yaw acceleration
    pub(crate) yaw: SecondOrderLowPass,
    /// m ay - sum sin d (T - B omega)/Reff (static part of the measured M1)
    pub(crate) lateral: SecondOrderLowPass,
    /// sum sin d omega; its `dy` gives the wheel-inertia part of M1
    pub(crate) lateral_speed: SecondOrderLowPass,
    /// sum (x sin d - y cos d) (T - B omega)/Reff (static Fx part of the yaw moment)
    pub(crate) fx_moment: SecondOrderLowPass,
    /// sum (x sin d - y cos d) omega; its `dy` gives the wheel-inertia part
    pub(crate) moment_speed: SecondOrderLowPass,
    /// |a| = sqrt(ax^2 + ay^2), behind mu >= |a|/g
    pub(crate) accel: FirstOrderLowPass,
    /// |a| through a fast low-pass: after a road change the slow one lags the falling
    /// acceleration, and the bound mu >= |a|/g then exceeds the new road's mu for 0.2 s
    pub(crate) accel_fast: FirstOrderLowPass,
    /// the force observer's Fx per wheel through the filter of the measured M1/M2, so the
    /// combined-slip error (`lateral::combined_slip_error_n`) sees the same lag and not
    /// the sliding-mode estimate's noise
    pub(crate) fx: [SecondOrderLowPass; 4],
    /// m (ax + drag), the body's longitudinal force in the observer's mass, through the
    /// filter of the wheels' Fx (`bounds::wheels::LongitudinalEvidence::body_fx_n`)
    pub(crate) body_fx: SecondOrderLowPass,
    /// each wheel's linear-tire Fx, C_kappa Fz kappa at the estimated slip, through the
    /// filter of the measured Fx (`bounds::wheels`)
    pub(crate) long_linear: [SecondOrderLowPass; 4],
    /// the model's (M1, M2) at the estimate through the same filter, so an extended-mode
    /// innovation compares equal lags (`lagged::lagged_model`)
    pub(crate) model: [SecondOrderLowPass; 2],
    /// the mu the lagged model was last evaluated at (0: none yet, `extended::step`)
    pub(crate) model_mu: f64,
    /// the linear-tire (M1, M2) at the estimate through the filter of the measured channels
    /// (`saturation.rs`)
    pub(crate) linear: [SecondOrderLowPass; 2],
}

impl Channels {
    /// |a| falling faster than its slow filter follows: the forces are changing (a road
    /// change, a slide) faster than the filtered channels show.
    pub(crate) fn accel_falling(&self) -> bool {
        self.accel_fast.y < (1.0 - ACCEL_DROP_FRACTION) * self.accel.y
    }

    /// The same, or the present |a| (`accel_now_mps2`, unfiltered) already below the slow
    /// filter by `ACCEL_PRESENT_DROP_FRACTION`: seen a few milliseconds earlier.
    pub(crate) fn accel_falling_at(&self, accel_now_mps2: f64) -> bool {
        self.accel_falling() || accel_now_mps2 < (1.0 - ACCEL_PRESENT_DROP_FRACTION) * self.accel.y
    }

    /// |a| behind the physical bound mu >= |a|/g, m/s^2: the slow filter's, or with car
    /// parameters considered the lower of the slow and the fast one (honest right after a
    /// road change, where the slow one still holds the old road's acceleration).
    pub(crate) fn accel_bound_mps2(&self, considered: bool) -> f64 {
        if considered {
            self.accel.y.min(self.accel_fast.y)
        } else {
            self.accel.y
        }
    }

    /// The filtered Fx of the four wheels, N.
    pub(crate) fn filtered_fx_n(&self) -> [f64; 4] {
        self.fx.map(|f| f.y)
    }
}

/// Each wheel's force observer and the slip stiffness its ramps showed.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Wheels {
    pub(crate) observers: [WheelObserverState; 4],
    /// each wheel's last brake or drive ramp and the slip stiffness it showed
    /// (`slip_slope.rs`)
    pub(crate) slip_slopes: [SlipSlope; 4],
}

const MAGIC: [u8; 4] = *b"VFOS";
// The layout's version: raised whenever `for_each_f64` visits other fields, so that a state
// of another layout is refused rather than misread (what each version added: git log).
const VERSION: u16 = 17;
const HEADER_LEN: usize = 4 + 2 + 4;

/// The payload's length: the seeded flag and every f64 `for_each_f64` visits, so that the
/// layout has one definition.
fn payload_len() -> usize {
    let mut n = 0;
    State::default().for_each_f64(|_| n += 1);
    1 + 8 * n
}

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
    /// Visits every f64 of the state in the one fixed order of the encoding, so writing and
    /// reading cannot disagree.
    fn for_each_f64(&mut self, mut f: impl FnMut(&mut f64)) {
        f(&mut self.filter.vx_mps);
        f(&mut self.filter.vy_mps);
        f(&mut self.filter.mu);
        for row in &mut self.filter.cov {
            for v in row {
                f(v);
            }
        }
        for w in &mut self.wheels.observers {
            f(&mut w.omega_hat_radps);
            f(&mut w.z_radps2);
        }
        for filt in [
            &mut self.channels.yaw,
            &mut self.channels.lateral,
            &mut self.channels.lateral_speed,
            &mut self.channels.fx_moment,
            &mut self.channels.moment_speed,
        ] {
            f(&mut filt.y);
            f(&mut filt.dy);
        }
        f(&mut self.channels.accel.y);
        f(&mut self.filter.mu_rate_filter.y);
        for filt in &mut self.filter.innovation_filter {
            f(&mut filt.y);
        }
        let i = &mut self.last_inputs;
        f(&mut i.ax_mps2);
        f(&mut i.ay_mps2);
        f(&mut i.yaw_rate_radps);
        for k in 0..4 {
            f(&mut i.delta_rad[k]);
            f(&mut i.omega_radps[k]);
            f(&mut i.torque_nm[k]);
        }
        f(&mut self.filter.ay_bias_mps2);
        for filt in self.channels.fx.iter_mut().chain(self.channels.model.iter_mut()) {
            f(&mut filt.y);
            f(&mut filt.dy);
        }
        f(&mut self.filter.cy_factor);
        for row in &mut self.filter.cross_cov {
            for v in row {
                f(v);
            }
        }
        for filt in &mut self.channels.linear {
            f(&mut filt.y);
            f(&mut filt.dy);
        }
        f(&mut self.channels.accel_fast.y);
        f(&mut self.bounds.lateral.lower);
        f(&mut self.bounds.lateral.upper);
        f(&mut self.bounds.lateral.informed_upper);
        f(&mut self.filter.inconsistency);
        f(&mut self.channels.model_mu);
        for filt in &mut self.channels.long_linear {
            f(&mut filt.y);
            f(&mut filt.dy);
        }
        f(&mut self.bounds.longitudinal.lower);
        f(&mut self.bounds.longitudinal.upper);
        f(&mut self.bounds.longitudinal.informed_upper);
        f(&mut self.bounds.wheels_mu_nominal);
        for mu in &mut self.bounds.wheel_mu {
            f(mu);
        }
        f(&mut self.channels.body_fx.y);
        f(&mut self.channels.body_fx.dy);
        f(&mut self.bounds.mass_ratio_filter.y);
        f(&mut self.bounds.wheels_width_now);
        f(&mut self.filter.vx_wheel_gap_filter.y);
        f(&mut self.filter.vx_doubt_mps);
        let b = &mut self.filter.ax_offset;
        f(&mut b.vx_mps);
        f(&mut b.offset_mps2);
        for row in &mut b.cov {
            for v in row {
                f(v);
            }
        }
        f(&mut b.unmeasured_s);
        for side in &mut self.bounds.sides {
            f(&mut side.held.lower);
            f(&mut side.held.upper);
            f(&mut side.held.informed_upper);
            f(&mut side.mu_nominal);
        }
        for slope in &mut self.wheels.slip_slopes {
            f(&mut slope.linear_relaxed.y);
            f(&mut slope.anchor_fx_n);
            f(&mut slope.anchor_linear_n);
            f(&mut slope.free_s);
            f(&mut slope.anchored);
            f(&mut slope.samples);
            f(&mut slope.factor);
            f(&mut slope.end_use);
        }
        let c = &mut self.conditioning;
        for filt in [&mut c.ax, &mut c.ay, &mut c.yaw_rate] {
            f(&mut filt.y);
            f(&mut filt.dy);
        }
        for v in &mut self.filter.cross_process {
            f(v);
        }
    }

    /// Versioned encoding; `from_bytes(&s.to_bytes()) == Ok(s)` bit for bit.
    pub fn to_bytes(&self) -> Vec<u8> {
        let payload_len = payload_len();
        let mut out = Vec::with_capacity(HEADER_LEN + payload_len);
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&(payload_len as u32).to_le_bytes());
        out.push(u8::from(self.seeded));
        let mut copy = *self;
        copy.for_each_f64(|v| out.extend_from_slice(&v.to_le_bytes()));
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
        let payload_len = payload_len();
        if declared != payload_len {
            return Err(DecodeError::BadLength {
                expected: payload_len,
                found: declared,
            });
        }
        if payload.len() < payload_len {
            return Err(DecodeError::Truncated { len: bytes.len() });
        }
        if payload.len() > payload_len {
            return Err(DecodeError::BadLength {
                expected: payload_len,
                found: payload.len(),
            });
        }
        let seeded = match payload[0] {
            0 => false,
            1 => true,
            _ => return Err(DecodeError::InvalidValue { index: 0 }),
        };
        let mut st = State {
            seeded,
            ..State::default()
        };
        let mut chunks = payload[1..].chunks_exact(8);
        let mut index = 0;
        let mut bad = None;
        st.for_each_f64(|v| {
            index += 1;
            let mut b = [0u8; 8];
            if let Some(chunk) = chunks.next() {
                b.copy_from_slice(chunk);
            }
            *v = f64::from_le_bytes(b);
            if !v.is_finite() && bad.is_none() {
                bad = Some(index);
            }
        });
        if let Some(index) = bad {
            return Err(DecodeError::InvalidValue { index });
        }
        // finite is not enough for the estimator: a non-positive mu or a negative variance
        // would turn into NaN a few steps later
        let invalid = |st: &mut State, field: *const f64| {
            Err(DecodeError::InvalidValue {
                index: st.position_of(field),
            })
        };
        if st.filter.mu <= 0.0 {
            let field: *const f64 = &st.filter.mu;
            return invalid(&mut st, field);
        }
        for i in 0..5 {
            if st.filter.cov[i][i] < 0.0 {
                let field: *const f64 = &st.filter.cov[i][i];
                return invalid(&mut st, field);
            }
        }
        if st.filter.cy_factor <= 0.0 {
            let field: *const f64 = &st.filter.cy_factor;
            return invalid(&mut st, field);
        }
        Ok(st)
    }

    /// The 1-based position of `field` in the order of `for_each_f64`: what a decode error
    /// names.
    fn position_of(&mut self, field: *const f64) -> usize {
        let (mut index, mut found) = (0, 0);
        self.for_each_f64(|v| {
            index += 1;
            if std::ptr::eq(v, field) {
                found = index;
            }
        });
        found
    }

    /// EKF covariance of (vx, vy, mu) (extended mode; the seed value in paper mode).
    pub fn covariance(&self) -> [[f64; 3]; 3] {
        let c = &self.filter.cov;
        [
            [c[0][0], c[0][1], c[0][2]],
            [c[1][0], c[1][1], c[1][2]],
            [c[2][0], c[2][1], c[2][2]],
        ]
    }

    /// Estimated offset of the lateral accelerometer, m/s^2 (0 unless the EKF estimates it).
    pub fn ay_bias_mps2(&self) -> f64 {
        self.filter.ay_bias_mps2
    }

    /// The estimated factor on the cornering stiffness (1 unless the EKF estimates it).
    pub fn cy_factor(&self) -> f64 {
        self.filter.cy_factor
    }

    /// Whether the first step has seeded the estimates yet.
    pub fn is_seeded(&self) -> bool {
        self.seeded
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::consider::{N_PARAMS, N_STATES};

    #[test]
    fn the_payload_holds_every_field_once() {
        let mut n = 0;
        State::default().for_each_f64(|_| n += 1);
        assert_eq!(State::default().to_bytes().len(), HEADER_LEN + 1 + 8 * n);
        // the fields of every version up to this one (17): a layout change shows here too
        assert_eq!(n, 164 + N_STATES * N_PARAMS + N_STATES);
    }

    #[test]
    fn a_decode_error_names_the_field_by_its_place() {
        let mut st = State::default();
        st.filter.mu = -1.0;
        st.filter.cy_factor = 1.0;
        assert_eq!(
            State::from_bytes(&st.to_bytes()),
            Err(DecodeError::InvalidValue { index: 3 })
        );
        st.filter.mu = 0.5;
        st.filter.cov[1][1] = -1.0;
        assert_eq!(
            State::from_bytes(&st.to_bytes()),
            Err(DecodeError::InvalidValue { index: 4 + 6 })
        );
    }

    #[test]
    fn every_field_round_trips() {
        let mut st = State {
            seeded: true,
            ..State::default()
        };
        let mut k = 0.0;
        st.for_each_f64(|v| {
            k += 1.0;
            *v = k * 1.000_000_1;
        });
        assert_eq!(State::from_bytes(&st.to_bytes()), Ok(st));
        // the decode error names the Cy factor by its place in that order
        let target: *const f64 = &st.filter.cy_factor;
        let index = st.position_of(target);
        assert_eq!(st.filter.cy_factor, index as f64 * 1.000_000_1);
    }
}
