//! The lateral-accelerometer offset state of the extended EKF (`ekf_ay_bias_init_std_mps2`),
//! against the synthetic truth with a constant offset added to the ay signal: straight
//! driving first (where the offset is all there is), then a steady left turn.
mod support;

use observer::{Estimator, Observer, Params};
use support::*;

const ONSET_S: f64 = 3.0;
const DURATION_S: f64 = 10.0;

struct Outcome {
    bias_end: f64,
    vy_rmse: f64,
    mu_err_end: f64,
}

fn run_with_offset(offset_mps2: f64, bias_prior_std: f64) -> Outcome {
    let base = Params::default();
    let mut sc = Scenario::new(Estimator::Ekf, 0.85, steer_for_use(&base, 0.85, 0.7), base.mu_init);
    sc.onset_s = ONSET_S;
    sc.duration_s = DURATION_S;
    sc.ay_offset_mps2 = offset_mps2;
    let rec = run(
        &sc,
        Params {
            ekf_ay_bias_init_std_mps2: bias_prior_std,
            ..base
        },
    );
    let last = rec.last().unwrap();
    Outcome {
        bias_end: last.est.ay_bias_mps2,
        vy_rmse: metrics(&rec, ONSET_S).vy_rmse,
        mu_err_end: last.est.mu - last.mu,
    }
}

#[test]
fn the_offset_state_learns_a_constant_ay_offset_and_keeps_vy() {
    let off = run_with_offset(0.3, 0.0);
    let on = run_with_offset(0.3, 0.5);
    println!(
        "ay offset 0.3 m/s^2: without the offset state vy RMSE {:.3} m/s, mu error {:+.3}; \
         with it b_hat {:.3} m/s^2, vy RMSE {:.3} m/s, mu error {:+.3}",
        off.vy_rmse, off.mu_err_end, on.bias_end, on.vy_rmse, on.mu_err_end
    );
    assert_eq!(off.bias_end, 0.0, "without the state the offset stays exactly 0");
    assert!((on.bias_end - 0.3).abs() < 0.05, "{}", on.bias_end);
    assert!(on.vy_rmse < 0.5 * off.vy_rmse, "{} vs {}", on.vy_rmse, off.vy_rmse);
}

#[test]
fn without_an_offset_the_state_stays_near_zero() {
    let clean = run_with_offset(0.0, 0.5);
    let reference = run_with_offset(0.0, 0.0);
    println!(
        "no offset: b_hat {:.4} m/s^2, vy RMSE {:.3} m/s (three-state filter {:.3} m/s)",
        clean.bias_end, clean.vy_rmse, reference.vy_rmse
    );
    assert!(clean.bias_end.abs() < 0.05, "{}", clean.bias_end);
    assert!(clean.vy_rmse < 0.1, "{}", clean.vy_rmse);
}

#[test]
fn a_learned_offset_survives_a_state_round_trip_bit_for_bit() {
    let p = Params {
        estimator: Estimator::Ekf,
        ekf_ay_bias_init_std_mps2: 0.5,
        ..Params::default()
    };
    let steer = Steer {
        onset_s: 1.0,
        ramp_s: 0.3,
        target_rad: 0.03,
    };
    let mut truth = Truth::new(p, 0.85, SPEED_80_KMH_MPS, steer);
    let mut obs = Observer::new(p).unwrap();
    let mut samples = Vec::new();
    for _ in 0..3000 {
        let mut inp = truth.advance().inputs;
        inp.ay_mps2 += 0.2;
        samples.push(inp);
    }
    for inp in &samples[..1500] {
        obs.step(inp, SAMPLE_S).unwrap();
    }
    let bytes = obs.state().to_bytes();
    let mut restored = Observer::new(p).unwrap();
    restored.set_state(observer::State::from_bytes(&bytes).unwrap());
    assert!(
        obs.state().ay_bias_mps2() > 0.1,
        "learned {}",
        obs.state().ay_bias_mps2()
    );
    for inp in &samples[1500..] {
        obs.step(inp, SAMPLE_S).unwrap();
        restored.step(inp, SAMPLE_S).unwrap();
    }
    assert_eq!(obs.state().to_bytes(), restored.state().to_bytes());
}

/// With the offset state on, the considered bank (`uncertainty.accel_y_mps2`) is what a
/// turn adds to the learned offset: on the straight it counts for nothing (the filter runs
/// bit for bit as without it), and from the turn on it widens vy's doubt and the band.
#[test]
fn the_considered_bank_counts_only_in_turns_beside_the_offset_state() {
    let with_bank = |accel_y_mps2: f64| {
        let mut p = Params {
            estimator: Estimator::Ekf,
            ekf_ay_bias_init_std_mps2: 0.5,
            ..Params::default()
        };
        p.uncertainty.accel_y_mps2 = accel_y_mps2;
        p
    };
    let steer = Steer {
        onset_s: 1.0,
        ramp_s: 0.3,
        target_rad: steer_for_use(&with_bank(0.0), 0.85, 0.9),
    };
    let mut truth = Truth::new(with_bank(0.0), 0.85, SPEED_80_KMH_MPS, steer);
    let samples: Vec<_> = (0..3000).map(|_| truth.advance().inputs).collect();
    let (mut level, mut banked) = (
        Observer::new(with_bank(0.0)).unwrap(),
        Observer::new(with_bank(0.25)).unwrap(),
    );
    // the straight: 0.9 s, before the steering moves
    for inp in &samples[..900] {
        level.step(inp, SAMPLE_S).unwrap();
        banked.step(inp, SAMPLE_S).unwrap();
    }
    assert_eq!(level.state().to_bytes(), banked.state().to_bytes());
    for inp in &samples[900..] {
        level.step(inp, SAMPLE_S).unwrap();
        banked.step(inp, SAMPLE_S).unwrap();
    }
    let (l, b) = (level.estimate(), banked.estimate());
    println!(
        "after 2 s at 0.9 of the friction: band [{:.3}, {:.3}] with the bank considered, [{:.3}, {:.3}] without",
        b.mu_lower, b.mu_upper, l.mu_lower, l.mu_upper
    );
    assert!(
        b.mu_upper - b.mu_lower > l.mu_upper - l.mu_lower,
        "band [{}, {}] against [{}, {}]",
        b.mu_lower,
        b.mu_upper,
        l.mu_lower,
        l.mu_upper
    );
}
