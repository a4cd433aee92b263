//! `documentation/index.html`: the hand-written Markdown source of an FMU, with generated
//! sections rendered from its `modelDescription.xml` in place of marker lines:
//!
//! * `<!-- fmu-pack: model -->`: identity, capabilities, default experiment, log categories;
//! * `<!-- fmu-pack: variables -->`: one table per causality (parameters per group) with
//!   unit, display unit, start, min, max and description.
//!
//! A marker that is missing is appended at the end. `<!-- fmu-pack: include PATH -->` stands
//! for the Markdown file PATH (relative to the workspace root), its headings one level down, so
//! that a page can carry a document of the repository instead of a copy of it. The page is
//! self-contained (inline CSS, no scripts, no external resources).

use std::fmt::Write;
use std::path::Path;

use fmi2_build::{Causality, ModelDescription, Variable};

/// Marker of the generated model section.
pub const MODEL_MARKER: &str = "<!-- fmu-pack: model -->";
/// Marker of the generated variable tables.
pub const VARIABLES_MARKER: &str = "<!-- fmu-pack: variables -->";

const STYLE: &str = "body{font-family:sans-serif;max-width:72rem;margin:2rem auto;padding:0 1rem;\
line-height:1.45;color:#222}table{border-collapse:collapse;margin:0.5rem 0 1.5rem;font-size:0.9rem}\
th,td{border:1px solid #bbb;padding:0.2rem 0.45rem;text-align:left;vertical-align:top}\
th{background:#eee}td.num{text-align:right;white-space:nowrap}code{background:#f3f3f3;\
padding:0 0.2rem}pre{background:#f3f3f3;padding:0.6rem;overflow-x:auto}";

/// Start of an include line, `<!-- fmu-pack: include PATH -->`.
pub const INCLUDE_MARKER: &str = "<!-- fmu-pack: include ";

/// The page of `docs` (a Markdown file relative to the workspace `root`) for the FMU `md`,
/// with its includes expanded; `references` as for [`render`].
pub fn page(
    md: &ModelDescription,
    root: &Path,
    docs: &str,
    references: &[(&str, &str)],
) -> Result<String, String> {
    let markdown = read_markdown(&root.join(docs))?;
    Ok(render(md, &expand_includes(&markdown, root)?, references))
}

fn read_markdown(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// Replaces each include line by the file it names, its headings (outside code fences) one
/// level down.
pub fn expand_includes(markdown: &str, root: &Path) -> Result<String, String> {
    let mut out = String::with_capacity(markdown.len());
    for line in markdown.lines() {
        let included = line
            .trim()
            .strip_prefix(INCLUDE_MARKER)
            .and_then(|rest| rest.strip_suffix("-->"));
        let Some(rel) = included else {
            out.push_str(line);
            out.push('\n');
            continue;
        };
        let mut in_fence = false;
        for l in read_markdown(&root.join(rel.trim()))?.lines() {
            if l.starts_with("```") {
                in_fence = !in_fence;
            }
            if !in_fence && l.starts_with('#') {
                out.push('#');
            }
            out.push_str(l);
            out.push('\n');
        }
    }
    Ok(out)
}

/// Renders the whole page; `references` are the (name, summary) of the reference cases the FMU
/// carries in `documentation/reference/`, listed at the end.
pub fn render(md: &ModelDescription, markdown: &str, references: &[(&str, &str)]) -> String {
    let mut body = String::new();
    let mut chunk = String::new();
    let (mut model_done, mut vars_done) = (false, false);
    for line in markdown.lines() {
        let marker = line.trim();
        if marker == MODEL_MARKER || marker == VARIABLES_MARKER {
            body.push_str(&markdown_to_html(&chunk));
            chunk.clear();
            if marker == MODEL_MARKER {
                body.push_str(&model_section(md));
                model_done = true;
            } else {
                body.push_str(&variables_section(md));
                vars_done = true;
            }
        } else {
            chunk.push_str(line);
            chunk.push('\n');
        }
    }
    body.push_str(&markdown_to_html(&chunk));
    if !model_done {
        body.push_str(&model_section(md));
    }
    if !vars_done {
        body.push_str(&variables_section(md));
    }
    body.push_str(&references_section(references));
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{} (FMU documentation)</title>\n<style>{STYLE}</style>\n</head>\n<body>\n{body}</body>\n</html>\n",
        esc(&md.model_name)
    )
}

/// The list of reference cases, empty if there is none.
fn references_section(references: &[(&str, &str)]) -> String {
    if references.is_empty() {
        return String::new();
    }
    let mut o = String::from(
        "<h2>Reference results</h2>\n<p>Each case is in <code>documentation/reference/&lt;case&gt;/</code>, \
         in the FMI cross-check formats: <code>&lt;case&gt;_in.csv</code> (inputs), \
         <code>&lt;case&gt;_ref.opt</code> (start, stop, communication step, relative tolerance), \
         <code>&lt;case&gt;_ref.csv</code> (the result) and <code>ReadMe.md</code> (how it was \
         computed). A Co-Simulation run with these settings and inputs reproduces the result.</p>\n",
    );
    o.push_str(&header(&["Case", "What it shows"]));
    for (name, summary) in references {
        o.push_str(&row(
            &[format!("<code>{}</code>", esc(name)), esc(summary)],
            &[],
        ));
    }
    o.push_str("</table>\n");
    o
}

fn markdown_to_html(text: &str) -> String {
    use pulldown_cmark::{Options, Parser, html};
    let mut out = String::new();
    html::push_html(&mut out, Parser::new_ext(text, Options::ENABLE_TABLES));
    out
}

/// Escapes text for HTML element content and attribute values.
fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            _ => o.push(c),
        }
    }
    o
}

/// A number with at most 6 significant digits: plain notation between 1e-3 and 1e6,
/// scientific outside (`2.2e9`, `3e-5`).
pub fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let sci = format!("{x:.5e}");
    let (mantissa, exp) = sci.split_once('e').expect("`e` format has an exponent");
    let exp: i32 = exp.parse().expect("exponent is an integer");
    if (-3..6).contains(&exp) {
        let rounded: f64 = sci.parse().expect("formatted number parses");
        format!("{rounded}")
    } else {
        let m = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{m}e{exp}")
    }
}

/// A value in the variable's unit, followed by its display-unit value where that differs.
fn quantity(md: &ModelDescription, v: &Variable, x: f64) -> String {
    let mut s = num(x);
    if let Some(d) = md.display_unit_of(v) {
        let _ = write!(s, " ({} {})", num(d.from_unit(x)), esc(&d.name));
    }
    s
}

fn row(cells: &[String], numeric: &[bool]) -> String {
    let mut o = String::from("<tr>");
    for (i, c) in cells.iter().enumerate() {
        if numeric.get(i).copied().unwrap_or(false) {
            let _ = write!(o, "<td class=\"num\">{c}</td>");
        } else {
            let _ = write!(o, "<td>{c}</td>");
        }
    }
    o.push_str("</tr>\n");
    o
}

fn header(cells: &[&str]) -> String {
    let mut o = String::from("<table>\n<tr>");
    for c in cells {
        let _ = write!(o, "<th>{c}</th>");
    }
    o.push_str("</tr>\n");
    o
}

fn model_section(md: &ModelDescription) -> String {
    let mut o = String::from("<h2>The FMU</h2>\n");
    o.push_str(&header(&["Attribute", "Value"]));
    let mut attr = |k: &str, v: Option<&str>| {
        if let Some(v) = v {
            o.push_str(&row(&[esc(k), format!("<code>{}</code>", esc(v))], &[]));
        }
    };
    attr("FMI version", Some(&md.fmi_version));
    attr("modelName", Some(&md.model_name));
    attr("modelIdentifier", md.model_identifier());
    attr("guid", Some(&md.guid));
    attr("version", md.version.as_deref());
    attr("author", md.author.as_deref());
    attr("license", md.license.as_deref());
    attr(
        "generationDateAndTime",
        md.generation_date_and_time.as_deref(),
    );
    attr(
        "variableNamingConvention",
        Some(&md.variable_naming_convention),
    );
    if let Some(cs) = &md.co_simulation {
        for (k, v) in cs.attributes.iter().filter(|(k, _)| k != "modelIdentifier") {
            attr(&format!("CoSimulation {k}"), Some(v));
        }
    }
    o.push_str("</table>\n");
    if let Some(de) = &md.default_experiment {
        o.push_str("<h3>Default experiment</h3>\n");
        o.push_str(&header(&[
            "startTime (s)",
            "stopTime (s)",
            "stepSize (s)",
            "tolerance",
        ]));
        let f = |x: Option<f64>| x.map_or_else(String::new, num);
        o.push_str(&row(
            &[
                f(de.start_time),
                f(de.stop_time),
                f(de.step_size),
                f(de.tolerance),
            ],
            &[true; 4],
        ));
        o.push_str("</table>\n");
    }
    if !md.log_categories.is_empty() {
        o.push_str("<h3>Log categories</h3>\n");
        o.push_str(&header(&["Category", "Reports"]));
        for c in &md.log_categories {
            o.push_str(&row(
                &[
                    format!("<code>{}</code>", esc(&c.name)),
                    esc(c.description.as_deref().unwrap_or("")),
                ],
                &[],
            ));
        }
        o.push_str("</table>\n");
    }
    o
}

fn variables_section(md: &ModelDescription) -> String {
    let vars = md.variables_by_vr();
    let of = |c: Causality| vars.iter().copied().filter(move |v| v.causality == c);
    let mut o = String::from("<h2>Variables</h2>\n");
    o.push_str(
        "<p>All values are SI; the display unit's value follows in parentheses. \
         Pressures are absolute. <em>vr</em> is the value reference.</p>\n",
    );
    o.push_str("<h3>Inputs</h3>\n");
    o.push_str(&table(md, of(Causality::Input), false));
    o.push_str("<h3>Outputs</h3>\n");
    o.push_str(
        "<p><em>Direct feedthrough</em>: the inputs the output depends on at a fixed valve \
         state (<code>ModelStructure/Outputs</code>).</p>\n",
    );
    o.push_str(&table(md, of(Causality::Output), true));
    o.push_str("<h3>Parameters</h3>\n");
    let params: Vec<&Variable> = vars
        .iter()
        .copied()
        .filter(|v| {
            matches!(
                v.causality,
                Causality::Parameter | Causality::CalculatedParameter
            )
        })
        .collect();
    let mut groups: Vec<&str> = Vec::new();
    for v in &params {
        let g = group(v);
        if !groups.contains(&g) {
            groups.push(g);
        }
    }
    for g in groups {
        if !g.is_empty() {
            let _ = writeln!(o, "<h4><code>{}.</code></h4>", esc(g));
        }
        o.push_str(&table(
            md,
            params.iter().copied().filter(|v| group(v) == g),
            false,
        ));
    }
    let locals: Vec<&Variable> = of(Causality::Local).collect();
    if !locals.is_empty() {
        o.push_str("<h3>Local variables</h3>\n");
        o.push_str(&table(md, locals.into_iter(), false));
    }
    o
}

/// The group of a structured name: everything before the last `.`.
fn group(v: &Variable) -> &str {
    v.name.rsplit_once('.').map_or("", |(g, _)| g)
}

fn table<'a>(
    md: &ModelDescription,
    vars: impl Iterator<Item = &'a Variable>,
    feedthrough: bool,
) -> String {
    let vars: Vec<&Variable> = vars.collect();
    // Start, min and max only where some variable of the table has one.
    let start_col = vars.iter().any(|v| v.start.is_some());
    let min_col = vars.iter().any(|v| v.min.is_some());
    let max_col = vars.iter().any(|v| v.max.is_some());
    let mut cols = vec!["Name", "vr", "Type", "Variability", "Unit", "Display unit"];
    let mut numeric = vec![false, true, false, false, false, false];
    for (present, name) in [(start_col, "Start"), (min_col, "Min"), (max_col, "Max")] {
        if present {
            cols.push(name);
            numeric.push(true);
        }
    }
    if feedthrough {
        cols.push("Direct feedthrough");
        numeric.push(false);
    }
    cols.push("Description");
    let mut o = header(&cols);
    for v in vars {
        let opt = |x: Option<f64>| x.map_or_else(String::new, |x| quantity(md, v, x));
        let mut cells = vec![
            format!("<code>{}</code>", esc(&v.name)),
            v.vr.to_string(),
            v.ty.xml_name().to_owned(),
            v.variability.xml_name().to_owned(),
            esc(v.unit.as_deref().unwrap_or("")),
            esc(v.display_unit.as_deref().unwrap_or("")),
        ];
        if start_col {
            cells.push(match &v.start {
                Some(fmi2_build::Value::Real(x)) => quantity(md, v, *x),
                Some(other) => esc(&other.to_string()),
                None => String::new(),
            });
        }
        if min_col {
            cells.push(opt(v.min));
        }
        if max_col {
            cells.push(opt(v.max));
        }
        if feedthrough {
            // Direct feedthrough: the inputs among the output's dependencies (the states
            // it depends on are not feedthrough).
            let inputs = md.output_dependencies(v).map(|d| {
                d.into_iter()
                    .filter(|n| {
                        md.variable(n)
                            .is_some_and(|k| k.causality == Causality::Input)
                    })
                    .collect::<Vec<_>>()
            });
            cells.push(match inputs {
                None => "all inputs".to_owned(),
                Some(d) if d.is_empty() => "none".to_owned(),
                Some(d) => d
                    .iter()
                    .map(|n| format!("<code>{}</code>", esc(n)))
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        cells.push(esc(v.description.as_deref().unwrap_or("")));
        o.push_str(&row(&cells, &numeric));
    }
    o.push_str("</table>\n");
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_include_brings_the_file_with_its_headings_one_level_down() {
        let dir = std::env::temp_dir().join(format!("fmu-pack-include-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("part.md"),
            "# Part\n\ntext\n```\n# not a heading\n```\n",
        )
        .unwrap();
        let out = expand_includes("# Page\n<!-- fmu-pack: include part.md -->\nend\n", &dir);
        assert_eq!(
            out.unwrap(),
            "# Page\n## Part\n\ntext\n```\n# not a heading\n```\nend\n"
        );
        assert!(expand_includes("<!-- fmu-pack: include missing.md -->\n", &dir).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn numbers_are_compact() {
        assert_eq!(num(0.01001), "0.01001");
        assert_eq!(num(10.009999999999998), "10.01");
        assert_eq!(num(101325.0), "101325");
        assert_eq!(num(4e7), "4e7");
        assert_eq!(num(3e-5), "3e-5");
        assert_eq!(num(2.2e9), "2.2e9");
        assert_eq!(num(1.2042771838760873), "1.20428");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(-1500.0), "-1500");
    }

    #[test]
    fn escapes_markup() {
        assert_eq!(esc("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
