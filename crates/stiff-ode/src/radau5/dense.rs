//! Dense output of a Radau step: the collocation polynomial of the state
//! (order 3 between the nodes), and for the quadratures the exact integral
//! of the quadratic through the stage integrands (the derivative of the
//! collocation polynomial, so the two stay consistent).

use super::quadrature::{QuadCtl, step_dq};
use super::{Radau5, StepValues};
use crate::system::MAX_QUAD;

/// Evaluates the Newton-form cubic `cont` (nodes `0, c1, c2, 1`) at `theta`
/// (unit-interval time).
#[inline]
pub(super) fn eval_cont<const N: usize>(
    cont: &[[f64; N]; 4],
    c: &[f64; 3],
    theta: f64,
    out: &mut [f64; N],
) {
    let a = theta - c[0];
    let b = theta - c[1];
    for i in 0..N {
        out[i] = cont[0][i] + theta * (cont[1][i] + a * (cont[2][i] + b * cont[3][i]));
    }
}

impl<const N: usize> Radau5<N> {
    /// The stored collocation polynomial at unit-interval time `theta`.
    pub(super) fn eval_cont(&self, theta: f64, out: &mut [f64; N]) {
        eval_cont(&self.warm.cont, &self.k.c, theta, out);
    }

    /// Stores the collocation polynomial of the step `y0 -> y0 + z_3` as
    /// Newton divided differences on the nodes `0, c1, c2, 1`.
    pub(super) fn set_cont(&mut self, y0: &[f64; N], z: &[[f64; N]; 3]) {
        let c = self.k.c;
        let cont = &mut self.warm.cont;
        for i in 0..N {
            let d01 = z[0][i] / c[0];
            let d12 = (z[1][i] - z[0][i]) / (c[1] - c[0]);
            let d23 = (z[2][i] - z[1][i]) / (1.0 - c[1]);
            let d012 = (d12 - d01) / c[1];
            let d123 = (d23 - d12) / (1.0 - c[0]);
            cont[0][i] = y0[i];
            cont[1][i] = d01;
            cont[2][i] = d012;
            cont[3][i] = d123 - d012;
        }
    }

    /// State and quadratures at `t` inside the pending step, from its dense
    /// outputs (collocation polynomial; the quadratic through the stage
    /// integrands, integrated exactly).
    #[inline(always)]
    pub(super) fn pending_output(
        &self,
        t: f64,
        y: &mut [f64; N],
        quad: &mut [f64; MAX_QUAD],
        nq: usize,
    ) {
        let w = &self.warm;
        if t == w.cont_t1 {
            *y = w.cont_y1;
            *quad = w.pend_q1;
            return;
        }
        let th = (t - w.cont_t0) / w.cont_h;
        self.eval_cont(th, y);
        *quad = w.pend_q0;
        let wq = self.k.stage_weights(th);
        for j in 0..nq {
            let mut acc = 0.0;
            for (s, ws) in wq.iter().enumerate() {
                acc += ws * w.gq[s + 1][j];
            }
            quad[j] += w.cont_h * acc;
        }
    }

    /// Whether the dense output of the quadratures of the step just taken
    /// (`step.gs`: integrands at the stages, `g_start` at its start) is
    /// within the tolerance from `theta_a` to the step end, where later calls
    /// may be answered from it. The dense output integrates the quadratic
    /// through the stage integrands (consistent with the state's collocation
    /// polynomial); the cubic that also passes through `g_start` differs
    /// from it by `(g_start - P(0)) l_0(s)`, whose integral
    /// `h (g_start - P(0)) W_0(theta)` is taken as the error. `W_0` vanishes
    /// at 0 and 1 and has its extremes at `c1` and `c2`. The weights are those
    /// of the error estimate (`ew` the state's error weights).
    pub(super) fn dense_quad_ok(
        &self,
        qc: &QuadCtl,
        step: &StepValues<N>,
        theta_a: f64,
        g_start: &[f64; MAX_QUAD],
        ew: &[f64; N],
    ) -> bool {
        let (k, h, gs) = (&self.k, step.h, &step.gs);
        let mut wmax = k.quad_weights(theta_a)[0].abs();
        for &c in &k.c[..2] {
            if c > theta_a {
                wmax = wmax.max(k.quad_weights(c)[0].abs());
            }
        }
        let mut e = [0.0; MAX_QUAD];
        for j in 0..qc.nq {
            let p0 = k.lag3[0][0] * gs[0][j] + k.lag3[1][0] * gs[1][j] + k.lag3[2][0] * gs[2][j];
            e[j] = h * (g_start[j] - p0) * wmax;
        }
        let dq_step = step_dq(k, h, gs, qc.nq);
        qc.norm(&e, &dq_step, &self.quad_precision(qc, h, ew)) <= 1.0
    }
}
