//! The committed `modelDescription.xml` is the flow control valve's, derived for the Q-type ports
//! (`q_type::description`); `BLESS=1 cargo test -p pc-valve-q --test description` rewrites it.

#[path = "../../common/variant_checks.rs"]
mod variant_checks;

#[test]
fn model_description_is_derived_from_the_models() {
    variant_checks::committed_description_is_derived(
        env!("CARGO_MANIFEST_DIR"),
        &q_type::description::Variant {
            base_identifier: "PCFlowControlValve",
            identifier: "PCFlowControlValveQ",
            base_path: "modelDescription.xml",
            crate_dir: "pc-valve-q",
            ports: pc_valve_q::PORTS,
            port_descriptions: &[" (the line from the rig's node)", " (the tank line)"],
        },
    );
}
