//! The table source through [`Simulation`]: Model Exchange reports every breakpoint as the
//! next time event, and output derivatives give the segment's slope.

use hybrid_model::{HybridModel, Simulation};
use table_source::model::{TableSource, vr};

type Sim = Simulation<TableSource, 0>;

fn initialized(points: &[(f64, f64)]) -> Sim {
    let mut sim = Sim::new();
    sim.set_integer(vr::n, points.len() as i32).unwrap();
    for (i, &(t, y)) in points.iter().enumerate() {
        sim.set_real(vr::t_1 + i as u32, t).unwrap();
        sim.set_real(vr::y_1 + i as u32, y).unwrap();
    }
    sim.initialize().unwrap();
    sim
}

#[test]
fn model_exchange_stops_at_every_breakpoint() {
    let points = [(0.5, 0.0), (1.5, 2.0), (4.0, 2.0)];
    let mut sim = initialized(&points);
    let mut events = Vec::new();
    let mut t = 0.0;
    loop {
        let update = sim.event_update().unwrap();
        match update.next_time_event {
            Some(te) => {
                assert!(te > t);
                events.push(te);
                t = te;
                sim.set_time(t).unwrap();
            }
            None => break,
        }
    }
    assert_eq!(events, vec![0.5, 1.5, 4.0]);
    assert_eq!(sim.get_real(vr::y).unwrap(), 2.0);
}

#[test]
fn the_output_derivative_is_the_segment_slope() {
    let mut sim = initialized(&[(0.0, 1.0), (2.0, 5.0), (3.0, 5.0)]);
    sim.do_step(0.5).unwrap();
    let slope = sim.output_derivative(vr::y, 1).unwrap();
    assert!((slope - 2.0).abs() < 1e-6, "{slope}");
    assert_eq!(sim.get_real(vr::y).unwrap(), 2.0);
    sim.do_step(2.0).unwrap();
    assert_eq!(sim.output_derivative(vr::y, 1).unwrap(), 0.0);
    assert!(<TableSource as HybridModel<0>>::new().table().is_none());
}
