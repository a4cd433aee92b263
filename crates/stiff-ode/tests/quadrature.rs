//! Quadrature error control (`OdeSystem::quadrature_scale`): a conservation
//! law between the quadratures and the state must hold to the tolerance even
//! where the integrands are steep functions of stiff states.
//!
//! The system is the valve's failure mode in small: an inlet pressure `u(t)`
//! feeds a chamber through a regularised square-root orifice, the chamber a
//! second one, and that one drains to a fixed outlet pressure. Near zero flow
//! the orifices have their steepest slope (`1/sqrt(p_tr)`), the chambers are
//! very stiff, and the flows are hypersensitive to the pressures. The volume
//! balance `vol_in - vol_out = C1 (p1 - p1(0)) + C2 (p2 - p2(0))` is exact for
//! the ODE, and for the collocation solution it holds between the Radau
//! quadratures of the flows and the state as long as the Newton iteration has
//! converged: it measures the integration, not the model.

mod common;

use common::step_twin;
use stiff_ode::{Integrator, MAX_KEY, MAX_QUAD, OdeSystem, Radau5, Settings};

const P0: f64 = 101_325.0;
const P_TR: f64 = 1e3;
/// Compliances V / beta, m^3/Pa.
const C: [f64; 2] = [1e-6 / 2.2e9, 4e-6 / 2.2e9];
/// Orifice coefficients, m^3/s per Pa^(1/2).
const K: [f64; 3] = [2e-7, 3e-7, 2.5e-7];

fn root(dp: f64) -> f64 {
    dp / (dp * dp + P_TR * P_TR).sqrt().sqrt()
}

/// Two chambers between a moving inlet and a fixed outlet.
struct Chambers {
    /// Inlet pressure at the start of the current call and its ramp (Pa/s).
    u0: f64,
    t0: f64,
    ramp: f64,
    /// Relative opening of the inlet orifice at `t0` and its ramp (1/s), as
    /// a needle that moves.
    open0: f64,
    open_ramp: f64,
    controlled: bool,
}

impl Chambers {
    fn new(u0: f64, ramp: f64, controlled: bool) -> Self {
        Self {
            u0,
            t0: 0.0,
            ramp,
            open0: 1.0,
            open_ramp: 0.0,
            controlled,
        }
    }
    fn u(&self, t: f64) -> f64 {
        self.u0 + self.ramp * (t - self.t0)
    }
    fn open(&self, t: f64) -> f64 {
        self.open0 + self.open_ramp * (t - self.t0)
    }
    fn flows(&self, t: f64, y: &[f64; 2]) -> [f64; 3] {
        [
            K[0] * self.open(t) * root(self.u(t) - y[0]),
            K[1] * root(y[0] - y[1]),
            K[2] * root(y[1] - P0),
        ]
    }
    /// Moves the reference point of the input polynomials to `t` (the values
    /// stay on them, so the next call continues this one).
    fn advance_to(&mut self, t: f64) {
        self.u0 = self.u(t);
        self.open0 = self.open(t);
        self.t0 = t;
    }
}

impl OdeSystem<2> for Chambers {
    fn rhs(&mut self, t: f64, y: &[f64; 2], f: &mut [f64; 2]) {
        let q = self.flows(t, y);
        f[0] = (q[0] - q[1]) / C[0];
        f[1] = (q[1] - q[2]) / C[1];
    }
    fn scale(&self) -> [f64; 2] {
        [1e6, 1e6]
    }
    fn n_quadratures(&self) -> usize {
        2
    }
    fn quadrature(&mut self, t: f64, y: &[f64; 2], dq: &mut [f64]) {
        let q = self.flows(t, y);
        dq[0] = q[0];
        dq[1] = q[2];
    }
    fn rhs_and_quadrature(
        &mut self,
        t: f64,
        y: &[f64; 2],
        f: &mut [f64; 2],
        dq: &mut [f64],
    ) -> bool {
        let q = self.flows(t, y);
        f[0] = (q[0] - q[1]) / C[0];
        f[1] = (q[1] - q[2]) / C[1];
        dq[0] = q[0];
        dq[1] = q[2];
        true
    }
    fn quadrature_scale(&self) -> Option<[f64; MAX_QUAD]> {
        // the volume that 1 MPa of compression stores
        let v = (C[0] + C[1]) * 1e6;
        self.controlled
            .then_some([v, v, f64::INFINITY, f64::INFINITY])
    }
    fn continuation_key(&self, t: f64, key: &mut [f64; MAX_KEY]) -> bool {
        *key = [0.0; MAX_KEY];
        key[0] = self.u(t);
        key[1] = self.ramp;
        key[2] = self.open(t);
        key[3] = self.open_ramp;
        true
    }
}

/// Runs an input programme (pressure steps and ramps around the outlet
/// pressure, calls of 1 us .. 10 ms); returns the worst balance residual in
/// units of `rtol` of (the stored volume at 1 MPa + the volume passed), and
/// the solver.
fn run(controlled: bool) -> (f64, Radau5<2>) {
    let st = Settings::default();
    let mut s = Radau5::<2>::new(st);
    let mut sys = Chambers::new(P0 + 2e6, 0.0, controlled);
    // start at the steady state of the first inlet pressure (by relaxation)
    let mut y = [P0 + 1e6, P0 + 0.5e6];
    let mut q = [0.0; MAX_QUAD];
    s.integrate(&mut sys, 0.0, &mut y, &mut q, 0.05).unwrap();
    sys.u0 = P0;
    let (y_start, q_start) = (y, q);
    let nominal = (C[0] + C[1]) * 1e6;
    let mut t = 0.05;
    let mut passed = 0.0;
    let mut worst: f64 = 0.0;
    // (inlet pressure, its ramp, inlet opening ramp, call size, calls); the
    // opening ramps keep it in 0.5..1.5
    // (the high-pressure phase last: the volume it passes would dwarf the
    // near-zero-flow errors in the measure)
    let programme = [
        (P0, 0.0, 0.0, 1e-3, 20),
        (P0 + 3e3, 0.0, 0.0, 5e-3, 10),
        (P0 - 2e3, 1e6, 0.0, 1e-4, 40),
        (P0, 0.0, 0.0, 2e-3, 30),
        // at rest at zero flow while the inlet opens: long steps
        (P0, 0.0, 2.0, 5e-3, 20),
        (P0, 0.0, -4.0, 4e-2, 5),
        (P0 + 500.0, -2e5, 0.0, 3e-4, 50),
        (0.0, 0.0, 0.0, 1e-3, 10),
        (P0, 0.0, 1.0, 1e-2, 10),
        (P0 + 2e6, 0.0, 0.0, 1e-6, 30),
        (P0 + 2e6, 0.0, 0.0, 1e-2, 5),
    ];
    for (u, ramp, open_ramp, dt, n) in programme {
        sys.u0 = u;
        sys.t0 = t;
        sys.ramp = ramp;
        sys.open_ramp = open_ramp;
        for _ in 0..n {
            let q_before = q;
            s.integrate(&mut sys, t, &mut y, &mut q, t + dt).unwrap();
            // the inputs continue on their ramps: a continuing call
            sys.advance_to(t + dt);
            t += dt;
            passed += (q[0] - q_before[0]).abs() + (q[1] - q_before[1]).abs();
            let stored = C[0] * (y[0] - y_start[0]) + C[1] * (y[1] - y_start[1]);
            let resid = (q[0] - q_start[0]) - (q[1] - q_start[1]) - stored;
            worst = worst.max(resid.abs() / (st.rtol * (nominal + passed)));
        }
    }
    (worst, s)
}

#[test]
fn balance_holds_near_zero_flow_with_quadrature_control() {
    let (with, s) = run(true);
    let (without, _) = run(false);
    println!("balance: {with:.3} rtol with quadrature control, {without:.3} without");
    // measured: 0.006 with, 1.2 without
    assert!(with < 0.1, "{with}");
    // the programme does exercise the failure mode
    assert!(without > 20.0 * with, "{without} {with}");
    assert!(s.stats().interpolated > 0, "{:?}", s.stats());
}

#[test]
fn quadrature_control_is_bit_exact_across_save_and_restore() {
    let st = Settings::default();
    let mut sys = Chambers::new(P0 + 2e3, -1e5, true);
    sys.open_ramp = 1.0;
    let mut a = Radau5::<2>::new(st);
    let mut y = [P0 + 1e5, P0 + 5e4];
    let mut q = [0.0; MAX_QUAD];
    let mut t = 0.0;
    let dt = 7e-5;
    for k in 0..300 {
        step_twin(&mut a, &mut sys, t, dt, &mut y, &mut q, k);
        sys.advance_to(t + dt);
        t += dt;
    }
    assert!(a.stats().interpolated > 50, "{:?}", a.stats());
}

#[test]
fn a_bad_quadrature_scale_is_refused() {
    struct Bad;
    impl OdeSystem<1> for Bad {
        fn rhs(&mut self, _t: f64, y: &[f64; 1], f: &mut [f64; 1]) {
            f[0] = -y[0];
        }
        fn scale(&self) -> [f64; 1] {
            [1.0]
        }
        fn n_quadratures(&self) -> usize {
            1
        }
        fn quadrature(&mut self, _t: f64, y: &[f64; 1], dq: &mut [f64]) {
            dq[0] = y[0];
        }
        fn quadrature_scale(&self) -> Option<[f64; MAX_QUAD]> {
            Some([0.0; MAX_QUAD])
        }
    }
    let mut s = Radau5::<1>::new(Settings::default());
    let (mut y, mut q) = ([1.0], [0.0; MAX_QUAD]);
    assert!(s.integrate(&mut Bad, 0.0, &mut y, &mut q, 1.0).is_err());
    assert_eq!(y, [1.0]);
}
