//! FMI 2.0 modelDescription.xml as plain, typed structs ([`parse`]), each element with its
//! line so that every error can name it; the GUID of a description ([`guid`]); and the
//! `[package.metadata.fmu]` declaration by which an FMU crate names its description
//! ([`manifest`]). It refuses only what makes a description unreadable (malformed XML,
//! another root element, a variable with two type elements, an enumeration item without
//! an integer value): the rules our own FMUs must pass live in `fmi2-build`, and an
//! importer can read any FMU's description with this.

pub mod manifest;
mod parse;

pub use parse::{ModelDescription, ScalarVariable, SimpleType, Unit, Unknown, parse};
use sha2::{Digest, Sha256};

/// XML helpers shared with other readers in the workspace (the bench's SSD reader).
pub mod xml {
    pub use crate::parse::{Element, walk};
}

/// The placeholder the source XML carries instead of a GUID: the packager writes the GUID
/// that build.rs derived from the same text, so the two can never disagree.
pub const GUID_PLACEHOLDER: &str = "@GUID@";

/// The GUID of a description: the first 128 bits of the SHA-256 of its source text, in
/// the usual 8-4-4-4-12 form. Any edit of the XML gives a new GUID.
pub fn guid(source: &str) -> String {
    let h = Sha256::digest(source.as_bytes());
    let hex: String = h.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}
