//! AccumulatorQ: the rig's accumulator node (`fmus/accumulator`) as a Q-type volume with three
//! line ports for transmission-line coupling: from the wave variable and impedance of each
//! connected line end and its own pressure it gives the flow each line takes,
//! `q = (p - c) / Zc`, and integrates them. The physics is the node's own, through
//! [`q_type::QType`]; `modelDescription.xml` is derived from the node's ([`PORTS`],
//! `tests/description.rs`).

#![warn(missing_docs)]
#![forbid(unsafe_code)]

use accumulator::model::{Node, vr};
use q_type::{Port, PortKind};

#[macro_use]
#[path = "../../common/q_variant.rs"]
mod q_variant;

/// Value references of the ports' variables (`pump.*` 900.., `valve.*` 910..,
/// `bypass.*` 920..).
pub mod port_vr {
    /// `pump.c`, Pa.
    pub const PUMP_C: u32 = 900;
    /// `pump.Zc`, Pa s/m^3.
    pub const PUMP_ZC: u32 = 901;
    /// `pump.q`, m^3/s.
    pub const PUMP_Q: u32 = 902;
    /// `valve.c`, Pa.
    pub const VALVE_C: u32 = 910;
    /// `valve.Zc`, Pa s/m^3.
    pub const VALVE_ZC: u32 = 911;
    /// `valve.q`, m^3/s.
    pub const VALVE_Q: u32 = 912;
    /// `bypass.c`, Pa.
    pub const BYPASS_C: u32 = 920;
    /// `bypass.Zc`, Pa s/m^3.
    pub const BYPASS_ZC: u32 = 921;
    /// `bypass.q`, m^3/s.
    pub const BYPASS_Q: u32 = 922;
}

/// Impedance the ports start with: that of the default hose (`fmus/hydraulic-line`: 10 mm
/// bore, effective bulk modulus 0.9 GPa, water), Pa s/m^3.
pub const HOSE_ZC: f64 = 1.2e10;

const fn port(name: &'static str, q: u32, sign: f64, c: u32, zc: u32, q_line: u32) -> Port {
    Port {
        name,
        kind: PortKind::Flow { q, p: vr::p },
        sign,
        c,
        zc,
        q_line,
        c_start: 101_325.0,
        zc_start: HOSE_ZC,
    }
}

/// The ports: the line from the pump (the node's inflow `q_in`), the line to the test valve
/// (`q_out1`) and the line to the bypass (`q_out2`).
pub const PORTS: &[Port] = &[
    port(
        "pump",
        vr::q_in,
        -1.0,
        port_vr::PUMP_C,
        port_vr::PUMP_ZC,
        port_vr::PUMP_Q,
    ),
    port(
        "valve",
        vr::q_out1,
        1.0,
        port_vr::VALVE_C,
        port_vr::VALVE_ZC,
        port_vr::VALVE_Q,
    ),
    port(
        "bypass",
        vr::q_out2,
        1.0,
        port_vr::BYPASS_C,
        port_vr::BYPASS_ZC,
        port_vr::BYPASS_Q,
    ),
];

q_variant! {
    /// The node as a Q-type volume.
    pub type AccumulatorQ = Node, 1;
    /// The variant: the node with [`PORTS`] (its `dq_dp` stays an input, to be left at 0).
    inputs: [
        port_vr::PUMP_C,
        port_vr::PUMP_ZC,
        port_vr::VALVE_C,
        port_vr::VALVE_ZC,
        port_vr::BYPASS_C,
        port_vr::BYPASS_ZC,
        vr::dq_dp,
    ];
}
