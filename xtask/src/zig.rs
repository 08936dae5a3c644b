//! The shipped Linux binaries, linked against the oldest glibc the FMUs support: zig (from
//! PyPI's `ziglang`, driven by `cargo-zigbuild`) links a Rust cdylib against the symbol
//! versions of the glibc named in the target (`x86_64-unknown-linux-gnu.2.17`), whatever
//! the build machine's glibc. Both come pinned in xtask/zig-requirements.txt and install
//! into target/zig-toolchain with the machine's python3, no root needed.
//! `crates/bench/tests/elf.rs` checks the result: no symbol version above the baseline.

use crate::run::{Venv, run, workspace_root};
use std::path::PathBuf;
use std::process::Command;

/// manylinux2014's baseline: RHEL/CentOS 7, Ubuntu 14.04, Debian 8 and every glibc since.
pub const GLIBC_BASELINE: &str = "2.17";

const TOOLCHAIN: Venv = Venv {
    dir: "target/zig-toolchain",
    requirements: &["xtask/zig-requirements.txt"],
    editable: None,
};

/// The installed toolchain: its bin directory holds `cargo-zigbuild` and a `python3`
/// whose `-m ziglang` is the zig that cargo-zigbuild looks for.
pub struct Zig {
    bin: PathBuf,
}

impl Zig {
    /// Installs the pinned toolchain when it is missing or a pin changed.
    pub fn install() -> Result<Zig, String> {
        TOOLCHAIN
            .ensure()
            .map_err(|e| format!("cannot install zig and cargo-zigbuild from PyPI ({e})"))?;
        Ok(Zig {
            bin: TOOLCHAIN.bin("python3").parent().expect("a venv's bin").to_path_buf(),
        })
    }

    /// zig's library directory: its libc headers and stubs.
    pub fn lib_dir(&self) -> Result<PathBuf, String> {
        let out = Command::new(self.bin.join("python3"))
            .args(["-c", "import os, ziglang; print(os.path.dirname(ziglang.__file__))"])
            .output()
            .map_err(|e| format!("cannot ask the zig toolchain where it is: {e}"))?;
        if !out.status.success() {
            return Err(format!(
                "the ziglang package does not import: {}",
                String::from_utf8_lossy(&out.stderr)
            ));
        }
        Ok(PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()).join("lib"))
    }

    /// Builds every FMU's cdylib for `target` (a Rust target triple of Linux), as shipped
    /// (profile `dist`), against the glibc baseline; returns the directory that holds them.
    pub fn build_libraries(&self, target: &str, packages: &[&str]) -> Result<PathBuf, String> {
        let versioned = format!("{target}.{GLIBC_BASELINE}");
        let mut args = vec!["zigbuild", "--profile", "dist", "--lib", "--target", &versioned];
        for package in packages {
            args.extend(["-p", package]);
        }
        let path = std::env::var_os("PATH").unwrap_or_default();
        let path = std::env::join_paths(std::iter::once(self.bin.clone()).chain(std::env::split_paths(&path)))
            .map_err(|e| format!("cannot put {} on PATH: {e}", self.bin.display()))?;
        run(Command::new(crate::run::cargo_binary()).args(&args).env("PATH", path))?;
        Ok(workspace_root().join("target").join(target).join("dist"))
    }
}
