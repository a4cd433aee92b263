//! Reproduces hard input jumps: `cargo run --release --example stress_drop`.
use pc_flow_control_valve::model::equations::InputValues;
use pc_flow_control_valve::model::scenario::{FIG6_P_HIGH, FIG6_P_LOW, P_ATM};
use pc_flow_control_valve::model::steady::Branch;
use pc_flow_control_valve::model::{Valve, Variables};

fn main() {
    let start = Variables::start_values();
    for (method, f_c, h_c) in [
        (1, 0.0, 0.4e-3),
        (1, 0.0, 2.58e-3),
        (1, 5.0, 0.4e-3),
        (2, 0.0, 0.4e-3),
    ] {
        let mut p = start.params;
        p.solver.method = method;
        p.pc.F_c = f_c;
        let mut v = Valve::new(p).unwrap();
        let u = InputValues {
            p_u: FIG6_P_LOW,
            p_d: P_ATM,
            h_c,
        };
        v.initialize(0.0, u, true, Branch::Centre).unwrap();
        'outer: for p_u in [FIG6_P_HIGH, P_ATM, FIG6_P_LOW] {
            v.set_inputs(InputValues { p_u, ..u }).unwrap();
            for _ in 0..50 {
                if let Err(e) = v.advance(2e-4) {
                    println!(
                        "method {method} F_c {f_c} h_c {h_c}: p_u {p_u}: {e} state {:?} mode {:?}",
                        v.state(),
                        v.mode()
                    );
                    break 'outer;
                }
            }
        }
        println!(
            "method {method} F_c {f_c} h_c {h_c}: done t = {} stats {:?}",
            v.time(),
            v.stats()
        );
    }
}
