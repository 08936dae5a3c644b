//! The model through the filter of the measured channels, so that an axle innovation
//! compares equal lags.

use super::measured_generalized_forces;
use crate::filters::{SecondOrderCoeffs, SecondOrderLowPass};
use crate::lateral::LateralModel;
use crate::params::Params;
use crate::state::State;

/// The model's (M1, M2) at the estimate through the filter of the measured channels, one
/// step on. Both sides of an innovation then carry the same lag: compared unfiltered, while
/// the forces rise (a steering ramp or step) the lagged measurement reads as less force than
/// the model gives, and the filter answered with a lower mu (5.4's dip to 0.30 at the first
/// excitation) and a vy that lagged the slide. After an update `shift_lagged_model` moves the
/// filtered model at once by the update's linear effect, as if the corrected estimate had
/// been the trajectory, so the lag acts on what the inputs drive and stays out of the
/// correction loop (inside it, mu oscillated by +-0.04 at 5 Hz in 5.3).
pub fn lagged_model(st: &mut State, model: &LateralModel, c: &SecondOrderCoeffs) -> (f64, f64) {
    let [m1, m2] = &mut st.channels.model;
    m1.step_with(model.m1_n, c);
    m2.step_with(model.m2_nm, c);
    (m1.y, m2.y)
}

/// See `lagged_model`: the estimate moved by `dx` (vx, vy, mu, Cy factor) in an update.
pub fn shift_lagged_model(st: &mut State, model: &LateralModel, dx: [f64; 4]) {
    let effect = |d: &[f64; 3], d_cy: f64| d[0] * dx[0] + d[1] * dx[1] + d[2] * dx[2] + d_cy * dx[3];
    st.channels.model[0].y += effect(&model.dm1, model.dm1_cy);
    st.channels.model[1].y += effect(&model.dm2, model.dm2_cy);
}

/// Restarts the lagged model on the measured channels (zero innovation): at seeding, and
/// while the low-speed guard keeps the model unevaluated.
pub fn reset_lagged_model(p: &Params, st: &mut State) {
    st.channels.model_mu = 0.0;
    let (m1, m2) = measured_generalized_forces(p, st);
    st.channels.model = [SecondOrderLowPass::settled(m1), SecondOrderLowPass::settled(m2)];
}

/// The lagged model follows one evaluation point; when that point moves by more than this
/// (the switch between the most linear mu and mu_hat), the filter is moved with it.
const MODEL_MU_SHIFT: f64 = 0.01;

/// Moves the lagged model to the model at `mu_eval` when the evaluation point jumped, by the
/// exact difference of the two models now, as if it had always been evaluated there: left
/// to the filter, the switch read as a force deficit and dragged mu_hat 0.3 below the truth
/// in a fast steering step.
pub(super) fn move_lagged_model_to(
    st: &mut State,
    model: &LateralModel,
    mu_eval: f64,
    evaluate_at: &impl Fn(f64) -> LateralModel,
) {
    if st.channels.model_mu == 0.0 {
        st.channels.model_mu = mu_eval;
    } else if (mu_eval - st.channels.model_mu).abs() > MODEL_MU_SHIFT {
        let before = evaluate_at(st.channels.model_mu);
        st.channels.model[0].y += model.m1_n - before.m1_n;
        st.channels.model[1].y += model.m2_nm - before.m2_nm;
        st.channels.model_mu = mu_eval;
    }
}
