//! An FMI 3.0 modelDescription.xml as typed variables, as much of it as a Co-Simulation
//! importer uses: the root's attributes (instantiationToken), the `<CoSimulation>`
//! element's, and every variable with its type, value reference, causality, variability
//! and start value. Each element keeps its line, so that every error can name it.
//! It reads what FMI 3.0 allows (arrays, clocks, binaries) without refusing it; a master
//! that cannot exchange a type says so when it wires the variable.

use fmi2_schema::xml::{Element, walk};
use std::collections::BTreeMap;

#[derive(Clone, Debug, Default)]
pub struct ModelDescription {
    /// The root element's attributes (fmiVersion, modelName, instantiationToken, ...).
    pub attributes: BTreeMap<String, String>,
    /// The `<CoSimulation>` element's attributes, if present; its `modelIdentifier` names
    /// the binary.
    pub co_simulation: Option<BTreeMap<String, String>>,
    pub variables: Vec<Variable>,
}

impl ModelDescription {
    /// The variable named `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

/// The variable elements of FMI 3.0 (section 2.4.7), named as the XML names them.
const TYPES: [&str; 15] = [
    "Float32",
    "Float64",
    "Int8",
    "UInt8",
    "Int16",
    "UInt16",
    "Int32",
    "UInt32",
    "Int64",
    "UInt64",
    "Boolean",
    "String",
    "Binary",
    "Enumeration",
    "Clock",
];

#[derive(Clone, Debug, Default)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    /// The element's name: "Float64", "Int32", "Enumeration", ... (FMI 3.0 section 2.4.7)
    pub kind: String,
    /// As written; FMI 3.0's default "local" when absent.
    pub causality: String,
    /// As written; FMI 3.0's default for the type when absent ("continuous" for floats,
    /// "discrete" otherwise).
    pub variability: String,
    /// The start value as written: the `start` attribute, or for String and Binary the
    /// `<Start value>` children joined by spaces (an array has several).
    pub start: Option<String>,
    /// The element's attributes (unit, declaredType, min, max, ...).
    pub attributes: BTreeMap<String, String>,
    /// How many `<Dimension>` children it has: 0 for a scalar.
    pub dimensions: usize,
    pub line: usize,
}

impl Variable {
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.attributes.get(key).map(String::as_str)
    }
}

pub fn parse(xml: &str) -> Result<ModelDescription, String> {
    let mut md = ModelDescription::default();
    let mut seen_root = false;
    walk(xml, |element| {
        let Element {
            local,
            parent_local,
            depth,
            attributes,
            line,
            ..
        } = element;
        match (depth, parent_local, local) {
            (0, _, "fmiModelDescription") => {
                seen_root = true;
                md.attributes = attributes;
            }
            (0, _, other) => {
                return Err(format!(
                    "line {line}: the root element is <{other}>, not <fmiModelDescription>"
                ));
            }
            (1, _, "CoSimulation") => md.co_simulation = Some(attributes),
            (2, Some("ModelVariables"), kind) if TYPES.contains(&kind) => {
                md.variables.push(variable(kind, attributes, line)?);
            }
            (3, Some(kind), "Dimension") if TYPES.contains(&kind) => {
                if let Some(v) = md.variables.last_mut() {
                    v.dimensions += 1;
                }
            }
            (3, Some("String" | "Binary"), "Start") => {
                if let Some(v) = md.variables.last_mut() {
                    let value = attributes.get("value").cloned().unwrap_or_default();
                    v.start = Some(match v.start.take() {
                        Some(before) => format!("{before} {value}"),
                        None => value,
                    });
                }
            }
            _ => {}
        }
        Ok(())
    })?;
    if !seen_root {
        return Err("no <fmiModelDescription> element".into());
    }
    Ok(md)
}

fn variable(kind: &str, mut attributes: BTreeMap<String, String>, line: usize) -> Result<Variable, String> {
    let name = attributes
        .remove("name")
        .ok_or(format!("line {line}: <{kind}> without a name"))?;
    let value_reference = attributes
        .remove("valueReference")
        .ok_or(format!("line {line}: {name} has no valueReference"))?;
    let value_reference = value_reference.trim().parse().map_err(|_| {
        format!("line {line}: {name}'s valueReference \"{value_reference}\" is not an unsigned 32-bit number")
    })?;
    let causality = attributes.remove("causality").unwrap_or_else(|| "local".into());
    let variability = attributes.remove("variability").unwrap_or_else(|| {
        if kind.starts_with("Float") {
            "continuous".into()
        } else {
            "discrete".into()
        }
    });
    let start = attributes.remove("start");
    Ok(Variable {
        name,
        value_reference,
        kind: kind.into(),
        causality,
        variability,
        start,
        attributes,
        dimensions: 0,
        line,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{token}">
  <CoSimulation modelIdentifier="M"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="1" causality="input" start="2.5" unit="m/s"/>
    <Enumeration name="mode" valueReference="2" causality="parameter" variability="fixed" declaredType="Mode" start="2"/>
    <String name="label" valueReference="3" causality="parameter" variability="fixed">
      <Start value="hello"/>
    </String>
    <Float64 name="table" valueReference="4" causality="parameter" variability="tunable" start="1 2 3">
      <Dimension start="3"/>
    </Float64>
    <Boolean name="on" valueReference="5"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1"/>
  </ModelStructure>
</fmiModelDescription>
"#;

    #[test]
    fn every_variable_with_its_type_start_and_defaults() {
        let md = parse(SMALL).unwrap();
        assert_eq!(md.co_simulation.as_ref().unwrap()["modelIdentifier"], "M");
        assert_eq!(md.attributes["instantiationToken"], "{token}");
        let names: Vec<&str> = md.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["time", "u", "mode", "label", "table", "on"]);
        let u = md.variable("u").unwrap();
        assert_eq!(
            (u.value_reference, u.kind.as_str(), u.causality.as_str()),
            (1, "Float64", "input")
        );
        assert_eq!(
            (u.variability.as_str(), u.start.as_deref(), u.attr("unit")),
            ("continuous", Some("2.5"), Some("m/s"))
        );
        let mode = md.variable("mode").unwrap();
        assert_eq!(
            (mode.kind.as_str(), mode.attr("declaredType")),
            ("Enumeration", Some("Mode"))
        );
        assert_eq!(md.variable("label").unwrap().start.as_deref(), Some("hello"));
        assert_eq!(md.variable("table").unwrap().dimensions, 1);
        let on = md.variable("on").unwrap();
        assert_eq!(
            (on.causality.as_str(), on.variability.as_str(), on.start.as_deref()),
            ("local", "discrete", None)
        );
        assert!(
            md.variables
                .iter()
                .filter(|v| v.name != "table")
                .all(|v| v.dimensions == 0)
        );
    }

    #[test]
    fn unreadable_descriptions_are_refused_with_the_line() {
        let refused = |xml: &str| parse(xml).err().unwrap();
        assert!(refused("<fmiModelDescription").contains("malformed XML"));
        assert!(refused(r#"<fmiModelDescriptionX fmiVersion="3.0"/>"#).contains("not <fmiModelDescription>"));
        let bad_vr = SMALL.replace(r#"name="u" valueReference="1""#, r#"name="u" valueReference="-1""#);
        let message = refused(&bad_vr);
        assert!(message.starts_with("line 6: u's valueReference \"-1\""), "{message}");
        let nameless = SMALL.replace(r#"<Boolean name="on" "#, "<Boolean ");
        assert!(refused(&nameless).contains("<Boolean> without a name"));
    }
}
