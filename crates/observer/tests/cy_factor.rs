//! The optional cornering-stiffness factor of the EKF (`ekf_cy_factor_init_std` > 0), with
//! the observer's Cy 20 % too stiff at moderate excitation (0.5 friction use on mu 0.85),
//! where the tire model is still nearly linear. With Cy fixed, the filter explains the
//! missing force by saturation, i.e. a low mu, and its band is sure of it. With the factor
//! free the end value is still low (mu is not identified there), but the band now says so.
mod support;

use observer::{Estimator, Params, Uncertainty};
use support::*;

const MU: f64 = 0.85;
/// The observer's Cy over the truth's.
const STIFFER: f64 = 1.2;
/// A Cy known to +-20 %.
const FACTOR_STD: f64 = 0.2;

fn moderate_turn(cy_factor_std: f64, mu_init: f64) -> Metrics {
    // the factor is the alternative to declaring Cy's error: measured without the latter
    let base = Params {
        uncertainty: Uncertainty::NONE,
        ..Params::default()
    };
    let steer = steer_for_use(&base, MU, 0.5);
    let mut sc = Scenario::new(Estimator::Ekf, MU, steer, mu_init);
    sc.observer_cy_scale = STIFFER;
    let rec = run(
        &sc,
        Params {
            ekf_cy_factor_init_std: cy_factor_std,
            ..base
        },
    );
    metrics(&rec, sc.onset_s)
}

#[test]
fn a_free_stiffness_factor_keeps_the_band_honest_when_cy_is_too_stiff() {
    for mu_init in [0.5, 1.0] {
        let fixed = moderate_turn(0.0, mu_init);
        let free = moderate_turn(FACTOR_STD, mu_init);
        println!(
            "Cy +20 %, 0.5 friction use on mu {MU}, mu_hat(0) {mu_init}: band coverage {:.3} with Cy fixed, \
             {:.3} with the factor free (std {FACTOR_STD}); end error {:.3} / {:.3}, band at the end {:.3} / {:.3}",
            fixed.band_coverage,
            free.band_coverage,
            fixed.err_end,
            free.err_end,
            fixed.band_width_end,
            free.band_width_end,
        );
        assert!(fixed.band_coverage < 0.85, "{fixed:?}");
        assert!(free.band_coverage >= 0.9, "{free:?}");
        assert!(free.band_coverage >= fixed.band_coverage + 0.1, "{free:?}");
    }
}

#[test]
fn with_the_right_cy_the_free_factor_costs_little_near_the_limit() {
    // mu 0.3 at 0.85 use, Cy right: the known car's near-limit floor still holds with the factor
    // free; the end error rises from within 0.001 (Cy fixed, docs/observer-core.md) to 0.020
    let base = Params {
        uncertainty: Uncertainty::NONE,
        ..Params::default()
    };
    for mu_init in [0.5, 1.0] {
        let steer = steer_for_use(&base, 0.3, 0.85);
        let sc = Scenario::new(Estimator::Ekf, 0.3, steer, mu_init);
        let m = metrics(
            &run(
                &sc,
                Params {
                    ekf_cy_factor_init_std: FACTOR_STD,
                    ..base
                },
            ),
            sc.onset_s,
        );
        println!("Cy right, mu 0.3 at 0.85 use, factor free, mu_hat(0) {mu_init}: {m:?}");
        assert!(m.settle_005_s <= 2.0 && m.err_end <= 0.03, "{m:?}");
        assert!(m.band_coverage >= 0.95, "{m:?}");
    }
}
