#![forbid(unsafe_code)]
//! Q-type variants of the workspace's models, for systems split at transmission lines (TLM,
//! `fmus/hydraulic-line`).
//!
//! A line end is C-type: it gives the wave variable `c` and the impedance `Zc`, and its pressure
//! is `p = c + Zc q` for the flow `q` delivered into the line. The component at that end is
//! Q-type: it takes `(c, Zc)` and gives back `q` (and `p`). [`QType`] makes a Q-type model out
//! of any [`HybridModel`] without touching its physics: each port of the model is one of
//!
//! * [`PortKind::Pressure`]: the model takes the port's pressure as an input and gives the
//!   port's flow as an output (a valve, a pump). The adapter solves `p = c + Zc q(p)` for `p`
//!   wherever the model is evaluated (derivatives, event indicators, updates, outputs,
//!   initialization), by Newton's method on the model's own flow output, and hands the model
//!   that pressure. A passive port's flow falls as its pressure rises, so the residual rises
//!   with a slope of at least 1 and the root is unique; with `Zc = 0` the port is a pressure
//!   source and `p = c` exactly.
//! * [`PortKind::Flow`]: the model takes the port's flow as an input and gives its pressure from
//!   its states, without direct feedthrough (a volume). The flow is explicit:
//!   `q = (p - c) / Zc`; `Zc = 0` there means no line is connected (no flow).
//!
//! The variant has its own model description (its own `modelIdentifier`), derived from the
//! model's ([`description`], with the feature `description`): each port's pressure (or flow)
//! input becomes an output, the inputs `<port>.c`, `<port>.Zc` and the output `<port>.q` (flow
//! delivered into the line) are added, everything else keeps its name and value reference.

#[cfg(feature = "description")]
pub mod description;

use std::borrow::Cow;
use std::cell::Cell;
use std::fmt::Debug;
use std::marker::PhantomData;

use hybrid_model::model::MAX_QUAD;
use hybrid_model::{At, Description, HybridModel, MAX_INPUTS, ModelResult, SolverChoice};
use serde::{Deserialize, Serialize};

/// Most ports a variant may have.
pub const MAX_PORTS: usize = 4;

/// How a port's relation `p = c + Zc q` is closed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PortKind {
    /// The model takes the pressure `p` (input value reference) and gives the flow `q` (output
    /// value reference); the adapter solves for the pressure.
    Pressure {
        /// The model's pressure input, Pa.
        p: u32,
        /// The model's flow output, m^3/s.
        q: u32,
    },
    /// The model takes the flow `q` (input value reference) and gives the pressure `p` (output
    /// value reference, a function of the states only).
    Flow {
        /// The model's flow input, m^3/s.
        q: u32,
        /// The model's pressure output, Pa.
        p: u32,
    },
}

/// One port of a Q-type variant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Port {
    /// Port name: the variant's variables are `<name>.c`, `<name>.Zc`, `<name>.q`.
    pub name: &'static str,
    /// The model's variables at this port.
    pub kind: PortKind,
    /// `+1` if the model's flow at this port is the flow it delivers into the line, `-1` if it
    /// is the flow it takes from the line.
    pub sign: f64,
    /// Value reference of the input `<name>.c` (wave variable of the connected line end, Pa).
    pub c: u32,
    /// Value reference of the input `<name>.Zc` (its impedance, Pa s/m^3).
    pub zc: u32,
    /// Value reference of the output `<name>.q` (flow delivered into the line, m^3/s).
    pub q_line: u32,
    /// Start value of `<name>.c`, Pa.
    pub c_start: f64,
    /// Start value of `<name>.Zc`, Pa s/m^3 (0 at a pressure port: a pressure source, so that
    /// the variant starts as the model itself with `p = c`).
    pub zc_start: f64,
}

impl Port {
    /// Value reference of port `k`'s wave variable `<name>.c`; `<name>.Zc` and `<name>.q`
    /// follow at `+1` and `+2` (ports ten apart from 900 on, clear of the models' own).
    pub const fn c_vr(k: u32) -> u32 {
        900 + 10 * k
    }

    /// Port `k` (variables at [`Port::c_vr`]`(k)`) at the model's pressure input `p` and flow
    /// output `q` (`sign` as in [`Port::sign`]), starting as a pressure source at atmosphere
    /// (`c` = 101 325 Pa, `Zc` = 0): the variant then starts as the model itself.
    pub const fn pressure_source(k: u32, name: &'static str, p: u32, q: u32, sign: f64) -> Port {
        Port {
            name,
            kind: PortKind::Pressure { p, q },
            sign,
            c: Self::c_vr(k),
            zc: Self::c_vr(k) + 1,
            q_line: Self::c_vr(k) + 2,
            c_start: hydraulics::units::P_ATM,
            zc_start: 0.0,
        }
    }

    /// The model's pressure variable at this port.
    pub fn pressure(&self) -> u32 {
        match self.kind {
            PortKind::Pressure { p, .. } | PortKind::Flow { p, .. } => p,
        }
    }

    /// The model's flow variable at this port.
    pub fn flow(&self) -> u32 {
        match self.kind {
            PortKind::Pressure { q, .. } | PortKind::Flow { q, .. } => q,
        }
    }

    /// The model's input that the port replaces.
    pub fn replaced_input(&self) -> u32 {
        match self.kind {
            PortKind::Pressure { p, .. } => p,
            PortKind::Flow { q, .. } => q,
        }
    }
}

/// What a Q-type variant is: the model, the variant's generated description, its continuous
/// inputs and its ports. Implemented by a unit struct in each variant crate.
pub trait QSpec<const N: usize>: Debug + Clone + Send + 'static {
    /// The model.
    type Inner: HybridModel<N>;
    /// The variant's model-description facts (generated from its `modelDescription.xml`).
    const DESCRIPTION: &'static Description;
    /// The variant's continuous inputs: the model's inputs that no port replaces (same value
    /// references), and each port's `c` and `Zc`.
    const INPUTS: &'static [u32];
    /// The ports.
    const PORTS: &'static [Port];

    /// The model's flows at the [`PortKind::Pressure`] ports (in the order of [`Self::PORTS`],
    /// any value for the others) at `at`, m^3/s. The default reads them from the model's outputs.
    fn port_flows(inner: &Self::Inner, at: &At<'_, N>, q: &mut [f64; MAX_PORTS]) {
        let ports = Self::PORTS;
        inner.outputs(at, &mut |vr, v| {
            for (j, p) in ports.iter().enumerate() {
                if p.flow() == vr {
                    q[j] = v;
                }
            }
        });
    }

    /// The model's pressures at the [`PortKind::Flow`] ports at `at`, Pa. The default reads them
    /// from the model's outputs.
    fn port_pressures(inner: &Self::Inner, at: &At<'_, N>, p: &mut [f64; MAX_PORTS]) {
        let ports = Self::PORTS;
        inner.outputs(at, &mut |vr, v| {
            for (j, pt) in ports.iter().enumerate() {
                if matches!(pt.kind, PortKind::Flow { .. }) && pt.pressure() == vr {
                    p[j] = v;
                }
            }
        });
    }
}

/// Most Newton iterations of the port solve.
const MAX_ITERATIONS: usize = 50;
/// Relative tolerance of the port pressures (of `max(|c|, |p|, 0.1 MPa)`).
const PRESSURE_TOLERANCE: f64 = 1e-12;
/// Pressure scale below which tolerances and increments do not shrink, Pa.
const PRESSURE_FLOOR: f64 = 1e5;

/// The model `S::Inner` with Q-type ports: see the crate documentation.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, bound(serialize = "", deserialize = ""))]
pub struct QType<S: QSpec<N>, const N: usize> {
    /// The model, with its parameters and the inputs no port replaces.
    inner: S::Inner,
    /// `c` of each port as set, Pa.
    c: [f64; MAX_PORTS],
    /// `Zc` of each port as set, Pa s/m^3.
    zc: [f64; MAX_PORTS],
    /// The pressure-port pressures of the last solve, Pa (the next solve starts there; part of
    /// the state, so that a restored or deserialized instance repeats its steps bit for bit).
    guess: Cell<[f64; MAX_PORTS]>,
    #[serde(skip)]
    spec: PhantomData<S>,
}

/// The port values at one point: the model's inputs, and each port's pressure and flow into the
/// line.
#[derive(Debug, Clone, Copy)]
struct Solved {
    u: [f64; MAX_INPUTS],
    p: [f64; MAX_PORTS],
    q_line: [f64; MAX_PORTS],
}

impl<S: QSpec<N>, const N: usize> QType<S, N> {
    /// The model.
    pub fn inner(&self) -> &S::Inner {
        &self.inner
    }

    fn n_ports() -> usize {
        S::PORTS.len()
    }

    /// Position of `vr` among the variant's inputs.
    fn input_index(vr: u32) -> Option<usize> {
        S::INPUTS.iter().position(|&v| v == vr)
    }

    /// `c` and `Zc` of every port from the variant's inputs `u`.
    fn waves(u: &[f64]) -> ([f64; MAX_PORTS], [f64; MAX_PORTS]) {
        let (mut c, mut zc) = ([0.0; MAX_PORTS], [0.0; MAX_PORTS]);
        for (j, pt) in S::PORTS.iter().enumerate() {
            c[j] = Self::input_index(pt.c).map_or(f64::NAN, |i| u[i]);
            zc[j] = Self::input_index(pt.zc).map_or(f64::NAN, |i| u[i]);
        }
        (c, zc)
    }

    /// The model's inputs for the variant's inputs `u` and the port values `x` (pressures at
    /// pressure ports, flows at flow ports, in the model's own sign).
    fn inner_inputs(u: &[f64], x: &[f64; MAX_PORTS]) -> [f64; MAX_INPUTS] {
        let mut out = [0.0; MAX_INPUTS];
        for (i, &vr) in S::Inner::INPUTS.iter().enumerate() {
            out[i] = match S::PORTS.iter().position(|pt| pt.replaced_input() == vr) {
                Some(j) => x[j],
                None => Self::input_index(vr).map_or(f64::NAN, |k| u[k]),
            };
        }
        out
    }

    /// The model evaluated at the model inputs `ui` and its states: `inner` with `y`, or with
    /// `init` a copy initialized at `ui` with its initial states.
    fn model_at<'a>(
        inner: &'a S::Inner,
        t: f64,
        ui: &[f64],
        y: &[f64; N],
        init: bool,
    ) -> Result<(Cow<'a, S::Inner>, [f64; N]), String> {
        if !init {
            return Ok((Cow::Borrowed(inner), *y));
        }
        let mut model = inner.clone();
        let y0 = model.initialize(t, ui).map_err(|e| e.to_string())?;
        Ok((Cow::Owned(model), y0))
    }

    /// Solves every port at `(t, u, y, quad)` of the variant with the model `inner` (`init`:
    /// the states are the model's initial ones for the trial inputs, so each trial initializes
    /// a copy).
    fn solve(
        inner: &S::Inner,
        t: f64,
        u: &[f64],
        y: &[f64; N],
        quad: &[f64],
        init: bool,
        guess: Option<&Cell<[f64; MAX_PORTS]>>,
    ) -> ModelResult<Solved> {
        let n = Self::n_ports();
        let n_u = S::Inner::INPUTS.len();
        let (c, zc) = Self::waves(u);
        // Flow ports: the pressure is the model's, from its states; the flow is explicit.
        // Pressure ports: Newton on r(p) = p - c - Zc sign q(p).
        let flows_at = |x: &[f64; MAX_PORTS]| -> Option<([f64; MAX_PORTS], [f64; N])> {
            let ui = Self::inner_inputs(u, x);
            let (m, yy) = Self::model_at(inner, t, &ui[..n_u], y, init).ok()?;
            let at = At {
                t,
                u: &ui[..n_u],
                y: &yy,
                quad,
            };
            let mut q = [0.0; MAX_PORTS];
            S::port_flows(&m, &at, &mut q);
            q[..n].iter().all(|v| v.is_finite()).then_some((q, yy))
        };
        let mut x = [0.0; MAX_PORTS];
        let mut is_p = [false; MAX_PORTS];
        let start = guess.map(Cell::get);
        for (j, pt) in S::PORTS.iter().enumerate() {
            is_p[j] = matches!(pt.kind, PortKind::Pressure { .. });
            if is_p[j] {
                // From the last solution (it moves little between evaluations), else from
                // p = c; a pressure source (Zc = 0) is p = c at once.
                x[j] = match start {
                    Some(g) if zc[j] > 0.0 && g[j].is_finite() => g[j],
                    _ => c[j],
                };
            }
        }
        // The flow ports' pressures do not depend on the flows: read them once at zero flow
        // (after the pressure ports are solved, at their pressures).
        let residual = |x: &[f64; MAX_PORTS]| -> Option<([f64; MAX_PORTS], [f64; MAX_PORTS])> {
            let (q, _) = flows_at(x)?;
            let mut r = [0.0; MAX_PORTS];
            for j in 0..n {
                if is_p[j] {
                    r[j] = x[j] - c[j] - zc[j] * S::PORTS[j].sign * q[j];
                }
            }
            Some((r, q))
        };
        let scale = |x: &[f64; MAX_PORTS], j: usize| x[j].abs().max(c[j].abs()).max(PRESSURE_FLOOR);
        let norm = |r: &[f64; MAX_PORTS], x: &[f64; MAX_PORTS]| {
            (0..n)
                .filter(|&j| is_p[j])
                .map(|j| (r[j] / scale(x, j)).abs())
                .fold(0.0, f64::max)
        };
        let fail = |what: &str| {
            format!(
                "the port relation p = c + Zc q has no solution at t = {t} s ({what}; c = {:?} Pa, \
                 Zc = {:?} Pa.s/m3)",
                &c[..n],
                &zc[..n]
            )
        };
        let any_pressure_port = is_p[..n].iter().any(|&b| b);
        if any_pressure_port && is_p[..n].iter().any(|&b| !b) {
            return Err("a variant's ports are all pressure ports or all flow ports".to_owned());
        }
        let (mut r, mut q) =
            residual(&x).ok_or_else(|| fail("the model gives no flow at p = c"))?;
        let mut converged = !any_pressure_port || norm(&r, &x) <= PRESSURE_TOLERANCE;
        let mut iterations = 0;
        while !converged {
            iterations += 1;
            if iterations > MAX_ITERATIONS {
                return Err(fail("Newton's method does not converge"));
            }
            // Jacobian of the residual by one-sided differences.
            let mut jac = [[0.0; MAX_PORTS]; MAX_PORTS];
            for k in 0..n {
                if !is_p[k] {
                    jac[k][k] = 1.0;
                    continue;
                }
                let d = 1e-7 * scale(&x, k);
                let mut xk = x;
                xk[k] += d;
                let (rk, _) = residual(&xk).ok_or_else(|| fail("no flow near the iterate"))?;
                for j in 0..n {
                    jac[j][k] = (rk[j] - r[j]) / d;
                }
            }
            let mut step = [0.0; MAX_PORTS];
            for j in 0..n {
                step[j] = -r[j];
            }
            if !solve_dense(&mut jac, &mut step, n) {
                return Err(fail("singular port Jacobian"));
            }
            // Backtracking on the scaled residual.
            let r0 = norm(&r, &x);
            let mut lambda = 1.0;
            loop {
                let mut xt = x;
                for j in 0..n {
                    xt[j] += lambda * step[j];
                }
                if let Some((rt, qt)) = residual(&xt) {
                    let rn = norm(&rt, &xt);
                    if rn <= (1.0 - 1e-4 * lambda) * r0 || rn <= PRESSURE_TOLERANCE {
                        let small =
                            (0..n).all(|j| (lambda * step[j]).abs() <= 1e-10 * scale(&xt, j));
                        (x, r, q) = (xt, rt, qt);
                        converged = rn <= PRESSURE_TOLERANCE || small;
                        break;
                    }
                }
                lambda *= 0.5;
                if lambda < 1e-6 {
                    return Err(fail("no descent along the Newton direction"));
                }
            }
        }
        if let Some(g) = guess {
            g.set(x);
        }
        let mut q_line = [0.0; MAX_PORTS];
        let mut p = x;
        for (j, pt) in S::PORTS.iter().enumerate() {
            if is_p[j] {
                q_line[j] = pt.sign * q[j];
            }
        }
        if is_p[..n].iter().any(|&b| !b) {
            let ui = Self::inner_inputs(u, &x);
            let (m, yy) = Self::model_at(inner, t, &ui[..n_u], y, init)
                .map_err(|e| fail(&format!("the model does not initialize: {e}")))?;
            let at = At {
                t,
                u: &ui[..n_u],
                y: &yy,
                quad,
            };
            let mut pf = [0.0; MAX_PORTS];
            S::port_pressures(&m, &at, &mut pf);
            for (j, pt) in S::PORTS.iter().enumerate() {
                if !is_p[j] {
                    if zc[j].is_nan() || zc[j] < 0.0 {
                        return Err(format!(
                            "{}.Zc = {} Pa.s/m3 must not be negative",
                            pt.name, zc[j]
                        ));
                    }
                    p[j] = pf[j];
                    // Zc = 0 at a volume's port: no line connected, no flow (a master that
                    // starts every input at zero steps once so).
                    q_line[j] = if zc[j] > 0.0 {
                        (pf[j] - c[j]) / zc[j]
                    } else {
                        0.0
                    };
                    x[j] = pt.sign * q_line[j];
                }
            }
        }
        Ok(Solved {
            u: Self::inner_inputs(u, &x),
            p,
            q_line,
        })
    }

    /// [`solve`](Self::solve) at a point of the variant, from the last solution.
    fn solve_at(&self, at: &At<'_, N>) -> ModelResult<Solved> {
        Self::solve(
            &self.inner,
            at.t,
            at.u,
            at.y,
            at.quad,
            false,
            Some(&self.guess),
        )
    }

    /// [`solve`](Self::solve) at a point of the variant, for the model's equations (NaN
    /// inputs when there is no solution, so that the integrator rejects the point).
    fn solved_at(&self, at: &At<'_, N>) -> Solved {
        self.solve_at(at).unwrap_or(Solved {
            u: [f64::NAN; MAX_INPUTS],
            p: [f64::NAN; MAX_PORTS],
            q_line: [f64::NAN; MAX_PORTS],
        })
    }
}

/// Solves `a x = b` in place (`n <= MAX_PORTS`) by Gaussian elimination with partial pivoting;
/// `false` if `a` is singular.
fn solve_dense(a: &mut [[f64; MAX_PORTS]; MAX_PORTS], b: &mut [f64; MAX_PORTS], n: usize) -> bool {
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
        if a[piv][col].is_nan() || a[piv][col] == 0.0 {
            return false;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..n {
            let f = a[row][col] / a[col][col];
            for k in col..n {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    for col in (0..n).rev() {
        let mut s = b[col];
        for k in col + 1..n {
            s -= a[col][k] * b[k];
        }
        b[col] = s / a[col][col];
    }
    b[..n].iter().all(|x| x.is_finite())
}

impl<S: QSpec<N>, const N: usize> HybridModel<N> for QType<S, N> {
    const DESCRIPTION: &'static Description = S::DESCRIPTION;
    const INPUTS: &'static [u32] = S::INPUTS;
    const N_QUAD: usize = S::Inner::N_QUAD;
    type Mode = <S::Inner as HybridModel<N>>::Mode;

    fn new() -> Self {
        let mut c = [0.0; MAX_PORTS];
        let mut zc = [0.0; MAX_PORTS];
        for (j, pt) in S::PORTS.iter().enumerate() {
            c[j] = pt.c_start;
            zc[j] = pt.zc_start;
        }
        QType {
            inner: S::Inner::new(),
            c,
            zc,
            guess: Cell::new(c),
            spec: PhantomData,
        }
    }

    fn get_real(&self, vr: u32) -> Option<f64> {
        for (j, pt) in S::PORTS.iter().enumerate() {
            if vr == pt.c {
                return Some(self.c[j]);
            }
            if vr == pt.zc {
                return Some(self.zc[j]);
            }
        }
        self.inner.get_real(vr)
    }

    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        for (j, pt) in S::PORTS.iter().enumerate() {
            if vr == pt.c {
                self.c[j] = value;
                return Ok(());
            }
            if vr == pt.zc {
                if value.is_nan() || value < 0.0 {
                    return Err(format!(
                        "{}.Zc = {value} Pa.s/m3 must not be negative",
                        pt.name
                    ));
                }
                self.zc[j] = value;
                return Ok(());
            }
        }
        self.inner.set_real(vr, value)
    }

    fn get_integer(&self, vr: u32) -> Option<i32> {
        self.inner.get_integer(vr)
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> ModelResult<()> {
        self.inner.set_integer(vr, value)
    }

    fn get_boolean(&self, vr: u32) -> Option<bool> {
        self.inner.get_boolean(vr)
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> ModelResult<()> {
        self.inner.set_boolean(vr, value)
    }

    fn set_tolerance(&mut self, rtol: f64) -> ModelResult<()> {
        self.inner.set_tolerance(rtol)
    }

    /// Solves the ports with the model initialized at each trial pressure (a steady-state
    /// initialization of the model is then one for the ports too), then initializes it there.
    fn initialize(&mut self, t0_s: f64, u: &[f64]) -> ModelResult<[f64; N]> {
        let s = Self::solve(&self.inner, t0_s, u, &[0.0; N], &[], true, None)?;
        self.guess.set(s.p);
        let n_u = S::Inner::INPUTS.len();
        for pt in S::PORTS {
            // Keep the model's stored inputs in step (its own checks and outputs read them).
            let i = Self::inner_input_index(pt.replaced_input());
            self.inner.set_real(pt.replaced_input(), s.u[i])?;
        }
        self.inner.initialize(t0_s, &s.u[..n_u])
    }

    fn restored(&mut self) -> ModelResult<()> {
        self.inner.restored()
    }

    fn nominals(&self) -> [f64; N] {
        self.inner.nominals()
    }

    fn quadrature_nominals(&self) -> [f64; MAX_QUAD] {
        self.inner.quadrature_nominals()
    }

    fn quadrature_error_control(&self) -> bool {
        self.inner.quadrature_error_control()
    }

    fn derivatives(&self, at: &At<'_, N>, dy: &mut [f64; N], dq: &mut [f64]) {
        let s = self.solved_at(at);
        let n_u = S::Inner::INPUTS.len();
        let inner_at = At {
            u: &s.u[..n_u],
            ..*at
        };
        self.inner.derivatives(&inner_at, dy, dq);
    }

    /// The model's own Jacobian where the ports do not couple back into the states: every
    /// port a pressure source (`Zc = 0`, `p = c`), so that the variant is the model itself.
    /// Elsewhere the port pressures depend on the states, and finite differences take the
    /// total derivative.
    fn jacobian(&self, at: &At<'_, N>, jac: &mut hybrid_model::Jacobian<N>) -> bool {
        let (_, zc) = Self::waves(at.u);
        let sources = S::PORTS
            .iter()
            .enumerate()
            .all(|(j, pt)| matches!(pt.kind, PortKind::Pressure { .. }) && zc[j] == 0.0);
        if !sources {
            return false;
        }
        let s = self.solved_at(at);
        let n_u = S::Inner::INPUTS.len();
        let inner_at = At {
            u: &s.u[..n_u],
            ..*at
        };
        let mut inner = hybrid_model::Jacobian::<N>::default();
        if !self.inner.jacobian(&inner_at, &mut inner) {
            return false;
        }
        jac.dy_dy = inner.dy_dy;
        jac.dq_dy = inner.dq_dy;
        // The variant's input columns: a port's c moves its pressure one to one, its Zc by the
        // port's flow (p = c + Zc q); the other inputs are the model's own.
        for (k, &vr) in S::INPUTS.iter().enumerate() {
            let (column, factor) = match S::PORTS.iter().enumerate().find_map(|(j, pt)| {
                (pt.c == vr)
                    .then_some((j, 1.0))
                    .or((pt.zc == vr).then_some((j, s.q_line[j])))
            }) {
                Some((j, f)) => (Self::inner_input_index(S::PORTS[j].replaced_input()), f),
                None => (Self::inner_input_index(vr), 1.0),
            };
            for i in 0..N {
                jac.dy_du[i][k] = factor * inner.dy_du[i][column];
            }
            for q in 0..MAX_QUAD {
                jac.dq_du[q][k] = factor * inner.dq_du[q][column];
            }
        }
        true
    }

    fn explicit_time(&self) -> bool {
        self.inner.explicit_time()
    }

    fn event_indicators(&self, at: &At<'_, N>, z: &mut [f64]) {
        let s = self.solved_at(at);
        let n_u = S::Inner::INPUTS.len();
        let inner_at = At {
            u: &s.u[..n_u],
            ..*at
        };
        self.inner.event_indicators(&inner_at, z);
    }

    fn update(
        &mut self,
        t_s: f64,
        u: &[f64],
        y: &mut [f64; N],
        fired: &[bool],
    ) -> ModelResult<bool> {
        let s = Self::solve(&self.inner, t_s, u, y, &[], false, Some(&self.guess))?;
        let n_u = S::Inner::INPUTS.len();
        self.inner.update(t_s, &s.u[..n_u], y, fired)
    }

    fn next_time_event(&self, t_s: f64) -> Option<f64> {
        self.inner.next_time_event(t_s)
    }

    fn mode(&self) -> Self::Mode {
        self.inner.mode()
    }

    fn mode_code(&self) -> f64 {
        self.inner.mode_code()
    }

    /// The model's outputs at the solved port values, each port's pressure (the model's
    /// pressure variable, an output of the variant) and its flow into the line `<port>.q`.
    fn outputs(&self, at: &At<'_, N>, emit: &mut impl FnMut(u32, f64)) {
        let s = self.solved_at(at);
        let n_u = S::Inner::INPUTS.len();
        let inner_at = At {
            u: &s.u[..n_u],
            ..*at
        };
        self.inner.outputs(&inner_at, emit);
        for (j, pt) in S::PORTS.iter().enumerate() {
            match pt.kind {
                PortKind::Pressure { p, .. } => emit(p, s.p[j]),
                PortKind::Flow { q, .. } => emit(q, s.u[Self::inner_input_index(q)]),
            }
            emit(pt.q_line, s.q_line[j]);
        }
    }

    fn solver(&self) -> SolverChoice {
        self.inner.solver()
    }

    fn begin_step(&mut self, at: &At<'_, N>, h_s: f64) -> ModelResult<()> {
        let s = self.solve_at(at)?;
        let n_u = S::Inner::INPUTS.len();
        let inner_at = At {
            u: &s.u[..n_u],
            ..*at
        };
        self.inner.begin_step(&inner_at, h_s)
    }

    fn check(&self, at: &At<'_, N>) -> ModelResult<()> {
        let s = self.solve_at(at)?;
        let n_u = S::Inner::INPUTS.len();
        let inner_at = At {
            u: &s.u[..n_u],
            ..*at
        };
        self.inner.check(&inner_at)
    }
}

impl<S: QSpec<N>, const N: usize> QType<S, N> {
    fn inner_input_index(vr: u32) -> usize {
        S::Inner::INPUTS.iter().position(|&v| v == vr).unwrap_or(0)
    }
}
