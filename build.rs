//! Generates the observer FMU's variable table and GUID from its model description.
fn main() {
    fmi2_build::generate("modelDescription/VelocityFrictionObserver.xml", "model_description.rs");
}
