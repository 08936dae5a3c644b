//! `cargo xtask fmu`: the .fmu archives. Same inputs give byte-identical archives: fixed
//! entry order, timestamps and permissions.

use crate::run::{cargo, workspace_root};
use fmi2_build::Model;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// Every FMU of the workspace: the cargo package that builds its cdylib, the library's
/// file name, and its model description.
pub const FMUS: &[Fmu] = &[
    Fmu {
        package: "velocity-friction-observer",
        library: "libvelocity_friction_observer.so",
        description: "modelDescription/VelocityFrictionObserver.xml",
    },
    Fmu { package: "plant", library: "libplant.so", description: "modelDescription/VehiclePlant.xml" },
];

pub struct Fmu {
    pub package: &'static str,
    pub library: &'static str,
    pub description: &'static str,
}

pub fn package_all() -> Result<Vec<PathBuf>, String> {
    let root = workspace_root();
    let mut args = vec!["build", "--release", "--lib"];
    for fmu in FMUS {
        args.extend(["-p", fmu.package]);
    }
    cargo(&args)?;
    let out_dir = root.join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    let mut written = Vec::new();
    for fmu in FMUS {
        let model = Model::load(&root.join(fmu.description))?;
        let library = root.join("target/release").join(fmu.library);
        let path = out_dir.join(format!("{}.fmu", model.model_identifier()));
        write_archive(&model, &library, &path)?;
        println!("wrote {} (GUID {})", path.display(), model.guid);
        written.push(path);
    }
    Ok(written)
}

fn write_archive(model: &Model, library: &Path, path: &Path) -> Result<(), String> {
    let binary = std::fs::read(library).map_err(|e| format!("cannot read {}: {e}", library.display()))?;
    let entries: [(String, Vec<u8>, u32); 3] = [
        ("modelDescription.xml".into(), model.shipped_xml().into_bytes(), 0o644),
        (format!("binaries/linux64/{}.so", model.model_identifier()), binary, 0o755),
        ("documentation/index.html".into(), crate::docs::index_html(model).into_bytes(), 0o644),
    ];
    let file = std::fs::File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = ZipWriter::new(file);
    for (name, bytes, mode) in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(mode);
        zip.start_file(name.as_str(), options).map_err(|e| format!("{}: {e}", path.display()))?;
        zip.write_all(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    zip.finish().map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(())
}
