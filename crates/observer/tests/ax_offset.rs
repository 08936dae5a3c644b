// the standard library's functions check the models here, not run them
#![allow(clippy::disallowed_methods)]
//! The longitudinal-accelerometer offset the extended mode learns while the free wheels
//! measure vx (`extended::ax_offset`), against the synthetic truth with a constant offset
//! on the ax signal, driving straight at constant speed.
mod support;

use observer::{Estimator, Params};
use support::*;

fn learned_after(duration_s: f64, offset_mps2: f64, init_std_mps2: f64) -> f64 {
    let mut sc = Scenario::new(Estimator::Ekf, 0.85, 0.0, 0.5);
    sc.duration_s = duration_s;
    sc.ax_offset_mps2 = offset_mps2;
    let rec = run(
        &sc,
        Params {
            ax_offset_init_std_mps2: init_std_mps2,
            ..Params::default()
        },
    );
    rec.last().unwrap().est.ax_bias_mps2
}

/// An offset the size of an 8 % grade is learned to within 0.1 m/s^2 in a second and to
/// 1 % in ten, either sign; none is invented without an offset, and none learned when off.
#[test]
fn the_offset_is_learned_within_a_second_and_not_invented() {
    for offset in [0.78, -0.2] {
        let one = learned_after(1.0, offset, 0.5);
        let ten = learned_after(10.0, offset, 0.5);
        println!("ax offset {offset}: learned {one:.4} after 1 s, {ten:.4} after 10 s");
        assert!((one - offset).abs() < 0.1, "{one} of {offset}");
        assert!((ten / offset - 1.0).abs() < 0.01, "{ten} of {offset}");
    }
    assert!(learned_after(10.0, 0.0, 0.5).abs() < 1e-3);
    assert_eq!(learned_after(10.0, 0.1, 0.0), 0.0);
}
