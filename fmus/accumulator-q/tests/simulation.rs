//! The Q-type node: each port's flow is `(p - c) / Zc` at the node's own pressure; fed through
//! one line impedance from a steady wave, the node fills towards it, and its stored volume is
//! the net volume the ports delivered.

use accumulator::model::vr;
use accumulator_q::{AccumulatorQ, port_vr};
use hybrid_model::Simulation;

#[test]
fn the_node_fills_through_its_ports() {
    let zc = 1.2e10;
    let mut sim = Simulation::<AccumulatorQ, 1>::new();
    let p0 = 2e6;
    sim.set_real(vr::init_p, p0).unwrap();
    for (c, z) in [
        (port_vr::PUMP_C, port_vr::PUMP_ZC),
        (port_vr::VALVE_C, port_vr::VALVE_ZC),
        (port_vr::BYPASS_C, port_vr::BYPASS_ZC),
    ] {
        sim.set_real(c, p0).unwrap();
        sim.set_real(z, zc).unwrap();
    }
    sim.initialize().unwrap();
    // At rest with every wave at the node pressure: no flow.
    assert_eq!(sim.get_real(port_vr::PUMP_Q).unwrap(), 0.0);
    // A higher wave from the pump's line: the node takes (c - p) / Zc from it.
    let c_pump = 6e6;
    sim.set_real(port_vr::PUMP_C, c_pump).unwrap();
    let h = 1e-3;
    let mut delivered = 0.0;
    let mut last_p = p0;
    for _ in 0..200 {
        let q_line = sim.get_real(port_vr::PUMP_Q).unwrap();
        let p = sim.get_real(vr::p).unwrap();
        assert!((q_line - (p - c_pump) / zc).abs() < 1e-12 * c_pump / zc);
        assert_eq!(sim.get_real(vr::q_in).unwrap(), -q_line);
        sim.do_step(h).unwrap();
        let p_new = sim.get_real(vr::p).unwrap();
        assert!(p_new >= last_p && p_new < c_pump, "{p_new}");
        last_p = p_new;
        delivered = sim.get_real(vr::vol_in).unwrap() - sim.get_real(vr::vol_out).unwrap();
    }
    let stored = sim.get_real(vr::vol_stored).unwrap();
    assert!(delivered > 0.0);
    assert!(
        (stored / delivered - 1.0).abs() < 1e-6,
        "{stored} vs {delivered}"
    );
    // The other ports saw the rising node pressure as outflows into their lines.
    assert!(sim.get_real(port_vr::VALVE_Q).unwrap() > 0.0);
}

#[test]
fn a_port_without_a_line_takes_no_flow() {
    let mut sim = Simulation::<AccumulatorQ, 1>::new();
    sim.set_real(vr::init_p, 2e6).unwrap();
    sim.set_real(port_vr::VALVE_ZC, 0.0).unwrap();
    sim.initialize().unwrap();
    assert_eq!(sim.get_real(port_vr::VALVE_Q).unwrap(), 0.0);
    // The other ports, at the start impedance and atmosphere, drain the node.
    assert!(sim.get_real(port_vr::PUMP_Q).unwrap() > 0.0);
    sim.set_real(port_vr::BYPASS_ZC, -1.0).unwrap_err();
}
