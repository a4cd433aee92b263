//! The committed `modelDescription.xml` is the piston pump's, derived for the Q-type ports
//! (`q_type::description`); `BLESS=1 cargo test -p piston-pump-q --test description` rewrites it.

#[macro_use]
#[path = "../../common/variant_checks.rs"]
mod variant_checks;

variant_description_test!(
    "PistonPump",
    "fmus/piston-pump/modelDescription.xml",
    piston_pump_q::PORTS,
    [" (the delivery line)"]
);
