//! The build step of an FMU crate on the `fmi2` layer: checks its modelDescription.xml
//! (read by `fmi2-schema`) against the rules the layer can implement, and generates the
//! Rust side of the model (value store positions, value references, `fmi2::ModelInfo`)
//! and the GUID. The packager (xtask) uses the same functions, so the XML in the archive
//! and the binary always agree.

mod check;
mod codegen;

pub use check::{Checked, check};
pub use codegen::constant_name;
use fmi2_schema::{GUID_PLACEHOLDER, ModelDescription, guid, parse};
use std::path::{Path, PathBuf};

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
        self.description.model_identifier().unwrap_or_default()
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

/// For build.rs: check `xml_path` and write the generated Rust to `$OUT_DIR/<file_name>`.
/// Any problem fails the build with a message that names the variable and its line.
pub fn generate(xml_path: &str, file_name: &str) {
    println!("cargo::rerun-if-changed={xml_path}");
    let model = Model::load(Path::new(xml_path));
    if let Ok(model) = &model {
        install_name(model.model_identifier());
    }
    let result = model.and_then(|m| m.rust_source());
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

/// On macOS, the library's install name as the archive names the file: `@rpath/<modelIdentifier>.dylib`,
/// not the build directory's path the linker writes by default (both ld64 and clang take
/// `-install_name`).
fn install_name(model_identifier: &str) {
    if std::env::var("CARGO_CFG_TARGET_OS").is_ok_and(|os| os == "macos") {
        println!("cargo::rustc-cdylib-link-arg=-install_name");
        println!("cargo::rustc-cdylib-link-arg=@rpath/{model_identifier}.dylib");
    }
}

/// For build.rs: [`crate::generate`] on the model description the crate declares.
pub fn generate_declared(file_name: &str) {
    let manifest_dir = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    println!("cargo::rerun-if-changed=Cargo.toml");
    match fmi2_schema::manifest::declared_model_description(&manifest_dir) {
        Ok(Some(path)) => generate(&path.display().to_string(), file_name),
        Ok(None) => {
            println!("cargo::error=Cargo.toml declares no [package.metadata.fmu] model-description");
            std::process::exit(1);
        }
        Err(message) => {
            println!("cargo::error={message}");
            std::process::exit(1);
        }
    }
}
