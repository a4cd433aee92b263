//! Cost and agreement of the valve's output derivatives (`fmi2GetRealOutputDerivatives`,
//! order 1): the analytic chain rule over `output_jacobian` against the central difference
//! along the states' and inputs' derivatives, at a moving and at a resting spool. Prints
//! figures; asserts nothing. Run with `cargo bench --bench output_derivatives`.
//!
//! Wall times: the minimum over rounds of one call per continuous Real output. If valgrind is
//! installed, the instructions of one such pass are counted with callgrind as well (exact and
//! noise-free; `OUTPUT_DERIVATIVES_CALLGRIND=0` skips them).

use std::hint::black_box;
use std::time::Instant;

#[path = "common/callgrind.rs"]
mod callgrind;

use hybrid_model::{Causality, HybridModel, VarType, Variability};
use hydraulics::units::P_ATM;
use pc_flow_control_valve::ValveFmu;
use pc_flow_control_valve::model::equations::N_STATES;
use pc_flow_control_valve::model::valve::ValveModel;

/// Rounds of the wall-time measurement.
const ROUNDS: usize = 2000;

/// The operating points of `tests/fmu_abi.rs` (output derivatives): the flow falling back
/// after an inlet-pressure jump with the inputs ramped, and the spool on its left stop.
fn point(name: &str) -> ValveFmu {
    let vr = |n: &str| {
        <ValveModel as HybridModel<N_STATES>>::DESCRIPTION
            .variables
            .iter()
            .find(|v| v.name == n)
            .unwrap_or_else(|| panic!("no variable {n}"))
            .vr
    };
    let (p_u, rates, jump, t) = match name {
        "moving" => (
            2e6,
            [("p_u", 2e8), ("p_d", -3e7), ("h_c", 0.05)],
            Some(14e6),
            5e-4,
        ),
        "resting" => (
            0.3e6,
            [("p_u", 1e8), ("p_d", -1e7), ("h_c", 0.01)],
            None,
            1e-3,
        ),
        other => panic!("unknown point {other}"),
    };
    let mut sim = ValveFmu::new();
    sim.set_real(vr("p_u"), p_u + P_ATM).unwrap();
    sim.set_real(vr("solver.rtol"), 1e-10).unwrap();
    sim.initialize().unwrap();
    if let Some(p) = jump {
        sim.set_real(vr("p_u"), p + P_ATM).unwrap();
    }
    for (n, r) in rates {
        sim.set_input_rate(vr(n), 1, r).unwrap();
    }
    sim.do_step(t).unwrap();
    sim
}

/// The continuous Real outputs.
fn outputs() -> Vec<(u32, &'static str)> {
    <ValveModel as HybridModel<N_STATES>>::DESCRIPTION
        .variables
        .iter()
        .filter(|v| {
            v.ty == VarType::Real
                && v.causality == Causality::Output
                && v.variability == Variability::Continuous
        })
        .map(|v| (v.vr, v.name))
        .collect()
}

/// One analytic output derivative of each output.
#[inline(never)]
fn analytic_pass(sim: &mut ValveFmu, vrs: &[(u32, &str)], out: &mut [f64]) {
    for (o, &(vr, _)) in out.iter_mut().zip(vrs) {
        *o = sim.output_derivative(black_box(vr), 1).unwrap();
    }
}

/// One central-difference output derivative of each output.
#[inline(never)]
fn difference_pass(sim: &mut ValveFmu, vrs: &[(u32, &str)], out: &mut [f64]) {
    for (o, &(vr, _)) in out.iter_mut().zip(vrs) {
        *o = sim.output_derivative_by_difference(black_box(vr)).unwrap();
    }
}

/// Instructions of one pass of `method` at `point`, by callgrind on this binary (`--one`), or
/// `None` if valgrind is not usable.
fn instructions(method: &str, point: &str) -> Option<u64> {
    callgrind::instructions(&format!("*{method}_pass*"), &["--one", method, point])
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let vrs = outputs();
    let mut a = vec![0.0; vrs.len()];
    let mut d = vec![0.0; vrs.len()];
    if let Some(i) = args.iter().position(|a| a == "--one") {
        let mut sim = point(&args[i + 2]);
        match args[i + 1].as_str() {
            "analytic" => analytic_pass(&mut sim, &vrs, &mut a),
            _ => difference_pass(&mut sim, &vrs, &mut d),
        }
        return;
    }
    let use_callgrind = callgrind::usable("OUTPUT_DERIVATIVES_CALLGRIND");
    let n = vrs.len();
    println!("valve, {n} continuous Real outputs, one output derivative each per pass");
    for name in ["moving", "resting"] {
        let mut sim = point(name);
        analytic_pass(&mut sim, &vrs, &mut a);
        difference_pass(&mut sim, &vrs, &mut d);
        // Agreement: relative to the larger magnitude, over outputs whose derivative is not
        // at rounding level.
        let scale = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let mut rel: Vec<(f64, &str)> = a
            .iter()
            .zip(&d)
            .zip(&vrs)
            .filter(|((x, _), _)| x.abs() > 1e-12 * scale)
            .map(|((x, y), v)| ((x - y).abs() / x.abs().max(y.abs()), v.1))
            .collect();
        rel.sort_by(|p, q| p.0.total_cmp(&q.0));
        let (worst, which) = rel.last().copied().unwrap_or((0.0, "-"));
        println!(
            "{name}: analytic vs central difference: median {:.1e}, worst {worst:.1e} (d{which}/dt) \
             relative over {} outputs",
            rel.get(rel.len() / 2).map_or(0.0, |r| r.0),
            rel.len()
        );
        let (mut ta, mut td) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..ROUNDS {
            let t0 = Instant::now();
            analytic_pass(&mut sim, &vrs, &mut a);
            ta = ta.min(t0.elapsed().as_secs_f64());
            let t0 = Instant::now();
            difference_pass(&mut sim, &vrs, &mut d);
            td = td.min(t0.elapsed().as_secs_f64());
        }
        println!(
            "{name}: ns per call (min over {ROUNDS} rounds): analytic {:.0}, central difference {:.0}",
            ta / n as f64 * 1e9,
            td / n as f64 * 1e9
        );
        // The time scale |dy/dt| / |d2y/dt2| of each output, the second derivative from the
        // analytic first derivative over a 20 ns step: where it is shorter than a communication
        // step, a second-order term of an extrapolation exceeds the first-order one.
        let h = 2e-8;
        let mut next = sim.clone();
        next.do_step(h).unwrap();
        let mut a1 = vec![0.0; n];
        analytic_pass(&mut next, &vrs, &mut a1);
        let mut tau: Vec<(f64, &str)> = (0..n)
            .filter(|&i| a[i].abs() > 1e-12 * scale)
            .map(|i| (a[i].abs() * h / (a1[i] - a[i]).abs(), vrs[i].1))
            .collect();
        tau.sort_by(|p, q| p.0.total_cmp(&q.0));
        let of = |name: &str| tau.iter().find(|t| t.1 == name).map_or(f64::NAN, |t| t.0);
        println!(
            "{name}: |dy/dt| / |d2y/dt2|: shortest {:.2e} s (d{}/dt), median {:.2e} s; q_u {:.2e} s, \
             q_d {:.2e} s, x {:.2e} s",
            tau[0].0,
            tau[0].1,
            tau[tau.len() / 2].0,
            of("q_u"),
            of("q_d"),
            of("x")
        );
        if use_callgrind {
            match (
                instructions("analytic", name),
                instructions("difference", name),
            ) {
                (Some(ia), Some(id)) => println!(
                    "{name}: instructions per call (callgrind): analytic {}, central difference {}",
                    ia / n as u64,
                    id / n as u64
                ),
                _ => println!("{name}: instructions: callgrind did not run"),
            }
        }
    }
}
