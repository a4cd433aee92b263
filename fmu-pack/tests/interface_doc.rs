//! docs/INTERFACE.md against the FMUs' model descriptions: every variable of every FMU stands in
//! its FMU's table with its causality and unit, and every name the page lists exists. The
//! model descriptions are the single source of the variables; this keeps the page in step.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use fmi2_build::{Causality, ModelDescription, VarType};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The valve's model description and that of every FMU crate under fmus/.
fn model_descriptions() -> Vec<ModelDescription> {
    let ws = workspace();
    let mut paths = vec![ws.join("modelDescription.xml")];
    let mut rig: Vec<PathBuf> = std::fs::read_dir(ws.join("fmus"))
        .expect("fmus/")
        .map(|e| e.unwrap().path().join("modelDescription.xml"))
        .filter(|p| p.is_file())
        .collect();
    rig.sort();
    paths.extend(rig);
    paths
        .iter()
        .map(|p| fmi2_build::load(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
        .collect()
}

/// One table row of the page: causality and unit cells.
#[derive(Debug, Clone, PartialEq)]
struct Row {
    causality: String,
    unit: String,
}

/// The sentence with which a variant's section names the FMU whose table holds its other
/// variables: "Every other variable is that of `<modelName>`".
const VARIANT_MARKER: &str = "Every other variable is that of ";
/// The key under which a section records that FMU (not a variable name).
const BASE_KEY: &str = " base";

/// The page's rows per `## <modelName>` section: variable name -> row.
fn documented() -> BTreeMap<String, BTreeMap<String, Row>> {
    let text =
        std::fs::read_to_string(workspace().join("docs/INTERFACE.md")).expect("docs/INTERFACE.md");
    let mut out: BTreeMap<String, BTreeMap<String, Row>> = BTreeMap::new();
    let mut section: Option<String> = None;
    for line in text.lines() {
        if let Some(h) = line.strip_prefix("## ") {
            section = Some(h.trim().to_owned());
            continue;
        }
        // A variant's section lists what differs and names its model's section for the rest.
        if let (Some(sec), Some(rest)) = (&section, line.split(VARIANT_MARKER).nth(1))
            && let Some(base) = rest.split('`').nth(1)
        {
            let row = Row {
                causality: base.to_owned(),
                unit: String::new(),
            };
            out.entry(sec.clone())
                .or_default()
                .insert(BASE_KEY.to_owned(), row);
        }
        let (Some(sec), Some(row)) = (&section, line.strip_prefix('|')) else {
            continue;
        };
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        if cells.len() < 3 || cells[0] == "name" || cells[0].starts_with("---") {
            continue;
        }
        let names: Vec<&str> = cells[0].split('`').skip(1).step_by(2).collect();
        for name in names {
            let previous = out.entry(sec.clone()).or_default().insert(
                name.to_owned(),
                Row {
                    causality: cells[1].to_owned(),
                    unit: cells[2].to_owned(),
                },
            );
            assert!(previous.is_none(), "{sec}: `{name}` is listed twice");
        }
    }
    out
}

fn causality_name(c: Causality) -> String {
    c.xml_name().to_owned()
}

fn unit_name(md: &ModelDescription, name: &str) -> String {
    let v = md.variable(name).expect("declared");
    match (v.ty, &v.unit) {
        (VarType::Real, Some(u)) => u.clone(),
        _ => "-".to_owned(),
    }
}

#[test]
fn every_variable_is_documented_with_its_causality_and_unit() {
    let doc = documented();
    let mds = model_descriptions();
    assert!(mds.len() >= 4, "the valve and the rig FMUs");
    for md in &mds {
        let table = doc
            .get(&md.model_name)
            .unwrap_or_else(|| panic!("docs/INTERFACE.md has no section ## {}", md.model_name));
        for v in &md.variables {
            if matches!(v.causality, Causality::Local | Causality::Independent) {
                continue;
            }
            let base = table
                .get(BASE_KEY)
                .and_then(|b| doc.get(&b.causality))
                .and_then(|t| t.get(&v.name));
            let row = table.get(&v.name).or(base).unwrap_or_else(|| {
                panic!(
                    "docs/INTERFACE.md, {}: `{}` is missing",
                    md.model_name, v.name
                )
            });
            let want = Row {
                causality: causality_name(v.causality),
                unit: unit_name(md, &v.name),
            };
            assert_eq!(
                row, &want,
                "docs/INTERFACE.md, {}: `{}`",
                md.model_name, v.name
            );
        }
        for name in table.keys().filter(|k| *k != BASE_KEY) {
            assert!(
                md.variable(name).is_some(),
                "docs/INTERFACE.md, {}: `{name}` is not a variable of the FMU",
                md.model_name
            );
        }
    }
}
