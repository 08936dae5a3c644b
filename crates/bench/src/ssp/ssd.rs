//! The SystemStructure.ssd of an SSP 1.0 archive, reduced to what a co-simulation master
//! needs: system inputs, components with their connectors and parameter bindings, and the
//! connections. Elements are matched by local name, so any namespace prefix works.

use fmi2_schema::xml::{Element, walk};
use std::collections::BTreeMap;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Input,
    Output,
    /// parameter, calculatedParameter, inout: declared but not exchanged by this master.
    Other,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueType {
    Real,
    Integer,
    Boolean,
}

#[derive(Clone, Debug)]
pub struct Connector {
    pub name: String,
    pub kind: Kind,
    pub value_type: ValueType,
    pub line: usize,
}

pub use scenario::Value;

#[derive(Clone, Debug)]
pub struct Component {
    pub name: String,
    /// The FMU's path inside the archive, e.g. `resources/VehiclePlant.fmu`.
    pub source: String,
    pub connectors: Vec<Connector>,
    /// Inline parameter values in document order; later bindings of a name win.
    pub parameters: Vec<(String, Value)>,
    pub line: usize,
}

/// One end of a connection: `element` is None for a connector of the system itself.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Endpoint {
    pub element: Option<String>,
    pub connector: String,
}

impl std::fmt::Display for Endpoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.element {
            Some(element) => write!(f, "{element}.{}", self.connector),
            None => write!(f, "{}", self.connector),
        }
    }
}

#[derive(Clone, Debug)]
pub struct Connection {
    pub start: Endpoint,
    pub end: Endpoint,
    pub line: usize,
}

#[derive(Clone, Debug, Default)]
pub struct System {
    pub name: String,
    pub connectors: Vec<Connector>,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
}

impl System {
    pub fn component(&self, name: &str) -> Option<&Component> {
        self.components.iter().find(|c| c.name == name)
    }

    /// The value the SSD binds to `component.variable` (the last binding wins, as the
    /// master applies them in order), as a number.
    pub fn bound(&self, component: &str, variable: &str) -> Option<f64> {
        self.component(component)
            .and_then(|c| c.parameters.iter().rev().find(|(n, _)| n == variable))
            .and_then(|(_, v)| v.as_f64())
    }
}

fn required(attrs: &BTreeMap<String, String>, key: &str, element: &str, line: usize) -> Result<String, String> {
    attrs
        .get(key)
        .cloned()
        .ok_or(format!("line {line}: <{element}> has no {key} attribute"))
}

fn connector(attrs: &BTreeMap<String, String>, line: usize) -> Result<Connector, String> {
    let name = required(attrs, "name", "Connector", line)?;
    let kind = match required(attrs, "kind", "Connector", line)?.as_str() {
        "input" => Kind::Input,
        "output" => Kind::Output,
        "parameter" | "calculatedParameter" | "inout" => Kind::Other,
        other => {
            return Err(format!(
                "line {line}: connector \"{name}\" has unknown kind \"{other}\""
            ));
        }
    };
    // The type element follows; Real is SSP's default when a connector declares none.
    Ok(Connector {
        name,
        kind,
        value_type: ValueType::Real,
        line,
    })
}

fn value_type(local: &str) -> Option<ValueType> {
    match local {
        "Real" => Some(ValueType::Real),
        "Integer" | "Enumeration" => Some(ValueType::Integer),
        "Boolean" => Some(ValueType::Boolean),
        _ => None,
    }
}

fn parameter_value(local: &str, attrs: &BTreeMap<String, String>, name: &str, line: usize) -> Result<Value, String> {
    let text = required(attrs, "value", local, line)?;
    let bad = || format!("line {line}: parameter \"{name}\": \"{text}\" is not a valid {local}");
    match local {
        "Real" => text.trim().parse().map(Value::Real).map_err(|_| bad()),
        "Integer" | "Enumeration" => text.trim().parse().map(Value::Integer).map_err(|_| bad()),
        "Boolean" => match text.trim() {
            "true" | "1" => Ok(Value::Boolean(true)),
            "false" | "0" => Ok(Value::Boolean(false)),
            _ => Err(bad()),
        },
        "String" => Ok(Value::String(text.clone())),
        _ => Err(format!(
            "line {line}: parameter \"{name}\" has type {local}, which this master does not support"
        )),
    }
}

/// Parses the SSD text. Errors name the line. Only the root system's direct components are
/// read: nested systems and external parameter files (.ssv) are refused with a clear message
/// rather than ignored.
pub fn parse(xml: &str) -> Result<System, String> {
    let mut system = System::default();
    let mut parameter_name: Option<String> = None;
    let mut seen_system = false;
    walk(xml, |element| {
        // Matched by local name: any namespace prefix works.
        let Element {
            local,
            parent_local: parent,
            depth,
            attributes: attrs,
            line,
            ..
        } = element;
        match (parent, local) {
            (None, "SystemStructureDescription") => {}
            (None, other) => {
                return Err(format!(
                    "line {line}: root element is <{other}>, not <SystemStructureDescription>"
                ));
            }
            (Some("SystemStructureDescription"), "System") => {
                system.name = attrs.get("name").cloned().unwrap_or_default();
                seen_system = true;
            }
            (Some("Elements"), "System") => {
                return Err(format!(
                    "line {line}: nested systems are not supported: flatten the system"
                ));
            }
            (Some("Elements"), "Component") if depth == 3 => {
                let name = required(&attrs, "name", "Component", line)?;
                let source = required(&attrs, "source", "Component", line)?;
                if let Some(kind) = attrs
                    .get("type")
                    .filter(|t| t.as_str() != "application/x-fmu-sharedlibrary")
                {
                    return Err(format!(
                        "line {line}: component \"{name}\" has type {kind}; only FMUs are supported"
                    ));
                }
                if system.component(&name).is_some() {
                    return Err(format!("line {line}: component \"{name}\" is declared twice"));
                }
                system.components.push(Component {
                    name,
                    source,
                    connectors: vec![],
                    parameters: vec![],
                    line,
                });
            }
            (Some("Connectors"), "Connector") => {
                let c = connector(&attrs, line)?;
                // depth 3: System/Connectors; depth 5: System/Elements/Component/Connectors.
                match (depth, system.components.last_mut()) {
                    (3, _) => system.connectors.push(c),
                    (5, Some(component)) => component.connectors.push(c),
                    _ => {
                        return Err(format!(
                            "line {line}: connector \"{}\" outside a system or component",
                            c.name
                        ));
                    }
                }
            }
            (Some("Connector"), t) if value_type(t).is_some() => {
                let target = if depth == 4 {
                    system.connectors.last_mut()
                } else {
                    system.components.last_mut().and_then(|c| c.connectors.last_mut())
                };
                if let (Some(c), Some(vt)) = (target, value_type(t)) {
                    c.value_type = vt;
                }
            }
            (Some("Connector"), "String" | "Binary") => {
                return Err(format!(
                    "line {line}: connector type {local} is not supported (Real, Integer, Boolean only)"
                ));
            }
            (Some("ParameterBinding"), _) | (Some("ParameterBindings"), "ParameterBinding") => {
                if let Some(source) = attrs.get("source") {
                    return Err(format!(
                        "line {line}: parameter binding source=\"{source}\": external .ssv files are not supported, inline the values"
                    ));
                }
            }
            (Some("Parameter"), t) => {
                let name = parameter_name
                    .clone()
                    .ok_or(format!("line {line}: <{t}> outside a <Parameter>"))?;
                let value = parameter_value(t, &attrs, &name, line)?;
                match system.components.last_mut() {
                    Some(component) if depth > 3 => component.parameters.push((name, value)),
                    _ => return Err(format!("line {line}: parameter \"{name}\" is not bound to a component")),
                }
            }
            (Some("Parameters"), "Parameter") => {
                parameter_name = Some(required(&attrs, "name", "Parameter", line)?);
            }
            (Some("Connections"), "Connection") => {
                let endpoint = |element: &str, connector: &str| -> Result<Endpoint, String> {
                    Ok(Endpoint {
                        element: attrs.get(element).cloned(),
                        connector: required(&attrs, connector, "Connection", line)?,
                    })
                };
                let start = endpoint("startElement", "startConnector")?;
                let end = endpoint("endElement", "endConnector")?;
                system.connections.push(Connection { start, end, line });
            }
            _ => {}
        }
        Ok(())
    })?;
    if !seen_system {
        return Err("no <System> element".into());
    }
    Ok(system)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = r#"<?xml version="1.0"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="t">
  <ssd:System name="S">
    <ssd:Connectors><ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector></ssd:Connectors>
    <ssd:Elements>
      <ssd:Component name="A" source="resources/A.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="y" kind="output"><ssc:Boolean/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
            <ssv:Parameter name="k"><ssv:Real value="2.5"/></ssv:Parameter>
            <ssv:Parameter name="n"><ssv:Integer value="3"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections><ssd:Connection startConnector="u" endElement="A" endConnector="u"/></ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>"#;

    #[test]
    fn reads_connectors_parameters_and_connections() {
        let s = parse(SMALL).unwrap();
        assert_eq!(s.name, "S");
        assert_eq!(s.connectors.len(), 1);
        let a = s.component("A").unwrap();
        assert_eq!(a.source, "resources/A.fmu");
        assert_eq!(a.connectors[1].kind, Kind::Output);
        assert_eq!(a.connectors[1].value_type, ValueType::Boolean);
        assert_eq!(
            a.parameters,
            vec![("k".into(), Value::Real(2.5)), ("n".into(), Value::Integer(3))]
        );
        assert_eq!(
            s.connections[0].start,
            Endpoint {
                element: None,
                connector: "u".into()
            }
        );
        assert_eq!(s.connections[0].end.to_string(), "A.u");
    }

    #[test]
    fn errors_name_the_line() {
        let broken = SMALL.replace(r#"<ssv:Real value="2.5"/>"#, r#"<ssv:Real value="two"/>"#);
        let err = parse(&broken).unwrap_err();
        assert!(err.starts_with("line 15:") && err.contains("\"k\""), "{err}");
        let truncated = &SMALL[..SMALL.len() - 40];
        assert!(
            parse(truncated).unwrap_err().contains("malformed XML"),
            "{}",
            parse(truncated).unwrap_err()
        );
        let nameless = SMALL.replace(r#"<ssd:Component name="A" "#, "<ssd:Component ");
        assert!(
            parse(&nameless)
                .unwrap_err()
                .contains("line 8: <Component> has no name")
        );
    }
}
