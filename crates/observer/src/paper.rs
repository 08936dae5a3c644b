//! Paper mode: the velocity and friction observer of eq 29-31 as published, with the
//! right-turn fix (docs/design/observer.md, defect 1) and the product's guards.
//!
//!   vx' =  r vy + ax + l1 (mean_sel v_iw - vx)                       (eq 30, eq 31 corrected)
//!   vy' = -r vx + ay - l2 res                                         (eq 30)
//!   mu' =  l3 (dM1/dmu / (m g)) res          (eq 30 with the fix; published: l3 res)
//! with res = h_y - sum Fy_hat cos d and h_y = m ay - sum Fx_hat sin d (eq 29).
//!
//! The published mu' = l3 res has the right sign only while dFy/dmu > 0, i.e. in left turns.
//! Weighting by the sensitivity dM1/dmu makes it a gradient law that is correct in both
//! directions; dividing by m g keeps l3's scale (at full saturation dM1/dmu = +-m g, so a left
//! turn near the limit sees the published law). The vy update needs no fix: by Lemma 1
//! dFy/dvy <= 0 whatever the turn direction, so -l2 res always pushes vy the right way.

use crate::inputs::Inputs;
use crate::kinematics::{Geometry, Steering, wheel_speed_vx_paper_mps};
use crate::lateral::{evaluate, is_excited};
use crate::params::Params;
use crate::state::State;
use crate::step::{Held, project_mu};

/// Mean of the selected wheels' eq 31 velocities.
pub fn wheel_speed_vx_mps(p: &Params, geo: &Geometry, inp: &Inputs, steer: &Steering) -> f64 {
    let mut sum = 0.0;
    for i in 0..4 {
        if p.velocity_wheels[i] {
            sum += wheel_speed_vx_paper_mps(geo, p, i, inp.omega_radps[i], inp.yaw_rate_radps, steer);
        }
    }
    sum * geo.inv_velocity_wheels
}

/// Right-hand side (vx', vy', mu') of the paper observer at `x`; shared with the analysis.
pub fn derivatives(
    p: &Params,
    geo: &Geometry,
    inp: &Inputs,
    steer: &Steering,
    fx_n: &[f64; 4],
    fz_n: &[f64; 4],
    x: [f64; 3],
) -> [f64; 3] {
    let [vx, vy, mu] = x;
    let r = inp.yaw_rate_radps;
    let vw = wheel_speed_vx_mps(p, geo, inp, steer);
    let dvx = r * vy + inp.ax_mps2 + p.l1 * (vw - vx);
    if vx < p.vx_min_mps {
        // low-speed guard: slip angles are meaningless, freeze vy and mu
        return [dvx, 0.0, 0.0];
    }
    let mut h_y = p.m_kg * inp.ay_mps2;
    for i in 0..4 {
        h_y -= fx_n[i] * steer.sin[i];
    }
    let model = evaluate(p, geo, fz_n, x, r, steer);
    let res = h_y - model.m1_n;
    let dvy = -r * vx + inp.ay_mps2 - p.l2 * res;
    let dmu = if is_excited(p, &model, mu) {
        p.l3 * model.dm1[2] / (p.m_kg * p.g_mps2) * res
    } else {
        0.0
    };
    [dvx, dvy, dmu]
}

/// One explicit Euler step; mu is projected onto [max(mu_min, |a|/g), mu_max]. Projection
/// (not an integrator clamp) means there is nothing to wind up.
pub(crate) fn step(p: &Params, geo: &Geometry, st: &mut State, held: &Held, fx_n: &[f64; 4], h_s: f64) {
    let x = [st.filter.vx_mps, st.filter.vy_mps, st.filter.mu];
    let d = derivatives(p, geo, &held.inputs, &held.steer, fx_n, &held.fz_n, x);
    st.filter.vx_mps += h_s * d[0];
    st.filter.vy_mps += h_s * d[1];
    st.filter.mu = project_mu(p, geo, st.filter.mu + h_s * d[2], st.channels.accel.y);
}
