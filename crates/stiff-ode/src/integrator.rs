//! The [`Integrator`] trait implemented by all solvers.

use crate::system::{MAX_QUAD, OdeSystem};
use crate::types::{Settings, SolverError, Stats, StepReport};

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
    ) -> Result<StepReport, SolverError>;

    /// Forgets all warm-start data (the next call starts like the first).
    fn reset(&mut self);

    /// Cumulative work counters.
    fn stats(&self) -> &Stats;

    /// Zeroes the work counters.
    fn reset_stats(&mut self);

    /// Current settings.
    fn settings(&self) -> &Settings;

    /// Mutable settings (take effect at the next call).
    fn settings_mut(&mut self) -> &mut Settings;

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
