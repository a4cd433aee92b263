//! Slow rise of the inlet pressure through the point where the spool leaves its left stop:
//! `cargo run --release --example stop_chatter [F_c_N] [comm_step_s]`.
use pc_flow_control_valve::model::equations::InputValues;
use pc_flow_control_valve::model::scenario::P_ATM;
use pc_flow_control_valve::model::steady::Branch;
use pc_flow_control_valve::model::{Valve, Variables};

fn main() {
    let mut args = std::env::args().skip(1);
    let f_c: f64 = args.next().map_or(0.9, |s| s.parse().unwrap());
    let comm: f64 = args.next().map_or(0.01, |s| s.parse().unwrap());
    let h_c: f64 = args
        .next()
        .map_or(Variables::start_values().inputs.h_c, |s| s.parse().unwrap());
    let uncompensated = args.next().is_some_and(|s| s == "nocomp");
    let start = Variables::start_values();
    let mut p = start.params;
    p.pc.F_c = f_c;
    if uncompensated {
        p.pc.D0 = p.pc.d1;
    }
    let mut v = Valve::new(p).unwrap();
    v.initialize(
        0.0,
        InputValues {
            p_u: P_ATM,
            p_d: P_ATM,
            h_c,
        },
        true,
        Branch::Rising,
    )
    .unwrap();
    let rate = 14e6 / 40.0;
    v.set_input_rate(0, 1, rate).unwrap();
    let n = (80.0 / comm) as usize;
    for k in 0..n {
        if k == n / 2 {
            v.set_input_rate(0, 1, -rate).unwrap();
        }
        let before = v.stats();
        match v.advance(comm) {
            Ok(()) => {
                let s = v.stats();
                let (_, nsw) = v.last_switches();
                if s.events - before.events > 2 {
                    println!(
                        "t {:.4} dp {:.4} MPa: {} events, {} steps, switches {nsw}, contact {}",
                        v.time(),
                        (v.inputs().p_u - P_ATM) * 1e-6,
                        s.events - before.events,
                        s.steps - before.steps,
                        v.outputs().contact
                    );
                }
            }
            Err(e) => {
                println!("k {k} t {:.4}: {e}", v.time());
                let (sw, n) = v.last_switches();
                println!(
                    "  {n} switches; first: {:?}",
                    sw.take(4).collect::<Vec<_>>()
                );
                break;
            }
        }
    }
}
