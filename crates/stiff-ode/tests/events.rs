//! Event location, stick/stop handling, Zeno guard and quadrature consistency.
mod common;
use common::*;
use stiff_ode::{
    EventAction, Integrator, MAX_QUAD, OdeSystem, Radau5, Rk4, Settings, SolverError, StepReport,
};

fn check_wall<I: Integrator<2>>(mut s: I, label: &str, tol_t: f64) {
    let mut sys = Wall::new();
    let mut y = [0.0, 0.0];
    let mut q = [0.0; MAX_QUAD];
    let rep = s.integrate(&mut sys, 0.0, &mut y, &mut q, 3.0).unwrap();
    let st = *s.stats();
    println!("{label}: {:?} {st:?} y {y:?}", sys.log);
    assert_eq!(
        rep.events, 2,
        "{label}: impact and release only (no chatter)"
    );
    assert_eq!(sys.log.len(), 2);
    let (t1, r1) = sys.log[0];
    let (t2, r2) = sys.log[1];
    assert!(r1 && !r2, "{label}: rest after impact, free after release");
    let (e1, e2) = (Wall::t_impact(), Wall::t_release());
    println!(
        "{label}: impact err {:e}, release err {:e}",
        t1 - e1,
        t2 - e2
    );
    assert!((t1 - e1).abs() < tol_t, "{label}: impact {t1} vs {e1}");
    assert!((t2 - e2).abs() < tol_t, "{label}: release {t2} vs {e2}");
    // quadrature of v must equal the displacement (handlers do not move x)
    assert!(
        (q[0] - y[0]).abs() < 1e-8,
        "{label}: int v dt = {} vs x = {}",
        q[0],
        y[0]
    );
    assert!(y[0] < XW);
}

#[test]
fn radau_wall_events_located_to_1e10() {
    let s = Radau5::<2>::new(Settings {
        rtol: 1e-11,
        ..Settings::default()
    });
    check_wall(s, "radau", 1e-10);
}

#[test]
fn radau_wall_events_cheap_at_default_tolerance() {
    let mut s = Radau5::<2>::new(Settings::default());
    let mut sys = Wall::new();
    let mut y = [0.0, 0.0];
    let mut q = [0.0; MAX_QUAD];
    s.integrate(&mut sys, 0.0, &mut y, &mut q, 3.0).unwrap();
    println!("{:?} {:?}", sys.log, s.stats());
    assert_eq!(sys.log.len(), 2);
    assert!((sys.log[0].0 - Wall::t_impact()).abs() < 1e-5);
    assert!(
        (sys.log[1].0 - Wall::t_release()).abs() < 1e-9,
        "rest phase is exact"
    );
    assert!(s.stats().accepted < 150, "{:?}", s.stats());
}

#[test]
fn rk4_wall_events_located_to_1e10() {
    check_wall(Rk4::<2>::new(2e-4, Settings::default()), "rk4", 1e-10);
}

#[test]
fn events_across_many_small_calls() {
    // an FMU-like driver with 1 ms communication steps gives the same events
    let mut s = Radau5::<2>::new(Settings {
        rtol: 1e-10,
        ..Settings::default()
    });
    let mut sys = Wall::new();
    let mut y = [0.0, 0.0];
    let mut q = [0.0; MAX_QUAD];
    for k in 0..3000 {
        let (a, b) = (k as f64 * 1e-3, (k + 1) as f64 * 1e-3);
        s.integrate(&mut sys, a, &mut y, &mut q, b).unwrap();
    }
    println!("{:?} {:?}", sys.log, s.stats());
    assert_eq!(sys.log.len(), 2);
    assert!((sys.log[0].0 - Wall::t_impact()).abs() < 1e-9);
    assert!((sys.log[1].0 - Wall::t_release()).abs() < 1e-9);
}

#[test]
fn bouncing_ball_bounces_located_exactly() {
    // free fall is a quadratic, which the collocation polynomial reproduces,
    // so bounce times follow the analytic geometric series
    let mut s = Radau5::<2>::new(Settings::default());
    let mut sys = Ball {
        e: 0.5,
        log: Vec::new(),
    };
    let mut y = [1.0, 0.0];
    let mut q = [0.0; MAX_QUAD];
    s.integrate(&mut sys, 0.0, &mut y, &mut q, 1.3545).unwrap();
    let g = 9.81f64;
    let mut t_exact = (2.0 / g).sqrt();
    let mut v = g * t_exact;
    println!("{} bounces, {:?}", sys.log.len(), s.stats());
    assert!(sys.log.len() >= 12, "{}", sys.log.len());
    for (k, t) in sys.log.iter().enumerate() {
        assert!((t - t_exact).abs() < 1e-10, "bounce {k}: {t} vs {t_exact}");
        v *= 0.5;
        t_exact += 2.0 * v / g;
    }
    // O(1) steps per event
    assert!(
        s.stats().steps <= 3 * sys.log.len() as u64 + 10,
        "{:?}",
        s.stats()
    );
    // the Zeno point is at 3 sqrt(2/g) = 1.3546: crossing it is an error that
    // leaves the state and the warm state alone (y13 = state at 1.3545)
    let y13 = y;
    let mut before = Vec::new();
    s.save_warm(&mut before);
    let r = s.integrate(&mut sys, 1.3545, &mut y, &mut q, 1.5);
    println!("{r:?}");
    assert!(
        matches!(
            r,
            Err(SolverError::ZenoEvents { .. } | SolverError::TooManyEvents { .. })
        ),
        "{r:?}"
    );
    assert_eq!(y, y13);
    let mut after = Vec::new();
    s.save_warm(&mut after);
    assert_eq!(before, after);
}

#[test]
fn chattering_relay_is_an_error_and_leaves_state() {
    for which in 0..2 {
        let mut sys = Relay { up: true };
        let mut y = [0.5];
        let mut q = [0.0; MAX_QUAD];
        let mut before = Vec::new();
        let mut after = Vec::new();
        let r = if which == 0 {
            let mut s = Radau5::<1>::new(Settings::default());
            s.integrate(&mut sys, 0.0, &mut y, &mut q, 0.1).unwrap();
            s.save_warm(&mut before);
            let r = s.integrate(&mut sys, 0.1, &mut y, &mut q, 2.0);
            s.save_warm(&mut after);
            r
        } else {
            let mut s = Rk4::<1>::new(0.01, Settings::default());
            s.integrate(&mut sys, 0.0, &mut y, &mut q, 0.1).unwrap();
            s.integrate(&mut sys, 0.1, &mut y, &mut q, 2.0)
        };
        println!("{r:?}");
        assert!(
            matches!(
                r,
                Err(SolverError::ZenoEvents { .. } | SolverError::TooManyEvents { .. })
            ),
            "{r:?}"
        );
        assert!(
            (y[0] - 0.4).abs() < 1e-12,
            "state must be left at t0: {y:?}"
        );
        assert_eq!(before, after, "warm state must be left at t0");
    }
}

/// Stops at the first event: checks `EventAction::Stop` and the report.
struct StopAt(f64);
impl OdeSystem<1> for StopAt {
    fn rhs(&mut self, _t: f64, _y: &[f64; 1], f: &mut [f64; 1]) {
        f[0] = 1.0;
    }
    fn scale(&self) -> [f64; 1] {
        [1.0]
    }
    fn n_events(&self) -> usize {
        2
    }
    fn events(&mut self, _t: f64, y: &[f64; 1], g: &mut [f64]) {
        g[0] = 10.0; // never fires
        g[1] = y[0] - self.0;
    }
    fn handle_event(&mut self, _t: f64, _y: &mut [f64; 1], which: usize) -> EventAction {
        assert_eq!(which, 1);
        EventAction::Stop
    }
}

/// `s` from 0 towards 1 with the stop at 0.3: it returns at the event. The state, the
/// quadratures and the report.
fn integrate_to_the_stop<I: Integrator<1>>(s: &mut I) -> ([f64; 1], [f64; MAX_QUAD], StepReport) {
    let mut y = [0.0];
    let mut q = [0.0; MAX_QUAD];
    let rep = s
        .integrate(&mut StopAt(0.3), 0.0, &mut y, &mut q, 1.0)
        .unwrap();
    assert_eq!(rep.stopped_by_event, Some(1));
    assert!((rep.t - 0.3).abs() < 1e-12, "{}", rep.t);
    (y, q, rep)
}

#[test]
fn stop_action_returns_at_event() {
    let mut s = Radau5::<1>::new(Settings::default());
    let (mut y, mut q, rep) = integrate_to_the_stop(&mut s);
    assert!((y[0] - 0.3).abs() < 1e-12);
    // continuing from there does not re-fire the same root
    let rep = s
        .integrate(&mut StopAt(0.3), rep.t, &mut y, &mut q, 1.0)
        .unwrap();
    assert_eq!(rep.stopped_by_event, None);
    assert_eq!(rep.events, 0);
    assert!((y[0] - 1.0).abs() < 1e-12);
    // RK4 at a fixed step that does not land on 0.3 locates the stop too
    integrate_to_the_stop(&mut Rk4::<1>::new(0.07, Settings::default()));
}
