//! Test systems shared by the integration tests.
#![allow(dead_code)]

use stiff_ode::{EventAction, OdeSystem};

/// Harmonic oscillator y1' = y2, y2' = -y1 (exact: cos/sin), quadrature int y1^2 dt.
pub struct Harmonic;
impl OdeSystem<2> for Harmonic {
    fn rhs(&mut self, _t: f64, y: &[f64; 2], f: &mut [f64; 2]) {
        f[0] = y[1];
        f[1] = -y[0];
    }
    fn scale(&self) -> [f64; 2] {
        [1.0, 1.0]
    }
    fn n_quadratures(&self) -> usize {
        1
    }
    fn quadrature(&mut self, _t: f64, y: &[f64; 2], dq: &mut [f64]) {
        dq[0] = y[0] * y[0];
    }
}

/// Stiff linear system y' = A (y - phi(t)) + phi'(t) with eigenvalues
/// -5e2 and -7e5 (non-normal A = V diag V^-1). Exact solution
/// y = phi + V exp(diag t) V^-1 (y0 - phi(0)).
pub struct StiffLinear {
    pub a: [[f64; 2]; 2],
}
pub const LAMBDA: [f64; 2] = [-5e2, -7e5];
const V: [[f64; 2]; 2] = [[1.0, 1.0], [0.5, -2.0]];
const OMEGA: f64 = 2.0 * std::f64::consts::PI * 100.0;

impl StiffLinear {
    pub fn new() -> Self {
        let det = V[0][0] * V[1][1] - V[0][1] * V[1][0];
        let vi = [
            [V[1][1] / det, -V[0][1] / det],
            [-V[1][0] / det, V[0][0] / det],
        ];
        let mut a = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                a[i][j] = (0..2).map(|k| V[i][k] * LAMBDA[k] * vi[k][j]).sum();
            }
        }
        Self { a }
    }
    pub fn phi(t: f64) -> ([f64; 2], [f64; 2]) {
        (
            [1.0 + 0.5 * (OMEGA * t).sin(), 2.0 - (0.5 * OMEGA * t).cos()],
            [
                0.5 * OMEGA * (OMEGA * t).cos(),
                0.5 * OMEGA * (0.5 * OMEGA * t).sin(),
            ],
        )
    }
    pub fn y0() -> [f64; 2] {
        [3.0, -1.0]
    }
    pub fn exact(t: f64) -> [f64; 2] {
        let det = V[0][0] * V[1][1] - V[0][1] * V[1][0];
        let vi = [
            [V[1][1] / det, -V[0][1] / det],
            [-V[1][0] / det, V[0][0] / det],
        ];
        let (p0, _) = Self::phi(0.0);
        let y0 = Self::y0();
        let d = [y0[0] - p0[0], y0[1] - p0[1]];
        let c = [
            vi[0][0] * d[0] + vi[0][1] * d[1],
            vi[1][0] * d[0] + vi[1][1] * d[1],
        ];
        let e = [c[0] * (LAMBDA[0] * t).exp(), c[1] * (LAMBDA[1] * t).exp()];
        let (p, _) = Self::phi(t);
        [
            p[0] + V[0][0] * e[0] + V[0][1] * e[1],
            p[1] + V[1][0] * e[0] + V[1][1] * e[1],
        ]
    }
}
impl OdeSystem<2> for StiffLinear {
    fn rhs(&mut self, t: f64, y: &[f64; 2], f: &mut [f64; 2]) {
        let (p, dp) = Self::phi(t);
        for i in 0..2 {
            f[i] = self.a[i][0] * (y[0] - p[0]) + self.a[i][1] * (y[1] - p[1]) + dp[i];
        }
    }
    fn scale(&self) -> [f64; 2] {
        [1.0, 1.0]
    }
}

/// Van der Pol, singular-perturbation form with eps = 1/mu^2 = 1e-6:
/// y1' = y2, y2' = ((1 - y1^2) y2 - y1) / eps.
pub struct VanDerPol {
    pub eps: f64,
}
impl OdeSystem<2> for VanDerPol {
    fn rhs(&mut self, _t: f64, y: &[f64; 2], f: &mut [f64; 2]) {
        f[0] = y[1];
        f[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / self.eps;
    }
    fn scale(&self) -> [f64; 2] {
        [1.0, 1.0]
    }
}

/// Robertson's chemical kinetics.
pub struct Robertson;
impl OdeSystem<3> for Robertson {
    fn rhs(&mut self, _t: f64, y: &[f64; 3], f: &mut [f64; 3]) {
        let r1 = 0.04 * y[0];
        let r2 = 1e4 * y[1] * y[2];
        let r3 = 3e7 * y[1] * y[1];
        f[0] = -r1 + r2;
        f[1] = r1 - r2 - r3;
        f[2] = r3;
    }
    fn scale(&self) -> [f64; 3] {
        [1.0, 1e-6, 1.0]
    }
    fn jacobian(&mut self, _t: f64, y: &[f64; 3], j: &mut [[f64; 3]; 3]) -> bool {
        *j = [
            [-0.04, 1e4 * y[2], 1e4 * y[1]],
            [0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1]],
            [0.0, 6e7 * y[1], 0.0],
        ];
        true
    }
}

/// Forced oscillator against a wall, inelastic with sticking:
/// free: x' = v, v' = -w^2 x + A cos(W t); event x - XW.
/// resting (x = XW, v = 0): event force = -w^2 XW + A cos(W t) (release when < 0).
pub struct Wall {
    pub resting: bool,
    pub log: Vec<(f64, bool)>,
}
pub const WN: f64 = 2.0 * std::f64::consts::PI;
pub const WF: f64 = 2.0 * std::f64::consts::PI * 0.1;
pub const AMP: f64 = 2.0 * WN * WN;
pub const XW: f64 = 1.5;
impl Wall {
    pub fn new() -> Self {
        Self {
            resting: false,
            log: Vec::new(),
        }
    }
    fn force(t: f64, x: f64) -> f64 {
        -WN * WN * x + AMP * (WF * t).cos()
    }
    /// Analytic solution of the free motion from rest at x = 0, t = 0.
    pub fn x_free0(t: f64) -> (f64, f64) {
        let k = AMP / (WN * WN - WF * WF);
        (
            k * ((WF * t).cos() - (WN * t).cos()),
            k * (-WF * (WF * t).sin() + WN * (WN * t).sin()),
        )
    }
    /// Analytic time of first impact (Newton on x_free0 = XW from a bracket).
    pub fn t_impact() -> f64 {
        let (mut a, mut b) = (0.2, 0.5);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if Self::x_free0(m).0 < XW {
                a = m
            } else {
                b = m
            }
        }
        let mut t = 0.5 * (a + b);
        for _ in 0..3 {
            let (x, v) = Self::x_free0(t);
            t -= (x - XW) / v;
        }
        t
    }
    /// Analytic release time: A cos(W t) = w^2 XW.
    pub fn t_release() -> f64 {
        (WN * WN * XW / AMP).acos() / WF
    }
}
impl OdeSystem<2> for Wall {
    fn rhs(&mut self, t: f64, y: &[f64; 2], f: &mut [f64; 2]) {
        if self.resting {
            *f = [0.0, 0.0];
        } else {
            f[0] = y[1];
            f[1] = Self::force(t, y[0]);
        }
    }
    fn scale(&self) -> [f64; 2] {
        [1.0, 1.0]
    }
    fn n_events(&self) -> usize {
        1
    }
    fn events(&mut self, t: f64, y: &[f64; 2], g: &mut [f64]) {
        g[0] = if self.resting {
            Self::force(t, XW)
        } else {
            y[0] - XW
        };
    }
    fn handle_event(&mut self, t: f64, y: &mut [f64; 2], _which: usize) -> EventAction {
        y[0] = XW;
        y[1] = 0.0;
        self.resting = !self.resting && Self::force(t, XW) > 0.0;
        self.log.push((t, self.resting));
        EventAction::Continue
    }
    fn n_quadratures(&self) -> usize {
        1
    }
    fn quadrature(&mut self, _t: f64, y: &[f64; 2], dq: &mut [f64]) {
        dq[0] = y[1];
    }
}

/// Bouncing ball with restitution e: Zeno behaviour for e < 1.
pub struct Ball {
    pub e: f64,
    pub log: Vec<f64>,
}
impl OdeSystem<2> for Ball {
    fn rhs(&mut self, _t: f64, y: &[f64; 2], f: &mut [f64; 2]) {
        f[0] = y[1];
        f[1] = -9.81;
    }
    fn scale(&self) -> [f64; 2] {
        [1.0, 1.0]
    }
    fn n_events(&self) -> usize {
        1
    }
    fn events(&mut self, _t: f64, y: &[f64; 2], g: &mut [f64]) {
        g[0] = y[0];
    }
    fn handle_event(&mut self, t: f64, y: &mut [f64; 2], _which: usize) -> EventAction {
        self.log.push(t);
        y[0] = 0.0;
        y[1] *= -self.e;
        EventAction::Continue
    }
}

/// Linear decay to an equilibrium (time invariant): y' = -k (y - y_eq).
pub struct Relax {
    pub y_eq: [f64; 3],
    pub calls: u64,
}
impl OdeSystem<3> for Relax {
    fn rhs(&mut self, _t: f64, y: &[f64; 3], f: &mut [f64; 3]) {
        self.calls += 1;
        let k = [5e2, 3e4, 7e5];
        for i in 0..3 {
            f[i] = -k[i] * (y[i] - self.y_eq[i]);
        }
    }
    fn scale(&self) -> [f64; 3] {
        [1e-3, 0.1, 1e6]
    }
    fn time_invariant(&self) -> bool {
        true
    }
    fn n_quadratures(&self) -> usize {
        1
    }
    fn quadrature(&mut self, _t: f64, y: &[f64; 3], dq: &mut [f64]) {
        dq[0] = y[0];
    }
}

/// Relay x' = -1 if up else +1 with the mode switched at x = 0: after the first
/// crossing it chatters (a sliding mode), so events pile up.
pub struct Relay {
    pub up: bool,
}
impl OdeSystem<1> for Relay {
    fn rhs(&mut self, _t: f64, _y: &[f64; 1], f: &mut [f64; 1]) {
        f[0] = if self.up { -1.0 } else { 1.0 };
    }
    fn scale(&self) -> [f64; 1] {
        [1.0]
    }
    fn n_events(&self) -> usize {
        1
    }
    fn events(&mut self, _t: f64, y: &[f64; 1], g: &mut [f64]) {
        g[0] = y[0];
    }
    fn handle_event(&mut self, _t: f64, _y: &mut [f64; 1], _which: usize) -> EventAction {
        self.up = !self.up;
        EventAction::Continue
    }
}

/// Saves `a`'s warm state, restores it into a fresh solver `b`, and integrates both from `t`
/// to `t + dt` (`a` on `y`, `q`; `b` on copies): the two must end bit-identical in the states,
/// the quadratures and the warm state they save. `k` labels the call in a failure.
#[allow(dead_code)]
pub fn step_twin<S: OdeSystem<2>>(
    a: &mut stiff_ode::Radau5<2>,
    sys: &mut S,
    t: f64,
    dt: f64,
    y: &mut [f64; 2],
    q: &mut [f64; stiff_ode::MAX_QUAD],
    k: usize,
) {
    use stiff_ode::Integrator;
    let mut words = Vec::new();
    a.save_warm(&mut words);
    let mut b = stiff_ode::Radau5::<2>::new(*a.settings());
    b.restore_warm(&words).unwrap();
    let (mut yb, mut qb) = (*y, *q);
    a.integrate(sys, t, y, q, t + dt).unwrap();
    b.integrate(sys, t, &mut yb, &mut qb, t + dt).unwrap();
    assert_eq!(y.map(f64::to_bits), yb.map(f64::to_bits), "call {k}");
    assert_eq!(q.map(f64::to_bits), qb.map(f64::to_bits), "call {k}");
    let (mut wa, mut wb) = (Vec::new(), Vec::new());
    a.save_warm(&mut wa);
    b.save_warm(&mut wb);
    assert_eq!(wa, wb, "call {k}");
}
