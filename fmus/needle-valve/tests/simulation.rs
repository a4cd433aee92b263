//! The needle valve through [`Simulation`]: Co-Simulation steps against a fine quadrature of
//! the orifice law, Model Exchange (an explicit integrator over the ME operations) against
//! Co-Simulation, output derivatives, and state bytes.

#[path = "../../common/sim_checks.rs"]
mod sim_checks;

use hybrid_model::Simulation;
use needle_valve::model::{Inputs, NeedleValve, vr};
use sim_checks::{Ramp, co_simulated, model_exchanged, states};

type Sim = Simulation<NeedleValve, 0>;

/// Inlet pressure rising from 0.5 to 2.5 MPa gauge over 0.1 s while the needle opens from 0.1
/// to 0.3, against atmosphere: the flow is a square root in time, not a polynomial.
const RAMPS: [Ramp; 3] = [
    Ramp::new(vr::p_u, 0.6e6, 2e7),
    Ramp::new(vr::p_d, 1e5, 0.0),
    Ramp::new(vr::opening, 0.1, 2.0),
];

fn inputs_at(t_s: f64) -> Inputs {
    Inputs {
        p_u: RAMPS[0].at(t_s),
        p_d: RAMPS[1].at(t_s),
        opening: RAMPS[2].at(t_s),
    }
}

#[test]
fn co_simulation_volume_is_the_integral_of_the_flow() {
    let mut sim: Sim = co_simulated(&RAMPS, 0.01, 10);
    let vol = states(&sim)[0];
    // Composite midpoint rule on a fine grid (error about 1e-11 relative here).
    let n = 100_000;
    let d = 0.1 / n as f64;
    let fine: f64 = (0..n)
        .map(|i| sim.model().flow(&inputs_at((i as f64 + 0.5) * d)) * d)
        .sum();
    assert!((vol / fine - 1.0).abs() < 1e-9, "{vol} vs {fine}");
    assert!((sim.time() - 0.1).abs() < 1e-15);
    assert!((sim.get_real(vr::opening).unwrap() - 0.3).abs() < 1e-12);
    assert_eq!(sim.get_real(vr::vol).unwrap(), vol);
}

#[test]
fn model_exchange_matches_co_simulation() {
    let cs: Sim = co_simulated(&RAMPS, 0.01, 10);
    let (mut me, events): (Sim, _) = model_exchanged(&RAMPS, 1e-4, 1000);
    assert_eq!(events, 0);
    let (a, b) = (states(&cs)[0], states(&me)[0]);
    assert!((a / b - 1.0).abs() < 1e-7, "CS {a} vs ME {b}");
    // The derivative the importer integrates is the flow output.
    assert_eq!(
        me.get_real(vr::der_vol).unwrap(),
        me.get_real(vr::q).unwrap()
    );
}

#[test]
fn output_derivative_of_the_flow_along_the_ramps() {
    let mut sim: Sim = co_simulated(&RAMPS, 0.01, 3);
    let rates = [RAMPS[0].rate, RAMPS[1].rate, RAMPS[2].rate];
    let expected = sim.model().flow_rate_of_change(&inputs_at(0.03), rates);
    let got = sim.output_derivative(vr::q, 1).unwrap();
    assert!((got / expected - 1.0).abs() < 1e-6, "{got} vs {expected}");
    // vol grows at q.
    let dvol = sim.output_derivative(vr::vol, 1).unwrap();
    let q = sim.get_real(vr::q).unwrap();
    assert!((dvol / q - 1.0).abs() < 1e-9, "{dvol} vs {q}");
}

#[test]
fn state_bytes_continue_exactly() {
    let mut sim: Sim = co_simulated(&RAMPS, 0.01, 2);
    sim_checks::state_bytes_continue_exactly(&mut sim, 0.01);
}
