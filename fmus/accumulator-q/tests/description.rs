//! The committed `modelDescription.xml` is the accumulator node's, derived for the Q-type ports
//! (`q_type::description`); `BLESS=1 cargo test -p accumulator-q --test description` rewrites it.

#[macro_use]
#[path = "../../common/variant_checks.rs"]
mod variant_checks;

variant_description_test!(
    "Accumulator",
    "fmus/accumulator/modelDescription.xml",
    accumulator_q::PORTS,
    [
        " (the line from the pump)",
        " (the line to the test valve)",
        " (the line to the bypass needle valve)"
    ]
);
