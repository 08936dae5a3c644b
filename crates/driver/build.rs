//! Generates the driver FMU's variable table from the model description its Cargo.toml
//! declares ([package.metadata.fmu]), and the table of
//! built-in scenarios from scenarios/*.toml (one entry per file, so a new scenario file is
//! built in without a code change).
use std::path::Path;

fn main() {
    fmi2_build::generate_declared("model_description.rs");

    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    println!("cargo::rerun-if-changed={}", dir.display());
    let files = scenario::Scenario::files_in(&dir).unwrap_or_else(|e| panic!("{e}"));
    let mut code = String::from(
        "/// (file name, text) of every scenarios/*.toml, sorted by file name.\npub const BUILT_IN: &[(&str, &str)] = &[\n",
    );
    for file in &files {
        println!("cargo::rerun-if-changed={}", file.display());
        let name = file
            .file_name()
            .and_then(|n| n.to_str())
            .expect("scenario file names are UTF-8");
        let path = file.canonicalize().expect("the scenario file exists");
        code += &format!("    ({name:?}, include_str!({:?})),\n", path.display().to_string());
    }
    code += "];\n";
    let out = Path::new(&std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("built_in.rs");
    std::fs::write(&out, code).unwrap_or_else(|e| panic!("cannot write {}: {e}", out.display()));
}
