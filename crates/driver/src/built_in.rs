//! The scenarios compiled into the FMU, and how the `scenario` parameter picks one.

use scenario::Scenario;
use std::path::Path;

mod table {
    include!(concat!(env!("OUT_DIR"), "/built_in.rs"));
}

/// Every built-in scenario, parsed. The build embeds the repository's files, which the
/// scenario crate's tests parse too, so a failure here is a broken build, not bad input.
pub fn all() -> Vec<Scenario> {
    table::BUILT_IN
        .iter()
        .map(|(name, text)| Scenario::parse(Path::new(name), text).unwrap_or_else(|e| panic!("built-in {e}")))
        .collect()
}

/// The scenario a `scenario` parameter names: a built-in one by id ("5.4") or file stem
/// ("5.4-j-turn"), else a scenario file by path ("my/turn.toml", or a file:// URI).
pub fn choose(name: &str) -> Result<Scenario, String> {
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("the scenario parameter is empty; built in: {}", ids()));
    }
    if let Some((file, text)) = table::BUILT_IN
        .iter()
        .find(|(file, text)| file.strip_suffix(".toml") == Some(name) || id_of(text) == Some(name))
    {
        return Scenario::parse(Path::new(file), text);
    }
    let path = name.strip_prefix("file://").unwrap_or(name);
    if path.ends_with(".toml") {
        return Scenario::load(Path::new(path));
    }
    Err(format!(
        "no built-in scenario \"{name}\" (built in: {}), and it is not the path of a .toml scenario file",
        ids()
    ))
}

/// The id of a built-in scenario without parsing all of it (the line `id = "..."`).
fn id_of(text: &str) -> Option<&str> {
    text.lines()
        .find_map(|line| line.trim().strip_prefix("id = "))
        .map(|v| v.trim().trim_matches('"'))
}

fn ids() -> String {
    table::BUILT_IN
        .iter()
        .filter_map(|(_, text)| id_of(text))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_scenario_file_is_built_in_and_found_by_id_and_name() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        let on_disk = Scenario::load_dir(&dir).unwrap();
        assert_eq!(all().len(), on_disk.len());
        for s in &on_disk {
            assert_eq!(choose(&s.id).unwrap().inputs, s.inputs, "{}", s.id);
            let stem = s.file.file_stem().unwrap().to_str().unwrap();
            assert_eq!(choose(stem).unwrap().id, s.id);
            assert_eq!(choose(s.file.to_str().unwrap()).unwrap().id, s.id);
        }
    }

    #[test]
    fn an_unknown_name_says_what_is_built_in() {
        let e = choose("5.9").unwrap_err();
        assert!(
            e.contains("\"5.9\"") && e.contains("5.4") && e.contains("mu-step"),
            "{e}"
        );
        let e = choose("/nowhere/turn.toml").unwrap_err();
        assert!(e.contains("/nowhere/turn.toml"), "{e}");
        assert!(choose(" ").unwrap_err().contains("empty"));
    }

    #[test]
    fn the_xml_lists_exactly_the_built_in_ids() {
        let xml = include_str!("../../../modelDescription/ScenarioDriver.xml");
        let description = xml
            .split("name=\"scenario\"")
            .nth(1)
            .and_then(|rest| rest.split("description=\"").nth(1))
            .and_then(|rest| rest.split('"').next())
            .unwrap();
        let listed = description.split('(').nth(1).and_then(|r| r.split(';').next()).unwrap();
        assert_eq!(
            listed,
            ids(),
            "update the scenario parameter's description in ScenarioDriver.xml"
        );
    }
}
