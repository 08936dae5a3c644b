//! A `.fmu` archive unpacked into a private temporary directory, removed again on drop,
//! for the importers of both standards: the archive's layout is the same in FMI 2.0 and
//! 3.0 except for the names of the platform folders, which follow the standard that the
//! model description's `fmiVersion` names.

use std::io::Read;
use std::path::{Path, PathBuf};

/// The FMI standard an archive follows, from its description's `fmiVersion`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

impl Standard {
    /// "2.0" is FMI 2.0; FMI 3.0 writes "3.0" or a later "3.x" (FMI 3.0 section 2.4.1).
    pub fn of_version(version: &str) -> Option<Standard> {
        match version.trim() {
            "2.0" => Some(Standard::Fmi2),
            v if v.starts_with("3.") => Some(Standard::Fmi3),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Standard::Fmi2 => "FMI 2.0",
            Standard::Fmi3 => "FMI 3.0",
        }
    }

    /// Where an archive of this standard keeps the binary of `model_identifier` for the
    /// platform this code runs on.
    pub fn platform_binary(self, model_identifier: &str) -> String {
        let folder = match self {
            Standard::Fmi2 => FMI2_PLATFORM.to_string(),
            Standard::Fmi3 => fmi3_platform(),
        };
        format!("binaries/{folder}/{model_identifier}.{EXTENSION}")
    }
}

/// The unpacked archive: its directory, the text of its modelDescription.xml and the
/// standard it declares.
pub struct Unpacked {
    pub dir: PathBuf,
    pub model_description: String,
    pub standard: Standard,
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
        let standard = declared_standard(&model_description)
            .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))?;
        let stem = fmu.file_stem().and_then(|s| s.to_str()).unwrap_or("fmu");
        // Made before anything is written, so that an error while unpacking removes the
        // directory again (on drop).
        let unpacked = Unpacked {
            dir: unique_dir(stem),
            model_description,
            standard,
        };
        let dir = &unpacked.dir;
        // Only what an importer on this platform uses: the other platforms' binaries (a
        // megabyte each) would only cost time on every load.
        let own_binary = standard.platform_binary("");
        let own_folder = &own_binary[..own_binary.rfind('/').map_or(0, |i| i + 1)];
        let other_platform = |name: &str| name.starts_with("binaries/") && !name.starts_with(own_folder);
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
        Ok(unpacked)
    }

    /// The binary of the model `model_identifier` for the platform this code runs on, in
    /// the folder the archive's standard names.
    pub fn binary(&self, model_identifier: &str) -> PathBuf {
        self.dir.join(self.standard.platform_binary(model_identifier))
    }

    /// The importer's check that the archive follows its standard; `path` names the
    /// archive in the error.
    pub fn expect_standard(&self, standard: Standard, path: &Path) -> Result<(), String> {
        if self.standard == standard {
            return Ok(());
        }
        Err(format!(
            "{} is an {} FMU; this importer reads {}",
            path.display(),
            self.standard.name(),
            standard.name()
        ))
    }

    /// [`Unpacked::binary`], if the archive has it; else why not, naming the archive.
    pub fn existing_binary(&self, model_identifier: &str, path: &Path) -> Result<PathBuf, String> {
        let binary = self.binary(model_identifier);
        if binary.exists() {
            return Ok(binary);
        }
        Err(format!(
            "{} has no {} (`cargo xtask fmu` writes it when the target's toolchain is installed)",
            path.display(),
            self.standard.platform_binary(model_identifier)
        ))
    }

    /// The `resourceLocation` an FMI 2.0 importer passes to fmi2Instantiate: a file URI
    /// of the archive's resources folder.
    pub fn resource_location(&self) -> String {
        let path = self.dir.join("resources").display().to_string();
        if cfg!(windows) {
            // C:\x\resources -> file:///C:/x/resources (RFC 8089)
            format!("file:///{}", path.replace('\\', "/"))
        } else {
            format!("file://{path}")
        }
    }

    /// The `resourcePath` an FMI 3.0 importer passes to fmi3Instantiate*: the absolute
    /// path of the resources folder with a trailing separator (FMI 3.0 section 2.3.1).
    pub fn resource_path(&self) -> String {
        let mut path = self.dir.join("resources").display().to_string();
        path.push(std::path::MAIN_SEPARATOR);
        path
    }
}

/// A library loaded from an unpacked archive (`None` for a bare library) and the archive:
/// what an importer's instances share, so that both outlive them all. The fields drop in
/// order: the library is unloaded before its directory is removed.
pub struct Opened<L> {
    pub library: L,
    _unpacked: Option<Unpacked>,
}

impl<L> Opened<L> {
    pub fn new(library: L, unpacked: Option<Unpacked>) -> Self {
        Opened {
            library,
            _unpacked: unpacked,
        }
    }
}

impl<L> AsRef<L> for Opened<L> {
    fn as_ref(&self) -> &L {
        &self.library
    }
}

/// FMI 2.0's platform folder (section 2.1.5) and the library extension of the platform
/// this code runs on.
const FMI2_PLATFORM_AND_EXTENSION: (&str, &str) = if cfg!(windows) {
    ("win64", "dll")
} else if cfg!(target_os = "macos") {
    ("darwin64", "dylib")
} else {
    ("linux64", "so")
};
const FMI2_PLATFORM: &str = FMI2_PLATFORM_AND_EXTENSION.0;
const EXTENSION: &str = FMI2_PLATFORM_AND_EXTENSION.1;

/// FMI 3.0's platform tuple `<arch>-<os>` (section 2.5.1.1: x86_64-linux, aarch64-linux,
/// x86_64-windows, aarch64-darwin, ...). A machine the standard names no tuple for gets
/// Rust's names of its architecture and system, which no archive uses: the importer then
/// says that the archive lacks that binary instead of loading another platform's.
fn fmi3_platform() -> String {
    let arch = match std::env::consts::ARCH {
        "arm" => "aarch32",
        "powerpc" => "ppc32",
        "powerpc64" => "ppc64",
        // x86, x86_64, aarch64, riscv32, riscv64 are the standard's names too
        other => other,
    };
    let os = match std::env::consts::OS {
        "macos" => "darwin",
        other => other,
    };
    format!("{arch}-{os}")
}

/// Where an FMI 2.0 archive keeps the binary of `model_identifier` for this platform.
pub fn platform_binary(model_identifier: &str) -> String {
    Standard::Fmi2.platform_binary(model_identifier)
}

/// The standard the root element's `fmiVersion` names.
fn declared_standard(xml: &str) -> Result<Standard, String> {
    let mut reader = quick_xml::Reader::from_str(xml);
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Start(root) | quick_xml::events::Event::Empty(root)) => {
                let version = root
                    .try_get_attribute("fmiVersion")
                    .map_err(|e| format!("malformed root element: {e}"))?
                    .ok_or("the root element has no fmiVersion")?;
                let version = version
                    .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                    .map_err(|e| format!("malformed fmiVersion: {e}"))?;
                return Standard::of_version(&version)
                    .ok_or(format!("fmiVersion=\"{version}\" is neither FMI 2.0 nor FMI 3.0"));
            }
            Ok(quick_xml::events::Event::Eof) => return Err("no root element".into()),
            Ok(_) => {}
            Err(e) => return Err(format!("malformed XML: {e}")),
        }
    }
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

    fn archive(name: &str, fmi_version: &str, entries: &[&str]) -> PathBuf {
        let path = std::env::temp_dir().join(format!("unpack-test-{name}-{}.fmu", std::process::id()));
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let options = zip::write::SimpleFileOptions::default();
        zip.start_file("modelDescription.xml", options).unwrap();
        write!(
            zip,
            r#"<?xml version="1.0"?>\n<fmiModelDescription fmiVersion="{fmi_version}"/>"#
        )
        .unwrap();
        for entry in entries {
            zip.start_file(*entry, options).unwrap();
            zip.write_all(entry.as_bytes()).unwrap();
        }
        zip.finish().unwrap();
        path
    }

    #[test]
    fn only_this_platforms_binary_is_unpacked_under_either_standards_folder_names() {
        let both = [
            "binaries/linux64/M.so",
            "binaries/win64/M.dll",
            "binaries/darwin64/M.dylib",
            "binaries/x86_64-linux/M.so",
            "binaries/aarch64-linux/M.so",
            "binaries/x86_64-windows/M.dll",
            "binaries/x86_64-darwin/M.dylib",
            "binaries/aarch64-darwin/M.dylib",
            "resources/table.csv",
        ];
        for (version, standard) in [("2.0", Standard::Fmi2), ("3.0", Standard::Fmi3)] {
            let path = archive(version, version, &both);
            let unpacked = Unpacked::new(&path).unwrap();
            std::fs::remove_file(&path).unwrap();
            assert_eq!(unpacked.standard, standard);
            let binary = unpacked.binary("M");
            assert!(binary.exists(), "{}", binary.display());
            assert!(unpacked.dir.join("resources/table.csv").exists());
            let binaries: Vec<_> = std::fs::read_dir(unpacked.dir.join("binaries")).unwrap().collect();
            assert_eq!(binaries.len(), 1, "one platform folder");
            assert!(unpacked.resource_path().ends_with(std::path::MAIN_SEPARATOR));
        }
        let expected = if cfg!(all(target_arch = "x86_64", target_os = "linux")) {
            ["binaries/linux64/M.so", "binaries/x86_64-linux/M.so"]
        } else if cfg!(all(target_arch = "aarch64", target_os = "linux")) {
            ["binaries/linux64/M.so", "binaries/aarch64-linux/M.so"]
        } else if cfg!(all(target_arch = "x86_64", windows)) {
            ["binaries/win64/M.dll", "binaries/x86_64-windows/M.dll"]
        } else {
            return;
        };
        assert_eq!([platform_binary("M"), Standard::Fmi3.platform_binary("M")], expected);
    }

    #[test]
    fn an_archive_of_another_standard_is_refused_with_its_version() {
        let path = archive("fmi1", "1.0", &[]);
        let refused = Unpacked::new(&path).err().unwrap();
        std::fs::remove_file(&path).unwrap();
        assert!(
            refused.contains(r#"fmiVersion="1.0" is neither FMI 2.0 nor FMI 3.0"#),
            "{refused}"
        );
    }
}
