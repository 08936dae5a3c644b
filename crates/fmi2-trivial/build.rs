//! Generates the trivial FMU's variable table and GUID from its own model description.
fn main() {
    fmi2_build::generate("Trivial.xml", "model_description.rs");
}
