//! Running cargo, Python and the checks CI relies on.

use std::path::{Path, PathBuf};
use std::process::Command;

pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the workspace")
        .to_path_buf()
}

pub fn run(command: &mut Command) -> Result<(), String> {
    let shown = format!("{command:?}");
    let status = command
        .current_dir(workspace_root())
        .status()
        .map_err(|e| format!("cannot run {shown}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{shown} failed ({status})"))
    }
}

pub const PROPTEST_SEED: &str = "20261214";

pub fn cargo_binary() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())
}

pub fn cargo(args: &[&str]) -> Result<(), String> {
    run(Command::new(cargo_binary()).args(args))
}

/// The Python environment of the fmpy suite and the campaign runner: .venv with the pinned
/// packages of tests/python/requirements.txt and campaign/requirements.txt, and the
/// campaign package itself (editable). Only python3 (3.11) is assumed.
fn python_venv() -> Result<PathBuf, String> {
    let venv = Venv {
        dir: ".venv",
        requirements: &["tests/python/requirements.txt", "campaign/requirements.txt"],
        editable: Some("campaign"),
    };
    venv.ensure()?;
    Ok(venv.bin("python"))
}

/// A Python virtual environment of the workspace with pinned packages, created when missing
/// and brought up to date when a pin changed (a stamp holds what was installed).
pub struct Venv {
    /// Relative to the workspace root.
    pub dir: &'static str,
    pub requirements: &'static [&'static str],
    /// A package of the workspace installed editable, without its dependencies (they are
    /// pinned in the requirements).
    pub editable: Option<&'static str>,
}

impl Venv {
    pub fn bin(&self, program: &str) -> PathBuf {
        workspace_root().join(self.dir).join("bin").join(program)
    }

    pub fn ensure(&self) -> Result<(), String> {
        let root = workspace_root();
        let python = self.bin("python");
        let stamp = root.join(self.dir).join("requirements.installed");
        let mut wanted = String::new();
        let pyproject = self.editable.map(|dir| format!("{dir}/pyproject.toml"));
        for file in self.requirements.iter().copied().chain(pyproject.as_deref()) {
            let path = root.join(file);
            wanted += &std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        }
        if std::fs::read_to_string(&stamp).ok().as_deref() == Some(wanted.as_str()) && python.exists() {
            return Ok(());
        }
        if !python.exists() {
            run(Command::new("python3").args(["-m", "venv", self.dir]))?;
        }
        let pip = |args: &[&str]| {
            run(Command::new(&python)
                .args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check"])
                .args(args))
        };
        let mut requirements = Vec::new();
        for file in self.requirements {
            requirements.extend(["-r", file]);
        }
        pip(&requirements)?;
        if let Some(dir) = self.editable {
            pip(&["--no-deps", "-e", dir])?;
        }
        std::fs::write(&stamp, wanted).map_err(|e| format!("{}: {e}", stamp.display()))
    }
}

/// `cargo xtask campaign [FILE] [--runs N] [--workers N] [--scheduler ADDR] [--out DIR]
/// [--seed S]`: packages the FMUs, builds the bench and runs the campaign on Dask
/// (campaign/, docs/campaigns.md).
pub fn campaign(args: &[String]) -> Result<(), String> {
    crate::package::package_all()?;
    cargo(&["build", "--release", "-p", "bench", "--bin", "bench"])?;
    let python = python_venv()?;
    run(Command::new(python).args(["-m", "vfo_campaign"]).args(args))
}

pub fn test_all() -> Result<(), String> {
    let mut phases = Phases::default();
    phases.time("format, generated docs, figures", || {
        cargo(&["fmt", "--all", "--check"])?;
        crate::package::update_variable_docs(true)?;
        crate::figures::update(&workspace_root(), true)
    })?;
    phases.time("clippy", || {
        cargo(&["clippy", "--workspace", "--all-targets", "--", "-D", "warnings"])
    })?;
    // The win64, aarch64 and macOS binaries are part of the archives CI checks: install
    // what builds (and, but for macOS, runs) them.
    phases.time("toolchains", || {
        crate::cross::WINDOWS.install_toolchain()?;
        crate::cross::ARM_LINUX.install_toolchain()?;
        crate::macos::install_targets()
    })?;
    phases.time("packaging, every platform", || {
        crate::package::package_all().map(|_| ())
    })?;
    // A fixed seed makes the property tests the same bounded, deterministic check on every
    // run (`cargo test` without it explores new cases each time).
    phases.time("cargo test --workspace --release", || {
        run(Command::new(cargo_binary())
            .args(["test", "--workspace", "--release"])
            .env("PROPTEST_RNG_SEED", PROPTEST_SEED))
    })?;
    phases.time("valgrind memcheck", memcheck)?;
    let fmus = crate::package::fmus()?;
    let packages = crate::package::packages(&fmus);
    phases.time("C-ABI suites under Wine", || crate::windows::test_under_wine(&packages))?;
    phases.time("C-ABI suites under qemu", || crate::arm::test_under_qemu(&packages))?;
    phases.time(
        "the same bits on every platform",
        crate::same_bits::same_digests_everywhere,
    )?;
    // The fmpy suite compares the FMU with the core run by this tool.
    phases.time("Python suites", || {
        cargo(&["build", "--release", "-p", "observer-replay"])?;
        let python = python_venv()?;
        run(Command::new(python).args(["-m", "pytest", "-q", "tests/python"]))
    })?;
    phases.report();
    println!("all checks passed");
    Ok(())
}

/// How long each phase of `cargo xtask test` took, for the log: where CI's time goes.
#[derive(Default)]
struct Phases {
    done: Vec<(&'static str, std::time::Duration)>,
}

impl Phases {
    fn time(&mut self, name: &'static str, phase: impl FnOnce() -> Result<(), String>) -> Result<(), String> {
        let start = std::time::Instant::now();
        let result = phase();
        self.done.push((name, start.elapsed()));
        result
    }

    fn report(&self) {
        let total: std::time::Duration = self.done.iter().map(|(_, d)| *d).sum();
        for (name, duration) in &self.done {
            println!("xtask: {:>6.0} s  {name}", duration.as_secs_f64());
        }
        println!("xtask: {:>6.0} s  in all", total.as_secs_f64());
    }
}

/// Memory: a Rust importer run of both packaged FMUs (dlopen, full life cycle, error
/// paths, FMU state, instantiate/free cycles) under valgrind memcheck, which must report
/// no invalid access and nothing definitely lost; then 10,000 cycles without valgrind,
/// which must not grow the resident set (the workload asserts it). About a minute.
fn memcheck() -> Result<(), String> {
    cargo(&["build", "--release", "-p", "fmi2-harness", "--example", "memcheck"])?;
    let binary = workspace_root().join("target/release/examples/memcheck");
    run(Command::new("valgrind")
        .args([
            "--quiet",
            "--error-exitcode=99",
            "--leak-check=full",
            "--errors-for-leak-kinds=definite",
            "--show-leak-kinds=definite",
        ])
        .arg(&binary)
        .arg("200"))?;
    run(Command::new(&binary).args(["10000", "--check-growth"]))
}

/// The main job: package every FMU and the .ssp, then the bench's default run (the paper's
/// J-turn in both observer modes: metrics on stdout, CSV and PNG under results/). Extra
/// arguments go to the bench, e.g. `cargo xtask demo run 5.3`.
pub fn demo(args: &[String]) -> Result<(), String> {
    crate::package::package_all()?;
    let mut command = vec!["run", "--release", "-p", "bench", "--bin", "bench", "--"];
    command.extend(args.iter().map(String::as_str));
    cargo(&command)
}
