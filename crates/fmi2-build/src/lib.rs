//! Reads an FMI 2.0 modelDescription.xml at build time, checks it, and generates the Rust
//! side of the model (value store positions, value references, `fmi2::ModelInfo`) and the
//! GUID. The packager (xtask) uses the same functions, so the XML in the archive and the
//! binary always agree.

mod check;
mod codegen;
mod declared;
mod parse;

pub use check::{Checked, GUID_PLACEHOLDER, check};
pub use codegen::constant_name;
pub use declared::{generate_declared, model_description_in};
pub use parse::{ModelDescription, ScalarVariable, SimpleType, Unit, parse};
/// XML helpers shared with other readers in the workspace (the bench's SSD reader).
pub mod xml {
    pub use crate::parse::{attributes, line_of};
}

use sha2::{Digest, Sha256};
use std::path::Path;

/// A description that passed every check.
#[derive(Clone, Debug)]
pub struct Model {
    pub source: String,
    pub description: ModelDescription,
    pub variables: Vec<Checked>,
    pub guid: String,
}

impl Model {
    pub fn from_xml(source: &str) -> Result<Model, String> {
        let description = parse(source)?;
        let variables = check(&description)?;
        Ok(Model {
            guid: guid(source),
            source: source.to_string(),
            description,
            variables,
        })
    }

    pub fn load(path: &Path) -> Result<Model, String> {
        let source = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Model::from_xml(&source).map_err(|e| format!("{}: {e}", path.display()))
    }

    pub fn model_identifier(&self) -> &str {
        self.description
            .co_simulation
            .as_ref()
            .and_then(|c| c.get("modelIdentifier"))
            .map_or("", String::as_str)
    }

    /// The modelDescription.xml that ships in the archive: the source with its GUID.
    pub fn shipped_xml(&self) -> String {
        self.source.replacen(
            &format!("guid=\"{GUID_PLACEHOLDER}\""),
            &format!("guid=\"{}\"", self.guid),
            1,
        )
    }

    pub fn rust_source(&self) -> Result<String, String> {
        codegen::generate(&self.description, &self.variables, &self.guid)
    }
}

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

/// For build.rs: check `xml_path` and write the generated Rust to `$OUT_DIR/<file_name>`.
/// Any problem fails the build with a message that names the variable and its line.
pub fn generate(xml_path: &str, file_name: &str) {
    println!("cargo::rerun-if-changed={xml_path}");
    let result = Model::load(Path::new(xml_path)).and_then(|m| m.rust_source());
    match result {
        Ok(code) => {
            let out_dir = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR for build scripts");
            let path = Path::new(&out_dir).join(file_name);
            if let Err(e) = std::fs::write(&path, code) {
                panic!("cannot write {}: {e}", path.display());
            }
        }
        Err(message) => {
            println!("cargo::error={message}");
            std::process::exit(1);
        }
    }
}
