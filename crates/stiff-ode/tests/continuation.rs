//! Continuation across `integrate` calls (`OdeSystem::continuation_key`):
//! steps past `t_end` answered from the dense output, resumed next call.
mod common;

use common::{StiffLinear, step_twin};
use stiff_ode::{Integrator, MAX_KEY, MAX_QUAD, OdeSystem, Radau5, Settings};

/// The stiff linear system with a quadrature (int y0 dt) and a key that the
/// test can change (as an input would).
struct Keyed {
    inner: StiffLinear,
    key: f64,
    with_key: bool,
    fused: bool,
}

impl OdeSystem<2> for Keyed {
    fn rhs(&mut self, t: f64, y: &[f64; 2], f: &mut [f64; 2]) {
        self.inner.rhs(t, y, f);
    }
    fn scale(&self) -> [f64; 2] {
        [1.0, 1.0]
    }
    fn n_quadratures(&self) -> usize {
        2
    }
    fn quadrature(&mut self, _t: f64, y: &[f64; 2], dq: &mut [f64]) {
        dq[0] = y[0];
        dq[1] = y[1] * y[1];
    }
    fn rhs_and_quadrature(
        &mut self,
        t: f64,
        y: &[f64; 2],
        f: &mut [f64; 2],
        dq: &mut [f64],
    ) -> bool {
        self.inner.rhs(t, y, f);
        if self.fused {
            self.quadrature(t, y, dq);
        }
        self.fused
    }
    fn continuation_key(&self, _t: f64, key: &mut [f64; MAX_KEY]) -> bool {
        *key = [0.0; MAX_KEY];
        key[0] = self.key;
        self.with_key
    }
}

fn keyed(with_key: bool, fused: bool) -> Keyed {
    Keyed {
        inner: StiffLinear::new(),
        key: 1.0,
        with_key,
        fused,
    }
}

/// A fresh solver with `settings` at the known start: the solver, the state and zero
/// quadratures.
fn at_start(settings: Settings) -> (Radau5<2>, [f64; 2], [f64; MAX_QUAD]) {
    (
        Radau5::<2>::new(settings),
        StiffLinear::y0(),
        [0.0; MAX_QUAD],
    )
}

/// Runs `n` calls of `dt` from the known start; returns the worst error of
/// y against the exact solution (in units of the absolute tolerance), the
/// quadratures and the solver.
fn run(
    sys: &mut Keyed,
    settings: Settings,
    n: usize,
    dt: f64,
) -> (f64, [f64; MAX_QUAD], Radau5<2>) {
    let (mut s, mut y, mut q) = at_start(settings);
    let mut worst: f64 = 0.0;
    for k in 0..n {
        let t0 = k as f64 * dt;
        s.integrate(sys, t0, &mut y, &mut q, t0 + dt).unwrap();
        let ex = StiffLinear::exact(t0 + dt);
        for i in 0..2 {
            worst = worst.max((y[i] - ex[i]).abs() / (settings.rtol * (1.0 + ex[i].abs())));
        }
    }
    (worst, q, s)
}

/// The two quadratures of `a` agree with those of `b` within `rel` of their size.
fn assert_quadratures_agree(a: &[f64; MAX_QUAD], b: &[f64; MAX_QUAD], rel: f64) {
    for k in 0..2 {
        assert!(
            (a[k] - b[k]).abs() < rel * b[k].abs(),
            "{k}: {} {}",
            a[k],
            b[k]
        );
    }
}

#[test]
fn continuing_calls_interpolate_within_tolerance() {
    let st = Settings::default();
    let (err_c, q_c, s_c) = run(&mut keyed(true, true), st, 3000, 1e-5);
    let (err_n, q_n, s_n) = run(&mut keyed(false, true), st, 3000, 1e-5);
    let (c, n) = (s_c.stats(), s_n.stats());
    assert!(c.interpolated > 1000, "{c:?}");
    assert_eq!(n.interpolated, 0);
    // far fewer steps and rhs than with a cut step per call
    assert!(c.steps * 2 < n.steps, "{c:?} {n:?}");
    assert!(c.rhs_evals * 2 < n.rhs_evals, "{c:?} {n:?}");
    // both accurate at the communication points (dense output within a few tolerances)
    assert!(err_c < 5.0, "{err_c}");
    assert!(err_n < 5.0, "{err_n}");
    // quadratures agree within the tolerance of their size
    assert_quadratures_agree(&q_c, &q_n, 1e-5);
}

#[test]
fn quadratures_from_newton_match_evaluated_ones() {
    let st = Settings::default();
    let (_, q_f, s_f) = run(&mut keyed(true, true), st, 300, 1e-4);
    let (_, q_e, _) = run(&mut keyed(true, false), st, 300, 1e-4);
    assert_quadratures_agree(&q_f, &q_e, 1e-7);
    assert!(s_f.stats().steps > 0);
}

#[test]
fn a_changed_key_or_state_restarts() {
    let mut sys = keyed(true, true);
    let (mut s, mut y, mut q) = at_start(Settings::default());
    s.integrate(&mut sys, 0.0, &mut y, &mut q, 1e-3).unwrap();
    s.integrate(&mut sys, 1e-3, &mut y, &mut q, 2e-3).unwrap();
    let before = s.stats().interpolated;
    // a new key value: a new rhs from here, nothing is interpolated
    for k in 2..40 {
        sys.key = k as f64;
        let t0 = k as f64 * 1e-3;
        let r = s
            .integrate(&mut sys, t0, &mut y, &mut q, t0 + 1e-5)
            .unwrap();
        assert!(r.steps > 0);
    }
    assert_eq!(s.stats().interpolated, before);
    // the caller changing y restarts as well
    sys.key = 0.5;
    let mut t0 = 0.04;
    s.integrate(&mut sys, t0, &mut y, &mut q, t0 + 1e-5)
        .unwrap();
    t0 += 1e-5;
    s.integrate(&mut sys, t0, &mut y, &mut q, t0 + 1e-5)
        .unwrap();
    t0 += 1e-5;
    let n_interp = s.stats().interpolated;
    y[0] += 1e-3;
    let r = s
        .integrate(&mut sys, t0, &mut y, &mut q, t0 + 1e-5)
        .unwrap();
    assert!(r.steps > 0);
    assert_eq!(s.stats().interpolated, n_interp);
}

#[test]
fn save_restore_is_bit_exact_with_a_pending_step() {
    let st = Settings::default();
    let mut sys = keyed(true, true);
    let (mut a, mut y, mut q) = at_start(st);
    let dt = 3e-5;
    let mut t = 0.0;
    let mut pending_seen = 0;
    for k in 0..400 {
        let before = a.stats().interpolated;
        step_twin(&mut a, &mut sys, t, dt, &mut y, &mut q, k);
        pending_seen += usize::from(a.stats().interpolated > before);
        t += dt;
    }
    assert!(pending_seen > 100, "{pending_seen}");
}

#[test]
fn continuation_can_be_switched_off() {
    let st = Settings {
        continuation: false,
        ..Settings::default()
    };
    let (err, _, s) = run(&mut keyed(true, true), st, 300, 1e-5);
    assert_eq!(s.stats().interpolated, 0);
    assert!(err < 5.0);
}

/// The warm state of `s` as words, and its counters.
fn snapshot(s: &Radau5<2>) -> (Vec<u64>, stiff_ode::Stats) {
    let mut words = Vec::new();
    s.save_warm(&mut words);
    (words, *s.stats())
}

#[test]
fn undo_last_call_reverts_a_stepping_and_an_answered_call() {
    let st = Settings::default();
    let mut sys = keyed(true, true);
    let (mut s, mut y, mut q) = at_start(st);
    let dt = 1e-5;
    let (mut answered, mut stepped) = (0, 0);
    for k in 0..400 {
        let t0 = k as f64 * dt;
        let before = snapshot(&s);
        let twin = s.clone();
        let (y0, q0) = (y, q);
        s.integrate(&mut sys, t0, &mut y, &mut q, t0 + dt).unwrap();
        let was_answered = s.stats().steps == before.1.steps;
        if k % 3 == 0 {
            let moved = snapshot(&s);
            assert_ne!(moved, before, "call {k} changed nothing");
            s.undo_last_call();
            assert_eq!(snapshot(&s), before, "call {k}: undone");
            // a second undo does nothing
            s.undo_last_call();
            assert_eq!(snapshot(&s), before, "call {k}: undone twice");
            // and the call made again gives what the twin gives
            let (mut ya, mut qa, mut t) = (y0, q0, twin);
            t.integrate(&mut sys, t0, &mut ya, &mut qa, t0 + dt)
                .unwrap();
            (y, q) = (y0, q0);
            s.integrate(&mut sys, t0, &mut y, &mut q, t0 + dt).unwrap();
            assert_eq!(snapshot(&s), snapshot(&t), "call {k}: redone");
            assert_eq!(y.map(f64::to_bits), ya.map(f64::to_bits));
            if was_answered {
                answered += 1;
            } else {
                stepped += 1;
            }
        }
    }
    assert!(answered > 10 && stepped > 3, "{answered} {stepped}");
}

#[test]
fn forget_undo_leaves_the_last_call_in_place() {
    let (mut s, mut y, mut q) = at_start(Settings::default());
    let mut sys = keyed(true, true);
    s.integrate(&mut sys, 0.0, &mut y, &mut q, 1e-4).unwrap();
    let after = snapshot(&s);
    s.forget_undo();
    s.undo_last_call();
    assert_eq!(snapshot(&s), after);
}
