//! Checks and code generation on a small fixture (`tests/fixtures/small.xml`).

use std::path::{Path, PathBuf};
use std::process::Command;

use fmi2_build::{Config, UPDATE_GUID_COMMAND, Value, generate, generate_sources, load_str};

const RAW: &str = include_str!("fixtures/small.xml");

/// The fixture (or an edit of it) with its guid made current, so that only the edit is wrong.
fn with_current_guid(text: &str) -> String {
    fmi2_build::update_guid(text).unwrap()
}

fn fixture() -> String {
    with_current_guid(RAW)
}

/// Loads an edited fixture and returns the error message it must produce.
fn refusal(edited: &str) -> String {
    load_str(&with_current_guid(edited), "small.xml").expect_err("the edit must be refused")
}

/// The fixture with `from` replaced by `to` is refused, with every one of `expected` in the
/// message.
fn refused_edit(from: &str, to: &str, expected: &[&str]) {
    let e = refusal(&RAW.replace(from, to));
    for x in expected {
        assert!(e.contains(x), "{x:?} not in: {e}");
    }
}

/// A fresh, empty directory under the target directory's tmp dir.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn fixture_loads_with_inherited_attributes() {
    let md = load_str(&fixture(), "small.xml").unwrap();
    assert_eq!(md.model_identifier(), Some("Small"));
    let p = md.variable("p").unwrap();
    assert_eq!(p.unit.as_deref(), Some("Pa"));
    assert_eq!(p.display_unit.as_deref(), Some("bar"));
    assert_eq!(p.nominal, Some(1e5));
    assert_eq!(p.start, Some(Value::Real(101325.0)));
    let y = md.variable("y").unwrap();
    assert_eq!(md.output_dependencies(y), Some(vec!["p"]));
    assert_eq!(
        md.display_unit_of(md.variable("g.a").unwrap())
            .unwrap()
            .from_unit(2.5e-3),
        2.5
    );
}

#[test]
fn stale_guid_names_the_fixing_command() {
    let e = load_str(RAW, "small.xml").unwrap_err();
    assert!(e.contains("guid"), "{e}");
    assert!(e.contains(UPDATE_GUID_COMMAND), "{e}");
}

#[test]
fn malformed_xml_is_refused() {
    let e = load_str(&RAW.replace("</ModelVariables>", ""), "small.xml").unwrap_err();
    assert!(e.contains("malformed XML"), "{e}");
}

#[test]
fn duplicate_value_reference_is_refused() {
    refused_edit(
        "valueReference=\"1001\"",
        "valueReference=\"1000\"",
        &["valueReference 1000", "g.a"],
    );
}

#[test]
fn duplicate_name_is_refused() {
    refused_edit("name=\"g.k\"", "name=\"g.a\"", &["`g.a` is also defined"]);
}

#[test]
fn output_missing_from_model_structure_is_refused() {
    refused_edit(
        "      <Unknown index=\"3\" dependencies=\"\"/>\n",
        "",
        &["output `n` (index 3) is missing from <ModelStructure><Outputs>"],
    );
}

#[test]
fn wrong_initial_unknowns_are_refused() {
    refused_edit(
        "      <Unknown index=\"3\"/>\n    </InitialUnknowns>",
        "      <Unknown index=\"3\"/>\n      <Unknown index=\"4\"/>\n    </InitialUnknowns>",
        &["<InitialUnknowns> must not list g.a"],
    );
}

#[test]
fn missing_start_is_refused() {
    refused_edit(
        "<Integer start=\"2\" min=\"1\" max=\"3\"/>",
        "<Integer/>",
        &["`g.k` needs a start value"],
    );
}

#[test]
fn start_on_calculated_output_is_refused() {
    refused_edit(
        "<Real unit=\"m\"/>",
        "<Real unit=\"m\" start=\"1\"/>",
        &["`y` must not have a start value"],
    );
}

#[test]
fn unknown_type_and_unit_are_refused() {
    refused_edit(
        "declaredType=\"Pressure\"",
        "declaredType=\"Presure\"",
        &["declaredType `Presure` is not in <TypeDefinitions>"],
    );
    refused_edit(
        "<Real unit=\"m\"/>",
        "<Real unit=\"furlong\"/>",
        &["unit `furlong` is not declared"],
    );
}

#[test]
fn illegal_causality_variability_is_refused() {
    refused_edit(
        "causality=\"parameter\" variability=\"tunable\"",
        "causality=\"parameter\" variability=\"continuous\"",
        &["causality=\"parameter\" with variability=\"continuous\""],
    );
}

#[test]
fn start_outside_range_is_refused() {
    refused_edit(
        "start=\"2.5e-3\"",
        "start=\"2\"",
        &["start 2 is outside [0, 1]"],
    );
}

#[test]
fn every_problem_is_reported_at_once() {
    let edited = RAW
        .replace("valueReference=\"1001\"", "valueReference=\"1000\"")
        .replace("<Integer start=\"2\" min=\"1\" max=\"3\"/>", "<Integer/>");
    let e = refusal(&edited);
    assert!(e.contains("2 problems"), "{e}");
}

#[test]
fn unusable_rust_names_are_refused_by_codegen() {
    let codegen_error = |edited: &str| {
        let md = load_str(&with_current_guid(edited), "small.xml").unwrap();
        generate_sources(&md, &Config::default()).unwrap_err()
    };
    let e = codegen_error(&RAW.replace("name=\"g.k\"", "name=\"g.k[1]\""));
    assert!(e.contains("`g.k[1]`"), "{e}");
    let e = codegen_error(
        &RAW.replace("name=\"g.k\"", "name=\"g.k_x\"")
            .replace("name=\"g.flag\"", "name=\"g_k.x\""),
    );
    assert!(e.contains("both map to the constant `vr::g_k_x`"), "{e}");
}

#[test]
fn generate_writes_both_files_deterministically() {
    let dir = scratch("generate_writes_both_files");
    let xml = dir.join("modelDescription.xml");
    std::fs::write(&xml, fixture()).unwrap();
    generate(&xml, &dir, &Config::default()).unwrap();
    let access = std::fs::read_to_string(dir.join("variables_access.rs")).unwrap();
    let table = std::fs::read_to_string(dir.join("fmi_table.rs")).unwrap();
    assert!(access.contains("pub const g_a: u32 = 1000;"), "{access}");
    assert!(access.contains("v.params.g.a = 0.0025;"), "{access}");
    assert!(
        !access.contains("fmi2_cs"),
        "the model file must not name the FMI crate"
    );
    assert!(
        table.contains("pub const MODEL_IDENTIFIER: &str = \"Small\";"),
        "{table}"
    );
    generate(&xml, &dir, &Config::default()).unwrap();
    assert_eq!(
        access,
        std::fs::read_to_string(dir.join("variables_access.rs")).unwrap()
    );
}

/// Compiles the generated files against the real `fmi2-cs` variable types and a struct laid
/// out by the naming convention, then runs the accessors.
#[test]
fn generated_code_compiles_and_maps_fields() {
    let dir = scratch("generated_code_compiles");
    let md = load_str(&fixture(), "small.xml").unwrap();
    let cfg = Config {
        fmi_crate: "crate::hybrid_vars".into(),
        ..Config::default()
    };
    let g = generate_sources(&md, &cfg).unwrap();
    std::fs::write(dir.join("variables_access.rs"), &g.variables_access).unwrap();
    std::fs::write(dir.join("fmi_table.rs"), &g.fmi_table).unwrap();
    let fmi_vars = Path::new(env!("CARGO_MANIFEST_DIR")).join("../hybrid-model/src/variables.rs");
    let main = format!(
        r#"#![deny(warnings)]
#![allow(dead_code)]
#[path = {fmi_vars:?}]
mod hybrid_vars;
#[derive(Default)] struct G {{ a: f64, k: i32, flag: bool }}
#[derive(Default)] struct Params {{ g: G }}
#[derive(Default)] struct Inputs {{ p: f64 }}
#[derive(Default)] struct Outputs {{ y: f64, n: i32 }}
#[derive(Default)] struct Variables {{ params: Params, inputs: Inputs, outputs: Outputs }}
include!("variables_access.rs");
mod table {{ include!("fmi_table.rs"); }}
fn main() {{
    let mut v = Variables::start_values();
    assert_eq!(v.inputs.p, 101325.0);
    assert_eq!(v.params.g.a, 2.5e-3);
    assert_eq!(v.params.g.k, 2);
    assert!(v.params.g.flag);
    assert_eq!(v.get_real(vr::p), Some(101325.0));
    assert!(v.set_real(vr::y, 4.0));
    assert_eq!(v.outputs.y, 4.0);
    assert_eq!(v.get_real(vr::g_k), None);
    assert!(!v.set_real(12345, 1.0));
    assert!(v.set_integer(vr::n, 7));
    assert_eq!(v.get_integer(vr::n), Some(7));
    assert!(v.set_boolean(vr::g_flag, false));
    assert_eq!(v.get_boolean(vr::g_flag), Some(false));
    assert_eq!(table::MODEL_IDENTIFIER, "Small");
    assert_eq!(table::LOG_CATEGORIES, &["logAll", "logEvents"]);
    let vrs: Vec<u32> = table::VARIABLES.iter().map(|v| v.vr).collect();
    assert_eq!(vrs, [1, 100, 101, 1000, 1001, 1002]);
    let p = &table::VARIABLES[0];
    assert_eq!((p.min, p.max, p.nominal, p.unit), (0.0, f64::INFINITY, 1e5, "Pa"));
    assert_eq!(p.causality, hybrid_vars::Causality::Input);
    assert_eq!(table::VARIABLES[5].ty, hybrid_vars::VarType::Boolean);
}}
"#
    );
    std::fs::write(dir.join("main.rs"), main).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let exe = dir.join("generated_check");
    let out = Command::new(rustc)
        .args(["--edition", "2024", "-o"])
        .arg(&exe)
        .arg(dir.join("main.rs"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "generated code does not compile:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().unwrap();
    assert!(
        run.status.success(),
        "accessors misbehave:\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
}
