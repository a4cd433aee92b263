//! The pump through [`Simulation`]: Co-Simulation against the closed-form step (the exact
//! integral of the flow law over ramped inputs), Model Exchange (an explicit integrator over
//! the ME operations) against Co-Simulation, the derivatives the importer sees, output
//! derivatives and state bytes.

#[path = "../../common/sim_checks.rs"]
mod sim_checks;

use std::f64::consts::TAU;

use hybrid_model::{HybridModel, Simulation};
use piston_pump::model::{Inputs, Parameters, Pump, closed_form_volume, vr};
use sim_checks::{Ramp, co_simulate, co_simulated, initialized, model_exchanged, states};

type Sim = Simulation<Pump, 1>;

/// The pressure rising through the relief valve's cracking pressure (22 MPa gauge) and the
/// shaft speeding up from 120 to 160 rad/s over 0.1 s: every kink of the flow law is crossed.
const RAMPS: [Ramp; 2] = [Ramp::new(vr::p, 2.0e7, 4e7), Ramp::new(vr::n, 120.0, 400.0)];

fn params(sim: &Sim) -> Parameters {
    *sim.model().params()
}

/// The closed-form steps of `h_s` from angle 0: final angle (rad) and volume (m^3).
fn closed_form(p: &Parameters, h_s: f64, steps: usize) -> (f64, f64) {
    let (mut theta, mut vol) = (0.0_f64, 0.0);
    let (dp_dt, dn_dt) = (RAMPS[0].rate, RAMPS[1].rate);
    for k in 0..steps {
        let t = k as f64 * h_s;
        let u = Inputs {
            p: RAMPS[0].at(t),
            n: RAMPS[1].at(t),
        };
        vol += closed_form_volume(p, theta, &u, dp_dt, dn_dt, h_s);
        theta = (theta + h_s * (u.n + 0.5 * dn_dt * h_s)).rem_euclid(TAU);
    }
    (theta, vol)
}

#[test]
fn co_simulation_matches_the_closed_form_step() {
    for (h, steps) in [(1e-4, 1000), (2e-3, 50), (2e-2, 5)] {
        let sim: Sim = co_simulated(&RAMPS, h, steps);
        let (theta, vol) = closed_form(&params(&sim), h, steps);
        let x = states(&sim);
        let rel = (x[1] / vol - 1.0).abs();
        println!(
            "h = {h} s: vol {:.12e} m3 (closed form {vol:.12e}), relative difference {rel:.2e}; \
             theta difference {:.2e} rad; {} integrator steps",
            x[1],
            (x[0] - theta).abs(),
            sim.stats().steps
        );
        assert!(rel < 1e-9, "h = {h}: {} vs {vol}", x[1]);
        assert!((x[0] - theta).abs() < 1e-11, "h = {h}: {} vs {theta}", x[0]);
        assert!((0.0..TAU).contains(&x[0]));
    }
}

#[test]
fn the_relief_valve_opens_on_the_ramp() {
    let mut sim: Sim = initialized(&[], &RAMPS);
    assert!(!sim.model().pump_mode().relief_open);
    co_simulate(&mut sim, &RAMPS, 1e-3, 100);
    assert!(sim.model().pump_mode().relief_open);
    let p = params(&sim);
    let q_relief = sim.get_real(vr::q_relief).unwrap();
    let gauge = sim.get_real(vr::p).unwrap() - p.p_case;
    assert!((q_relief / (p.relief.k * (gauge - p.relief.dp_crack)) - 1.0).abs() < 1e-12);
}

#[test]
fn model_exchange_matches_co_simulation() {
    let cs: Sim = co_simulated(&RAMPS, 1e-3, 50);
    let (me, events): (Sim, _) = model_exchanged(&RAMPS, 1e-6, 50_000);
    let (a, b) = (states(&cs), states(&me));
    let rel = (b[1] / a[1] - 1.0).abs();
    println!(
        "ME (explicit midpoint, 1 us) vs CS: vol relative difference {rel:.2e}, theta {:.2e} \
         rad, {events} event updates",
        (a[0] - b[0]).abs()
    );
    // 0.05 s at 120 to 140 rad/s: about one revolution, six piston kinks, one wrap.
    assert!((6..=10).contains(&events), "{events}");
    assert!(rel < 1e-7, "CS {} vs ME {}", a[1], b[1]);
    assert!((a[0] - b[0]).abs() < 1e-8, "CS {} vs ME {}", a[0], b[0]);
    assert_eq!(me.model().pump_mode(), cs.model().pump_mode());
}

#[test]
fn derivatives_are_the_speed_and_the_flow() {
    let mut sim: Sim = co_simulated(&RAMPS, 1e-3, 7);
    let n = sim.get_real(vr::n).unwrap();
    assert_eq!(sim.get_real(vr::der_theta).unwrap(), n);
    assert_eq!(
        sim.get_real(vr::der_vol).unwrap(),
        sim.get_real(vr::q).unwrap()
    );
    let mut dx = [0.0; 2];
    sim.derivatives(&mut dx);
    assert_eq!(dx[1], sim.get_real(vr::q).unwrap());
}

#[test]
fn output_derivative_of_the_flow_along_the_ramps() {
    let mut sim: Sim = co_simulated(&RAMPS, 1e-3, 7);
    let u = Inputs {
        p: sim.get_real(vr::p).unwrap(),
        n: sim.get_real(vr::n).unwrap(),
    };
    let theta = sim.states()[0];
    let expected = sim
        .model()
        .flow_rate_of_change(theta, &u, RAMPS[0].rate, RAMPS[1].rate);
    let got = sim.output_derivative(vr::q, 1).unwrap();
    assert!((got / expected - 1.0).abs() < 1e-5, "{got} vs {expected}");
}

#[test]
fn the_angle_wraps_by_one_revolution() {
    let mut sim: Sim = initialized(&[], &RAMPS[1..]);
    let n = RAMPS[1].value;
    // Held speed, 1.3 revolutions in one step.
    sim.do_step(1.3 * TAU / n).unwrap();
    let theta = sim.states()[0];
    assert!((theta - 0.3 * TAU).abs() < 1e-9, "{theta}");
    // Two strokes of each piston begin or end per revolution, and the wrap is no mode switch.
    let switches = sim.last_switches().count();
    assert!((7..=9).contains(&switches), "{switches}");
    assert_eq!(<Pump as HybridModel<1>>::DESCRIPTION.event_indicators, 5);
}

#[test]
fn state_bytes_continue_exactly() {
    let mut sim: Sim = co_simulated(&RAMPS, 1e-3, 3);
    sim_checks::state_bytes_continue_exactly(&mut sim, 1e-3);
}
