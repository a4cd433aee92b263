//! Radau IIA, 3 stages, order 5 (stiffly accurate, L-stable), in the style of
//! Hairer & Wanner's RADAU5 (Solving Ordinary Differential Equations II,
//! Section IV.8). One step from `(t0, y0)` with size `h`:
//!
//! 1. the stage equations by simplified Newton on the transformed system,
//!    one real and one complex `N x N` LU ([`newton`]);
//! 2. the embedded error estimate filtered by `(gamma/h I - J)^{-1}`
//!    ([`error`]), with the quadratures' own estimate under quadrature
//!    control ([`quadrature`]);
//! 3. the predictive step-size controller ([`control`]);
//! 4. on acceptance: the quadratures, events located on the collocation
//!    dense output ([`dense`], [`crate::events`]), and the next step's start
//!    ([`step`]).
//!
//! Jacobian, LU and step size are reused across steps and calls
//! ([`state`]); a call that continues the previous one resumes its step in
//! progress ([`continuation`]).

mod continuation;
mod control;
mod dense;
mod error;
mod jacobian;
mod newton;
mod quadrature;
mod state;
mod step;

use crate::checks::{all_finite, is_quiescent};
use crate::events::{EventCounter, EventTracker};
use crate::integrator::{Call, Integrator};
use crate::radau_coeffs::RadauCoeffs;
use crate::system::{MAX_QUAD, OdeSystem};
use crate::types::{Settings, SolverError, Stats, StepReport};
use continuation::{Answered, CallLink};
use newton::Factors;
use quadrature::QuadCtl;
use state::Warm;

/// Tolerance used for the error estimate and Newton weights for a user
/// `rtol`. The identity: RADAU5's `0.1 rtol^(2/3)` transformation was measured
/// to let errors at communication points reach ~10 rtol on the stiff linear
/// bench (DESIGN.md), so the plain value is used.
fn internal_rtol(rtol: f64) -> f64 {
    rtol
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
    /// What [`undo_last_call`](Self::undo_last_call) reverts.
    undo: CallUndo<N>,
}

/// What the last `integrate` call changed, for [`Radau5::undo_last_call`]: a call that
/// steps copies the warm state and counters once (the copy its own error path restores
/// from), a call answered from the pending step records the few fields that changes.
#[derive(Clone, Copy, Debug)]
struct CallUndo<const N: usize> {
    kind: UndoKind,
    /// Before the last call, if it stepped.
    stepped: Checkpoint<N>,
    /// Before the last call, if it was answered from the pending step.
    answered: Answered<N>,
}

/// Which record of [`CallUndo`] holds the state before the last call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum UndoKind {
    /// No call since [`Radau5::forget_undo`], or it was undone.
    Nothing,
    /// In [`CallUndo::stepped`].
    Stepped,
    /// In [`CallUndo::answered`].
    Answered,
}

/// What [`Radau5::rollback`] needs to put a solver back where
/// [`Radau5::checkpoint`] found it: the warm state and the counters, not the
/// LU factors (a deterministic function of the Jacobian and `h_lu`) nor the
/// constants and settings (which no call changes). Half the size of the
/// solver, for a caller that copies it before every call it may undo.
#[derive(Clone, Copy, Debug)]
pub struct Checkpoint<const N: usize> {
    warm: Warm<N>,
    stats: Stats,
}

/// What holds for a whole `integrate` call.
struct CallCtx<const N: usize> {
    /// The system's nominal sizes ([`OdeSystem::scale`]).
    scale: [f64; N],
    /// Tolerance of the error estimate and the Newton weights.
    rtol: f64,
    /// Number of quadratures.
    nq: usize,
    /// Their error control.
    qc: QuadCtl,
    /// End of the call.
    t_end: f64,
}

impl<const N: usize> CallCtx<N> {
    fn new<S: OdeSystem<N> + ?Sized>(
        sys: &S,
        st: &Settings,
        t_end: f64,
    ) -> Result<Self, SolverError> {
        let rtol = internal_rtol(st.rtol);
        let nq = sys.n_quadratures().min(MAX_QUAD);
        let scale = sys.scale();
        if !scale.iter().all(|s| s.is_finite() && *s > 0.0) {
            return Err(SolverError::InvalidInput("scale() must be finite and > 0"));
        }
        let qc = QuadCtl::new(nq, sys.quadrature_scale(), rtol)?;
        Ok(Self {
            scale,
            rtol,
            nq,
            qc,
            t_end,
        })
    }
}

/// Where the next step starts: time, state, quadratures, and `f` and the
/// quadrature integrands there.
#[derive(Clone, Copy, Debug)]
struct Point<const N: usize> {
    t: f64,
    y: [f64; N],
    quad: [f64; MAX_QUAD],
    /// `f(t, y)`.
    f0: [f64; N],
    /// The integrands `g(t, y)`, valid if `g0_ok`.
    g0: [f64; MAX_QUAD],
    g0_ok: bool,
}

/// The values of one step attempt.
#[derive(Clone, Copy, Debug)]
struct StepValues<const N: usize> {
    /// Step size.
    h: f64,
    /// Stage increments `z_s = Y_s - y0`.
    z: [[f64; N]; 3],
    /// Quadrature integrands at the stages.
    gs: [[f64; MAX_QUAD]; 3],
    /// `f` at the last stage (`t + h`, `y0 + z_3`), valid if `f1_ok`: it is
    /// `f` at the step end (stiffly accurate).
    f1: [f64; N],
    f1_ok: bool,
    /// Newton iterations it took.
    newt: u32,
    /// Error norm (`< 1`: accepted).
    err: f64,
}

/// `f` and the quadrature integrands at the end of a step, known from its
/// last stage (or, after a quiescent interval, from its start).
type EndRates<const N: usize> = ([f64; N], [f64; MAX_QUAD]);

/// Where a step ends relative to the end of the call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum StepEnd {
    /// Before `t_end`.
    Inside,
    /// Exactly at `t_end` (cut to end there).
    AtEnd,
    /// Past `t_end`, which is answered from the step's dense output.
    PastEnd,
}

/// The size of the next step attempt.
#[derive(Clone, Copy, Debug)]
struct Plan {
    h: f64,
    /// The size the controller asked for, before a cut at `t_end`.
    h_unclipped: f64,
    end: StepEnd,
}

/// The progress of one `integrate` call.
struct Progress {
    link: CallLink,
    rep: StepReport,
    events: EventTracker,
    counter: EventCounter,
    /// Step attempts in this call.
    steps: u64,
    /// Consecutive failed attempts (Newton or singular matrix).
    failures: u32,
    /// The last attempt was rejected (error test or failure).
    last_rejected: bool,
    /// The Jacobian was computed at the current step start.
    jac_fresh: bool,
    /// Steps may go past `t_end` (answered from the dense output) only when
    /// calls are seen to continue each other; otherwise the last step is cut
    /// to end at `t_end`.
    may_overshoot: bool,
}

impl<const N: usize> Radau5<N> {
    /// Creates a solver with the given settings.
    pub fn new(settings: Settings) -> Self {
        Self {
            settings,
            k: RadauCoeffs::new(),
            stats: Stats::default(),
            warm: Warm::new(),
            fac: Factors::new(),
            undo: CallUndo {
                kind: UndoKind::Nothing,
                stepped: Checkpoint {
                    warm: Warm::new(),
                    stats: Stats::default(),
                },
                answered: Answered::default(),
            },
        }
    }

    /// The solver's state between calls, for [`rollback`](Self::rollback).
    pub fn checkpoint(&self) -> Checkpoint<N> {
        Checkpoint {
            warm: self.warm,
            stats: self.stats,
        }
    }

    /// [`checkpoint`](Self::checkpoint) into `cp` (one copy, into storage the caller keeps).
    pub fn checkpoint_into(&self, cp: &mut Checkpoint<N>) {
        cp.warm = self.warm;
        cp.stats = self.stats;
    }

    /// Puts the solver back to `cp`: later calls give bit-identical results
    /// to calls made right after the checkpoint. The LU factors are
    /// recomputed only if the Jacobian or `h_lu` differ from the current ones.
    pub fn rollback(&mut self, cp: &Checkpoint<N>) {
        let same_lu = self.warm.h_lu == cp.warm.h_lu && self.warm.jac == cp.warm.jac;
        self.warm = cp.warm;
        if self.warm.h_lu > 0.0 && !same_lu && !self.decompose(self.warm.h_lu) {
            self.warm.h_lu = 0.0;
        }
        self.stats = cp.stats;
    }

    /// Nothing to undo until the next `integrate` call (a call refused by the argument
    /// checks is not recorded, so a caller that may undo calls this first).
    pub fn forget_undo(&mut self) {
        self.undo.kind = UndoKind::Nothing;
    }

    /// Puts the solver back where it was before the last `integrate` call since
    /// [`forget_undo`](Self::forget_undo), successful or not, counters included: later
    /// calls give bit-identical results to calls made instead of it. Does nothing if there
    /// is no such call. Cheaper than a [`checkpoint`](Self::checkpoint) before every call:
    /// a call that steps copies its warm state once anyway, and a call answered from the
    /// pending step changes only a few fields.
    pub fn undo_last_call(&mut self) {
        match self.undo.kind {
            UndoKind::Nothing => {}
            UndoKind::Stepped => {
                let cp = self.undo.stepped;
                self.rollback(&cp);
            }
            UndoKind::Answered => {
                let a = self.undo.answered;
                a.restore(&mut self.warm, &mut self.stats);
            }
        }
        self.undo.kind = UndoKind::Nothing;
    }

    /// Step size that will be tried first at the next call (`0` = automatic).
    pub fn next_step_size(&self) -> f64 {
        self.warm.h
    }

    /// Integrates from `p` (the call's start) to `ctx.t_end`.
    fn run<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        p: &mut Point<N>,
        t_end: f64,
        link: CallLink,
    ) -> Result<StepReport, SolverError> {
        let ctx = CallCtx::new(sys, &self.settings, t_end)?;
        let mut rep = StepReport::start(p.t);
        let known = self.resume(link, p);
        self.start_rates(sys, p, &ctx, known)?;
        if self.quiescent_interval(sys, p, &ctx) {
            rep.quiescent = true;
            rep.t = t_end;
            self.finish(sys, link, t_end, &p.y, &p.quad);
            return Ok(rep);
        }
        let mut pr = Progress {
            link,
            rep,
            events: EventTracker::default(),
            counter: EventCounter::default(),
            steps: 0,
            failures: 0,
            last_rejected: false,
            jac_fresh: false,
            may_overshoot: link == CallLink::Continue,
        };
        pr.events.init(sys, p.t, &p.y);
        if self.warm.h <= 0.0 || !self.warm.h.is_finite() {
            self.warm.h = self.initial_h(&p.y, &p.f0, &ctx.scale, ctx.rtol, t_end - p.t);
        } else if link != CallLink::Continue {
            // a new start (inputs changed, e.g. a pressure jump)
            self.cap_restart_h(&p.y, &p.f0, &ctx.scale, ctx.rtol);
        }
        let mut step = StepValues {
            h: 0.0,
            z: [[0.0; N]; 3],
            gs: [[0.0; MAX_QUAD]; 3],
            f1: [0.0; N],
            f1_ok: false,
            newt: 0,
            err: 0.0,
        };
        while p.t < t_end {
            if self.take_step(sys, p, &ctx, &mut pr, &mut step)? {
                // stopped by an event
                return Ok(pr.rep);
            }
        }
        if ctx.nq > 0 && !all_finite(&p.quad[..ctx.nq]) {
            return Err(SolverError::NonFinite { t: p.t });
        }
        pr.rep.t = t_end;
        self.finish(sys, link, t_end, &p.y, &p.quad);
        Ok(pr.rep)
    }

    /// `f` and the integrands at a step start (the call's first, or after
    /// an accepted step): `known` from the warm state or the last stage,
    /// else evaluated.
    fn start_rates<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        p: &mut Point<N>,
        ctx: &CallCtx<N>,
        known: Option<EndRates<N>>,
    ) -> Result<(), SolverError> {
        self.set_rates(sys, p, ctx.nq, known);
        if !all_finite(&p.f0) {
            return Err(SolverError::NonFinite { t: p.t });
        }
        complete_integrands(sys, p, &ctx.qc);
        Ok(())
    }

    /// `f` at `p` and the integrands: `known`, else `f` evaluated, with the
    /// integrands where they come with it.
    fn set_rates<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        p: &mut Point<N>,
        nq: usize,
        known: Option<EndRates<N>>,
    ) {
        if let Some((f, g)) = known {
            p.f0 = f;
            p.g0 = g;
            p.g0_ok = nq > 0;
        } else {
            p.g0_ok = sys.rhs_and_quadrature(p.t, &p.y, &mut p.f0, &mut p.g0[..nq]) && nq > 0;
            self.stats.rhs_evals += 1;
        }
    }

    /// The quiescent fast path ([`Settings::quiescent_threshold`]): a time
    /// invariant system at rest is stepped over the whole interval with `y`
    /// unchanged and the quadratures `+= dt g(t, y)`.
    fn quiescent_interval<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        p: &mut Point<N>,
        ctx: &CallCtx<N>,
    ) -> bool {
        let st = self.settings;
        if !(st.quiescent_threshold >= 0.0 && sys.time_invariant()) {
            return false;
        }
        let dt = ctx.t_end - p.t;
        if !is_quiescent(&st, dt, &p.f0, &p.y, &ctx.scale) {
            return false;
        }
        let nq = ctx.nq;
        let mut dq = [0.0; MAX_QUAD];
        if nq > 0 {
            if p.g0_ok {
                dq = p.g0;
            } else {
                sys.quadrature(p.t, &p.y, &mut dq[..nq]);
            }
            for j in 0..nq {
                p.quad[j] += dt * dq[j];
            }
        }
        // time invariant and y unchanged: f and g at t_end are these
        self.warm.f_end = p.f0;
        self.warm.g_end = dq;
        self.warm.f_end_valid = true;
        self.warm.cont_valid = false;
        self.stats.quiescent += 1;
        true
    }
}

/// With quadrature control the integrands at the step start are needed:
/// evaluates them where they did not come with `f`.
fn complete_integrands<const N: usize, S: OdeSystem<N> + ?Sized>(
    sys: &mut S,
    p: &mut Point<N>,
    qc: &QuadCtl,
) {
    if qc.on && !p.g0_ok {
        sys.quadrature(p.t, &p.y, &mut p.g0[..qc.nq]);
        p.g0_ok = true;
    }
}

impl<const N: usize> Integrator<N> for Radau5<N> {
    fn advance<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        call: Call<'_, N>,
    ) -> Result<StepReport, SolverError> {
        let Call { t0, t_end, y, quad } = call;
        let nq = sys.n_quadratures().min(MAX_QUAD);
        let link = self.call_link(sys, t0, y, quad, nq);
        if self.inside_pending_step(link, t_end) {
            // (this cannot fail: saved only for undo_last_call)
            self.undo.answered.record(&self.warm, &self.stats);
            self.undo.kind = UndoKind::Answered;
            self.interpolate_pending(t_end, y, quad, nq);
            let mut rep = StepReport::start(t0);
            rep.t = t_end;
            self.finish(sys, link, t_end, y, quad);
            return Ok(rep);
        }
        self.undo.stepped.warm = self.warm;
        self.undo.stepped.stats = self.stats;
        self.undo.kind = UndoKind::Stepped;
        let mut p = Point {
            t: t0,
            y: *y,
            quad: *quad,
            f0: [0.0; N],
            g0: [0.0; MAX_QUAD],
            g0_ok: false,
        };
        match self.run(sys, &mut p, t_end, link) {
            Ok(rep) => {
                *y = p.y;
                *quad = p.quad;
                Ok(rep)
            }
            Err(e) => {
                self.warm = self.undo.stepped.warm;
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
        self.undo.kind = UndoKind::Nothing;
    }

    fn parts(&self) -> (&Settings, &Stats) {
        (&self.settings, &self.stats)
    }

    fn parts_mut(&mut self) -> (&mut Settings, &mut Stats) {
        (&mut self.settings, &mut self.stats)
    }

    fn save_warm(&self, out: &mut Vec<u64>) {
        self.warm.write_words(out);
    }

    fn restore_warm(&mut self, words: &[u64]) -> Result<(), SolverError> {
        let w = Warm::read_words(words)?;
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
