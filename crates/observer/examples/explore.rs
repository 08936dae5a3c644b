//! Experiments on the core that assert nothing, for tuning and the figures of
//! docs/observer-core.md:
//!   cargo run -p observer --release --example explore -- matrix   # the convergence matrix
//!   cargo run -p observer --release --example explore -- trace    # one run, every 0.25 s
//!   cargo run -p observer --release --example explore -- time     # ns per sub-step
//! Parameters by environment variable (MU, USE, MU0, NOISE, QMU, RFY, ...: see each
//! function). The synthetic truth is the observer's own model, so the car is known
//! exactly: no parameter error is declared.
#[path = "../tests/support/mod.rs"]
mod support;
use observer::{Estimator, Params, Uncertainty};
use support::*;

fn main() {
    match std::env::args().nth(1).as_deref() {
        Some("matrix") => print_matrix(),
        Some("trace") => print_trace(),
        Some("time") => time_steps(),
        _ => {
            eprintln!("usage: explore matrix | trace | time");
            std::process::exit(2);
        }
    }
}

fn print_matrix() {
    let env = |k: &str, d: f64| std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d);
    let d = Params {
        uncertainty: Uncertainty::NONE,
        ..Params::default()
    };
    let p = Params {
        mu_init_std: env("MU_STD", d.mu_init_std),
        ekf_q_mu_1ps: env("QMU", d.ekf_q_mu_1ps),
        ekf_q_mu_inconsistent_1ps: env("QINC", d.ekf_q_mu_inconsistent_1ps),
        ekf_r_fy_n2s: env("RFY", d.ekf_r_fy_n2s),
        model_error_rel: env("MERR", d.model_error_rel),
        combined_slip_error_weight: env("CSW", d.combined_slip_error_weight),
        excitation_threshold: env("THR", d.excitation_threshold),
        estimator: if env("GN", 0.0) > 0.0 {
            observer::Estimator::GaussNewton
        } else {
            observer::Estimator::Ekf
        },
        gn_rate_1ps: env("GNRATE", d.gn_rate_1ps),
        ..d
    };
    let only_mu: Option<f64> = std::env::var("MU").ok().and_then(|v| v.parse().ok());
    let only_noise: Option<f64> = std::env::var("NOISE").ok().and_then(|v| v.parse().ok());
    for &(mu, uses) in &[(0.85, &[0.5, 0.6, 0.7][..]), (0.3, &[0.5, 0.6, 0.7, 0.85][..])] {
        if only_mu.is_some_and(|m| m != mu) {
            continue;
        }
        for &u in uses {
            let d = steer_for_use(&p, mu, u);
            for &dir in &[1.0, -1.0] {
                for &mu0 in &[0.5, 1.0] {
                    for &noise in &[0.0, 0.03] {
                        if only_noise.is_some_and(|n| n != noise) {
                            continue;
                        }
                        let mut sc = Scenario::new(Estimator::Ekf, mu, dir * d, mu0);
                        sc.noise_peak = noise;
                        let rec = run(&sc, p);
                        let m = metrics(&rec, sc.onset_s);
                        println!(
                            "mu {mu:.2} use {u:.2} ({:.3}) {} mu0 {mu0:.1} noise {noise:.2}: settle0.1 {:.2}s settle0.05 {:.2}s end {:.3} max>5s {:.3} vx {:.3} vy {:.3} cover {:.3} width_end {:.3} width_max>2s {:.3}",
                            m.steady_use,
                            if dir > 0.0 { "L" } else { "R" },
                            m.settle_01_s,
                            m.settle_005_s,
                            m.err_end,
                            m.max_err_after_5s,
                            m.vx_rmse,
                            m.vy_rmse,
                            m.band_coverage,
                            m.band_width_end,
                            m.band_width_max_after_2s
                        );
                    }
                }
            }
        }
    }
}

fn print_trace() {
    let env = |k: &str, d: f64| std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d);
    let p = Params {
        uncertainty: Uncertainty::NONE,
        ..Params::default()
    };
    let mu = env("MU", 0.3);
    let d = steer_for_use(&p, mu, env("USE", 0.5));
    let mode = if env("PAPER", 0.0) > 0.0 {
        Estimator::Paper
    } else {
        Estimator::Ekf
    };
    let mut sc = Scenario::new(mode, mu, env("DIR", 1.0) * d, env("MU0", 1.0));
    sc.noise_peak = env("NOISE", 0.0);
    sc.noise_mask = env("MASK", 15.0) as u32;
    let rec = run(
        &sc,
        Params {
            ekf_r_fy_n2s: env("RFY", p.ekf_r_fy_n2s),
            ..p
        },
    );
    let late: Vec<_> = rec.iter().filter(|r| r.t > 3.0).collect();
    for w in 0..4 {
        let n = late.len() as f64;
        let mean = late.iter().map(|r| r.est.fx_n[w]).sum::<f64>() / n;
        let sd = (late.iter().map(|r| (r.est.fx_n[w] - mean).powi(2)).sum::<f64>() / n).sqrt();
        println!("fx[{w}] mean {mean:.1} sd {sd:.1}");
    }
    for r in rec.iter().step_by(250) {
        println!(
            "t {:.2} mu {:.3} [{:.3},{:.3}] exc {:.3} inf {} vy {:.3}/{:.3} vx {:.3}/{:.3}",
            r.t,
            r.est.mu,
            r.est.mu_lower,
            r.est.mu_upper,
            r.est.excitation,
            r.est.mu_informed,
            r.est.vy_mps,
            r.vy,
            r.est.vx_mps,
            r.vx
        );
    }
}

fn time_steps() {
    use observer::{Inputs, Observer};
    let inp = Inputs {
        ax_mps2: -0.3,
        ay_mps2: 5.0,
        yaw_rate_radps: 0.22,
        delta_rad: [0.06, 0.06, 0.0, 0.0],
        omega_radps: [62.0, 64.0, 62.5, 63.5],
        torque_nm: [0.0, 0.0, 180.0, 180.0],
    };
    for mode in [Estimator::Ekf, Estimator::Paper] {
        let mut obs = Observer::new(Params {
            estimator: mode,
            ..Params::default()
        })
        .unwrap();
        obs.step(&inp, 1.0).unwrap();
        let n = 200_000;
        let t0 = std::time::Instant::now();
        for _ in 0..n {
            obs.step(std::hint::black_box(&inp), 0.01).unwrap();
        }
        let dt = t0.elapsed().as_secs_f64();
        println!("{mode:?}: {:.1} ns per sub-step", dt / (10.0 * n as f64) * 1e9);
    }
}
