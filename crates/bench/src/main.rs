//! `bench`: the co-simulation bench's command line. See `bench --help`.
//!
//! Exit codes: 0 success; 1 a run failed (FMU error, I/O); 2 bad input (usage, scenario
//! file, SSP, connections); 3 the runs completed but `--check` found a floor missed.

use bench::runner::{Run, run};
use bench::scenario::Scenario;
use bench::ssp::Ssp;
use bench::variant::{Mode, Options, Variant};
use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "bench",
    version,
    about = "Co-simulation bench: VehiclePlant.fmu drives VelocityFrictionObserver.fmu through the FMI 2.0 C API",
    long_about = "Co-simulation bench: couples the FMUs of an SSP archive (default fmu/ObserverBench.ssp, written by \
`cargo xtask fmu`), plays scenario files (scenarios/*.toml) into it and scores the observer against the plant's truth.\n\n\
Without a command it runs the paper's J-turn (5.4) in both observer modes, prints the metrics and writes CSV and PNG \
files under results/.\n\n\
Exit codes: 0 ok, 1 a run failed, 2 bad input (usage, scenario, SSP, connection), 3 a floor was missed (--check)."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    common: Common,
}

#[derive(clap::Args, Clone)]
struct Common {
    /// The system to simulate (SSP archive)
    #[arg(long, global = true, default_value = "fmu/ObserverBench.ssp")]
    ssp: PathBuf,
    /// Directory of the scenario files
    #[arg(long, global = true, default_value = "scenarios")]
    scenarios: PathBuf,
    /// Where CSV, PNG and Markdown files go
    #[arg(long, global = true, default_value = "results")]
    out: PathBuf,
    /// Communication step [s]
    #[arg(long, global = true, default_value_t = 1e-3)]
    step: f64,
    /// Simulate this long instead of the scenario's duration [s]
    #[arg(long, global = true)]
    duration: Option<f64>,
    /// Set a parameter, e.g. --set Observer.Cy=23220 (repeatable; applied last)
    #[arg(long = "set", global = true, value_name = "COMPONENT.VAR=VALUE")]
    set: Vec<String>,
    /// Use another FMU for a component, e.g. --replace Plant=my_plant.fmu
    #[arg(long, global = true, value_name = "COMPONENT=FMU")]
    replace: Vec<String>,
    /// Skip the PNG plots
    #[arg(long, global = true)]
    no_plot: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum ModeArg {
    Paper,
    Extended,
    Both,
}

impl ModeArg {
    fn modes(self) -> Vec<Mode> {
        match self {
            ModeArg::Paper => vec![Mode::Paper],
            ModeArg::Extended => vec![Mode::Extended],
            ModeArg::Both => Mode::BOTH.to_vec(),
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Run scenarios (by id, file stem or path) and print their metrics
    Run {
        #[arg(required = true)]
        scenarios: Vec<String>,
        #[arg(long, value_enum, default_value = "both")]
        mode: ModeArg,
        /// Initial friction estimate of the observer
        #[arg(long)]
        mu_init: Option<f64>,
        /// Right-hand version of the turn (steering negated)
        #[arg(long)]
        mirror: bool,
    },
    /// List the scenario files
    List,
}

fn parse_set(text: &str) -> Result<(String, String, bench::ssp::Value), String> {
    let (key, value) = text
        .split_once('=')
        .ok_or(format!("--set {text}: expected COMPONENT.VAR=VALUE"))?;
    let (component, variable) = key
        .split_once('.')
        .ok_or(format!("--set {text}: expected COMPONENT.VAR=VALUE"))?;
    let value = match value.trim() {
        "true" => bench::ssp::Value::Boolean(true),
        "false" => bench::ssp::Value::Boolean(false),
        v => match v.parse::<i64>() {
            Ok(i) if !v.contains('.') => bench::ssp::Value::Integer(i),
            _ => bench::ssp::Value::Real(
                v.parse()
                    .map_err(|_| format!("--set {text}: \"{v}\" is not a number"))?,
            ),
        },
    };
    Ok((component.into(), variable.into(), value))
}

/// A failure and the exit code it maps to.
struct Failure {
    code: u8,
    message: String,
}

fn input_error(message: String) -> Failure {
    Failure { code: 2, message }
}

fn run_error(message: String) -> Failure {
    Failure { code: 1, message }
}

fn options(common: &Common) -> Result<Options, Failure> {
    let parameters = common
        .set
        .iter()
        .map(|s| parse_set(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(input_error)?;
    let mut replace = std::collections::BTreeMap::new();
    for text in &common.replace {
        let (component, path) = text
            .split_once('=')
            .ok_or(input_error(format!("--replace {text}: expected COMPONENT=FMU")))?;
        replace.insert(component.to_string(), PathBuf::from(path));
    }
    Ok(Options {
        step_s: common.step,
        duration_s: common.duration,
        parameters,
        replace,
    })
}

fn open_ssp(common: &Common) -> Result<Ssp, Failure> {
    Ssp::open(&common.ssp).map_err(input_error)
}

/// Errors found before any FMU steps (names, parameters, connections) are input errors.
fn classify(message: String) -> Failure {
    let input = [
        "has no variable",
        "has no parameter",
        "has no input",
        "SSD line",
        "no such component",
        "is declared",
    ];
    if input.iter().any(|needle| message.contains(needle)) {
        input_error(message)
    } else {
        run_error(message)
    }
}

fn run_scenarios(
    common: &Common,
    names: &[String],
    modes: &[Mode],
    mu_init: Option<f64>,
    mirror: bool,
) -> Result<(), Failure> {
    let scenarios = names
        .iter()
        .map(|n| Scenario::find(&common.scenarios, n))
        .collect::<Result<Vec<_>, _>>()
        .map_err(input_error)?;
    let ssp = open_ssp(common)?;
    let options = options(common)?;
    let mut runs: Vec<Run> = Vec::new();
    for scenario in &scenarios {
        for &mode in modes {
            let variant = Variant {
                mode,
                mu_init,
                mirrored: mirror,
                scale: None,
            };
            let run = run(&ssp, scenario, &variant, &options).map_err(classify)?;
            for path in run.write(&common.out, !common.no_plot).map_err(run_error)? {
                println!("wrote {}", path.display());
            }
            runs.push(run);
        }
    }
    println!();
    println!("{}", bench::report::runs_table(&runs.iter().collect::<Vec<_>>()));
    Ok(())
}

fn list(common: &Common) -> Result<(), Failure> {
    for s in Scenario::load_dir(&common.scenarios).map_err(input_error)? {
        println!(
            "{:<10} {:<28} {}",
            s.id,
            s.file.file_name().and_then(|f| f.to_str()).unwrap_or(""),
            s.title
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let common = &cli.common;
    let result = match &cli.command {
        None => run_scenarios(common, &["5.4".into()], &Mode::BOTH, None, false),
        Some(Command::Run {
            scenarios,
            mode,
            mu_init,
            mirror,
        }) => run_scenarios(common, scenarios, &mode.modes(), *mu_init, *mirror),
        Some(Command::List) => list(common),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("bench: error: {}", failure.message);
            ExitCode::from(failure.code)
        }
    }
}
