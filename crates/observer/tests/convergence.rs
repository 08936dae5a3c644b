//! Extended mode against the synthetic truth (eq 1-11 + yaw equation): steady left and right
//! turns at 80 km/h, mu = 0.85 and 0.3, several friction uses, mu_hat(0) = 0.5 and 1.0,
//! clean and with 3 % peak white noise. Asserts the convergence floors of the known car
//! (docs/observer-core.md).
mod support;

use observer::{Estimator, Params, Uncertainty};
use support::*;

/// The synthetic truth is the observer's own model: here the car is known exactly, so no
/// parameter error is declared (the declared errors are tested in
/// `honest_band.rs`).
fn exact_car() -> Params {
    Params {
        uncertainty: Uncertainty::NONE,
        ..Params::default()
    }
}

struct Case {
    label: String,
    near_limit: bool,
    noisy: bool,
    m: Metrics,
}

fn run_matrix(mu: f64, uses: &[f64], noise_peak: f64) -> Vec<Case> {
    run_matrix_with(exact_car(), mu, uses, noise_peak)
}

fn run_matrix_with(p: Params, mu: f64, uses: &[f64], noise_peak: f64) -> Vec<Case> {
    let mut out = Vec::new();
    for &u in uses {
        let steer = steer_for_use(&p, mu, u);
        for dir in [1.0, -1.0] {
            for mu0 in [0.5, 1.0] {
                let mut sc = Scenario::new(Estimator::Ekf, mu, dir * steer, mu0);
                sc.noise_peak = noise_peak;
                sc.seed = 7 + (u * 100.0) as u64 + (mu0 * 10.0) as u64 + (dir > 0.0) as u64;
                let rec = run(&sc, p);
                let m = metrics(&rec, sc.onset_s);
                let label = format!(
                    "mu {mu} use {u} ({:.3}) {} mu0 {mu0} noise {noise_peak}",
                    m.steady_use,
                    if dir > 0.0 { "left" } else { "right" }
                );
                println!("{label}: {m:?}");
                out.push(Case {
                    label,
                    near_limit: u >= 0.85,
                    noisy: noise_peak > 0.0,
                    m,
                });
            }
        }
    }
    out
}

fn assert_floors(cases: &[Case]) {
    for c in cases {
        let m = &c.m;
        let l = &c.label;
        assert!(m.settle_01_s <= 3.5, "{l}: |mu err| > 0.1 until {:.2} s", m.settle_01_s);
        if !c.noisy {
            assert!(
                m.max_err_after_5s <= 0.05,
                "{l}: max err after 5 s {:.3}",
                m.max_err_after_5s
            );
        }
        assert!(m.err_end <= 0.1, "{l}: end error {:.3}", m.err_end);
        assert!(m.vx_rmse <= 0.1, "{l}: vx rmse {:.3}", m.vx_rmse);
        assert!(m.vy_rmse <= 0.5, "{l}: vy rmse {:.3}", m.vy_rmse);
        assert!(m.band_coverage >= 0.95, "{l}: band coverage {:.3}", m.band_coverage);
        if c.near_limit {
            assert!(
                m.settle_005_s <= 2.0,
                "{l}: |mu err| > 0.05 until {:.2} s",
                m.settle_005_s
            );
            assert!(
                m.band_width_max_after_2s <= 0.2,
                "{l}: band width {:.3}",
                m.band_width_max_after_2s
            );
        }
    }
}

#[test]
fn high_friction_clean() {
    assert_floors(&run_matrix(0.85, &[0.5, 0.6, 0.7], 0.0));
}

#[test]
fn high_friction_noisy() {
    assert_floors(&run_matrix(0.85, &[0.5, 0.6, 0.7], 0.03));
}

#[test]
fn low_friction_clean() {
    assert_floors(&run_matrix(0.3, &[0.5, 0.6, 0.7, 0.85], 0.0));
}

#[test]
fn low_friction_noisy() {
    assert_floors(&run_matrix(0.3, &[0.5, 0.6, 0.7, 0.85], 0.03));
}

/// The alternative Gauss-Newton law (kept for the measured comparison) meets the floors too.
#[test]
fn gauss_newton_alternative_meets_the_floors() {
    let p = Params {
        estimator: observer::Estimator::GaussNewton,
        ..exact_car()
    };
    assert_floors(&run_matrix_with(p, 0.3, &[0.5, 0.85], 0.03));
    assert_floors(&run_matrix_with(p, 0.85, &[0.6], 0.0));
}

/// Straight driving with noise: mu is unobservable, so it must be held (gating).
#[test]
fn straight_driving_with_noise_holds_mu() {
    let p = Params::default();
    let mut sc = Scenario::new(Estimator::Ekf, 0.85, 0.0, 0.5);
    sc.noise_peak = 0.03;
    sc.duration_s = 20.0;
    let rec = run(&sc, p);
    let drift = rec.iter().map(|r| (r.est.mu - 0.5).abs()).fold(0.0, f64::max);
    println!("straight 20 s: max |mu - mu0| = {drift:.2e}");
    assert!(drift < 0.02, "mu drifted {drift}");
    assert!(rec.iter().all(|r| !r.est.mu_informed));
    let last = rec.last().unwrap();
    assert!(last.est.mu_upper - last.est.mu_lower > 1.0, "band must stay open");
}

/// The same gating in paper mode.
#[test]
fn straight_driving_with_noise_holds_mu_paper() {
    let p = Params::default();
    let mut sc = Scenario::new(Estimator::Paper, 0.85, 0.0, 0.5);
    sc.noise_peak = 0.03;
    sc.duration_s = 20.0;
    let rec = run(&sc, p);
    let drift = rec.iter().map(|r| (r.est.mu - 0.5).abs()).fold(0.0, f64::max);
    assert!(drift < 0.02, "mu drifted {drift}");
}

/// A bound below the truth: mu_hat sits on it, never beyond, and the band respects it.
#[test]
fn mu_is_bounded_without_wind_up() {
    let p = Params {
        mu_max: 0.7,
        ..Params::default()
    };
    let steer = steer_for_use(&p, 0.85, 0.7);
    let rec = run(&Scenario::new(Estimator::Ekf, 0.85, steer, 0.5), p);
    assert!(rec.iter().all(|r| r.est.mu <= 0.7 && r.est.mu_upper <= 0.7));
    let last = rec.last().unwrap();
    assert_eq!(last.est.mu, 0.7, "pinned at the bound");
    // and never below the physical bound |a|/g (filtered): 0.7 use of 0.85 is 0.595
    assert!(rec.iter().skip(2000).all(|r| r.est.mu_lower >= 0.55));
}
