//! documentation/index.html of an archive, generated from its model description so that
//! it cannot disagree with the variables the FMU really has.

use fmi2_build::Model;
use std::fmt::Write;

pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

pub fn index_html(model: &Model, platforms: &[&str]) -> String {
    let attr = |k: &str| model.description.attributes.get(k).map_or(String::new(), |s| escape(s));
    let mut html = String::new();
    let w = &mut html;
    writeln!(
        w,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">"
    )
    .unwrap();
    writeln!(w, "<title>{}</title>", attr("modelName")).unwrap();
    writeln!(w, "<style>body{{font-family:sans-serif;max-width:75em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:.2em .5em;text-align:left;vertical-align:top}}</style>\n</head>\n<body>").unwrap();
    writeln!(w, "<h1>{}</h1>\n<p>{}</p>", attr("modelName"), attr("description")).unwrap();
    writeln!(
        w,
        "<p>FMI 2.0 Co-Simulation, model identifier <code>{}</code>, platforms {}, GUID <code>{}</code>, version {}.</p>",
        escape(model.model_identifier()),
        platforms.join(", "),
        escape(&model.guid),
        attr("version")
    )
    .unwrap();
    for (title, causalities) in [
        ("Inputs", &["input"][..]),
        ("Outputs", &["output"][..]),
        ("Parameters", &["parameter", "calculatedParameter"][..]),
        ("Other variables", &["local", "independent"][..]),
    ] {
        let vars: Vec<_> = model
            .variables
            .iter()
            .filter(|v| causalities.contains(&v.causality.as_str()))
            .collect();
        if vars.is_empty() {
            continue;
        }
        writeln!(w, "<h2>{title}</h2>\n<table>\n<tr><th>name</th><th>type</th><th>unit</th><th>default</th><th>variability</th><th>value reference</th><th>description</th></tr>").unwrap();
        for v in vars {
            writeln!(
                w,
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                escape(&v.name),
                escape(v.declared_type.as_deref().unwrap_or(v.base_type)),
                escape(v.unit.as_deref().unwrap_or("")),
                escape(v.start.as_deref().unwrap_or("")),
                escape(&v.variability),
                v.value_reference,
                escape(&v.description)
            )
            .unwrap();
        }
        writeln!(w, "</table>").unwrap();
    }
    for t in model.description.simple_types.iter().filter(|t| !t.items.is_empty()) {
        writeln!(w, "<h2>Enumeration {}</h2>\n<ul>", escape(&t.name)).unwrap();
        for (name, value, description) in &t.items {
            writeln!(
                w,
                "<li><code>{value}</code> {}: {}</li>",
                escape(name),
                escape(description)
            )
            .unwrap();
        }
        writeln!(w, "</ul>").unwrap();
    }
    writeln!(w, "</body>\n</html>").unwrap();
    html
}

/// The variable table of one model as Markdown, for docs/variables.md.
pub fn markdown_table(model: &Model) -> String {
    let mut md =
        String::from("| name | causality | type | unit | default | description |\n|---|---|---|---|---|---|\n");
    for v in &model.variables {
        writeln!(
            md,
            "| `{}` | {} | {} | {} | {} | {} |",
            v.name,
            v.causality,
            v.declared_type.as_deref().unwrap_or(v.base_type),
            v.unit.as_deref().unwrap_or(""),
            v.start.as_deref().unwrap_or(""),
            v.description.replace('|', "\\|")
        )
        .unwrap();
    }
    md
}

/// The page with every `<!-- variables:ID -->` ... `<!-- /variables -->` block
/// regenerated from the XML of the FMU whose model identifier is ID.
pub fn with_variable_tables(page: &str, models: &[Model]) -> Result<String, String> {
    let mut out = String::new();
    let mut rest = page;
    while let Some(start) = rest.find("<!-- variables:") {
        let open_end = rest[start..].find("-->").ok_or("unterminated <!-- variables: marker")? + start + 3;
        let id = rest[start + "<!-- variables:".len()..open_end - 3].trim();
        let model = models
            .iter()
            .find(|m| m.model_identifier() == id)
            .ok_or(format!("the page names an unknown FMU \"{id}\""))?;
        let close = rest[open_end..]
            .find("<!-- /variables -->")
            .ok_or("missing <!-- /variables -->")?
            + open_end;
        out.push_str(&rest[..open_end]);
        out.push('\n');
        out.push_str(&markdown_table(model));
        rest = &rest[close..];
    }
    out.push_str(rest);
    Ok(out)
}
