//! The line alone through [`Simulation`], driven by small boundary components written here
//! (a pressure source, a flow source, a closed end, a resistive load), each solving its port
//! relation `p = c + Zc q` as a Q-type component does: a pressure step travels in `T` and
//! doubles at a closed end; a steady flow through the line is the Hagen-Poiseuille law; the
//! energy balance of a lossless line closes, and that of a lossy one closes with the dissipated
//! energy; an attenuated wave arrives through its low-pass whatever the step; bad parameters
//! and too long steps are refused with the parameter named; state bytes continue the run
//! exactly.

use std::f64::consts::PI;

use hybrid_model::{Simulation, StepError};
use hydraulic_line::model::{Line, vr};

type Sim = Simulation<Line, 0>;

const P0: f64 = 1e6;

/// What terminates one end of the line: each gives the flow into the line for the wave
/// variable `c` and impedance `z` there.
#[derive(Debug, Clone, Copy)]
enum End {
    /// A pressure source at `p`, Pa: `q = (p - c) / z`.
    Pressure(f64),
    /// A flow source delivering `q`, m^3/s.
    Flow(f64),
    /// A resistance `r` (Pa s/m^3) to the pressure `p`: `p_end - p = -r q`.
    Load { r: f64, p: f64 },
}

impl End {
    fn flow(self, c: f64, z: f64) -> f64 {
        match self {
            End::Pressure(p) => (p - c) / z,
            End::Flow(q) => q,
            End::Load { r, p } => (p - c) / (z + r),
        }
    }
}

fn line(params: &[(u32, f64)], friction: bool) -> Sim {
    let mut sim = Sim::new();
    sim.set_real(vr::init_p, P0).unwrap();
    for &(vr, x) in params {
        sim.set_real(vr, x).unwrap();
    }
    sim.set_boolean(vr::line_friction, friction).unwrap();
    sim.initialize().unwrap();
    sim
}

/// One communication point: the ends' flows and port pressures from the line's outputs (the
/// line's outputs do not depend on its inputs), set as inputs; returns `(t, p1, q1, p2, q2)`.
fn exchange(sim: &mut Sim, e1: End, e2: End) -> [f64; 5] {
    let (c1, z1) = (
        sim.get_real(vr::c1).unwrap(),
        sim.get_real(vr::Zc1).unwrap(),
    );
    let (c2, z2) = (
        sim.get_real(vr::c2).unwrap(),
        sim.get_real(vr::Zc2).unwrap(),
    );
    let (q1, q2) = (e1.flow(c1, z1), e2.flow(c2, z2));
    sim.set_real(vr::q1, q1).unwrap();
    sim.set_real(vr::q2, q2).unwrap();
    // Each end reports the pressure it solved with the wave it was given.
    sim.set_real(vr::p1_port, c1 + z1 * q1).unwrap();
    sim.set_real(vr::p2_port, c2 + z2 * q2).unwrap();
    let (p1, p2) = (sim.get_real(vr::p1).unwrap(), sim.get_real(vr::p2).unwrap());
    assert_eq!(c1, sim.get_real(vr::c1).unwrap(), "c1 depends on q1");
    [sim.time(), p1, q1, p2, q2]
}

/// Runs `steps` steps of `h_s` with the ends given by `ends(t)`; the points, one per step.
fn run(sim: &mut Sim, h_s: f64, steps: usize, ends: impl Fn(f64) -> (End, End)) -> Vec<[f64; 5]> {
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        let (e1, e2) = ends(sim.time());
        out.push(exchange(sim, e1, e2));
        sim.do_step(h_s).unwrap();
    }
    out
}

#[test]
fn derived_constants_follow_the_parameters() {
    let sim = line(&[], true);
    let p = *sim.model().params();
    let a = (p.line.beta_eff / p.fluid.rho).sqrt();
    let area = PI * p.line.d * p.line.d / 4.0;
    assert!((p.a / a - 1.0).abs() < 1e-15);
    assert!((p.T / (p.line.L / a) - 1.0).abs() < 1e-15);
    assert!((p.Zc / (p.fluid.rho * a / area) - 1.0).abs() < 1e-15);
    let r = 128.0 * p.fluid.mu * p.line.L / (PI * p.line.d.powi(4));
    assert!((p.R / r - 1.0).abs() < 1e-14);
    // The defaults: a 1 m hose of 10 mm bore with water, T just above 1 ms.
    assert!(p.T > 1e-3 && p.T < 1.1e-3, "T = {} s", p.T);
}

#[test]
fn a_pressure_step_travels_in_t_and_doubles_at_a_closed_end() {
    for (div, friction) in [(1.0, false), (4.0, false), (3.0, false), (4.0, true)] {
        let mut sim = line(&[], friction);
        let t_delay = sim.model().params().T;
        let h = t_delay / div;
        let dp = 2e6;
        let pts = run(&mut sim, h, (6.0 * div) as usize, |_| {
            (End::Pressure(P0 + dp), End::Flow(0.0))
        });
        let tol = 1e-9 * t_delay;
        for &[t, p1, q1, p2, _] in &pts {
            if t < t_delay - tol {
                // The far end has not felt the step yet.
                assert!((p2 - P0).abs() < 1e-6, "div {div}: p2 = {p2} at t = {t}");
            } else if t < 3.0 * t_delay - tol {
                // Incident wave plus its reflection: twice the step (less the friction drop of
                // the flow into the line, R/2 of its 0.1 MPa share of Zc).
                let rise = p2 - P0;
                let allowed = if friction { 1e-3 } else { 1e-12 };
                assert!(
                    (rise / (2.0 * dp) - 1.0).abs() < allowed,
                    "div {div}: p2 - p0 = {rise} at t = {t}"
                );
            }
            if t < 2.0 * t_delay - tol {
                // The source sees the line's impedance until the reflection returns.
                let z = sim.model().derived().Zc_end();
                assert!((q1 * z / dp - 1.0).abs() < 1e-12, "q1 = {q1} at t = {t}");
                assert!((p1 - P0 - dp).abs() < 1e-6);
            } else if t < 4.0 * t_delay - tol {
                // Back at the source the reflection reverses the flow.
                let z = sim.model().derived().Zc_end();
                assert!((q1 * z / dp + 1.0).abs() < 2e-3, "q1 = {q1} at t = {t}");
            }
        }
    }
}

#[test]
fn steady_flow_is_the_laminar_friction_law() {
    // A capillary whose resistance is several times its impedance, so that the waves settle
    // in a few round trips.
    let (l, d, mu) = (5.0, 1e-3, 0.05);
    let params = [
        (vr::line_L, l),
        (vr::line_d, d),
        (vr::fluid_mu, mu),
        (vr::line_beta_eff, 1e9),
    ];
    let sim = line(&params, true);
    let r = 128.0 * mu * l / (PI * d.powi(4));
    assert!(r > 4.0 * sim.model().params().Zc);
    let t_delay = sim.model().params().T;
    let (pa, pb) = (P0 + 3e6, P0);
    let q = (pa - pb) / r;
    // With and without attenuation of the waves (which leaves a steady flow alone).
    for tau in [0.0, 2.0 * t_delay] {
        let mut sim = line(&[params.as_slice(), &[(vr::line_tau, tau)]].concat(), true);
        let pts = run(&mut sim, t_delay / 2.0, 400, |_| {
            (End::Pressure(pa), End::Pressure(pb))
        });
        let [_, p1, q1, p2, q2] = *pts.last().unwrap();
        assert!(
            (q1 / q - 1.0).abs() < 1e-9,
            "tau {tau}: q1 = {q1}, Hagen-Poiseuille {q}"
        );
        assert!((q2 / q + 1.0).abs() < 1e-9, "q2 = {q2}");
        assert!((p1 - pa).abs() < 1e-3 && (p2 - pb).abs() < 1e-3);
    }
    // Without friction the same ends never settle to a finite flow: the flow grows by
    // 2 (pa - pb) / Zc each round trip.
    let mut lossless = line(&params, false);
    let pts = run(&mut lossless, t_delay / 2.0, 40, |_| {
        (End::Pressure(pa), End::Pressure(pb))
    });
    assert!(pts.last().unwrap()[2] > 5.0 * q);
}

/// Energy delivered into the line (gauge pressures), energy dissipated in its friction, both
/// summed over the steps (flows held over each step, J).
fn energy(pts: &[[f64; 5]], h: f64, r_half: f64) -> (f64, f64, f64) {
    let (mut e1, mut e2, mut diss) = (0.0, 0.0, 0.0);
    for &[_, p1, q1, p2, q2] in pts {
        e1 += h * (p1 - P0) * q1;
        e2 += h * (p2 - P0) * q2;
        diss += h * r_half * (q1 * q1 + q2 * q2);
    }
    (e1, e2, diss)
}

#[test]
fn energy_balance_closes() {
    for friction in [false, true] {
        let mut sim = line(&[(vr::fluid_mu, 0.2)], friction);
        let t_delay = sim.model().params().T;
        let zc = sim.model().params().Zc;
        let r_half = sim.model().params().R / 2.0;
        let h = t_delay / 4.0;
        // A flow pulse into end 1 (then closed), end 2 loaded with the line's own impedance:
        // the lossless line passes the pulse on without reflection.
        let pulse = 5e-4;
        let pts = run(&mut sim, h, 4000, |t| {
            let q = if t < 3.0 * h - 1e-12 { pulse } else { 0.0 };
            (End::Flow(q), End::Load { r: zc, p: P0 })
        });
        let (e_in, e_out, diss) = energy(&pts, h, r_half);
        assert!(e_in > 0.0 && e_out < 0.0);
        let balance = e_in + e_out - diss;
        assert!(
            balance.abs() < 1e-10 * e_in,
            "friction {friction}: in {e_in} J, out {e_out} J, dissipated {diss} J"
        );
        if friction {
            assert!(
                diss > 1e-3 * e_in,
                "the friction dissipates: {diss} J of {e_in} J"
            );
        } else {
            assert_eq!(diss, 0.0);
        }
    }
}

#[test]
fn an_attenuated_wave_arrives_through_its_low_pass_at_any_step() {
    for div in [1.0, 3.0, 8.0] {
        let t_delay = line(&[], false).model().params().T;
        let tau = 0.7 * t_delay;
        let mut sim = line(&[(vr::line_tau, tau)], false);
        let zc = sim.model().params().Zc;
        let dp = 1e6;
        // A pressure step into end 1, end 2 matched: the incident wave 2 dp arrives filtered,
        // and half of it is the pressure at the matched end.
        let h = t_delay / div;
        let pts = run(&mut sim, h, (5.0 * div) as usize, |_| {
            (End::Pressure(P0 + dp), End::Load { r: zc, p: P0 })
        });
        for &[t, _, _, p2, _] in &pts {
            let expected = if t < t_delay * (1.0 - 1e-9) {
                0.0
            } else {
                dp * (1.0 - (-(t - t_delay) / tau).exp())
            };
            assert!(
                (p2 - P0 - expected).abs() < 1e-9 * dp,
                "div {div}, t = {t}: {} vs {expected}",
                p2 - P0
            );
        }
    }
}

#[test]
fn attenuation_dissipates_energy() {
    let mut sim = line(&[(vr::line_tau, 5e-4)], false);
    let t_delay = sim.model().params().T;
    let zc = sim.model().params().Zc;
    let h = t_delay / 4.0;
    let pts = run(&mut sim, h, 400, |t| {
        let q = if t < 3.0 * h - 1e-12 { 5e-4 } else { 0.0 };
        (End::Flow(q), End::Load { r: zc, p: P0 })
    });
    let (e_in, e_out, _) = energy(&pts, h, 0.0);
    assert!(e_in > 0.0);
    assert!(
        e_in + e_out > 0.05 * e_in,
        "in {e_in} J, out {e_out} J: the low-pass takes energy out of the pulse"
    );
}

#[test]
fn bad_parameters_are_refused_with_their_name() {
    for (vr, value, name) in [
        (vr::line_L, 0.0, "line.L"),
        (vr::line_beta_eff, -1e9, "line.beta_eff"),
        (vr::line_d, 0.0, "line.d"),
        (vr::fluid_rho, 0.0, "fluid.rho"),
    ] {
        // (line.tau and fluid.mu below zero are refused by their declared minimum.)
        let mut sim = Sim::new();
        sim.set_real(vr, value).unwrap();
        let e = sim.initialize().unwrap_err();
        assert!(e.contains(name), "{e}");
    }
}

#[test]
fn a_step_longer_than_the_delay_is_refused_and_changes_nothing() {
    let mut sim = line(&[], true);
    let t_delay = sim.model().params().T;
    run(&mut sim, t_delay / 2.0, 3, |_| {
        (End::Pressure(P0 + 1e6), End::Flow(0.0))
    });
    let before = sim.serialize();
    match sim.do_step(1.01 * t_delay) {
        Err(StepError::Refused(m)) => assert!(m.contains("line.L") && m.contains("T ="), "{m}"),
        other => panic!("{other:?}"),
    }
    assert_eq!(sim.serialize(), before);
    sim.do_step(t_delay).unwrap();
}

#[test]
fn state_bytes_continue_exactly() {
    let mut sim = line(&[], true);
    let t_delay = sim.model().params().T;
    let h = t_delay / 3.0;
    let ends = |t: f64| {
        (
            End::Pressure(P0 + 1e6 * (1.0 + t * 1e3).sin()),
            End::Flow(1e-4),
        )
    };
    run(&mut sim, h, 7, ends);
    let bytes = sim.serialize();
    let mut copy = Sim::deserialize(&bytes).unwrap();
    assert!(sim.model().stored_samples() >= 3);
    let a = run(&mut sim, h, 20, ends);
    let b = run(&mut copy, h, 20, ends);
    assert_eq!(a, b);
    // Samples no longer inside the delay are dropped.
    assert!(
        sim.model().stored_samples() <= 5,
        "{}",
        sim.model().stored_samples()
    );
}
