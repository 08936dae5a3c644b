//! The band on a car the observer does not know exactly: the synthetic truth with the
//! observer's Cy 20 % off (front and rear alike), at moderate excitation (0.5 friction use on
//! mu 0.85) and near the limit (0.85 on mu 0.3), left and right, from mu_hat(0) = 0.5 and
//! 1.0. With the default declared errors (`Uncertainty::default()`: Cy to 10 %, so 20 % is
//! two sigma) the band holds the truth; with none declared it does not, which is the
//! failure this guards against.
mod support;

use observer::{Estimator, Params, Uncertainty};
use support::*;

fn coverage(uncertainty: Uncertainty, mu: f64, friction_use: f64, cy_scale: f64) -> f64 {
    let p = Params {
        uncertainty,
        ..Params::default()
    };
    let steer = steer_for_use(&p, mu, friction_use);
    let mut worst = f64::INFINITY;
    for dir in [1.0, -1.0] {
        for mu_init in [0.5, 1.0] {
            let mut sc = Scenario::new(Estimator::Ekf, mu, dir * steer, mu_init);
            sc.observer_cy_scale = cy_scale;
            let m = metrics(&run(&sc, p), sc.onset_s);
            println!(
                "{uncertainty:?}: mu {mu}, use {friction_use}, observer Cy x{cy_scale}, dir {dir}, mu_hat(0) \
                 {mu_init}: coverage {:.3}, end error {:+.3}, band at the end {:.3}",
                m.band_coverage, m.err_end, m.band_width_end
            );
            worst = worst.min(m.band_coverage);
        }
    }
    worst
}

#[test]
fn declared_errors_keep_the_band_honest_when_cy_is_off_by_two_sigma() {
    for (mu, friction_use) in [(0.85, 0.5), (0.3, 0.85)] {
        for cy_scale in [0.8, 1.2] {
            let honest = coverage(Uncertainty::default(), mu, friction_use, cy_scale);
            assert!(
                honest >= 0.95,
                "mu {mu} use {friction_use} Cy x{cy_scale}: coverage {honest:.3}"
            );
        }
    }
}

#[test]
fn without_declared_errors_a_stiff_cy_makes_the_band_confidently_wrong() {
    let blind = coverage(Uncertainty::NONE, 0.85, 0.5, 1.2);
    assert!(
        blind < 0.85,
        "coverage {blind:.3}: the test no longer shows the failure it guards against"
    );
}
