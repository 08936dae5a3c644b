//! The win64 binaries' test under Wine: the C-ABI suites built for Windows
//! (x86_64-pc-windows-gnu, linked by MinGW-w64; `cross.rs` finds and installs the
//! toolchain) with Wine as the cargo runner.

use crate::cross::WINDOWS;
use crate::run::{cargo_binary, run, workspace_root};
use std::path::Path;
use std::process::Command;

pub const TARGET: &str = WINDOWS.target;
const LINKER: &str = WINDOWS.linker;
/// The Windows test binaries are debug builds: a minute quicker to build than release,
/// and with overflow checks on; the DLLs they load from fmu/*.fmu are the shipped build.
const PROFILE_DIR: &str = "debug";

/// The C-ABI suite of every FMU (linked in, and on the packaged win64 DLL loaded from
/// fmu/*.fmu), built for Windows and run under Wine, with the ProcessPrng stand-in of
/// tests/wine beside the test binaries.
pub fn test_under_wine(packages: &[&str]) -> Result<(), String> {
    let root = workspace_root();
    let mut args = vec!["test", "--target", TARGET];
    for package in packages {
        args.extend(["-p", package]);
    }
    args.extend(["--test", "c_abi"]);
    crate::run::cargo(&[&args[..], &["--no-run"]].concat())?;
    prng_stand_in(&root.join("target").join(TARGET).join(PROFILE_DIR).join("deps"))?;
    // One wineserver for every test binary: left alone, each binary's server lingers 3 s
    // after it and exits, and a binary that connects while it does fails with "wine client
    // error: recvmsg: Connection reset by peer" (seen in CI). Where the command is missing
    // the suites run as before.
    // A prefix that Wine updates on its first use restarts the server meanwhile (the CI log
    // shows "wine: failed to open ... rundll32.exe" just before a reset): update it first,
    // alone, and wait for that server to exit.
    let _ = Command::new("wineboot")
        .arg("-u")
        .env("WINEDEBUG", "-all")
        .stderr(std::process::Stdio::null())
        .status();
    let _ = Command::new("wineserver").arg("-w").status();
    let persistent = Command::new("wineserver").arg("-p").status().is_ok_and(|s| s.success());
    let result =
        run(under_wine(Command::new(cargo_binary()).args(&args)).env("PROPTEST_RNG_SEED", crate::run::PROPTEST_SEED));
    if persistent {
        let _ = Command::new("wineserver").arg("-k").status();
    }
    result
}

/// Builds tests/wine's ProcessPrng stand-in (Wine's bcryptprimitives.dll lacks it and
/// Rust's std needs it) into the directory of the Windows binaries that will run.
pub fn prng_stand_in(dir: &Path) -> Result<(), String> {
    let root = workspace_root();
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    run(Command::new(LINKER)
        .args(["-shared", "-O2", "-o"])
        .arg(dir.join("bcryptprimitives.dll"))
        .arg(root.join("tests/wine/bcryptprimitives.c"))
        .arg(root.join("tests/wine/bcryptprimitives.def"))
        .arg("-ladvapi32"))
}

/// A cargo command whose Windows binaries run under Wine, with the stand-in preferred.
pub fn under_wine(cargo: &mut Command) -> &mut Command {
    cargo
        .env(
            format!("CARGO_TARGET_{}_RUNNER", TARGET.to_uppercase().replace('-', "_")),
            "wine",
        )
        .env("WINEDEBUG", "-all")
        // Prefer the stand-in beside the binary over Wine's own, incomplete DLL.
        .env("WINEDLLOVERRIDES", "bcryptprimitives=n,b")
}
