//! Generates the observer FMU's variable table and GUID from the model description its
//! Cargo.toml declares ([package.metadata.fmu]).
fn main() {
    fmi2_build::generate_declared("model_description.rs");
}
