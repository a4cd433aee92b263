//! PistonPumpQ: the rig's piston pump (`fmus/piston-pump`) with a Q-type outlet port for
//! transmission-line coupling: it takes the wave variable and impedance of the delivery line
//! and gives back the delivery pressure and flow. The physics is the pump's own, through
//! [`q_type::QType`]; `modelDescription.xml` is derived from the pump's ([`PORTS`],
//! `tests/description.rs`).

#![warn(missing_docs)]
#![forbid(unsafe_code)]

use piston_pump::model::{Pump, vr};
use q_type::Port;

#[macro_use]
#[path = "../../common/q_variant.rs"]
mod q_variant;

/// The port: the outlet, where the pump delivers its flow `q` into the line; it starts as a
/// pressure source at atmosphere.
pub const PORTS: &[Port] = &[Port::pressure_source(0, "outlet", vr::p, vr::q, 1.0)];

q_variant! {
    /// The pump with a Q-type outlet.
    pub type PistonPumpQ = Pump, 1;
    /// The variant: the pump with [`PORTS`].
    inputs: [PORTS[0].c, PORTS[0].zc, vr::n];
}
