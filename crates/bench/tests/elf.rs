//! The shipped Linux binaries load on every glibc since the baseline and compute the same
//! bits on all of them:
//! - they need no symbol version above manylinux2014's (glibc 2.17, GCC 4.8: RHEL 7,
//!   Ubuntu 14.04, Debian 8) and no library outside the C runtime's, as auditwheel checks
//!   a Python wheel (xtask/src/zig.rs links them so);
//! - they take no elementary function from the system's math library: glibc's `exp` of
//!   2.29 and an older glibc's (and msvcrt's, musl's) differ in the last bits, and an FMU
//!   whose outputs depend on where it runs gives one scenario two digests (the models call
//!   `crates/elementary` instead; `crates/clippy.toml` forbids `f64`'s methods).
//!
//! Read with binutils' `readelf`, which reads any ELF whatever its machine.

mod common;

use std::process::Command;

/// What libm exports that a model could call for its physics.
const MATH: [&str; 24] = [
    "exp",
    "exp2",
    "expm1",
    "log",
    "log2",
    "log10",
    "log1p",
    "pow",
    "sqrt",
    "cbrt",
    "sin",
    "cos",
    "tan",
    "sincos",
    "asin",
    "acos",
    "atan",
    "atan2",
    "sinh",
    "cosh",
    "tanh",
    "hypot",
    "fmod",
    "remainder",
];

/// Every ELF binary in the packaged FMUs (FMI 2.0 and 3.0), as (archive entry, bytes).
fn shipped_elfs() -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for archive in common::shipped_archives() {
        for (entry, bytes) in archive.binaries.into_iter().filter(|(name, _)| name.ends_with(".so")) {
            assert_eq!(
                &bytes[..4],
                b"\x7fELF",
                "{}: {entry} is not an ELF",
                archive.path.display()
            );
            out.push((format!("{}:{entry}", archive.path.display()), bytes));
        }
    }
    out
}

/// What `readelf` prints of an ELF with these options.
fn readelf(bytes: &[u8], tmp: &std::path::Path, options: &[&str]) -> String {
    std::fs::write(tmp, bytes).expect("the binary writes");
    let out = Command::new("readelf")
        .args(options)
        .arg("--wide")
        .arg(tmp)
        .output()
        .expect("readelf (binutils) runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The undefined dynamic symbols of an ELF, without their version.
fn imports(bytes: &[u8], tmp: &std::path::Path) -> Vec<String> {
    readelf(bytes, tmp, &["--dyn-syms"])
        .lines()
        .filter_map(|line| {
            let fields: Vec<&str> = line.split_whitespace().collect();
            (fields.len() >= 8 && fields[6] == "UND").then(|| fields[7].split('@').next().unwrap_or("").to_string())
        })
        .filter(|name| !name.is_empty())
        .collect()
}

#[test]
fn no_shipped_binary_takes_its_math_from_the_system() {
    let tmp = std::env::temp_dir().join(format!("vfo-elf-{}", std::process::id()));
    let elfs = shipped_elfs();
    // three models, linux64 in the FMI 2.0 archives, x86_64 and aarch64 in the FMI 3.0 ones
    assert!(elfs.len() >= 9, "only {} Linux binaries in fmu/", elfs.len());
    for (name, bytes) in &elfs {
        let imported = imports(bytes, &tmp);
        assert!(imported.iter().any(|s| s == "malloc"), "{name}: readelf saw no imports");
        let math: Vec<&String> = imported.iter().filter(|s| MATH.contains(&s.as_str())).collect();
        assert!(math.is_empty(), "{name} calls the system's {math:?}");
    }
    let _ = std::fs::remove_file(&tmp);
}

/// The libraries a binary may need (DT_NEEDED): the C runtime's, on every Linux.
const RUNTIME: [&str; 7] = [
    "libc.so.6",
    "libm.so.6",
    "libdl.so.2",
    "libpthread.so.0",
    "libgcc_s.so.1",
    "ld-linux-x86-64.so.2",
    "ld-linux-aarch64.so.1",
];

/// The newest version of each versioned library interface a binary may require
/// (manylinux2014's policy).
const BASELINE: [(&str, &[u32]); 4] = [
    ("GLIBC_", &[2, 17]),
    ("GCC_", &[4, 8, 0]),
    ("CXXABI_", &[1, 3, 7]),
    ("GLIBCXX_", &[3, 4, 19]),
];

/// The version names an ELF requires (its .gnu.version_r entries), e.g. "GLIBC_2.14".
fn required_versions(bytes: &[u8], tmp: &std::path::Path) -> Vec<String> {
    readelf(bytes, tmp, &["--version-info"])
        .lines()
        .filter_map(|line| line.split_once("Name: ").map(|(_, rest)| rest))
        .filter_map(|rest| rest.split_whitespace().next())
        .filter(|name| !name.ends_with(".so") && !name.contains(".so."))
        .map(str::to_string)
        .collect()
}

/// Whether a required version is within the baseline; unknown interfaces are not.
fn within_baseline(version: &str) -> bool {
    BASELINE.iter().any(|(prefix, newest)| {
        version.strip_prefix(prefix).is_some_and(|number| {
            let parts: Option<Vec<u32>> = number.split('.').map(|p| p.parse().ok()).collect();
            parts.is_some_and(|parts| parts.as_slice() <= *newest)
        })
    })
}

#[test]
fn the_baseline_reads_versions_as_numbers() {
    assert!(within_baseline("GLIBC_2.2.5"));
    assert!(within_baseline("GLIBC_2.17"));
    assert!(!within_baseline("GLIBC_2.18"));
    assert!(!within_baseline("GLIBC_2.34"));
    assert!(within_baseline("GCC_3.0"));
    assert!(!within_baseline("GCC_7.0.0"));
    assert!(!within_baseline("GLIBC_PRIVATE"));
    assert!(!within_baseline("OPENSSL_3.0.0"));
}

#[test]
fn every_shipped_binary_loads_on_glibc_2_17() {
    let tmp = std::env::temp_dir().join(format!("vfo-elf-baseline-{}", std::process::id()));
    let elfs = shipped_elfs();
    assert!(elfs.len() >= 9, "only {} Linux binaries in fmu/", elfs.len());
    for (name, bytes) in &elfs {
        let versions = required_versions(bytes, &tmp);
        assert!(
            versions.iter().any(|v| v.starts_with("GLIBC_")),
            "{name}: readelf saw no glibc version"
        );
        let above: Vec<&String> = versions.iter().filter(|v| !within_baseline(v)).collect();
        assert!(
            above.is_empty(),
            "{name} needs {above:?}, above the baseline glibc 2.17 (build it with `cargo xtask fmu`, which links with zig)"
        );
        let needed: Vec<String> = readelf(bytes, &tmp, &["--dynamic"])
            .lines()
            .filter(|line| line.contains("(NEEDED)"))
            .filter_map(|line| line.split_once('[').and_then(|(_, rest)| rest.split_once(']')))
            .map(|(library, _)| library.to_string())
            .collect();
        assert!(needed.iter().any(|l| l == "libc.so.6"), "{name}: readelf saw no libc");
        let foreign: Vec<&String> = needed.iter().filter(|l| !RUNTIME.contains(&l.as_str())).collect();
        assert!(foreign.is_empty(), "{name} needs {foreign:?}, outside the C runtime");
    }
    let _ = std::fs::remove_file(&tmp);
}
