//! Prints the Fig. 6 transient of the pure model at fine resolution:
//! `cargo run --release --example fig6_trace [comm_step_us]`.

use pc_flow_control_valve::model::Variables;
use pc_flow_control_valve::model::scenario::{LPM, run_fig6};

fn main() {
    let comm = std::env::args().nth(1).map_or(5.0, |s| s.parse().unwrap()) * 1e-6;
    let start = Variables::start_values();
    let (trace, _) = run_fig6(&start.params, start.inputs.h_c, comm).unwrap();
    println!(
        "{:>9} {:>10} {:>9} {:>10} {:>10} {:>10}",
        "t ms", "q_d L/min", "x mm", "p_c MPa", "p_p MPa", "p_m MPa"
    );
    let every = ((1e-4 / comm).round() as usize).max(1);
    for (k, (t, o)) in trace.t.iter().zip(&trace.out).enumerate() {
        if k % every == 0 || (*t < 1e-3) || (*t > 15e-3 && *t < 16e-3) {
            println!(
                "{:>9.4} {:>10.4} {:>9.5} {:>10.4} {:>10.4} {:>10.4}",
                t * 1e3,
                o.q_d / LPM,
                o.x * 1e3,
                o.p_c * 1e-6,
                o.p_p * 1e-6,
                o.p_m * 1e-6
            );
        }
    }
}
