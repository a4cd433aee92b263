//! The stage equations of a step, solved by simplified Newton iteration on
//! the transformed system (Hairer & Wanner, Section IV.8): with
//! `A^{-1} = T Lambda T^{-1}` the `3N x 3N` system splits into one real
//! `N x N` system with `gamma/h I - J` and one complex system with
//! `(alpha + i beta)/h I - J`, both LU-decomposed once per `(J, h)`.

use super::quadrature::QuadCtl;
use super::{CallCtx, Point, Radau5, StepValues};
use crate::checks::all_finite;
use crate::linalg::{C64, SparseLead, lu_after_sparse, solve_complex, solve_real};
use crate::radau_coeffs::RadauCoeffs;
use crate::system::OdeSystem;

/// The LU of step `h_lu` is reused for a step `h` if `|h/h_lu - 1|` is below
/// this (the residual always uses the true `h`, so this only slows Newton by
/// a contraction of about this size).
const LU_REUSE_RATIO: f64 = 1e-3;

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

/// LU factors of `gamma/h_lu I - J` and `(alpha + i beta)/h_lu I - J`; always
/// consistent with `Warm::{jac, h_lu}` (recomputed deterministically).
///
/// Both matrices are factored with their rows and columns in the elimination order of the
/// Jacobian's [`Structure`].
#[derive(Clone, Copy, Debug)]
pub(super) struct Factors<const N: usize> {
    e1: [[f64; N]; N],
    p1: [usize; N],
    e2: [[C64; N]; N],
    p2: [usize; N],
    /// The structure the matrices were factored with.
    structure: Structure<N>,
}

impl<const N: usize> Factors<N> {
    /// Factors of no matrix yet (`Warm::h_lu == 0`).
    pub(super) fn new() -> Self {
        Self {
            e1: [[0.0; N]; N],
            p1: [0; N],
            e2: [[C64::default(); N]; N],
            p2: [0; N],
            structure: Structure::dense(),
        }
    }

    /// Solves `(gamma/h_lu I - J) x = b` in place.
    #[inline]
    pub(super) fn solve_real(&self, b: &mut [f64; N]) {
        if !self.structure.permuted {
            return solve_real(&self.e1, &self.p1, b);
        }
        let mut x = self.gather(b);
        solve_real(&self.e1, &self.p1, &mut x);
        self.scatter(&x, b);
    }

    /// Solves `((alpha + i beta)/h_lu I - J) x = re + i im` in place.
    #[inline]
    fn solve_complex(&self, re: &mut [f64; N], im: &mut [f64; N]) {
        if !self.structure.permuted {
            return solve_complex(&self.e2, &self.p2, re, im);
        }
        let (mut xr, mut xi) = (self.gather(re), self.gather(im));
        solve_complex(&self.e2, &self.p2, &mut xr, &mut xi);
        self.scatter(&xr, re);
        self.scatter(&xi, im);
    }

    /// `v` in the order of the factors.
    #[inline]
    fn gather(&self, v: &[f64; N]) -> [f64; N] {
        std::array::from_fn(|q| v[self.structure.order[q]])
    }

    /// `x`, in the order of the factors, back into `v`.
    #[inline]
    fn scatter(&self, x: &[f64; N], v: &mut [f64; N]) {
        for q in 0..N {
            v[self.structure.order[q]] = x[q];
        }
    }
}

/// The elimination order of the iteration matrices `c I - J` of one Jacobian `J`: first its
/// [`sparse_rows`] by index, then the others. The first ones are the [`SparseLead`] of the
/// permuted matrices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Structure<const N: usize> {
    /// `order[q]`: the row (and column) of `J` at position `q` of the factors.
    order: [usize; N],
    /// The sparse leading rows, in positions of `order`.
    lead: SparseLead<N>,
    /// `order` is not the identity.
    permuted: bool,
}

impl<const N: usize> Structure<N> {
    /// The identity order without sparse rows: right for any Jacobian.
    fn dense() -> Self {
        Self {
            order: std::array::from_fn(|i| i),
            lead: SparseLead::none(),
            permuted: false,
        }
    }

    /// The structure of `j`, whose [`sparse_rows`] are `rows`.
    fn of(j: &[[f64; N]; N], rows: u64) -> Self {
        let mut st = Self::dense();
        if rows == 0 {
            return st;
        }
        if rows & rows.wrapping_add(1) != 0 {
            // not the first rows: move them to the front
            let mut q = 0;
            for want in [true, false] {
                for r in 0..N {
                    if (rows & (1 << r) != 0) == want {
                        st.order[q] = r;
                        q += 1;
                    }
                }
            }
            st.permuted = true;
        }
        st.lead.n = rows.count_ones() as usize;
        for q in 0..st.lead.n {
            let r = st.order[q];
            if let Some(c) = (0..N).find(|&c| c != r && j[r][c] != 0.0) {
                st.lead.col[q] = st.order.iter().position(|&o| o == c).unwrap_or(N);
            }
        }
        st
    }
}

/// The rows of `j` (bit `r` for row `r`) that are zero but for at most one entry off the
/// diagonal, in a column that is not such a row itself: the kinematic row `dx/dt = v` of a
/// moving spool, both rows of a spool at rest. None above 64 states.
pub(super) fn sparse_rows<const N: usize>(j: &[[f64; N]; N]) -> u64 {
    if N > 64 {
        return 0;
    }
    // bit c of nz[r]: j[r][c] != 0
    let mut nz = [0u64; N];
    for r in 0..N {
        for c in 0..N {
            nz[r] |= u64::from(j[r][c] != 0.0) << c;
        }
    }
    let mut sparse = 0u64;
    for (r, &m) in nz.iter().enumerate() {
        // no diagonal entry, at most one other
        if m & (1 << r) == 0 && m & m.wrapping_sub(1) == 0 {
            sparse |= 1 << r;
        }
    }
    let mut rows = 0u64;
    for (r, &m) in nz.iter().enumerate() {
        if sparse & (1 << r) != 0 && m & sparse == 0 {
            rows |= 1 << r;
        }
    }
    rows
}

/// How hard a step attempt tries, from the history of the step it retries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Effort {
    /// After an accepted step: one error estimate.
    Routine,
    /// The first step after a start or an event, or after a rejection: an
    /// error estimate that rejects is refined with one more rhs (it damps
    /// the stiff components the first one leaves too large).
    Careful,
    /// After two consecutive Newton failures of this step: also Newton from
    /// zero, 4x the iterations, and no giving up on the predicted
    /// convergence. Newton may contract slowly for any `h` where the rhs is
    /// not smooth (orifice square roots near zero pressure drop).
    Rescue,
}

impl Effort {
    /// The most Newton iterations of the attempt.
    fn max_iterations(self, max_newton_iters: u32) -> u32 {
        if self == Self::Rescue {
            4 * max_newton_iters.max(1)
        } else {
            max_newton_iters.max(1)
        }
    }

    /// Whether an error estimate that rejects is refined.
    pub(super) fn refines_estimate(self) -> bool {
        self != Self::Routine
    }
}

/// Newton stops when the predicted remaining error is below this times the
/// tolerance (0.03 measured cheaper than RADAU5's `min(0.03, sqrt(rtol))` at
/// equal accuracy, DESIGN.md).
fn newton_tolerance(rtol: f64) -> f64 {
    (10.0 * f64::EPSILON / rtol).max(0.03)
}

/// The state of one simplified-Newton iteration.
struct Iteration<const N: usize> {
    /// Transformed stage increments `W = T^{-1} Z`.
    w: [[f64; N]; 3],
    /// Stage increments before the last update.
    z_prev: [[f64; N]; 3],
    /// `f` at the stages of the current iterate.
    fs: [[f64; N]; 3],
    /// Convergence-rate factor `theta / (1 - theta)`.
    faccon: f64,
    /// Contraction factor.
    theta: f64,
    thq_old: f64,
    /// Norm of the last update.
    dyn_old: f64,
    /// Updates applied.
    newt: u32,
    /// The iterate is converged by prediction and its stages are being
    /// evaluated to measure the next update (quadrature control).
    measuring: bool,
}

impl<const N: usize> Iteration<N> {
    fn new(z: &[[f64; N]; 3], k: &RadauCoeffs, faccon: f64, theta: f64) -> Self {
        let mut w = [[0.0; N]; 3];
        for s in 0..3 {
            for i in 0..N {
                w[s][i] = k.ti[s][0] * z[0][i] + k.ti[s][1] * z[1][i] + k.ti[s][2] * z[2][i];
            }
        }
        Self {
            w,
            z_prev: *z,
            fs: [[0.0; N]; 3],
            faccon: faccon.max(f64::EPSILON).powf(0.8),
            theta,
            thq_old: 1.0,
            dyn_old: 1.0,
            newt: 0,
            measuring: false,
        }
    }

    /// Evaluates `f` (and, where they come with it, the integrands) at the
    /// stages `y0 + z_s`; while measuring, the integrands are evaluated in
    /// any case. Returns whether `gs` holds the integrands of all stages.
    #[inline]
    fn evaluate_stages<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        k: &RadauCoeffs,
        p: &Point<N>,
        step: &mut StepValues<N>,
        nq: usize,
    ) -> bool {
        let mut fused = nq > 0;
        let mut ys = [0.0; N];
        for s in 0..3 {
            for i in 0..N {
                ys[i] = p.y[i] + step.z[s][i];
            }
            let ts = p.t + k.c[s] * step.h;
            fused &= sys.rhs_and_quadrature(ts, &ys, &mut self.fs[s], &mut step.gs[s][..nq]);
            if self.measuring && !fused {
                sys.quadrature(ts, &ys, &mut step.gs[s][..nq]);
            }
        }
        fused | self.measuring
    }

    /// The Newton update in transformed coordinates: the residual
    /// `T^{-1} F - (Lambda/h) W` solved with the real and complex LU.
    #[inline]
    fn update(&self, k: &RadauCoeffs, fac: &Factors<N>, ih: f64) -> [[f64; N]; 3] {
        let (gh, ah, bh) = (k.gamma * ih, k.alpha * ih, k.beta * ih);
        let (fs, w) = (&self.fs, &self.w);
        let mut r1 = [0.0; N];
        let mut r2 = [0.0; N];
        let mut r3 = [0.0; N];
        for i in 0..N {
            let tf =
                |s: usize| k.ti[s][0] * fs[0][i] + k.ti[s][1] * fs[1][i] + k.ti[s][2] * fs[2][i];
            r1[i] = tf(0) - gh * w[0][i];
            r2[i] = tf(1) - (ah * w[1][i] - bh * w[2][i]);
            r3[i] = tf(2) - (bh * w[1][i] + ah * w[2][i]);
        }
        fac.solve_real(&mut r1);
        fac.solve_complex(&mut r2, &mut r3);
        [r1, r2, r3]
    }

    /// Updates the contraction estimate with the norm `dyno` of the new
    /// update; `Err(hfac)` if Newton diverges or is predicted not to
    /// converge within `maxit` iterations (not in rescue).
    #[inline]
    fn observe(&mut self, dyno: f64, maxit: u32, kappa: f64, effort: Effort) -> Result<(), f64> {
        if self.newt >= 1 {
            let thq = dyno / self.dyn_old;
            self.theta = if self.newt == 1 {
                thq
            } else {
                (thq * self.thq_old).sqrt()
            };
            self.thq_old = thq;
            let theta = self.theta;
            if theta < 0.99 {
                self.faccon = theta / (1.0 - theta);
                let rem = maxit.saturating_sub(1 + self.newt) as i32;
                let dyth = self.faccon * dyno * theta.powi(rem) / kappa;
                if dyth >= 1.0 && effort != Effort::Rescue {
                    let qnewt = dyth.clamp(1e-4, 20.0);
                    return Err(0.8 * qnewt.powf(-1.0 / (4.0 + f64::from(rem))));
                }
            } else {
                return Err(0.5);
            }
        }
        self.dyn_old = dyno.max(f64::EPSILON);
        Ok(())
    }

    /// Applies the update `dw` to `W` and the stage increments `z = T W`.
    #[inline]
    fn apply(&mut self, dw: &[[f64; N]; 3], k: &RadauCoeffs, z: &mut [[f64; N]; 3]) {
        for s in 0..3 {
            for i in 0..N {
                self.w[s][i] += dw[s][i];
            }
        }
        self.z_prev = *z;
        for s in 0..3 {
            for i in 0..N {
                z[s][i] =
                    k.t[s][0] * self.w[0][i] + k.t[s][1] * self.w[1][i] + k.t[s][2] * self.w[2][i];
            }
        }
        self.newt += 1;
    }
}

/// RMS of the update `dw` with the reciprocal weights `isc`.
#[inline]
fn update_norm<const N: usize>(dw: &[[f64; N]; 3], isc: &[f64; N]) -> f64 {
    let mut ss = 0.0;
    for i in 0..N {
        let q = isc[i];
        ss += (dw[0][i] * q).powi(2) + (dw[1][i] * q).powi(2) + (dw[2][i] * q).powi(2);
    }
    (ss / (3 * N) as f64).sqrt()
}

impl<const N: usize> Radau5<N> {
    /// Decomposes both iteration matrices for step `h` from `warm.jac`.
    pub(super) fn decompose(&mut self, h: f64) -> bool {
        let g = self.k.gamma / h;
        let (ar, ai) = (self.k.alpha / h, self.k.beta / h);
        let j = &self.warm.jac;
        let st = Structure::of(j, self.warm.sparse_rows);
        let fac = &mut self.fac;
        fac.structure = st;
        if st.permuted {
            for (r, &jr) in st.order.iter().enumerate() {
                for (c, &jc) in st.order.iter().enumerate() {
                    fac.e1[r][c] = -j[jr][jc];
                    fac.e2[r][c] = C64::new(-j[jr][jc], 0.0);
                }
            }
        } else {
            for r in 0..N {
                for c in 0..N {
                    fac.e1[r][c] = -j[r][c];
                    fac.e2[r][c] = C64::new(-j[r][c], 0.0);
                }
            }
        }
        for r in 0..N {
            fac.e1[r][r] += g;
            fac.e2[r][r].re += ar;
            fac.e2[r][r].im = ai;
        }
        self.stats.lu_decomps += 1;
        let ok = lu_after_sparse(&mut fac.e1, &mut fac.p1, &st.lead).is_ok()
            && lu_after_sparse(&mut fac.e2, &mut fac.p2, &st.lead).is_ok();
        self.warm.h_lu = if ok { h } else { 0.0 };
        ok
    }

    /// Makes the iteration matrices ready for a step `h`: the last LU if its
    /// step size is close enough, else a new one. False if singular.
    pub(super) fn iteration_matrices(&mut self, h: f64) -> bool {
        let h_lu = self.warm.h_lu;
        (h_lu > 0.0 && (h / h_lu - 1.0).abs() <= LU_REUSE_RATIO) || self.decompose(h)
    }

    /// Newton starting values: the collocation polynomial of the last step
    /// extrapolated, if this step continues it; else zero (and in rescue).
    fn starting_values(&self, p: &Point<N>, effort: Effort, step: &mut StepValues<N>) {
        let (k, w) = (&self.k, &self.warm);
        let y0 = &p.y;
        if effort != Effort::Rescue
            && w.cont_valid
            && w.cont_t1 == p.t
            && w.cont_y1 == *y0
            && w.cont_h > 0.0
        {
            let r = step.h / w.cont_h;
            let mut y = [0.0; N];
            for s in 0..3 {
                self.eval_cont(1.0 + k.c[s] * r, &mut y);
                for i in 0..N {
                    step.z[s][i] = y[i] - y0[i];
                }
            }
        } else {
            step.z = [[0.0; N]; 3];
        }
    }

    /// Solves the stage equations of the step `step.h` from `p` for the
    /// stage increments `step.z`. `Err(hfac)`: Newton failed (divergence,
    /// slow convergence, NaN), retry with `h * hfac`.
    ///
    /// With quadrature control (`qc.on`) the Newton norm includes the
    /// quadratures, and on success `step.gs` holds the integrands at the
    /// converged stages (and `step.f1` the rhs at the last stage if
    /// `step.f1_ok`). The iteration then ends on the predicted convergence
    /// alone only if the last update was small enough for the integrands to
    /// be carried to the new stages ([`QUAD_CARRY_DW`]). Otherwise the new
    /// stages are evaluated (the quadratures need their integrands there,
    /// and a fused system gives f with them: f at the last stage is f at the
    /// step end, the next step's f0) and the next update is solved for: a
    /// measured, not predicted, Newton error. A rate carried over from a
    /// quiet phase into an input jump once let one iteration be accepted
    /// with a quadrature error of 170 tolerances. The stages are accepted as
    /// they are (so the integrands are the ones at the accepted stages) if
    /// that update is below the Newton tolerance; else it is applied as a
    /// normal iteration.
    pub(super) fn solve_stages<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        p: &Point<N>,
        effort: Effort,
        ctx: &CallCtx<N>,
        step: &mut StepValues<N>,
    ) -> Result<(), f64> {
        let k = &self.k;
        let qc: &QuadCtl = &ctx.qc;
        let maxit = effort.max_iterations(self.settings.max_newton_iters);
        // reciprocal Newton weights (no division in the iteration)
        let mut isc = [0.0; N];
        for i in 0..N {
            isc[i] = 1.0 / (ctx.rtol * (ctx.scale[i] + p.y[i].abs()));
        }
        let ih = 1.0 / step.h;
        let kappa = newton_tolerance(ctx.rtol);
        // the quadratures in the Newton norm: the update of the stage values
        // carried to the quadrature increment through d g / d y
        let newton_q = qc.on && self.warm.gjac_valid;
        self.starting_values(p, effort, step);
        let mut it = Iteration::new(&step.z, k, self.warm.faccon, self.warm.theta);
        loop {
            if it.newt >= maxit && !it.measuring {
                return Err(0.5);
            }
            let fused = it.evaluate_stages(sys, k, p, step, qc.nq);
            self.stats.rhs_evals += 3;
            self.stats.newton_iters += 1;
            if !it.fs.iter().all(|f| all_finite(f)) {
                return Err(0.5);
            }
            let dw = it.update(k, &self.fac, ih);
            let mut dyno = update_norm(&dw, &isc);
            if newton_q {
                dyno = dyno.max(self.quad_newton_norm(qc, step.h, &dw, &step.gs, fused));
            }
            if !dyno.is_finite() {
                return Err(0.5);
            }
            if it.measuring {
                if dyno <= kappa {
                    break;
                }
                it.measuring = false;
            }
            it.observe(dyno, maxit, kappa, effort)?;
            it.apply(&dw, k, &mut step.z);
            if it.faccon * dyno <= kappa {
                if qc.on && !(fused && newton_q && dyno <= QUAD_CARRY_DW) {
                    it.measuring = true;
                } else {
                    break;
                }
            }
        }
        self.warm.faccon = it.faccon;
        self.warm.theta = if it.newt == 1 { 0.0 } else { it.theta };
        step.newt = it.newt;
        // The integrands at the converged stages (quadrature control only;
        // otherwise `quad_step` evaluates them): from the measuring
        // evaluation, or carried from the last iterate with d g / d y.
        step.f1_ok = false;
        if qc.on {
            if it.measuring {
                step.f1 = it.fs[2];
                step.f1_ok = true;
            } else {
                self.carry_quad(&mut step.gs, &step.z, &it.z_prev, qc.nq);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Settings;

    /// A spool's rows `[x, v]` and a chamber pressure `p`, in the order `idx` gives them
    /// (`idx[0]`: the index of `x`, and so on); `moving` selects `dx/dt = v` or a spool at rest.
    fn spool_jacobian(idx: [usize; 3], moving: bool) -> [[f64; 3]; 3] {
        let [x, v, p] = idx;
        let mut j = [[0.0; 3]; 3];
        if moving {
            j[x][v] = 1.0;
            j[v][x] = -4.5e6;
            j[v][v] = 6.8e2;
            j[v][p] = 3.3e-3;
        }
        j[p][x] = -5.0e15;
        j[p][v] = -8.2e10;
        j[p][p] = -2.7e5;
        j
    }

    #[test]
    fn sparse_rows_are_kinematic_or_held_rows() {
        assert_eq!(sparse_rows(&spool_jacobian([0, 1, 2], true)), 0b001);
        assert_eq!(sparse_rows(&spool_jacobian([2, 0, 1], true)), 0b100);
        assert_eq!(sparse_rows(&spool_jacobian([0, 1, 2], false)), 0b011);
        // x' = v, v' = -x: each row points at the other, so neither leads
        assert_eq!(sparse_rows(&[[0.0, 1.0], [-1.0, 0.0]]), 0);
        // a diagonal entry makes a row dense
        assert_eq!(sparse_rows(&[[1.0, 1.0], [2.0, 3.0]]), 0);
    }

    #[test]
    fn structure_puts_sparse_rows_first() {
        let j = spool_jacobian([2, 0, 1], true);
        let st = Structure::of(&j, sparse_rows(&j));
        assert_eq!(st.order, [2, 0, 1]);
        assert!(st.permuted);
        assert_eq!(st.lead.n, 1);
        // the one entry of row x is in column v, at position 1 of the order
        assert_eq!(st.lead.col[0], 1);
        let at_rest = spool_jacobian([0, 1, 2], false);
        let st = Structure::of(&at_rest, sparse_rows(&at_rest));
        assert_eq!((st.order, st.lead.n, st.permuted), ([0, 1, 2], 2, false));
        assert_eq!(&st.lead.col[..2], &[3, 3]);
    }

    /// The componentwise backward error of `x` as a solution of `m x = b`:
    /// `max_i |m x - b|_i / (|m| |x| + |b|)_i`.
    fn backward_error<const N: usize>(m: &[[C64; N]; N], x: &[C64; N], b: &[C64; N]) -> f64 {
        (0..N)
            .map(|i| {
                let (mut r, mut size) = (C64::new(-b[i].re, -b[i].im), b[i].abs1());
                for j in 0..N {
                    let p = m[i][j] * x[j];
                    r = C64::new(r.re + p.re, r.im + p.im);
                    size += m[i][j].abs1() * x[j].abs1();
                }
                r.abs1() / size
            })
            .fold(0.0, f64::max)
    }

    /// Solves `(gamma/h I - J) x = b` and the complex system with the factors of `j` and
    /// checks the solutions' backward errors against the unfactored matrices.
    fn check_factors(j: [[f64; 3]; 3], h: f64) {
        let mut s = Radau5::<3>::new(Settings::default());
        s.warm.set_jac(j);
        assert!(s.decompose(h));
        let shifted = |d: C64| -> [[C64; 3]; 3] {
            std::array::from_fn(|r| {
                std::array::from_fn(|c| {
                    let on = if r == c { d } else { C64::default() };
                    C64::new(on.re - j[r][c], on.im)
                })
            })
        };
        let real = shifted(C64::new(s.k.gamma / h, 0.0));
        let complex = shifted(C64::new(s.k.alpha / h, s.k.beta / h));
        let (b, bi) = ([1e-7, -2e-4, 3e3], [2e-6, 5e-3, -1e2]);
        let mut x = b;
        s.fac.solve_real(&mut x);
        let (mut re, mut im) = (b, bi);
        s.fac.solve_complex(&mut re, &mut im);
        let c = |re: [f64; 3], im: [f64; 3]| -> [C64; 3] {
            std::array::from_fn(|i| C64::new(re[i], im[i]))
        };
        let e_real = backward_error(&real, &c(x, [0.0; 3]), &c(b, [0.0; 3]));
        let e_complex = backward_error(&complex, &c(re, im), &c(b, bi));
        // The sparse rows pivot on the shift, not on the largest entry of their column: on
        // these matrices, whose entries span 20 decades, the backward error reaches 3.3e-10
        // (the dense factorisation with partial pivoting: 1.5e-14). The simplified Newton
        // iteration stops at updates of 1e-3 tolerance units and the error estimate needs a
        // few digits, so neither can see this.
        assert!(
            e_real < 1e-9 && e_complex < 1e-9,
            "{e_real:e} {e_complex:e} at h {h:e}"
        );
    }

    #[test]
    fn factors_with_sparse_rows_solve_in_the_original_order() {
        for h in [1e-8, 1e-5, 1e-3] {
            check_factors(spool_jacobian([0, 1, 2], true), h);
            check_factors(spool_jacobian([2, 0, 1], true), h);
            check_factors(spool_jacobian([1, 2, 0], false), h);
        }
    }
}
