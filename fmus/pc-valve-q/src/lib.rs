//! PCFlowControlValveQ: the pressure-compensated flow control valve (the repository's main
//! FMU) with Q-type ports for transmission-line coupling: it takes the wave variable and
//! impedance of the line at its inlet and outlet and gives back the pressures and flows. The
//! physics is the valve's own (Eq. 1-14 of `docs/MODEL.md`), through [`q_type::QType`];
//! `modelDescription.xml` is derived from the valve's ([`PORTS`], `tests/description.rs`).

#![warn(missing_docs)]
#![forbid(unsafe_code)]

use hybrid_model::model::MAX_QUAD;
use hybrid_model::{At, HybridModel};
use pc_flow_control_valve::model::equations::N_STATES;
use pc_flow_control_valve::model::valve::ValveModel;
use pc_flow_control_valve::model::variables::vr;
use q_type::{MAX_PORTS, Port};

#[macro_use]
#[path = "../../common/q_variant.rs"]
mod q_variant;

/// The ports: the inlet (the valve takes `q_u` from the line there) and the outlet (it
/// delivers `q_d` into the line there); both start as pressure sources at atmosphere.
pub const PORTS: &[Port] = &[
    Port::pressure_source(0, "inlet", vr::p_u, vr::q_u, -1.0),
    Port::pressure_source(1, "outlet", vr::p_d, vr::q_d, 1.0),
];

q_variant! {
    /// The valve with Q-type ports.
    pub type PCFlowControlValveQ = ValveModel, N_STATES;
    /// The variant: the valve with [`PORTS`].
    inputs: [PORTS[0].c, PORTS[0].zc, PORTS[1].c, PORTS[1].zc, vr::h_c];

    /// The port flows are the valve's first two quadrature integrands (`vol_u`, `vol_d`: `q_u`
    /// and `q_d`), one evaluation of Eq. 1-14 instead of every output.
    fn port_flows(inner: &ValveModel, at: &At<'_, N_STATES>, q: &mut [f64; MAX_PORTS]) {
        let mut dy = [0.0; N_STATES];
        let mut dq = [0.0; MAX_QUAD];
        inner.derivatives(at, &mut dy, &mut dq[..ValveModel::N_QUAD]);
        q[0] = dq[0];
        q[1] = dq[1];
    }
}
