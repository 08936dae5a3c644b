//! A `.fmu` archive unpacked into a private temporary directory, removed again on drop.

use std::io::Read;
use std::path::{Path, PathBuf};

/// The unpacked archive: its directory and the text of its modelDescription.xml.
pub struct Unpacked {
    pub dir: PathBuf,
    pub model_description: String,
}

impl Unpacked {
    /// Unpacks `fmu`; the errors name the file and say what is wrong with it.
    pub fn new(fmu: &Path) -> Result<Unpacked, String> {
        let file = std::fs::File::open(fmu).map_err(|e| format!("cannot open FMU {}: {e}", fmu.display()))?;
        let mut archive =
            zip::ZipArchive::new(file).map_err(|e| format!("{} is not a zip archive: {e}", fmu.display()))?;
        let mut model_description = String::new();
        archive
            .by_name("modelDescription.xml")
            .map_err(|_| format!("{} has no modelDescription.xml", fmu.display()))?
            .read_to_string(&mut model_description)
            .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))?;
        let stem = fmu.file_stem().and_then(|s| s.to_str()).unwrap_or("fmu");
        let dir = unique_dir(stem);
        // Only what an importer on this platform uses: the other platforms' binaries (a
        // megabyte each) would only cost time on every load.
        let other_platform = |name: &str| name.starts_with("binaries/") && !name.starts_with(PLATFORM.0);
        let unpack = |e: zip::result::ZipError| format!("cannot unpack {}: {e}", fmu.display());
        for i in 0..archive.len() {
            let mut entry = archive.by_index(i).map_err(unpack)?;
            let Some(relative) = entry.enclosed_name() else {
                return Err(format!(
                    "{}: entry {:?} points outside the archive",
                    fmu.display(),
                    entry.name()
                ));
            };
            if other_platform(&relative.to_string_lossy().replace('\\', "/")) {
                continue;
            }
            let path = dir.join(relative);
            if entry.is_dir() {
                std::fs::create_dir_all(&path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
                continue;
            }
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent).map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
            }
            let mut out = std::fs::File::create(&path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            std::io::copy(&mut entry, &mut out).map_err(|e| format!("cannot unpack {}: {e}", fmu.display()))?;
        }
        Ok(Unpacked { dir, model_description })
    }

    /// The binary of the model `model_identifier` for the platform this code runs on
    /// (FMI 2.0 section 2.1.5: binaries/linux64/*.so, binaries/win64/*.dll).
    pub fn binary(&self, model_identifier: &str) -> PathBuf {
        self.dir.join(platform_binary(model_identifier))
    }

    /// The `resourceLocation` an importer passes to fmi2Instantiate: a file URI of the
    /// archive's resources folder.
    pub fn resource_location(&self) -> String {
        let path = self.dir.join("resources").display().to_string();
        if cfg!(windows) {
            // C:\x\resources -> file:///C:/x/resources (RFC 8089)
            format!("file:///{}", path.replace('\\', "/"))
        } else {
            format!("file://{path}")
        }
    }
}

/// The FMI 2.0 platform folder and library extension of the platform this code runs on.
const PLATFORM: (&str, &str) = if cfg!(windows) {
    ("binaries/win64/", "dll")
} else if cfg!(target_os = "macos") {
    ("binaries/darwin64/", "dylib")
} else {
    ("binaries/linux64/", "so")
};

/// Where an archive keeps the binary of `model_identifier` for this platform.
pub fn platform_binary(model_identifier: &str) -> String {
    format!("{}{model_identifier}.{}", PLATFORM.0, PLATFORM.1)
}

impl Drop for Unpacked {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn unique_dir(stem: &str) -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    std::env::temp_dir().join(format!("fmu-{stem}-{}-{n}", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn only_this_platforms_binary_is_unpacked() {
        let path = std::env::temp_dir().join(format!("unpack-test-{}.fmu", std::process::id()));
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let options = zip::write::SimpleFileOptions::default();
        for name in [
            "modelDescription.xml",
            "binaries/linux64/M.so",
            "binaries/win64/M.dll",
            "binaries/darwin64/M.dylib",
            "resources/table.csv",
        ] {
            zip.start_file(name, options).unwrap();
            zip.write_all(name.as_bytes()).unwrap();
        }
        zip.finish().unwrap();
        let unpacked = Unpacked::new(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(unpacked.model_description, "modelDescription.xml");
        assert!(unpacked.binary("M").exists() && unpacked.dir.join("resources/table.csv").exists());
        let binaries: Vec<_> = std::fs::read_dir(unpacked.dir.join("binaries")).unwrap().collect();
        assert_eq!(binaries.len(), 1, "one platform folder");
    }
}
