//! The scenarios compiled into the FMU, and how the parameters pick one.

use scenario::Scenario;
use std::path::Path;

mod table {
    include!(concat!(env!("OUT_DIR"), "/built_in.rs"));
}

/// Every built-in scenario, parsed, in `scenarioNumber` order. The build embeds the
/// repository's files, which the tests below parse too, so a failure here is a broken
/// build, not bad input.
pub fn all() -> Vec<Scenario> {
    let mut all: Vec<Scenario> = table::BUILT_IN
        .iter()
        .map(|(name, text)| Scenario::parse(Path::new(name), text).unwrap_or_else(|e| panic!("built-in {e}")))
        .collect();
    all.sort_by_key(|s| s.number);
    all
}

/// The scenario the parameters name: the file `scenario_file` (a path, or a file:// URI)
/// when it is not empty, else the built-in scenario numbered `number`.
pub fn choose(number: i32, scenario_file: &str) -> Result<Scenario, String> {
    let file = scenario_file.trim();
    if !file.is_empty() {
        return Scenario::load(Path::new(file.strip_prefix("file://").unwrap_or(file)));
    }
    let built_in = all();
    let listed = || {
        built_in
            .iter()
            .map(|s| format!("{} = {}", s.number.unwrap_or(0), s.id))
            .collect::<Vec<_>>()
            .join(", ")
    };
    built_in
        .iter()
        .find(|s| s.number == Some(number))
        .cloned()
        .ok_or_else(|| {
            format!(
                "no built-in scenario has scenarioNumber {number} (built in: {})",
                listed()
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_scenario_file_is_built_in_under_its_own_number() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        let on_disk = Scenario::load_dir(&dir).unwrap();
        assert_eq!(all().len(), on_disk.len());
        let mut numbers: Vec<i32> = on_disk
            .iter()
            .map(|s| s.number.unwrap_or_else(|| panic!("{} has no number", s.file.display())))
            .collect();
        for s in &on_disk {
            let chosen = choose(s.number.unwrap(), "").unwrap();
            assert_eq!((&chosen.id, &chosen.inputs), (&s.id, &s.inputs));
            assert_eq!(choose(99, s.file.to_str().unwrap()).unwrap().id, s.id);
        }
        numbers.sort();
        numbers.dedup();
        assert_eq!(numbers.len(), on_disk.len(), "two scenario files share a number");
    }

    #[test]
    fn a_bad_choice_says_what_is_built_in() {
        let e = choose(99, "").unwrap_err();
        assert!(
            e.contains("99") && e.contains("4 = 5.4") && e.contains("8 = mu-step"),
            "{e}"
        );
        let e = choose(4, "/nowhere/turn.toml").unwrap_err();
        assert!(e.contains("/nowhere/turn.toml"), "{e}");
    }

    #[test]
    fn the_xml_lists_exactly_the_built_in_numbers() {
        let xml = include_str!("../../../modelDescription/ScenarioDriver.xml");
        let variable = xml.split("name=\"scenarioNumber\"").nth(1).unwrap();
        let description = variable
            .split("description=\"")
            .nth(1)
            .and_then(|r| r.split('"').next())
            .unwrap();
        let listed = description.split(": ").nth(1).unwrap();
        let expected: Vec<String> = all()
            .iter()
            .map(|s| format!("{} = {}", s.number.unwrap(), s.id))
            .collect();
        assert_eq!(
            listed,
            expected.join(", "),
            "update scenarioNumber's description in ScenarioDriver.xml"
        );
        let max = format!("max=\"{}\"", all().iter().filter_map(|s| s.number).max().unwrap());
        assert!(
            variable.split("</ScalarVariable>").next().unwrap().contains(&max),
            "update scenarioNumber's {max}"
        );
    }
}
