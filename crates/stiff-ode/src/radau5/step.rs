//! One step of the integration loop: its size, the attempt (Newton, error
//! estimate), and what follows its acceptance (quadratures, events, dense
//! output past `t_end`, the next step's start) or its rejection.

use super::dense::eval_cont;
use super::error::{state_weights, step_end};
use super::newton::Effort;
use super::quadrature::add_stage_integral;
use super::{CallCtx, EndRates, Plan, Point, Progress, Radau5, StepEnd, StepValues};
use crate::events::Located;
use crate::system::{MAX_QUAD, OdeSystem};
use crate::types::SolverError;

/// Consecutive failed step attempts (Newton/singular) before giving up.
const MAX_CONSECUTIVE_FAILURES: u32 = 12;
/// A step that would end within this fraction of its size past `t_end` is
/// cut to end at `t_end` instead of going past it.
const OVERSHOOT_MIN: f64 = 1e-3;

/// An accepted step from `p.t` to `t1` (before events), with what its
/// outcomes need.
struct Accepted<const N: usize> {
    t1: f64,
    /// `y0 + z_3`.
    y1: [f64; N],
    /// The quadratures at the step start.
    q_start: [f64; MAX_QUAD],
    /// The integrands at the step start, valid if `g_start_known` (always
    /// with quadrature control, the only case where the dense-output test
    /// reads them).
    g_start: [f64; MAX_QUAD],
    g_start_known: bool,
    end: StepEnd,
}

/// What the history of the current step asks of its next attempt (`first`:
/// no step accepted since the start or the last event).
fn effort(first: bool, pr: &Progress) -> Effort {
    if pr.failures >= 2 {
        Effort::Rescue
    } else if first || pr.last_rejected {
        Effort::Careful
    } else {
        Effort::Routine
    }
}

impl<const N: usize> Radau5<N> {
    /// One step attempt from `p`. Returns true if an event handler stopped
    /// the call.
    pub(super) fn take_step<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        p: &mut Point<N>,
        ctx: &CallCtx<N>,
        pr: &mut Progress,
        step: &mut StepValues<N>,
    ) -> Result<bool, SolverError> {
        let plan = self.plan_step(p.t, ctx.t_end, pr.may_overshoot);
        let h = plan.h;
        let h_floor = self.settings.h_min.max(16.0 * f64::EPSILON * p.t.abs());
        if h < h_floor && plan.end == StepEnd::Inside {
            return Err(SolverError::StepTooSmall { t: p.t, h });
        }
        pr.steps += 1;
        self.stats.steps += 1;
        pr.rep.steps += 1;
        if pr.steps > self.settings.max_steps {
            return Err(SolverError::TooManySteps { t: p.t });
        }
        self.refresh_jacobian(sys, p, ctx, pr)?;
        step.h = h;
        let effort = effort(self.warm.first, pr);
        let solved = if self.iteration_matrices(h) {
            self.solve_stages(sys, p, effort, ctx, step)
        } else {
            Err(0.5)
        };
        if let Err(hfac) = solved {
            self.newton_failed(p.t, h, hfac, pr)?;
            return Ok(false);
        }
        step.err = self.estimate_error(sys, p, effort, ctx, step);
        if step.err < 1.0 {
            self.accept(sys, p, &plan, ctx, pr, step)
        } else {
            self.stats.rejected += 1;
            self.reject_step_size(h, step.err, step.newt);
            pr.last_rejected = true;
            Ok(false)
        }
    }

    /// The size of the next attempt from `t`: the proposed one, limited by
    /// `h_max`, and cut to end at `t_end` if it would end near or past it
    /// (past it only if allowed, and not within [`OVERSHOOT_MIN`] of it).
    fn plan_step(&self, t: f64, t_end: f64, may_overshoot: bool) -> Plan {
        let mut h = self.warm.h.min(self.settings.h_max);
        let h_unclipped = h;
        let end = if t + 1.0001 * h >= t_end {
            if may_overshoot && t + (1.0 - OVERSHOOT_MIN) * h > t_end {
                StepEnd::PastEnd
            } else {
                h = t_end - t;
                StepEnd::AtEnd
            }
        } else {
            StepEnd::Inside
        };
        Plan {
            h,
            h_unclipped,
            end,
        }
    }

    /// Computes the Jacobian at `p` if there is none, or if it is marked
    /// stale and was not computed at this step start.
    fn refresh_jacobian<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        p: &Point<N>,
        ctx: &CallCtx<N>,
        pr: &mut Progress,
    ) -> Result<(), SolverError> {
        if !self.warm.jac_valid || (self.warm.need_jac && !pr.jac_fresh) {
            if !self.compute_jac(sys, p, ctx) {
                return Err(SolverError::NonFinite { t: p.t });
            }
            self.warm.need_jac = false;
            pr.jac_fresh = true;
        }
        Ok(())
    }

    /// After a failed attempt of step `h` from `t`: a stale Jacobian is
    /// marked for recomputation and the step cut by `hfac`; too many
    /// failures in a row end the call.
    fn newton_failed(
        &mut self,
        t: f64,
        h: f64,
        hfac: f64,
        pr: &mut Progress,
    ) -> Result<(), SolverError> {
        self.stats.rejected += 1;
        pr.failures += 1;
        if pr.failures > MAX_CONSECUTIVE_FAILURES {
            return Err(SolverError::NewtonFailure { t, h });
        }
        if !pr.jac_fresh {
            self.warm.need_jac = true;
        }
        self.failed_step_size(h, hfac, pr.failures);
        pr.last_rejected = true;
        Ok(())
    }

    /// An accepted step: the next step size, the quadratures, the events in
    /// it, and where the next step starts. Returns true if an event handler
    /// stopped the call.
    fn accept<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        p: &mut Point<N>,
        plan: &Plan,
        ctx: &CallCtx<N>,
        pr: &mut Progress,
        step: &mut StepValues<N>,
    ) -> Result<bool, SolverError> {
        pr.failures = 0;
        self.stats.accepted += 1;
        let h_new = self.accepted_step_size(plan, step.err, step.newt);
        let (t, h) = (p.t, plan.h);
        let t1 = if plan.end == StepEnd::AtEnd {
            ctx.t_end
        } else {
            t + h
        };
        // the integrand at the step start: the end of the previous step if
        // this one continues it
        let g_start_known = p.g0_ok || {
            let w = &self.warm;
            w.cont_valid && w.cont_t1 == t && w.cont_y1 == p.y
        };
        let g_start = if p.g0_ok { p.g0 } else { self.warm.gq[3] };
        self.set_cont(&p.y, &step.z);
        let q_start = p.quad;
        if ctx.nq > 0 {
            self.quad_step(sys, &ctx.qc, p, step);
        }
        let acc = Accepted {
            t1,
            y1: step_end(&p.y, &step.z),
            q_start,
            g_start,
            g_start_known,
            end: plan.end,
        };
        let loc = {
            let (cont, c) = (&self.warm.cont, &self.k.c);
            let dense = |tt: f64, out: &mut [f64; N]| eval_cont(cont, c, (tt - t) / h, out);
            let rtol_t = self.settings.event_time_rtol;
            pr.events.check(sys, t, t1, &acc.y1, dense, rtol_t)
        };
        self.warm.h = h_new;
        self.warm.first = false;
        pr.last_rejected = false;
        pr.jac_fresh = false;
        if self.warm.theta > self.settings.jac_reuse_theta {
            self.warm.need_jac = true;
        }
        self.warm.cont_valid = false;
        let past_end = plan.end == StepEnd::PastEnd;
        let mut end_rates = None;
        match loc {
            Some(loc) if past_end && loc.t > ctx.t_end => {
                // The step went past t_end and has an event after t_end:
                // take a step cut at t_end instead (the event is found next
                // call).
                p.quad = q_start;
                pr.may_overshoot = false;
            }
            None if past_end && ctx.qc.on && !self.dense_quad_fits(p, ctx, step, &acc) => {
                // The quadratures' dense output is not accurate enough where
                // the next calls would read it: take a step cut at t_end
                // instead.
                p.quad = q_start;
                pr.may_overshoot = false;
            }
            Some(loc) => {
                // truncate the step at the event; the quadratures from the
                // stage integrands, consistent with the state there
                p.quad = q_start;
                let wq = self.k.stage_weights((loc.t - t) / h);
                add_stage_integral(&mut p.quad, h, &wq, &step.gs, ctx.nq);
                if self.handle_event(sys, p, &loc, h.min(h_new), pr)? {
                    return Ok(true);
                }
            }
            None => end_rates = self.keep_step(sys, p, ctx, step, &acc),
        }
        if p.t < ctx.t_end && p.t != t {
            // f and the integrands at the new start; after an event the
            // carried step size is capped for the new mode's transient
            self.start_rates(sys, p, ctx, end_rates)?;
            if self.warm.first {
                self.cap_restart_h(&p.y, &p.f0, &ctx.scale, ctx.rtol);
            }
        }
        Ok(false)
    }

    /// [`Radau5::dense_quad_ok`] from `t_end` to the end of the accepted
    /// step.
    fn dense_quad_fits(
        &self,
        p: &Point<N>,
        ctx: &CallCtx<N>,
        step: &StepValues<N>,
        acc: &Accepted<N>,
    ) -> bool {
        let theta_a = (ctx.t_end - p.t) / step.h;
        let ew = state_weights(&ctx.scale, &p.y, &acc.y1, ctx.rtol);
        self.dense_quad_ok(&ctx.qc, step, theta_a, &acc.g_start, &ew)
    }

    /// Calls the handlers of the located event, moves `p` there, and
    /// restarts the method with step size `h` (fresh Jacobian and error
    /// history). Returns true if a handler stopped the call.
    fn handle_event<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        p: &mut Point<N>,
        loc: &Located<N>,
        h: f64,
        pr: &mut Progress,
    ) -> Result<bool, SolverError> {
        let stop = pr.counter.handle(sys, loc, &mut p.y, &self.settings)?;
        self.stats.events += u64::from(loc.fired.count_ones());
        p.t = loc.t;
        pr.rep.events = pr.counter.total;
        self.warm.fresh_start(h);
        pr.events.init(sys, p.t, &p.y);
        if let Some(j) = stop {
            pr.rep.stopped_by_event = Some(j);
            pr.rep.t = p.t;
            self.finish(sys, pr.link, p.t, &p.y, &p.quad);
            return Ok(true);
        }
        Ok(false)
    }

    /// An accepted step without events: its collocation polynomial and stage
    /// integrands become the dense output; a step past `t_end` is kept
    /// pending and `t_end` answered from it, else `p` moves to its end.
    /// Returns `f` and the integrands at the new `p` if the last stage gave
    /// them.
    fn keep_step<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        p: &mut Point<N>,
        ctx: &CallCtx<N>,
        step: &StepValues<N>,
        acc: &Accepted<N>,
    ) -> Option<EndRates<N>> {
        let (nq, h) = (ctx.nq, step.h);
        let w = &mut self.warm;
        w.cont_t0 = p.t;
        w.cont_h = h;
        w.cont_t1 = acc.t1;
        w.cont_y1 = acc.y1;
        w.cont_valid = true;
        if nq > 0 {
            w.gq[1] = step.gs[0];
            w.gq[2] = step.gs[1];
            w.gq[3] = step.gs[2];
            w.gq[0] = acc.g_start;
        }
        w.gq0_valid = acc.g_start_known;
        if acc.end == StepEnd::PastEnd {
            if nq > 0 && !acc.g_start_known {
                let mut dq = [0.0; MAX_QUAD];
                sys.quadrature(p.t, &p.y, &mut dq[..nq]);
                self.warm.gq[0] = dq;
                self.warm.gq0_valid = true;
            }
            let end_rates = step.f1_ok.then_some((&step.f1, &step.gs[2]));
            self.keep_pending(p, ctx.t_end, acc.q_start, end_rates, nq);
            None
        } else {
            p.y = acc.y1;
            // the step ends where its last stage is (t + 1.0 h): f there is
            // already known
            let known = step.f1_ok && acc.t1 == p.t + self.k.c[2] * h;
            p.t = acc.t1;
            known.then_some((step.f1, step.gs[2]))
        }
    }
}
