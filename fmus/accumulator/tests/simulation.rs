//! The node through [`Simulation`]: the linearly implicit Co-Simulation step against the
//! closed-form solution of the linear node, Model Exchange (an explicit integrator over the
//! ME operations) against Co-Simulation, output derivatives and state bytes.

#[path = "../../common/sim_checks.rs"]
mod sim_checks;

use accumulator::model::{Node, vr};
use hybrid_model::{HybridModel, Simulation};
use sim_checks::{Ramp, co_simulated, initialized, model_exchange_with, model_exchanged, states};

type Sim = Simulation<Node, 1>;

const P_ATM: f64 = 101_325.0;

/// Compliance of the line alone with the defaults, m^3/Pa.
fn c_line(sim: &Sim) -> f64 {
    let p = sim.model().params();
    p.line.V / p.fluid.beta
}

#[test]
fn linearised_outflow_follows_the_exponential() {
    // Below precharge the node is linear: C dp/dt = q_in - g (p - p_atm) when the master gives
    // q_out1 = g (p_k - p_atm) and dq_dp = g at each step start. Exactly
    // p(t) = p_eq + (p_0 - p_eq) exp(-g t / C), time constant 0.23 ms.
    let (g, q_in, h) = (2e-10, 1e-4, 5e-5);
    let mut sim: Sim = initialized(&[], &[]);
    let p0 = sim.get_real(vr::p).unwrap();
    let c = c_line(&sim);
    let p_eq = P_ATM + q_in / g;
    let mut worst: f64 = 0.0;
    for k in 1..=40 {
        let p = sim.get_real(vr::p).unwrap();
        sim.set_real(vr::q_in, q_in).unwrap();
        sim.set_real(vr::q_out1, g * (p - P_ATM)).unwrap();
        sim.set_real(vr::dq_dp, g).unwrap();
        sim.do_step(h).unwrap();
        let exact = p_eq + (p0 - p_eq) * (-g * k as f64 * h / c).exp();
        worst = worst.max((sim.get_real(vr::p).unwrap() - exact).abs() / (p_eq - p0));
    }
    println!("largest pressure error over the approach: {worst:.2e} of the rise");
    assert!(worst < 1e-5, "{worst}");
}

#[test]
fn model_exchange_coupled_outflow_follows_the_exponential() {
    // The importer couples the outflow q_out1 = g (p - p_atm) at every point (no
    // linearisation term in Model Exchange): the same exponential approach.
    let (g, q_in) = (2e-10, 1e-4);
    let mut sim: Sim = initialized(&[], &[]);
    let p0 = sim.get_real(vr::p).unwrap();
    let c = c_line(&sim);
    let p_eq = P_ATM + q_in / g;
    let tau = c / g;
    let couple = |sim: &mut Sim, _t: f64| {
        let p = sim.get_real(vr::p).unwrap();
        sim.set_real(vr::q_in, q_in).unwrap();
        sim.set_real(vr::q_out1, g * (p - P_ATM)).unwrap();
        // Ignored by Model Exchange.
        sim.set_real(vr::dq_dp, g).unwrap();
    };
    let mut worst: f64 = 0.0;
    for k in 1..=20 {
        model_exchange_with(&mut sim, &couple, tau / 100.0, 10);
        let exact = p_eq + (p0 - p_eq) * (-(k as f64) / 10.0).exp();
        worst = worst.max((sim.get_real(vr::p).unwrap() - exact).abs() / (p_eq - p0));
    }
    println!("ME, explicit midpoint at tau / 100: largest pressure error {worst:.2e} of the rise");
    assert!(worst < 1e-4, "{worst}");
}

#[test]
fn held_inputs_with_dq_dp_relinearise_every_step() {
    // q_out1 and dq_dp held (not set again) over several steps: each step linearises at its
    // own start pressure, p_(k+1) = p_k + q_net / g (1 - exp(-g h / C)) below precharge.
    let (g, q_in, q_out, h) = (2e-10, 1e-4, 0.98e-4, 1e-4);
    let mut sim: Sim = initialized(&[], &[]);
    sim.set_real(vr::q_in, q_in).unwrap();
    sim.set_real(vr::q_out1, q_out).unwrap();
    sim.set_real(vr::dq_dp, g).unwrap();
    let c = c_line(&sim);
    let mut p = sim.get_real(vr::p).unwrap();
    for _ in 0..10 {
        sim.do_step(h).unwrap();
        p += (q_in - q_out) / g * (1.0 - (-g * h / c).exp());
        let got = sim.get_real(vr::p).unwrap();
        assert!((got - p).abs() < 1e-5 * (q_in - q_out) / g, "{got} vs {p}");
    }
}

/// Net inflow falling from 2e-4 to 1e-4 m^3/s over 0.4 s: the node fills through the precharge.
const RAMPS: [Ramp; 3] = [
    Ramp::new(vr::q_in, 3e-4, 0.0),
    Ramp::new(vr::q_out1, 1e-4, 2.5e-4),
    Ramp::new(vr::q_out2, 0.0, 0.0),
];

#[test]
fn model_exchange_matches_co_simulation() {
    let mut cs: Sim = co_simulated(&RAMPS, 1e-2, 40);
    let (mut me, events): (Sim, _) = model_exchanged(&RAMPS, 1e-5, 40_000);
    assert_eq!(events, 1, "the gas starts taking liquid once");
    assert!(me.model().mode() && cs.model().mode());
    let (a, b) = (states(&cs), states(&me));
    let (p_cs, p_me) = (cs.get_real(vr::p).unwrap(), me.get_real(vr::p).unwrap());
    println!(
        "ME (explicit midpoint, 10 us) vs CS: S {:.2e} m3, vol_in {:.2e} m3 apart (of {:.3e} \
         m3 taken in), p relative {:.2e}",
        (a[0] - b[0]).abs(),
        (a[1] - b[1]).abs(),
        a[1],
        (p_cs / p_me - 1.0).abs()
    );
    let vol = a[1];
    assert!(
        (a[0] - b[0]).abs() < 1e-9 * vol,
        "S: CS {} vs ME {}",
        a[0],
        b[0]
    );
    assert!((a[1] - b[1]).abs() < 1e-9 * vol);
    assert!((p_cs / p_me - 1.0).abs() < 1e-8);
    // The exact stored volume: int (q_in - q_out1) dt over 0.4 s.
    let stored = 0.4 * (2e-4 - 0.5 * 2.5e-4 * 0.4);
    assert!((cs.get_real(vr::vol_stored).unwrap() / stored - 1.0).abs() < 1e-12);
}

#[test]
fn output_derivative_of_the_pressure() {
    let mut sim: Sim = co_simulated(&RAMPS, 1e-2, 30);
    let u = [
        sim.get_real(vr::q_in).unwrap(),
        sim.get_real(vr::q_out1).unwrap(),
        sim.get_real(vr::q_out2).unwrap(),
    ];
    let expected = sim.model().pressure_rate(sim.states()[0], &u);
    let got = sim.output_derivative(vr::p, 1).unwrap();
    assert!((got / expected - 1.0).abs() < 1e-5, "{got} vs {expected}");
}

#[test]
fn state_bytes_continue_exactly() {
    let mut sim: Sim = co_simulated(&RAMPS, 1e-2, 3);
    sim.set_real(vr::dq_dp, 1e-11).unwrap();
    sim_checks::state_bytes_continue_exactly(&mut sim, 1e-2);
}
