//! What the docs and the code's comments point to exists: every Rust file they name (a
//! name or a path ending in .rs) is a file of the workspace, and every `module::function` whose
//! module is a file of the workspace names a function, constant, type or module in that
//! file. A rename that leaves a pointer behind fails here.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every file of the workspace, relative to the root, but for build output and
/// environments.
fn files(dir: &Path, relative: &str, out: &mut Vec<String>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') || ["target", "results", "fmu", "node_modules", "__pycache__"].contains(&name.as_str())
        {
            continue;
        }
        let path = if relative.is_empty() {
            name.clone()
        } else {
            format!("{relative}/{name}")
        };
        if entry.file_type().is_ok_and(|t| t.is_dir()) {
            files(&entry.path(), &path, out);
        } else {
            out.push(path);
        }
    }
}

/// The backticked spans of a text.
fn code_spans(text: &str) -> Vec<&str> {
    text.split('`').skip(1).step_by(2).collect()
}

fn is_identifier(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// What a Rust file defines at any depth: fn, const, static, struct, enum, trait, type, mod.
fn definitions(source: &str) -> Vec<String> {
    const KEYWORDS: [&str; 8] = ["fn", "const", "static", "struct", "enum", "trait", "type", "mod"];
    let mut found = Vec::new();
    let words: Vec<&str> = source
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
        .collect();
    for pair in words.windows(2) {
        if KEYWORDS.contains(&pair[0]) {
            found.push(pair[1].to_string());
        }
    }
    // what a macro defines: its first argument (`getter!(get_real, ...)`)
    for (_, rest) in source.match_indices("!(").map(|(i, _)| source.split_at(i + 2)) {
        let name: String = rest
            .trim_start()
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        if !name.is_empty() {
            found.push(name);
        }
    }
    found
}

#[test]
fn every_file_and_function_the_docs_name_exists() {
    let root = root();
    let mut all = Vec::new();
    files(&root, "", &mut all);
    let rust: Vec<&String> = all.iter().filter(|f| f.ends_with(".rs")).collect();
    // module name -> the definitions of every file of that name
    let mut modules: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for file in &rust {
        let path = Path::new(file.as_str());
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        let module = if stem == "mod" {
            path.parent()
                .and_then(|p| p.file_name())
                .map(|n| n.to_string_lossy().into_owned())
        } else {
            Some(stem)
        };
        let source = std::fs::read_to_string(root.join(file)).unwrap_or_default();
        if let Some(module) = module {
            modules.entry(module).or_default().extend(definitions(&source));
        }
    }
    let pages: Vec<&String> = all
        .iter()
        .filter(|f| f.ends_with(".md") || f.ends_with(".rs") || f.ends_with(".toml"))
        .collect();
    let mut stale = Vec::new();
    for page in pages {
        let text = std::fs::read_to_string(root.join(page)).unwrap_or_default();
        // in Rust and TOML, only what comments say
        let said: String = if page.ends_with(".md") {
            text.clone()
        } else {
            text.lines()
                .filter_map(|l| {
                    l.trim_start()
                        .strip_prefix("//")
                        .or_else(|| l.trim_start().strip_prefix('#'))
                })
                .collect::<Vec<_>>()
                .join("\n")
        };
        for span in code_spans(&said) {
            let span = span.trim();
            if span.ends_with(".rs") && !span.contains(' ') && !span.contains('*') && !span.contains('{') {
                let named = span.trim_start_matches("./");
                let exists =
                    root.join(named).exists() || all.iter().any(|f| f.ends_with(&format!("/{named}")) || f == named);
                if !exists {
                    stale.push(format!("{page}: `{span}` is no file of the workspace"));
                }
            }
            // every `module::item` along a path: `bounds::wheels::wheel_reading` names the
            // module `wheels` of `bounds` and the function `wheel_reading` of `wheels.rs`
            let path = span.split(['(', ' ']).next().unwrap_or("");
            let segments: Vec<&str> = path.split("::").collect();
            for pair in segments.windows(2) {
                let (module, item) = (pair[0], pair[1]);
                let lowercase = item.chars().next().is_some_and(|c| c.is_ascii_lowercase() || c == '_');
                if !is_identifier(module) || !is_identifier(item) || !lowercase {
                    continue;
                }
                // `crate::module` names a file as well as an item
                if let Some(defined) = modules.get(module)
                    && !defined.iter().any(|d| d == item)
                    && !modules.contains_key(item)
                {
                    stale.push(format!("{page}: `{span}`: {module}.rs defines no `{item}`"));
                }
            }
        }
    }
    assert!(
        stale.is_empty(),
        "{} stale pointers:\n{}",
        stale.len(),
        stale.join("\n")
    );
}

#[test]
fn the_scan_finds_definitions_and_spans() {
    assert_eq!(code_spans("a `x.rs` b `m::f` c"), ["x.rs", "m::f"]);
    let defined = definitions("pub(crate) fn drift_vx_doubt(p: f64) {}\nconst N: usize = 5;\ngetter!(get_real, 1);");
    for name in ["drift_vx_doubt", "N", "get_real"] {
        assert!(defined.contains(&name.to_string()), "{name}");
    }
}

/// The README's table of the FMUs gives each one's number of variables: the count of
/// `<ScalarVariable` in its modelDescription/*.xml.
#[test]
fn the_readme_counts_every_fmus_variables() {
    let readme = std::fs::read_to_string(root().join("README.md")).expect("README.md");
    let mut checked = 0;
    for fmu in ["VelocityFrictionObserver", "VehiclePlant", "ScenarioDriver"] {
        let xml = std::fs::read_to_string(root().join(format!("modelDescription/{fmu}.xml"))).expect("the XML");
        let count = xml.matches("<ScalarVariable").count();
        let row = readme
            .lines()
            .find(|l| l.starts_with(&format!("| `{fmu}` |")))
            .unwrap_or_else(|| panic!("README.md has no table row for {fmu}"));
        let stated = row.trim_end_matches('|').rsplit('|').next().map(str::trim);
        assert_eq!(
            stated,
            Some(count.to_string().as_str()),
            "README.md's row for {fmu}: {row}"
        );
        checked += 1;
    }
    assert_eq!(checked, 3);
}
