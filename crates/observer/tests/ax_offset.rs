// the standard library's functions check the models here, not run them
#![allow(clippy::disallowed_methods)]
//! The longitudinal-accelerometer offset the extended EKF learns while the free wheels
//! measure vx (`ax_offset_learn_time_s`), against the synthetic truth with a constant
//! offset on the ax signal, driving straight at constant speed.
mod support;

use observer::{Estimator, Params};
use support::*;

fn learned_after(duration_s: f64, offset_mps2: f64, learn_time_s: f64) -> f64 {
    let mut sc = Scenario::new(Estimator::Ekf, 0.85, 0.0, 0.5);
    sc.duration_s = duration_s;
    sc.ax_offset_mps2 = offset_mps2;
    let rec = run(
        &sc,
        Params {
            ax_offset_learn_time_s: learn_time_s,
            ..Params::default()
        },
    );
    rec.last().unwrap().est.ax_bias_mps2
}

/// The offset's error decays with the learn time: after one (10 s) about 1/e of it is
/// left, after three about 5 %; either sign; none without an offset, none when off.
#[test]
fn the_offset_is_learned_over_its_learn_time_and_not_invented() {
    for offset in [0.1, -0.2] {
        let one = learned_after(10.0, offset, 10.0);
        let three = learned_after(30.0, offset, 10.0);
        println!("ax offset {offset}: learned {one:.4} after 10 s, {three:.4} after 30 s");
        assert!(
            (one / offset - (1.0 - (-1.0f64).exp())).abs() < 0.15,
            "{one} of {offset}"
        );
        assert!((three / offset - 1.0).abs() < 0.08, "{three} of {offset}");
    }
    assert!(learned_after(30.0, 0.0, 10.0).abs() < 1e-3);
    assert_eq!(learned_after(30.0, 0.1, 0.0), 0.0);
}
