//! The [`Integrator`] trait implemented by all solvers.

use crate::checks::check_args;
use crate::system::{MAX_QUAD, OdeSystem};
use crate::types::{Settings, SolverError, Stats, StepReport};

/// One call of an integrator: the interval, and the state and quadratures it
/// advances in place.
#[derive(Debug)]
pub struct Call<'a, const N: usize> {
    /// Start of the interval.
    pub t0: f64,
    /// End of the interval (`>= t0`).
    pub t_end: f64,
    /// The state at `t0`, on return at the end.
    pub y: &'a mut [f64; N],
    /// The quadratures (the first `n_quadratures()` are used).
    pub quad: &'a mut [f64; MAX_QUAD],
}

/// A one-call-per-communication-step integrator with warm start.
pub trait Integrator<const N: usize>: Clone + Send {
    /// Integrates `sys` from `t0` to `t_end` (`t_end >= t0`), updating the
    /// state `y` and the quadratures `quad[..sys.n_quadratures()]` in place.
    ///
    /// Warm-start data (step size, Jacobian, ...) is carried over from the
    /// previous call. On `Err`, `y`, `quad` and the warm state are exactly as
    /// they were on entry. On `Ok` with an event stop, `y` and `quad` are at
    /// the returned [`StepReport::t`].
    fn integrate<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y: &mut [f64; N],
        quad: &mut [f64; MAX_QUAD],
        t_end: f64,
    ) -> Result<StepReport, SolverError> {
        self.integrate_call(sys, Call { t0, t_end, y, quad })
    }

    /// [`integrate`](Integrator::integrate) with its arguments in one
    /// [`Call`]: checks them, answers an empty interval, and counts the rhs
    /// evaluations of [`advance`](Integrator::advance).
    fn integrate_call<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        call: Call<'_, N>,
    ) -> Result<StepReport, SolverError> {
        check_args(call.t0, call.y, call.t_end, self.settings())?;
        self.check_method()?;
        if call.t_end == call.t0 {
            return Ok(StepReport::start(call.t0));
        }
        let rhs0 = self.stats().rhs_evals;
        let mut rep = self.advance(sys, call)?;
        rep.rhs_evals = self.stats().rhs_evals - rhs0;
        Ok(rep)
    }

    /// The method's own checks of its settings, after the common ones.
    fn check_method(&self) -> Result<(), SolverError> {
        Ok(())
    }

    /// The method's part of [`integrate`](Integrator::integrate), called
    /// with checked arguments and `t_end > t0`, with the same guarantees.
    /// The report's `rhs_evals` is filled in by the caller.
    fn advance<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        call: Call<'_, N>,
    ) -> Result<StepReport, SolverError>;

    /// Forgets all warm-start data (the next call starts like the first).
    fn reset(&mut self);

    /// The settings and the work counters, which every integrator holds.
    fn parts(&self) -> (&Settings, &Stats);

    /// [`parts`](Integrator::parts), mutable.
    fn parts_mut(&mut self) -> (&mut Settings, &mut Stats);

    /// Cumulative work counters.
    fn stats(&self) -> &Stats {
        self.parts().1
    }

    /// Zeroes the work counters.
    fn reset_stats(&mut self) {
        *self.parts_mut().1 = Stats::default();
    }

    /// Current settings.
    fn settings(&self) -> &Settings {
        self.parts().0
    }

    /// Mutable settings (take effect at the next call).
    fn settings_mut(&mut self) -> &mut Settings {
        self.parts_mut().0
    }

    /// Appends the warm-start state to `out` as 64-bit words (`f64::to_bits`).
    ///
    /// Guarantee: `restore_warm` of these words into a solver of the same type
    /// and settings, followed by `integrate`, gives bit-identical results to
    /// calling `integrate` on the original solver. Stats are not included.
    fn save_warm(&self, out: &mut Vec<u64>);

    /// Restores a warm-start state written by [`save_warm`](Integrator::save_warm).
    /// On error the solver is unchanged.
    fn restore_warm(&mut self, words: &[u64]) -> Result<(), SolverError>;
}
