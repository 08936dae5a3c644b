//! A packaged FMU of this workspace (`fmu/<ModelIdentifier>.fmu`, as `cargo xtask fmu`
//! writes it), unpacked and its binary for this platform loaded: what the packaged arm of
//! [`crate::c_abi_suite!`] tests.

use fmi2_import::{Loaded, Unpacked};
use std::path::PathBuf;

pub struct Packaged {
    pub loaded: Loaded,
    /// The loaded binary inside the unpacked archive.
    pub binary: PathBuf,
    _unpacked: Unpacked,
}

impl Packaged {
    pub fn load(model_identifier: &str) -> Result<Packaged, String> {
        let fmu = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../fmu")
            .join(format!("{model_identifier}.fmu"));
        if !fmu.exists() {
            return Err(format!("{} is missing: run `cargo xtask fmu` first", fmu.display()));
        }
        let unpacked = Unpacked::new(&fmu)?;
        let binary = unpacked.binary(model_identifier);
        if !binary.exists() {
            return Err(format!(
                "{} has no {} (`cargo xtask fmu` writes it when the target's toolchain is installed)",
                fmu.display(),
                Self::platform_binary(model_identifier)
            ));
        }
        let loaded = Loaded::load(&binary)?;
        Ok(Packaged {
            loaded,
            binary,
            _unpacked: unpacked,
        })
    }

    pub fn platform_binary(model_identifier: &str) -> String {
        fmi2_import::platform_binary(model_identifier)
    }
}
