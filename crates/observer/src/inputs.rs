//! Sensor inputs of one step and their validation.

use std::fmt;

/// Sensor signals, held constant over one `Observer::step`. Wheel order fl, fr, rl, rr
/// (wheels 1..4 of docs/design/observer.md).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    pub ax_mps2: f64,
    pub ay_mps2: f64,
    pub yaw_rate_radps: f64,
    pub delta_rad: [f64; 4],
    pub omega_radps: [f64; 4],
    pub torque_nm: [f64; 4],
}

/// A non-finite input signal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputError {
    pub name: &'static str,
    pub value: f64,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "input {} = {} is not finite", self.name, self.value)
    }
}

impl std::error::Error for InputError {}

/// Why a step was refused. The state is untouched in every case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepError {
    Input(InputError),
    /// dt is non-finite, non-positive, or would need more than `MAX_SUBSTEPS` sub-steps.
    Step {
        dt_s: f64,
        rule: &'static str,
    },
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::Input(e) => e.fmt(f),
            StepError::Step { dt_s, rule } => write!(f, "step size dt = {dt_s} s is invalid: {rule}"),
        }
    }
}

impl std::error::Error for StepError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            StepError::Input(e) => Some(e),
            StepError::Step { .. } => None,
        }
    }
}

impl From<InputError> for StepError {
    fn from(e: InputError) -> Self {
        StepError::Input(e)
    }
}

const DELTA_NAMES: [&str; 4] = ["delta_rad[0]", "delta_rad[1]", "delta_rad[2]", "delta_rad[3]"];
const OMEGA_NAMES: [&str; 4] = ["omega_radps[0]", "omega_radps[1]", "omega_radps[2]", "omega_radps[3]"];
const TORQUE_NAMES: [&str; 4] = ["torque_nm[0]", "torque_nm[1]", "torque_nm[2]", "torque_nm[3]"];

fn finite(name: &'static str, value: f64) -> Result<(), InputError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(InputError { name, value })
    }
}

impl Inputs {
    /// Every signal must be finite; the first offender is named.
    pub fn validate(&self) -> Result<(), InputError> {
        finite("ax_mps2", self.ax_mps2)?;
        finite("ay_mps2", self.ay_mps2)?;
        finite("yaw_rate_radps", self.yaw_rate_radps)?;
        for i in 0..4 {
            finite(DELTA_NAMES[i], self.delta_rad[i])?;
            finite(OMEGA_NAMES[i], self.omega_radps[i])?;
            finite(TORQUE_NAMES[i], self.torque_nm[i])?;
        }
        Ok(())
    }
}
