// the standard library's functions check the models here, not run them
#![allow(clippy::disallowed_methods)]
//! Throttle in a turn against a synthetic truth with combined slip: the rear tires' side
//! force shrinks on a friction ellipse as they take the drive force, the car oversteers and
//! spins (power oversteer, the end of the paper's 5.3 on the bench). The pure-slip tire
//! model then over-predicts the rear axle's side force; without the combined-slip error
//! (`combinedSlipErrorWeight` 0) the filter reads that as a lower mu, with it the rear
//! axle's residual loses weight and the free-rolling front axle keeps the estimate.
mod support;

use observer::{Estimator, Params};
use support::*;

const MU: f64 = 0.3;
const THROTTLE_S: f64 = 3.0;
/// The bench's end of the evaluation window: a spinning car no longer tests the estimator.
const LOST_CONTROL_DEG: f64 = 15.0;

struct Throttle {
    max_mu_error: f64,
    band_coverage: f64,
    /// seconds from the throttle step until the body slip passes `LOST_CONTROL_DEG`
    to_spin_s: f64,
}

fn throttle_in_turn(weight: f64, turn_sign: f64) -> Throttle {
    let base = Params::default();
    // 0.9 of the limit: with the declared car errors mu moves only on evidence that would
    // make it informed, which an axle at 0.8 of its limit does not give (extended.rs)
    let steer = turn_sign * steer_for_use(&base, MU, 0.9);
    let mut sc = Scenario::new(Estimator::Ekf, MU, steer, 0.5);
    sc.friction_ellipse = true;
    sc.speed_step = Some((THROTTLE_S, SPEED_80_KMH_MPS + 2.0));
    sc.duration_s = 5.0;
    let rec = run(
        &sc,
        Params {
            combined_slip_error_weight: weight,
            ..base
        },
    );
    let window: Vec<&Record> = rec
        .iter()
        .filter(|r| r.t >= THROTTLE_S)
        .take_while(|r| r.vy.atan2(r.vx).to_degrees().abs() <= LOST_CONTROL_DEG)
        .collect();
    let inside = window
        .iter()
        .filter(|r| r.est.mu_lower <= r.mu && r.mu <= r.est.mu_upper)
        .count();
    Throttle {
        max_mu_error: window.iter().map(|r| (r.est.mu - r.mu).abs()).fold(0.0, f64::max),
        band_coverage: inside as f64 / window.len() as f64,
        to_spin_s: window.last().expect("a window").t - THROTTLE_S,
    }
}

#[test]
fn throttle_in_a_turn_on_a_combined_slip_truth_keeps_mu_with_the_combined_slip_error() {
    for turn_sign in [1.0, -1.0] {
        let with = throttle_in_turn(1.0, turn_sign);
        let without = throttle_in_turn(0.0, turn_sign);
        println!(
            "mu {MU}, throttle at {THROTTLE_S} s in a {} turn, spins after {:.2} s: max |mu error| until the spin \
             {:.3} with the combined-slip error, {:.3} without; band coverage {:.3} / {:.3}",
            if turn_sign > 0.0 { "left" } else { "right" },
            with.to_spin_s,
            with.max_mu_error,
            without.max_mu_error,
            with.band_coverage,
            without.band_coverage,
        );
        // the manoeuvre must really saturate the rear axle: the car leaves the window
        assert!(with.to_spin_s < 1.5, "no spin: {}", with.to_spin_s);
        assert!(with.max_mu_error <= 0.02, "{}", with.max_mu_error);
        assert!(with.band_coverage >= 0.95, "{}", with.band_coverage);
        assert!(
            without.max_mu_error >= 0.05,
            "without the combined-slip error the filter should misread the rear axle: {}",
            without.max_mu_error
        );
    }
}
