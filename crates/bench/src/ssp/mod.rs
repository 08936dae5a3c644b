//! SSP 1.0 archives: a zip with SystemStructure.ssd at its root and the FMUs it references
//! (by convention under resources/).

pub mod ssd;

pub use ssd::{Component, Connection, Connector, Endpoint, Kind, System, Value, ValueType};

use std::io::Read;
use std::path::{Path, PathBuf};

/// An opened .ssp: the parsed system and the FMU file of each component, copied out of the
/// archive into a private directory that is removed on drop.
pub struct Ssp {
    pub path: PathBuf,
    pub system: System,
    dir: PathBuf,
}

fn unique_dir() -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    std::env::temp_dir().join(format!("ssp-{}-{n}", std::process::id()))
}

impl Ssp {
    pub fn open(path: &Path) -> Result<Ssp, String> {
        let shown = path.display();
        let file = std::fs::File::open(path)
            .map_err(|e| format!("cannot open SSP {shown}: {e} (run `cargo xtask fmu` to build it)"))?;
        let mut archive = zip::ZipArchive::new(file).map_err(|e| format!("{shown} is not a zip archive: {e}"))?;
        let mut xml = String::new();
        archive
            .by_name("SystemStructure.ssd")
            .map_err(|_| format!("{shown} has no SystemStructure.ssd at its root"))?
            .read_to_string(&mut xml)
            .map_err(|e| format!("{shown}: SystemStructure.ssd: {e}"))?;
        let system = ssd::parse(&xml).map_err(|e| format!("{shown}: SystemStructure.ssd: {e}"))?;
        let dir = unique_dir();
        let ssp = Ssp {
            path: path.to_path_buf(),
            system,
            dir,
        };
        std::fs::create_dir_all(&ssp.dir).map_err(|e| format!("cannot create {}: {e}", ssp.dir.display()))?;
        for (i, component) in ssp.system.components.iter().enumerate() {
            let mut entry = archive.by_name(&component.source).map_err(|_| {
                format!(
                    "{shown}: component \"{}\" (SystemStructure.ssd line {}) names {}, which the archive does not contain",
                    component.name, component.line, component.source
                )
            })?;
            let mut bytes = Vec::new();
            entry
                .read_to_end(&mut bytes)
                .map_err(|e| format!("{shown}: {}: {e}", component.source))?;
            std::fs::write(ssp.fmu_path(i), bytes)
                .map_err(|e| format!("cannot write {}: {e}", ssp.fmu_path(i).display()))?;
        }
        Ok(ssp)
    }

    /// The unpacked FMU of the i-th component.
    pub fn fmu_path(&self, index: usize) -> PathBuf {
        self.dir.join(format!("{index}.fmu"))
    }
}

impl Drop for Ssp {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}
