//! modelDescription.xml into plain structs, with the line of every element kept for
//! error messages.

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};
use std::collections::BTreeMap;

#[derive(Clone, Debug, Default)]
pub struct ModelDescription {
    /// The root element's attributes (fmiVersion, modelName, guid, ...).
    pub attributes: BTreeMap<String, String>,
    /// The `<CoSimulation>` element's attributes, if present.
    pub co_simulation: Option<BTreeMap<String, String>>,
    pub has_model_exchange: bool,
    pub units: Vec<Unit>,
    pub simple_types: Vec<SimpleType>,
    pub log_categories: Vec<(String, String)>,
    pub default_experiment: BTreeMap<String, String>,
    pub variables: Vec<ScalarVariable>,
    /// 1-based indices into `variables`, as the XML writes them.
    pub outputs: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
}

impl ModelDescription {
    /// The Co-Simulation interface's `modelIdentifier` (the binary's name), if declared.
    pub fn model_identifier(&self) -> Option<&str> {
        self.co_simulation
            .as_ref()
            .and_then(|cs| cs.get("modelIdentifier"))
            .map(String::as_str)
    }

    /// The root element's `guid` attribute, if present.
    pub fn guid(&self) -> Option<&str> {
        self.attributes.get("guid").map(String::as_str)
    }

    /// The variable named `name`.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

#[derive(Clone, Debug, Default)]
pub struct Unit {
    pub name: String,
    /// SI base-unit exponents (kg, m, s, A, K, mol, cd, rad) as written.
    pub base_unit: BTreeMap<String, String>,
    pub line: usize,
}

#[derive(Clone, Debug, Default)]
pub struct SimpleType {
    pub name: String,
    /// "Real", "Integer", "Boolean", "String" or "Enumeration".
    pub kind: String,
    pub attributes: BTreeMap<String, String>,
    /// (name, value, description) of an Enumeration's items.
    pub items: Vec<(String, i64, String)>,
    pub line: usize,
}

#[derive(Clone, Debug, Default)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: String,
    pub description: Option<String>,
    pub causality: String,
    pub variability: String,
    pub initial: Option<String>,
    /// "Real", "Integer", "Boolean", "String" or "Enumeration".
    pub kind: String,
    /// The attributes of the type element (start, unit, min, max, declaredType, ...).
    pub type_attributes: BTreeMap<String, String>,
    pub line: usize,
}

impl ScalarVariable {
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.type_attributes.get(key).map(String::as_str)
    }

    /// The value reference as a number, if it is one.
    pub fn vr(&self) -> Option<u32> {
        self.value_reference.parse().ok()
    }
}

#[derive(Clone, Debug, Default)]
pub struct Unknown {
    pub index: String,
    pub dependencies: Option<String>,
    pub line: usize,
}

/// An element's attributes by local name (a namespace prefix dropped), unescaped; `line`
/// goes into the error.
fn attributes(e: &BytesStart, line: usize) -> Result<BTreeMap<String, String>, String> {
    let mut map = BTreeMap::new();
    for attr in e.attributes() {
        let attr = attr.map_err(|err| format!("line {line}: malformed attribute: {err}"))?;
        let key = attr.key.local_name().as_ref().to_string();
        let value = attr
            .normalized_value(quick_xml::XmlVersion::Implicit1_0)
            .map_err(|err| format!("line {line}: attribute {key}: {err}"))?
            .into_owned();
        map.insert(key, value);
    }
    Ok(map)
}

/// The 1-based line of a byte offset into `xml`.
fn line_of(xml: &str, offset: u64) -> usize {
    let end = usize::try_from(offset).unwrap_or(xml.len()).min(xml.len());
    xml.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() + 1
}

/// Every start or empty tag of `xml`, in document order, with its name as written and its
/// local name (a namespace prefix dropped), its parent's (as written), its depth (the root
/// is 0), its attributes and the line the tag starts on. Malformed XML, or a file that ends
/// inside an element, is an error with its line. Shared with the bench's SSD reader.
pub fn walk(xml: &str, mut visit: impl FnMut(Element) -> Result<(), String>) -> Result<(), String> {
    let mut reader = Reader::from_str(xml);
    reader.config_mut().trim_text(true);
    // The open elements: name as written, local name, and the line each opened on.
    let mut path: Vec<(String, String, usize)> = Vec::new();
    // Lines are counted from the previous tag on, not from the start of the file for each
    // tag, which made reading a description quadratic in its length.
    let (mut counted_to, mut line) = (0usize, 1usize);
    loop {
        let offset = reader.buffer_position();
        let event = reader
            .read_event()
            .map_err(|err| format!("line {}: malformed XML: {err}", line_of(xml, reader.error_position())))?;
        // The reader's position is the end of the previous event: skip the whitespace
        // between, so that the line is the one the tag starts on.
        let start = usize::try_from(offset).unwrap_or(xml.len()).min(xml.len());
        let tag_start = start + xml[start..].len() - xml[start..].trim_start().len();
        line += xml.as_bytes()[counted_to..tag_start]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        counted_to = tag_start;
        let (element, is_empty) = match &event {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(_) => {
                path.pop();
                continue;
            }
            Event::Eof => {
                if let Some((open, _, opened)) = path.last() {
                    return Err(format!(
                        "line {opened}: malformed XML: the file ends inside <{open}>, opened here"
                    ));
                }
                return Ok(());
            }
            _ => continue,
        };
        let name = element.name().as_ref().to_string();
        let local = element.local_name().as_ref().to_string();
        visit(Element {
            attributes: attributes(element, line)?,
            parent: path.last().map(|(p, _, _)| p.as_str()),
            parent_local: path.last().map(|(_, p, _)| p.as_str()),
            depth: path.len(),
            name: &name,
            local: &local,
            line,
        })?;
        if !is_empty {
            path.push((name, local, line));
        }
    }
}

/// One tag, as [`walk`] hands it over.
pub struct Element<'a> {
    /// As written, with any namespace prefix.
    pub name: &'a str,
    /// Without the prefix.
    pub local: &'a str,
    /// The parent's name as written, and without its prefix.
    pub parent: Option<&'a str>,
    pub parent_local: Option<&'a str>,
    pub depth: usize,
    pub attributes: BTreeMap<String, String>,
    pub line: usize,
}

pub fn parse(xml: &str) -> Result<ModelDescription, String> {
    let mut md = ModelDescription::default();
    let mut seen_root = false;
    walk(xml, |element| {
        let Element {
            name,
            parent,
            attributes: attrs,
            line,
            ..
        } = element;
        let parent = parent.unwrap_or("");
        match (parent, name) {
            ("", "fmiModelDescription") => {
                seen_root = true;
                md.attributes = attrs;
            }
            ("", other) => {
                return Err(format!(
                    "line {line}: the root element is <{other}>, not <fmiModelDescription>"
                ));
            }
            ("fmiModelDescription", "CoSimulation") => md.co_simulation = Some(attrs),
            ("fmiModelDescription", "ModelExchange") => md.has_model_exchange = true,
            ("fmiModelDescription", "DefaultExperiment") => md.default_experiment = attrs,
            ("UnitDefinitions", "Unit") => md.units.push(Unit {
                name: attrs.get("name").cloned().unwrap_or_default(),
                base_unit: BTreeMap::new(),
                line,
            }),
            ("Unit", "BaseUnit") => {
                if let Some(unit) = md.units.last_mut() {
                    unit.base_unit = attrs;
                }
            }
            ("TypeDefinitions", "SimpleType") => md.simple_types.push(SimpleType {
                name: attrs.get("name").cloned().unwrap_or_default(),
                line,
                ..SimpleType::default()
            }),
            ("SimpleType", kind) => {
                if let Some(t) = md.simple_types.last_mut() {
                    t.kind = kind.to_string();
                    t.attributes = attrs;
                }
            }
            ("Enumeration", "Item") => {
                let t = md
                    .simple_types
                    .last_mut()
                    .ok_or(format!("line {line}: <Item> outside a type"))?;
                let item = attrs.get("name").cloned().unwrap_or_default();
                let value = attrs
                    .get("value")
                    .and_then(|v| v.parse().ok())
                    .ok_or(format!("line {line}: enumeration item \"{item}\" has no integer value"))?;
                t.items
                    .push((item, value, attrs.get("description").cloned().unwrap_or_default()));
            }
            ("LogCategories", "Category") => md.log_categories.push((
                attrs.get("name").cloned().unwrap_or_default(),
                attrs.get("description").cloned().unwrap_or_default(),
            )),
            ("ModelVariables", "ScalarVariable") => md.variables.push(ScalarVariable {
                name: attrs.get("name").cloned().unwrap_or_default(),
                value_reference: attrs.get("valueReference").cloned().unwrap_or_default(),
                description: attrs.get("description").cloned(),
                causality: attrs.get("causality").cloned().unwrap_or_else(|| "local".into()),
                variability: attrs.get("variability").cloned().unwrap_or_else(|| "continuous".into()),
                initial: attrs.get("initial").cloned(),
                line,
                ..ScalarVariable::default()
            }),
            ("ScalarVariable", kind @ ("Real" | "Integer" | "Boolean" | "String" | "Enumeration")) => {
                let v = md
                    .variables
                    .last_mut()
                    .ok_or(format!("line {line}: type outside a variable"))?;
                if !v.kind.is_empty() {
                    return Err(format!("line {line}: variable \"{}\" has two type elements", v.name));
                }
                v.kind = kind.to_string();
                v.type_attributes = attrs;
            }
            ("Outputs" | "InitialUnknowns", "Unknown") => {
                let unknown = Unknown {
                    index: attrs.get("index").cloned().unwrap_or_default(),
                    dependencies: attrs.get("dependencies").cloned(),
                    line,
                };
                if parent == "Outputs" {
                    md.outputs.push(unknown)
                } else {
                    md.initial_unknowns.push(unknown)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walk_gives_local_names_parents_depths_and_the_lines_tags_start_on() {
        let xml = "<?xml version=\"1.0\"?>\n<Root x=\"1\">\n\n  <Child y=\"&lt;2\"/>\n  <Child>\n    <Leaf/>\n  </Child>\n</Root>\n";
        let mut seen = Vec::new();
        walk(xml, |e| {
            seen.push((
                e.name.to_string(),
                e.parent.map(str::to_string),
                e.depth,
                e.line,
                e.attributes.values().cloned().collect::<Vec<_>>(),
            ));
            Ok(())
        })
        .unwrap();
        let expected = [
            ("Root", None, 0, 2, vec!["1"]),
            ("Child", Some("Root"), 1, 4, vec!["<2"]),
            ("Child", Some("Root"), 1, 5, vec![]),
            ("Leaf", Some("Child"), 2, 6, vec![]),
        ];
        assert_eq!(seen.len(), expected.len());
        for (got, want) in seen.iter().zip(expected) {
            assert_eq!(got.0, want.0);
            assert_eq!(got.1.as_deref(), want.1);
            assert_eq!((got.2, got.3), (want.2, want.3), "{}", want.0);
            assert_eq!(got.4, want.4.iter().map(|s| s.to_string()).collect::<Vec<_>>());
        }
    }

    #[test]
    fn walk_gives_names_as_written_and_without_their_prefix() {
        let mut seen = Vec::new();
        walk("<x:A><x:B/></x:A>", |e| {
            seen.push((
                e.name.to_string(),
                e.local.to_string(),
                e.parent.map(str::to_string),
                e.parent_local.map(str::to_string),
            ));
            Ok(())
        })
        .unwrap();
        assert_eq!(
            seen[1],
            ("x:B".into(), "B".into(), Some("x:A".into()), Some("A".into()))
        );
        // a prefixed root is not FMI 2.0's
        assert!(
            parse("<x:fmiModelDescription fmiVersion=\"2.0\"/>")
                .unwrap_err()
                .contains("the root element is <x:fmiModelDescription>")
        );
    }

    #[test]
    fn walk_refuses_a_file_that_ends_inside_an_element_and_stops_at_the_visitors_error() {
        let err = walk("<Root>\n  <Open>\n", |_| Ok(())).unwrap_err();
        assert!(
            err.starts_with("line 2:") && err.contains("ends inside <Open>"),
            "{err}"
        );
        let err = walk("<Root>\n<Bad/>\n</Root>", |e| {
            if e.name == "Bad" {
                Err(format!("line {}: bad", e.line))
            } else {
                Ok(())
            }
        })
        .unwrap_err();
        assert_eq!(err, "line 2: bad");
    }
}
