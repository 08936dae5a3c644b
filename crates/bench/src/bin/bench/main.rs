//! `bench`: the co-simulation bench's command line. See `bench --help`.
//!
//! Exit codes: 0 success; 1 a run failed while stepping (FMU error, I/O); 2 bad input
//! (usage, scenario file, SSP, FMU, connections, parameters); 3 `--check` found the floors
//! differ from the known-shortfall list.

mod commands;

use bench::variant::Mode;
use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "bench",
    version,
    about = "Co-simulation bench: VehiclePlant.fmu drives VelocityFrictionObserver.fmu through the FMI 2.0 or FMI 3.0 C API",
    long_about = "Co-simulation bench: couples the FMUs of an SSP archive (default fmu/ObserverBench.ssp, or its FMI 3.0 twin \
fmu/fmi3/ObserverBench.ssp with --fmi 3, both written by `cargo xtask fmu`), plays scenario files (scenarios/*.toml) into it and scores the observer against the plant's truth.\n\n\
Without a command it runs the paper's J-turn (5.4) in both observer modes, prints the metrics and writes CSV and PNG \
files under results/.\n\n\
Exit codes: 0 ok, 1 a run failed, 2 bad input (usage, scenario, SSP, connection), 3 the floors differ from the known-shortfall list (floors --check)."
)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Benchmark: wall time of a 20 s J-turn at the communication step, and the share of it
    /// spent inside each FMU
    #[arg(long)]
    bench: bool,
    /// Repetitions of the benchmark run (the fastest is reported beside the median)
    #[arg(long, default_value_t = 5, requires = "bench")]
    repeat: usize,
    /// Exit with code 3 if the missed floors differ from the known list (floors:
    /// known-shortfalls.toml; dispersion: known-dispersion-misses.txt)
    #[arg(long, global = true)]
    check: bool,
    /// Worker threads for sweeps
    #[arg(long, global = true)]
    jobs: Option<usize>,
    #[command(flatten)]
    common: Common,
}

#[derive(clap::Args, Clone)]
pub struct Common {
    /// The system to simulate (SSP archive) [default: fmu/ObserverBench.ssp, or
    /// fmu/fmi3/ObserverBench.ssp with --fmi 3]. Each FMU in it runs through the importer of
    /// the standard its modelDescription.xml declares.
    #[arg(long, global = true)]
    ssp: Option<PathBuf>,
    /// Which archives of the bench system to run: the FMI 2.0 ones (fmu/) or the FMI 3.0
    /// ones (fmu/fmi3/), both written by `cargo xtask fmu`; not with --ssp, whose FMUs
    /// say their standard themselves
    #[arg(long, global = true, value_enum, default_value = "2", conflicts_with = "ssp")]
    fmi: FmiArg,
    /// Directory of the scenario files
    #[arg(long, global = true, default_value = "scenarios")]
    scenario_dir: PathBuf,
    /// Where CSV, PNG and Markdown files go
    #[arg(long, global = true, default_value = "results")]
    out: PathBuf,
    /// Communication step [s]
    #[arg(long, global = true, default_value_t = 1e-3)]
    step: f64,
    /// Simulate this long instead of the scenario's duration [s]
    #[arg(long, global = true)]
    duration: Option<f64>,
    /// Apply the parameters of a file (a `title` and a `[parameters]` table as in a scenario
    /// file), e.g. --parameters sensors/production-esc.toml (repeatable; after the
    /// scenario's, before --set)
    #[arg(long = "parameters", global = true, value_name = "FILE")]
    parameter_files: Vec<PathBuf>,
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
pub enum FmiArg {
    #[value(name = "2")]
    Fmi2,
    #[value(name = "3")]
    Fmi3,
}

impl Common {
    /// The SSP to open: --ssp, else the bench system of the chosen standard.
    pub fn ssp(&self) -> PathBuf {
        self.ssp.clone().unwrap_or_else(|| {
            PathBuf::from(match self.fmi {
                FmiArg::Fmi2 => "fmu/ObserverBench.ssp",
                FmiArg::Fmi3 => "fmu/fmi3/ObserverBench.ssp",
            })
        })
    }
}

#[derive(Clone, Copy, ValueEnum)]
pub enum ModeArg {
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
pub enum Command {
    /// Run scenarios (by id, file stem or path) and print their metrics
    Run {
        /// Scenario ids (5.4), file stems (5.4-j-turn) or paths to .toml files
        #[arg(required = true, value_name = "SCENARIO")]
        names: Vec<String>,
        #[arg(long, value_enum, default_value = "both")]
        mode: ModeArg,
        /// Initial friction estimate of the observer
        #[arg(long)]
        mu_init: Option<f64>,
        /// Mirrored run: the steering negated and the left and right road swapped
        #[arg(long)]
        mirror: bool,
        /// Also write every run's metrics to this JSON file (a list of {scenario, variant,
        /// metrics}), full precision
        #[arg(long, value_name = "FILE")]
        metrics: Option<PathBuf>,
    },
    /// The campaign runner's worker: runs described by JSON lines on stdin ({"id",
    /// "scenario", "mode", "mu_init", "mirror", "set": {"Plant.mass": 1800}}), one JSON line
    /// per run on stdout as soon as it ends ({"id", "scenario", "metrics"} or {"id", "error"})
    Batch,
    /// Every scenario in both modes: CSV and PNG per run, results/summary.md
    All,
    /// Every scenario in both modes, one line per run on stdout: `scenario mode digest`,
    /// a hash of every bit of every recorded signal. The same system gives the same lines
    /// on every platform it runs on (`cargo xtask test` compares linux64, win64 under Wine
    /// and aarch64-linux under qemu)
    Digests,
    /// The floor matrix (extended mode, mu_init 0.5 and 1.0, both directions) against the
    /// known-shortfall list; results/floors.md
    Floors {
        /// The known-shortfall list to compare with
        #[arg(long, default_value = "crates/bench/known-shortfalls.toml")]
        shortfalls: PathBuf,
        /// Rewrite the list from this run's misses (keeps the reasons already written)
        #[arg(long)]
        write_shortfalls: bool,
    },
    /// Floor matrix in both modes plus observer Cy, m, Iz, tire C and E off by ±20 %; results/robustness.md
    Robustness,
    /// Dispersion campaign: N cars drawn around the nominal plant within the observer's
    /// declared uncertainties (and the Magic Formula's curvature, which it does not
    /// declare), each over every turning and braking scenario;
    /// results/dispersion/{summary.md, runs.csv, coverage-vs-use.png}
    Dispersion {
        /// Number of cars
        #[arg(long, default_value_t = 20)]
        cars: usize,
        /// Seed of the draw: the same seed gives the same cars and the same table
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// The known-miss list that --check compares with
        #[arg(long, default_value = "crates/bench/known-dispersion-misses.txt")]
        known_misses: PathBuf,
        /// Run only these cars of the draw (indices as in runs.csv, comma-separated): the
        /// same cars as in the full campaign with this seed, to look at one again
        #[arg(long = "car", value_delimiter = ',', value_name = "INDEX")]
        only_cars: Vec<usize>,
        /// Run only these scenarios (ids or file stems, comma-separated)
        #[arg(long, value_delimiter = ',', value_name = "ID")]
        scenarios: Vec<String>,
        /// Tell the observer wrong values instead of dispersing the car: the plant stays
        /// the nominal car, the observer is told each declared parameter off by a draw of
        /// its declared spread (as a datasheet is off); a preset's sensor spreads stay the
        /// car's
        #[arg(long)]
        told_wrong: bool,
    },
    /// Step latency for HIL budgets: each component's time per communication step (read
    /// outputs, set inputs, fmi2DoStep) over STEPS steps of a steady turn (5.1) and of the
    /// J-turn (5.4), extended mode: p50, p99, p99.9 and max, and each FMU's instructions per
    /// step under callgrind; results/latency.md
    Latency {
        /// Steps per scenario and component (whole runs, back to back)
        #[arg(long, default_value_t = 1_000_000)]
        steps: usize,
        /// Scenarios to measure (ids, file stems or paths)
        #[arg(long, value_delimiter = ',', default_value = "5.1,5.4")]
        scenarios: Vec<String>,
        /// Skip the instruction counts (one run of each scenario under valgrind's callgrind)
        #[arg(long)]
        no_instructions: bool,
    },
    /// List the scenario files
    List,
}

/// A failure and the exit code it maps to.
pub struct Failure {
    pub code: u8,
    pub message: String,
}

fn main() -> ExitCode {
    #[cfg(unix)]
    // SAFETY: called first, before any thread starts; SIG_DFL is a valid disposition.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let common = &cli.common;
    let result = match &cli.command {
        _ if cli.bench => commands::benchmark(common, cli.repeat),
        Some(Command::All) => commands::all(common, cli.jobs),
        Some(Command::Digests) => commands::digests(common, cli.jobs),
        Some(Command::Floors {
            shortfalls,
            write_shortfalls,
        }) => commands::floors(common, cli.jobs, shortfalls, *write_shortfalls, cli.check),
        Some(Command::Robustness) => commands::robustness(common, cli.jobs),
        Some(Command::Dispersion {
            cars,
            seed,
            known_misses,
            only_cars,
            scenarios,
            told_wrong,
        }) => commands::dispersion(
            common,
            cli.jobs,
            &commands::DispersionSelection {
                cars: *cars,
                seed: *seed,
                only_cars,
                scenarios,
                drawn: if *told_wrong {
                    bench::dispersion::Drawn::Observer
                } else {
                    bench::dispersion::Drawn::Plant
                },
            },
            cli.check.then_some(known_misses.as_path()),
        ),
        None => commands::run_scenarios(common, &["5.4".into()], &Mode::BOTH, None, false, None),
        Some(Command::Run {
            names,
            mode,
            mu_init,
            mirror,
            metrics,
        }) => commands::run_scenarios(common, names, &mode.modes(), *mu_init, *mirror, metrics.as_deref()),
        Some(Command::Batch) => commands::batch(common),
        Some(Command::Latency {
            steps,
            scenarios,
            no_instructions,
        }) => commands::latency(common, scenarios, *steps, !*no_instructions),
        Some(Command::List) => commands::list(common),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("bench: error: {}", failure.message);
            ExitCode::from(failure.code)
        }
    }
}
