//! observer-analysis: linearized error dynamics of the velocity/friction observer at an
//! operating point, for both modes, plus the force observer's Theorem 1 gain conditions.
//! Run with --help for the options.

use std::process::ExitCode;

use observer::analysis::{Linearization, OperatingPoint, linearize, theorem1};
use observer::{Estimator, Params};

const HELP: &str = "\
observer-analysis: eigenvalues of the observer's linearized error dynamics

USAGE:
    observer-analysis [OPTIONS]

OPTIONS (defaults in brackets; vehicle and gains are Params::default()):
    --speed-kmh <v>        longitudinal speed [80]
    --yaw-rate <r>         yaw rate in rad/s, > 0 turns left [0.2]
    --steer-deg <d>        front road-wheel angle in degrees [2.5]
    --mu <mu>              road friction coefficient [0.85]
    --mode <m>             paper, extended or both [both]
    --force-rate <F>       largest |dFx/dt| in N/s for Theorem 1 [20000]
    -h, --help             print this help

The operating point's lateral velocity is solved so that the tire model carries
ay = r vx at the given steering; the point must be within the friction limit.";

struct Args {
    speed_kmh: f64,
    yaw_rate_radps: f64,
    steer_deg: f64,
    mu: f64,
    modes: Vec<Estimator>,
    force_rate_nps: f64,
}

fn parse(args: &[String]) -> Result<Option<Args>, String> {
    let mut a = Args {
        speed_kmh: 80.0,
        yaw_rate_radps: 0.2,
        steer_deg: 2.5,
        mu: 0.85,
        modes: vec![Estimator::Paper, Estimator::Ekf],
        force_rate_nps: 20000.0,
    };
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        if flag == "-h" || flag == "--help" {
            return Ok(None);
        }
        let value = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        let number = || {
            value
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{flag}: '{value}' is not a finite number"))
        };
        match flag.as_str() {
            "--speed-kmh" => a.speed_kmh = number()?,
            "--yaw-rate" => a.yaw_rate_radps = number()?,
            "--steer-deg" => a.steer_deg = number()?,
            "--mu" => a.mu = number()?,
            "--force-rate" => a.force_rate_nps = number()?,
            "--mode" => {
                a.modes = match value.as_str() {
                    "paper" => vec![Estimator::Paper],
                    "extended" => vec![Estimator::Ekf],
                    "both" => vec![Estimator::Paper, Estimator::Ekf],
                    other => return Err(format!("--mode: '{other}' is not paper, extended or both")),
                }
            }
            other => return Err(format!("unknown option '{other}' (try --help)")),
        }
    }
    Ok(Some(a))
}

fn print_linearization(l: &Linearization) {
    println!(
        "mode {}: excitation {:.3}, mu update {}",
        if l.estimator.is_extended() { "Extended" } else { "Paper" },
        l.excitation,
        if l.mu_informed { "active" } else { "gated (held)" }
    );
    for (k, (re, im)) in l.eigenvalues.iter().enumerate() {
        let tau = if *re < 0.0 {
            format!("time constant {:.3} s", -1.0 / re)
        } else {
            "does not decay".to_string()
        };
        println!("  lambda{} = {re:+.4} {im:+.4}i 1/s   ({tau})", k + 1);
    }
    let d = l.slowest_direction;
    println!(
        "  slowest direction (vx m/s, vy m/s, mu) = ({:+.3}, {:+.3}, {:+.3})",
        d[0], d[1], d[2]
    );
}

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let args = match parse(&argv) {
        Ok(Some(a)) => a,
        Ok(None) => {
            println!("{HELP}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("observer-analysis: {e}");
            return ExitCode::from(2);
        }
    };
    let p = Params::default();
    let vx = args.speed_kmh / 3.6;
    let op = match OperatingPoint::try_steady(&p, vx, args.yaw_rate_radps, args.steer_deg.to_radians(), args.mu) {
        Ok(op) => op,
        Err(e) => {
            eprintln!("observer-analysis: invalid operating point: {e}");
            return ExitCode::from(2);
        }
    };
    let a = elementary::hypot(op.inputs.ax_mps2, op.inputs.ay_mps2);
    println!(
        "operating point: vx {:.2} m/s, yaw rate {:.3} rad/s, steer {:.2} deg, mu {:.2} -> vy {:.3} m/s, |a| {:.2} m/s2 = {:.2} of mu g",
        vx,
        args.yaw_rate_radps,
        args.steer_deg,
        args.mu,
        op.vy_mps,
        a,
        a / (args.mu * p.g_mps2)
    );
    for mode in &args.modes {
        print_linearization(&linearize(&Params { estimator: *mode, ..p }, &op));
    }
    let t1 = theorem1(&p, args.force_rate_nps, 1.0);
    println!(
        "force observer, Theorem 1 for |dFx/dt| <= {:.0} N/s: b1 = {:.1}, b2 = {:.1}; need k1 > {:.1} (have {}), k2 > {:.2} (have {}), k3 > 0 (have {}), k4 > 0 (have {}): {}",
        args.force_rate_nps,
        t1.b1,
        t1.b2,
        t1.k1_min,
        p.k1,
        t1.k2_min,
        p.k2,
        p.k3,
        p.k4,
        if t1.satisfied { "satisfied" } else { "NOT satisfied" }
    );
    println!(
        "  these gains cover |dFx/dt| up to {:.0} N/s (k1 condition); sliding persists up to {:.0} N/s (k3 > |rho'|)",
        t1.max_force_rate_nps, t1.sliding_force_rate_nps
    );
    if t1.satisfied {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
