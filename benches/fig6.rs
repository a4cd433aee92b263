//! Benchmark of the integrators on the paper's Fig. 6 scenario and on holding a steady state.
//! Prints figures; asserts nothing. Run with `cargo bench --bench fig6`.
//!
//! Wall times on a shared machine are noisy, so RK4 and Radau are measured in interleaved rounds
//! (each round: one RK4 run, then `RADAU_PER_ROUND` Radau runs), and the minimum of each is the
//! figure quoted (the least disturbed run; the median is printed alongside). If valgrind is
//! installed, the instructions executed inside one `run_fig6` call of each method are counted
//! with callgrind as well (exact and noise-free; `FIG6_CALLGRIND=0` skips them).

use std::time::Instant;

#[path = "common/callgrind.rs"]
mod callgrind;

use pc_flow_control_valve::model::scenario::{FIG6_Q0, Trace, run_fig6, valve_at_2_mpa};
use pc_flow_control_valve::model::{Parameters, Variables};

/// Interleaved rounds per communication step.
const ROUNDS: usize = 40;
/// Radau runs per round (a Radau run is ~50x shorter than an RK4 run).
const RADAU_PER_ROUND: usize = 10;

struct Run {
    trace: Trace,
    stats: stiff_ode::Stats,
    times: Vec<f64>,
}

impl Run {
    fn min(&self) -> f64 {
        self.times.iter().copied().fold(f64::INFINITY, f64::min)
    }
    fn median(&self) -> f64 {
        let mut t = self.times.clone();
        t.sort_by(f64::total_cmp);
        t[t.len() / 2]
    }
}

fn once(p: &Parameters, h_c: f64, comm: f64, into: &mut Option<Run>) {
    let t0 = Instant::now();
    let (trace, valve) = run_fig6(p, h_c, comm).expect("Fig. 6 runs");
    let dt = t0.elapsed().as_secs_f64();
    match into {
        Some(r) => r.times.push(dt),
        None => {
            *into = Some(Run {
                trace,
                stats: valve.stats(),
                times: vec![dt],
            })
        }
    }
}

/// Looser Radau tolerances tried for the comparison at equal accuracy (the default is 1e-6).
const LOOSER_RTOLS: [f64; 5] = [2e-6, 3e-6, 4e-6, 5e-6, 1e-5];

/// The parameters of each method: reference (Radau rtol 1e-10), RK4 at 1 us, Radau at its
/// default rtol (1e-6), and `radau@<rtol>`: Radau at another relative tolerance.
fn method_params(name: &str) -> (Parameters, f64) {
    let start = Variables::start_values();
    let mut p = start.params;
    match name {
        "reference" => p.solver.rtol = 1e-10,
        "rk4" => {
            p.solver.method = 2;
            p.solver.h_fixed = 1e-6;
        }
        "radau" => {}
        other => match other.strip_prefix("radau@").map(str::parse) {
            Some(Ok(rtol)) => p.solver.rtol = rtol,
            _ => panic!("unknown method {other}"),
        },
    }
    (p, start.inputs.h_c)
}

/// Instructions executed inside `run_fig6` for one run of `method`, by callgrind on this
/// binary (`--one`), or `None` if valgrind is not usable.
fn instructions(method: &str, comm: f64) -> Option<u64> {
    callgrind::instructions("*run_fig6*", &["--one", method, &comm.to_string()])
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--one") {
        // one run for the instruction count
        let (p, h_c) = method_params(&args[i + 1]);
        let comm: f64 = args[i + 2].parse().expect("communication step");
        run_fig6(&p, h_c, comm).expect("Fig. 6 runs");
        return;
    }
    let use_callgrind = callgrind::usable("FIG6_CALLGRIND");
    println!(
        "Fig. 6 scenario: inlet 2 -> 14 MPa at 0 ms, back at 15 ms, 30 ms, delta 30 um, 15 L/min"
    );
    println!(
        "wall times: min (and median) over {ROUNDS} interleaved rounds of 1 RK4 and \
         {RADAU_PER_ROUND} Radau runs"
    );
    for comm in [1e-4, 1e-3] {
        let (pr, h_c) = method_params("reference");
        let (pk, _) = method_params("rk4");
        let (pa, _) = method_params("radau");
        let r = one_run(&pr, h_c, comm);
        let rk4_err = one_run(&pk, h_c, comm).trace.max_q_d_difference(&r.trace);
        let equal = loosest_within(&r, rk4_err, h_c, comm);
        let pe = equal.map(|rtol| {
            let (mut p, _) = method_params("radau");
            p.solver.rtol = rtol;
            p
        });
        let (mut k, mut a, mut e) = (None, None, None);
        for _ in 0..ROUNDS {
            once(&pk, h_c, comm, &mut k);
            for _ in 0..RADAU_PER_ROUND {
                once(&pa, h_c, comm, &mut a);
                if let Some(pe) = &pe {
                    once(pe, h_c, comm, &mut e);
                }
            }
        }
        let (k, a) = (k.unwrap(), a.unwrap());
        println!(
            "\ncommunication step {} ms, errors against Radau rtol 1e-10 at the communication points",
            comm * 1e3
        );
        println!(
            "{:<22} {:>12} {:>12} {:>8} {:>8} {:>6} {:>9} {:>9}",
            "method", "max err q_d", "% of 15 L/m", "steps", "rhs", "jac", "min ms", "median"
        );
        let equal_name = equal.map(|rtol| format!("Radau rtol {rtol:e}"));
        let mut rows = vec![
            ("reference rtol 1e-10", &r),
            ("RK4 h = 1 us", &k),
            ("Radau rtol 1e-6", &a),
        ];
        if let (Some(name), Some(e)) = (&equal_name, &e) {
            rows.push((name.as_str(), e));
        }
        for (name, x) in rows {
            let err = x.trace.max_q_d_difference(&r.trace);
            println!(
                "{:<22} {:>12.3e} {:>12.5} {:>8} {:>8} {:>6} {:>9.3} {:>9.3}",
                name,
                err,
                err / FIG6_Q0 * 100.0,
                x.stats.steps,
                x.stats.rhs_evals,
                x.stats.jac_evals,
                x.min() * 1e3,
                x.median() * 1e3
            );
        }
        println!(
            "speed ratio RK4 / Radau (wall time, this run): {:.1}x (medians: {:.1}x); rhs \
             evaluations ratio: {:.1}x",
            k.min() / a.min(),
            k.median() / a.median(),
            k.stats.rhs_evals as f64 / a.stats.rhs_evals as f64
        );
        let rk4_instructions = use_callgrind.then(|| instructions("rk4", comm)).flatten();
        if use_callgrind {
            match (rk4_instructions, instructions("radau", comm)) {
                (Some(ik), Some(ia)) => println!(
                    "instructions in run_fig6 (callgrind): RK4 {ik}, Radau {ia}, ratio {:.1}x",
                    ik as f64 / ia as f64
                ),
                _ => println!("instructions: callgrind did not run"),
            }
        }
        match (equal, e) {
            (Some(rtol), Some(e)) => {
                at_equal_accuracy(rtol, &e, &k, rk4_err, comm, rk4_instructions);
            }
            _ => println!(
                "at equal accuracy: no Radau tolerance of {LOOSER_RTOLS:?} keeps the q_d error \
                 within RK4's"
            ),
        }
    }

    // Holding a steady state: 1 h simulated in 10 ms communication steps.
    let (p, h_c) = method_params("radau");
    let (mut v, _) = valve_at_2_mpa(p, h_c).unwrap();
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

/// One run of `p` (for its trace and counters).
fn one_run(p: &Parameters, h_c: f64, comm: f64) -> Run {
    let mut run = None;
    once(p, h_c, comm, &mut run);
    run.expect("one run")
}

/// The loosest of [`LOOSER_RTOLS`] whose largest q_d error against `reference` is at most
/// `rk4_err`.
fn loosest_within(reference: &Run, rk4_err: f64, h_c: f64, comm: f64) -> Option<f64> {
    LOOSER_RTOLS.into_iter().rev().find(|&rtol| {
        let (mut p, _) = method_params("radau");
        p.solver.rtol = rtol;
        one_run(&p, h_c, comm)
            .trace
            .max_q_d_difference(&reference.trace)
            <= rk4_err
    })
}

/// The comparison at equal accuracy: Radau at `rtol` (run `e`, timed in the same rounds as
/// `rk4`), its wall-time ratio to RK4 and, if counted, its instruction ratio.
fn at_equal_accuracy(
    rtol: f64,
    e: &Run,
    rk4: &Run,
    rk4_err: f64,
    comm: f64,
    rk4_instr: Option<u64>,
) {
    let instr = rk4_instr
        .zip(instructions(&format!("radau@{rtol}"), comm))
        .map_or("not counted".to_string(), |(ik, ia)| {
            format!("{:.1}x", ik as f64 / ia as f64)
        });
    println!(
        "at equal accuracy: Radau rtol {rtol:e} (the loosest of {LOOSER_RTOLS:?} with max err \
         q_d <= RK4's {rk4_err:.3e}), RK4 / Radau wall time {:.1}x (medians: {:.1}x), \
         instructions {instr}",
        rk4.min() / e.min(),
        rk4.median() / e.median(),
    );
}
