//! The [`OdeSystem`] trait: what a model must provide to be integrated.

/// Maximum number of event (zero-crossing) functions a system may expose.
pub const MAX_EVENTS: usize = 8;
/// Maximum number of quadrature components a system may expose.
pub const MAX_QUAD: usize = 4;
/// Length of the key a system gives in [`OdeSystem::continuation_key`].
pub const MAX_KEY: usize = 16;

/// What the integrator should do after [`OdeSystem::handle_event`] returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventAction {
    /// Keep integrating towards `t_end` (with a fresh start of the method).
    Continue,
    /// Return from `integrate` now, at the event time, with `Ok`; the report
    /// says which event stopped it.
    Stop,
}

/// The system `dy/dt = f(t, y)` to integrate, with fixed-size state `[f64; N]`.
///
/// Discrete modes (end stops, stick/slip, ...) are the system's own business:
/// the right-hand side must be smooth within a mode, and mode switches happen
/// only inside [`handle_event`](OdeSystem::handle_event). Time `t` is in the
/// model's time unit (seconds for the valve), `y` in the state's units.
pub trait OdeSystem<const N: usize> {
    /// Right-hand side: writes `f(t, y)` into `dydt` (units of `y` per unit of
    /// time). Must not panic on odd inputs; a NaN/inf result is reported by the
    /// solver as an error or handled by reducing the step.
    fn rhs(&mut self, t: f64, y: &[f64; N], dydt: &mut [f64; N]);

    /// Nominal magnitude of each state component (`> 0`, same unit as `y_i`).
    ///
    /// Error weights are `w_i = rtol * (scale_i + |y_i|)` with `rtol` from
    /// [`Settings::rtol`](crate::Settings), so `scale_i * rtol` acts as the
    /// absolute tolerance. Finite-difference Jacobian increments are
    /// `sqrt(eps) * max(scale_j, |y_j|)`. Called once per `integrate` call.
    fn scale(&self) -> [f64; N];

    /// Optional analytic Jacobian `jac[i][j] = d f_i / d y_j` at `(t, y)`.
    /// Return `false` (the default) to let the solver use finite differences.
    fn jacobian(&mut self, _t: f64, _y: &[f64; N], _jac: &mut [[f64; N]; N]) -> bool {
        false
    }

    /// Optional analytic Jacobian of the rhs (`jac[i][j] = d f_i / d y_j`)
    /// and of the quadrature integrands (`gjac[k][j] = d g_k / d y_j`, rows
    /// `k < n_quadratures()`) at `(t, y)`. Returns whether it wrote `jac`
    /// and whether it wrote `gjac`; what it did not write the solver takes
    /// from differences. The default gives [`jacobian`](OdeSystem::jacobian)
    /// and no `gjac`.
    fn jacobian_with_quadrature(
        &mut self,
        t: f64,
        y: &[f64; N],
        jac: &mut [[f64; N]; N],
        _gjac: &mut [[f64; N]; MAX_QUAD],
    ) -> (bool, bool) {
        (self.jacobian(t, y, jac), false)
    }

    /// Number of active event functions (`<= MAX_EVENTS`); may change after
    /// [`handle_event`](OdeSystem::handle_event).
    fn n_events(&self) -> usize {
        0
    }

    /// Event functions `g_i(t, y)` for `i < n_events()`, written to `g[i]`
    /// (`g.len() >= n_events()`). An event is a sign change of `g_i` along the
    /// solution within a step (or `g_i` reaching exactly `0` at a step end). A
    /// `g_i` that is exactly `0` where a step starts (e.g. the handler put the
    /// state exactly on the stop) takes its sign from the first non-zero value
    /// just after it (probed on the dense output at 1e-12, 1e-9, 1e-6, 1e-3 of
    /// the step), so a root is never reported twice. Evaluated at every step
    /// end and during root finding; must be cheap and must not panic.
    fn events(&mut self, _t: f64, _y: &[f64; N], _g: &mut [f64]) {}

    /// Called at a located event time `t` (`y` is the state there, from the
    /// dense output; the time is just past the root, within the root
    /// tolerance). May change `y` (e.g. set `v = 0` at a stop) and the
    /// system's mode. `which` is the index of the event function that changed
    /// sign, as numbered before this event. If several functions change sign
    /// at the same located time, this is called once for each, in increasing
    /// index order, with `y` as left by the previous call.
    fn handle_event(&mut self, _t: f64, _y: &mut [f64; N], _which: usize) -> EventAction {
        EventAction::Continue
    }

    /// Number of quadrature components (`<= MAX_QUAD`): integrals
    /// `q_k = int g_k(t, y) dt` that do not feed back into the rhs (e.g.
    /// cumulative volumes, m^3 from flows in m^3/s). They are integrated with
    /// the method's own weights (Radau: the stage values, order 5; RK4: the
    /// stages, order 4); Radau5 puts them under error control if the system
    /// gives [`quadrature_scale`](OdeSystem::quadrature_scale).
    fn n_quadratures(&self) -> usize {
        0
    }

    /// Integrands `dq[k] = g_k(t, y)` for `k < n_quadratures()`.
    fn quadrature(&mut self, _t: f64, _y: &[f64; N], _dq: &mut [f64]) {}

    /// Nominal magnitude of each quadrature (`> 0`, the unit of `q_k`), to
    /// put the quadratures under error control; `None` (the default) leaves
    /// them uncontrolled (they then follow the state's accuracy). An entry of
    /// `f64::INFINITY` leaves that component uncontrolled. Called once per
    /// `integrate` call; ignored by RK4.
    ///
    /// With `Some(s)`, Radau5 measures the increment of quadrature `k` over a
    /// step, `dq_k`, with the weight `rtol * (s_k + |dq_k|)`:
    ///
    /// * in the simplified-Newton stopping test (the update of the stage
    ///   values carried to `dq` through `d g / d y` from the last FD
    ///   Jacobian). Where the converged stages are evaluated anyway, the next
    ///   Newton update is solved for and must be below the Newton tolerance
    ///   too (a measured, not a predicted, iteration error);
    /// * in the embedded error estimate (as if the quadratures were states),
    ///   where the weight also includes `h sum_i |d g_k / d y_i| w_i` (`w` the
    ///   state's error weights): the precision of the integral that the state
    ///   tolerance gives the integrand;
    /// * in the test that lets a step go past `t_end` and answer later calls
    ///   from its dense output (same weights as the error estimate).
    ///
    /// Useful where an integrand is a steep function of stiff states (a flow
    /// through a small orifice near zero pressure drop): a stage error far
    /// below the state tolerance, times `h |df/dy|`, can there be a large
    /// error of the integral, and a conservation law between the quadratures
    /// and the state (the valve's volume balance) fails. The Newton test is
    /// what restores such a law (for the converged collocation solution it
    /// holds between the Radau quadratures and the state by construction);
    /// the error estimate bounds the quadratures' own truncation error.
    fn quadrature_scale(&self) -> Option<[f64; MAX_QUAD]> {
        None
    }

    /// The right-hand side and, where they come at no extra cost, the
    /// quadrature integrands at the same point. Writes `f(t, y)` into `dydt`
    /// and returns `true` if it also wrote `dq[k] = g_k(t, y)` for
    /// `k < n_quadratures()` (`dq.len() == n_quadratures()`).
    ///
    /// The default calls [`rhs`](OdeSystem::rhs) only and returns `false`.
    /// Override it when one evaluation gives both: Radau5 then gets the
    /// integrands at f(t0), along the FD Jacobian (their `d g / d y`), and,
    /// with [`quadrature_scale`](OdeSystem::quadrature_scale), at every
    /// Newton iterate, which saves the separate quadrature evaluations of a
    /// step.
    fn rhs_and_quadrature(
        &mut self,
        t: f64,
        y: &[f64; N],
        dydt: &mut [f64; N],
        _dq: &mut [f64],
    ) -> bool {
        self.rhs(t, y, dydt);
        false
    }

    /// Continuation key: describes everything besides `(t, y)` that `rhs`,
    /// `events` and `quadrature` depend on from time `t` on (e.g. input
    /// values at `t` and their derivatives, the discrete mode). Return
    /// `false` (the default) if the system cannot say.
    ///
    /// At the end of a call the solver asks for the key at `t_end`; at the
    /// start of the next call it asks for the key at `t0`. If both keys are
    /// given and equal (`==` on every element), `t0` is the previous `t_end`,
    /// and `y` and the quadratures are the values the previous call returned,
    /// the two calls are one continuous integration: Radau5 then continues
    /// the step in progress (it may step past `t_end` and answer from its
    /// dense output) instead of restarting. Unused slots should be `0`.
    fn continuation_key(&self, _t: f64, _key: &mut [f64; MAX_KEY]) -> bool {
        false
    }

    /// True if `rhs` and `events` do not depend on `t` over the interval being
    /// integrated (inputs held constant). Enables the quiescent fast path: a
    /// system at rest is stepped over a whole interval with one rhs call.
    fn time_invariant(&self) -> bool {
        false
    }
}
