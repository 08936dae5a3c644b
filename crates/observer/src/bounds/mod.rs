//! The saturation bounds on mu: how far along its force curve each tire works, as far as
//! the data tell under the declared car-parameter errors, and so what the road's mu can be.
//! They do not rest on the EKF's linearization (docs/design/honest-band.md).
//!
//! * `axles`: each axle's side force against a linear tire's at its slip angles;
//! * `wheels`: each wheel's Fx against a linear tire's at its slip, for the car and for
//!   each side's two wheels (split mu);
//! * `doubt`: the relative errors both add up;
//! * `hold`: the bounds held between steps (fast attack, slow release), and the one rule
//!   by which they inform mu;
//! * `sides`: what each side's held bounds give as outputs.
//!
//! The curve's inversion behind all of them is `saturation.rs`; the band's local part,
//! which these widen, `band.rs`.

pub mod axles;
pub mod doubt;
pub mod hold;
pub mod sides;
pub mod wheels;

use crate::band::BAND_SIGMAS;
use crate::kinematics::Geometry;
use crate::params::Params;
use crate::saturation::{CurvePoint, SaturationTable, ShapeFamily, axle_bounds};
use crate::state::State;
use axles::{LateralEvidence, lateral_bounds};
use wheels::{LongitudinalEvidence, SideBounds, WheelBounds, longitudinal_bounds};

/// How far off in its declared parameters the car may be for `mu_informed` still to hold:
/// a claim a controller acts on must survive more than the band's 2 sigma. At 3 sigma one
/// car of the 200-car campaign (rear Cy -2.1 sigma and the shape C -2.3 sigma, a joint
/// 3.1 sigma) was informed and wrong in 11 % of paper 5.1's samples; at 3.5 none is, for
/// 0.1 s later convergence in 5.3 (docs/bench-results.md, "Dispersion").
pub const INFORMED_SIGMAS: f64 = 3.5;

/// The sigmas every bound is evaluated at: the band's and the informed gate's.
pub const SIGMAS: [f64; 2] = [BAND_SIGMAS, INFORMED_SIGMAS];

/// The tire curves' inverses behind the bounds, built once per observer: the lateral
/// curve over its declared shape error, and the longitudinal one.
#[derive(Clone, Debug)]
pub struct Tables {
    pub lateral: ShapeFamily<2>,
    pub longitudinal: SaturationTable,
}

impl Tables {
    pub fn new(p: &Params) -> Tables {
        Tables {
            lateral: ShapeFamily::new(&p.tire_curve, p.uncertainty.tire_shape_rel, SIGMAS),
            longitudinal: SaturationTable::new(&p.tire_curve_x),
        }
    }
}

/// One axle's or one wheel's point on its force curve, and the relative 1-sigma error of
/// the grip load it is read against.
#[derive(Clone, Copy, Debug)]
pub struct Reading {
    pub point: CurvePoint,
    pub load_std: f64,
}

impl Reading {
    /// `saturation::axle_bounds` at `sigmas`, widened by the load's doubt: mu is the force
    /// over the load, so the bounds widen by the load's k sigma.
    pub fn bounds(&self, table: &SaturationTable, sigmas: f64) -> (f64, f64) {
        let (lower, upper) = axle_bounds(table, &self.point, sigmas);
        (
            lower / (1.0 + sigmas * self.load_std),
            upper / (1.0 - sigmas * self.load_std).max(0.05),
        )
    }
}

/// The bounds of one sub-step, before the hold, at `SIGMAS`.
#[derive(Clone, Copy, Debug)]
pub struct Now {
    pub axles: [(f64, f64); 2],
    pub wheels: WheelBounds<2>,
}

impl Now {
    /// What the state's evidence bounds at the loads `fz_n`; open at a standstill, where
    /// nothing bounds mu.
    #[inline(always)]
    pub fn of(p: &Params, geo: &Geometry, tables: &Tables, st: &State, fz_n: &[f64; 4]) -> Now {
        if st.filter.vx_mps >= p.vx_min_mps {
            let lateral = LateralEvidence::of(p, st, fz_n);
            let longitudinal = LongitudinalEvidence::of(p, geo, st, fz_n, lateral.measured);
            Now {
                axles: lateral_bounds(p, geo, &tables.lateral, &lateral, SIGMAS),
                wheels: longitudinal_bounds(p, geo, &tables.longitudinal, &longitudinal, SIGMAS),
            }
        } else {
            let open = [(0.0, f64::INFINITY); 2];
            Now {
                axles: open,
                wheels: WheelBounds {
                    bounds: open,
                    nominal_mu: None,
                    wheel_mu: [0.0; 4],
                    mass_ratio: None,
                    sides: [SideBounds::OPEN; 2],
                },
            }
        }
    }
}
