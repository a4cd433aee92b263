//! The committed `modelDescription.xml` is the piston pump's, derived for the Q-type ports
//! (`q_type::description`); `BLESS=1 cargo test -p piston-pump-q --test description` rewrites it.

#[path = "../../common/variant_checks.rs"]
mod variant_checks;

#[test]
fn model_description_is_derived_from_the_models() {
    variant_checks::committed_description_is_derived(
        env!("CARGO_MANIFEST_DIR"),
        &q_type::description::Variant {
            base_identifier: "PistonPump",
            identifier: "PistonPumpQ",
            base_path: "fmus/piston-pump/modelDescription.xml",
            crate_dir: "piston-pump-q",
            ports: piston_pump_q::PORTS,
            port_descriptions: &[" (the delivery line)"],
        },
    );
}
