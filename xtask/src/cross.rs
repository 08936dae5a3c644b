//! The FMU binaries built for another platform than this machine's: finding the
//! cross toolchain (a rustup target, a Debian linker package, the program that runs the
//! tests), installing it for `cargo xtask test`, and building the shipped libraries.
//! `windows.rs` and `arm.rs` run the C-ABI suites on them (under Wine, under qemu).

use crate::run::{run, workspace_root};
use std::path::PathBuf;
use std::process::Command;

pub struct Cross {
    /// For messages: "Windows", "ARM Linux".
    pub name: &'static str,
    pub target: &'static str,
    pub linker: &'static str,
    /// The Debian packages of the linker (first) and of the test runner.
    pub debian_packages: &'static [&'static str],
    /// The program the tests run under; `--version` tells whether it is installed.
    pub runner: &'static str,
}

pub const WINDOWS: Cross = Cross {
    name: "Windows",
    target: "x86_64-pc-windows-gnu",
    linker: "x86_64-w64-mingw32-gcc",
    debian_packages: &["gcc-mingw-w64-x86-64", "wine64"],
    runner: "wine",
};

/// The linker is named in .cargo/config.toml, with qemu as the runner of the tests.
pub const ARM_LINUX: Cross = Cross {
    name: "ARM Linux",
    target: "aarch64-unknown-linux-gnu",
    linker: "aarch64-linux-gnu-gcc",
    debian_packages: &["gcc-aarch64-linux-gnu", "libc6-dev-arm64-cross", "qemu-user"],
    runner: "qemu-aarch64",
};

fn succeeds(command: &mut Command) -> bool {
    command
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Whether rustup has the standard library of this target.
pub fn rust_target_installed(target: &str) -> bool {
    Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).lines().any(|l| l.trim() == target))
}

impl Cross {
    pub fn rust_target_installed(&self) -> bool {
        rust_target_installed(self.target)
    }

    /// Why the binaries cannot be built here, or None when they can.
    pub fn missing_toolchain(&self) -> Option<String> {
        let mut missing = Vec::new();
        if !self.rust_target_installed() {
            missing.push(format!("the Rust target {0} (`rustup target add {0}`)", self.target));
        }
        if !succeeds(Command::new(self.linker).arg("--version")) {
            missing.push(format!(
                "the linker {} (Debian package {})",
                self.linker, self.debian_packages[0]
            ));
        }
        (!missing.is_empty()).then(|| missing.join(" and "))
    }

    /// Installs what the build and its test need: the rustup target and the Debian
    /// packages, as root or through passwordless sudo.
    pub fn install_toolchain(&self) -> Result<(), String> {
        if !self.rust_target_installed() {
            run(Command::new("rustup").args(["target", "add", self.target]))?;
        }
        let have_runner = succeeds(Command::new(self.runner).arg("--version"));
        if succeeds(Command::new(self.linker).arg("--version")) && have_runner {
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
            .and_then(|()| apt(&[&["install", "-y", "-qq"][..], self.debian_packages].concat()))
            .map_err(|e| {
                format!(
                    "cannot install the {} toolchain ({e}); install the Debian packages {} by hand",
                    self.name,
                    self.debian_packages.join(" ")
                )
            })
    }

    /// Builds every FMU's cdylib, as shipped (profile `dist`); returns the directory that
    /// holds them.
    fn build_libraries(&self, packages: &[&str]) -> Result<PathBuf, String> {
        let mut args = vec!["build", "--profile", "dist", "--lib", "--target", self.target];
        for package in packages {
            args.extend(["-p", package]);
        }
        crate::run::cargo(&args)?;
        Ok(workspace_root().join("target").join(self.target).join("dist"))
    }

    /// The built libraries, or None with a note on what is missing.
    pub fn libraries_if_possible(&self, packages: &[&str], archives: &str) -> Result<Option<PathBuf>, String> {
        match self.missing_toolchain() {
            None => self.build_libraries(packages).map(Some),
            Some(missing) => {
                eprintln!(
                    "xtask: no {} binaries in {archives}: this machine lacks {missing} (`cargo xtask test` installs it)",
                    self.name
                );
                Ok(None)
            }
        }
    }
}
