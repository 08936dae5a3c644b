//! The analysis API and the observer-analysis command.

use std::process::Command;

use observer::analysis::{OperatingPoint, linearize, theorem1};
use observer::{Estimator, Params};

fn extended() -> Params {
    Params {
        estimator: Estimator::Ekf,
        ..Params::default()
    }
}

#[test]
fn extended_error_dynamics_are_stable_when_excited() {
    let p = extended();
    for &(r, mu) in &[(0.2, 0.85), (0.25, 0.85), (0.07, 0.3), (0.09, 0.3)] {
        let op = OperatingPoint::steady(&p, 22.22, r, 0.04, mu);
        let l = linearize(&p, &op);
        assert!(l.mu_informed, "r {r} mu {mu}: excitation {}", l.excitation);
        for (re, _) in l.eigenvalues {
            assert!(re < -0.05, "r {r} mu {mu}: eigenvalue {re}");
        }
    }
}

#[test]
fn gated_mu_is_a_zero_eigenvalue_along_mu() {
    let p = extended();
    let op = OperatingPoint::steady(&p, 22.22, 0.005, 0.002, 0.85);
    let l = linearize(&p, &op);
    assert!(!l.mu_informed);
    assert!(l.slowest.0.abs() < 1e-6, "held mu must not decay: {:?}", l.slowest);
    assert!(l.slowest_direction[2].abs() > 0.99, "{:?}", l.slowest_direction);
}

#[test]
fn infeasible_operating_points_are_refused() {
    let p = extended();
    assert!(OperatingPoint::try_steady(&p, 22.22, 1.0, 0.04, 0.3).is_err());
    assert!(OperatingPoint::try_steady(&p, 1.0, 0.1, 0.04, 0.85).is_err());
    assert!(OperatingPoint::try_steady(&p, 22.22, 0.1, 0.04, 5.0).is_err());
}

#[test]
fn theorem_1_conditions() {
    let p = Params::default();
    let t = theorem1(&p, 20000.0, 1.0);
    assert!(t.satisfied);
    assert!((t.k1_min - 2.0 * (p.reff_m / p.iw_kgm2 * 20000.0f64).sqrt()).abs() < 1e-9);
    let weak = Params { k1: 50.0, ..p };
    assert!(!theorem1(&weak, 20000.0, 1.0).satisfied);
}

#[test]
fn command_prints_eigenvalues_and_rejects_bad_arguments() {
    let exe = env!("CARGO_BIN_EXE_observer-analysis");
    let ok = Command::new(exe).output().unwrap();
    assert!(ok.status.success());
    let text = String::from_utf8_lossy(&ok.stdout);
    assert!(text.contains("mode Paper") && text.contains("mode Extended") && text.contains("Theorem 1"));
    let help = Command::new(exe).arg("--help").output().unwrap();
    assert!(help.status.success() && String::from_utf8_lossy(&help.stdout).contains("USAGE"));
    for bad in [
        &["--mu", "x"][..],
        &["--mode", "fast"],
        &["--speed-kmh"],
        &["--what", "1"],
        &["--yaw-rate", "3"],
    ] {
        let out = Command::new(exe).args(bad).output().unwrap();
        assert!(!out.status.success(), "{bad:?} accepted");
        assert!(!out.stderr.is_empty());
    }
}
