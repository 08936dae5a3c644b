//! observer-replay: runs the observer core offline on logged sensor signals.
//!
//!     observer-replay [--mode paper|extended] INPUTS.csv [OUTPUTS.csv]
//!
//! INPUTS.csv has a header with `time` and the observer's input names (ax, ay, yawRate,
//! delta_fl .. delta_rr, omega_fl .. omega_rr, torque_fl .. torque_rr; missing columns
//! are 0). Row k's values are held from the previous row's time to row k's time, as an
//! FMI master holds inputs over a communication step; the first row holds the inputs at the
//! start time, which seed the estimate (as the FMU's initialization does).
//! The output has `time` and the FMU's output names, one row per input row after the
//! first, with every number printed so that it parses back to the same bits.

use observer::{Estimate, Inputs, Observer, ObserverMode, Params};
use std::io::{BufRead, BufReader, Write};
use std::process::ExitCode;

const USAGE: &str = "usage: observer-replay [--mode paper|extended] INPUTS.csv [OUTPUTS.csv]";
const OUTPUTS: &str = "time,vx_est,vy_est,mu_est,sideslip_est,Fx_est_fl,Fx_est_fr,Fx_est_rl,Fx_est_rr,Fy_est_fl,Fy_est_fr,Fy_est_rl,Fy_est_rr,mu_lower,mu_upper,excitation,mu_informed";

fn column<'a>(inputs: &'a mut Inputs, name: &str) -> Option<&'a mut f64> {
    const WHEELS: [&str; 4] = ["fl", "fr", "rl", "rr"];
    let wheel = |prefix: &str| {
        name.strip_prefix(prefix)
            .and_then(|w| WHEELS.iter().position(|x| *x == w))
    };
    Some(match name {
        "ax" => &mut inputs.ax_mps2,
        "ay" => &mut inputs.ay_mps2,
        "yawRate" => &mut inputs.yaw_rate_radps,
        _ => {
            if let Some(i) = wheel("delta_") {
                &mut inputs.delta_rad[i]
            } else if let Some(i) = wheel("omega_") {
                &mut inputs.omega_radps[i]
            } else if let Some(i) = wheel("torque_") {
                &mut inputs.torque_nm[i]
            } else {
                return None;
            }
        }
    })
}

fn row(t: f64, e: &Estimate) -> String {
    let mut fields = vec![t, e.vx_mps, e.vy_mps, e.mu, e.sideslip_rad];
    fields.extend(e.fx_n);
    fields.extend(e.fy_n);
    fields.extend([e.mu_lower, e.mu_upper, e.excitation, f64::from(u8::from(e.mu_informed))]);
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
                params.mode = match it.next().map(String::as_str) {
                    Some("paper") => ObserverMode::Paper,
                    Some("extended") => ObserverMode::Extended,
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
    let mut probe = Inputs::default();
    if let Some(unknown) = names.iter().find(|n| *n != "time" && column(&mut probe, n).is_none()) {
        return Err(format!("{input}: column \"{unknown}\" is not an observer input"));
    }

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
        let mut inputs = Inputs::default();
        for (name, &v) in names.iter().zip(&values) {
            if let Some(slot) = column(&mut inputs, name) {
                *slot = v;
            }
        }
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
