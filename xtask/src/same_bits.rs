//! One scenario, one output on every platform: the bench, built for each platform this
//! machine can run, simulates every scenario in both observer modes on that platform's
//! shipped binaries (linux64 natively, win64 under Wine, aarch64-linux from the FMI 3.0
//! archives under qemu) and prints a digest of every bit of every signal (`bench
//! digests`); the lists must be equal. The master runs on the platform too, so what is
//! compared is the whole co-simulation, as a user there runs it.

use crate::cross::{ARM_LINUX, WINDOWS};
use crate::run::{cargo_binary, workspace_root};
use std::process::Command;

/// The digest lists of every platform, compared with the native one.
pub fn same_digests_everywhere() -> Result<(), String> {
    let native = digests(&mut cargo_run(None, Profile::Release, &[]))?;
    // Each bench build shares its dependencies with the C-ABI suites of its platform: a
    // debug build for Windows, a release one for ARM (the FMUs are the shipped builds).
    let debug = workspace_root().join("target").join(WINDOWS.target).join("debug");
    let mut platforms = vec![("win64 under Wine", {
        crate::windows::prng_stand_in(&debug)?;
        let mut command = cargo_run(Some(WINDOWS.target), Profile::Debug, &[]);
        crate::windows::under_wine(&mut command);
        digests(&mut command)?
    })];
    // qemu is the runner .cargo/config.toml names; FMI 2.0 has no ARM platform.
    platforms.push((
        "aarch64-linux under qemu",
        digests(&mut cargo_run(
            Some(ARM_LINUX.target),
            Profile::Release,
            &["--fmi", "3"],
        ))?,
    ));
    for (platform, lines) in &platforms {
        let differing: Vec<String> = native
            .lines()
            .zip(lines.lines())
            .filter(|(a, b)| a != b)
            .map(|(a, b)| format!("linux64 {a} / {platform} {b}"))
            .collect();
        if !differing.is_empty() || native.lines().count() != lines.lines().count() {
            return Err(format!(
                "{platform} gives other outputs than linux64 in {} of {} runs (first: {:?})",
                differing
                    .len()
                    .max(native.lines().count().abs_diff(lines.lines().count())),
                native.lines().count(),
                differing.first()
            ));
        }
        println!(
            "{platform}: the same {} output digests as linux64",
            lines.lines().count()
        );
    }
    Ok(())
}

#[derive(PartialEq)]
enum Profile {
    Debug,
    Release,
}

/// `cargo run` of the bench's `digests` for a target, or for this machine.
fn cargo_run(target: Option<&str>, profile: Profile, bench_args: &[&str]) -> Command {
    let mut command = Command::new(cargo_binary());
    command.args(["run", "--quiet", "-p", "bench", "--bin", "bench"]);
    if profile == Profile::Release {
        command.arg("--release");
    }
    if let Some(target) = target {
        command.args(["--target", target]);
    }
    command.arg("--").args(bench_args).arg("digests");
    command
}

/// The digest lines a command prints, one per run, without Windows' carriage returns (its
/// progress on stderr is shown only when it fails).
fn digests(command: &mut Command) -> Result<String, String> {
    let shown = format!("{command:?}");
    let out = command
        .current_dir(workspace_root())
        .output()
        .map_err(|e| format!("cannot run {shown}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "{shown} failed ({}):\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let text = String::from_utf8_lossy(&out.stdout).replace('\r', "");
    if text.lines().count() == 0 {
        return Err(format!("{shown} printed no digest"));
    }
    Ok(text)
}
