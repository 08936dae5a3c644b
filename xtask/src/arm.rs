//! The aarch64-linux binaries' test under qemu: the C-ABI suites of every FMU, built for
//! ARM Linux (`cross.rs` finds and installs the toolchain) and run by qemu-aarch64, the
//! runner .cargo/config.toml names. The FMI 2.0 suites link the model in; the packaged
//! binary of this platform exists only in the FMI 3.0 archive (FMI 2.0 names no ARM
//! platform), which the FMI 3.0 suite (`fmi3::`, through our own importer) loads here, and
//! tests/python/test_fmi3.py through a C master.

use crate::cross::ARM_LINUX;

/// The randomized call-sequence and state-byte checks of the suite: the same layer logic
/// as on x86-64 and under Wine, where they run in full. Emulated, they took 2 of the 2.4
/// minutes the suites ran (release build), so here they are left to those platforms.
const LEFT_TO_NATIVE: [&str; 3] = [
    "random_call_sequences_keep_the_invariants",
    "seeded_call_sequences_keep_the_invariants",
    "arbitrary_state_bytes_are_rejected_or_sane",
];

/// Release builds: emulated, the suites run 4x faster than debug ones.
pub fn test_under_qemu(packages: &[&str]) -> Result<(), String> {
    let mut args = vec!["test", "--release", "--target", ARM_LINUX.target];
    for package in packages {
        args.extend(["-p", package]);
    }
    // The `packaged` modules load fmu/*.fmu's binaries/linux64 build: x86-64, not this one;
    // so does the FMI 3.0 suite's comparison with the FMI 2.0 archive.
    args.extend(["--test", "c_abi", "--", "--skip", "packaged::"]);
    args.extend(["--skip", "fmi3::the_fmi2_archive_gives_the_same_bits"]);
    for name in LEFT_TO_NATIVE {
        args.extend(["--skip", name]);
    }
    crate::run::run(
        std::process::Command::new(crate::run::cargo_binary())
            .args(&args)
            .env("PROPTEST_RNG_SEED", crate::run::PROPTEST_SEED),
    )
}
