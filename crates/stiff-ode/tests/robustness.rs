//! Error paths, warm-state save/restore, quiescent fast path, RK4 order.
mod common;
use common::*;
use stiff_ode::{Integrator, MAX_QUAD, OdeSystem, Radau5, Rk4, Settings, SolverError};

/// Harmonic oscillator whose rhs turns NaN after `t_bad` (or at y[0] < y_bad).
struct Poisoned {
    t_bad: f64,
}
impl OdeSystem<2> for Poisoned {
    fn rhs(&mut self, t: f64, y: &[f64; 2], f: &mut [f64; 2]) {
        f[0] = y[1];
        f[1] = if t > self.t_bad { f64::NAN } else { -y[0] };
    }
    fn scale(&self) -> [f64; 2] {
        [1.0, 1.0]
    }
    fn n_quadratures(&self) -> usize {
        1
    }
    fn quadrature(&mut self, _t: f64, y: &[f64; 2], dq: &mut [f64]) {
        dq[0] = y[0];
    }
}

fn nan_case<I: Integrator<2>>(mut s: I) {
    let mut sys = Poisoned { t_bad: 0.5 };
    let mut y = [1.0, 0.0];
    let mut q = [0.0; MAX_QUAD];
    s.integrate(&mut sys, 0.0, &mut y, &mut q, 0.3).unwrap();
    let (y0, q0) = (y, q);
    let mut before = Vec::new();
    s.save_warm(&mut before);
    // NaN inside the interval
    let r = s.integrate(&mut sys, 0.3, &mut y, &mut q, 1.0);
    println!("{r:?}");
    let e = r.unwrap_err();
    assert!(
        matches!(
            e,
            SolverError::NewtonFailure { .. }
                | SolverError::NonFinite { .. }
                | SolverError::StepTooSmall { .. }
        ),
        "{e}"
    );
    assert!(!e.to_string().is_empty());
    assert_eq!(y, y0);
    assert_eq!(q, q0);
    let mut after = Vec::new();
    s.save_warm(&mut after);
    assert_eq!(before, after, "warm state changed by a failed call");
    // NaN at the start
    let r = s.integrate(&mut sys, 0.7, &mut y, &mut q, 1.0);
    assert!(matches!(r, Err(SolverError::NonFinite { .. })), "{r:?}");
    assert_eq!(y, y0);
    // and the solver still works afterwards
    s.integrate(&mut sys, 0.3, &mut y, &mut q, 0.45).unwrap();
    assert!((y[0] - 0.45f64.cos()).abs() < 1e-4);
}

#[test]
fn nan_rhs_is_an_error_and_leaves_everything() {
    nan_case(Radau5::<2>::new(Settings::default()));
    nan_case(Rk4::<2>::new(1e-3, Settings::default()));
}

#[test]
fn invalid_arguments_are_rejected() {
    let mut s = Radau5::<2>::new(Settings::default());
    let mut y = [1.0, 0.0];
    let mut q = [0.0; MAX_QUAD];
    assert!(matches!(
        s.integrate(&mut Harmonic, 1.0, &mut y, &mut q, 0.5),
        Err(SolverError::InvalidInput(_))
    ));
    let mut bad = [f64::NAN, 0.0];
    assert!(
        s.integrate(&mut Harmonic, 0.0, &mut bad, &mut q, 0.5)
            .is_err()
    );
    // empty interval is a no-op
    let r = s
        .integrate(&mut Harmonic, 0.5, &mut y, &mut q, 0.5)
        .unwrap();
    assert_eq!((r.t, r.steps, y), (0.5, 0, [1.0, 0.0]));
}

#[test]
fn max_steps_bounds_the_work() {
    let mut s = Radau5::<2>::new(Settings {
        max_steps: 20,
        rtol: 1e-10,
        ..Settings::default()
    });
    let mut y = StiffLinear::y0();
    let mut q = [0.0; MAX_QUAD];
    let r = s.integrate(&mut StiffLinear::new(), 0.0, &mut y, &mut q, 0.03);
    assert!(matches!(r, Err(SolverError::TooManySteps { .. })), "{r:?}");
    assert_eq!(y, StiffLinear::y0());
    assert_eq!(s.stats().steps, 21);
    // h_min: a step size floor that cannot be met is an error too
    let mut s = Radau5::<2>::new(Settings {
        h_min: 1e-3,
        ..Settings::default()
    });
    let r = s.integrate(&mut StiffLinear::new(), 0.0, &mut y, &mut q, 0.03);
    assert!(matches!(r, Err(SolverError::StepTooSmall { .. })), "{r:?}");
}

/// Van der Pol from `(2, 0)` run by a fresh solver with `settings` through part of its
/// relaxation cycle, 37 communication steps of 13 ms: the solver, the system, the state, the
/// quadratures and the time reached, s.
fn van_der_pol_midway(
    settings: Settings,
) -> (Radau5<2>, VanDerPol, [f64; 2], [f64; MAX_QUAD], f64) {
    let mut a = Radau5::<2>::new(settings);
    let mut y = [2.0, 0.0];
    let mut q = [0.0; MAX_QUAD];
    let mut sys = VanDerPol { eps: 1e-6 };
    let mut t = 0.0;
    for _ in 0..37 {
        a.integrate(&mut sys, t, &mut y, &mut q, t + 0.013).unwrap();
        t += 0.013;
    }
    (a, sys, y, q, t)
}

/// `a` and `b` side by side from `(t, y, q)` over 50 communication steps of 17 ms: their
/// states are the same to the bit after every step.
fn assert_lockstep(
    a: &mut Radau5<2>,
    b: &mut Radau5<2>,
    sys: &mut VanDerPol,
    t: f64,
    y: [f64; 2],
    q: [f64; MAX_QUAD],
) {
    let (mut ya, mut yb, mut qa, mut qb) = (y, y, q, q);
    let mut tt = t;
    for _ in 0..50 {
        a.integrate(sys, tt, &mut ya, &mut qa, tt + 0.017).unwrap();
        b.integrate(sys, tt, &mut yb, &mut qb, tt + 0.017).unwrap();
        tt += 0.017;
        assert_eq!(ya.map(f64::to_bits), yb.map(f64::to_bits), "at t = {tt}");
    }
}

#[test]
fn save_restore_gives_bit_identical_continuation() {
    let settings = Settings::default();
    let (mut a, mut sys, y, mut q, t) = van_der_pol_midway(settings);
    let mut words = Vec::new();
    a.save_warm(&mut words);
    let mut b = Radau5::<2>::new(settings);
    b.restore_warm(&words).unwrap();
    let mut words_b = Vec::new();
    b.save_warm(&mut words_b);
    assert_eq!(words, words_b);
    assert_lockstep(&mut a, &mut b, &mut sys, t, y, q);
    // a fresh solver (no warm state) is not bit-identical: the test can fail
    let mut c = Radau5::<2>::new(settings);
    let mut yc = y;
    c.integrate(&mut sys, t, &mut yc, &mut q, t + 0.017)
        .unwrap();
    let mut ya2 = y;
    let mut a2 = Radau5::<2>::new(settings);
    a2.restore_warm(&words).unwrap();
    a2.integrate(&mut sys, t, &mut ya2, &mut q, t + 0.017)
        .unwrap();
    assert_ne!(yc.map(f64::to_bits), ya2.map(f64::to_bits));
    // corrupt states are rejected and leave the solver alone
    assert!(b.restore_warm(&words[..words.len() - 1]).is_err());
    assert!(b.restore_warm(&[1, 2, 3]).is_err());
    let mut rk_words = Vec::new();
    Rk4::<2>::new(1e-3, settings).save_warm(&mut rk_words);
    assert!(b.restore_warm(&rk_words).is_err());
    let mut words_b2 = Vec::new();
    b.save_warm(&mut words_b2);
    let mut again = Radau5::<2>::new(settings);
    again.restore_warm(&words_b2).unwrap();
}

#[test]
fn quiescent_fast_path_costs_one_rhs() {
    let y_eq = [1e-3, 0.05, 1.2e7];
    let mut sys = Relax { y_eq, calls: 0 };
    let mut s = Radau5::<3>::new(Settings::default());
    // start off equilibrium: relaxes with normal steps
    let mut y = [0.0, 0.0, 1e6];
    let mut q = [0.0; MAX_QUAD];
    let mut t = 0.0;
    for _ in 0..10 {
        s.integrate(&mut sys, t, &mut y, &mut q, t + 0.01).unwrap();
        t += 0.01;
    }
    for i in 0..3 {
        assert!((y[i] - y_eq[i]).abs() < 1e-6 * (y_eq[i].abs()), "{y:?}");
    }
    // then at rest: a 10 ms step is one rhs call
    let mut hold = 0;
    for _ in 0..100 {
        let before = sys.calls;
        let rep = s.integrate(&mut sys, t, &mut y, &mut q, t + 0.01).unwrap();
        t += 0.01;
        if rep.quiescent {
            assert_eq!(sys.calls - before, 1);
            hold += 1;
        }
        assert!(
            sys.calls - before <= 2,
            "holding steady state cost {}",
            sys.calls - before
        );
    }
    println!("{:?}", s.stats());
    assert!(hold >= 95, "{hold}");
    assert!(s.stats().quiescent >= 95);
    // quadrature keeps integrating y[0] on the fast path:
    // int_0^1.1 y0 dt = 1.1 y_eq - y_eq / 500 (relaxation deficit)
    let q_exact = y_eq[0] * (1.1 - 1.0 / 500.0);
    assert!(
        (q[0] - q_exact).abs() < 1e-6 * q_exact,
        "{} vs {q_exact}",
        q[0]
    );
    // the same system with the fast path disabled does real steps
    s.settings_mut().quiescent_threshold = -1.0;
    let rep = s.integrate(&mut sys, t, &mut y, &mut q, t + 0.01).unwrap();
    assert!(!rep.quiescent && rep.steps >= 1);
}

#[test]
fn rk4_has_order_four() {
    let t_end = 2.0;
    let mut errs = Vec::new();
    for h in [0.1, 0.05, 0.025] {
        let mut s = Rk4::<2>::new(h, Settings::default());
        let mut y = [1.0, 0.0];
        let mut q = [0.0; MAX_QUAD];
        s.integrate(&mut Harmonic, 0.0, &mut y, &mut q, t_end)
            .unwrap();
        let err = ((y[0] - t_end.cos()).powi(2) + (y[1] + t_end.sin()).powi(2)).sqrt();
        let qex = t_end / 2.0 + (2.0 * t_end).sin() / 4.0;
        errs.push((err, (q[0] - qex).abs()));
    }
    println!("{errs:?}");
    for w in errs.windows(2) {
        let r = w[0].0 / w[1].0;
        assert!((13.0..19.0).contains(&r), "state error ratio {r}");
        let rq = w[0].1 / w[1].1;
        assert!((12.0..20.0).contains(&rq), "quadrature error ratio {rq}");
    }
}

#[test]
fn rk4_last_step_hits_t_end() {
    let mut s = Rk4::<2>::new(0.03, Settings::default());
    let mut y = [1.0, 0.0];
    let mut q = [0.0; MAX_QUAD];
    let rep = s
        .integrate(&mut Harmonic, 0.0, &mut y, &mut q, 0.1)
        .unwrap();
    assert_eq!(rep.t, 0.1);
    assert_eq!(rep.steps, 4);
    assert!((y[0] - 0.1f64.cos()).abs() < 1e-8);
}

#[test]
fn solvers_are_clone_and_send() {
    fn check<T: Clone + Send>() {}
    check::<Radau5<5>>();
    check::<Rk4<5>>();
}

#[test]
fn rollback_to_a_checkpoint_continues_bit_identically() {
    let settings = Settings::default();
    let (mut a, mut sys, mut y, mut q, t) = van_der_pol_midway(settings);
    let mut b = a.clone();
    let cp = a.checkpoint();
    let (y0, q0) = (y, q);
    // calls that are then undone: the Jacobian and the LU change on the way
    for k in 0..5 {
        let t0 = t + f64::from(k) * 0.011;
        a.integrate(&mut sys, t0, &mut y, &mut q, t0 + 0.011)
            .unwrap();
    }
    let mut moved = Vec::new();
    a.save_warm(&mut moved);
    a.rollback(&cp);
    let (mut words_a, mut words_b) = (Vec::new(), Vec::new());
    a.save_warm(&mut words_a);
    b.save_warm(&mut words_b);
    assert_eq!(words_a, words_b);
    assert_ne!(moved, words_a, "the undone calls changed the warm state");
    assert_eq!(a.stats(), b.stats());
    assert_lockstep(&mut a, &mut b, &mut sys, t, y0, q0);
}
