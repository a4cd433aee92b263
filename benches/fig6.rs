//! Benchmark of the integrators on the paper's Fig. 6 scenario and on holding a steady state.
//! Prints figures; asserts nothing. Run with `cargo bench --bench fig6`.

use std::time::Instant;

use pc_flow_control_valve::model::equations::InputValues;
use pc_flow_control_valve::model::scenario::{FIG6_P_LOW, FIG6_Q0, P_ATM, Trace, run_fig6};
use pc_flow_control_valve::model::steady::Branch;
use pc_flow_control_valve::model::{Parameters, Valve, Variables};

struct Run {
    trace: Trace,
    seconds: f64,
    stats: stiff_ode::Stats,
}

/// Best wall time of `reps` runs (the machine is noisy; the minimum is the least disturbed).
fn run(p: &Parameters, h_c: f64, comm: f64, reps: usize) -> Run {
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..reps {
        let t0 = Instant::now();
        let (trace, valve) = run_fig6(p, h_c, comm).expect("Fig. 6 runs");
        best = best.min(t0.elapsed().as_secs_f64());
        last = Some((trace, valve.stats()));
    }
    let (trace, stats) = last.unwrap();
    Run {
        trace,
        seconds: best,
        stats,
    }
}

fn main() {
    let start = Variables::start_values();
    let p = start.params;
    let h_c = start.inputs.h_c;
    println!(
        "Fig. 6 scenario: inlet 2 -> 14 MPa at 0 ms, back at 15 ms, 30 ms, delta 30 um, 15 L/min"
    );
    for comm in [1e-4, 1e-3] {
        let mut reference = p;
        reference.solver.rtol = 1e-10;
        let r = run(&reference, h_c, comm, 1);
        let mut rk4 = p;
        rk4.solver.method = 2;
        rk4.solver.h_fixed = 1e-6;
        let k = run(&rk4, h_c, comm, 3);
        let a = run(&p, h_c, comm, 20);
        println!(
            "\ncommunication step {} ms, errors against Radau rtol 1e-10 at the communication points",
            comm * 1e3
        );
        println!(
            "{:<22} {:>12} {:>12} {:>10} {:>10} {:>8} {:>10}",
            "method", "max err q_d", "% of 15 L/m", "steps", "rhs", "jac", "time ms"
        );
        for (name, x) in [
            ("reference rtol 1e-10", &r),
            ("RK4 h = 1 us", &k),
            ("Radau rtol 1e-6", &a),
        ] {
            let err = x.trace.max_q_d_difference(&r.trace);
            println!(
                "{:<22} {:>12.3e} {:>12.5} {:>10} {:>10} {:>8} {:>10.3}",
                name,
                err,
                err / FIG6_Q0 * 100.0,
                x.stats.steps,
                x.stats.rhs_evals,
                x.stats.jac_evals,
                x.seconds * 1e3
            );
        }
        println!(
            "speed ratio RK4 / Radau (wall time, this run): {:.1}x; rhs evaluations ratio: {:.1}x",
            k.seconds / a.seconds,
            k.stats.rhs_evals as f64 / a.stats.rhs_evals as f64
        );
    }

    // Holding a steady state: 1 h simulated in 10 ms communication steps.
    let mut v = Valve::new(p).unwrap();
    v.initialize(
        0.0,
        InputValues {
            p_u: FIG6_P_LOW,
            p_d: P_ATM,
            h_c,
        },
        true,
        Branch::Centre,
    )
    .unwrap();
    let steps = 360_000;
    let t0 = Instant::now();
    for _ in 0..steps {
        v.advance(1e-2).unwrap();
    }
    let secs = t0.elapsed().as_secs_f64();
    let s = v.stats();
    println!(
        "\nsteady hold, 1 h in 10 ms steps: {} rhs evaluations ({:.2} per step), {} quiescent steps, {:.2} us per step, q_d drift {:.2e} relative",
        s.rhs_evals,
        s.rhs_evals as f64 / steps as f64,
        s.quiescent,
        secs / steps as f64 * 1e6,
        (v.outputs().q_d - FIG6_Q0).abs() / FIG6_Q0
    );
}
