//! The consistency rules a model description must pass before code is generated from it.
//! Each failure names the variable (or element) and its line.

use fmi2_schema::{GUID_PLACEHOLDER, ModelDescription, ScalarVariable};
use std::collections::{BTreeMap, BTreeSet};

/// A variable after checking: what the generated code and the documentation need.
#[derive(Clone, Debug)]
pub struct Checked {
    pub name: String,
    pub value_reference: u32,
    /// Storage class: Enumerations are Integers.
    pub base_type: &'static str,
    pub causality: String,
    pub variability: String,
    pub start: Option<String>,
    pub unit: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: String,
    /// The declared type's name, if any (for an Enumeration, always).
    pub declared_type: Option<String>,
    /// An Enumeration (stored as an Integer; FMI 3.0 reads and writes it as Int64).
    pub enumeration: bool,
    /// Position in the value store of its base type.
    pub index: usize,
}

const CAUSALITIES: [&str; 6] = [
    "parameter",
    "calculatedParameter",
    "input",
    "output",
    "local",
    "independent",
];

fn valid_variability(causality: &str, variability: &str) -> bool {
    match causality {
        "parameter" => matches!(variability, "fixed" | "tunable"),
        "calculatedParameter" => matches!(variability, "fixed" | "tunable"),
        "input" | "output" => matches!(variability, "discrete" | "continuous"),
        "local" => matches!(
            variability,
            "constant" | "fixed" | "tunable" | "discrete" | "continuous"
        ),
        "independent" => variability == "continuous",
        _ => false,
    }
}

fn required<'a>(map: &'a BTreeMap<String, String>, key: &str, what: &str) -> Result<&'a str, String> {
    map.get(key)
        .map(String::as_str)
        .filter(|s| !s.is_empty())
        .ok_or(format!("{what} has no {key} attribute"))
}

pub fn check(md: &ModelDescription) -> Result<Vec<Checked>, String> {
    let root = &md.attributes;
    let version = required(root, "fmiVersion", "<fmiModelDescription>")?;
    if version != "2.0" {
        return Err(format!("fmiVersion is \"{version}\"; this layer implements FMI 2.0"));
    }
    for key in [
        "modelName",
        "description",
        "generationTool",
        "generationDateAndTime",
        "variableNamingConvention",
    ] {
        required(root, key, "<fmiModelDescription>")?;
    }
    if required(root, "guid", "<fmiModelDescription>")? != GUID_PLACEHOLDER {
        return Err(format!(
            "guid must be the placeholder \"{GUID_PLACEHOLDER}\": the GUID is derived from the XML at build time"
        ));
    }
    let cs = md.co_simulation.as_ref().ok_or("there is no <CoSimulation> element")?;
    required(cs, "modelIdentifier", "<CoSimulation>")?;
    if md.has_model_exchange {
        return Err("<ModelExchange> is declared, but the layer implements Co-Simulation only".into());
    }
    for key in ["startTime", "stopTime", "stepSize"] {
        required(&md.default_experiment, key, "<DefaultExperiment>")?;
    }

    let layer: Vec<&str> = fmi2::LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
    let declared: Vec<&str> = md.log_categories.iter().map(|(n, _)| n.as_str()).collect();
    if !declared.starts_with(&layer) {
        return Err(format!(
            "<LogCategories> must begin with the layer's categories {layer:?}, in that order; found {declared:?}"
        ));
    }
    let mut seen = BTreeSet::new();
    for name in &declared {
        if name.is_empty() || !seen.insert(*name) {
            return Err(format!(
                "<LogCategories>: category \"{name}\" is unnamed or declared twice"
            ));
        }
    }

    let mut units = BTreeSet::new();
    for unit in &md.units {
        if unit.name.is_empty() || !units.insert(unit.name.as_str()) {
            return Err(format!(
                "line {}: unit \"{}\" is unnamed or defined twice",
                unit.line, unit.name
            ));
        }
    }
    let mut types = BTreeMap::new();
    for t in &md.simple_types {
        if t.name.is_empty() || types.insert(t.name.as_str(), t).is_some() {
            return Err(format!(
                "line {}: type \"{}\" is unnamed or defined twice",
                t.line, t.name
            ));
        }
        if t.kind == "Enumeration" && t.items.is_empty() {
            return Err(format!("line {}: enumeration \"{}\" has no items", t.line, t.name));
        }
        if let Some(unit) = t.attributes.get("unit").filter(|u| !units.contains(u.as_str())) {
            return Err(format!(
                "line {}: type \"{}\" uses unit \"{unit}\", which <UnitDefinitions> does not define",
                t.line, t.name
            ));
        }
    }

    let mut names = BTreeSet::new();
    let mut vrs: BTreeSet<(&str, u32)> = BTreeSet::new();
    let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
    let mut checked = Vec::with_capacity(md.variables.len());
    for v in &md.variables {
        let here = |what: String| format!("line {}: variable \"{}\": {what}", v.line, v.name);
        if v.name.is_empty() {
            return Err(format!("line {}: a variable has no name", v.line));
        }
        if !names.insert(v.name.as_str()) {
            return Err(here("the name is used twice".into()));
        }
        let description = v
            .description
            .clone()
            .filter(|d| !d.trim().is_empty())
            .ok_or_else(|| here("no description".into()))?;
        let vr: u32 = v.value_reference.parse().map_err(|_| {
            here(format!(
                "valueReference \"{}\" is not an unsigned integer",
                v.value_reference
            ))
        })?;
        if !CAUSALITIES.contains(&v.causality.as_str()) {
            return Err(here(format!("unknown causality \"{}\"", v.causality)));
        }
        if !valid_variability(&v.causality, &v.variability) {
            return Err(here(format!(
                "causality {} cannot have variability {}",
                v.causality, v.variability
            )));
        }
        let base_type = match v.kind.as_str() {
            "Real" => "Real",
            "Integer" | "Enumeration" => "Integer",
            "Boolean" => "Boolean",
            "String" => "String",
            _ => {
                return Err(here(
                    "no type element (Real, Integer, Boolean, String or Enumeration)".into(),
                ));
            }
        };
        if !vrs.insert((base_type, vr)) {
            return Err(here(format!(
                "value reference {vr} is used twice for {base_type} variables"
            )));
        }
        let declared_type = v.attr("declaredType").map(str::to_string);
        let declared = match &declared_type {
            Some(name) => Some(
                *types
                    .get(name.as_str())
                    .ok_or_else(|| here(format!("declaredType \"{name}\" is not defined")))?,
            ),
            None => None,
        };
        if v.kind == "Enumeration" && declared.is_none_or(|t| t.kind != "Enumeration") {
            return Err(here(
                "an Enumeration needs a declaredType that is an enumeration".into(),
            ));
        }
        let unit = v
            .attr("unit")
            .map(str::to_string)
            .or_else(|| declared.and_then(|t| t.attributes.get("unit").cloned()));
        if base_type == "Real" {
            let unit = unit.as_deref().ok_or_else(|| here("a Real needs a unit".into()))?;
            if !units.contains(unit) {
                return Err(here(format!("unit \"{unit}\" is not defined in <UnitDefinitions>")));
            }
        }
        let number = |key: &str| -> Result<Option<f64>, String> {
            match v.attr(key) {
                None => Ok(None),
                Some(s) => s
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .map(Some)
                    .ok_or_else(|| here(format!("{key} = \"{s}\" is not a finite number"))),
            }
        };
        let (mut min, mut max) = (number("min")?, number("max")?);
        if let Some(t) = declared.filter(|t| t.kind == "Enumeration") {
            min = min.or(t.items.iter().map(|i| i.1 as f64).reduce(f64::min));
            max = max.or(t.items.iter().map(|i| i.1 as f64).reduce(f64::max));
        }
        let start = v.attr("start").map(str::to_string);
        let needs_start = matches!(v.causality.as_str(), "input" | "parameter")
            || matches!(v.initial.as_deref(), Some("exact" | "approx"));
        if needs_start && start.is_none() {
            return Err(here(format!("a {} needs a start value", v.causality)));
        }
        if start.is_some() && v.initial.as_deref() == Some("calculated") {
            return Err(here("initial=\"calculated\" forbids a start value".into()));
        }
        if let Some(s) = &start {
            check_start(v, base_type, s, min, max).map_err(here)?;
        }
        let counter = counts.entry(base_type).or_default();
        checked.push(Checked {
            name: v.name.clone(),
            value_reference: vr,
            base_type,
            causality: v.causality.clone(),
            variability: v.variability.clone(),
            start,
            unit,
            min,
            max,
            description,
            declared_type,
            enumeration: v.kind == "Enumeration",
            index: *counter,
        });
        *counter += 1;
    }
    check_structure(md, &checked)?;
    Ok(checked)
}

fn check_start(v: &ScalarVariable, base_type: &str, s: &str, min: Option<f64>, max: Option<f64>) -> Result<(), String> {
    let x = match base_type {
        "Real" => s.parse::<f64>().ok().filter(|x| x.is_finite()),
        "Integer" => s.parse::<i32>().ok().map(f64::from),
        "Boolean" => matches!(s, "true" | "false" | "1" | "0").then_some(0.0),
        _ => (!s.contains('\0')).then_some(0.0),
    };
    let x = x.ok_or(format!("start \"{s}\" is not a valid {}", v.kind))?;
    if matches!(base_type, "Real" | "Integer") && (min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m)) {
        return Err(format!("start {s} is outside [{min:?}, {max:?}]"));
    }
    Ok(())
}

/// ModelStructure as FMI 2.0 section 2.2.8 requires it: Outputs lists every output, in
/// the order of ModelVariables; InitialUnknowns lists every output that is not
/// initial="exact" and every calculatedParameter, in ascending order.
fn check_structure(md: &ModelDescription, vars: &[Checked]) -> Result<(), String> {
    let list = |unknowns: &[fmi2_schema::Unknown], what: &str| -> Result<Vec<usize>, String> {
        unknowns
            .iter()
            .map(|u| {
                let i: usize = u
                    .index
                    .parse()
                    .map_err(|_| format!("line {}: {what} index \"{}\" is not a number", u.line, u.index))?;
                if i == 0 || i > vars.len() {
                    return Err(format!("line {}: {what} index {i} names no variable", u.line));
                }
                for dep in u.dependencies.as_deref().unwrap_or("").split_whitespace() {
                    let d: usize = dep
                        .parse()
                        .map_err(|_| format!("line {}: dependency \"{dep}\" is not a number", u.line))?;
                    if d == 0 || d > vars.len() {
                        return Err(format!("line {}: dependency {d} names no variable", u.line));
                    }
                }
                Ok(i)
            })
            .collect()
    };
    let outputs = list(&md.outputs, "Outputs")?;
    let expected: Vec<usize> = (1..=vars.len())
        .filter(|&i| vars[i - 1].causality == "output")
        .collect();
    if outputs != expected {
        return Err(format!(
            "<ModelStructure><Outputs> must list the outputs {:?} (1-based, in order); it lists {outputs:?}",
            expected
        ));
    }
    let initial = list(&md.initial_unknowns, "InitialUnknowns")?;
    let initial_of = |i: usize| md.variables[i - 1].initial.as_deref();
    let expected: Vec<usize> = (1..=vars.len())
        .filter(|&i| {
            (vars[i - 1].causality == "output" && initial_of(i) != Some("exact"))
                || vars[i - 1].causality == "calculatedParameter"
        })
        .collect();
    if initial != expected {
        return Err(format!(
            "<ModelStructure><InitialUnknowns> must list {:?} (1-based, in order); it lists {initial:?}",
            expected
        ));
    }
    Ok(())
}
