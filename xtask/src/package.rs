//! `cargo xtask fmu`: the .fmu archives and the bench system's .ssp. Same inputs give
//! byte-identical archives: fixed entry order, timestamps and permissions.

use crate::run::{cargo, workspace_root};
use fmi_import::Standard;
use fmi2_build::Model;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// An FMU of the workspace: the cargo package that builds its cdylib, the library's crate
/// name (libNAME.so, NAME.dll), and its model description.
pub struct Fmu {
    pub package: String,
    pub library: String,
    pub description: PathBuf,
}

fn read_toml(path: &Path) -> Result<toml::Table, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    text.parse().map_err(|e| format!("{}: {e}", path.display()))
}

/// Every workspace member whose Cargo.toml declares an FMU (`[package.metadata.fmu]`), in
/// the order of the workspace's members: adding a model needs no list here.
pub fn fmus() -> Result<Vec<Fmu>, String> {
    let root = workspace_root();
    let workspace = read_toml(&root.join("Cargo.toml"))?;
    let members = workspace
        .get("workspace")
        .and_then(|w| w.get("members"))
        .and_then(|m| m.as_array())
        .ok_or("Cargo.toml has no [workspace] members")?;
    let mut found = Vec::new();
    for member in members.iter().filter_map(|m| m.as_str()) {
        let dir = root.join(member);
        let manifest = read_toml(&dir.join("Cargo.toml"))?;
        let Some(description) = fmi2_schema::manifest::model_description_in(&manifest, &dir)? else {
            continue;
        };
        let package = manifest
            .get("package")
            .and_then(|p| p.get("name"))
            .and_then(|n| n.as_str())
            .ok_or(format!("{member}/Cargo.toml has no package name"))?
            .to_string();
        let library = manifest
            .get("lib")
            .and_then(|l| l.get("name"))
            .and_then(|n| n.as_str())
            .map_or_else(|| package.replace('-', "_"), str::to_string);
        found.push(Fmu {
            package,
            library,
            description,
        });
    }
    if found.is_empty() {
        return Err("no workspace member declares [package.metadata.fmu]".into());
    }
    Ok(found)
}

pub fn packages(fmus: &[Fmu]) -> Vec<&str> {
    fmus.iter().map(|f| f.package.as_str()).collect()
}

/// One platform's binary in an archive: binaries/<platform>/<modelIdentifier>.<extension>.
pub struct Binary {
    pub platform: &'static str,
    pub extension: &'static str,
    pub file: PathBuf,
}

pub fn package_all() -> Result<Vec<PathBuf>, String> {
    let root = workspace_root();
    let fmus = fmus()?;
    let packages = packages(&fmus);
    let zig = crate::zig::Zig::install()
        .map_err(|why| {
            eprintln!(
                "xtask: {why}: the Linux binaries are linked by this machine's toolchain and need its glibc, not {}; no macOS binaries",
                crate::zig::GLIBC_BASELINE
            )
        })
        .ok();
    let linux = linux_libraries(zig.as_ref(), &packages)?;
    let apple = match &zig {
        Some(zig) => crate::macos::libraries_if_possible(zig, &packages)?,
        None => Vec::new(),
    };
    let windows_dir = crate::cross::WINDOWS.libraries_if_possible(&packages, "the archives")?;
    let out_dir = root.join("fmu");
    let terminals = read_terminals(&root.join(TERMINALS))?;
    let fmi3_dir = out_dir.join("fmi3");
    std::fs::create_dir_all(&fmi3_dir).map_err(|e| format!("cannot create {}: {e}", fmi3_dir.display()))?;
    let mut written = Vec::new();
    for fmu in &fmus {
        let model = Model::load(&fmu.description)?;
        let mut binaries = vec![Binary {
            platform: "linux64",
            extension: "so",
            file: linux.x86_64.join(format!("lib{}.so", fmu.library)),
        }];
        if let Some(dir) = &windows_dir {
            binaries.push(Binary {
                platform: "win64",
                extension: "dll",
                file: dir.join(format!("{}.dll", fmu.library)),
            });
        }
        for (platform, dir) in &apple {
            if let Some(name) = platform.fmi2_platform {
                binaries.push(Binary {
                    platform: name,
                    extension: "dylib",
                    file: dir.join(format!("lib{}.dylib", fmu.library)),
                });
            }
        }
        let path = out_dir.join(format!("{}.fmu", model.model_identifier()));
        write_archive(&model, &model.shipped_xml(), &binaries, &[], &path)?;
        // The same binaries export both standards' functions; the FMI 3.0 description is
        // generated from the 2.0 one, with its GUID as the instantiation token.
        let fmi3_xml = fmi3_build::model_description(&model.source, &model.guid)
            .map_err(|e| format!("{}: {e}", fmu.description.display()))?;
        let mut fmi3_binaries: Vec<Binary> = binaries
            .iter()
            .map(|b| Binary {
                platform: fmi3_platform(b.platform),
                extension: b.extension,
                file: b.file.clone(),
            })
            .collect();
        if let Some(dir) = &linux.aarch64 {
            fmi3_binaries.push(Binary {
                platform: "aarch64-linux",
                extension: "so",
                file: dir.join(format!("lib{}.so", fmu.library)),
            });
        }
        // FMI 3.0 has a folder for every Mac; the x86-64 one came over from the 2.0 list.
        for (platform, dir) in apple.iter().filter(|(p, _)| p.fmi2_platform.is_none()) {
            fmi3_binaries.push(Binary {
                platform: platform.fmi3_platform,
                extension: "dylib",
                file: dir.join(format!("lib{}.dylib", fmu.library)),
            });
        }
        let fmi3_path = fmi3_dir.join(format!("{}.fmu", model.model_identifier()));
        let buses = fmi3_build::terminals::terminals_and_icons(&model.source, &terminals)
            .map_err(|e| format!("{}: {e}", root.join(TERMINALS).display()))?;
        let extra: Vec<(String, Vec<u8>)> = buses
            .into_iter()
            .map(|xml| ("terminalsAndIcons/terminalsAndIcons.xml".to_string(), xml.into_bytes()))
            .collect();
        write_archive(&model, &fmi3_xml, &fmi3_binaries, &extra, &fmi3_path)?;
        let size = std::fs::metadata(&path).map_or(0, |m| m.len());
        let platforms: Vec<&str> = binaries.iter().map(|b| b.platform).collect();
        println!(
            "wrote {}: platforms {}, {} kB, GUID {}, {} variables",
            path.display(),
            platforms.join(" "),
            size.div_ceil(1024),
            model.guid,
            model.variables.len()
        );
        let fmi3_platforms: Vec<&str> = fmi3_binaries.iter().map(|b| b.platform).collect();
        println!(
            "wrote {}: FMI 3.0, platforms {}",
            fmi3_path.display(),
            fmi3_platforms.join(" ")
        );
        written.push(path);
        written.push(fmi3_path);
    }
    let scenarios = scenario::Scenario::load_dir(&root.join("scenarios"))?;
    // The same system twice: with the FMI 2.0 archives, and with the FMI 3.0 ones beside them.
    for (dir, standard) in [(&out_dir, Standard::Fmi2), (&fmi3_dir, Standard::Fmi3)] {
        let ssp = dir.join(SSP_NAME);
        let components = write_ssp(&root.join(SSD_SOURCE), dir, &scenarios, standard, &ssp)?;
        println!(
            "wrote {}: {components} {} components, {} scenario parameter files",
            ssp.display(),
            standard.name(),
            scenarios.iter().filter(|s| s.number.is_some()).count()
        );
        written.push(ssp);
    }
    Ok(written)
}

/// Where the Linux libraries of the archives were built.
struct LinuxLibraries {
    x86_64: PathBuf,
    /// None where this machine cannot build for ARM.
    aarch64: Option<PathBuf>,
}

/// The Linux libraries against the glibc baseline (`zig.rs`); where zig does not install
/// (no PyPI), linked by this machine's own toolchain, and then they need its glibc.
fn linux_libraries(zig: Option<&crate::zig::Zig>, packages: &[&str]) -> Result<LinuxLibraries, String> {
    let arm = &crate::cross::ARM_LINUX;
    match zig {
        Some(zig) => Ok(LinuxLibraries {
            x86_64: zig.build_libraries("x86_64-unknown-linux-gnu", packages)?,
            aarch64: match arm.rust_target_installed() {
                true => Some(zig.build_libraries(arm.target, packages)?),
                false => arm.libraries_if_possible(packages, "the FMI 3.0 archives")?,
            },
        }),
        None => {
            let mut args = vec!["build", "--profile", "dist", "--lib"];
            args.extend(packages.iter().flat_map(|p| ["-p", *p]));
            cargo(&args)?;
            Ok(LinuxLibraries {
                x86_64: workspace_root().join("target/dist"),
                aarch64: arm.libraries_if_possible(packages, "the FMI 3.0 archives")?,
            })
        }
    }
}

/// The bench system (driver, plant, observer) as SSP: the hand-written SSD plus the FMUs it
/// names.
const SSD_SOURCE: &str = "ssp/SystemStructure.ssd";
const SSP_NAME: &str = "ObserverBench.ssp";

/// SSP 1.0 archive: SystemStructure.ssd at the root, every FMU the SSD references under
/// resources/, a parameter file per scenario under resources/scenarios/ and
/// documentation/index.html. The FMUs are stored, not deflated again: they are zip files
/// already. Returns the number of components.
fn write_ssp(
    ssd_path: &Path,
    fmu_dir: &Path,
    scenarios: &[scenario::Scenario],
    standard: Standard,
    path: &Path,
) -> Result<usize, String> {
    let ssd = std::fs::read_to_string(ssd_path).map_err(|e| format!("cannot read {}: {e}", ssd_path.display()))?;
    let mut entries = vec![(
        "SystemStructure.ssd".to_string(),
        ssd.clone().into_bytes(),
        CompressionMethod::Deflated,
    )];
    for source in component_sources(&ssd) {
        let file = source.strip_prefix("resources/").ok_or(format!(
            "{}: source \"{source}\" is not under resources/",
            ssd_path.display()
        ))?;
        let bytes = std::fs::read(fmu_dir.join(file)).map_err(|e| format!("{}: {source}: {e}", ssd_path.display()))?;
        entries.push((source.to_string(), bytes, CompressionMethod::Stored));
    }
    let components = entries.len() - 1;
    if components == 0 {
        return Err(format!("{} references no FMU", ssd_path.display()));
    }
    for scenario in scenarios {
        if let Some(ssv) = crate::system::ssv(scenario) {
            entries.push((
                crate::system::ssv_path(scenario),
                ssv.into_bytes(),
                CompressionMethod::Deflated,
            ));
        }
    }
    entries.push((
        "documentation/index.html".into(),
        crate::system::index_html(scenarios, standard).into_bytes(),
        CompressionMethod::Deflated,
    ));
    let out = std::fs::File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = ZipWriter::new(out);
    for (name, bytes, method) in entries {
        let options = SimpleFileOptions::default()
            .compression_method(method)
            .last_modified_time(DateTime::default())
            .unix_permissions(0o644);
        zip.start_file(name.as_str(), options)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        zip.write_all(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    zip.finish().map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(components)
}

/// FMI 3.0's name of an FMI 2.0 platform directory (FMI 3.0 section 2.5.1.1).
fn fmi3_platform(fmi2_platform: &'static str) -> &'static str {
    match fmi2_platform {
        "linux64" => "x86_64-linux",
        "win64" => "x86_64-windows",
        "darwin64" => "x86_64-darwin",
        other => other,
    }
}

/// The system's buses (FMI 3.0 terminals), declared once for every FMU.
const TERMINALS: &str = "modelDescription/terminals.toml";

fn read_terminals(path: &Path) -> Result<Vec<fmi3_build::terminals::Terminal>, String> {
    #[derive(serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct File {
        terminal: Vec<Declared>,
    }
    #[derive(serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Declared {
        name: String,
        description: String,
        members: Vec<String>,
    }
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let file: File = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(file
        .terminal
        .into_iter()
        .map(|d| fmi3_build::terminals::Terminal {
            name: d.name,
            description: d.description,
            members: d.members,
        })
        .collect())
}

/// The archive: the description, the binaries, the documentation, and `extra` files
/// (FMI 3.0's terminalsAndIcons.xml) under their paths.
fn write_archive(
    model: &Model,
    description: &str,
    binaries: &[Binary],
    extra: &[(String, Vec<u8>)],
    path: &Path,
) -> Result<(), String> {
    let mut entries: Vec<(String, Vec<u8>, u32)> =
        vec![("modelDescription.xml".into(), description.as_bytes().to_vec(), 0o644)];
    for binary in binaries {
        let bytes = std::fs::read(&binary.file).map_err(|e| format!("cannot read {}: {e}", binary.file.display()))?;
        let name = format!(
            "binaries/{}/{}.{}",
            binary.platform,
            model.model_identifier(),
            binary.extension
        );
        entries.push((name, bytes, 0o755));
    }
    let platforms: Vec<&str> = binaries.iter().map(|b| b.platform).collect();
    entries.push((
        "documentation/index.html".into(),
        crate::docs::index_html(model, &platforms).into_bytes(),
        0o644,
    ));
    entries.extend(extra.iter().map(|(name, bytes)| (name.clone(), bytes.clone(), 0o644)));
    let file = std::fs::File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = ZipWriter::new(file);
    for (name, bytes, mode) in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(mode);
        zip.start_file(name.as_str(), options)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        zip.write_all(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    zip.finish().map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(())
}

/// The `source` attribute of every `<ssd:Component ...>` start tag. xtask has no XML parser
/// of its own; the bench's reader (quick-xml) validates the full SSD when it loads the .ssp.
fn component_sources(ssd: &str) -> Vec<&str> {
    ssd.split("<ssd:Component ")
        .skip(1)
        .filter_map(|rest| rest.split('>').next())
        .filter_map(|tag| tag.split("source=\"").nth(1))
        .filter_map(|rest| rest.split('"').next())
        .collect()
}

/// Regenerates the variable tables of docs/variables.md; with `check_only`, fails if they
/// are stale.
pub fn update_variable_docs(check_only: bool) -> Result<(), String> {
    let root = workspace_root();
    let models = fmus()?
        .iter()
        .map(|f| Model::load(&f.description))
        .collect::<Result<Vec<_>, _>>()?;
    let path = root.join(VARIABLE_DOCS);
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let updated = crate::docs::with_variable_tables(&text, &models)?;
    if updated == text {
        return Ok(());
    }
    if check_only {
        return Err(format!(
            "{VARIABLE_DOCS}'s variable tables are stale: run `cargo xtask docs`"
        ));
    }
    std::fs::write(&path, updated).map_err(|e| format!("{}: {e}", path.display()))
}

const VARIABLE_DOCS: &str = "docs/variables.md";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn archives_are_byte_identical_for_the_same_inputs() {
        let model = Model::load(&fmus().unwrap()[0].description).unwrap();
        let dir = std::env::temp_dir().join(format!("xtask-repro-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let library = dir.join("fake.so");
        std::fs::write(&library, b"\x7fELF not really a library").unwrap();
        let binaries = [Binary {
            platform: "linux64",
            extension: "so",
            file: library,
        }];
        let (a, b) = (dir.join("a.fmu"), dir.join("b.fmu"));
        write_archive(&model, &model.shipped_xml(), &binaries, &[], &a).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1100));
        write_archive(&model, &model.shipped_xml(), &binaries, &[], &b).unwrap();
        let (a, b) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(a, b);
        // and the shipped description carries the binary's GUID
        assert!(model.shipped_xml().contains(&model.guid));
    }
}
