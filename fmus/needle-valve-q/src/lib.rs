//! NeedleValveQ: the rig's bypass needle valve (`fmus/needle-valve`) with Q-type ports for
//! transmission-line coupling: it takes the wave variable and impedance of the line at its
//! inlet and outlet and gives back the pressures and the flows. The physics is the needle
//! valve's own, through [`q_type::QType`]; `modelDescription.xml` is derived from the needle
//! valve's ([`PORTS`], `tests/description.rs`).

#![warn(missing_docs)]
#![forbid(unsafe_code)]

use needle_valve::model::{NeedleValve, vr};
use q_type::Port;

#[macro_use]
#[path = "../../common/q_variant.rs"]
mod q_variant;

/// The ports: the inlet (the valve's flow `q` comes from the line there) and the outlet (it
/// goes into the line there); both start as pressure sources at atmosphere.
pub const PORTS: &[Port] = &[
    Port::pressure_source(0, "inlet", vr::p_u, vr::q, -1.0),
    Port::pressure_source(1, "outlet", vr::p_d, vr::q, 1.0),
];

q_variant! {
    /// The needle valve with Q-type ports.
    pub type NeedleValveQ = NeedleValve, 0;
    /// The variant: the needle valve with [`PORTS`].
    inputs: [PORTS[0].c, PORTS[0].zc, PORTS[1].c, PORTS[1].zc, vr::opening];
}
