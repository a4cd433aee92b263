//! Prints the static characteristic of the pure model: `cargo run --release --example characteristic [h_c_mm]`.

use pc_flow_control_valve::model::Variables;
use pc_flow_control_valve::model::equations::InputValues;
use pc_flow_control_valve::model::geometry::Geometry;
use pc_flow_control_valve::model::scenario::{LPM, P_ATM, h_c_for_reference_flow};
use pc_flow_control_valve::model::steady::{Branch, steady_state};
use pc_flow_control_valve::model::valve::cavitation_index;

fn main() {
    let p = Variables::start_values().params;
    let g = Geometry::new(&p).unwrap();
    for q_ref in [2.7, 5.0, 10.0, 15.0] {
        let h_c = h_c_for_reference_flow(&p, q_ref * LPM).unwrap();
        println!("\nreference {q_ref} L/min: h_c = {:.6} mm", h_c * 1e3);
        println!(
            "{:>8} {:>10} {:>10} {:>10} {:>8} {:>8} {:>8} {:>6}",
            "dp MPa", "q_d L/min", "x mm", "dp_c MPa", "r_m", "sig1", "sig2", "mode"
        );
        for k in 0..=28 {
            let dp = 0.5e6 * k as f64;
            let u = InputValues {
                p_u: P_ATM + dp,
                p_d: P_ATM,
                h_c,
            };
            let s = steady_state(&g, &p.model, &u, Branch::Centre).unwrap();
            let [p_m, p_c, _] = s.eval.p;
            let r_m = if u.p_u - p_c < 1e3 {
                0.5
            } else {
                (p_m - p_c) / (u.p_u - p_c)
            };
            println!(
                "{:>8.2} {:>10.4} {:>10.5} {:>10.4} {:>8.4} {:>8.3} {:>8.3} {:>6}",
                dp * 1e-6,
                s.eval.q_d / LPM,
                s.y[0] * 1e3,
                (p_c - P_ATM) * 1e-6,
                r_m,
                cavitation_index(u.p_u, p_m, g.p_vap),
                cavitation_index(p_m, p_c, g.p_vap),
                s.mode.contact.code()
            );
        }
    }
}
