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
        archive
            .extract(&dir)
            .map_err(|e| format!("cannot unpack {}: {e}", fmu.display()))?;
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

/// Where an archive keeps the binary of `model_identifier` for this platform.
pub fn platform_binary(model_identifier: &str) -> String {
    let (platform, extension) = if cfg!(windows) {
        ("win64", "dll")
    } else if cfg!(target_os = "macos") {
        ("darwin64", "dylib")
    } else {
        ("linux64", "so")
    };
    format!("binaries/{platform}/{model_identifier}.{extension}")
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
