//! The positions of the car-parameter errors the extended EKF considers (`consider.rs`)
//! in its vectors: below both the tire model's sensitivities (`lateral.rs`) and the filter.

/// The considered parameters: relative errors of the front and rear cornering stiffness,
/// of the Magic Formula's shape factor C, of the mass and of the yaw inertia, the CG's
/// position error in metres (positive: further back, lf + delta) and the absolute error of
/// the friction's load sensitivity p_D (`grip.rs`).
pub const CY_FRONT: usize = 0;
pub const CY_REAR: usize = 1;
pub const SHAPE: usize = 2;
pub const MASS: usize = 3;
pub const YAW_INERTIA: usize = 4;
pub const CG: usize = 5;
pub const FRICTION_LOAD: usize = 6;
pub const N_PARAMS: usize = 7;
