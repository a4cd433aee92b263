//! The Q-type pump against the pump itself: with zero impedance it is the pump at `p = c`, bit
//! for bit; into a line's impedance its delivery pressure satisfies `p = c + Zc q` at every
//! communication point, with the pump's own flow at that pressure.

use hybrid_model::Simulation;
use piston_pump::model::{Pump, vr};
use piston_pump_q::{PORTS, PistonPumpQ};

#[test]
fn with_zero_impedance_it_is_the_pump() {
    let mut q_type = Simulation::<PistonPumpQ, 1>::new();
    q_type.set_real(PORTS[0].c, 10e6).unwrap();
    q_type.initialize().unwrap();
    let mut plain = Simulation::<Pump, 1>::new();
    plain.set_real(vr::p, 10e6).unwrap();
    plain.initialize().unwrap();
    for _ in 0..20 {
        q_type.do_step(1e-3).unwrap();
        plain.do_step(1e-3).unwrap();
        for v in [vr::q, vr::vol, vr::theta] {
            assert_eq!(q_type.get_real(v).unwrap(), plain.get_real(v).unwrap());
        }
    }
}

#[test]
fn into_a_line_the_port_relation_holds() {
    let zc = 1.2e10;
    let mut sim = Simulation::<PistonPumpQ, 1>::new();
    sim.set_real(PORTS[0].c, 5e6).unwrap();
    sim.set_real(PORTS[0].zc, zc).unwrap();
    sim.initialize().unwrap();
    let mut seen_flow = false;
    for k in 0..40 {
        // A wave variable that moves, as a line's would.
        sim.set_real(PORTS[0].c, 5e6 + 1e6 * (k as f64 * 0.3).sin())
            .unwrap();
        sim.do_step(2.5e-4).unwrap();
        let c = sim.get_real(PORTS[0].c).unwrap();
        let p = sim.get_real(vr::p).unwrap();
        let q = sim.get_real(vr::q).unwrap();
        assert_eq!(sim.get_real(PORTS[0].q_line).unwrap(), q);
        assert!((p - c - zc * q).abs() < 1e-5 * c, "p {p}, c {c}, q {q}");
        // The pump's own balance at that pressure.
        let (disp, leak, relief) = (
            sim.get_real(vr::q_disp).unwrap(),
            sim.get_real(vr::q_leak).unwrap(),
            sim.get_real(vr::q_relief).unwrap(),
        );
        assert!((q - (disp - leak - relief)).abs() < 1e-12, "{q}");
        seen_flow |= q > 1e-4;
    }
    assert!(seen_flow);
}
