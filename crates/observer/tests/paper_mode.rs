//! Paper mode (eq 29-31 with the right-turn fix): the fix, and the (vy, mu) ambiguity that
//! the analysis tool predicts, pinned down so that neither can change silently.
mod support;

use observer::analysis::{OperatingPoint, linearize};
use observer::{Estimator, Params};
use support::*;

#[test]
fn right_turn_mirrors_left_turn() {
    let p = Params::default();
    let steer = steer_for_use(&p, 0.85, 0.7);
    let left = run(&Scenario::new(Estimator::Paper, 0.85, steer, 0.5), p);
    let right = run(&Scenario::new(Estimator::Paper, 0.85, -steer, 0.5), p);
    for (l, r) in left.iter().zip(&right) {
        assert!(
            (l.est.mu - r.est.mu).abs() < 1e-6,
            "t {}: {} vs {}",
            l.t,
            l.est.mu,
            r.est.mu
        );
        assert!((l.est.vy_mps + r.est.vy_mps).abs() < 1e-6);
    }
    let end = right.last().unwrap().est.mu;
    // the published law would run mu to a bound in a right turn; with the fix it rises
    // from 0.5 toward the truth like in the left turn
    assert!(end > 0.55 && end < p.mu_max - 0.1, "right-turn mu = {end}");
}

/// Both starts explain the lateral force equally well, yet settle on different mu: the
/// residual carries no information along the (vy, mu) direction where it stays zero.
#[test]
fn paper_mode_cannot_separate_vy_from_mu() {
    let p = Params::default();
    let steer = steer_for_use(&p, 0.85, 0.7);
    let mut ends = Vec::new();
    for mu0 in [0.5, 1.0] {
        let rec = run(&Scenario::new(Estimator::Paper, 0.85, steer, mu0), p);
        let last = rec.last().unwrap();
        ends.push((last.est.mu, last.est.vy_mps, last.vy));
        // the lateral residual is small at the end of both runs
        let five_s_ago = &rec[rec.len() - 3000];
        assert!((last.est.mu - five_s_ago.est.mu).abs() < 0.05, "mu_hat has settled");
    }
    let (mu_a, vy_a, vy_true) = ends[0];
    let (mu_b, vy_b, _) = ends[1];
    println!("paper mode ends: mu {mu_a:.3} / {mu_b:.3}, vy {vy_a:.2} / {vy_b:.2}, true vy {vy_true:.2}");
    assert!(
        (mu_b - mu_a).abs() > 0.2,
        "different starts, different mu: {mu_a} vs {mu_b}"
    );
    // the lower mu needs a larger slip (more negative vy) to produce the same force
    assert!(vy_a < vy_b);

    // the analysis tool sees the same thing: an almost undamped (vy, mu) direction
    let op = OperatingPoint::steady(&p, 22.22, 0.7 * 0.85 * p.g_mps2 / 22.22, steer, 0.85);
    let paper = linearize(
        &Params {
            estimator: Estimator::Paper,
            ..p
        },
        &op,
    );
    let ext = linearize(
        &Params {
            estimator: Estimator::Ekf,
            ..p
        },
        &op,
    );
    println!("paper slowest {:?}, extended slowest {:?}", paper.slowest, ext.slowest);
    assert!(
        paper.slowest_rate_1ps() < 0.1,
        "paper slowest rate {}",
        paper.slowest_rate_1ps()
    );
    assert!(ext.slowest_rate_1ps() > 5.0 * paper.slowest_rate_1ps());
    let dir = paper.slowest_direction;
    assert!(
        dir[1].abs() > 0.1 && dir[2].abs() > 0.1,
        "slow direction mixes vy and mu: {dir:?}"
    );
}
