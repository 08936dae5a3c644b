//! Generates the plant FMU's variable table and GUID from its model description.
fn main() {
    fmi2_build::generate("../../modelDescription/VehiclePlant.xml", "model_description.rs");
}
