//! The committed `modelDescription.xml` is the needle valve's, derived for the Q-type ports
//! (`q_type::description`); `BLESS=1 cargo test -p needle-valve-q` rewrites it.

use q_type::description::{Variant, derive};

#[test]
fn model_description_is_derived_from_the_needle_valves() {
    let dir = env!("CARGO_MANIFEST_DIR");
    let base =
        std::fs::read_to_string(format!("{dir}/../needle-valve/modelDescription.xml")).unwrap();
    let variant = Variant {
        base_identifier: "NeedleValve",
        identifier: "NeedleValveQ",
        base_path: "fmus/needle-valve/modelDescription.xml",
        crate_dir: "needle-valve-q",
        ports: needle_valve_q::PORTS,
        port_descriptions: &[" (the line from the rig's node)", " (the tank line)"],
    };
    let derived = derive(&base, &variant).unwrap();
    let path = format!("{dir}/modelDescription.xml");
    if std::env::var_os("BLESS").is_some() {
        std::fs::write(&path, &derived).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == derived,
        "{path} is not the derivation of the needle valve's; run BLESS=1 cargo test -p \
         needle-valve-q --test description"
    );
}
