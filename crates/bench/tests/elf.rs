//! The shipped Linux binaries take no elementary function from the system's math library:
//! glibc's `exp` of 2.29 and an older glibc's (and msvcrt's, musl's) differ in the last
//! bits, and an FMU whose outputs depend on where it runs gives one scenario two digests
//! (the models call `crates/elementary` instead; `crates/clippy.toml` forbids `f64`'s
//! methods). Read with binutils' `readelf`, which reads any ELF whatever its machine.

mod common;

use std::io::Read;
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
    for dir in ["fmu", "fmu/fmi3"] {
        let dir = common::packaged(dir);
        let mut archives: Vec<_> = std::fs::read_dir(&dir)
            .expect("the FMU directory reads")
            .map(|e| e.expect("an entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "fmu"))
            .collect();
        archives.sort();
        for archive in archives {
            let file = std::fs::File::open(&archive).expect("the FMU opens");
            let mut zip = zip::ZipArchive::new(file).expect("the FMU is a zip archive");
            for k in 0..zip.len() {
                let mut entry = zip.by_index(k).expect("an entry reads");
                let entry_name = entry.name().expect("an entry's name is UTF-8").to_string();
                if !entry_name.ends_with(".so") {
                    continue;
                }
                let mut bytes = Vec::new();
                entry.read_to_end(&mut bytes).expect("the binary reads");
                assert_eq!(
                    &bytes[..4],
                    b"\x7fELF",
                    "{}: {entry_name} is not an ELF",
                    archive.display()
                );
                out.push((format!("{}:{entry_name}", archive.display()), bytes));
            }
        }
    }
    out
}

/// The undefined dynamic symbols of an ELF, without their version.
fn imports(bytes: &[u8], tmp: &std::path::Path) -> Vec<String> {
    std::fs::write(tmp, bytes).expect("the binary writes");
    let out = Command::new("readelf")
        .args(["--dyn-syms", "--wide"])
        .arg(tmp)
        .output()
        .expect("readelf (binutils) runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout)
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
