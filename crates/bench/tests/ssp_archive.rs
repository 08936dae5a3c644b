//! fmu/ObserverBench.ssp as `cargo xtask fmu` writes it: the committed SSD and the packaged
//! FMUs, byte for byte, with fixed timestamps, a parameter file per scenario whose names
//! fit the FMUs, a documentation page; and an SSD whose bindings fit the FMUs.

mod common;

use fmi2_import::Fmu;
use std::io::Read;

#[test]
fn the_archive_holds_the_committed_ssd_and_the_packaged_fmus() {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(common::ssp_path()).unwrap()).unwrap();
    let root = common::workspace();
    let expected = [
        ("SystemStructure.ssd", root.join("ssp/SystemStructure.ssd")),
        ("resources/ScenarioDriver.fmu", root.join("fmu/ScenarioDriver.fmu")),
        ("resources/VehiclePlant.fmu", root.join("fmu/VehiclePlant.fmu")),
        (
            "resources/VelocityFrictionObserver.fmu",
            root.join("fmu/VelocityFrictionObserver.fmu"),
        ),
    ];
    let scenarios = common::scenarios();
    let mut rest: Vec<String> = scenarios
        .iter()
        .map(|s| format!("resources/scenarios/{}.ssv", s.id))
        .collect();
    rest.push("documentation/index.html".into());
    assert_eq!(archive.len(), expected.len() + rest.len());
    let names: Vec<String> = (expected.len()..archive.len())
        .map(|i| archive.by_index(i).unwrap().name().unwrap().to_string())
        .collect();
    assert_eq!(names, rest);
    for (i, (name, source)) in expected.iter().enumerate() {
        let mut entry = archive.by_index(i).unwrap();
        assert_eq!(entry.name().unwrap(), *name, "entry order is fixed");
        let stamp = entry.last_modified().expect("a timestamp");
        assert_eq!(
            (stamp.year(), stamp.month(), stamp.day()),
            (1980, 1, 1),
            "{name}: timestamps are fixed"
        );
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        assert!(
            bytes == std::fs::read(source).unwrap(),
            "{name} differs from {}: run `cargo xtask fmu`",
            source.display()
        );
    }
}

/// Each scenario's SSV sets, with component-prefixed names, parameters that exist in the
/// FMU with the type given: the driver's number and the scenario's own parameters.
#[test]
fn every_scenario_file_names_parameters_of_the_fmus() {
    let ssp = common::ssp();
    let mut archive = zip::ZipArchive::new(std::fs::File::open(common::ssp_path()).unwrap()).unwrap();
    let fmus: Vec<(String, Fmu)> = ssp
        .system
        .components
        .iter()
        .enumerate()
        .map(|(i, c)| (c.name.clone(), Fmu::open(&ssp.fmu_path(i)).unwrap()))
        .collect();
    for scenario in common::scenarios() {
        let mut xml = String::new();
        archive
            .by_name(&format!("resources/scenarios/{}.ssv", scenario.id))
            .unwrap()
            .read_to_string(&mut xml)
            .unwrap();
        let number = format!(
            r#"<ssv:Parameter name="Driver.scenarioNumber"><ssv:Integer value="{}"/>"#,
            scenario.number.unwrap()
        );
        assert!(xml.contains(&number), "{}: {xml}", scenario.id);
        for entry in xml.split(r#"<ssv:Parameter name=""#).skip(1) {
            let (name, rest) = entry.split_once('"').unwrap();
            let kind = rest.split("<ssv:").nth(1).and_then(|r| r.split(' ').next()).unwrap();
            let (component, variable) = name.split_once('.').unwrap();
            let fmu = &fmus.iter().find(|(c, _)| c == component).unwrap().1;
            let v = fmu.description.variables.iter().find(|v| v.name == variable);
            assert!(
                v.is_some_and(|v| v.causality == "parameter" && v.kind == kind),
                "{}: {name} ({kind}) is not such a parameter",
                scenario.id
            );
        }
    }
}

#[test]
fn every_binding_names_a_parameter_of_its_fmu_and_the_vehicle_agrees() {
    let ssp = common::ssp();
    for (i, component) in ssp.system.components.iter().enumerate() {
        let fmu = Fmu::open(&ssp.fmu_path(i)).unwrap();
        for (name, _) in &component.parameters {
            let variable = fmu.description.variables.iter().find(|v| &v.name == name);
            assert!(
                variable.is_some_and(|v| v.causality == "parameter"),
                "{}.{name} is bound in the SSD but is not a parameter of the FMU",
                component.name
            );
        }
    }
    // The observer knows the plant it watches: the same vehicle on both sides.
    let value = |component: &str, name: &str| {
        let c = ssp.system.component(component).unwrap();
        c.parameters
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_f64())
            .unwrap()
    };
    for (plant, observer) in [
        ("mass", "m"),
        ("yawInertia", "Iz"),
        ("lf", "lf"),
        ("lr", "lr"),
        ("trackFront", "bf"),
        ("trackRear", "br"),
        ("cgHeight", "h"),
        ("wheelRadius", "Reff"),
        ("wheelInertia", "Iw"),
        ("bearingFriction", "B"),
        ("g", "g"),
        ("corneringStiffnessFront", "CyFront"),
        ("corneringStiffnessRear", "CyRear"),
        ("corneringStiffnessPeakLoadFactor", "CyPeakLoadFactor"),
        ("frictionLoadSensitivity", "frictionLoadSensitivity"),
    ] {
        assert_eq!(
            value("Plant", plant),
            value("Observer", observer),
            "Plant.{plant} vs Observer.{observer}"
        );
    }
}
