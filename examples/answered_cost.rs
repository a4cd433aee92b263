//! Instructions per communication point answered from the pending Radau step (set the inputs,
//! advance, read the outputs), for callgrind: after the Fig. 6 run at rtol 4e-6 in 0.1 ms
//! steps, 1 000 points 0.1 us apart, all inside one step.
//!
//! ```text
//! cargo build --release --example answered_cost
//! valgrind --tool=callgrind --toggle-collect='*answered_points*' \
//!     target/release/examples/answered_cost
//! ```
//!
//! The count callgrind prints, divided by [`POINTS`], is the cost of one point; the example
//! prints how many points were answered without stepping (all of them, or the figure is not
//! that of an answered point).

use pc_flow_control_valve::model::Variables;
use pc_flow_control_valve::model::scenario::run_fig6;
use pc_flow_control_valve::model::valve::Valve;

/// Communication points measured.
const POINTS: usize = 1000;
/// Their spacing, s.
const SPACING_S: f64 = 1e-7;

/// What an importer does at each point: set the inputs, advance, read the outputs. Returns
/// the sum of `q_d` (m^3/s) so that nothing is optimised away.
#[inline(never)]
fn answered_points(valve: &mut Valve) -> f64 {
    let u = valve.inputs();
    let mut sum = 0.0;
    for _ in 0..POINTS {
        valve.set_inputs(u).expect("inputs as held");
        valve.advance(SPACING_S).expect("a point inside the step");
        sum += valve.outputs().q_d;
    }
    sum
}

fn main() {
    let start = Variables::start_values();
    let mut p = start.params;
    p.solver.rtol = 4e-6;
    let (_, mut valve) = run_fig6(&p, start.inputs.h_c, 1e-4).expect("Fig. 6 runs");
    let before = valve.stats();
    let sum = answered_points(&mut valve);
    let after = valve.stats();
    println!(
        "{POINTS} points: {} answered from the pending step, {} steps, {} quiescent (sum of q_d {sum:e} m^3/s)",
        after.interpolated - before.interpolated,
        after.steps - before.steps,
        after.quiescent - before.quiescent,
    );
}
