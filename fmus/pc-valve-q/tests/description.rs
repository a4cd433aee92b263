//! The committed `modelDescription.xml` is the flow control valve's, derived for the Q-type ports
//! (`q_type::description`); `BLESS=1 cargo test -p pc-valve-q --test description` rewrites it.

#[macro_use]
#[path = "../../common/variant_checks.rs"]
mod variant_checks;

variant_description_test!(
    "PCFlowControlValve",
    "modelDescription.xml",
    pc_valve_q::PORTS,
    [" (the line from the rig's node)", " (the tank line)"]
);
