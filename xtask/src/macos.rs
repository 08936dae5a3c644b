//! The macOS binaries, built and checked here but not run (this machine has no macOS):
//! rustc's own `rust-lld` links them as Apple's ld64 does (flavor `ld64.lld`), against the
//! libSystem stub that zig ships (`zig.rs`). zig's own Mach-O linker is not used: it drops
//! the exported-symbols list rustc passes and so exports every Rust symbol.
//! `crates/bench/tests/macho.rs` checks the result statically.

use crate::cross::rust_target_installed;
use crate::run::{run, workspace_root};
use crate::zig::Zig;
use std::path::{Path, PathBuf};
use std::process::Command;

pub struct Apple {
    pub target: &'static str,
    /// The FMI 2.0 platform folder; FMI 2.0 names no ARM Mac.
    pub fmi2_platform: Option<&'static str>,
    pub fmi3_platform: &'static str,
}

pub const PLATFORMS: [Apple; 2] = [
    Apple {
        target: "x86_64-apple-darwin",
        fmi2_platform: Some("darwin64"),
        fmi3_platform: "x86_64-darwin",
    },
    Apple {
        target: "aarch64-apple-darwin",
        fmi2_platform: None,
        fmi3_platform: "aarch64-darwin",
    },
];

/// The SDK the linker reads: only usr/lib's stubs of libSystem (libc and libm are libSystem
/// on macOS, as in Apple's SDK).
const SDK: &str = "target/macos-sdk";

/// Writes the SDK from zig's libSystem.tbd. LLVM's text-stub reader does not know the
/// `arm64e.x1` targets that file also lists, so they are left out; every other line is
/// zig's.
fn write_sdk(zig: &Zig) -> Result<PathBuf, String> {
    let source = zig.lib_dir()?.join("libc/darwin/libSystem.tbd");
    let text = std::fs::read_to_string(&source).map_err(|e| format!("cannot read {}: {e}", source.display()))?;
    let lib = workspace_root().join(SDK).join("usr/lib");
    std::fs::create_dir_all(&lib).map_err(|e| format!("cannot create {}: {e}", lib.display()))?;
    let stub = without_unknown_targets(&text);
    for name in ["libSystem.tbd", "libc.tbd", "libm.tbd"] {
        let path = lib.join(name);
        std::fs::write(&path, &stub).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    Ok(workspace_root().join(SDK))
}

/// The stub with every `arm64e.x1-*` item taken out of its bracketed target lists.
fn without_unknown_targets(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(open) = rest.find('[') {
        let Some(close) = rest[open..].find(']').map(|c| open + c) else {
            break;
        };
        out.push_str(&rest[..=open]);
        let items: Vec<&str> = rest[open + 1..close]
            .split(',')
            .map(str::trim)
            .filter(|item| !item.is_empty() && !item.starts_with("arm64e.x1-"))
            .collect();
        out.push_str(&format!(" {} ", items.join(", ")));
        rest = &rest[close..];
        out.push(']');
        rest = &rest[1..];
    }
    out.push_str(rest);
    out
}

/// Adds the Rust targets (`cargo xtask test` builds them).
pub fn install_targets() -> Result<(), String> {
    for apple in &PLATFORMS {
        if !rust_target_installed(apple.target) {
            run(Command::new("rustup").args(["target", "add", apple.target]))?;
        }
    }
    Ok(())
}

/// Every platform's libraries, as (platform, directory), or an empty list with a note on
/// what is missing.
pub fn libraries_if_possible(zig: &Zig, packages: &[&str]) -> Result<Vec<(&'static Apple, PathBuf)>, String> {
    let missing: Vec<&str> = PLATFORMS
        .iter()
        .map(|a| a.target)
        .filter(|t| !rust_target_installed(t))
        .collect();
    if !missing.is_empty() {
        eprintln!(
            "xtask: no macOS binaries in the archives: this machine lacks the Rust targets {} (`cargo xtask test` adds them)",
            missing.join(", ")
        );
        return Ok(Vec::new());
    }
    let sdk = write_sdk(zig)?;
    PLATFORMS
        .iter()
        .map(|apple| build(apple.target, &sdk, packages).map(|dir| (apple, dir)))
        .collect()
}

/// Builds every FMU's cdylib for one Apple target, as shipped (profile `dist`).
fn build(target: &str, sdk: &Path, packages: &[&str]) -> Result<PathBuf, String> {
    let mut args = vec!["build", "--profile", "dist", "--lib", "--target", target];
    for package in packages {
        args.extend(["-p", package]);
    }
    let variable = |what: &str| format!("CARGO_TARGET_{}_{what}", target.to_uppercase().replace('-', "_"));
    run(Command::new(crate::run::cargo_binary())
        .args(&args)
        .env(variable("LINKER"), "rust-lld")
        .env(variable("RUSTFLAGS"), "-C linker-flavor=ld64.lld")
        .env("SDKROOT", sdk))?;
    Ok(workspace_root().join("target").join(target).join("dist"))
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_stub_loses_only_the_unknown_targets() {
        let text = "targets: [ x86_64-macos, arm64e-macos,\n   arm64e.x1-macos, arm64e.x1-maccatalyst ]\nsymbols: [ _a, _b ]\n";
        assert_eq!(
            super::without_unknown_targets(text),
            "targets: [ x86_64-macos, arm64e-macos ]\nsymbols: [ _a, _b ]\n"
        );
    }
}
