//! The model description of a Q-type variant, derived from the model's own
//! `modelDescription.xml`, so that the variant's variables cannot drift from the model's.
//!
//! The derivation is textual and keeps every line it does not need to change:
//!
//! * `modelName` and every `modelIdentifier` become the variant's identifier, the root
//!   `description` is prefixed with what the variant is, and the `guid` is the content GUID;
//! * each port's replaced input (the pressure, or the flow of a volume) becomes an output with
//!   `initial="calculated"`, keeping its name and value reference;
//! * the inputs `<port>.c`, `<port>.Zc` and the output `<port>.q` of each port are appended to
//!   `ModelVariables` (so no index of the model's variables changes);
//! * in `ModelStructure` every `dependencies` list is dropped (an output then depends on every
//!   input, which is true of the variant: a port's pressure depends on all the waves), and the
//!   new outputs are listed in `Outputs` and `InitialUnknowns`.
//!
//! Each variant crate's tests compare its committed `modelDescription.xml` with this
//! derivation.

use crate::{Port, PortKind};

/// A Q-type variant's description, derived from the model's.
#[derive(Debug, Clone, Copy)]
pub struct Variant<'a> {
    /// The model's `modelIdentifier` (and `modelName`).
    pub base_identifier: &'a str,
    /// The variant's.
    pub identifier: &'a str,
    /// Where the model's description lives (for the header comment), relative to the
    /// repository root.
    pub base_path: &'a str,
    /// The variant crate's directory (for the header comment).
    pub crate_dir: &'a str,
    /// The ports.
    pub ports: &'a [Port],
    /// A short description of each port (what is connected there), in the order of `ports`.
    pub port_descriptions: &'a [&'a str],
}

fn attribute_span(text: &str, name: &str) -> Option<(usize, usize)> {
    let key = format!(" {name}=\"");
    let start = text.find(&key)?;
    let value_end = text[start + key.len()..].find('"')? + start + key.len();
    Some((start, value_end + 1))
}

/// Removes the attribute `name` (with its leading space) from `text`, everywhere.
fn drop_attribute(mut text: String, name: &str) -> String {
    while let Some((a, b)) = attribute_span(&text, name) {
        text.replace_range(a..b, "");
    }
    text
}

/// Sorted `<Unknown index="k"/>` lines of one `ModelStructure` list with `extra` indices added.
fn with_unknowns(text: &str, list: &str, extra: &[usize]) -> Result<String, String> {
    let open = format!("<{list}>");
    let close = format!("</{list}>");
    let a = text.find(&open).ok_or(format!("no <{list}>"))? + open.len();
    let b = a + text[a..].find(&close).ok_or(format!("no </{list}>"))?;
    let body = &text[a..b];
    let mut entries: Vec<(usize, String)> = Vec::new();
    let mut comments = String::new();
    for line in body.lines() {
        let l = line.trim();
        if l.is_empty() {
            continue;
        }
        if let Some(rest) = l.strip_prefix("<Unknown index=\"") {
            let k: usize = rest
                .split('"')
                .next()
                .and_then(|x| x.parse().ok())
                .ok_or(format!("bad Unknown in {list}: {l}"))?;
            entries.push((k, line.to_owned()));
        } else {
            comments.push_str(line);
            comments.push('\n');
        }
    }
    for &k in extra {
        entries.retain(|(i, _)| *i != k);
        entries.push((k, format!("      <Unknown index=\"{k}\"/>")));
    }
    entries.sort_by_key(|(k, _)| *k);
    let mut out = String::from("\n");
    out.push_str(&comments);
    for (_, line) in entries {
        out.push_str(&line);
        out.push('\n');
    }
    out.push_str("    ");
    Ok(format!("{}{}{}", &text[..a], out, &text[b..]))
}

/// The variant's `modelDescription.xml` from the model's text `base`.
pub fn derive(base: &str, v: &Variant<'_>) -> Result<String, String> {
    let mut text = base.to_owned();
    // Header comment.
    let c0 = text.find("<!--").ok_or("no header comment")?;
    let c1 = text[c0..]
        .find("-->")
        .ok_or("unterminated header comment")?
        + c0
        + 3;
    let header = format!(
        "<!--\n  {id}: the Q-type (TLM) variant of {base_id}, derived from\n  {path} by \
         crates/q-type (q_type::description): do not edit. `cargo test -p {dir}` checks it;\n  \
         with BLESS=1 it rewrites it. Its ports take the wave variable c and the impedance Zc of\n  \
         the connected line end and give back the pressure p = c + Zc q and the flow q\n  \
         delivered into the line; every other variable is {base_id}'s.\n-->",
        id = v.identifier,
        base_id = v.base_identifier,
        path = v.base_path,
        dir = v.crate_dir,
    );
    text.replace_range(c0..c1, &header);
    // Names.
    text = text.replace(
        &format!("modelName=\"{}\"", v.base_identifier),
        &format!("modelName=\"{}\"", v.identifier),
    );
    text = text.replace(
        &format!("modelIdentifier=\"{}\"", v.base_identifier),
        &format!("modelIdentifier=\"{}\"", v.identifier),
    );
    let root = text.find("<fmiModelDescription").ok_or("no root element")?;
    let d = root
        + text[root..]
            .find(" description=\"")
            .ok_or("no root description")?
        + 14;
    text.insert_str(
        d,
        "Q-type variant for transmission-line (TLM) coupling, the ports solved for p = c + Zc q: ",
    );
    // The replaced inputs become outputs.
    let mut n_vars = text.matches("<ScalarVariable ").count();
    let mut new_outputs = Vec::new();
    let mut appended = String::new();
    for (j, pt) in v.ports.iter().enumerate() {
        let replaced = pt.replaced_input();
        let key = format!("valueReference=\"{replaced}\" causality=\"input\"");
        let at = text.find(&key).ok_or(format!(
            "port {}: no input with value reference {replaced}",
            pt.name
        ))?;
        let start = text[..at]
            .rfind("<ScalarVariable ")
            .ok_or("no ScalarVariable")?;
        let end = at
            + text[at..]
                .find("</ScalarVariable>")
                .ok_or("unterminated variable")?;
        let index = text[..start].matches("<ScalarVariable ").count() + 1;
        let element = &text[start..end];
        let real = element.find("<Real").ok_or("not a Real")?;
        let real_end = real + element[real..].find("/>").ok_or("no Real end")? + 2;
        let declared = attribute_span(&element[real..real_end], "declaredType")
            .map(|(a, b)| element[real + a..real + b].to_owned())
            .unwrap_or_default();
        let desc = attribute_span(element, "description")
            .map(|(a, b)| element[a + 14..b - 1].to_owned())
            .unwrap_or_default();
        let head = element[..element.find(" description=").unwrap_or(real)]
            .trim_end()
            .replace("causality=\"input\"", "causality=\"output\"")
            .replace(
                "variability=\"continuous\"",
                "variability=\"continuous\" initial=\"calculated\"",
            );
        let replaced_element = format!(
            "{head}\n        description=\"{desc}; at the Q-type port {port}: {eq}\">\n      \
             <Real{declared}/>\n    ",
            port = pt.name,
            eq = match pt.kind {
                PortKind::Pressure { .. } => format!("p = {0}.c + {0}.Zc {0}.q", pt.name),
                PortKind::Flow { .. } =>
                    format!("the flow from {0}.q = (p - {0}.c) / {0}.Zc", pt.name),
            },
        );
        text.replace_range(start..end, &replaced_element);
        new_outputs.push(index);
        // The port's own variables.
        let port_desc = v.port_descriptions.get(j).copied().unwrap_or("");
        let vars = [
            (
                pt.c,
                "c",
                "input",
                format!(
                    "Wave variable of the line end at port {0}{port_desc}: the port's pressure \
                     is {0}.c + {0}.Zc {0}.q",
                    pt.name
                ),
                format!(
                    "<Real declaredType=\"Pressure\" start=\"{}\"/>",
                    fmt_start(pt.c_start)
                ),
            ),
            (
                pt.zc,
                "Zc",
                "input",
                format!(
                    "Impedance of the line end at port {0} (0: a pressure source {0}.c)",
                    pt.name
                ),
                format!(
                    "<Real unit=\"Pa.s/m3\" nominal=\"1e10\" start=\"{}\" min=\"0\"/>",
                    fmt_start(pt.zc_start)
                ),
            ),
            (
                pt.q_line,
                "q",
                "output",
                format!(
                    "Flow delivered into the line at port {} (the flow input of the line end \
                     there)",
                    pt.name
                ),
                "<Real declaredType=\"VolumeFlowRate\"/>".to_owned(),
            ),
        ];
        for (vr, prefix, causality, description, real) in vars {
            n_vars += 1;
            let initial = if causality == "output" {
                " initial=\"calculated\""
            } else {
                ""
            };
            appended.push_str(&format!(
                "    <!-- {n_vars} -->\n    <ScalarVariable name=\"{name}.{prefix}\" \
                 valueReference=\"{vr}\" causality=\"{causality}\" variability=\"continuous\"\
                 {initial}\n        description=\"{description}\">\n      {real}\n    \
                 </ScalarVariable>\n",
                name = pt.name,
            ));
            if causality == "output" {
                new_outputs.push(n_vars);
            }
        }
    }
    let end_vars = text
        .find("  </ModelVariables>")
        .ok_or("no </ModelVariables>")?;
    text.insert_str(
        end_vars,
        &format!("\n    <!-- ================= Q-type ports ================= -->\n{appended}"),
    );
    // Model structure.
    let ms = text.find("<ModelStructure>").ok_or("no <ModelStructure>")?;
    let (before, structure) = text.split_at(ms);
    let mut structure = drop_attribute(
        drop_attribute(structure.to_owned(), "dependenciesKind"),
        "dependencies",
    );
    // The model's comments on its dependencies no longer hold.
    while let Some(a) = structure.find("\n    <!--") {
        let b = a + structure[a..].find("-->").ok_or("unterminated comment")? + 3;
        structure.replace_range(a..b, "");
    }
    structure = structure.replacen(
        "<ModelStructure>",
        "<ModelStructure>\n    <!-- Dependencies omitted: a port's pressure, and so every output, \
         depends on every input. -->",
        1,
    );
    let mut structure = with_unknowns(&structure, "Outputs", &new_outputs)?;
    if structure.contains("<InitialUnknowns>") {
        structure = with_unknowns(&structure, "InitialUnknowns", &new_outputs)?;
    }
    let text = format!("{before}{structure}");
    let text = if text.contains("Pa.s/m3") && !base.contains("<Unit name=\"Pa.s/m3\"") {
        text.replacen(
            "<UnitDefinitions>",
            "<UnitDefinitions>\n    <Unit name=\"Pa.s/m3\">\n      <BaseUnit kg=\"1\" m=\"-4\" \
             s=\"-1\"/>\n    </Unit>",
            1,
        )
    } else {
        text
    };
    let text = fmi2_build::update_guid(&text)?;
    fmi2_build::load_str(&text, v.identifier)?;
    Ok(text)
}

fn fmt_start(x: f64) -> String {
    if x == 0.0 {
        "0".to_owned()
    } else {
        format!("{x:e}")
    }
}
