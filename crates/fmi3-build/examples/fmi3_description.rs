//! Prints the FMI 3.0 modelDescription.xml generated from an FMI 2.0 source description:
//! `cargo run -p fmi3-build --example fmi3_description -- modelDescription/VehiclePlant.xml`.
//! The instantiation token is the GUID the 2.0 build derives from the same text.

fn main() -> std::process::ExitCode {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: fmi3_description <FMI 2.0 modelDescription.xml>");
        return std::process::ExitCode::FAILURE;
    };
    let result = std::fs::read_to_string(&path)
        .map_err(|e| format!("{path}: {e}"))
        .and_then(|source| fmi3_build::model_description(&source, &fmi2_schema::guid(&source)))
        .map_err(|e| format!("{path}: {e}"));
    match result {
        Ok(xml) => {
            print!("{xml}");
            std::process::ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("fmi3_description: {message}");
            std::process::ExitCode::FAILURE
        }
    }
}
