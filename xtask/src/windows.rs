//! The win64 binaries (x86_64-pc-windows-gnu, linked by MinGW-w64) and their test under
//! Wine: finding the toolchain, installing it for `cargo xtask test`, and running the C-ABI
//! suites built for Windows with Wine as the cargo runner.

use crate::run::{cargo_binary, run, workspace_root};
use std::path::PathBuf;
use std::process::Command;

pub const TARGET: &str = "x86_64-pc-windows-gnu";
const LINKER: &str = "x86_64-w64-mingw32-gcc";
const DEBIAN_PACKAGES: [&str; 2] = ["gcc-mingw-w64-x86-64", "wine64"];
/// The Windows test binaries are debug builds: a minute quicker to build than release,
/// and with overflow checks on; the DLLs they load from fmu/*.fmu are the release build.
const PROFILE_DIR: &str = "debug";

fn succeeds(command: &mut Command) -> bool {
    command
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn rust_target_installed() -> bool {
    Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).lines().any(|l| l.trim() == TARGET))
}

/// Why the win64 binaries cannot be built here, or None when they can.
pub fn missing_toolchain() -> Option<String> {
    let mut missing = Vec::new();
    if !rust_target_installed() {
        missing.push(format!("the Rust target {TARGET} (`rustup target add {TARGET}`)"));
    }
    if !succeeds(Command::new(LINKER).arg("--version")) {
        missing.push(format!(
            "the MinGW-w64 linker {LINKER} (Debian package {})",
            DEBIAN_PACKAGES[0]
        ));
    }
    (!missing.is_empty()).then(|| missing.join(" and "))
}

/// Installs what the win64 build and its Wine test need: the rustup target and the Debian
/// packages (MinGW-w64, Wine), as root or through passwordless sudo.
pub fn install_toolchain() -> Result<(), String> {
    if !rust_target_installed() {
        run(Command::new("rustup").args(["target", "add", TARGET]))?;
    }
    let have_wine = succeeds(Command::new("wine").arg("--version"));
    if succeeds(Command::new(LINKER).arg("--version")) && have_wine {
        return Ok(());
    }
    let root = Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
    let apt = |args: &[&str]| {
        let mut command = if root {
            Command::new("apt-get")
        } else {
            let mut sudo = Command::new("sudo");
            sudo.args(["-n", "apt-get"]);
            sudo
        };
        command.args(args).env("DEBIAN_FRONTEND", "noninteractive");
        run(&mut command)
    };
    apt(&["update", "-qq"])
        .and_then(|()| apt(&[&["install", "-y", "-qq"][..], &DEBIAN_PACKAGES[..]].concat()))
        .map_err(|e| {
            format!(
                "cannot install the Windows toolchain ({e}); install the Debian packages {} by hand",
                DEBIAN_PACKAGES.join(" ")
            )
        })
}

/// Builds every FMU's cdylib for Windows, as shipped (profile `dist`); returns the
/// directory holding the DLLs.
pub fn build_libraries(packages: &[&str]) -> Result<PathBuf, String> {
    let mut args = vec!["build", "--profile", "dist", "--lib", "--target", TARGET];
    for package in packages {
        args.extend(["-p", package]);
    }
    crate::run::cargo(&args)?;
    Ok(workspace_root().join("target").join(TARGET).join("dist"))
}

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
    let deps = root.join("target").join(TARGET).join(PROFILE_DIR).join("deps");
    run(Command::new(LINKER)
        .args(["-shared", "-O2", "-o"])
        .arg(deps.join("bcryptprimitives.dll"))
        .arg(root.join("tests/wine/bcryptprimitives.c"))
        .arg(root.join("tests/wine/bcryptprimitives.def"))
        .arg("-ladvapi32"))?;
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
    let result = run(Command::new(cargo_binary())
        .args(&args)
        .env(
            format!("CARGO_TARGET_{}_RUNNER", TARGET.to_uppercase().replace('-', "_")),
            "wine",
        )
        .env("WINEDEBUG", "-all")
        // Prefer the stand-in beside the binary over Wine's own, incomplete DLL.
        .env("WINEDLLOVERRIDES", "bcryptprimitives=n,b")
        .env("PROPTEST_RNG_SEED", crate::run::PROPTEST_SEED));
    if persistent {
        let _ = Command::new("wineserver").arg("-k").status();
    }
    result
}
