//! The Q-type needle valve against the needle valve itself: with zero impedances it is the
//! needle valve at `p = c`; with line impedances its pressures and flows satisfy each port's
//! relation `p = c + Zc q` and the needle valve's own orifice law at those pressures.

use hybrid_model::{HybridModel, Simulation};
use needle_valve::model::{Inputs, NeedleValve, vr};
use needle_valve_q::{NeedleValveQ, PORTS};

type Sim = Simulation<NeedleValveQ, 0>;

fn q_type(c_in: f64, zc_in: f64, c_out: f64, zc_out: f64, opening: f64) -> Sim {
    let mut sim = Sim::new();
    for (vr, x) in [
        (PORTS[0].c, c_in),
        (PORTS[0].zc, zc_in),
        (PORTS[1].c, c_out),
        (PORTS[1].zc, zc_out),
        (vr::opening, opening),
    ] {
        sim.set_real(vr, x).unwrap();
    }
    sim.initialize().unwrap();
    sim
}

#[test]
fn with_zero_impedance_it_is_the_needle_valve() {
    let mut sim = q_type(3e6, 0.0, 101_325.0, 0.0, 0.3);
    let plain = <NeedleValve as HybridModel<0>>::new();
    let q = plain.flow(&Inputs {
        p_u: 3e6,
        p_d: 101_325.0,
        opening: 0.3,
    });
    assert_eq!(sim.get_real(vr::q).unwrap(), q);
    assert_eq!(sim.get_real(vr::p_u).unwrap(), 3e6);
    assert_eq!(sim.get_real(PORTS[0].q_line).unwrap(), -q);
    assert_eq!(sim.get_real(PORTS[1].q_line).unwrap(), q);
}

#[test]
fn the_ports_satisfy_the_line_relation_and_the_orifice_law() {
    // Impedances of a 10 mm hose (1.2e10 Pa s/m3) at the inlet, a thinner one at the outlet;
    // an open needle, so that the impedance takes a large share of the drop.
    for (zc_in, zc_out, opening) in [(1.2e10, 3e10, 1.0), (1.2e10, 0.0, 0.05), (5e11, 5e11, 0.5)] {
        let (c_in, c_out) = (8e6, 2e5);
        let mut sim = q_type(c_in, zc_in, c_out, zc_out, opening);
        let p_u = sim.get_real(vr::p_u).unwrap();
        let p_d = sim.get_real(vr::p_d).unwrap();
        let q = sim.get_real(vr::q).unwrap();
        let q_in = sim.get_real(PORTS[0].q_line).unwrap();
        let q_out = sim.get_real(PORTS[1].q_line).unwrap();
        assert!(q > 0.0 && p_u < c_in && p_d >= c_out);
        assert_eq!(q_in, -q);
        assert_eq!(q_out, q);
        assert!((p_u - (c_in + zc_in * q_in)).abs() < 1e-6 * c_in, "{p_u}");
        assert!(
            (p_d - (c_out + zc_out * q_out)).abs() < 1e-6 * c_in,
            "{p_d}"
        );
        let plain = <NeedleValve as HybridModel<0>>::new();
        let law = plain.flow(&Inputs { p_u, p_d, opening });
        assert!((q / law - 1.0).abs() < 1e-12, "{q} vs {law}");
        // The volume passed over a step is the flow times the step (held waves).
        sim.do_step(1e-3).unwrap();
        let vol = sim.get_real(vr::vol).unwrap();
        assert!((vol / (q * 1e-3) - 1.0).abs() < 1e-12, "{vol}");
    }
}
