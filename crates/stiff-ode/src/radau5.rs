//! Radau IIA, 3 stages, order 5 (stiffly accurate, L-stable), in the style of
//! Hairer & Wanner's RADAU5: simplified Newton on the transformed stage
//! equations (one real and one complex `N x N` LU), embedded error estimate
//! filtered by `(I - h gamma0 J)^{-1}`, Gustafsson step-size control,
//! collocation dense output, Jacobian/LU/step-size reuse across calls.

use crate::events::{EventCounter, EventTracker};
use crate::integrator::Integrator;
use crate::linalg::{C64, lu_complex, lu_real, solve_complex, solve_real};
use crate::radau_coeffs::RadauCoeffs;
use crate::system::{MAX_KEY, MAX_QUAD, OdeSystem};
use crate::types::{Settings, SolverError, Stats, StepReport};
use crate::warm::{WordReader, WordWriter};

const MAGIC: u64 = 0x5241_4441_5535_0002; // "RADAU5", format 2
/// Step-size decrease limit per step (`h_new >= h / FAC_DEC`).
const FAC_DEC: f64 = 5.0;
/// Step-size increase limit per step (`h_new <= FAC_INC * h`).
const FAC_INC: f64 = 8.0;
/// Safety factor of the step-size controller (RADAU5: 0.9). With the
/// predictive controller 1.0 took 9 % fewer steps on the Fig. 6 bench with the
/// same number of rejected steps (12 against 13) and errors well below RK4's
/// (docs/SOLVER.md); the factor `(2 nit + 1) / (2 nit + newt)` for slow Newton
/// convergence still applies.
const SAFETY: f64 = 1.0;
/// The LU of step `h_lu` is reused for a step `h` if `|h/h_lu - 1|` is below
/// this (the residual always uses the true `h`, so this only slows Newton by
/// a contraction of about this size).
const LU_REUSE_RATIO: f64 = 1e-3;
/// Consecutive failed step attempts (Newton/singular) before giving up.
const MAX_CONSECUTIVE_FAILURES: u32 = 12;
/// With quadrature control, the integrands of the last Newton iterate are
/// carried to the converged stages with `d g / d y` if the last update was at
/// most this in the Newton norm (which then includes the quadratures): the
/// error of the carry is at most the relative error of `d g / d y` times this,
/// in tolerance units of the quadratures. On the Fig. 6 bench 172 of the 176
/// steps with two Newton iterations ended with an update below 0.1.
///
/// Without quadrature control the integrands are always evaluated at the
/// converged stages: reusing or carrying them on a Newton norm that ignores
/// the quadratures let the valve's volume balance drift near zero flow.
const QUAD_CARRY_DW: f64 = 0.1;
/// A step that would end within this fraction of its size past `t_end` is
/// cut to end at `t_end` instead of going past it.
const OVERSHOOT_MIN: f64 = 1e-3;

/// State carried between steps and between `integrate` calls.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Warm<const N: usize> {
    /// Step size proposed for the next step (`0` = unknown).
    h: f64,
    /// Jacobian `df/dy` (valid if `jac_valid`).
    jac: [[f64; N]; N],
    jac_valid: bool,
    /// Recompute the Jacobian at the next step start.
    need_jac: bool,
    /// Step size the LU factors were computed with (`0` = no valid LU).
    h_lu: f64,
    /// Last accepted step size and error (Gustafsson controller history).
    h_acc: f64,
    err_acc: f64,
    have_hist: bool,
    /// Newton convergence-rate estimate carried between steps.
    faccon: f64,
    /// Last Newton contraction factor.
    theta: f64,
    /// Collocation polynomial of the last accepted step (Newton divided
    /// differences on nodes 0, c1, c2, 1 of the unit interval), used to
    /// extrapolate starting values for the next Newton iteration.
    cont: [[f64; N]; 4],
    cont_h: f64,
    cont_t1: f64,
    cont_y1: [f64; N],
    cont_valid: bool,
    /// Start time of the step whose collocation polynomial `cont` is
    /// (`cont_t1 = cont_t0 + cont_h` up to rounding).
    cont_t0: f64,
    /// `d g / d y` of the quadrature integrands (rows) from the last FD
    /// Jacobian, used to carry the integrands of the last Newton iterate to
    /// the converged stages (valid if `gjac_valid`).
    gjac: [[f64; N]; MAX_QUAD],
    gjac_valid: bool,
    /// Quadrature integrands at the nodes `0, c1, c2, 1` of that step (for
    /// the dense output of the quadratures); `gq0_valid` for node 0.
    gq: [[f64; MAX_QUAD]; 4],
    gq0_valid: bool,
    /// No step accepted since reset/event (first-step heuristics apply).
    first: bool,
    /// The step `[cont_t0, cont_t1]` went past the time the last call
    /// returned, which answered from its dense output; the next continuing
    /// call resumes it. `pend_q0`/`pend_q1` are the quadratures at its ends.
    pend: bool,
    pend_q0: [f64; MAX_QUAD],
    pend_q1: [f64; MAX_QUAD],
    /// What the last call returned (time, state, quadratures) and the
    /// system's continuation key there (`ret_valid`: a key was given).
    ret_valid: bool,
    ret_t: f64,
    ret_y: [f64; N],
    ret_q: [f64; MAX_QUAD],
    key: [f64; MAX_KEY],
    /// `f` and the quadrature integrands where the next continuing call
    /// starts its steps: at the end `(cont_t1, cont_y1)` of the pending step
    /// if `pend` (from its last stage), else at `(ret_t, ret_y)` (after a
    /// quiescent interval of a time-invariant system, or a call answered at
    /// the pending step's end).
    f_end: [f64; N],
    g_end: [f64; MAX_QUAD],
    f_end_valid: bool,
}

impl<const N: usize> Warm<N> {
    fn new() -> Self {
        Self {
            h: 0.0,
            jac: [[0.0; N]; N],
            jac_valid: false,
            need_jac: false,
            h_lu: 0.0,
            h_acc: 0.0,
            err_acc: 0.0,
            have_hist: false,
            faccon: 1.0,
            theta: 0.0,
            cont: [[0.0; N]; 4],
            cont_h: 0.0,
            cont_t1: 0.0,
            cont_y1: [0.0; N],
            cont_valid: false,
            cont_t0: 0.0,
            gjac: [[0.0; N]; MAX_QUAD],
            gjac_valid: false,
            gq: [[0.0; MAX_QUAD]; 4],
            gq0_valid: false,
            first: true,
            pend: false,
            pend_q0: [0.0; MAX_QUAD],
            pend_q1: [0.0; MAX_QUAD],
            ret_valid: false,
            ret_t: 0.0,
            ret_y: [0.0; N],
            ret_q: [0.0; MAX_QUAD],
            key: [0.0; MAX_KEY],
            f_end: [0.0; N],
            g_end: [0.0; MAX_QUAD],
            f_end_valid: false,
        }
    }
}

/// LU factors of `gamma/h_lu I - J` and `(alpha + i beta)/h_lu I - J`; always
/// consistent with `Warm::{jac, h_lu}` (recomputed deterministically).
#[derive(Clone, Copy, Debug)]
struct Factors<const N: usize> {
    e1: [[f64; N]; N],
    p1: [usize; N],
    e2: [[C64; N]; N],
    p2: [usize; N],
}

/// The Radau IIA(5) integrator. See the crate documentation for the method
/// and the meaning of the settings.
#[derive(Clone, Debug)]
pub struct Radau5<const N: usize> {
    settings: Settings,
    k: RadauCoeffs,
    stats: Stats,
    warm: Warm<N>,
    fac: Factors<N>,
}

/// Weighted RMS norm `sqrt(mean((v_i / w_i)^2))`.
#[inline]
fn wrms<const N: usize>(v: &[f64; N], w: &[f64; N]) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let r = v[i] / w[i];
        s += r * r;
    }
    (s / N as f64).sqrt()
}

#[inline]
fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Tolerance used for the error estimate and Newton weights for a user
/// `rtol`. The identity: RADAU5's `0.1 rtol^(2/3)` transformation was measured
/// to let errors at communication points reach ~10 rtol on the stiff linear
/// bench (DESIGN.md), so the plain value is used.
pub(crate) fn internal_rtol(rtol: f64) -> f64 {
    rtol
}

/// Evaluates the Newton-form cubic `cont` at `theta` (unit-interval time).
#[inline]
fn eval_cont<const N: usize>(cont: &[[f64; N]; 4], c: &[f64; 3], theta: f64, out: &mut [f64; N]) {
    let a = theta - c[0];
    let b = theta - c[1];
    for i in 0..N {
        out[i] = cont[0][i] + theta * (cont[1][i] + a * (cont[2][i] + b * cont[3][i]));
    }
}

/// Error control of the quadratures in one `integrate` call (see
/// [`OdeSystem::quadrature_scale`]).
#[derive(Clone, Copy, Debug)]
struct QuadCtl {
    /// Number of quadratures.
    nq: usize,
    /// Some component is controlled.
    on: bool,
    /// Absolute tolerance per step, `rtol * scale_k` (infinite: uncontrolled).
    atol: [f64; MAX_QUAD],
    /// Number of controlled components.
    n_on: usize,
    rtol: f64,
}

impl QuadCtl {
    fn new(nq: usize, scale: Option<[f64; MAX_QUAD]>, rtol: f64) -> Result<Self, SolverError> {
        let mut c = Self {
            nq,
            on: false,
            atol: [f64::INFINITY; MAX_QUAD],
            n_on: 0,
            rtol,
        };
        if let Some(s) = scale {
            for k in 0..nq {
                if s[k].is_nan() || s[k] <= 0.0 {
                    return Err(SolverError::InvalidInput(
                        "quadrature_scale() must be > 0 (or infinite)",
                    ));
                }
                if s[k].is_finite() {
                    c.atol[k] = rtol * s[k];
                    c.n_on += 1;
                }
            }
            c.on = c.n_on > 0;
        }
        Ok(c)
    }

    /// RMS over the controlled components of
    /// `e_k / (atol_k + rtol |size_k| + extra_k)`.
    #[inline]
    fn norm(&self, e: &[f64; MAX_QUAD], size: &[f64; MAX_QUAD], extra: &[f64; MAX_QUAD]) -> f64 {
        let mut s = 0.0;
        for k in 0..self.nq {
            if self.atol[k].is_finite() {
                let r = e[k] / (self.atol[k] + self.rtol * size[k].abs() + extra[k]);
                s += r * r;
            }
        }
        (s / self.n_on.max(1) as f64).sqrt()
    }
}

/// Outcome of one step attempt.
enum Attempt {
    /// Converged; error norm (state and, with quadrature control, the
    /// quadratures), Newton iterations, and whether `gs` holds the
    /// integrands at the converged stages.
    Done {
        err: f64,
        newt: u32,
        fused: bool,
        /// `f` at the last stage (`t + h`, `y0 + z_3`) was evaluated: it is
        /// `f` at the step end (stiffly accurate), in the `f1` argument.
        f1_ok: bool,
    },
    /// Newton failed or the matrix was singular; multiply h by this.
    Failed { hfac: f64 },
}

impl<const N: usize> Radau5<N> {
    /// Creates a solver with the given settings.
    pub fn new(settings: Settings) -> Self {
        Self {
            settings,
            k: RadauCoeffs::new(),
            stats: Stats::default(),
            warm: Warm::new(),
            fac: Factors {
                e1: [[0.0; N]; N],
                p1: [0; N],
                e2: [[C64::default(); N]; N],
                p2: [0; N],
            },
        }
    }

    /// Step size that will be tried first at the next call (`0` = automatic).
    pub fn next_step_size(&self) -> f64 {
        self.warm.h
    }

    /// Decomposes both iteration matrices for step `h` from `warm.jac`.
    fn decompose(&mut self, h: f64) -> bool {
        let g = self.k.gamma / h;
        let (ar, ai) = (self.k.alpha / h, self.k.beta / h);
        let j = &self.warm.jac;
        for r in 0..N {
            for c in 0..N {
                self.fac.e1[r][c] = -j[r][c];
                self.fac.e2[r][c] = C64::new(-j[r][c], 0.0);
            }
            self.fac.e1[r][r] += g;
            self.fac.e2[r][r] = C64::new(ar - j[r][r], ai);
        }
        self.stats.lu_decomps += 1;
        let ok = lu_real(&mut self.fac.e1, &mut self.fac.p1).is_ok()
            && lu_complex(&mut self.fac.e2, &mut self.fac.p2).is_ok();
        self.warm.h_lu = if ok { h } else { 0.0 };
        ok
    }

    /// Evaluates the Jacobian at `(t, y)` (analytic or scaled forward
    /// differences using `f0 = f(t, y)`). Returns false if it is not finite.
    ///
    /// With `g0 = g(t, y)` given (`nq > 0`), `d g / d y` of the quadrature
    /// integrands is differenced along (`warm.gjac`): from the fused rhs
    /// where the system gives the integrands with it, else (only if
    /// `need_g`, i.e. the quadratures are error controlled) from separate
    /// [`OdeSystem::quadrature`] calls.
    #[allow(clippy::too_many_arguments)]
    fn compute_jac<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        g0: Option<&[f64; MAX_QUAD]>,
        nq: usize,
        scale: &[f64; N],
        need_g: bool,
    ) -> bool {
        self.stats.jac_evals += 1;
        let mut jac = [[0.0; N]; N];
        self.warm.gjac_valid = false;
        let analytic = sys.jacobian(t, y, &mut jac);
        let want_g = g0.is_some() && nq > 0;
        if !analytic || (want_g && need_g) {
            let sq = f64::EPSILON.sqrt();
            let mut yp = *y;
            let mut fp = [0.0; N];
            let mut gp = [0.0; MAX_QUAD];
            let mut gjac = [[0.0; N]; MAX_QUAD];
            let mut have_g = want_g;
            for j in 0..N {
                let yj = y[j];
                let mut d = sq * scale[j].max(yj.abs());
                // make the increment exactly representable
                let tmp = yj + d;
                d = tmp - yj;
                if d == 0.0 {
                    d = sq;
                }
                yp[j] = yj + d;
                if !analytic {
                    let fused = sys.rhs_and_quadrature(t, &yp, &mut fp, &mut gp[..nq]);
                    self.stats.rhs_evals += 1;
                    for i in 0..N {
                        jac[i][j] = (fp[i] - f0[i]) / d;
                    }
                    if have_g && !fused {
                        if need_g {
                            sys.quadrature(t, &yp, &mut gp[..nq]);
                        } else {
                            have_g = false;
                        }
                    }
                } else if have_g {
                    sys.quadrature(t, &yp, &mut gp[..nq]);
                }
                yp[j] = yj;
                if let (true, Some(g0)) = (have_g, g0) {
                    for k in 0..nq {
                        gjac[k][j] = (gp[k] - g0[k]) / d;
                    }
                }
            }
            if have_g && gjac.iter().all(|r| all_finite(r)) {
                self.warm.gjac = gjac;
                self.warm.gjac_valid = true;
            }
        }
        self.warm.jac = jac;
        self.warm.jac_valid = true;
        self.warm.h_lu = 0.0;
        jac.iter().all(|r| all_finite(r))
    }

    /// One Radau step attempt from `(t, y0)` with size `h`: Newton iteration
    /// and error estimate. On success `z` holds the stage increments.
    ///
    /// With quadrature control (`qc.on`, `g0 = g(t, y0)`) the Newton norm and
    /// the error estimate include the quadratures, and on success `gs` holds
    /// the integrands at the converged stages, and `f1` the rhs at the last
    /// stage if `f1_ok`.
    #[allow(clippy::too_many_arguments)]
    fn attempt<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        y0: &[f64; N],
        f0: &[f64; N],
        scale: &[f64; N],
        rtol: f64,
        retry_estimate: bool,
        rescue: bool,
        z: &mut [[f64; N]; 3],
        qc: &QuadCtl,
        g0: &[f64; MAX_QUAD],
        gs: &mut [[f64; MAX_QUAD]; 3],
        f1: &mut [f64; N],
    ) -> Attempt {
        let k = self.k;
        let nq = qc.nq;
        // Rescue mode (after repeated failures of this step): Newton may
        // contract slowly for any h where the rhs is not smooth (orifice
        // square roots near zero pressure drop); then allow 4x the
        // iterations, start from zero, and do not give up on a prediction.
        let maxit = if rescue {
            4 * self.settings.max_newton_iters.max(1)
        } else {
            self.settings.max_newton_iters.max(1)
        };
        // reciprocal Newton weights (no division in the iteration)
        let mut isc = [0.0; N];
        for i in 0..N {
            isc[i] = 1.0 / (rtol * (scale[i] + y0[i].abs()));
        }
        let ih = 1.0 / h;
        let (gh, ah, bh) = (k.gamma * ih, k.alpha * ih, k.beta * ih);
        // Newton stops when the predicted remaining error is below kappa
        // times the tolerance (0.03 measured cheaper than RADAU5's
        // min(0.03, sqrt(rtol)) at equal accuracy, DESIGN.md)
        let kappa = (10.0 * f64::EPSILON / rtol).max(0.03);
        // The quadratures in the Newton norm: the update of the stage values
        // carried to the quadrature increment through d g / d y.
        let newton_q = qc.on && self.warm.gjac_valid;

        // starting values: extrapolated collocation polynomial or zero
        let w_ = &self.warm;
        if !rescue && w_.cont_valid && w_.cont_t1 == t && w_.cont_y1 == *y0 && w_.cont_h > 0.0 {
            let r = h / w_.cont_h;
            let mut p = [0.0; N];
            for s in 0..3 {
                eval_cont(&w_.cont, &k.c, 1.0 + k.c[s] * r, &mut p);
                for i in 0..N {
                    z[s][i] = p[i] - y0[i];
                }
            }
        } else {
            *z = [[0.0; N]; 3];
        }
        let mut w = [[0.0; N]; 3];
        for s in 0..3 {
            for i in 0..N {
                w[s][i] = k.ti[s][0] * z[0][i] + k.ti[s][1] * z[1][i] + k.ti[s][2] * z[2][i];
            }
        }

        let mut faccon = self.warm.faccon.max(f64::EPSILON).powf(0.8);
        let mut theta = self.warm.theta;
        let mut thq_old = 1.0;
        let mut dyn_old = 1.0;
        let mut converged = false;
        let mut newt = 0u32;
        let mut fs = [[0.0; N]; 3];
        let mut ys = [0.0; N];
        let mut fused;
        let mut z_prev = *z;
        // With quadrature control the iteration ends on the predicted
        // convergence alone only if the last update was small enough for the
        // integrands to be carried to the new stages (QUAD_CARRY_DW).
        // Otherwise the new stages are evaluated (the quadratures need their
        // integrands there, and a fused system gives f with them: f at the
        // last stage is f at the step end, the next step's f0) and the next
        // update is solved for: a measured, not predicted, Newton error. A
        // rate carried over from a quiet phase into an input jump once let one
        // iteration be accepted with a quadrature error of 170 tolerances.
        // The stages are accepted as they are (so the integrands are the ones
        // at the accepted stages) if that update is below kappa; else it is
        // applied as a normal iteration.
        let mut check = false;
        loop {
            if newt >= maxit && !check {
                break;
            }
            fused = nq > 0;
            for s in 0..3 {
                for i in 0..N {
                    ys[i] = y0[i] + z[s][i];
                }
                let ts = t + k.c[s] * h;
                fused &= sys.rhs_and_quadrature(ts, &ys, &mut fs[s], &mut gs[s][..nq]);
                if check && !fused {
                    sys.quadrature(ts, &ys, &mut gs[s][..nq]);
                }
            }
            fused |= check;
            self.stats.rhs_evals += 3;
            self.stats.newton_iters += 1;
            if !fs.iter().all(|f| all_finite(f)) {
                return Attempt::Failed { hfac: 0.5 };
            }
            // residual in transformed coordinates: T^{-1} F - (Lambda/h) W
            let mut r1 = [0.0; N];
            let mut r2 = [0.0; N];
            let mut r3 = [0.0; N];
            for i in 0..N {
                let tf = |s: usize| {
                    k.ti[s][0] * fs[0][i] + k.ti[s][1] * fs[1][i] + k.ti[s][2] * fs[2][i]
                };
                r1[i] = tf(0) - gh * w[0][i];
                r2[i] = tf(1) - (ah * w[1][i] - bh * w[2][i]);
                r3[i] = tf(2) - (bh * w[1][i] + ah * w[2][i]);
            }
            solve_real(&self.fac.e1, &self.fac.p1, &mut r1);
            solve_complex(&self.fac.e2, &self.fac.p2, &mut r2, &mut r3);
            let mut ss = 0.0;
            for i in 0..N {
                let q = isc[i];
                ss += (r1[i] * q).powi(2) + (r2[i] * q).powi(2) + (r3[i] * q).powi(2);
            }
            let mut dyno = (ss / (3 * N) as f64).sqrt();
            if newton_q {
                // sum_j b_j dz_j = sum_m bt_m dw_m, then h d g / d y of it;
                // sized against the quadrature increment of the iterate
                let mut u = [0.0; N];
                for i in 0..N {
                    u[i] = k.bt[0] * r1[i] + k.bt[1] * r2[i] + k.bt[2] * r3[i];
                }
                let mut dq = [0.0; MAX_QUAD];
                for (j, row) in self.warm.gjac.iter().enumerate().take(nq) {
                    let mut d = 0.0;
                    for i in 0..N {
                        d += row[i] * u[i];
                    }
                    dq[j] = h * d;
                }
                let qi = if fused {
                    step_dq(&k, h, gs, nq)
                } else {
                    [0.0; MAX_QUAD]
                };
                dyno = dyno.max(qc.norm(&dq, &qi, &[0.0; MAX_QUAD]));
            }
            if !dyno.is_finite() {
                return Attempt::Failed { hfac: 0.5 };
            }
            if check {
                if dyno <= kappa {
                    converged = true;
                    break;
                }
                check = false;
            }
            if newt >= 1 {
                let thq = dyno / dyn_old;
                theta = if newt == 1 {
                    thq
                } else {
                    (thq * thq_old).sqrt()
                };
                thq_old = thq;
                if theta < 0.99 {
                    faccon = theta / (1.0 - theta);
                    let rem = maxit.saturating_sub(1 + newt) as i32;
                    let dyth = faccon * dyno * theta.powi(rem) / kappa;
                    if dyth >= 1.0 && !rescue {
                        let qnewt = dyth.clamp(1e-4, 20.0);
                        let hfac = 0.8 * qnewt.powf(-1.0 / (4.0 + f64::from(rem)));
                        return Attempt::Failed { hfac };
                    }
                } else {
                    return Attempt::Failed { hfac: 0.5 };
                }
            }
            dyn_old = dyno.max(f64::EPSILON);
            for i in 0..N {
                w[0][i] += r1[i];
                w[1][i] += r2[i];
                w[2][i] += r3[i];
            }
            z_prev = *z;
            for s in 0..3 {
                for i in 0..N {
                    z[s][i] = k.t[s][0] * w[0][i] + k.t[s][1] * w[1][i] + k.t[s][2] * w[2][i];
                }
            }
            newt += 1;
            if faccon * dyno <= kappa {
                if qc.on && !(fused && newton_q && dyno <= QUAD_CARRY_DW) {
                    check = true;
                } else {
                    converged = true;
                    break;
                }
            }
        }
        if !converged {
            return Attempt::Failed { hfac: 0.5 };
        }
        self.warm.faccon = faccon;
        self.warm.theta = if newt == 1 { 0.0 } else { theta };

        // The integrands at the converged stages (quadrature control only;
        // otherwise `quad_step` evaluates them): from the check's evaluation,
        // or carried from the last iterate with d g / d y.
        let mut f1_ok = false;
        if qc.on {
            if check {
                *f1 = fs[2];
                f1_ok = true;
            } else {
                self.carry_quad(gs, z, &z_prev, nq);
            }
        }

        // error estimate: (gamma/h_lu - J)^{-1} (f0 + gamma/h sum e_j z_j)
        let mut ew = [0.0; N];
        for i in 0..N {
            ew[i] = rtol * (scale[i] + y0[i].abs().max((y0[i] + z[2][i]).abs()));
        }
        let mut ez = [0.0; N];
        for i in 0..N {
            ez[i] = gh * (k.e[0] * z[0][i] + k.e[1] * z[1][i] + k.e[2] * z[2][i]);
        }
        let mut err_v = [0.0; N];
        for i in 0..N {
            err_v[i] = f0[i] + ez[i];
        }
        solve_real(&self.fac.e1, &self.fac.p1, &mut err_v);
        let mut err = wrms(&err_v, &ew);
        // The quadratures as if they were states (q' = g(y), Jacobian row
        // d g / d y, zero column): their estimate is the embedded quadrature
        // h (gamma0 g(y0) + sum (bh_j - b_j) g(Y_j)) minus the Radau one, plus
        // h gamma0 (d g / d y) times the filtered state estimate.
        let mut dq_step = [0.0; MAX_QUAD];
        let mut raw_q = [0.0; MAX_QUAD];
        let mut prec = [0.0; MAX_QUAD];
        if qc.on {
            dq_step = step_dq(&k, h, gs, nq);
            for j in 0..nq {
                raw_q[j] = h * (k.bd[0] * gs[0][j] + k.bd[1] * gs[1][j] + k.bd[2] * gs[2][j]);
            }
            prec = self.quad_precision(qc, h, &ew);
            err = err.max(self.quad_error(qc, h, g0, &raw_q, &err_v, &dq_step, &prec));
        }
        if err >= 1.0 && retry_estimate {
            // second estimate through one more rhs at y0 + err (damps the
            // stiff components that the first one leaves too large)
            let mut yp = [0.0; N];
            for i in 0..N {
                yp[i] = y0[i] + err_v[i];
            }
            let mut fp = [0.0; N];
            let mut gp = [0.0; MAX_QUAD];
            if qc.on {
                if !sys.rhs_and_quadrature(t, &yp, &mut fp, &mut gp[..nq]) {
                    sys.quadrature(t, &yp, &mut gp[..nq]);
                }
            } else {
                sys.rhs(t, &yp, &mut fp);
            }
            self.stats.rhs_evals += 1;
            if all_finite(&fp) {
                for i in 0..N {
                    err_v[i] = fp[i] + ez[i];
                }
                solve_real(&self.fac.e1, &self.fac.p1, &mut err_v);
                err = wrms(&err_v, &ew);
                if qc.on {
                    err = err.max(self.quad_error(qc, h, &gp, &raw_q, &err_v, &dq_step, &prec));
                }
            } else {
                err = f64::INFINITY;
            }
        }
        if err.is_nan() {
            err = f64::INFINITY;
        }
        Attempt::Done {
            err,
            newt,
            fused: qc.on,
            f1_ok,
        }
    }

    /// `h sum_i |d g_k / d y_i| w_i`: what a state error of one tolerance
    /// unit (weights `w`), held over a step of size `h`, moves each
    /// quadrature by; the precision of the integral that the state tolerance
    /// gives its integrand (0 without `d g / d y`).
    fn quad_precision(&self, qc: &QuadCtl, h: f64, w: &[f64; N]) -> [f64; MAX_QUAD] {
        let mut p = [0.0; MAX_QUAD];
        if self.warm.gjac_valid {
            for k in 0..qc.nq {
                let mut s = 0.0;
                for i in 0..N {
                    s += self.warm.gjac[k][i].abs() * w[i];
                }
                p[k] = h * s;
            }
        }
        p
    }

    /// Carries the integrands `gs` at the stages `y0 + z_prev` to `y0 + z`
    /// with `d g / d y` of the last Jacobian.
    fn carry_quad(
        &self,
        gs: &mut [[f64; MAX_QUAD]; 3],
        z: &[[f64; N]; 3],
        z_prev: &[[f64; N]; 3],
        nq: usize,
    ) {
        let gj = &self.warm.gjac;
        for s in 0..3 {
            for (q, row) in gj.iter().enumerate().take(nq) {
                let mut d = 0.0;
                for i in 0..N {
                    d += row[i] * (z[s][i] - z_prev[s][i]);
                }
                gs[s][q] += d;
            }
        }
    }

    /// Error estimate of the quadratures in their norm: `h gamma0 g_start +
    /// raw_q + h gamma0 (d g / d y) err_y` (`g_start`: the integrands at the
    /// step start, or at `y0 + err` for the second estimate), weighted with
    /// `atol + rtol |dq_step| + prec`.
    #[allow(clippy::too_many_arguments)]
    fn quad_error(
        &self,
        qc: &QuadCtl,
        h: f64,
        g_start: &[f64; MAX_QUAD],
        raw_q: &[f64; MAX_QUAD],
        err_y: &[f64; N],
        dq_step: &[f64; MAX_QUAD],
        prec: &[f64; MAX_QUAD],
    ) -> f64 {
        let hg0 = h / self.k.gamma;
        let mut e = [0.0; MAX_QUAD];
        for j in 0..qc.nq {
            e[j] = hg0 * g_start[j] + raw_q[j];
            if self.warm.gjac_valid {
                let mut d = 0.0;
                for i in 0..N {
                    d += self.warm.gjac[j][i] * err_y[i];
                }
                e[j] += hg0 * d;
            }
        }
        let r = qc.norm(&e, dq_step, prec);
        if r.is_nan() { f64::INFINITY } else { r }
    }

    /// Whether a call from `(t0, y, quad)` continues the previous one (see
    /// [`OdeSystem::continuation_key`]), and whether the system gives a key.
    fn continuation<S: OdeSystem<N> + ?Sized>(
        &self,
        sys: &S,
        t0: f64,
        y: &[f64; N],
        quad: &[f64; MAX_QUAD],
        nq: usize,
    ) -> (bool, bool) {
        let mut key = [0.0; MAX_KEY];
        let have_key = self.settings.continuation && sys.continuation_key(t0, &mut key);
        let w = &self.warm;
        let continuing = have_key
            && w.ret_valid
            && w.ret_t == t0
            && w.key == key
            && w.ret_y == *y
            && w.ret_q[..nq] == quad[..nq];
        (continuing, have_key)
    }

    #[allow(clippy::too_many_arguments)]
    fn run<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y: &mut [f64; N],
        quad: &mut [f64; MAX_QUAD],
        t_end: f64,
        rep: &mut StepReport,
        continuing: bool,
        have_key: bool,
    ) -> Result<(), SolverError> {
        let st = self.settings;
        let k = self.k;
        let rtol = internal_rtol(st.rtol);
        let nq = sys.n_quadratures().min(MAX_QUAD);
        let scale = sys.scale();
        if !scale.iter().all(|s| s.is_finite() && *s > 0.0) {
            return Err(SolverError::InvalidInput("scale() must be finite and > 0"));
        }
        let qc = QuadCtl::new(nq, sys.quadrature_scale(), rtol)?;

        if !continuing {
            self.warm.pend = false;
            self.warm.f_end_valid = false;
        }
        self.warm.ret_valid = false;

        let mut t = t0;
        let mut f0 = [0.0; N];
        let mut have_f0 = false;
        if self.warm.pend {
            // resume the step in progress (the caller has checked that
            // t_end lies past its end)
            self.warm.pend = false;
            t = self.warm.cont_t1;
            *y = self.warm.cont_y1;
            *quad = self.warm.pend_q1;
            if self.warm.f_end_valid {
                // f and g at the step end, from its last stage
                f0 = self.warm.f_end;
                have_f0 = true;
            }
        } else if self.warm.f_end_valid {
            f0 = self.warm.f_end;
            have_f0 = true;
        }
        self.warm.f_end_valid = false;
        // integrands at (t, y), where they come with the rhs
        let mut g0 = [0.0; MAX_QUAD];
        let mut g0_ok = false;
        if !have_f0 {
            g0_ok = sys.rhs_and_quadrature(t, y, &mut f0, &mut g0[..nq]) && nq > 0;
            self.stats.rhs_evals += 1;
            if !all_finite(&f0) {
                return Err(SolverError::NonFinite { t });
            }
        } else if nq > 0 {
            g0 = self.warm.g_end;
            g0_ok = true;
        }
        if qc.on && !g0_ok {
            sys.quadrature(t, y, &mut g0[..nq]);
            g0_ok = true;
        }

        // quiescent fast path
        if st.quiescent_threshold >= 0.0 && sys.time_invariant() {
            let dt = t_end - t;
            let mut v = [0.0; N];
            let mut w = [0.0; N];
            for i in 0..N {
                v[i] = dt * f0[i];
                w[i] = st.rtol * (scale[i] + y[i].abs());
            }
            if wrms(&v, &w) <= st.quiescent_threshold {
                let mut dq = [0.0; MAX_QUAD];
                if nq > 0 {
                    if g0_ok {
                        dq = g0;
                    } else {
                        sys.quadrature(t, y, &mut dq[..nq]);
                    }
                    for j in 0..nq {
                        quad[j] += dt * dq[j];
                    }
                }
                // time invariant and y unchanged: f and g at t_end are these
                self.warm.f_end = f0;
                self.warm.g_end = dq;
                self.warm.f_end_valid = true;
                self.warm.cont_valid = false;
                self.stats.quiescent += 1;
                rep.quiescent = true;
                rep.t = t_end;
                self.finish(sys, t_end, y, quad, have_key);
                return Ok(());
            }
        }

        let mut events = EventTracker::default();
        events.init(sys, t, y);
        let mut counter = EventCounter::default();
        let mut steps = 0u64;
        let mut failures = 0u32;
        let mut last_rejected = false;
        let mut z = [[0.0; N]; 3];
        let mut gs = [[0.0; MAX_QUAD]; 3];
        // f at the last stage of the step attempt, when it was evaluated there
        let mut f1 = [0.0; N];
        let mut jac_fresh = false;
        // Steps may go past t_end (answered from the dense output) only when
        // calls are seen to continue each other; otherwise the last step is
        // cut to end at t_end.
        let mut may_overshoot = continuing;

        if self.warm.h <= 0.0 || !self.warm.h.is_finite() {
            self.warm.h = self.initial_h(y, &f0, &scale, rtol, t_end - t);
        } else if !continuing {
            // A new start (inputs changed, e.g. a pressure jump): the carried
            // h belongs to the old rhs. Cap it by the first-step estimate,
            // which is small only where the state moves fast, so that the
            // transient is not entered with a long stale step.
            let h0 = self.initial_h(y, &f0, &scale, rtol, f64::INFINITY);
            self.warm.h = self.warm.h.min(h0);
        }
        while t < t_end {
            let h_floor = st.h_min.max(16.0 * f64::EPSILON * t.abs());
            let mut h = self.warm.h.min(st.h_max);
            let h_unclipped = h;
            let mut last = false;
            let mut over = false;
            if t + 1.0001 * h >= t_end {
                last = true;
                if may_overshoot && t + (1.0 - OVERSHOOT_MIN) * h > t_end {
                    over = true;
                } else {
                    h = t_end - t;
                }
            }
            if h < h_floor && !last {
                return Err(SolverError::StepTooSmall { t, h });
            }
            steps += 1;
            self.stats.steps += 1;
            rep.steps += 1;
            if steps > st.max_steps {
                return Err(SolverError::TooManySteps { t });
            }
            if !self.warm.jac_valid || (self.warm.need_jac && !jac_fresh) {
                if !self.compute_jac(sys, t, y, &f0, g0_ok.then_some(&g0), nq, &scale, qc.on) {
                    return Err(SolverError::NonFinite { t });
                }
                self.warm.need_jac = false;
                jac_fresh = true;
            }
            let lu_ok = self.warm.h_lu > 0.0 && (h / self.warm.h_lu - 1.0).abs() <= LU_REUSE_RATIO;
            let outcome = if lu_ok || self.decompose(h) {
                let retry = self.warm.first || last_rejected;
                let rescue = failures >= 2;
                self.attempt(
                    sys, t, h, y, &f0, &scale, rtol, retry, rescue, &mut z, &qc, &g0, &mut gs,
                    &mut f1,
                )
            } else {
                Attempt::Failed { hfac: 0.5 }
            };
            match outcome {
                Attempt::Failed { hfac } => {
                    self.stats.rejected += 1;
                    failures += 1;
                    if failures > MAX_CONSECUTIVE_FAILURES {
                        return Err(SolverError::NewtonFailure { t, h });
                    }
                    if !jac_fresh {
                        self.warm.need_jac = true;
                    }
                    // After repeated failures with a fresh Jacobian the step is
                    // far too long for the nonlinearity (e.g. an orifice root
                    // swept through zero within it): cut harder, so that the
                    // failure budget spans many decades of h.
                    let hfac = if failures >= 3 { hfac.min(0.1) } else { hfac };
                    self.warm.h = h * hfac;
                    self.warm.have_hist = false;
                    last_rejected = true;
                }
                Attempt::Done {
                    err,
                    newt,
                    fused,
                    f1_ok,
                } => {
                    let fac = SAFETY.min(
                        SAFETY * f64::from(2 * st.max_newton_iters + 1)
                            / f64::from(2 * st.max_newton_iters + newt),
                    );
                    let ratio = err.sqrt().sqrt() / fac; // h / h_new
                    let mut quot = ratio.clamp(1.0 / FAC_INC, FAC_DEC);
                    if err < 1.0 {
                        failures = 0;
                        self.stats.accepted += 1;
                        if self.warm.have_hist {
                            let fgus = (self.warm.h_acc / h)
                                * (err * err / self.warm.err_acc).sqrt().sqrt()
                                / SAFETY;
                            quot = quot.max(fgus.clamp(1.0 / FAC_INC, FAC_DEC));
                        }
                        self.warm.h_acc = h;
                        self.warm.err_acc = err.max(1e-2);
                        self.warm.have_hist = true;
                        let mut h_new = (h / quot).min(st.h_max);
                        if last && !over && h < h_unclipped {
                            // the step was cut to hit t_end: carry the larger
                            // size the controller allows, not the cut one
                            h_new = h_new.max(h_unclipped.min(h / ratio.max(1.0 / FAC_INC)));
                        } else if self.warm.h_lu == h && (1.0..=1.2).contains(&(h_new / h)) {
                            h_new = h; // keep the LU
                        }
                        let t_new = if last && !over { t_end } else { t + h };
                        // integrand at the step start: the end of the
                        // previous step if this one continues it
                        let g0_known = g0_ok || {
                            let w = &self.warm;
                            w.cont_valid && w.cont_t1 == t && w.cont_y1 == *y
                        };
                        let g_start = if g0_ok { g0 } else { self.warm.gq[3] };
                        self.set_cont(y, &z);
                        let q_start = *quad;
                        if nq > 0 {
                            self.quad_step(sys, t, h, y, &z, quad, nq, &mut gs, fused);
                        }
                        let mut y1 = [0.0; N];
                        for i in 0..N {
                            y1[i] = y[i] + z[2][i];
                        }
                        let cont = self.warm.cont;
                        let c = k.c;
                        let t_start = t;
                        let dense = |tt: f64, out: &mut [f64; N]| {
                            eval_cont(&cont, &c, (tt - t_start) / h, out)
                        };
                        let loc = events.check(sys, t, t_new, &y1, dense, st.event_time_rtol);
                        self.warm.h = h_new;
                        self.warm.first = false;
                        last_rejected = false;
                        jac_fresh = false;
                        if self.warm.theta > st.jac_reuse_theta {
                            self.warm.need_jac = true;
                        }
                        self.warm.cont_valid = false;
                        let t_before = t;
                        let mut f1_next = false;
                        match loc {
                            Some(loc) if over && loc.t > t_end => {
                                // The step went past t_end and has an event
                                // after t_end: take a step cut at t_end
                                // instead (the event is found next call).
                                *quad = q_start;
                                may_overshoot = false;
                            }
                            None if over
                                && qc.on
                                && !self.dense_quad_ok(
                                    &qc,
                                    h,
                                    (t_end - t) / h,
                                    &g_start,
                                    &gs,
                                    &step_dq(&k, h, &gs, nq),
                                    &state_weights(&scale, y, &y1, rtol),
                                ) =>
                            {
                                // The quadratures' dense output is not
                                // accurate enough where the next calls would
                                // read it: take a step cut at t_end instead.
                                *quad = q_start;
                                may_overshoot = false;
                            }
                            Some(loc) => {
                                // truncate the step at the event; the
                                // quadratures from the stage integrands,
                                // consistent with the state there
                                let wq = k.stage_weights((loc.t - t) / h);
                                *quad = q_start;
                                for j in 0..nq {
                                    let acc =
                                        wq[0] * gs[0][j] + wq[1] * gs[1][j] + wq[2] * gs[2][j];
                                    quad[j] += h * acc;
                                }
                                let stop = counter.handle(sys, &loc, y, &st)?;
                                self.stats.events += u64::from(loc.fired.count_ones());
                                t = loc.t;
                                rep.events = counter.total;
                                self.fresh_start(h.min(h_new));
                                events.init(sys, t, y);
                                if let Some(j) = stop {
                                    rep.stopped_by_event = Some(j);
                                    rep.t = t;
                                    self.finish(sys, t, y, quad, have_key);
                                    return Ok(());
                                }
                            }
                            None => {
                                let w = &mut self.warm;
                                w.cont_t0 = t;
                                w.cont_h = h;
                                w.cont_t1 = t_new;
                                w.cont_y1 = y1;
                                w.cont_valid = true;
                                if nq > 0 {
                                    w.gq[1] = gs[0];
                                    w.gq[2] = gs[1];
                                    w.gq[3] = gs[2];
                                    w.gq[0] = g_start;
                                }
                                w.gq0_valid = g0_known;
                                if over {
                                    // keep the step; answer t_end from it
                                    if nq > 0 && !g0_known {
                                        let mut dq = [0.0; MAX_QUAD];
                                        sys.quadrature(t, y, &mut dq[..nq]);
                                        self.warm.gq[0] = dq;
                                        self.warm.gq0_valid = true;
                                    }
                                    self.warm.pend_q0 = q_start;
                                    self.warm.pend_q1 = *quad;
                                    // f and g at the step end for the call
                                    // that resumes it (the last stage is at
                                    // t + 1.0 h = t_new, y1 = y0 + z_3)
                                    self.warm.f_end_valid = f1_ok;
                                    if f1_ok {
                                        self.warm.f_end = f1;
                                        self.warm.g_end = gs[2];
                                    }
                                    self.pending_output(t_end, y, quad, nq);
                                    self.warm.pend = true;
                                    t = t_end;
                                } else {
                                    *y = y1;
                                    // the step ends where its last stage is
                                    // (t + 1.0 h): f there is already known
                                    f1_next = f1_ok && t_new == t + k.c[2] * h;
                                    t = t_new;
                                }
                            }
                        }
                        if t < t_end && t != t_before {
                            if f1_next {
                                f0 = f1;
                                g0 = gs[2];
                                g0_ok = nq > 0;
                            } else {
                                g0_ok =
                                    sys.rhs_and_quadrature(t, y, &mut f0, &mut g0[..nq]) && nq > 0;
                                self.stats.rhs_evals += 1;
                            }
                            if qc.on && !g0_ok {
                                sys.quadrature(t, y, &mut g0[..nq]);
                                g0_ok = true;
                            }
                            if !all_finite(&f0) {
                                return Err(SolverError::NonFinite { t });
                            }
                            if self.warm.first {
                                // after an event: the new mode may start with a
                                // fast transient that the old h would step over
                                let h0 = self.initial_h(y, &f0, &scale, rtol, f64::INFINITY);
                                self.warm.h = self.warm.h.min(h0);
                            }
                        }
                    } else {
                        self.stats.rejected += 1;
                        self.warm.h = if self.warm.first { 0.1 * h } else { h / quot };
                        self.warm.have_hist = false;
                        last_rejected = true;
                    }
                }
            }
        }
        if nq > 0 && !all_finite(&quad[..nq]) {
            return Err(SolverError::NonFinite { t });
        }
        rep.t = t_end;
        self.finish(sys, t_end, y, quad, have_key);
        Ok(())
    }

    /// Records what a successful call returns, for the continuation test of
    /// the next call.
    fn finish<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        quad: &[f64; MAX_QUAD],
        have_key: bool,
    ) {
        let w = &mut self.warm;
        w.ret_valid = have_key && sys.continuation_key(t, &mut w.key);
        w.ret_t = t;
        w.ret_y = *y;
        w.ret_q = *quad;
        if !w.ret_valid {
            w.pend = false;
            w.f_end_valid = false;
        }
    }

    /// State and quadratures at `t` inside the pending step, from its dense
    /// outputs (collocation polynomial; cubic interpolant of the integrands
    /// on the nodes `0, c1, c2, 1`, integrated exactly).
    fn pending_output(&self, t: f64, y: &mut [f64; N], quad: &mut [f64; MAX_QUAD], nq: usize) {
        let w = &self.warm;
        if t == w.cont_t1 {
            *y = w.cont_y1;
            *quad = w.pend_q1;
            return;
        }
        let th = (t - w.cont_t0) / w.cont_h;
        eval_cont(&w.cont, &self.k.c, th, y);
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
    /// (`gs`: integrands at the stages, `g_start` at its start) is within
    /// the tolerance from `theta_a` to the step end, where later calls may
    /// be answered from it. The dense output integrates the quadratic
    /// through the stage integrands (consistent with the state's
    /// collocation polynomial); the cubic that also passes through
    /// `g_start` differs from it by `(g_start - P(0)) l_0(s)`, whose
    /// integral `h (g_start - P(0)) W_0(theta)` is taken as the error.
    /// `W_0` vanishes at 0 and 1 and has its extremes at `c1` and `c2`.
    #[allow(clippy::too_many_arguments)]
    fn dense_quad_ok(
        &self,
        qc: &QuadCtl,
        h: f64,
        theta_a: f64,
        g_start: &[f64; MAX_QUAD],
        gs: &[[f64; MAX_QUAD]; 3],
        dq_step: &[f64; MAX_QUAD],
        ew: &[f64; N],
    ) -> bool {
        let k = &self.k;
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
        qc.norm(&e, dq_step, &self.quad_precision(qc, h, ew)) <= 1.0
    }

    /// Stores the collocation polynomial of the step `y0 -> y0 + z_3` as
    /// Newton divided differences on the nodes `0, c1, c2, 1`.
    fn set_cont(&mut self, y0: &[f64; N], z: &[[f64; N]; 3]) {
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

    /// Adds the quadrature increment of an accepted step with the Radau
    /// weights `b` on the stage values. `gs` holds the integrands at the
    /// stages if `have` (reused from Newton), else they are evaluated there.
    #[allow(clippy::too_many_arguments)]
    fn quad_step<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        y0: &[f64; N],
        z: &[[f64; N]; 3],
        quad: &mut [f64; MAX_QUAD],
        nq: usize,
        gs: &mut [[f64; MAX_QUAD]; 3],
        have: bool,
    ) {
        let b = self.k.a[2];
        let mut acc = [0.0; MAX_QUAD];
        let mut ys = [0.0; N];
        for s in 0..3 {
            if !have {
                for i in 0..N {
                    ys[i] = y0[i] + z[s][i];
                }
                sys.quadrature(t + self.k.c[s] * h, &ys, &mut gs[s][..nq]);
            }
            for j in 0..nq {
                acc[j] += b[s] * gs[s][j];
            }
        }
        for j in 0..nq {
            quad[j] += h * acc[j];
        }
    }

    /// Forgets everything that depends on the rhs (after an event) but keeps
    /// the step size `h`.
    fn fresh_start(&mut self, h: f64) {
        let w = &mut self.warm;
        w.h = h;
        w.jac_valid = false;
        w.need_jac = false;
        w.h_lu = 0.0;
        w.have_hist = false;
        w.faccon = 1.0;
        w.theta = 0.0;
        w.cont_valid = false;
        w.first = true;
    }

    /// Initial step size: 1% of the time scale `|y| / |f|` in the error
    /// weights, limited by `h_max` and the interval.
    fn initial_h(&self, y: &[f64; N], f0: &[f64; N], scale: &[f64; N], rtol: f64, dt: f64) -> f64 {
        if self.settings.h_init > 0.0 {
            return self.settings.h_init.min(self.settings.h_max);
        }
        let mut w = [0.0; N];
        for i in 0..N {
            w[i] = rtol * (scale[i] + y[i].abs());
        }
        let d1 = wrms(f0, &w) * rtol; // ~ relative rate of change, 1/time
        let mut h = if d1 > 0.0 { 0.01 / d1 } else { dt };
        h = h.min(dt).min(self.settings.h_max);
        if h > 0.0 && h.is_finite() { h } else { dt }
    }
}

impl<const N: usize> Integrator<N> for Radau5<N> {
    fn integrate<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y: &mut [f64; N],
        quad: &mut [f64; MAX_QUAD],
        t_end: f64,
    ) -> Result<StepReport, SolverError> {
        check_args(t0, y, t_end, &self.settings)?;
        let mut rep = StepReport {
            t: t0,
            stopped_by_event: None,
            events: 0,
            steps: 0,
            rhs_evals: 0,
            quiescent: false,
        };
        if t_end == t0 {
            return Ok(rep);
        }
        let nq = sys.n_quadratures().min(MAX_QUAD);
        let (continuing, have_key) = self.continuation(sys, t0, y, quad, nq);
        if continuing && self.warm.pend && t_end <= self.warm.cont_t1 {
            // inside the step in progress: answer from its dense output
            // (this cannot fail, so nothing needs saving)
            self.pending_output(t_end, y, quad, nq);
            self.warm.pend = t_end < self.warm.cont_t1;
            self.stats.interpolated += 1;
            rep.t = t_end;
            self.finish(sys, t_end, y, quad, have_key);
            return Ok(rep);
        }
        let saved_warm = self.warm;
        let rhs0 = self.stats.rhs_evals;
        let mut yc = *y;
        let mut qc = *quad;
        let res = self.run(
            sys, t0, &mut yc, &mut qc, t_end, &mut rep, continuing, have_key,
        );
        rep.rhs_evals = self.stats.rhs_evals - rhs0;
        match res {
            Ok(()) => {
                *y = yc;
                *quad = qc;
                Ok(rep)
            }
            Err(e) => {
                self.warm = saved_warm;
                // the LU factors are a deterministic function of (J, h_lu)
                if self.warm.h_lu > 0.0 && !self.decompose(self.warm.h_lu) {
                    self.warm.h_lu = 0.0;
                }
                Err(e)
            }
        }
    }

    fn reset(&mut self) {
        self.warm = Warm::new();
    }

    fn stats(&self) -> &Stats {
        &self.stats
    }

    fn reset_stats(&mut self) {
        self.stats = Stats::default();
    }

    fn settings(&self) -> &Settings {
        &self.settings
    }

    fn settings_mut(&mut self) -> &mut Settings {
        &mut self.settings
    }

    fn save_warm(&self, out: &mut Vec<u64>) {
        let w = &self.warm;
        let mut o = WordWriter(out);
        o.u(MAGIC);
        o.u(N as u64);
        o.f(w.h);
        for r in &w.jac {
            o.fs(r);
        }
        o.b(w.jac_valid);
        o.b(w.need_jac);
        o.f(w.h_lu);
        o.f(w.h_acc);
        o.f(w.err_acc);
        o.b(w.have_hist);
        o.f(w.faccon);
        o.f(w.theta);
        for r in &w.cont {
            o.fs(r);
        }
        o.f(w.cont_h);
        o.f(w.cont_t1);
        o.fs(&w.cont_y1);
        o.b(w.cont_valid);
        o.b(w.first);
        o.f(w.cont_t0);
        for r in &w.gjac {
            o.fs(r);
        }
        o.b(w.gjac_valid);
        for r in &w.gq {
            o.fs(r);
        }
        o.b(w.gq0_valid);
        o.b(w.pend);
        o.fs(&w.pend_q0);
        o.fs(&w.pend_q1);
        o.b(w.ret_valid);
        o.f(w.ret_t);
        o.fs(&w.ret_y);
        o.fs(&w.ret_q);
        o.fs(&w.key);
        o.fs(&w.f_end);
        o.fs(&w.g_end);
        o.b(w.f_end_valid);
    }

    fn restore_warm(&mut self, words: &[u64]) -> Result<(), SolverError> {
        let mut r = WordReader::new(words);
        if r.u()? != MAGIC {
            return Err(SolverError::BadWarmState("not a Radau5 warm state"));
        }
        if r.u()? != N as u64 {
            return Err(SolverError::BadWarmState("state dimension differs"));
        }
        let mut w = Warm::new();
        w.h = r.f()?;
        for row in w.jac.iter_mut() {
            r.fs(row)?;
        }
        w.jac_valid = r.b()?;
        w.need_jac = r.b()?;
        w.h_lu = r.f()?;
        w.h_acc = r.f()?;
        w.err_acc = r.f()?;
        w.have_hist = r.b()?;
        w.faccon = r.f()?;
        w.theta = r.f()?;
        for row in w.cont.iter_mut() {
            r.fs(row)?;
        }
        w.cont_h = r.f()?;
        w.cont_t1 = r.f()?;
        r.fs(&mut w.cont_y1)?;
        w.cont_valid = r.b()?;
        w.first = r.b()?;
        w.cont_t0 = r.f()?;
        for row in w.gjac.iter_mut() {
            r.fs(row)?;
        }
        w.gjac_valid = r.b()?;
        for row in w.gq.iter_mut() {
            r.fs(row)?;
        }
        w.gq0_valid = r.b()?;
        w.pend = r.b()?;
        r.fs(&mut w.pend_q0)?;
        r.fs(&mut w.pend_q1)?;
        w.ret_valid = r.b()?;
        w.ret_t = r.f()?;
        r.fs(&mut w.ret_y)?;
        r.fs(&mut w.ret_q)?;
        r.fs(&mut w.key)?;
        r.fs(&mut w.f_end)?;
        r.fs(&mut w.g_end)?;
        w.f_end_valid = r.b()?;
        r.finish()?;
        if w.pend && !(w.cont_valid && w.cont_h > 0.0) {
            return Err(SolverError::BadWarmState("pending step without polynomial"));
        }
        let saved = (self.warm, self.fac, self.stats);
        self.warm = w;
        if w.h_lu > 0.0 {
            if !w.jac_valid {
                self.warm = saved.0;
                return Err(SolverError::BadWarmState("LU without Jacobian"));
            }
            // LU factors are a deterministic function of (J, h_lu)
            if !self.decompose(w.h_lu) {
                (self.warm, self.fac, self.stats) = saved;
                return Err(SolverError::BadWarmState("singular iteration matrix"));
            }
        }
        Ok(())
    }
}

/// Error weights `rtol (scale_i + max(|y0_i|, |y1_i|))` of a step.
fn state_weights<const N: usize>(
    scale: &[f64; N],
    y0: &[f64; N],
    y1: &[f64; N],
    rtol: f64,
) -> [f64; N] {
    let mut w = [0.0; N];
    for i in 0..N {
        w[i] = rtol * (scale[i] + y0[i].abs().max(y1[i].abs()));
    }
    w
}

/// The Radau quadrature increment `h sum_j b_j g(Y_j)` of a step.
fn step_dq(k: &RadauCoeffs, h: f64, gs: &[[f64; MAX_QUAD]; 3], nq: usize) -> [f64; MAX_QUAD] {
    let mut dq = [0.0; MAX_QUAD];
    for j in 0..nq {
        dq[j] = h * (k.a[2][0] * gs[0][j] + k.a[2][1] * gs[1][j] + k.a[2][2] * gs[2][j]);
    }
    dq
}

/// Validates the common `integrate` arguments.
pub(crate) fn check_args<const N: usize>(
    t0: f64,
    y: &[f64; N],
    t_end: f64,
    st: &Settings,
) -> Result<(), SolverError> {
    if !t0.is_finite() || !t_end.is_finite() {
        return Err(SolverError::InvalidInput("t0 and t_end must be finite"));
    }
    if t_end < t0 {
        return Err(SolverError::InvalidInput("t_end < t0"));
    }
    if !all_finite(y) {
        return Err(SolverError::InvalidInput("y is not finite"));
    }
    if !(st.rtol > 0.0 && st.rtol < 1.0) {
        return Err(SolverError::InvalidInput("rtol must be in (0, 1)"));
    }
    if st.h_max.is_nan() || st.h_max <= 0.0 {
        return Err(SolverError::InvalidInput("h_max must be > 0"));
    }
    Ok(())
}
