//! The one declaration of an FMU crate, in its Cargo.toml:
//!
//! ```toml
//! [package.metadata.fmu]
//! model-description = "../../modelDescription/VehiclePlant.xml"  # relative to the crate
//! ```
//!
//! The crate's build script generates its variable table from it (`fmi2_build::generate_declared`),
//! `cargo xtask fmu` packages every workspace member that declares one, and the fmpy suite
//! finds the FMUs the same way.

use std::path::{Path, PathBuf};

/// The model description a crate's Cargo.toml declares, as a path; None if it declares no
/// FMU. Errors name the file.
pub fn declared_model_description(manifest_dir: &Path) -> Result<Option<PathBuf>, String> {
    let manifest = manifest_dir.join("Cargo.toml");
    let text = std::fs::read_to_string(&manifest).map_err(|e| format!("cannot read {}: {e}", manifest.display()))?;
    let value: toml::Table = text.parse().map_err(|e| format!("{}: {e}", manifest.display()))?;
    model_description_in(&value, manifest_dir)
}

/// The same, from the crate's Cargo.toml already parsed (`manifest`, read from
/// `manifest_dir`), for a reader that wants more of it.
pub fn model_description_in(manifest: &toml::Table, manifest_dir: &Path) -> Result<Option<PathBuf>, String> {
    let fmu = manifest
        .get("package")
        .and_then(|p| p.get("metadata"))
        .and_then(|m| m.get("fmu"));
    let Some(fmu) = fmu else { return Ok(None) };
    let description = fmu.get("model-description").and_then(|d| d.as_str()).ok_or(format!(
        "{}: [package.metadata.fmu] needs model-description = \"path/to/modelDescription.xml\"",
        manifest_dir.join("Cargo.toml").display()
    ))?;
    Ok(Some(manifest_dir.join(description)))
}
