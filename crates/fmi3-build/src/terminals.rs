//! FMI 3.0's terminalsAndIcons.xml (FMI 3.0 section 2.4.9): the buses that connect the
//! FMUs, so that a system tool connects a whole bus in one step instead of fifteen
//! signals. The buses are declared once for the system (`modelDescription/terminals.toml`,
//! read by `cargo xtask fmu`); an FMU gets each bus whose every member is one of its
//! variables, all of one causality: the plant writes the sensor bus that the observer reads.

use crate::escape;
use std::fmt::Write;

/// A bus: its members are variable names, the same on every FMU that has it.
#[derive(Clone, Debug, PartialEq)]
pub struct Terminal {
    pub name: String,
    pub description: String,
    pub members: Vec<String>,
}

/// The terminalsAndIcons.xml of the FMU described by `source` (its FMI 2.0 text), or None
/// if it has none of the buses. An FMU that has some members of a bus but not all, or has
/// them with different causalities, is an error naming them: a bus is connected whole.
pub fn terminals_and_icons(source: &str, terminals: &[Terminal]) -> Result<Option<String>, String> {
    let md = fmi2_schema::parse(source)?;
    let mut xml = String::new();
    for terminal in terminals {
        let causalities: Vec<Option<&str>> = terminal
            .members
            .iter()
            .map(|m| md.variables.iter().find(|v| &v.name == m).map(|v| v.causality.as_str()))
            .collect();
        if causalities.iter().all(Option::is_none) {
            continue;
        }
        let missing: Vec<&str> = terminal
            .members
            .iter()
            .zip(&causalities)
            .filter(|(_, c)| c.is_none())
            .map(|(m, _)| m.as_str())
            .collect();
        if !missing.is_empty() {
            return Err(format!(
                "terminal {}: the FMU has some of its members but not {}",
                terminal.name,
                missing.join(", ")
            ));
        }
        let first = causalities[0].unwrap_or_default();
        if !matches!(first, "input" | "output") || causalities.iter().any(|&c| c != Some(first)) {
            return Err(format!(
                "terminal {}: its members must all be inputs or all outputs of the FMU",
                terminal.name
            ));
        }
        writeln!(
            xml,
            "    <Terminal name=\"{}\" matchingRule=\"bus\" description=\"{}\">",
            escape(&terminal.name),
            escape(&terminal.description)
        )
        .unwrap();
        for member in &terminal.members {
            let member = escape(member);
            writeln!(
                xml,
                "      <TerminalMemberVariable variableName=\"{member}\" memberName=\"{member}\" variableKind=\"signal\"/>"
            )
            .unwrap();
        }
        xml.push_str("    </Terminal>\n");
    }
    if xml.is_empty() {
        return Ok(None);
    }
    Ok(Some(format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiTerminalsAndIcons fmiVersion=\"3.0\">\n  <Terminals>\n{xml}  </Terminals>\n</fmiTerminalsAndIcons>\n"
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SOURCE: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{x}">
  <CoSimulation modelIdentifier="M"/>
  <ModelVariables>
    <ScalarVariable name="a" valueReference="1" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="b" valueReference="2" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="c" valueReference="3" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/><Unknown index="2"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

    fn bus(members: &[&str]) -> Terminal {
        Terminal {
            name: "bus".into(),
            description: "a & b".into(),
            members: members.iter().map(|m| m.to_string()).collect(),
        }
    }

    #[test]
    fn a_bus_the_fmu_has_whole_becomes_a_terminal_of_its_members() {
        let xml = terminals_and_icons(SOURCE, &[bus(&["a", "b"]), bus(&["x", "y"])])
            .unwrap()
            .unwrap();
        assert!(
            xml.contains(r#"<Terminal name="bus" matchingRule="bus" description="a &amp; b">"#),
            "{xml}"
        );
        assert!(xml.contains(r#"<TerminalMemberVariable variableName="b" memberName="b" variableKind="signal"/>"#));
        assert_eq!(xml.matches("<Terminal ").count(), 1);
    }

    #[test]
    fn no_bus_no_file() {
        assert_eq!(terminals_and_icons(SOURCE, &[bus(&["x"])]).unwrap(), None);
    }

    #[test]
    fn half_a_bus_or_mixed_causalities_are_errors_naming_them() {
        let e = terminals_and_icons(SOURCE, &[bus(&["a", "z"])]).unwrap_err();
        assert!(e.contains("not z"), "{e}");
        let e = terminals_and_icons(SOURCE, &[bus(&["a", "c"])]).unwrap_err();
        assert!(e.contains("all be inputs or all outputs"), "{e}");
    }
}
