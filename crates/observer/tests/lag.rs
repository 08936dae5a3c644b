//! The measured axle forces reach the extended observer through a 5 Hz filter; the model it
//! compares them with must carry the same lag (`lagged::lagged_model`). Without it, while
//! the forces rise the lagged measurement reads as less force than the model gives: mu_hat
//! dips below the truth at the start of every steering step and vy_hat trails the slide.
mod support;

use observer::{Estimator, Params};
use support::*;

struct Transient {
    /// most negative mu_hat - mu in the second after the steering onset
    undershoot: f64,
    /// largest |vy_hat - vy| in that second
    vy_error_mps: f64,
}

fn step_steer(mu: f64, turn_sign: f64) -> Transient {
    let p = Params::default();
    let steer = turn_sign * steer_for_use(&p, mu, 0.8);
    let mut sc = Scenario::new(Estimator::Ekf, mu, steer, mu);
    sc.steer_ramp_s = 0.1;
    sc.duration_s = 2.0;
    let rec = run(&sc, p);
    let first_second = rec.iter().filter(|r| r.t > sc.onset_s && r.t <= sc.onset_s + 1.0);
    let (mut undershoot, mut vy_error_mps) = (0.0f64, 0.0f64);
    for r in first_second {
        undershoot = undershoot.min(r.est.mu - r.mu);
        vy_error_mps = vy_error_mps.max((r.est.vy_mps - r.vy).abs());
    }
    Transient {
        undershoot,
        vy_error_mps,
    }
}

#[test]
fn a_fast_steering_step_does_not_drag_mu_hat_below_the_truth() {
    // started at the true mu, so every move is the transient's doing
    for mu in [0.85, 0.3] {
        for turn_sign in [1.0, -1.0] {
            let t = step_steer(mu, turn_sign);
            println!(
                "mu {mu}, step steer to 0.8 friction use in 0.1 s ({}): mu_hat - mu >= {:.3}, |vy error| <= {:.3} m/s",
                if turn_sign > 0.0 { "left" } else { "right" },
                t.undershoot,
                t.vy_error_mps
            );
            assert!(t.undershoot > -0.05, "mu {mu}: {}", t.undershoot);
            assert!(t.vy_error_mps < 0.1, "mu {mu}: {}", t.vy_error_mps);
        }
    }
}
