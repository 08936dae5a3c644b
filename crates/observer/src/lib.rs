//! Vehicle velocity and tire-road friction observer: a pure-Rust implementation of the
//! paper "Observer-based estimation of velocity and tire-road friction coefficient for
//! vehicle control systems", as restated and corrected in `docs/design/observer.md`
//! (equation numbers below refer to it).
//!
//! Where a step goes (`observer.rs`: validated inputs, fixed internal sub-steps, outputs):
//! * `inputs`: the sensor inputs of one step and their validation.
//! * `conditioning`: the observer's own input low-pass and body levelling.
//! * `step`: what every sub-step reads (the step size, the held inputs' loads and forces).
//! * `kinematics`, `loads`: slip angles and wheel-speed velocities (eq 5-6, 31); normal
//!   loads with load transfer (eq 7-10).
//! * `force_observer`: per-wheel super-twisting force observer (eq 11-14, 28), implicit.
//! * `tire`, `lateral`, `grip`, `stiffness`: the lateral tire model (eq 3-4), summed over
//!   the wheels with its Jacobians; each tire's peak friction and cornering stiffness at
//!   its load.
//! * `paper`: eq 29-31 as published with the right-turn fix.
//! * `extended` (default): the 5-state EKF on [vx, vy, mu, ay bias, Cy factor] with front/rear axle
//!   residuals and the wheels' evidence; `gauss_newton` is its alternative update.
//! * `consider`, `considered`: the car parameters the EKF considers (Schmidt-Kalman)
//!   without estimating, and their positions in its vectors.
//! * `saturation`: a tire curve's inverse, how far along it a measured force is.
//! * `bounds`: the saturation bounds on mu from the axles, the wheels and each side, their
//!   doubts, their hold, and the one rule by which they inform mu.
//! * `slip_slope`, `wheel_speed`: each wheel's slip stiffness from its last ramp; vx from
//!   the wheels that roll freely enough.
//! * `band`: the honest uncertainty band around mu_est, widened by the bounds.
//! * `filters`: the causal low-pass filters everything above uses.
//! * `state`: everything that evolves, and its versioned byte encoding.
//! * `params`: the vehicle data, gains and tuning, validated.
//! * `analysis`: linearized error dynamics and Theorem 1 checks.
//!
//! Usage: `Observer::new(Params::default())?`, then `step(&inputs, dt)` and `estimate()`.

// Four wheels are described by parallel [f64; 4] arrays (positions, loads, forces);
// indexing them by wheel number reads like the equations.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod band;
pub mod bounds;
pub mod conditioning;
pub mod consider;
mod considered;
pub mod extended;
pub mod filters;
pub mod force_observer;
pub mod gauss_newton;
pub mod grip;
pub mod inputs;
pub mod kinematics;
pub mod lateral;
pub mod loads;
mod observer;
pub mod paper;
pub mod params;
pub mod saturation;
pub mod slip_slope;
pub mod state;
mod step;
pub mod stiffness;
pub mod tire;
pub mod wheel_speed;

pub use bounds::sides::SideEstimate;
pub use conditioning::ConditioningParams;
pub use inputs::{InputError, Inputs, StepError};
pub use observer::{Estimate, MAX_SUBSTEPS, Observer};
pub use params::{Estimator, ParamError, Params, Uncertainty};
pub use state::{DecodeError, State};
pub use tire::TireCurve;
