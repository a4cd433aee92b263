//! The Q-type valve against the valve itself: with zero impedances it is the valve at `p = c`,
//! bit for bit, through a pressure pulse; behind a line's impedance its inlet pressure
//! satisfies `p = c + Zc q` at every communication point while it regulates.

use hybrid_model::Simulation;
use pc_flow_control_valve::model::equations::N_STATES;
use pc_flow_control_valve::model::valve::ValveModel;
use pc_flow_control_valve::model::variables::vr;
use pc_valve_q::{PCFlowControlValveQ, PORTS};

const ATM: f64 = 101_325.0;

#[test]
fn with_zero_impedance_it_is_the_valve() {
    let mut q_type = Simulation::<PCFlowControlValveQ, N_STATES>::new();
    q_type.set_real(PORTS[0].c, 2e6 + ATM).unwrap();
    q_type.initialize().unwrap();
    let mut plain = Simulation::<ValveModel, N_STATES>::new();
    plain.set_real(vr::p_u, 2e6 + ATM).unwrap();
    plain.initialize().unwrap();
    q_type.set_real(PORTS[0].c, 14e6 + ATM).unwrap();
    plain.set_real(vr::p_u, 14e6 + ATM).unwrap();
    for _ in 0..20 {
        q_type.do_step(1e-4).unwrap();
        plain.do_step(1e-4).unwrap();
        for v in [vr::q_d, vr::q_u, vr::x, vr::p_m, vr::vol_u] {
            assert_eq!(q_type.get_real(v).unwrap(), plain.get_real(v).unwrap());
        }
    }
}

#[test]
fn behind_a_line_the_inlet_relation_holds() {
    let zc = 1.2e10;
    let mut sim = Simulation::<PCFlowControlValveQ, N_STATES>::new();
    sim.set_real(PORTS[0].c, 8e6).unwrap();
    sim.set_real(PORTS[0].zc, zc).unwrap();
    sim.initialize().unwrap();
    let q0 = sim.get_real(vr::q_u).unwrap();
    // In the steady state at the start the valve holds its reference flow (about 15 L/min).
    assert!((q0 * 60_000.0 - 15.0).abs() < 1.0, "{}", q0 * 60_000.0);
    for k in 0..30 {
        let c = 8e6 + 4e6 * ((k as f64) * 0.2).sin();
        sim.set_real(PORTS[0].c, c).unwrap();
        sim.do_step(5e-4).unwrap();
        let p_u = sim.get_real(vr::p_u).unwrap();
        let q_u = sim.get_real(vr::q_u).unwrap();
        assert_eq!(sim.get_real(PORTS[0].q_line).unwrap(), -q_u);
        assert!(
            (p_u - (c - zc * q_u)).abs() < 1e-5 * c,
            "p_u {p_u}, c {c}, q_u {q_u}"
        );
        assert_eq!(sim.get_real(vr::p_d).unwrap(), ATM);
    }
}
