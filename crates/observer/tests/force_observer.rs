// the standard library's functions check the models here, not run them
#![allow(clippy::disallowed_methods)]
//! The force observer (eq 11-14, 28) on a known smooth force: wheel speeds generated from
//! the wheel dynamics eq 11 with a prescribed Fx(t), sampled at the internal step.
//! Floors: ripple < 1 % of the peak force, converged within 50 ms. An explicit
//! Euler discretization of the same law is run beside it to show the test detects chatter.

use observer::Params;
use observer::force_observer::WheelObserverState;

const H_S: f64 = 1e-3;
const PEAK_N: f64 = 2500.0;

fn fx_true(t: f64) -> f64 {
    1500.0 + 1000.0 * (2.0 * std::f64::consts::PI * 2.0 * t).sin()
}

fn torque(t: f64) -> f64 {
    700.0 + 300.0 * (2.0 * std::f64::consts::PI * 1.3 * t).sin()
}

/// (t, omega, T, Fx) at every internal step, omega integrated by RK4 at H/20.
fn profile(duration_s: f64) -> Vec<(f64, f64, f64, f64)> {
    let p = Params::default();
    let f = |t: f64, w: f64| (torque(t) - p.reff_m * fx_true(t) - p.b_nms * w) / p.iw_kgm2;
    let mut w = 60.0;
    let mut t = 0.0;
    let sub = H_S / 20.0;
    let mut out = Vec::new();
    for _ in 0..(duration_s / H_S) as usize {
        for _ in 0..20 {
            let k1 = f(t, w);
            let k2 = f(t + sub / 2.0, w + sub / 2.0 * k1);
            let k3 = f(t + sub / 2.0, w + sub / 2.0 * k2);
            let k4 = f(t + sub, w + sub * k3);
            w += sub / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            t += sub;
        }
        // torque is held over the step (zero-order hold), as the observer receives it
        out.push((t, w, torque(t - H_S / 2.0), fx_true(t)));
    }
    out
}

/// Explicit Euler of the same continuous law, for comparison only.
fn explicit_step(p: &Params, st: &mut WheelObserverState, omega: f64, torque: f64, h: f64) {
    let e = omega - st.omega_hat_radps;
    let b_iw = p.b_nms / p.iw_kgm2;
    let phi1 = p.k1 * e.abs().sqrt() * e.signum() + p.k2 * e;
    let phi2 = p.k3 * e.signum() + p.k4 * e;
    let rate = -b_iw * st.omega_hat_radps + torque / p.iw_kgm2 + phi1 + st.z_radps2 - b_iw * e;
    st.omega_hat_radps += h * rate;
    st.z_radps2 += h * phi2;
}

fn errors(implicit: bool) -> (Vec<(f64, f64)>, f64) {
    let p = Params::default();
    let prof = profile(1.0);
    // start from a wrong state: zero force, wheel speed known
    let mut st = WheelObserverState {
        omega_hat_radps: prof[0].1,
        z_radps2: 0.0,
    };
    let mut err = Vec::new();
    for &(t, w, tq, fx) in &prof {
        if implicit {
            st.step(&p, w, tq, H_S);
        } else {
            explicit_step(&p, &mut st, w, tq, H_S);
        }
        err.push((t, st.fx_n(&p) - fx));
    }
    let converged_s = err
        .iter()
        .filter(|(_, e)| e.abs() > 0.01 * PEAK_N)
        .map(|(t, _)| *t)
        .fold(0.0, f64::max);
    (err, converged_s)
}

#[test]
fn implicit_super_twisting_converges_fast_without_ripple() {
    let (err, converged_s) = errors(true);
    let ripple = err
        .iter()
        .filter(|(t, _)| *t > 0.05)
        .map(|(_, e)| e.abs())
        .fold(0.0, f64::max);
    println!(
        "implicit: converged (|err| <= 1 % of peak for good) after {:.1} ms, max |err| after 50 ms {:.2} N = {:.3} % of peak",
        converged_s * 1e3,
        ripple,
        100.0 * ripple / PEAK_N
    );
    assert!(converged_s <= 0.05, "converged only after {converged_s} s");
    assert!(ripple < 0.01 * PEAK_N, "ripple {ripple} N");
}

#[test]
fn explicit_euler_of_the_same_law_chatters() {
    let (err, _) = errors(false);
    // step-to-step jumps of the estimate error are the chatter
    let chatter = err
        .windows(2)
        .filter(|w| w[0].0 > 0.2)
        .map(|w| (w[1].1 - w[0].1).abs())
        .fold(0.0, f64::max);
    println!("explicit Euler: largest step-to-step jump after 0.2 s {chatter:.1} N");
    assert!(chatter > 0.01 * PEAK_N, "explicit Euler unexpectedly smooth: {chatter}");
}
