//! Paths of the packaged system and the scenario files, shared by the bench's tests.
#![allow(dead_code)]

use bench::ssp::Ssp;
use std::path::PathBuf;

pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A file `cargo xtask fmu` writes, which must exist.
pub fn packaged(relative: &str) -> PathBuf {
    let path = workspace().join(relative);
    assert!(
        path.exists(),
        "{} is missing: run `cargo xtask fmu` first",
        path.display()
    );
    path
}

pub fn ssp_path() -> PathBuf {
    packaged("fmu/ObserverBench.ssp")
}

pub fn ssp() -> Ssp {
    Ssp::open(&ssp_path()).expect("the packaged SSP opens")
}

/// The same system with the FMI 3.0 archives.
pub fn fmi3_ssp_path() -> PathBuf {
    packaged("fmu/fmi3/ObserverBench.ssp")
}

/// The VehiclePlant inputs a scenario plays (the ScenarioDriver's outputs).
pub const PLANT_INPUTS: [&str; 8] = [
    "steeringWheelAngle",
    "mu_road",
    "speedSetpoint",
    "brakeTorqueCommand",
    "mu_road_left",
    "mu_road_right",
    "roadBank",
    "roadGrade",
];

/// A system with open inputs, as a user's own SSD may have: the packaged VehiclePlant
/// alone, its driver and road inputs fed from the system's connectors, which the
/// master plays. Written once per test process.
pub fn open_plant_ssp() -> Ssp {
    let path = std::env::temp_dir().join(format!("bench-open-plant-{}.ssp", std::process::id()));
    if !path.exists() {
        let inputs = PLANT_INPUTS;
        let connector = |name: &str, kind: &str| {
            format!(r#"<ssd:Connector name="{name}" kind="{kind}"><ssc:Real/></ssd:Connector>"#)
        };
        let system: String = inputs.iter().map(|n| connector(n, "input")).collect();
        let plant: String = inputs
            .iter()
            .map(|n| connector(n, "input"))
            .chain(["mu", "vx", "ay", "delta_fl"].iter().map(|n| connector(n, "output")))
            .collect();
        let connections: String = inputs
            .iter()
            .map(|n| format!(r#"<ssd:Connection startConnector="{n}" endElement="Plant" endConnector="{n}"/>"#))
            .collect();
        let ssd = format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="OpenPlant">
  <ssd:System name="OpenPlant">
    <ssd:Connectors>{system}</ssd:Connectors>
    <ssd:Elements>
      <ssd:Component name="Plant" source="resources/VehiclePlant.fmu" type="application/x-fmu-sharedlibrary">
        <ssd:Connectors>{plant}</ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>{connections}</ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>"#
        );
        let fmu = std::fs::read(workspace().join("fmu/VehiclePlant.fmu")).expect("run `cargo xtask fmu` first");
        let partial = path.with_extension(format!("partial-{:?}", std::thread::current().id()));
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&partial).expect("temp file"));
        let options = zip::write::SimpleFileOptions::default();
        for (name, bytes) in [
            ("SystemStructure.ssd", ssd.into_bytes()),
            ("resources/VehiclePlant.fmu", fmu),
        ] {
            zip.start_file(name, options).expect("zip entry");
            std::io::Write::write_all(&mut zip, &bytes).expect("zip write");
        }
        zip.finish().expect("zip");
        // Tests of one process may race here: the rename makes the archive appear whole.
        std::fs::rename(&partial, &path).expect("rename");
    }
    Ssp::open(&path).expect("the open-plant SSP opens")
}

pub fn scenario_dir() -> PathBuf {
    workspace().join("scenarios")
}

pub fn scenarios() -> Vec<scenario::Scenario> {
    scenario::Scenario::load_dir(&scenario_dir()).expect("every scenario file parses")
}

pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bench-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// A packaged FMU (FMI 2.0 in fmu/, 3.0 in fmu/fmi3/) and the binaries it holds, as
/// (entry name, bytes), in archive order.
pub struct ShippedArchive {
    pub path: PathBuf,
    pub binaries: Vec<(String, Vec<u8>)>,
}

/// Every packaged FMU of both standards, sorted by path within each directory.
pub fn shipped_archives() -> Vec<ShippedArchive> {
    use std::io::Read;
    let mut out = Vec::new();
    for dir in ["fmu", "fmu/fmi3"] {
        let dir = packaged(dir);
        let mut paths: Vec<_> = std::fs::read_dir(&dir)
            .expect("the FMU directory reads")
            .map(|e| e.expect("an entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "fmu"))
            .collect();
        paths.sort();
        for path in paths {
            let file = std::fs::File::open(&path).expect("the FMU opens");
            let mut zip = zip::ZipArchive::new(file).expect("the FMU is a zip archive");
            let mut binaries = Vec::new();
            for k in 0..zip.len() {
                let mut entry = zip.by_index(k).expect("an entry reads");
                let name = entry.name().expect("an entry's name is UTF-8").to_string();
                if name.starts_with("binaries/") && !name.ends_with('/') {
                    let mut bytes = Vec::new();
                    entry.read_to_end(&mut bytes).expect("the binary reads");
                    binaries.push((name, bytes));
                }
            }
            out.push(ShippedArchive { path, binaries });
        }
    }
    out
}
