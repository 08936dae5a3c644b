//! The FMI 2.0 -> 3.0 mapping on the repository's descriptions and on constructs it must
//! refuse. fmpy validates the generated descriptions against the FMI 3.0 schema in
//! tests/python/test_fmi3_description.py.

use fmi3_build::mapping::{self, Rule};
use fmi3_build::model_description;
use std::collections::BTreeMap;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn sources() -> Vec<(String, String)> {
    let mut paths: Vec<_> = std::fs::read_dir(root().join("modelDescription"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .collect();
    paths.push(root().join("crates/fmi2-trivial/Trivial.xml"));
    paths.sort();
    paths
        .into_iter()
        .map(|p| (p.display().to_string(), std::fs::read_to_string(&p).unwrap()))
        .collect()
}

/// (element, name, valueReference, causality) of every variable element of `xml`.
fn variables(xml: &str, parent: &str) -> Vec<(String, String, String, String)> {
    let mut out = Vec::new();
    fmi2_schema::xml::walk(xml, |e| {
        if e.parent == Some(parent) {
            let a = |k: &str| e.attributes.get(k).cloned().unwrap_or_default();
            out.push((e.name.to_string(), a("name"), a("valueReference"), a("causality")));
        }
        Ok(())
    })
    .unwrap();
    out
}

#[test]
fn every_variable_keeps_its_name_value_reference_and_causality_and_time_is_added() {
    for (path, source) in sources() {
        let xml = model_description(&source, "{token}").unwrap_or_else(|e| panic!("{path}: {e}"));
        assert!(xml.contains("fmiVersion=\"3.0\"") && xml.contains("instantiationToken=\"{token}\""));
        let before = variables(&source, "ModelVariables");
        let after = variables(&xml, "ModelVariables");
        assert_eq!(
            after[0],
            ("Float64".into(), "time".into(), "0".into(), "independent".into())
        );
        assert_eq!(before.len() + 1, after.len(), "{path}");
        for (b, a) in before.iter().zip(&after[1..]) {
            assert_eq!((&b.1, &b.2, &b.3), (&a.1, &a.2, &a.3), "{path}");
        }
    }
}

#[test]
fn model_structure_names_the_outputs_by_value_reference() {
    let source = &sources()
        .into_iter()
        .find(|(p, _)| p.ends_with("Trivial.xml"))
        .unwrap()
        .1;
    let xml = model_description(source, "t").unwrap();
    // index 5 of the Trivial's variables is y0 at value reference 100.
    assert!(source.contains("<Unknown index=\"5\"/>"));
    assert!(
        xml.contains("<Output valueReference=\"100\"/>") && xml.contains("<InitialUnknown valueReference=\"100\"/>")
    );
}

#[test]
fn the_table_says_what_each_renamed_or_dropped_construct_becomes() {
    let rule = |table: &[(&str, Rule)], key: &str| table.iter().find(|(k, _)| *k == key).map(|&(_, r)| r);
    let expected = [
        (rule(mapping::ROOT, "guid"), Rule::Renamed("instantiationToken")),
        (
            rule(mapping::CO_SIMULATION, "canGetAndSetFMUstate"),
            Rule::Renamed("canGetAndSetFMUState"),
        ),
        (
            rule(mapping::CO_SIMULATION, "canSerializeFMUstate"),
            Rule::Renamed("canSerializeFMUState"),
        ),
        (
            rule(mapping::CO_SIMULATION, "providesDirectionalDerivative"),
            Rule::Renamed("providesDirectionalDerivatives"),
        ),
        (
            rule(mapping::CO_SIMULATION, "canNotUseMemoryManagementFunctions"),
            Rule::DroppedIf("true"),
        ),
        (
            rule(mapping::CO_SIMULATION, "canRunAsynchronuously"),
            Rule::DroppedIf("false"),
        ),
        (rule(mapping::UNKNOWN, "index"), Rule::Rewritten("valueReference")),
    ];
    for (got, want) in expected {
        assert_eq!(got, Some(want));
    }
    let types: BTreeMap<_, _> = mapping::TYPES.iter().map(|&(a, b, _)| (a, b)).collect();
    assert_eq!(types["Real"], "Float64");
    assert_eq!(types["Integer"], "Int32");
}

fn trivial() -> String {
    sources()
        .into_iter()
        .find(|(p, _)| p.ends_with("Trivial.xml"))
        .unwrap()
        .1
}

#[test]
fn a_construct_the_mapping_lacks_is_an_error_naming_it_and_its_line() {
    let cases = [
        // an attribute no table lists
        (
            trivial().replace("name=\"gain\"", "name=\"gain\" unknownAttribute=\"1\""),
            "unknownAttribute=\"1\" has no FMI 3.0 counterpart",
        ),
        // a dropped attribute with a value FMI 3.0 cannot express
        (
            trivial().replace("canRunAsynchronuously=\"false\"", "canRunAsynchronuously=\"true\""),
            "canRunAsynchronuously=\"true\" cannot be said in FMI 3.0",
        ),
        // an element no table lists
        (
            trivial().replace(
                "<ModelVariables>",
                "<VendorAnnotations><Tool name=\"x\"/></VendorAnnotations>\n  <ModelVariables>",
            ),
            "<VendorAnnotations> in <fmiModelDescription> has no FMI 3.0 counterpart",
        ),
        // FMI 3.0's independent variable taken
        (
            trivial().replace("name=\"gain\"", "name=\"time\""),
            "are FMI 3.0's independent variable's",
        ),
        // a value reference shared across base types, which FMI 2.0 allows
        (
            trivial().replace(
                "name=\"mode\" valueReference=\"400\"",
                "name=\"mode\" valueReference=\"200\"",
            ),
            "\"mode\" has value reference 200, as \"gain\" has",
        ),
        // an FMI 3.0 source
        (
            trivial().replace("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\""),
            "must be an FMI 2.0 description",
        ),
    ];
    for (xml, needle) in cases {
        let err = model_description(&xml, "t").unwrap_err();
        assert!(err.contains(needle), "{err}");
        assert!(err.starts_with("line "), "{err}");
    }
}

#[test]
fn a_continuous_integer_becomes_discrete() {
    let declared = "name=\"steps\" valueReference=\"300\" causality=\"output\" variability=\"discrete\"";
    assert!(
        trivial().contains(declared),
        "the Trivial's steps declaration changed: update this test"
    );
    let xml = trivial().replace(declared, &declared.replace("discrete", "continuous"));
    let out = model_description(&xml, "t").unwrap();
    let steps = out.lines().find(|l| l.contains("name=\"steps\"")).unwrap();
    assert!(
        steps.trim_start().starts_with("<Int32 ") && steps.contains("variability=\"discrete\""),
        "{steps}"
    );
}
