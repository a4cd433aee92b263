//! The committed `modelDescription.xml` is the needle valve's, derived for the Q-type ports
//! (`q_type::description`); `BLESS=1 cargo test -p needle-valve-q --test description` rewrites
//! it.

#[macro_use]
#[path = "../../common/variant_checks.rs"]
mod variant_checks;

variant_description_test!(
    "NeedleValve",
    "fmus/needle-valve/modelDescription.xml",
    needle_valve_q::PORTS,
    [" (the line from the rig's node)", " (the tank line)"]
);
