//! observer-replay: runs the observer core offline on logged sensor signals.
//!
//!     observer-replay [--mode paper|extended] INPUTS.csv [OUTPUTS.csv]
//!
//! INPUTS.csv has a header with `time` and the observer's input names (ax, ay, yawRate,
//! delta_fl .. delta_rr, omega_fl .. omega_rr, torque_fl .. torque_rr; missing columns
//! keep their XML start values, 0). Row k's values are held from the previous row's time
//! to row k's time, as an FMI master holds inputs over a communication step; the first row holds the inputs at the
//! start time, which seed the estimate (as the FMU's initialization does).
//! The output has `time` and the FMU's output names, one row per input row after the
//! first, with every number printed so that it parses back to the same bits.

use fmi2::Values;
use observer::{Estimate, Estimator, Observer, Params};
use std::io::{BufRead, BufReader, Write};
use std::process::ExitCode;
use velocity_friction_observer::{inputs_from, md};

const USAGE: &str = "usage: observer-replay [--mode paper|extended] INPUTS.csv [OUTPUTS.csv]";
const OUTPUTS: &str = "time,vx_est,vy_est,mu_est,sideslip_est,Fx_est_fl,Fx_est_fr,Fx_est_rl,Fx_est_rr,Fy_est_fl,Fy_est_fr,Fy_est_rl,Fy_est_rr,mu_lower,mu_upper,excitation,mu_informed,ay_bias_est,cyFactor_est,mu_est_left,mu_lower_left,mu_upper_left,mu_est_right,mu_lower_right,mu_upper_right";

/// The value-store position of the observer input called `name` in the FMU's XML.
fn input_index(name: &str) -> Option<usize> {
    md::INFO
        .by_name(name)
        .filter(|v| v.causality == fmi2::Causality::Input && v.base_type == fmi2::BaseType::Real)
        .map(|v| v.index)
}

fn row(t: f64, e: &Estimate) -> String {
    let mut fields = vec![t, e.vx_mps, e.vy_mps, e.mu, e.sideslip_rad];
    fields.extend(e.fx_n);
    fields.extend(e.fy_n);
    fields.extend([
        e.mu_lower,
        e.mu_upper,
        e.excitation,
        f64::from(u8::from(e.mu_informed)),
        e.ay_bias_mps2,
        e.cy_factor,
    ]);
    for side in &e.sides {
        fields.extend([side.mu, side.mu_lower, side.mu_upper]);
    }
    fields.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",")
}

fn run(args: &[String]) -> Result<(), String> {
    let mut params = Params::default();
    let mut files = Vec::new();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            "--mode" => {
                params.estimator = match it.next().map(String::as_str) {
                    Some("paper") => Estimator::Paper,
                    Some("extended") => Estimator::Ekf,
                    other => return Err(format!("--mode takes paper or extended, not {other:?}")),
                }
            }
            _ if arg.starts_with('-') => return Err(format!("unknown option {arg}\n{USAGE}")),
            _ => files.push(arg.clone()),
        }
    }
    let (input, output) = match files.as_slice() {
        [i] => (i, None),
        [i, o] => (i, Some(o)),
        _ => return Err(USAGE.into()),
    };
    let file = std::fs::File::open(input).map_err(|e| format!("cannot open {input}: {e}"))?;
    let mut lines = BufReader::new(file).lines();
    let header = lines
        .next()
        .ok_or(format!("{input} is empty"))?
        .map_err(|e| format!("{input}: {e}"))?;
    let names: Vec<String> = header
        .split(',')
        .map(|s| s.trim().trim_matches('"').to_string())
        .collect();
    let time_col = names
        .iter()
        .position(|n| n == "time")
        .ok_or(format!("{input}: the header has no time column"))?;
    let columns = names
        .iter()
        .map(|n| match (n.as_str(), input_index(n)) {
            ("time", _) => Ok(None),
            (_, Some(index)) => Ok(Some(index)),
            _ => Err(format!("{input}: column \"{n}\" is not an observer input")),
        })
        .collect::<Result<Vec<_>, _>>()?;
    // Inputs without a column keep their XML start values, as in the FMU.
    let mut store = Values::from_starts(&md::INFO);

    let mut observer = Observer::new(params).map_err(|e| e.to_string())?;
    let mut out = String::from(OUTPUTS);
    out.push('\n');
    let mut previous_t: Option<f64> = None;
    for (n, line) in lines.enumerate() {
        let line = line.map_err(|e| format!("{input}: {e}"))?;
        let line_no = n + 2;
        let values = line
            .split(',')
            .enumerate()
            .map(|(i, s)| {
                s.trim().parse::<f64>().map_err(|_| {
                    format!(
                        "{input}:{line_no}: column {}: \"{s}\" is not a number",
                        names.get(i).map_or("?", |s| s)
                    )
                })
            })
            .collect::<Result<Vec<f64>, String>>()?;
        if values.len() != names.len() {
            return Err(format!(
                "{input}:{line_no}: {} fields, the header has {}",
                values.len(),
                names.len()
            ));
        }
        for (column, &v) in columns.iter().zip(&values) {
            if let Some(index) = column {
                store.real[*index] = v;
            }
        }
        let inputs = inputs_from(&store);
        let t = values[time_col];
        if previous_t.is_none() {
            // as the FMU does with the inputs set in initialization mode
            observer
                .seed_from(&inputs)
                .map_err(|e| format!("{input}:{line_no}: {e}"))?;
        }
        if let Some(t0) = previous_t {
            observer
                .step(&inputs, t - t0)
                .map_err(|e| format!("{input}:{line_no}: {e}"))?;
            out.push_str(&row(t, &observer.estimate()));
            out.push('\n');
        }
        previous_t = Some(t);
    }
    match output {
        Some(path) => std::fs::write(path, out).map_err(|e| format!("cannot write {path}: {e}")),
        None => std::io::stdout().write_all(out.as_bytes()).map_err(|e| e.to_string()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("observer-replay: {e}");
            ExitCode::FAILURE
        }
    }
}
