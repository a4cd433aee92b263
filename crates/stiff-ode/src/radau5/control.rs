//! Step-size control: the predictive (Gustafsson) controller of RADAU5
//! (Hairer & Wanner, Section IV.8), the first step size, and the cuts after
//! Newton failures.

use super::{Plan, Radau5, StepEnd};
use crate::checks::wrms;

/// Step-size decrease limit per step (`h_new >= h / FAC_DEC`).
const FAC_DEC: f64 = 5.0;
/// Step-size increase limit per step (`h_new <= FAC_INC * h`).
const FAC_INC: f64 = 8.0;
/// Safety factor of the step-size controller (RADAU5: 0.9). With the
/// predictive controller 1.0 took 9 % fewer steps on the Fig. 6 bench with the
/// same number of rejected steps (12 against 13) and errors well below RK4's
/// (DESIGN.md); the factor `(2 nit + 1) / (2 nit + newt)` for slow Newton
/// convergence still applies.
const SAFETY: f64 = 1.0;

/// The classical proposal for the error norm `err` of a step that took
/// `newt` Newton iterations: `ratio = h / h_new` from `err^(1/4)` with the
/// safety factor, and `quot`, the same limited to `[1/FAC_INC, FAC_DEC]`.
#[inline]
fn proposal(err: f64, newt: u32, max_newton_iters: u32) -> (f64, f64) {
    let fac = SAFETY
        .min(SAFETY * f64::from(2 * max_newton_iters + 1) / f64::from(2 * max_newton_iters + newt));
    let ratio = err.sqrt().sqrt() / fac; // h / h_new
    (ratio, ratio.clamp(1.0 / FAC_INC, FAC_DEC))
}

impl<const N: usize> Radau5<N> {
    /// The size of the step after an accepted step `plan.h` with error norm
    /// `err`: the larger reduction of the classical and the predictive
    /// (Gustafsson) controller, limited by `h_max`. A step cut to end at
    /// `t_end` passes on the size the controller allows for the uncut one,
    /// and a growth by less than 20 % keeps `h` (and the LU).
    pub(super) fn accepted_step_size(&mut self, plan: &Plan, err: f64, newt: u32) -> f64 {
        let h = plan.h;
        let (ratio, mut quot) = proposal(err, newt, self.settings.max_newton_iters);
        let w = &mut self.warm;
        if w.have_hist {
            let fgus = (w.h_acc / h) * (err * err / w.err_acc).sqrt().sqrt() / SAFETY;
            quot = quot.max(fgus.clamp(1.0 / FAC_INC, FAC_DEC));
        }
        w.h_acc = h;
        w.err_acc = err.max(1e-2);
        w.have_hist = true;
        let mut h_new = (h / quot).min(self.settings.h_max);
        if plan.end == StepEnd::AtEnd && h < plan.h_unclipped {
            // the step was cut to hit t_end: carry the larger size the
            // controller allows, not the cut one
            h_new = h_new.max(plan.h_unclipped.min(h / ratio.max(1.0 / FAC_INC)));
        } else if self.warm.h_lu == h && (1.0..=1.2).contains(&(h_new / h)) {
            h_new = h; // keep the LU
        }
        h_new
    }

    /// After the error test rejected step `h` with error norm `err`: the
    /// classical proposal, or `h / 10` on a first step.
    pub(super) fn reject_step_size(&mut self, h: f64, err: f64, newt: u32) {
        let (_, quot) = proposal(err, newt, self.settings.max_newton_iters);
        let w = &mut self.warm;
        w.h = if w.first { 0.1 * h } else { h / quot };
        w.have_hist = false;
    }

    /// After the Newton iteration failed on step `h` (`failures` in a row),
    /// retry with `h * hfac`. After repeated failures with a fresh Jacobian
    /// the step is far too long for the nonlinearity (e.g. an orifice root
    /// swept through zero within it): cut harder, so that the failure budget
    /// spans many decades of h.
    pub(super) fn failed_step_size(&mut self, h: f64, hfac: f64, failures: u32) {
        let hfac = if failures >= 3 { hfac.min(0.1) } else { hfac };
        self.warm.h = h * hfac;
        self.warm.have_hist = false;
    }

    /// Initial step size: 1% of the time scale `|y| / |f|` in the error
    /// weights, limited by `h_max` and the interval `dt`.
    pub(super) fn initial_h(
        &self,
        y: &[f64; N],
        f0: &[f64; N],
        scale: &[f64; N],
        rtol: f64,
        dt: f64,
    ) -> f64 {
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

    /// Caps the carried step size by the first-step estimate at a new start
    /// (inputs changed, or after an event): the carried `h` belongs to the
    /// old rhs, and the estimate is small only where the state moves fast,
    /// so a transient is not entered with a long stale step.
    pub(super) fn cap_restart_h(
        &mut self,
        y: &[f64; N],
        f0: &[f64; N],
        scale: &[f64; N],
        rtol: f64,
    ) {
        let h0 = self.initial_h(y, f0, scale, rtol, f64::INFINITY);
        self.warm.h = self.warm.h.min(h0);
    }
}
