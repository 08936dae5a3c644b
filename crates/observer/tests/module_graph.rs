//! The observer's modules depend on each other one way (docs/observer-core.md, "Modules"):
//! every `crate::<module>` a source file names is an edge, and the graph has no cycle.

use std::collections::BTreeMap;

#[test]
fn the_modules_import_each_other_one_way() {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut edges: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for entry in std::fs::read_dir(&src).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        let module = path.file_stem().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&path).unwrap();
        let mut uses: Vec<String> = text
            .match_indices("crate::")
            .map(|(at, _)| {
                let rest = &text[at + "crate::".len()..];
                rest.chars()
                    .take_while(|c| c.is_ascii_lowercase() || *c == '_')
                    .collect()
            })
            .filter(|m: &String| !m.is_empty() && *m != module)
            .collect();
        uses.sort();
        uses.dedup();
        edges.insert(module, uses);
    }
    assert!(edges.len() > 15 && edges.contains_key("observer"), "{edges:?}");
    // depth-first search; a module met again on the current path closes a cycle
    fn visit(m: &str, edges: &BTreeMap<String, Vec<String>>, path: &mut Vec<String>, done: &mut Vec<String>) {
        if done.iter().any(|d| d == m) {
            return;
        }
        if let Some(start) = path.iter().position(|p| p == m) {
            panic!(
                "the modules import each other in a circle: {} -> {m}",
                path[start..].join(" -> ")
            );
        }
        path.push(m.to_string());
        for next in edges.get(m).into_iter().flatten() {
            visit(next, edges, path, done);
        }
        path.pop();
        done.push(m.to_string());
    }
    let mut done = Vec::new();
    for m in edges.keys() {
        visit(m, &edges, &mut Vec::new(), &mut done);
    }
}
