//! The project's task runner (the cargo-xtask convention):
//!   cargo xtask fmu    build and package every FMU into fmu/
//!   cargo xtask demo   the main job: package, run the default co-simulation, print the figures, plot
//!   cargo xtask test   everything CI checks: format, lints, Rust tests, packaging, fmpy suite
//!   cargo xtask campaign   a validation campaign on Dask (campaign/)

mod arm;
mod cross;
mod docs;
mod figures;
mod macos;
mod package;
mod run;
mod same_bits;
mod system;
mod windows;
mod zig;

use std::process::ExitCode;

const USAGE: &str = "usage: cargo xtask <command>

commands:
  fmu     build every FMU in release mode: fmu/<modelIdentifier>.fmu and the system fmu/ObserverBench.ssp
  demo    package, then run the default co-simulation (paper's J-turn), print metrics, write the plot
  test    run every check CI runs: fmt, clippy, packaging, cargo test, the C-ABI suites under Wine, the fmpy suite in .venv
  docs    regenerate the variable tables in docs/variables.md from modelDescription/*.xml and
          write the figures of docs/figures.toml into every page that quotes them
  campaign [FILE] [--runs N] [--workers N] [--scheduler tcp://HOST:8786] [--out DIR] [--seed S]
          a validation campaign (default campaigns/dispersion.toml) through the bench on Dask:
          DIR/runs.parquet, DIR/summary.md, plots (docs/campaigns.md)";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") => package::package_all().map(|_| ()),
        Some("demo") => run::demo(&args[1..]),
        Some("test") => run::test_all(),
        Some("docs") => {
            package::update_variable_docs(false).and_then(|()| figures::update(&run::workspace_root(), false))
        }
        Some("campaign") => run::campaign(&args[1..]),
        Some("-h" | "--help" | "help") => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(format!("unknown command \"{other}\"\n\n{USAGE}")),
        None => Err(USAGE.to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}
