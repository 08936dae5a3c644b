//! The build step's verdicts on broken model descriptions: each names what is wrong.

use fmi2_build::Model;

const VALID: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Tiny" guid="@GUID@" description="test model"
  generationTool="test" generationDateAndTime="2026-01-01T00:00:00Z" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Tiny" canGetAndSetFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="1"><BaseUnit/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Mode"><Enumeration><Item name="a" value="1"/><Item name="b" value="3"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError"/><Category name="logEvents"/><Category name="logCalls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="1" causality="input" variability="continuous" description="input">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output" variability="continuous" description="output">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="3" causality="parameter" variability="fixed" description="gain">
      <Real unit="1" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="1" causality="parameter" variability="fixed" description="mode">
      <Enumeration declaredType="Mode" start="3"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2"/></Outputs>
    <InitialUnknowns><Unknown index="2"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

fn error_of(xml: &str) -> String {
    Model::from_xml(xml).expect_err("the description must be rejected")
}

#[test]
fn the_valid_description_passes_and_generates_code() {
    let model = Model::from_xml(VALID).unwrap();
    let code = model.rust_source().unwrap();
    assert!(code.contains("pub const U: usize = 0;"));
    assert!(code.contains("pub const MODE: u32 = 1;"));
    // Enumeration bounds come from its items.
    assert!(code.contains("min: Some(1.0_f64), max: Some(3.0_f64)"));
    assert!(model.shipped_xml().contains(&format!("guid=\"{}\"", model.guid)));
}

#[test]
fn the_guid_follows_every_edit() {
    let a = Model::from_xml(VALID).unwrap().guid;
    let b = Model::from_xml(&VALID.replace("description=\"gain\"", "description=\"gain!\""))
        .unwrap()
        .guid;
    assert_ne!(a, b);
    assert_eq!(a.len(), 38);
}

#[test]
fn malformed_xml_names_the_line() {
    let e = error_of(&VALID.replace("<Real unit=\"m/s\"/>", "<Real unit=\"m/s\">"));
    assert!(e.contains("line"), "{e}");
}

#[test]
fn duplicate_value_reference_names_the_variable() {
    let e = error_of(&VALID.replace("name=\"y\" valueReference=\"2\"", "name=\"y\" valueReference=\"1\""));
    assert!(e.contains("\"y\"") && e.contains("value reference 1"), "{e}");
    // the line the variable's tag starts on
    let line = VALID.lines().position(|l| l.contains("name=\"y\"")).unwrap() + 1;
    assert!(e.contains(&format!("line {line}")), "line {line} expected: {e}");
}

#[test]
fn same_value_reference_in_another_base_type_is_fine() {
    // "mode" (Integer) and "u" (Real) both use 1, which FMI 2.0 allows.
    Model::from_xml(VALID).unwrap();
}

#[test]
fn missing_start_on_an_input_names_it() {
    let e = error_of(&VALID.replace("<Real unit=\"m/s\" start=\"0\"/>", "<Real unit=\"m/s\"/>"));
    assert!(e.contains("\"u\"") && e.contains("start"), "{e}");
}

#[test]
fn unknown_unit_names_the_variable_and_unit() {
    let e = error_of(&VALID.replace(
        "<Real unit=\"1\" start=\"2\" min=\"0\"/>",
        "<Real unit=\"furlong\" start=\"2\"/>",
    ));
    assert!(e.contains("\"k\"") && e.contains("furlong"), "{e}");
}

#[test]
fn start_outside_its_range_is_rejected() {
    let e = error_of(&VALID.replace("start=\"2\" min=\"0\"", "start=\"-2\" min=\"0\""));
    assert!(e.contains("\"k\""), "{e}");
    let e = error_of(&VALID.replace("declaredType=\"Mode\" start=\"3\"", "declaredType=\"Mode\" start=\"7\""));
    assert!(e.contains("\"mode\""), "{e}");
}

#[test]
fn wrong_model_structure_is_rejected() {
    let e = error_of(&VALID.replace(
        "<Outputs><Unknown index=\"2\"/></Outputs>",
        "<Outputs><Unknown index=\"1\"/></Outputs>",
    ));
    assert!(e.contains("Outputs"), "{e}");
    let e = error_of(&VALID.replace("<InitialUnknowns><Unknown index=\"2\"/></InitialUnknowns>", ""));
    assert!(e.contains("InitialUnknowns"), "{e}");
}

#[test]
fn a_hand_written_guid_is_refused() {
    let e = error_of(&VALID.replace("@GUID@", "{1234}"));
    assert!(e.contains("guid"), "{e}");
}

#[test]
fn duplicate_names_bad_causality_and_missing_descriptions() {
    let e = error_of(&VALID.replace("name=\"y\"", "name=\"u\""));
    assert!(e.contains("\"u\"") && e.contains("twice"), "{e}");
    let e = error_of(&VALID.replace(
        "causality=\"output\" variability=\"continuous\"",
        "causality=\"output\" variability=\"fixed\"",
    ));
    assert!(e.contains("\"y\""), "{e}");
    let e = error_of(&VALID.replace(" description=\"output\"", ""));
    assert!(e.contains("\"y\"") && e.contains("description"), "{e}");
}

#[test]
fn log_categories_begin_with_the_layers_and_name_each_once() {
    let e = error_of(&VALID.replace("<Category name=\"logCalls\"/>", ""));
    assert!(e.contains("LogCategories"), "{e}");
    let own = "<Category name=\"logCalls\"/><Category name=\"logModel\"/>";
    assert!(Model::from_xml(&VALID.replace("<Category name=\"logCalls\"/>", own)).is_ok());
    let twice = "<Category name=\"logCalls\"/><Category name=\"logEvents\"/>";
    let e = error_of(&VALID.replace("<Category name=\"logCalls\"/>", twice));
    assert!(e.contains("logEvents") && e.contains("twice"), "{e}");
}

#[test]
fn model_exchange_is_not_offered() {
    let e = error_of(&VALID.replace(
        "<UnitDefinitions>",
        "<ModelExchange modelIdentifier=\"Tiny\"/>\n  <UnitDefinitions>",
    ));
    assert!(e.contains("ModelExchange"), "{e}");
}

#[test]
fn constant_names_that_collide_are_refused() {
    let xml = VALID
        .replace("name=\"y\" valueReference=\"2\"", "name=\"Y\" valueReference=\"2\"")
        .replace("name=\"k\" valueReference=\"3\"", "name=\"y\" valueReference=\"3\"");
    let model = Model::from_xml(&xml).unwrap();
    let e = model.rust_source().unwrap_err();
    assert!(e.contains("\"Y\"") && e.contains("\"y\""), "{e}");
}
