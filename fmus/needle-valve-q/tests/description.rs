//! The committed `modelDescription.xml` is the needle valve's, derived for the Q-type ports
//! (`q_type::description`); `BLESS=1 cargo test -p needle-valve-q --test description` rewrites
//! it.

#[path = "../../common/variant_checks.rs"]
mod variant_checks;

#[test]
fn model_description_is_derived_from_the_needle_valves() {
    variant_checks::committed_description_is_derived(
        env!("CARGO_MANIFEST_DIR"),
        &q_type::description::Variant {
            base_identifier: "NeedleValve",
            identifier: "NeedleValveQ",
            base_path: "fmus/needle-valve/modelDescription.xml",
            crate_dir: "needle-valve-q",
            ports: needle_valve_q::PORTS,
            port_descriptions: &[" (the line from the rig's node)", " (the tank line)"],
        },
    );
}
