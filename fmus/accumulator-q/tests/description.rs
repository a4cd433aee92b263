//! The committed `modelDescription.xml` is the accumulator node's, derived for the Q-type ports
//! (`q_type::description`); `BLESS=1 cargo test -p accumulator-q --test description` rewrites it.

#[path = "../../common/variant_checks.rs"]
mod variant_checks;

#[test]
fn model_description_is_derived_from_the_models() {
    variant_checks::committed_description_is_derived(
        env!("CARGO_MANIFEST_DIR"),
        &q_type::description::Variant {
            base_identifier: "Accumulator",
            identifier: "AccumulatorQ",
            base_path: "fmus/accumulator/modelDescription.xml",
            crate_dir: "accumulator-q",
            ports: accumulator_q::PORTS,
            port_descriptions: &[
                " (the line from the pump)",
                " (the line to the test valve)",
                " (the line to the bypass needle valve)",
            ],
        },
    );
}
