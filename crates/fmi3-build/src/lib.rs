//! The FMI 3.0 modelDescription.xml of an FMU, generated from its FMI 2.0 description, which
//! stays the single source of truth: one declaration per variable, two standards. Every
//! element and attribute goes through the tables of [`mapping`]; one they do not list is an
//! error naming it and its line, so a construct added to a 2.0 description that 3.0 cannot
//! say stops the build instead of vanishing from the 3.0 archive.
//!
//! What FMI 3.0 asks for beyond a renaming: exactly one independent variable (`time`, at
//! value reference 0, which no 2.0 variable may use), value references in ModelStructure
//! instead of 1-based indices, value references unique across all types (2.0 allows one
//! per base type; such a description is refused), and `discrete` for a non-Real variable that 2.0 called
//! continuous. The instantiation token is the 2.0 GUID: both archives carry the binary
//! built from the same source.

pub mod mapping;
pub mod terminals;

use mapping::Rule;
use std::collections::BTreeMap;
use std::fmt::Write;

/// One element of the 2.0 document.
struct Node {
    name: String,
    attributes: BTreeMap<String, String>,
    line: usize,
    children: Vec<Node>,
}

fn tree(xml: &str) -> Result<Node, String> {
    // open[d] is the element at depth d whose children are still being read.
    let mut open: Vec<Node> = Vec::new();
    let close_to = |open: &mut Vec<Node>, depth: usize| {
        while open.len() > depth.max(1) {
            let node = open.pop().expect("len > 1");
            open.last_mut().expect("a parent").children.push(node);
        }
    };
    fmi2_schema::xml::walk(xml, |e| {
        close_to(&mut open, e.depth);
        if e.depth == 0 && !open.is_empty() {
            return Err(format!("line {}: a second root element <{}>", e.line, e.name));
        }
        open.push(Node {
            name: e.name.to_string(),
            attributes: e.attributes,
            line: e.line,
            children: Vec::new(),
        });
        Ok(())
    })?;
    close_to(&mut open, 1);
    open.pop().ok_or("no root element".into())
}

/// An element of the 3.0 document.
struct Out {
    name: &'static str,
    attributes: Vec<(&'static str, String)>,
    children: Vec<Out>,
}

impl Out {
    fn new(name: &'static str) -> Out {
        Out {
            name,
            attributes: Vec::new(),
            children: Vec::new(),
        }
    }
}

/// `node`'s attributes through `table`, in the table's order; `rewrite` answers for the
/// `Rewritten` ones. An attribute the table lacks, or a dropped one with another value, is
/// an error.
fn map(
    node: &Node,
    attributes: &BTreeMap<String, String>,
    table: &[(&'static str, Rule)],
    mut rewrite: impl FnMut(&str, &str) -> Result<Option<String>, String>,
) -> Result<Vec<(&'static str, String)>, String> {
    for (key, value) in attributes {
        match table.iter().find(|(k, _)| k == key) {
            None => {
                return Err(format!(
                    "line {}: <{}> attribute {key}=\"{value}\" has no FMI 3.0 counterpart in the mapping",
                    node.line, node.name
                ));
            }
            Some((_, Rule::DroppedIf(expected))) if value != expected => {
                return Err(format!(
                    "line {}: <{}> {key}=\"{value}\" cannot be said in FMI 3.0 (only {key}=\"{expected}\" maps)",
                    node.line, node.name
                ));
            }
            Some(_) => {}
        }
    }
    let mut out = Vec::new();
    for (key, rule) in table {
        let Some(value) = attributes.get(*key) else { continue };
        match rule {
            Rule::Same => out.push((*key, value.clone())),
            Rule::Renamed(to) => out.push((*to, value.clone())),
            Rule::DroppedIf(_) => {}
            Rule::Rewritten(to) => {
                if let Some(v) = rewrite(key, value).map_err(|e| format!("line {}: {e}", node.line))? {
                    out.push((*to, v));
                }
            }
        }
    }
    Ok(out)
}

fn no_rewrite(key: &str, _: &str) -> Result<Option<String>, String> {
    Err(format!("internal: no rewrite for {key}"))
}

fn unexpected(node: &Node, parent: &str) -> String {
    format!(
        "line {}: <{}> in <{parent}> has no FMI 3.0 counterpart in the mapping",
        node.line, node.name
    )
}

/// The element names of a 2.0 type element (Real, ...): the 3.0 variable and type names.
fn type_names(kind: &str) -> Option<(&'static str, &'static str)> {
    mapping::TYPES
        .iter()
        .find(|(k, _, _)| *k == kind)
        .map(|&(_, v, t)| (v, t))
}

/// The FMI 3.0 description of the FMI 2.0 description `source` (its text as the crate
/// declares it), with `instantiation_token` (the GUID the 2.0 build derived from it).
pub fn model_description(source: &str, instantiation_token: &str) -> Result<String, String> {
    let root = tree(source)?;
    if root.name != "fmiModelDescription" {
        return Err(format!("line {}: the root element is <{}>", root.line, root.name));
    }
    let mut attributes = root.attributes.clone();
    attributes.insert("guid".into(), instantiation_token.to_string());
    let mut doc = Out::new("fmiModelDescription");
    doc.attributes = map(&root, &attributes, mapping::ROOT, |_, v| {
        if v == "2.0" {
            Ok(Some("3.0".into()))
        } else {
            Err(format!("fmiVersion=\"{v}\": the source must be an FMI 2.0 description"))
        }
    })?;
    // Values references of the variables in document order, for ModelStructure's indices.
    let variables: Vec<&Node> = root
        .children
        .iter()
        .filter(|n| n.name == "ModelVariables")
        .flat_map(|n| &n.children)
        .collect();
    let vr_of_index = |index: &str| -> Result<String, String> {
        let i: usize = index
            .parse()
            .map_err(|_| format!("index \"{index}\" is not a number"))?;
        i.checked_sub(1)
            .and_then(|i| variables.get(i))
            .and_then(|v| v.attributes.get("valueReference").cloned())
            .ok_or(format!("index {index} names no variable"))
    };
    for section in &root.children {
        match section.name.as_str() {
            "CoSimulation" => {
                let mut cs = Out::new("CoSimulation");
                cs.attributes = map(section, &section.attributes, mapping::CO_SIMULATION, no_rewrite)?;
                doc.children.push(cs);
            }
            "UnitDefinitions" => doc.children.push(units(section)?),
            "TypeDefinitions" => doc.children.push(type_definitions(section)?),
            "LogCategories" => {
                let mut out = Out::new("LogCategories");
                for category in &section.children {
                    if category.name != "Category" {
                        return Err(unexpected(category, "LogCategories"));
                    }
                    let mut c = Out::new("Category");
                    c.attributes = map(category, &category.attributes, mapping::CATEGORY, no_rewrite)?;
                    out.children.push(c);
                }
                doc.children.push(out);
            }
            "DefaultExperiment" => {
                let mut out = Out::new("DefaultExperiment");
                out.attributes = map(section, &section.attributes, mapping::DEFAULT_EXPERIMENT, no_rewrite)?;
                doc.children.push(out);
            }
            "ModelVariables" => doc.children.push(model_variables(section, &vr_of_index)?),
            "ModelStructure" => doc.children.push(model_structure(section, &vr_of_index)?),
            _ => return Err(unexpected(section, "fmiModelDescription")),
        }
    }
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    write(&doc, 0, &mut xml);
    Ok(xml)
}

fn units(section: &Node) -> Result<Out, String> {
    let mut out = Out::new("UnitDefinitions");
    for unit in &section.children {
        if unit.name != "Unit" {
            return Err(unexpected(unit, "UnitDefinitions"));
        }
        let mut u = Out::new("Unit");
        u.attributes = map(unit, &unit.attributes, mapping::UNIT, no_rewrite)?;
        for part in &unit.children {
            let (name, table) = match part.name.as_str() {
                "BaseUnit" => ("BaseUnit", mapping::BASE_UNIT),
                "DisplayUnit" => ("DisplayUnit", mapping::DISPLAY_UNIT),
                _ => return Err(unexpected(part, "Unit")),
            };
            let mut p = Out::new(name);
            p.attributes = map(part, &part.attributes, table, no_rewrite)?;
            u.children.push(p);
        }
        out.children.push(u);
    }
    Ok(out)
}

/// The one type element of a ScalarVariable or SimpleType.
fn type_element(node: &Node) -> Result<(&Node, &'static str, &'static str), String> {
    match node.children.as_slice() {
        [t] => {
            let (variable, definition) = type_names(&t.name).ok_or_else(|| unexpected(t, &node.name))?;
            Ok((t, variable, definition))
        }
        _ => Err(format!(
            "line {}: <{}> needs exactly one type element",
            node.line, node.name
        )),
    }
}

/// `own` and `type_node`'s attributes as one map (FMI 3.0 puts them on one element).
fn merged(own: &Node, type_node: &Node) -> Result<BTreeMap<String, String>, String> {
    let mut all = own.attributes.clone();
    for (k, v) in &type_node.attributes {
        if all.insert(k.clone(), v.clone()).is_some() {
            return Err(format!(
                "line {}: {k} is given on <{}> and on its <{}>",
                type_node.line, own.name, type_node.name
            ));
        }
    }
    Ok(all)
}

fn type_definitions(section: &Node) -> Result<Out, String> {
    let mut out = Out::new("TypeDefinitions");
    // A type definition carries the type element's attributes except those of one variable.
    let table: Vec<_> = mapping::SIMPLE_TYPE
        .iter()
        .chain(
            mapping::TYPE_ATTRIBUTES
                .iter()
                .filter(|(k, _)| !matches!(*k, "start" | "derivative" | "reinit" | "declaredType")),
        )
        .copied()
        .collect();
    for simple in &section.children {
        if simple.name != "SimpleType" {
            return Err(unexpected(simple, "TypeDefinitions"));
        }
        let (t, _, definition) = type_element(simple)?;
        let mut d = Out::new(definition);
        d.attributes = map(t, &merged(simple, t)?, &table, no_rewrite)?;
        for item in &t.children {
            if item.name != "Item" || definition != "EnumerationType" {
                return Err(unexpected(item, &t.name));
            }
            let mut i = Out::new("Item");
            i.attributes = map(item, &item.attributes, mapping::ITEM, no_rewrite)?;
            d.children.push(i);
        }
        out.children.push(d);
    }
    Ok(out)
}

fn model_variables(section: &Node, vr_of_index: &dyn Fn(&str) -> Result<String, String>) -> Result<Out, String> {
    let mut out = Out::new("ModelVariables");
    let mut time = Out::new("Float64");
    time.attributes = vec![
        ("name", mapping::TIME_NAME.into()),
        ("valueReference", mapping::TIME_VALUE_REFERENCE.to_string()),
        ("causality", "independent".into()),
        ("variability", "continuous".into()),
        ("description", "Simulation time".into()),
    ];
    out.children.push(time);
    // FMI 2.0 lets a value reference serve one variable per base type; FMI 3.0 one variable.
    let mut seen: BTreeMap<&str, &str> = BTreeMap::new();
    let time_vr = mapping::TIME_VALUE_REFERENCE.to_string();
    let table: Vec<_> = mapping::SCALAR_VARIABLE
        .iter()
        .chain(mapping::TYPE_ATTRIBUTES)
        .copied()
        .collect();
    for variable in &section.children {
        if variable.name != "ScalarVariable" {
            return Err(unexpected(variable, "ModelVariables"));
        }
        let attr = |k: &str| variable.attributes.get(k).map(String::as_str);
        if attr("name") == Some(mapping::TIME_NAME) || attr("valueReference") == Some(time_vr.as_str()) {
            return Err(format!(
                "line {}: the name \"{}\" and value reference {} are FMI 3.0's independent variable's",
                variable.line,
                mapping::TIME_NAME,
                mapping::TIME_VALUE_REFERENCE
            ));
        }
        if let (Some(vr), Some(name)) = (attr("valueReference"), attr("name"))
            && let Some(other) = seen.insert(vr, name)
        {
            return Err(format!(
                "line {}: \"{name}\" has value reference {vr}, as \"{other}\" has: FMI 3.0 needs one variable per value reference",
                variable.line
            ));
        }
        let (t, element, _) = type_element(variable)?;
        if let Some(child) = t.children.first() {
            return Err(unexpected(child, &t.name));
        }
        let is_real = element == "Float64";
        let mut all = merged(variable, t)?;
        let string_start = if element == "String" { all.remove("start") } else { None };
        let mut v = Out::new(element);
        v.attributes = map(t, &all, &table, |key, value| match key {
            "variability" if value == "continuous" && !is_real => Ok(Some("discrete".into())),
            "variability" => Ok(Some(value.into())),
            "derivative" => vr_of_index(value).map(Some),
            _ => no_rewrite(key, value),
        })?;
        if let Some(start) = string_start {
            let mut s = Out::new("Start");
            s.attributes = vec![("value", start)];
            v.children.push(s);
        }
        out.children.push(v);
    }
    Ok(out)
}

fn model_structure(section: &Node, vr_of_index: &dyn Fn(&str) -> Result<String, String>) -> Result<Out, String> {
    let mut out = Out::new("ModelStructure");
    for list in &section.children {
        let element = mapping::STRUCTURE
            .iter()
            .find(|(from, _)| *from == list.name)
            .map(|&(_, to)| to)
            .ok_or_else(|| unexpected(list, "ModelStructure"))?;
        for unknown in &list.children {
            if unknown.name != "Unknown" {
                return Err(unexpected(unknown, &list.name));
            }
            let mut u = Out::new(element);
            u.attributes = map(unknown, &unknown.attributes, mapping::UNKNOWN, |key, value| match key {
                "index" => vr_of_index(value).map(Some),
                "dependencies" => value
                    .split_whitespace()
                    .map(vr_of_index)
                    .collect::<Result<Vec<_>, _>>()
                    .map(|vrs| Some(vrs.join(" "))),
                _ => no_rewrite(key, value),
            })?;
            out.children.push(u);
        }
    }
    Ok(out)
}

pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn write(e: &Out, depth: usize, xml: &mut String) {
    let indent = "  ".repeat(depth);
    let _ = write!(xml, "{indent}<{}", e.name);
    for (k, v) in &e.attributes {
        let _ = write!(xml, " {k}=\"{}\"", escape(v));
    }
    if e.children.is_empty() {
        xml.push_str("/>\n");
        return;
    }
    xml.push_str(">\n");
    for c in &e.children {
        write(c, depth + 1, xml);
    }
    let _ = writeln!(xml, "{indent}</{}>", e.name);
}
