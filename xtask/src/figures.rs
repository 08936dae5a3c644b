//! The headline figures, written once in `docs/figures.toml` with the command that measured
//! each; the README and the docs quote them as `<!-- fig:NAME -->VALUE<!-- /fig -->` (the
//! markers render as nothing). `cargo xtask docs` rewrites every quote from the file, and
//! `cargo xtask test` fails if a quote disagrees with it, names a figure it lacks, or a
//! figure is quoted nowhere, so that two pages can never give two numbers for one thing.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub const FIGURES: &str = "docs/figures.toml";
const OPEN: &str = "<!-- fig:";
const CLOSE: &str = "<!-- /fig -->";

/// Name -> value, from the figures file.
pub fn load(root: &Path) -> Result<BTreeMap<String, String>, String> {
    let path = root.join(FIGURES);
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let table: toml::Table = text.parse().map_err(|e| format!("{}: {e}", path.display()))?;
    let mut figures = BTreeMap::new();
    for (name, entry) in &table {
        let field = |key: &str| entry.get(key).and_then(|v| v.as_str());
        let value = field("value").ok_or(format!("{FIGURES}: [{name}] needs value = \"...\""))?;
        if field("command").is_none_or(str::is_empty) {
            return Err(format!(
                "{FIGURES}: [{name}] needs the command that measured it (command = \"...\")"
            ));
        }
        figures.insert(name.clone(), value.to_string());
    }
    Ok(figures)
}

/// `text` with every quoted figure set to its value, and the names it quotes. Errors name
/// the page and the figure.
pub fn rewrite(text: &str, figures: &BTreeMap<String, String>, page: &str) -> Result<(String, Vec<String>), String> {
    let mut out = String::with_capacity(text.len());
    let mut quoted = Vec::new();
    let mut rest = text;
    while let Some(start) = rest.find(OPEN) {
        let after_open = &rest[start + OPEN.len()..];
        let name_end = after_open
            .find(" -->")
            .ok_or(format!("{page}: a figure marker without its closing \" -->\""))?;
        let name = &after_open[..name_end];
        let body = &after_open[name_end + " -->".len()..];
        let body_end = body
            .find(CLOSE)
            .filter(|&end| !body[..end].contains(OPEN))
            .ok_or(format!(
                "{page}: figure \"{name}\" has no {CLOSE} before the next figure"
            ))?;
        let value = figures
            .get(name)
            .ok_or(format!("{page}: figure \"{name}\" is not in {FIGURES}"))?;
        out.push_str(&rest[..start]);
        out.push_str(&format!("{OPEN}{name} -->{value}{CLOSE}"));
        quoted.push(name.to_string());
        rest = &body[body_end + CLOSE.len()..];
    }
    // Every comment that looks like a marker must have been one of the quotes just read.
    let markers = text
        .split("<!--")
        .skip(1)
        .filter(|c| c.trim_start().starts_with("fig:") || c.trim_start().starts_with("/fig"))
        .count();
    if markers != 2 * quoted.len() {
        return Err(format!(
            "{page}: a figure marker not of the form {OPEN}NAME -->VALUE{CLOSE}"
        ));
    }
    out.push_str(rest);
    Ok((out, quoted))
}

/// The pages that may quote figures: the README and every Markdown file under docs/.
fn pages(root: &Path) -> Result<Vec<PathBuf>, String> {
    let mut pages = vec![root.join("README.md")];
    let mut dirs = vec![root.join("docs")];
    while let Some(dir) = dirs.pop() {
        let entries = std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        for entry in entries {
            let path = entry.map_err(|e| format!("{}: {e}", dir.display()))?.path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "md") {
                pages.push(path);
            }
        }
    }
    pages.sort();
    Ok(pages)
}

/// Rewrites (or, with `check_only`, checks) every page's quotes.
pub fn update(root: &Path, check_only: bool) -> Result<(), String> {
    let figures = load(root)?;
    let mut unused: Vec<&String> = figures.keys().collect();
    let mut stale = Vec::new();
    for path in pages(root)? {
        let page = path.strip_prefix(root).unwrap_or(&path).display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{page}: {e}"))?;
        let (updated, quoted) = rewrite(&text, &figures, &page)?;
        unused.retain(|name| !quoted.contains(name));
        if updated != text {
            if check_only {
                stale.push(page);
            } else {
                std::fs::write(&path, updated).map_err(|e| format!("{page}: {e}"))?;
            }
        }
    }
    if !unused.is_empty() {
        return Err(format!("{FIGURES}: figures quoted nowhere: {unused:?}"));
    }
    if !stale.is_empty() {
        return Err(format!(
            "figures in {} disagree with {FIGURES}: run `cargo xtask docs`",
            stale.join(", ")
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figures() -> BTreeMap<String, String> {
        BTreeMap::from([("step".to_string(), "14,681".to_string())])
    }

    #[test]
    fn a_quote_is_set_to_the_figure_and_the_rest_is_untouched() {
        let text = "costs <!-- fig:step -->14.7k<!-- /fig --> instructions, <!-- fig:step --><!-- /fig -->.";
        let (out, quoted) = rewrite(text, &figures(), "p.md").unwrap();
        assert_eq!(
            out,
            "costs <!-- fig:step -->14,681<!-- /fig --> instructions, <!-- fig:step -->14,681<!-- /fig -->."
        );
        assert_eq!(quoted, ["step", "step"]);
    }

    #[test]
    fn an_unknown_or_unclosed_quote_is_an_error_naming_it() {
        let err = rewrite("<!-- fig:nope -->1<!-- /fig -->", &figures(), "p.md").unwrap_err();
        assert!(err.contains("\"nope\" is not in"), "{err}");
        let err = rewrite("<!-- fig:step -->1", &figures(), "p.md").unwrap_err();
        assert!(err.contains("has no"), "{err}");
    }

    #[test]
    fn a_stray_or_unclosed_marker_is_an_error_not_a_deletion() {
        let err = rewrite(
            "<!-- fig:step -->1 and <!-- fig:step -->2<!-- /fig -->",
            &figures(),
            "p.md",
        )
        .unwrap_err();
        assert!(err.contains("before the next figure"), "{err}");
        let err = rewrite("a lone <!-- /fig --> or <!--fig:step-->", &figures(), "p.md").unwrap_err();
        assert!(err.contains("not of the form"), "{err}");
    }

    #[test]
    fn the_check_fails_on_a_page_that_disagrees_and_names_it() {
        let root = std::env::temp_dir().join(format!("figures-check-{}", std::process::id()));
        std::fs::create_dir_all(root.join("docs")).unwrap();
        std::fs::write(
            root.join(FIGURES),
            "[step]\nvalue = \"14,681\"\ncommand = \"step_cost\"\n",
        )
        .unwrap();
        std::fs::write(root.join("README.md"), "costs <!-- fig:step -->14.7k<!-- /fig -->\n").unwrap();
        let err = update(&root, true).unwrap_err();
        assert!(err.contains("README.md disagree"), "{err}");
        update(&root, false).unwrap();
        update(&root, true).unwrap();
        std::fs::write(root.join("docs/other.md"), "nothing quoted\n").unwrap();
        std::fs::write(
            root.join(FIGURES),
            "[step]\nvalue = \"1\"\ncommand = \"c\"\n[unused]\nvalue = \"2\"\ncommand = \"c\"\n",
        )
        .unwrap();
        let err = update(&root, false).unwrap_err();
        assert!(err.contains("quoted nowhere: [\"unused\"]"), "{err}");
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn the_repository_quotes_every_figure_as_written() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        update(&root, true).unwrap();
    }
}
