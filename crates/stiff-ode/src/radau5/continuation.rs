//! Continuation across `integrate` calls ([`OdeSystem::continuation_key`]):
//! a call that continues the previous one resumes the step in progress, or
//! answers from its dense output, instead of restarting the method.

use super::state::Warm;
use super::{EndRates, Point, Radau5};
use crate::system::{MAX_KEY, MAX_QUAD, OdeSystem};
use crate::types::Stats;

/// How a call relates to the previous one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum CallLink {
    /// Continuation is off or the system gives no key: the call starts
    /// afresh and does not record a key where it ends.
    Unkeyed,
    /// The system gives a key, but the call does not continue the previous
    /// one (another key, time, state or quadratures).
    Restart,
    /// The call continues the previous one: same key, `t0` is the previous
    /// end, `y` and the quadratures are what it returned.
    Continue,
}

/// The fields that answering a call from the pending step changes (its undo record).
#[derive(Clone, Copy, Debug)]
pub(super) struct Answered<const N: usize> {
    pend: bool,
    f_end_valid: bool,
    ret_valid: bool,
    ret_t: f64,
    ret_y: [f64; N],
    ret_q: [f64; MAX_QUAD],
    key: [f64; MAX_KEY],
    interpolated: u64,
}

impl<const N: usize> Default for Answered<N> {
    fn default() -> Self {
        Self {
            pend: false,
            f_end_valid: false,
            ret_valid: false,
            ret_t: 0.0,
            ret_y: [0.0; N],
            ret_q: [0.0; MAX_QUAD],
            key: [0.0; MAX_KEY],
            interpolated: 0,
        }
    }
}

impl<const N: usize> Answered<N> {
    /// Records `warm` and `stats` before an answer (field by field into the record kept in
    /// the solver: building a record and moving it there copied it twice).
    pub(super) fn record(&mut self, w: &Warm<N>, stats: &Stats) {
        self.pend = w.pend;
        self.f_end_valid = w.f_end_valid;
        self.ret_valid = w.ret_valid;
        self.ret_t = w.ret_t;
        self.ret_y = w.ret_y;
        self.ret_q = w.ret_q;
        self.key = w.key;
        self.interpolated = stats.interpolated;
    }

    /// Puts those fields back.
    pub(super) fn restore(&self, w: &mut Warm<N>, stats: &mut Stats) {
        w.pend = self.pend;
        w.f_end_valid = self.f_end_valid;
        w.ret_valid = self.ret_valid;
        w.ret_t = self.ret_t;
        w.ret_y = self.ret_y;
        w.ret_q = self.ret_q;
        w.key = self.key;
        stats.interpolated = self.interpolated;
    }
}

/// `a[i] == b[i]` for every `i < n`: `==` on `f64` element by element, without stopping at
/// the first difference (constant trip count, so the compiler compares several at once; a
/// call that continues the previous one compares all of them anyway).
#[inline]
fn all_equal<const M: usize>(a: &[f64; M], b: &[f64; M], n: usize) -> bool {
    let mut eq = true;
    for i in 0..M {
        eq &= i >= n || a[i] == b[i];
    }
    eq
}

impl<const N: usize> Radau5<N> {
    /// How a call from `(t0, y, quad)` relates to the previous one.
    pub(super) fn call_link<S: OdeSystem<N> + ?Sized>(
        &self,
        sys: &S,
        t0: f64,
        y: &[f64; N],
        quad: &[f64; MAX_QUAD],
        nq: usize,
    ) -> CallLink {
        let mut key = [0.0; MAX_KEY];
        if !(self.settings.continuation && sys.continuation_key(t0, &mut key)) {
            return CallLink::Unkeyed;
        }
        let w = &self.warm;
        if w.ret_valid
            && w.ret_t == t0
            && all_equal(&w.key, &key, MAX_KEY)
            && all_equal(&w.ret_y, y, N)
            && all_equal(&w.ret_q, quad, nq)
        {
            CallLink::Continue
        } else {
            CallLink::Restart
        }
    }

    /// Whether a continuing call to `t_end` lies inside the pending step, so
    /// that it is answered from its dense output alone.
    pub(super) fn inside_pending_step(&self, link: CallLink, t_end: f64) -> bool {
        link == CallLink::Continue && self.warm.pend && t_end <= self.warm.cont_t1
    }

    /// Answers a call to `t_end` inside the pending step from its dense
    /// output (this cannot fail).
    pub(super) fn interpolate_pending(
        &mut self,
        t_end: f64,
        y: &mut [f64; N],
        quad: &mut [f64; MAX_QUAD],
        nq: usize,
    ) {
        self.pending_output(t_end, y, quad, nq);
        self.warm.pend = t_end < self.warm.cont_t1;
        self.stats.interpolated += 1;
    }

    /// The point where a call's steps start: `(t0, y, quad)`, or the end of
    /// the pending step that a continuing call resumes (the caller has
    /// checked that `t_end` lies past it). Returns `f` and the integrands
    /// there if the warm state has them.
    pub(super) fn resume(&mut self, link: CallLink, p: &mut Point<N>) -> Option<EndRates<N>> {
        if link != CallLink::Continue {
            self.warm.pend = false;
            self.warm.f_end_valid = false;
        }
        self.warm.ret_valid = false;
        let w = &mut self.warm;
        if w.pend {
            w.pend = false;
            p.t = w.cont_t1;
            p.y = w.cont_y1;
            p.quad = w.pend_q1;
        }
        // at the pending step's end from its last stage, or after a
        // quiescent interval
        let known = w.f_end_valid.then_some((w.f_end, w.g_end));
        w.f_end_valid = false;
        known
    }

    /// Keeps the step `[cont_t0, cont_t1]` just taken past `t_end` as the
    /// pending step and answers `t_end` from its dense output into `p`.
    /// `q_start` and `p.quad` are the quadratures at its ends, and
    /// `end_rates` the rhs and integrands at its end if known.
    pub(super) fn keep_pending(
        &mut self,
        p: &mut Point<N>,
        t_end: f64,
        q_start: [f64; MAX_QUAD],
        end_rates: Option<(&[f64; N], &[f64; MAX_QUAD])>,
        nq: usize,
    ) {
        let w = &mut self.warm;
        w.pend_q0 = q_start;
        w.pend_q1 = p.quad;
        // f and g at the step end for the call that resumes it (the last
        // stage is at t + 1.0 h = t_new, y1 = y0 + z_3)
        w.f_end_valid = end_rates.is_some();
        if let Some((f1, g1)) = end_rates {
            w.f_end = *f1;
            w.g_end = *g1;
        }
        self.pending_output(t_end, &mut p.y, &mut p.quad, nq);
        self.warm.pend = true;
        p.t = t_end;
    }

    /// Records what a successful call returns, for the continuation test of
    /// the next call.
    pub(super) fn finish<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        link: CallLink,
        t: f64,
        y: &[f64; N],
        quad: &[f64; MAX_QUAD],
    ) {
        let w = &mut self.warm;
        w.ret_valid = link != CallLink::Unkeyed && sys.continuation_key(t, &mut w.key);
        w.ret_t = t;
        w.ret_y = *y;
        w.ret_q = *quad;
        if !w.ret_valid {
            w.pend = false;
            w.f_end_valid = false;
        }
    }
}
